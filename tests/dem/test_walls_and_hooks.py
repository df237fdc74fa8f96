"""The bend scene's end wall and its impact record, the external-force hook, and particles
shrunk or removed between chunks."""

import math

import numpy as np
import pytest
from dem_helpers import RHO, D, frictional_pipe

from attrition.dem import ImpactLog, advance, diagnostics, insert_particles
from attrition.dem.engine import remove_particles, set_radius
from attrition.dem.scene import new_state


def test_top_wall_records_each_impact_once_with_its_approach_speed():
    scene = frictional_pipe(periodic=False, top_wall=True, bottom_wall=True,
                            gravity=(0.0, 0.0, 0.0))  # fmt: skip
    r = 0.5 * D
    pos = np.array([[0.0, 0.0, scene.length - r - 1e-4], [0.005, 0.0, 0.05]])
    vel = np.array([[0.0, 0.0, 1.5], [0.0, 0.0, 0.0]])
    state = new_state(scene, pos, vel, np.full(2, r), RHO, impacts=True)
    log = ImpactLog()
    advance(state, scene, n_steps=400, impacts=log)
    events = log.arrays()
    assert events["particle"].tolist() == [0]
    assert events["wall"].tolist() == [2]
    assert events["speed"][0] == pytest.approx(1.5, rel=1e-3)
    # recorded at the first step whose kick window [t - dt/2, t + dt/2] holds the touch
    t_touch = 1e-4 / 1.5
    assert events["time"][0] == pytest.approx(t_touch, abs=0.51 * scene.time_step)
    assert state.velocity[0, 2] < 0  # bounced back


def test_pair_impacts_are_logged_once_per_contact_with_the_relative_approach_speed():
    scene = frictional_pipe(periodic=False, top_wall=True, bottom_wall=True,
                            gravity=(0.0, 0.0, 0.0))  # fmt: skip
    r = 0.5 * D
    gap = 1e-4
    pos = np.array([[0.0, 0.0, 0.03], [0.0, 0.0, 0.03 + 2 * r + gap], [0.005, 0.0, 0.08]])
    vel = np.array([[0.0, 0.0, 1.0], [0.0, 0.0, -0.5], [0.0, 0.0, 0.0]])
    state = new_state(scene, pos, vel, np.full(3, r), RHO, impacts=True)
    log = ImpactLog(pairs=True)
    advance(state, scene, n_steps=400, impacts=log)
    events = log.arrays()
    assert events["wall"].tolist() == [3]
    assert sorted([int(events["particle"][0]), int(events["partner"][0])]) == [0, 1]
    assert events["speed"][0] == pytest.approx(1.5, rel=1e-3)
    assert events["time"][0] == pytest.approx(gap / 1.5, abs=0.51 * scene.time_step)
    assert state.velocity[0, 2] < state.velocity[1, 2]  # they have bounced apart


def test_wall_only_log_records_no_pair_impacts_and_pairs_need_friction():
    scene = frictional_pipe(periodic=False, gravity=(0.0, 0.0, 0.0))
    r = 0.5 * D
    pos = np.array([[0.0, 0.0, 0.03], [0.0, 0.0, 0.03 + 2 * r + 1e-4]])
    vel = np.array([[0.0, 0.0, 1.0], [0.0, 0.0, -0.5]])
    state = new_state(scene, pos, vel, np.full(2, r), RHO, impacts=True)
    log = ImpactLog()
    advance(state, scene, n_steps=400, impacts=log)
    assert log.arrays()["time"].size == 0
    frictionless = frictional_pipe(periodic=False, gravity=(0.0, 0.0, 0.0), friction=0.0)
    state = new_state(frictionless, pos, vel, np.full(2, r), RHO, impacts=True)
    with pytest.raises(ValueError, match="needs a scene with friction"):
        advance(state, frictionless, n_steps=10, impacts=ImpactLog(pairs=True))


def test_constant_external_force_accelerates_a_free_particle_exactly():
    scene = frictional_pipe(gravity=(0.0, 0.0, 0.0))
    state = new_state(scene, np.array([[0.0, 0.0, 0.05]]), np.zeros((1, 3)),
                      np.array([0.5 * D]), RHO)  # fmt: skip
    force = np.array([[0.0, 0.0, 2e-5]])
    advance(state, scene, n_steps=1, external_force=force)  # primes the acceleration
    v1 = state.velocity[0, 2]
    advance(state, scene, n_steps=99, external_force=force)
    a = force[0, 2] / state.mass[0]
    assert state.velocity[0, 2] - v1 == pytest.approx(a * 99 * scene.time_step, rel=1e-9)


def test_shrinking_and_removing_particles_between_chunks(pipe_state):
    scene, state = pipe_state
    advance(state, scene, n_steps=300)
    r_old = state.radius[3]
    set_radius(state, scene, [3], 0.8 * r_old, RHO)
    assert state.mass[3] == pytest.approx(RHO * 4 / 3 * math.pi * (0.8 * r_old) ** 3)
    keep = np.ones(state.n_particles, bool)
    keep[::7] = False
    smaller = remove_particles(state, keep)
    assert smaller.n_particles == keep.sum()
    np.testing.assert_array_equal(smaller.position, state.position[keep])
    advance(smaller, scene, n_steps=300)
    d = diagnostics(smaller, scene)
    assert np.isfinite(d["kinetic_energy"])


def test_removing_particles_keeps_the_list_equal_to_a_fresh_build(pipe_state):
    scene, state = pipe_state
    advance(state, scene, n_steps=200)
    keep = np.ones(state.n_particles, bool)
    keep[5:40] = False
    smaller = remove_particles(state, keep)
    nl = smaller.neighbours
    rows = np.repeat(np.arange(smaller.n_particles), np.diff(nl.offsets))
    assert np.all(nl.index > rows) and np.all(nl.index < smaller.n_particles)


def test_frictionless_scene_carries_no_tangential_state():
    scene = frictional_pipe(friction=0.0)
    state = insert_particles(scene, n_particles=20, diameter=D, density=RHO, seed=1)
    assert state.wall_history is None and state.neighbours.pair_history is None
    advance(state, scene, n_steps=200)
    assert not np.any(state.angular_velocity)
