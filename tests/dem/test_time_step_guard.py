"""The time-step guard: a tenth of the contact time for stability, and |ln e| dt / t_c <= 0.07
for the restitution's accuracy, which binds at low e; and the step a run takes where the
configured one is refused."""

import math

import numpy as np
import pytest
from dem_helpers import RHO, D, frictional_pipe
from hypothesis import given, settings
from hypothesis import strategies as st

from attrition.dem import TimeStepError, accepted_time_step, advance, insert_particles
from attrition.dem.contact import contact_time, damping_from_restitution
from attrition.dem.scene import RESTITUTION_DECAY_LIMIT, STABILITY_FRACTION, time_step_limit


def _pair_contact_time(e: float, mass: float, k: float) -> float:
    m_eff = 0.5 * mass
    return contact_time(k, m_eff, damping_from_restitution(e, m_eff, k))


@pytest.mark.parametrize("e", [0.01, 0.06, 0.3, 0.45, 0.6, 0.9, 1.0])
def test_the_limit_is_the_pairs_contact_time_times_the_lesser_fraction(e):
    scene = frictional_pipe(restitution_pp=e, restitution_pw=e)
    mass = RHO * math.pi / 6.0 * D**3
    t_c, limit = time_step_limit(scene, mass)
    assert t_c == pytest.approx(_pair_contact_time(e, mass, scene.stiffness_normal), rel=1e-12)
    decay = abs(math.log(e))
    fraction = STABILITY_FRACTION if decay == 0 else min(0.1, RESTITUTION_DECAY_LIMIT / decay)
    assert limit == pytest.approx(fraction * t_c, rel=1e-12)
    assert (limit < 0.1 * t_c) == (e < math.exp(-RESTITUTION_DECAY_LIMIT / 0.1))


def test_a_low_restitution_is_refused_at_a_tenth_of_the_contact_time_and_runs_below_the_limit():
    probe = frictional_pipe(restitution_pp=0.06, restitution_pw=0.06, gravity=(0.0, 0.0, 0.0))
    state = insert_particles(probe, n_particles=5, diameter=D, density=RHO, seed=1)
    t_c, limit = time_step_limit(probe, float(state.mass.min()))
    assert limit < 0.3 * t_c / 10  # 0.07 / |ln 0.06| = 0.025
    for step in (0.1 * t_c, 1.01 * limit):
        scene = frictional_pipe(restitution_pp=0.06, restitution_pw=0.06, time_step=step)
        with pytest.raises(TimeStepError, match="exceeds the limit"):
            advance(state, scene, n_steps=1)
    scene = frictional_pipe(restitution_pp=0.06, restitution_pw=0.06, time_step=0.99 * limit)
    advance(state, scene, n_steps=10)
    assert state.step == 10


def test_a_single_particle_is_held_to_its_wall_contact_only():
    """No pair can touch: the wall's contact time (reduced mass m, longer) sets the limit."""
    scene = frictional_pipe(restitution_pp=0.06, restitution_pw=0.06)
    mass = RHO * math.pi / 6.0 * D**3
    _, with_pairs = time_step_limit(scene, mass)
    _, alone = time_step_limit(scene, mass, pairs=False)
    assert alone == pytest.approx(math.sqrt(2.0) * with_pairs, rel=1e-12)


@settings(max_examples=200, deadline=None)
@given(
    time_step=st.floats(1e-7, 1e-3),
    ratio=st.floats(1e-3, 3.0),
    unit=st.integers(1, 20),
)
def test_the_accepted_step_is_the_largest_whole_fraction_of_the_unit_within_the_limit(
    time_step, ratio, unit
):
    limit = ratio * time_step
    step = accepted_time_step(time_step, limit, unit_steps=unit)
    if limit >= time_step:
        assert step == time_step
        return
    k = unit * time_step / step
    assert k == pytest.approx(round(k), rel=1e-12) and round(k) > unit
    assert step <= limit * (1.0 + 1e-12)
    assert unit * time_step / (round(k) - 1) > limit  # the next larger step is refused
    intervals = np.arange(1, 50) * unit * time_step  # whole tens of configured steps ...
    steps = intervals / step
    assert np.allclose(steps, np.round(steps), rtol=1e-9)  # ... are whole numbers of steps


def test_a_particle_that_would_cross_a_radius_in_one_step_is_refused():
    """Two particles closing at 2 v can pass through each other within one step once
    v dt > 1.125 r (the overlap atlas: 2.25 radii per step); the guard refuses v dt > r."""
    scene = frictional_pipe(gravity=(0.0, 0.0, 0.0))
    state = insert_particles(scene, n_particles=5, diameter=D, density=RHO, seed=1)
    radius = 0.5 * D
    state.velocity[2] = (0.0, 0.0, 1.01 * radius / scene.time_step)
    with pytest.raises(TimeStepError, match="radii of the smallest"):
        advance(state, scene, n_steps=1)
    state.velocity[2] = (0.0, 0.0, 0.99 * radius / scene.time_step)
    advance(state, scene, n_steps=1)
    assert state.step == 1
