"""The contact laws of Eqs. 6-9 alone: damping from restitution, contact time, sub-step window."""

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from attrition.dem.contact import (
    contact_time,
    damping_from_restitution,
    restitution_from_damping,
    tangential_force,
    window_overlap,
)


@settings(deadline=None)
@given(e=st.floats(0.01, 1.0), m=st.floats(1e-6, 1.0), k=st.floats(1.0, 1e6))
def test_damping_gives_back_the_requested_restitution(e, m, k):
    eta = damping_from_restitution(e, m, k)
    assert restitution_from_damping(eta, m, k) == pytest.approx(e, rel=1e-10)


def test_contact_time_of_an_undamped_spring_is_half_its_period():
    assert contact_time(4.0, 1.0) == pytest.approx(math.pi / 2.0)


@pytest.mark.parametrize(
    ("e", "m", "k", "name"),
    [(0.0, 1.0, 1.0, "coefficient of restitution"), (1.5, 1.0, 1.0, "coefficient"),
     (0.5, -1.0, 1.0, "effective mass"), (0.5, 1.0, 0.0, "stiffness")],
)  # fmt: skip
def test_bad_damping_input_is_refused(e, m, k, name):
    with pytest.raises(ValueError, match=name):
        damping_from_restitution(e, m, k)


def test_overdamped_contact_has_no_contact_time():
    with pytest.raises(ValueError, match="overdamped"):
        contact_time(1.0, 1.0, eta=3.0)


@settings(deadline=None)
@given(delta=st.floats(-1e-3, 1e-3), rate=st.floats(-10.0, 10.0), dt=st.floats(1e-7, 1e-4))
def test_window_overlap_is_the_mean_positive_part_of_the_linear_overlap(delta, rate, dt):
    d_eff, w = window_overlap(delta, rate, dt)
    # midpoint quadrature of max(delta + rate s, 0) over s in [-dt/2, dt/2]
    n = 2000
    samples = [delta + rate * dt * ((j + 0.5) / n - 0.5) for j in range(n)]
    mean_pos = sum(max(x, 0.0) for x in samples) / n
    frac = sum(x > 0.0 for x in samples) / n
    scale = abs(rate) * dt + abs(delta) + 1e-30
    assert d_eff == pytest.approx(mean_pos, abs=2e-3 * scale)
    assert w == pytest.approx(frac, abs=2e-3)
    assert 0.0 <= w <= 1.0 and d_eff >= 0.0


def test_window_is_the_plain_law_away_from_onset():
    assert window_overlap(1e-4, 1.0, 1e-5) == (1e-4, 1.0)
    assert window_overlap(-1e-4, 1.0, 1e-5) == (0.0, 0.0)


def test_coulomb_bound_caps_the_tangential_force_and_resets_the_spring():
    xi = (1e-2, 0.0, 0.0)
    v_t = (0.0, 0.0, 0.0)
    f, xi_new, sliding = tangential_force(xi, v_t, 1.0, 2.0, 100.0, 0.0, 0.3, 0.05)
    assert sliding
    assert math.hypot(*f) == pytest.approx(0.3 * 2.0 + 0.05)
    assert xi_new[0] == pytest.approx(-f[0] / 100.0)
    f, xi_same, sliding = tangential_force((1e-4, 0.0, 0.0), v_t, 1.0, 2.0, 100.0, 0.0, 0.3, 0.0)
    assert not sliding and f[0] == pytest.approx(-0.01) and xi_same == (1e-4, 0.0, 0.0)
