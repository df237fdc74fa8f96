"""The window-free D estimators of the bend fits (attrition.fitting.fit_rise, attrition.bend.fits):
D_rise (Eq. 3 up to where W' reaches 90 % of its final value), D_short_time (2 sqrt(D t / pi) up
to 50 %) and the free-plateau model recover D from exact curves, do not depend on how long a
run stays flat, and a curve that never rises is stored as failed, never as a number."""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr
from hypothesis import given, settings
from hypothesis import strategies as st

from attrition.bend.fits import fit_bend_runs
from attrition.fitting import fit_curve, fit_rise, rise_end
from attrition.model import attrited_fraction


@settings(max_examples=25, deadline=None)
@given(log10_D=st.floats(-3.0, 1.0), n=st.integers(15, 80), tau_end=st.floats(0.01, 1.0))
def test_rise_recovers_D_of_an_exact_Eq3_curve(log10_D, n, tau_end):
    D = 10.0**log10_D
    t = np.linspace(0.0, tau_end / D, n)  # up to D t = tau_end: W' up to 0.45
    fit, end = fit_rise(t, attrited_fraction(t, D), model="diffusion", level=0.9)
    assert fit.converged
    assert fit.values["D"] == pytest.approx(D, rel=1e-6)
    assert 0 < end <= t[-1]


@settings(max_examples=25, deadline=None)
@given(log10_D=st.floats(-3.0, 1.0), n=st.integers(15, 80), tau_end=st.floats(1e-4, 0.1))
def test_short_time_recovers_D_where_W_is_small(log10_D, n, tau_end):
    """Up to D t = 0.1 (W' <= 0.34) the window to 50 % of the final W' stays where
    2 sqrt(D t / pi) equals Eq. 3 to better than 1 %. (On a curve run to D t = 1 the window
    reaches W' = 0.3, where the limit is 1.3 % high, and D_short_time comes out low by as much:
    it is an estimate for curves far below Eq. 3's plateau, as the bend's are.)"""
    D = 10.0**log10_D
    t = np.linspace(0.0, tau_end / D, n)
    fit, _ = fit_rise(t, attrited_fraction(t, D), model="short-time", level=0.5)
    assert fit.converged
    assert fit.values["D"] == pytest.approx(D, rel=1e-2)


def test_free_plateau_recovers_D_and_plateau():
    D, plateau = 3.0, 0.01
    t = np.linspace(0.0, 0.5, 200)
    y = 2.0 * plateau * attrited_fraction(t, D)
    fit = fit_curve(t, y, model="free-plateau")
    assert fit.converged
    assert fit.values["D_free"] == pytest.approx(D, rel=1e-6)
    assert fit.values["plateau"] == pytest.approx(plateau, rel=1e-6)


def _levelled(t_end: float) -> tuple[np.ndarray, np.ndarray]:
    """A bend-like curve: 2 sqrt(D t / pi) up to W' = 0.005, flat after it, sampled every
    millisecond up to ``t_end`` s."""
    t = np.arange(0.0, t_end + 1e-12, 1e-3)
    return t, np.minimum(2.0 * np.sqrt(1e-3 * t / math.pi), 0.005)


def test_D_rise_does_not_depend_on_the_run_length_where_the_full_fit_does():
    short_run, long_run = _levelled(0.2), _levelled(0.5)
    runs = (short_run, long_run)
    rises = [fit_rise(*c, model="diffusion", level=0.9)[0].values["D"] for c in runs]
    wholes = [fit_curve(*c, model="diffusion").values["D"] for c in runs]
    assert rises[0] == rises[1]
    assert rises[0] == pytest.approx(1e-3, rel=1e-6)  # the rise is exactly Eq. 3's limit
    assert wholes[1] < 0.7 * wholes[0]


def test_a_curve_that_never_rises_is_stored_as_failed():
    t = np.linspace(0.0, 0.5, 51)
    y = np.zeros_like(t)
    assert math.isnan(rise_end(t, y, 0.9))
    for model, level in (("diffusion", 0.9), ("short-time", 0.5)):
        fit, end = fit_rise(t, y, model=model, level=level)
        assert not fit.converged and math.isnan(fit.values["D"]) and math.isnan(end)
        assert "never rises" in fit.message


def test_a_rise_in_one_step_is_too_few_points():
    t = np.linspace(0.0, 0.5, 51)
    y = np.where(t > 0, 0.004, 0.0)  # the whole rise between the first two points
    fit, end = fit_rise(t, y, model="diffusion", level=0.9)
    assert end == pytest.approx(t[1])
    assert fit.converged  # two points: t = 0 and t[1], one parameter
    fit, _ = fit_rise(t, y, model="free-plateau", level=0.9)
    assert not fit.converged and "too few" in fit.message


def _run(t, y, e, seed, variant=""):
    n = t.size
    zeros = np.zeros(n)
    targets = ["pipe", "bottom", "top", "particle"]
    per_target = xr.DataArray(np.zeros(len(targets)), dims="target")
    return xr.Dataset(
        {
            "attrited_fraction": ("time", y),
            "pieces_formed": ("time", zeros),
            "chipping_events": ("time", zeros),
            "fragmentation_events": ("time", zeros),
            "near_wall_granular_temperature": ("time", zeros),
            "impacts_logged": per_target,
            "impacts_above_chipping_speed": per_target,
            "mean_impact_speed": per_target,
            "largest_impact_speed": per_target,
        },
        coords={"time": t, "target": targets},
        attrs={"restitution": e, "seed": seed, "variant": variant},
    )


def test_fit_bend_runs_writes_every_estimate_and_names_the_headline():
    t, y = _levelled(0.3)
    runs = [_run(t, y * (1 + 0.1 * k), 0.3, k) for k in range(3)]
    runs.append(_run(t, np.zeros_like(t), 0.3, 9, "_pairs"))  # never rises
    fits = fit_bend_runs(runs, models=("diffusion", "free-plateau"))
    assert fits.attrs["headline_D"].startswith("D_rise:")
    for name in ("D_rise", "D_short_time"):
        assert np.isfinite(fits[name].values[:3]).all()
        assert math.isnan(float(fits[name][3]))
        assert "never rises" in str(fits[f"{name}_message"][3].values)
        assert fits[name].attrs["units"] == "s-1"
        # every interval says how it was found (main: 'covariance (profile failed)' for D)
        methods = [str(m) for m in fits[f"{name}_ci_method"].values[:3]]
        assert all(m.startswith(("covariance", "profile")) for m in methods)
        assert not any("profile failed" in m for m in methods)
        assert str(fits[f"{name}_ci_method"].values[3]) == "none"
    assert str(fits.ci_method.sel(parameter="D").values[0]).startswith(("covariance", "profile"))
    assert float(fits.D_rise_mean[0]) == pytest.approx(np.mean(fits.D_rise.values[:3]))
    assert math.isnan(float(fits.D_rise_comparison[0]))
    assert np.isfinite(fits.D_free_mean.values).all()
