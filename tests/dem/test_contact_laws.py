"""The contact laws of Eqs. 6-9 alone: damping from restitution, contact time, sub-step window."""

import dataclasses
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from attrition.dem.contact import (
    CONTACT_CHOICES,
    PAPER_CONTACT,
    check_contact_choices,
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
    f, xi_new, sliding = tangential_force(xi, v_t, 1.0, 2.0, 100.0, 0.0, 0.3, 0.05, False)
    assert sliding
    assert math.hypot(*f) == pytest.approx(0.3 * 2.0 + 0.05)
    assert xi_new[0] == pytest.approx(-f[0] / 100.0)
    f, xi_same, sliding = tangential_force(
        (1e-4, 0.0, 0.0), v_t, 1.0, 2.0, 100.0, 0.0, 0.3, 0.0, False
    )
    assert not sliding and f[0] == pytest.approx(-0.01) and xi_same == (1e-4, 0.0, 0.0)


_vec = st.tuples(*[st.floats(-1e-2, 1e-2)] * 3)
_vel = st.tuples(*[st.floats(-5.0, 5.0)] * 3)


@settings(deadline=None)
@given(xi=_vec, v_t=_vel, normal=st.floats(-5.0, 5.0), eta=st.floats(0.0, 0.05))
def test_both_sliding_forces_respect_the_bound_and_agree_without_damping(xi, v_t, normal, eta):
    """Sliding, either way the force is the bound; ``spring`` caps the spring alone (its force
    with the dashpot may exceed the bound only while sticking), and without a dashpot the two
    are the same law."""
    k, mu = 100.0, 0.3
    bound = mu * abs(normal)
    tiny = 1e-100  # squares of forces below ~1e-154 N underflow: nothing to compare there
    f1, _, _ = tangential_force(xi, v_t, 1.0, normal, k, eta, mu, 0.0, False)
    f2, xi2, s2 = tangential_force(xi, v_t, 1.0, normal, k, eta, mu, 0.0, True)
    assert math.hypot(*f1) <= bound * (1 + 1e-12) + tiny
    if s2:
        assert math.hypot(*f2) == pytest.approx(bound, rel=1e-12, abs=tiny)
        assert xi2 == pytest.approx(tuple(-b / k for b in f2), rel=1e-12, abs=tiny)
    else:
        assert math.hypot(*(-k * x for x in xi)) <= bound * (1 + 1e-12) + tiny
    g1, _, _ = tangential_force(xi, v_t, 1.0, normal, k, 0.0, mu, 0.0, False)
    g2, _, _ = tangential_force(xi, v_t, 1.0, normal, k, 0.0, mu, 0.0, True)
    assert g1 == pytest.approx(g2, rel=1e-12, abs=tiny)


def test_the_default_contact_law_is_the_papers_and_a_bad_choice_is_refused():
    from attrition.dem.scene import Scene

    for name, allowed in CONTACT_CHOICES.items():
        assert getattr(PAPER_CONTACT, name) == allowed[0]
    # the paper's law passes no flags: the kernels compile the choices out
    assert Scene().contact_array() is None
    assert (
        Scene(
            contact=dataclasses.replace(PAPER_CONTACT, lever_arm="less_half_overlap")
        ).contact_array()
        is not None
    )
    with pytest.raises(ValueError, match="coulomb_normal"):
        check_contact_choices(dataclasses.replace(PAPER_CONTACT, coulomb_normal="spring"))
