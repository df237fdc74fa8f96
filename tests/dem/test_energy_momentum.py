"""Invariants: an elastic frictionless periodic box keeps its energy; momentum is conserved."""

import numpy as np
from dem_helpers import RHO, D, elastic_box, frictional_pipe, total_energy

from attrition.dem import advance, diagnostics, insert_particles, run
from attrition.dem.scene import time_step_limit


def test_elastic_box_energy_stays_bounded_over_1e5_steps():
    scene = elastic_box()
    state = insert_particles(
        scene, n_particles=60, diameter=D, density=RHO, seed=3,
        velocity_spread=(0.3, 0.3, 0.3),
    )  # fmt: skip
    t_c, _ = time_step_limit(scene, float(state.mass.min()))
    assert scene.time_step < t_c / 90  # dt = t_c / 100
    record = run(state, scene, n_steps=100_000, record_every=500)
    energy = np.array([d["kinetic_energy"] + d["elastic_energy"] for d in record.diagnostics])
    contacts = np.array([d["pair_contacts"] for d in record.diagnostics])
    assert contacts.mean() > 1  # a dense box: collisions all the time
    tenth = len(energy) // 10
    drift = abs(energy[-tenth:].mean() - energy[:tenth].mean()) / energy.mean()
    assert drift < 1e-5, drift
    assert np.max(np.abs(energy - energy[0])) / energy[0] < 1e-3  # bounded at every record


def test_momentum_is_conserved_without_walls_and_gravity():
    scene = frictional_pipe(gravity=(0.0, 0.0, 0.0))
    from attrition.dem import Scene

    box = Scene(
        geometry="box", length=0.02, box_width=0.02, friction=0.3, restitution_pp=0.3,
        time_step=1e-5, gravity=(0.0, 0.0, 0.0), skin=0.5 * D,
    )  # fmt: skip
    del scene
    state = insert_particles(
        box, n_particles=80, diameter=D, density=RHO, seed=11, velocity_spread=(1.0, 1.0, 1.0)
    )
    p0 = np.array([diagnostics(state, box)[f"momentum_{a}"] for a in "xyz"])
    scale = float(np.sum(state.mass[:, None] * np.abs(state.velocity)))
    hits = 0
    for _ in range(20):
        advance(state, box, n_steps=250)
        hits += diagnostics(state, box)["pair_contacts"]
    p1 = np.array([diagnostics(state, box)[f"momentum_{a}"] for a in "xyz"])
    assert hits > 0
    assert np.max(np.abs(p1 - p0)) < 1e-13 * scale


def test_energy_only_decreases_with_dissipation(pipe_state):
    scene, state = pipe_state
    gravity_free = type(scene)(**{**scene.__dict__, "gravity": (0.0, 0.0, 0.0)})
    e0 = total_energy(state, gravity_free)
    advance(state, gravity_free, n_steps=3000)
    assert total_energy(state, gravity_free) < e0
