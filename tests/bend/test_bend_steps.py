"""The bend's step functions alone, on hand-made runs: a recorded row, an impact step, removal."""

import numpy as np
import pytest
from bend_scenes import DENSITY, DIAMETER, settings, shot

from attrition.bend import breakage
from attrition.bend.state import apply_impacts, record_row, remove_lost, start_run


def hand_made_run(speeds=(0.0, 0.0, 0.0), **options):
    state, scene = shot(list(speeds))
    return start_run(state, scene, settings(**options), density=DENSITY)


def impacts(particle, speed, wall=2, time=1e-4, partner=-1):
    """A log of the engine's form (:meth:`attrition.dem.engine.ImpactLog.arrays`)."""
    n = len(particle)
    return {
        "time": np.full(n, time),
        "particle": np.asarray(particle, np.int64),
        "wall": np.full(n, wall, np.int8),
        "speed": np.asarray(speed, float),
        "partner": np.full(n, partner, np.int64),
    }


def test_a_recorded_row_holds_the_state_and_restarts_the_counters():
    run = hand_made_run()
    run.hot, run.counted = 2, 5
    run.state.particles.velocity[:, 2] = [1.0, 2.0, 3.0]
    record_row(run)
    rows = run.rows
    assert rows["time"] == [0.0]
    assert rows["particles"] == [3]
    assert rows["impacts_counted"] == [5] and rows["impacts_above_chipping"] == [2]
    assert rows["solids_velocity"][0] == pytest.approx(2.0)  # equal masses
    assert rows["particle_mass"][0] == pytest.approx(run.state.particles.mass.sum())
    assert rows["particles_near_wall"] == [3]  # all within 0.05 m of the wall of a 0.05 m pipe
    assert run.hot == 0 and run.counted == 0
    record_row(run)
    assert rows["impacts_counted"] == [5, 0] and len(rows["time"]) == 2


def test_an_impact_step_chips_one_fragments_another_and_ignores_slow_ones():
    run = hand_made_run()
    got = impacts([0, 1, 2], [6.0, 14.0, 2.0])  # chip (4-13 m/s), fragment (>= 13), nothing
    keep, new_pieces = apply_impacts(run, got)
    assert new_pieces is None  # fines by default
    assert run.counted == 3 and run.hot == 2
    # particle 0 is smaller by its chip (Eq. 19), in the tally and in the DEM
    chip = breakage.chip_diameter(DENSITY, 6.0, DIAMETER, run.tally.parameters.coefficient)
    d0 = run.tally.diameter[0]
    assert d0 < DIAMETER
    assert breakage.sphere_mass(d0, DENSITY) + breakage.sphere_mass(chip, DENSITY) == (
        pytest.approx(breakage.sphere_mass(DIAMETER, DENSITY), rel=1e-12)
    )
    assert run.state.particles.radius[0] == pytest.approx(0.5 * d0)
    # particle 1 fragmented (Eq. 20): it is to be removed; particle 2 untouched
    assert list(keep) == [True, False, True]
    assert run.state.particles.radius[2] == 0.5 * DIAMETER
    remove_lost(run, keep)
    assert run.state.particles.n_particles == 2
    assert run.state.drag.shape == (2, 3)


def test_impacts_on_uncounted_targets_change_nothing():
    run = hand_made_run(impacts="top_wall")
    keep, _ = apply_impacts(run, impacts([0], [14.0], wall=0))  # the pipe's cylinder
    assert keep is None and run.counted == 0 and run.hot == 0
    assert len(run.tally.time) == 0


def test_particles_below_the_inlet_are_taken_out_and_counted():
    run = hand_made_run()
    run.state.particles.position[1, 2] = -3.0 * DIAMETER
    mass = float(run.state.particles.mass[1])
    remove_lost(run, None)
    assert run.state.particles.n_particles == 2
    assert run.left_inlet == 1 and run.left_inlet_mass == mass
