"""The keyword-only ``unguarded`` and ``largest_overlap`` options of advance (the stability
atlas only): guards on by default, off only when asked, and the default run unchanged."""

import numpy as np
import pytest
from dem_helpers import RHO, D, frictional_pipe

from attrition.dem import SimulationError, advance, insert_particles
from attrition.dem.scene import new_state, time_step_limit


def _head_on(scene, speed=2.0):
    r = 0.5 * D
    pos = np.array([[0.0, 0.0, 0.05 - r - 1e-5], [0.0, 0.0, 0.05 + r + 1e-5]])
    vel = np.array([[0.0, 0.0, speed], [0.0, 0.0, -speed]])
    return new_state(scene, pos, vel, np.full(2, r), RHO)


def test_a_time_step_above_the_guard_runs_only_unguarded():
    scene = frictional_pipe(time_step=1e-4, gravity=(0.0, 0.0, 0.0))
    state = insert_particles(scene, n_particles=5, diameter=D, density=RHO, seed=1)
    assert scene.time_step > time_step_limit(scene, float(state.mass.min()))[1]
    with pytest.raises(ValueError, match="exceeds the limit"):
        advance(state, scene, n_steps=1)
    advance(state, scene, n_steps=3, unguarded=True)
    assert state.step == 3


def test_an_overlap_beyond_the_limit_is_reported_not_stopped_when_unguarded():
    soft = frictional_pipe(stiffness_normal=20.0, stiffness_tangential=6.0, time_step=1e-5,
                           gravity=(0.0, 0.0, 0.0))  # fmt: skip
    with pytest.raises(SimulationError, match="exceeds overlap_limit"):
        advance(_head_on(soft), soft, n_steps=2000)
    state = _head_on(soft)
    largest = np.zeros(1)
    advance(state, soft, n_steps=2000, largest_overlap=largest, unguarded=True)
    assert state.step == 2000
    assert largest[0] > soft.overlap_limit
    gap = state.position[1, 2] - state.position[0, 2] - D
    assert gap > 0  # the pair parted again


def test_largest_overlap_leaves_the_guarded_run_unchanged():
    scene = frictional_pipe(gravity=(0.0, 0.0, 0.0))
    plain, watched = _head_on(scene, 0.5), _head_on(scene, 0.5)
    advance(plain, scene, n_steps=400)
    largest = np.full(1, 0.0)
    advance(watched, scene, n_steps=400, largest_overlap=largest)
    assert np.array_equal(plain.position, watched.position)
    assert np.array_equal(plain.velocity, watched.velocity)
    assert 0.0 < largest[0] < scene.overlap_limit
    with pytest.raises(ValueError, match="largest_overlap"):
        advance(watched, scene, n_steps=1, largest_overlap=np.zeros(2))


def test_a_non_finite_state_ends_an_unguarded_call_early():
    scene = frictional_pipe(gravity=(0.0, 0.0, 0.0))
    state = insert_particles(scene, n_particles=5, diameter=D, density=RHO, seed=1)
    state.velocity[2, 0] = np.nan
    with pytest.raises(SimulationError, match="non-finite"):
        advance(state, scene, n_steps=5)
    state.velocity[2, 0] = np.nan
    advance(state, scene, n_steps=5, unguarded=True)
    assert not np.isfinite(state.velocity).all()
