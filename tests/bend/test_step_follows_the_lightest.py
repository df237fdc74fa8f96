"""A bend's DEM step follows its lightest particle where the guard needs it: a chipped mother
lighter than the step allows shortens the step (whole gas steps kept); otherwise nothing
changes."""

import dataclasses

import numpy as np
import pytest
from bend_scenes import DENSITY, settings, shot

from attrition.bend.state import keep_within_guard, start_run, whole_intervals
from attrition.conveying import cfd_dem
from attrition.dem import engine
from attrition.dem.scene import check_time_step, time_step_limit


def _run_near_the_limit(fraction: float):
    """Two particles shot at the wall, e = 0.06, the DEM step at ``fraction`` of the guard's
    limit for the whole particles."""
    state, scene = shot([5.0, 3.0])
    low = dataclasses.replace(scene.particles, restitution_pp=0.06, restitution_pw=0.06)
    _, limit = time_step_limit(low, float(state.particles.mass.min()))
    coupled = cfd_dem.CoupledScene(dataclasses.replace(low, time_step=fraction * limit), None)
    return start_run(state, coupled, settings(), density=DENSITY)


def test_whole_particles_keep_the_step():
    run = _run_near_the_limit(0.99)
    step = run.dem_scene.time_step
    keep_within_guard(run)
    assert run.time_steps == [step] and run.dem_scene.time_step == step


@pytest.mark.parametrize("kept", [0.97, 0.9, 0.5])
def test_a_mother_chipped_below_the_steps_mass_shortens_it(kept):
    run = _run_near_the_limit(0.99)
    particles = run.state.particles
    radius = particles.radius[0] * kept ** (1.0 / 3.0)  # a mother keeping `kept` of its mass
    engine.set_radius(particles, run.dem_scene, np.array([0]), np.array([radius]), DENSITY)
    first = run.dem_scene.time_step
    keep_within_guard(run)
    dt = run.dem_scene.time_step
    assert run.time_steps == [first, dt] and dt < first
    check_time_step(run.dem_scene, float(particles.mass.min()))  # the guard passes again
    k = run.time_steps[0] * 10 / dt  # the largest 10 dt_0 / k within the limit (no gas here)
    assert k == pytest.approx(round(k), rel=1e-12)
    _, limit = time_step_limit(run.dem_scene, float(particles.mass.min()))
    assert 10 * run.time_steps[0] / (round(k) - 1) > limit
    assert run.chunk == whole_intervals(run.chunk_seconds, run.scene)
