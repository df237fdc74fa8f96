"""Fits recover known parameters: Eq. 3 at a known D, Gwyn's m = 1/2, first-order kinetics."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from attrition import fitting
from attrition.model import PLATEAU, attrited_fraction, first_order

SPANS = (1e-4, 1e-3, 1e-2, 1e-1, 1.0, 10.0)  # D * t_max


def curve(D: float, span: float, n: int = 40) -> tuple[np.ndarray, np.ndarray]:
    t = np.linspace(0.0, span / D, n)
    return t, np.asarray(attrited_fraction(t, D))


@pytest.mark.parametrize("span", SPANS)
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_noisy_D_within_three_standard_errors(span, seed):
    D = 2.5e-4
    t, w = curve(D, span)
    noise = 0.03 * w.max()
    observed = w + np.random.default_rng(seed).normal(0.0, noise, w.size)
    fit = fitting.fit_curve(t, observed, model="diffusion")
    assert fit.converged, fit.message
    assert fit.stderr["D"] > 0
    assert fit.ci_lower["D"] < fit.values["D"] < fit.ci_upper["D"]
    # the true D within the 99.7 % interval (three standard errors of a normal estimate): the
    # HC2 error of a long span rests on the few points of the rise (one of leverage 0.99 at
    # span 10), so its Student t quantile has few degrees of freedom, not three
    wide = fitting.fit_curve(t, observed, model="diffusion", confidence=0.997)
    assert wide.ci_lower["D"] < D < wide.ci_upper["D"]


@pytest.mark.parametrize("span", SPANS)
def test_weighted_fit_uses_the_given_uncertainties(span):
    """With sigma given, errors are not rescaled by chi-square: noise-free data keep them."""
    D = 1e-3
    t, w = curve(D, span)
    sigma = np.full_like(w, 0.01 * w.max())
    observed = w + np.random.default_rng(7).normal(0.0, sigma)
    weighted = fitting.fit_curve(t, observed, model="diffusion", sigma=sigma)
    assert abs(weighted.values["D"] - D) < 3 * weighted.stderr["D"]
    exact = fitting.fit_curve(t, w, model="diffusion", sigma=sigma)
    assert exact.stderr["D"] == pytest.approx(weighted.stderr["D"], rel=0.05)
    assert exact.redchi < 1e-12


@pytest.mark.parametrize("span", SPANS)
def test_noise_free_D_to_1e8(span):
    D = 6.39e-5
    t, w = curve(D, span)
    fit = fitting.fit_curve(t, w, model="diffusion")
    assert fit.converged
    assert fit.values["D"] == pytest.approx(D, rel=1e-8)


@settings(max_examples=30, deadline=None)
@given(
    log10_D=st.floats(min_value=-8, max_value=0),
    log10_span=st.floats(min_value=-4, max_value=1),
    n=st.integers(min_value=3, max_value=80),
)
def test_noise_free_D_to_1e8_for_any_D_and_span(log10_D, log10_span, n):
    D = 10.0**log10_D
    t, w = curve(D, 10.0**log10_span, n)
    # a curve whose every point after t = 0 is at the plateau (to machine precision) has no D
    assume(((w > 0) & (w < PLATEAU * (1 - 1e-12))).any())
    fit = fitting.fit_curve(t, w, model="diffusion")
    assert fit.values["D"] == pytest.approx(D, rel=1e-8)


def test_a_curve_all_at_the_plateau_gives_an_open_interval_not_a_point():
    """Every point after t = 0 at the plateau: D has no curvature there (main gave a zero-width
    'covariance' interval at an arbitrary D); the profile's upper end reaches its bound."""
    t = np.array([0.0, 5.0, 10.0])
    fit = fitting.fit_curve(t, attrited_fraction(t, 1.0), model="diffusion")
    assert fit.ci_method["D"] == "profile, reaches bound, one-sided"
    assert fit.ci_lower["D"] < 1.0 < fit.ci_upper["D"]
    assert fit.ci_upper["D"] >= 1e4 / 5.0


def test_analytic_jacobian_matches_finite_differences():
    model = fitting.make_model("diffusion")
    t = np.geomspace(1.0, 1e5, 25)
    data = np.asarray(attrited_fraction(t, 1e-4))
    weights = np.linspace(1.0, 3.0, t.size)
    params = model.make_params(log10_D=-3.7)
    analytic = model.jacobian(params, data, weights, t=t)[:, 0]
    h = 1e-6

    def residual(log10_D):
        return (data - fitting.diffusion_of_log10_D(t, log10_D)) * weights

    numeric = (residual(-3.7 + h) - residual(-3.7 - h)) / (2 * h)
    np.testing.assert_allclose(analytic, numeric, rtol=1e-6, atol=1e-9)


@pytest.mark.parametrize("D", [1e-6, 1e-3, 1.0])
def test_gwyn_fit_at_short_times_gives_m_one_half(D):
    t = np.linspace(0.0, 1e-3 / D, 50)
    fit = fitting.fit_curve(t, attrited_fraction(t, D), model="gwyn")
    assert fit.values["m"] == pytest.approx(0.5, abs=1e-3)
    assert fit.values["K"] == pytest.approx(2 * math.sqrt(D / math.pi), rel=1e-2)


def test_gwyn_fit_over_the_plateau_reports_m_below_one_half():
    t, w = curve(1e-3, 1.0, 60)
    fit = fitting.fit_curve(t, w, model="gwyn")
    assert fit.values["m"] < 0.3


def test_first_order_recovery():
    t = np.linspace(0.0, 5000.0, 30)
    fit = fitting.fit_curve(t, first_order(t, 4e-4, 0.3), model="first-order")
    assert fit.values["k"] == pytest.approx(4e-4, rel=1e-6)
    assert fit.values["w_inf"] == pytest.approx(0.3, rel=1e-6)


@pytest.mark.parametrize(("model", "n_parameters"), [("diffusion", 1), ("gwyn", 2)])
def test_too_few_points_refused(model, n_parameters):
    t, w = curve(1e-3, 0.1, n_parameters)
    with pytest.raises(
        ValueError, match=rf"too few for the {model} model.*at least {n_parameters + 1}"
    ):
        fitting.fit_curve(t, w, model=model, source="tiny.csv")
    t, w = curve(1e-3, 0.1, n_parameters + 1)
    assert fitting.fit_curve(t, w, model=model).converged


def test_too_few_points_refused_for_first_order():
    with pytest.raises(ValueError, match=r"tiny\.csv: 2 point"):
        fitting.fit_curve([0.0, 1.0], [0.0, 0.1], model="first-order", source="tiny.csv")


def test_unconverged_fit_is_stored_as_such_never_as_a_number():
    t, w = curve(1e-3, 1.0, 30)
    fit = fitting.fit_curve(t, w, model="gwyn", max_nfev=2)
    assert not fit.converged
    assert "did not converge" in fit.message
    assert all(math.isnan(v) for v in fit.values.values())
    assert all(math.isnan(v) for v in fit.stderr.values())
    assert math.isnan(fit.aic) and np.isnan(fit.best_fit).all()


def test_diffusion_fit_to_zeros_does_not_converge():
    fit = fitting.fit_curve(np.linspace(0.0, 100.0, 10), np.zeros(10), model="diffusion")
    assert not fit.converged
    assert "D ran off" in fit.message and math.isnan(fit.values["D"])


def test_fractions_above_the_plateau_are_flagged():
    t = np.linspace(0.0, 100.0, 10)
    w = np.minimum(0.01 * t, 0.8)
    fit = fitting.fit_curve(t, w, model="diffusion")
    assert any("exceed the plateau 1/2" in text for text in fit.warnings)
    assert not fitting.fit_curve(t, 0.5 * w, model="gwyn").warnings


def test_poor_curvature_uses_profile_interval():
    """A wide covariance interval (relative to the threshold) is replaced by the profile one."""
    t = np.linspace(100.0, 4000.0, 6)
    w = 0.003 * t**0.5 + np.array([0.01, -0.02, 0.015, -0.01, 0.02, -0.01])
    covariance = fitting.fit_curve(t, w, model="gwyn", profile_threshold=1e6)
    profiled = fitting.fit_curve(t, w, model="gwyn", profile_threshold=0.01)
    assert covariance.ci_method == {"K": "covariance", "m": "covariance"}
    assert profiled.ci_method == {"K": "profile", "m": "profile"}
    for name in ("K", "m"):
        assert profiled.ci_lower[name] < profiled.values[name] < profiled.ci_upper[name]
    # the profile interval of K is asymmetric, unlike the covariance one
    below = profiled.values["K"] - profiled.ci_lower["K"]
    above = profiled.ci_upper["K"] - profiled.values["K"]
    assert above > 1.5 * below


def test_profile_interval_that_reaches_a_bound_ends_there():
    t = np.array([100.0, 2000.0, 4000.0])
    w = np.array([0.05, 0.2, 0.18])
    fit = fitting.fit_curve(t, w, model="gwyn")
    assert fit.ci_method["K"] == "profile, reaches bound"
    assert fit.ci_lower["K"] == 0.0 < fit.values["K"] < fit.ci_upper["K"]


def test_interval_widens_with_the_confidence_level():
    t, w = curve(1e-3, 0.5, 20)
    observed = w + np.random.default_rng(3).normal(0, 0.01, w.size)
    narrow = fitting.fit_curve(t, observed, model="diffusion", confidence=0.68)
    wide = fitting.fit_curve(t, observed, model="diffusion", confidence=0.95)
    assert wide.ci_lower["D"] < narrow.ci_lower["D"] < narrow.ci_upper["D"] < wide.ci_upper["D"]


def test_bad_input_refused():
    with pytest.raises(ValueError, match="unknown model"):
        fitting.fit_curve([0, 1, 2], [0, 0.1, 0.2], model="power")
    with pytest.raises(ValueError, match="finite"):
        fitting.fit_curve([0, 1, np.nan], [0, 0.1, 0.2], model="gwyn")
    with pytest.raises(ValueError, match=">= 0"):
        fitting.fit_curve([-1, 1, 2], [0, 0.1, 0.2], model="gwyn")
