"""The fits atlas and what it rests on: the shared profile interval, the sandwich standard error
and the outlier test, each against what is known exactly for a straight line through 0."""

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
    hc3 = intervals.sandwich_stderr(y - best * x, x[:, np.newaxis])[0]
    assert hc3**2 == pytest.approx(np.sum(np.square(shifts)), rel=1e-10)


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


def test_robust_fit_leaves_out_the_outlier_and_names_it():
    t, w = rise()
    y = w * (1 + 0.03 * np.random.default_rng(4).standard_normal(t.size))
    y[5] *= 1.5
    plain = fitting.fit_curve(t, y, model="diffusion")
    robust = fitting.fit_curve(t, y, model="diffusion", robust="outlier-test")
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
    assert (np.abs(bias.sel(robust="outlier-test")) < np.abs(bias.sel(robust="none"))).all()
    assert (named > 0.5).all()


def test_figure_draws(tiny_atlas):
    assert isinstance(fits_figure.plot(tiny_atlas), Figure)
