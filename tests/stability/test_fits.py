"""The fits atlas and what it rests on: the shared profile interval, the sandwich standard errors
(HC2, HC3) and their degrees of freedom, the outlier test and the bisquare M-estimate, each
against what is known exactly for a straight line through 0."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from matplotlib.figure import Figure
from scipy import stats

from attrition import fitting
from attrition.figures.stability import fits as fits_figure
from attrition.fitting import intervals
from attrition.model import attrited_fraction
from attrition.stability import fits


def line(seed: int, n: int, scale: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """y = 2 x + noise (noise growing with x when ``scale`` > 1), x in [1, 3]."""
    x = np.linspace(1.0, 3.0, n)
    noise = np.random.default_rng(seed).standard_normal(n) * 0.1 * x**scale
    return x, 2.0 * x + noise


def slope(x: np.ndarray, y: np.ndarray) -> float:
    return float(x @ y / (x @ x))


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 10_000), n=st.integers(4, 40), confidence=st.floats(0.5, 0.99))
def test_profile_interval_of_a_straight_line_is_its_t_interval(seed, n, confidence):
    """For a model linear in its parameter the F-test profile is exactly the Student t
    interval of the covariance: the shared profile function must reproduce it."""
    x, y = line(seed, n)
    best = slope(x, y)
    chisqr = float(np.sum((y - best * x) ** 2))
    se = math.sqrt(chisqr / (n - 1) / float(x @ x))
    low, high, method = intervals.profile_interval(
        lambda v: float(np.sum((y - v * x) ** 2)), best, chisqr, n, confidence, (-1e3, 1e3), se
    )
    half = float(stats.t.ppf(0.5 + confidence / 2, n - 1)) * se
    assert method == "profile"
    assert low == pytest.approx(best - half, rel=1e-8)
    assert high == pytest.approx(best + half, rel=1e-8)


def test_profile_interval_ends_at_a_bound_it_reaches():
    x, y = line(3, 6)
    best = slope(x, y)
    chisqr = float(np.sum((y - best * x) ** 2))
    low, high, method = intervals.profile_interval(
        lambda v: float(np.sum((y - v * x) ** 2)), best, chisqr, 6, 0.95, (best - 1e-6, 1e3), 0.1
    )
    assert method == "profile, reaches bound, one-sided"
    assert low == best - 1e-6 and high > best
    # the open side makes the other end the one-sided bound: nearer than the two-sided one
    two_sided = intervals.profile_interval(
        lambda v: float(np.sum((y - v * x) ** 2)), best, chisqr, 6, 0.95, (-1e3, 1e3), 0.1
    )
    assert best < high < two_sided[1]


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_sandwich_variance_is_the_sum_of_the_leave_one_out_shifts(seed):
    """HC3 is exactly sum_i (b_(i) - b)^2 for a linear model (b_(i): fitted without point i)."""
    x, y = line(seed, 12, scale=2.0)
    best = slope(x, y)
    shifts = [slope(np.delete(x, i), np.delete(y, i)) - best for i in range(x.size)]
    hc3 = intervals.sandwich_stderr(y - best * x, x[:, np.newaxis], "HC3")[0]
    assert hc3**2 == pytest.approx(np.sum(np.square(shifts)), rel=1e-10)


@pytest.mark.parametrize("n", [5, 12, 40])
def test_hc2_is_unbiased_where_hc3_is_not_when_errors_are_of_one_size(n):
    """E[r_i^2] = sigma^2 (1 - h_i) for a linear model: at those squared residuals HC2 is
    exactly the known variance sigma^2 / sum x^2 (HC3 larger); and so is its mean over many
    noisy series (to the Monte Carlo error)."""
    x = np.geomspace(1.0, 30.0, n)  # points of unequal leverage
    h = intervals.leverages(x)
    expected = np.sqrt(1.0 - h)  # sigma = 1
    hc2 = intervals.sandwich_stderr(expected, x, "HC2")[0]
    hc3 = intervals.sandwich_stderr(expected, x, "HC3")[0]
    assert hc2**2 == pytest.approx(1.0 / (x @ x), rel=1e-12)
    assert hc3**2 > 1.01 / (x @ x)
    rng = np.random.default_rng(n)
    draws = []
    for _ in range(4000):
        y = 2.0 * x + rng.standard_normal(n)
        draws.append(intervals.sandwich_stderr(y - slope(x, y) * x, x, "HC2")[0] ** 2)
    assert np.mean(draws) * (x @ x) == pytest.approx(1.0, abs=4 * np.std(draws) * (x @ x) / 60)
    with pytest.raises(ValueError, match="HC2"):
        intervals.sandwich_stderr(expected, x, "HC1")


def test_bell_mccaffrey_dof_is_n_minus_1_for_equal_leverage_and_fewer_otherwise():
    """Equal leverages (a constant Jacobian): HC2 is s^2 exactly, so n - 1 degrees of freedom;
    unequal ones: the Satterthwaite value of the explicit matrices, below n - 1."""
    assert intervals.bell_mccaffrey_dof(np.full(9, 0.3))[0] == pytest.approx(8.0, rel=1e-12)
    x = np.geomspace(1.0, 30.0, 10)
    h = x * x / (x @ x)
    a = x / (x @ x)
    M = np.eye(x.size) - np.outer(x, x) / (x @ x)
    omega = M @ np.diag(a * a / (1.0 - h)) @ M
    brute = np.trace(omega) ** 2 / np.trace(omega @ omega)
    dof = intervals.bell_mccaffrey_dof(x)[0]
    assert dof == pytest.approx(brute, rel=1e-10)
    assert 1.0 < dof < x.size - 1


def test_one_parameter_interval_is_the_hc2_t_interval_and_its_profile_agrees():
    """For a straight line the covariance interval is slope +- t(K) HC2 (K the Bell-McCaffrey
    degrees of freedom), and the sandwich-scaled profile (threshold 0) is the same interval."""
    x, y = line(11, 15, scale=2.0)
    best = slope(x, y)
    r = y - best * x
    se = intervals.sandwich_stderr(r, x, "HC2")[0]
    half = float(stats.t.ppf(0.975, intervals.bell_mccaffrey_dof(x)[0])) * se
    model_se = math.sqrt(float(r @ r) / (x.size - 1) / float(x @ x))

    def interval(threshold):
        return intervals.one_parameter_interval(
            lambda v: float(np.sum((y - v * x) ** 2)), best, r, x, n_points=x.size,
            model_se=model_se, confidence=0.95, profile_threshold=threshold, bounds=(-1e3, 1e3),
        )  # fmt: skip

    covariance, profile = interval(1e9), interval(0.0)
    assert covariance[3] == "covariance, sandwich (HC2, Bell-McCaffrey dof)"
    assert profile[3] == "profile, sandwich-scaled (HC2)"
    for got in (covariance, profile):
        assert got[0] == pytest.approx(se, rel=1e-12)
        assert got[1] == pytest.approx(best - half, rel=1e-8)
        assert got[2] == pytest.approx(best + half, rel=1e-8)
    # without the sandwich (errors given): the model-based t interval of n - 1
    plain = intervals.one_parameter_interval(
        lambda v: float(np.sum((y - v * x) ** 2)), best, r, x, n_points=x.size,
        model_se=model_se, confidence=0.95, profile_threshold=1e9, bounds=(-1e3, 1e3),
        sandwich=False,
    )  # fmt: skip
    assert plain[3] == "covariance"
    assert plain[2] - best == pytest.approx(float(stats.t.ppf(0.975, 14)) * model_se)


def test_hc2_interval_covers_a_heteroscedastic_slope_at_its_level():
    """Errors growing as x^2 over points of unequal leverage: the HC2 / Bell-McCaffrey interval
    covers the true slope in 93-97 % of 3000 seeded series (binomial error 0.4 %), the
    model-based one far less."""
    x = np.geomspace(1.0, 10.0, 10)
    rng = np.random.default_rng(7)
    quantile = float(stats.t.ppf(0.975, intervals.bell_mccaffrey_dof(x)[0]))
    covered, model_covered = [], []
    for _ in range(3000):
        y = 2.0 * x + 0.05 * x**2 * rng.standard_normal(x.size)
        best = slope(x, y)
        r = y - best * x
        se = intervals.sandwich_stderr(r, x, "HC2")[0]
        covered.append(abs(best - 2.0) <= quantile * se)
        model_se = math.sqrt(float(r @ r) / (x.size - 1) / float(x @ x))
        model_covered.append(abs(best - 2.0) <= float(stats.t.ppf(0.975, 9)) * model_se)
    assert 0.93 <= np.mean(covered) <= 0.97
    assert np.mean(model_covered) < 0.9


def test_studentized_residuals_use_the_scale_without_the_point():
    x, y = line(5, 10)
    best = slope(x, y)
    t = intervals.studentized_residuals(y - best * x, x)
    h = x * x / (x @ x)
    for i in (0, 4, 9):
        keep = np.arange(x.size) != i
        b = slope(x[keep], y[keep])
        s = math.sqrt(np.sum((y[keep] - b * x[keep]) ** 2) / (x.size - 2))
        assert t[i] == pytest.approx((y[i] - best * x[i]) / (s * math.sqrt(1 - h[i])), rel=1e-10)


def test_outlier_test_names_the_planted_point_and_passes_clean_data():
    x, y = line(8, 12)
    assert intervals.outlier(y - slope(x, y) * x, x) is None
    y[7] += 2.0  # twenty standard deviations
    found = intervals.outlier(y - slope(x, y) * x, x)
    assert found is not None and found[0] == 7 and found[1] < intervals.OUTLIER_LEVEL


def rise(n: int = 12) -> tuple[np.ndarray, np.ndarray]:
    t = np.geomspace(1e-3, 0.05, n) / 1e-3
    return t, np.asarray(attrited_fraction(t, 1e-3))


@pytest.mark.parametrize("option", ["outlier-test", "bisquare"])
def test_robust_fit_leaves_out_the_outlier_and_names_it(option):
    t, w = rise()
    y = w * (1 + 0.03 * np.random.default_rng(4).standard_normal(t.size))
    y[5] *= 1.5
    plain = fitting.fit_curve(t, y, model="diffusion")
    robust = fitting.fit_curve(t, y, model="diffusion", robust=option)
    assert robust.outliers == [5]
    assert any("point 5" in note and "outlier" in note for note in robust.warnings)
    assert abs(robust.values["D"] / 1e-3 - 1) < abs(plain.values["D"] / 1e-3 - 1)
    assert robust.ci_lower["D"] < 1e-3 < robust.ci_upper["D"]
    assert robust.best_fit.size == t.size and np.isfinite(robust.residual).all()


def test_robust_option_changes_nothing_without_an_outlier():
    t, w = rise()
    y = w * (1 + 0.03 * np.random.default_rng(2).standard_normal(t.size))
    plain = fitting.fit_curve(t, y, model="diffusion")
    robust = fitting.fit_curve(t, y, model="diffusion", robust="outlier-test")
    assert robust.outliers == [] and robust.values == plain.values
    with pytest.raises(ValueError, match="robust"):
        fitting.fit_curve(t, y, model="diffusion", robust="huber")
    # the bisquare weighs every point a little differently, but names none
    bisquare = fitting.fit_curve(t, y, model="diffusion", robust="bisquare")
    assert bisquare.outliers == [] and not bisquare.warnings
    assert bisquare.values["D"] == pytest.approx(plain.values["D"], rel=0.01)


def test_bisquare_downweights_an_outlier_the_bonferroni_test_misses():
    """Additive noise of 10 % of the largest W' and a point 50 % high at 2/3 of the rise: too
    near the noise for the Bonferroni test, but beyond 4.685 robust scales for the bisquare,
    which leaves it out and comes nearer the true D than least squares."""
    t, w = rise()
    y = w + 0.1 * w.max() * np.random.default_rng(34).standard_normal(t.size)
    y[8] *= 1.5
    plain = fitting.fit_curve(t, y, model="diffusion")
    tested = fitting.fit_curve(t, y, model="diffusion", robust="outlier-test")
    bisquare = fitting.fit_curve(t, y, model="diffusion", robust="bisquare")
    assert tested.outliers == [] and tested.values == plain.values
    assert bisquare.outliers == [8]
    assert abs(bisquare.values["D"] / 1e-3 - 1) < abs(plain.values["D"] / 1e-3 - 1)
    assert bisquare.ci_lower["D"] < 1e-3 < bisquare.ci_upper["D"]


def test_a_poorly_curved_one_parameter_fit_gets_its_profile_interval():
    """main: lmfit's conf_interval refused every one-parameter fit ('profile failed')."""
    t, w = rise(3)
    y = w * (1 + 0.3 * np.array([1.0, -1.2, 0.8]))
    fit = fitting.fit_curve(t, y, model="diffusion", profile_threshold=0.01)
    assert fit.ci_method["D"].startswith("profile")
    assert fit.ci_lower["D"] < fit.values["D"] < fit.ci_upper["D"]


TINY = fits.FitsGrid(points=(10,), noises=(0.0, 0.1), outlier_noises=(0.03,), outlier_points=12,
                     n_series=6)  # fmt: skip


@pytest.fixture(scope="module")
def tiny_atlas():
    return fits.fits_atlas(TINY, confidence=0.95, profile_threshold=0.25)


def test_atlas_is_reproducible_and_self_describing(tiny_atlas):
    again = fits.fits_atlas(TINY, confidence=0.95, profile_threshold=0.25)
    assert tiny_atlas.equals(again)
    for name, var in {**tiny_atlas.data_vars, **tiny_atlas.coords}.items():
        assert "long_name" in var.attrs, name
    exact = tiny_atlas.median_bias.sel(noise=0.0)
    assert float(np.abs(exact).max()) < 1e-8  # the exact curve gives D back
    assert np.isnan(tiny_atlas.coverage.sel(noise=0.0)).all()
    coverage = tiny_atlas.coverage.sel(noise=0.1).values
    assert ((coverage >= 0) & (coverage <= 1)).all()


def test_atlas_outlier_study_shows_the_robust_fit_removing_the_bias(tiny_atlas):
    bias = tiny_atlas.outlier_median_bias.sel(contamination="one outlier", outlier_noise=0.03)
    named = tiny_atlas.outlier_named_right_fraction.sel(
        contamination="one outlier", robust="outlier-test"
    )
    for option in ("outlier-test", "bisquare"):
        assert (np.abs(bias.sel(robust=option)) < np.abs(bias.sel(robust="none"))).all()
    assert (named > 0.5).all()
    assert list(tiny_atlas.robust.values) == list(fitting.ROBUST)


def test_figure_draws(tiny_atlas):
    assert isinstance(fits_figure.plot(tiny_atlas), Figure)
