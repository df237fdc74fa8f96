"""Eqs. 19-20 applied to single impacts: thresholds, sizes, and mass conservation to 1e-12."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from attrition.bend import breakage

PAPER = breakage.GhadiriParameters()
D0, RHO = 2.8e-3, 1000.0  # the paper's particles; density as in the DEM benchmark scene


def mass_balance(outcome, diameter=D0, density=RHO):
    """(mother after + every piece) / mother before - 1, from the sizes alone."""
    before = breakage.sphere_mass(diameter, density)
    after = (
        breakage.sphere_mass(outcome.mother_diameter, density)
        + outcome.piece_count * breakage.sphere_mass(outcome.piece_diameter, density)
        + breakage.sphere_mass(outcome.remainder_diameter, density)
    )
    return after / before - 1


def test_below_chipping_speed_nothing_happens():
    outcome = breakage.impact_outcome(D0, RHO, 3.0, PAPER)
    assert outcome.mode == breakage.NONE
    assert outcome.mother_diameter == D0
    assert outcome.attrited_mass == 0.0
    assert outcome.piece_count == 0


def test_chipping_at_5_m_s_gives_one_chip_of_eq19_size():
    outcome = breakage.impact_outcome(D0, RHO, 5.0, PAPER)
    expected = (2e-4 * RHO * 5.0**2 * D0**4) ** (1 / 3)  # Eq. 19 by hand
    assert outcome.mode == breakage.CHIP
    assert outcome.piece_count == 1
    assert outcome.piece_diameter == pytest.approx(expected, rel=1e-14)
    assert outcome.attrited_mass == pytest.approx(breakage.sphere_mass(expected, RHO), rel=1e-12)
    assert abs(mass_balance(outcome)) < 1e-12


def test_fragmentation_at_14_m_s_gives_eq20_pieces():
    outcome = breakage.impact_outcome(D0, RHO, 14.0, PAPER)
    expected = D0 * np.sqrt(2e-4 * RHO * 14.0**2 * D0)  # from 2 ln(d_s/d_so) = ln(c rho v^2 d_so)
    assert outcome.mode == breakage.FRAGMENT
    assert outcome.mother_diameter == 0.0
    assert outcome.piece_diameter == pytest.approx(expected, rel=1e-14)
    assert outcome.piece_count == int(np.floor((D0 / expected) ** 3))
    assert 0 < outcome.remainder_diameter < expected
    assert outcome.attrited_mass == pytest.approx(breakage.sphere_mass(D0, RHO), rel=1e-12)
    assert abs(mass_balance(outcome)) < 1e-12


def test_thresholds_are_inclusive_at_4_and_13():
    modes = breakage.breakage_mode([3.999, 4.0, 12.999, 13.0], PAPER)
    assert list(modes) == [breakage.NONE, breakage.CHIP, breakage.CHIP, breakage.FRAGMENT]


@given(
    speed=st.floats(0, 60),
    diameter=st.floats(1e-5, 5e-3),
    density=st.floats(100, 5000),
)
def test_mass_conserved_for_any_impact(speed, diameter, density):
    outcome = breakage.impact_outcome(diameter, density, speed, PAPER)
    assert abs(mass_balance(outcome, diameter, density)) < 1e-12
    assert 0 <= outcome.attrited_mass <= breakage.sphere_mass(diameter, density) * (1 + 1e-12)
    assert outcome.piece_diameter <= diameter


def test_oversized_pieces_are_capped_and_flagged():
    fast = breakage.impact_outcome(D0, RHO, 50.0, PAPER)  # Eq. 20 gives d_s > d_so above 42 m/s
    assert bool(fast.capped)
    assert fast.piece_diameter == D0
    assert fast.piece_count == 1


def test_vectorised_over_impacts():
    speeds = np.array([1.0, 6.0, 20.0])
    outcome = breakage.impact_outcome(np.full(3, D0), RHO, speeds, PAPER)
    assert list(outcome.mode) == [0, 1, 2]
    assert np.all(np.abs(mass_balance(outcome)) < 1e-12)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"chipping_speed": -1.0}, "chipping_speed"),
        ({"fragmentation_speed": 3.0}, "fragmentation_speed"),
        ({"coefficient": float("nan")}, "coefficient"),
    ],
)
def test_bad_parameters_are_named(kwargs, name):
    with pytest.raises(ValueError, match=name):
        breakage.GhadiriParameters(**kwargs)


def test_bad_impact_values_are_named():
    with pytest.raises(ValueError, match="speed"):
        breakage.impact_outcome(D0, RHO, -1.0, PAPER)
    with pytest.raises(ValueError, match="diameter"):
        breakage.impact_outcome(0.0, RHO, 5.0, PAPER)
