"""Reordering particles for memory locality keeps the physics: same pairs, same histories."""

import numpy as np
from dem_helpers import make_pipe_state

from attrition.dem import advance, sort_particles
from attrition.dem.neighbours import build_neighbour_list


def _pairs_by_id(state):
    nl = state.neighbours
    rows = np.repeat(np.arange(state.n_particles), np.diff(nl.offsets))
    a, b = state.ids[rows], state.ids[nl.index]
    out = {}
    for k, (p, q) in enumerate(zip(a, b, strict=True)):
        sign = 1.0 if p < q else -1.0
        key = (min(p, q), max(p, q))
        out[key] = (sign * nl.pair_history[k], nl.pair_touch[k])
    return out


def test_sorting_permutes_the_state_and_keeps_pairs_and_histories():
    scene, state = make_pipe_state()
    advance(state, scene, n_steps=400)
    before = state.copy()
    order = sort_particles(state, scene)
    assert sorted(order.tolist()) == list(range(state.n_particles))
    np.testing.assert_array_equal(state.ids, before.ids[order])
    np.testing.assert_array_equal(state.position, before.position[order])
    old, new = _pairs_by_id(before), _pairs_by_id(state)
    assert old.keys() == new.keys()
    for key, (hist, touch) in old.items():
        np.testing.assert_array_equal(new[key][0], hist)
        assert new[key][1] == touch
    nl = state.neighbours
    rows = np.repeat(np.arange(state.n_particles), np.diff(nl.offsets))
    assert np.all(nl.index > rows)
    # every pair that could touch (a fresh list with no skin) is in the carried list
    lo, hi = scene.grid_bounds()
    offsets, index = build_neighbour_list(
        state.position, state.radius, 0.0, lo, hi, scene.period(), 16
    )
    touching = {
        (i, int(j)) for i in range(state.n_particles) for j in index[offsets[i] : offsets[i + 1]]
    }
    carried = set(zip(rows.tolist(), nl.index.tolist(), strict=True))
    assert touching <= carried


def test_sorted_run_follows_the_unsorted_one():
    scene, plain = make_pipe_state()
    advance(plain, scene, n_steps=300)
    sorted_state = plain.copy()
    sort_particles(sorted_state, scene)
    contacts = 0
    for _ in range(6):
        advance(plain, scene, n_steps=100)
        advance(sorted_state, scene, n_steps=100)
        sort_particles(sorted_state, scene)
        contacts += int(np.count_nonzero(plain.neighbours.pair_touch))
    back = np.argsort(sorted_state.ids)
    assert contacts > 0
    np.testing.assert_allclose(sorted_state.position[back], plain.position, rtol=0, atol=1e-12)
    np.testing.assert_allclose(sorted_state.velocity[back], plain.velocity, rtol=0, atol=1e-9)
    np.testing.assert_allclose(
        sorted_state.angular_velocity[back], plain.angular_velocity, rtol=0, atol=1e-6
    )
