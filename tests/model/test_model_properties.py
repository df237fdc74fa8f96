"""Property tests of W'(t), W(x, t) and the comparison models: bounds, monotonicity, invariants."""

import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

from attrition import model

pytestmark = pytest.mark.filterwarnings("error::RuntimeWarning")  # no overflow, no 0/0, anywhere

positive_tau = st.floats(min_value=1e-300, max_value=1e300, allow_nan=False)
diffusivity = st.floats(min_value=1e-300, max_value=1e300, allow_nan=False)
time = st.floats(min_value=0, max_value=1e300, allow_nan=False)


@given(t=time, D=diffusivity)
def test_bounds(t, D):
    value = model.attrited_fraction(t, D)
    assert 0.0 <= value <= 0.5


@given(tau=st.lists(positive_tau, min_size=2, max_size=30))
def test_non_decreasing_in_time(tau):
    ordered = np.sort(np.array(tau))
    assert np.all(np.diff(model.attrited_fraction(ordered, 1.0)) >= 0)


@given(t=st.floats(1e-150, 1e150), D=st.floats(1e-150, 1e150))
def test_depends_on_D_t_only(t, D):
    assert model.attrited_fraction(t, D) == pytest.approx(
        model.attrited_fraction(D * t, 1.0), rel=1e-13
    )


@given(tau=st.floats(1e-12, 40.0))  # beyond, the rate is below 1e-160 and returned as 0
def test_rate_is_positive_and_d_dD_is_t_times_rate(tau):
    D = 0.37
    t = tau / D
    rate = model.attrition_rate(t, D)
    assert rate > 0
    assert model.d_attrited_fraction_d_D(t, D) == pytest.approx(t * rate / D, rel=1e-12)


@pytest.mark.parametrize("tau", [1e-10, 1e-4, 0.03, 0.099, 0.1, 0.5, 2.0])
def test_derivative_matches_central_difference(tau):
    h = 1e-5 * tau
    difference = (
        model.attrited_fraction_of_tau(tau + h) - model.attrited_fraction_of_tau(tau - h)
    ) / (2 * h)
    assert model.attrition_rate(tau, 1.0) == pytest.approx(difference, rel=1e-6)


def test_finite_and_warning_free_at_the_extremes():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        cases = {
            "t = 0": (0.0, 1.0),
            "t = inf": (np.inf, 1.0),
            "D = 1e300": (1.0, 1e300),
            "D = 1e300, t = 1e300": (1e300, 1e300),
            "D = 0": (1.0, 0.0),
            "D = 0, t = inf": (np.inf, 0.0),
            "D t = 1e306 (finite, near the largest float)": (1e6, 1e300),
        }
        for label, (t, D) in cases.items():
            w = model.attrited_fraction(t, D)
            sensitivity = model.d_attrited_fraction_d_D(t, D)
            rate = model.attrition_rate(t, D)
            assert np.isfinite(w), label
            assert not np.isnan(sensitivity), label
            assert not np.isnan(rate), label
        assert model.attrited_fraction(0.0, 1.0) == 0.0
        assert model.attrited_fraction(np.inf, 1.0) == 0.5
        assert model.attrited_fraction(1.0, 1e300) == 0.5
        assert model.attrition_rate(0.0, 1.0) == np.inf  # the infinite initial rate
        assert model.d_attrited_fraction_d_D(0.0, 1.0) == 0.0


@settings(max_examples=30, deadline=None)
@given(tau=st.floats(1e-6, 10.0))
def test_eq2_integrated_over_x_equals_eq3(tau):
    width = min(1.0, 20 * np.sqrt(tau))  # the profile lives in a layer of width ~ sqrt(tau)
    integral = quad(
        lambda x: model.weight_fraction(x, tau, 1.0),
        1 - width,
        1,
        epsabs=0,
        epsrel=1e-13,
        limit=200,
    )[0]
    assert integral == pytest.approx(model.attrited_fraction(tau, 1.0), rel=1e-11, abs=1e-300)


@given(tau=st.floats(1e-12, 1e3), x=st.lists(st.floats(0, 1), min_size=2, max_size=20))
def test_weight_fraction_bounded_and_increasing_in_size(tau, x):
    sizes = np.sort(np.array(x))
    w = model.weight_fraction(sizes, tau, 1.0)
    assert np.all((w >= 0) & (w <= 1 + 1e-15))
    assert np.all(np.diff(w) >= -1e-15)


def test_weight_fraction_boundary_and_initial_conditions():
    assert model.weight_fraction(0.0, 0.3, 1.0) == 0.0
    assert model.weight_fraction(1.0, 0.3, 1.0) == pytest.approx(1.0, abs=1e-15)
    assert model.weight_fraction(1.0, 1e-6, 1.0) == pytest.approx(1.0, abs=1e-15)
    assert np.all(model.weight_fraction(np.array([0.0, 0.5, 0.99]), 0.0, 1.0) == 0.0)
    assert model.weight_fraction(0.3, np.inf, 1.0) == pytest.approx(0.3, rel=1e-15)


@pytest.mark.parametrize("tau", [1e-3, 0.05, 0.1, 0.4])
def test_weight_fraction_branches_solve_eq1(tau):
    """W_t = W_xx by finite differences at interior points, on either side of the switch."""
    x = np.linspace(0.2, 0.95, 7)
    h, k = 1e-4, 1e-4 * tau
    w_t = (model.weight_fraction(x, tau + k, 1.0) - model.weight_fraction(x, tau - k, 1.0)) / (
        2 * k
    )
    w_xx = (
        model.weight_fraction(x + h, tau, 1.0)
        - 2 * model.weight_fraction(x, tau, 1.0)
        + model.weight_fraction(x - h, tau, 1.0)
    ) / h**2
    assert w_t == pytest.approx(w_xx, rel=1e-4, abs=1e-6)


@given(t=st.floats(0, 1e6), K=st.floats(0, 10), m=st.floats(0.01, 3))
def test_gwyn_is_a_power_law(t, K, m):
    assert model.gwyn(t, K, m) == pytest.approx(K * t**m)


def test_gwyn_grows_without_bound_but_diffusion_does_not():
    K = 2 / np.sqrt(np.pi)  # the short-time Gwyn law of Eq. 3 with D = 1
    assert model.gwyn(1.0, K, 0.5) > model.attrited_fraction(1.0, 1.0)
    assert model.gwyn(100.0, K, 0.5) > 1.0


@given(t=st.floats(0, 1e6), k=st.floats(0, 10))
def test_first_order_bounded_by_its_plateau(t, k):
    value = model.first_order(t, k, 0.8)
    assert 0 <= value <= 0.8
    assert model.first_order(t, k) == pytest.approx(1 - np.exp(-k * t), abs=1e-15)
