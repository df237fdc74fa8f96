"""Oblique impact on a wall with Coulomb friction (the rule under Eq. 9) and rotation (Eq. 5)."""

import pytest

from attrition.dem.verification import oblique_impact

MU = 0.3
E = 0.3


def test_sliding_impact_changes_surface_velocity_by_the_analytic_amount():
    v_n = 1.0
    result = oblique_impact(E, friction=MU, normal_speed=v_n, tangential_speed=5.0)
    expected = 3.5 * MU * (1.0 + E) * v_n  # 7/2 mu (1 + e) v_n, solid sphere
    assert result.tangential_surface_change == pytest.approx(expected, rel=5e-3)
    assert result.max_friction_ratio == pytest.approx(1.0, rel=1e-9)  # it slid
    assert result.restitution == pytest.approx(E, rel=5e-3)  # friction leaves e alone


def test_impact_below_the_sliding_threshold_sticks():
    threshold = 3.5 * MU * (1.0 + E) * 1.0
    result = oblique_impact(E, friction=MU, normal_speed=1.0, tangential_speed=0.05 * threshold)
    assert result.max_friction_ratio < 1.0  # the Coulomb bound was never reached
    assert abs(result.tangential_surface_change) < threshold
