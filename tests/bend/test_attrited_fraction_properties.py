"""W'(t) of a bend run is non-decreasing and never exceeds 1, and the run's mass balance closes:
many particles at speeds across every Ghadiri regime strike the wall."""

import numpy as np
import pytest
from bend_scenes import DENSITY, settings, shot

from attrition.bend.fragments import attrited_fraction_series
from attrition.bend.run import run_bend_state


@pytest.fixture(scope="module")
def many():
    speeds = np.random.default_rng(5).uniform(1.0, 18.0, size=30)
    state, scene = shot(speeds, seed=3)
    return run_bend_state(state, scene, settings(duration=0.006), density=DENSITY)


def test_attrited_fraction_never_decreases_and_stays_at_most_one(many):
    w = many.attrited_fraction.values
    assert w[0] == 0.0
    assert np.all(np.diff(w) >= 0.0)
    assert np.all(w <= 1.0)
    assert w[-1] > 0  # the fast ones did attrite
    # every regime occurred, so the property was tested where it could fail
    assert float(many.chipping_events[-1]) >= 1
    assert float(many.fragmentation_events[-1]) >= 1


def test_mass_balance_of_particles_fines_and_the_tally(many):
    assert many.attrs["dem_mass_balance_error"] <= 1e-12
    assert many.attrs["tally_mass_balance_error"] <= 1e-12


def test_series_of_random_pieces_is_monotone_and_bounded():
    rng = np.random.default_rng(1)
    times = rng.uniform(0, 1, 200)
    masses = rng.uniform(0, 1, 200)
    grid = np.linspace(-0.1, 1.1, 57)
    w = attrited_fraction_series(times, masses, masses.sum(), grid)
    assert np.all(np.diff(w) >= 0) and w[0] == 0 and w[-1] == pytest.approx(1.0)
