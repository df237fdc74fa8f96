"""The fits atlas: how well the fit of Eq. 3 recovers D, and how often its 95 % interval holds it.

Synthetic series are drawn from the exact Eq. 3 (:func:`attrition.model.attrited_fraction`) at
a known D, with noise, and fitted by the project's own :func:`attrition.fitting.fit_curve`
(model ``diffusion``, the ``literature.fit`` confidence level and profile threshold), many per
case, with fixed seeds. A case is

window
    the D t the times span (geometric spacing): ``rise`` 1e-3 to 0.05 (W' from 0.036 to 0.25,
    the t^1/2 regime), ``plateau`` 0.2 to 2 (W' from 0.44 to 1/2), ``both`` 1e-3 to 2;
points
    how many times, 3 to 50;
noise kind and level
    ``multiplicative``: W'(1 + s e); ``additive``: W' + s max(W') e, max over the window; e
    standard normal, s from 0 to 0.3 (s = 0: one series, the exact curve).

For each case: the share of converged fits, the median relative error of D ("bias"), the
68 % half-range of the relative error, the **coverage** (share of converged fits whose interval
holds the true D, with its binomial standard error), the median relative half-width of the
interval and the share of intervals from the profile likelihood. Beside it, the coverage of the
model-based covariance interval alone (what every Eq. 3 fit reported before the profile of a
one-parameter fit worked and before the sandwich: the fit's interval is now the HC2 / Bell-
McCaffrey one of :func:`attrition.fitting.intervals.one_parameter_interval`).

The outlier study: the 12-point rise, one point (chosen at random) 50 % too high or none, fitted
by least squares (``robust="none"``), with ``robust="outlier-test"`` and with
``robust="bisquare"``: median bias, coverage and how often the fit leaves out a point (and the
right one).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Final

import numpy as np
import xarray as xr
from numpy.typing import NDArray
from scipy import stats

from attrition.fitting.fit import fit_curve
from attrition.io.netcdf import text_variable, variable
from attrition.io.settings import FitSettings
from attrition.model import attrited_fraction, d_attrited_fraction_d_D

__all__ = ["GRIDS", "SECTIONS", "FitsGrid", "atlas_from_settings", "fits_atlas", "noisy"]

SECTIONS: Final = ("literature.fit",)

WINDOWS: Final = {"rise": (1e-3, 0.05), "plateau": (0.2, 2.0), "both": (1e-3, 2.0)}
"""D t at the first and the last time of each window (geometric spacing)."""
KINDS: Final = ("multiplicative", "additive")
ROBUST_OPTIONS: Final = ("none", "outlier-test", "bisquare")
CONTAMINATION: Final = ("clean", "one outlier")
TRUE_D: Final = 1e-3  # 1/s: the times are D t / D
OUTLIER_FACTOR: Final = 1.5  # the outlier is 50 % too high


@dataclass(frozen=True)
class FitsGrid:
    """The cases of one scale: ``points`` and ``noises`` of every window and noise kind,
    ``n_series`` series per case, the outlier study at ``outlier_noises`` with
    ``outlier_points`` over the rise, all drawn from ``seed``."""

    points: tuple[int, ...]
    noises: tuple[float, ...]
    outlier_noises: tuple[float, ...]
    outlier_points: int
    n_series: int
    seed: int = 20051


GRIDS: Final = {
    "full": FitsGrid(
        points=(3, 10, 50),
        noises=(0.0, 0.03, 0.1, 0.3),
        outlier_noises=(0.03, 0.1),
        outlier_points=12,
        n_series=1000,  # binomial error of a 95 % coverage 0.7 % (200 series: 1.5 %)
    ),
    "reduced": FitsGrid(
        points=(3, 12, 50),
        noises=(0.0, 0.3),
        outlier_noises=(0.03,),
        outlier_points=12,
        n_series=10,
    ),
}


def noisy(
    w: NDArray[np.float64], kind: str, level: float, rng: np.random.Generator, n_series: int
) -> NDArray[np.float64]:
    """``n_series`` noisy copies (n_series, n) of the exact curve ``w`` (see the module)."""
    e = rng.standard_normal((n_series, w.size))
    if kind == "multiplicative":
        return w * (1.0 + level * e)
    if kind == "additive":
        return w + level * float(w.max()) * e
    raise ValueError(f"noise kind must be one of {', '.join(KINDS)}, got {kind!r}")


def _model_based_covers(t: NDArray[np.float64], y: NDArray[np.float64], D: float,
                        confidence: float) -> bool:  # fmt: skip
    """Whether the model-based covariance interval of log10 D (Student t, scaled by the reduced
    chi-square) at the fitted ``D`` holds TRUE_D: the interval main reported for Eq. 3."""
    J = math.log(10.0) * D * np.asarray(d_attrited_fraction_d_D(t, D))
    r = y - np.asarray(attrited_fraction(t, D))
    gram = float(J @ J)
    if not gram > 0:
        return False
    se = math.sqrt(float(r @ r) / (t.size - 1) / gram)
    quantile = float(stats.t.ppf(0.5 + confidence / 2.0, t.size - 1))
    return abs(math.log10(D / TRUE_D)) <= quantile * se


def _case(
    t: NDArray[np.float64], series: NDArray[np.float64], *, robust: str, confidence: float,
    profile_threshold: float, outlier_at: NDArray[np.int64] | None = None,
) -> dict[str, float]:  # fmt: skip
    """The measures of one case over its ``series`` (n_series, n)."""
    ratio, covered, model_covered, width, profiled, named, named_right = ([] for _ in range(7))
    for i, y in enumerate(series):
        fit = fit_curve(t, y, model="diffusion", confidence=confidence,
                        profile_threshold=profile_threshold, robust=robust)  # fmt: skip
        if not fit.converged:
            continue
        D = fit.values["D"]
        ratio.append(D / TRUE_D)
        covered.append(fit.ci_lower["D"] <= TRUE_D <= fit.ci_upper["D"])
        model_covered.append(_model_based_covers(t, y, D, confidence))
        width.append((fit.ci_upper["D"] - fit.ci_lower["D"]) / (2.0 * TRUE_D))
        profiled.append(fit.ci_method["D"].startswith("profile"))
        named.append(bool(fit.outliers))
        named_right.append(outlier_at is not None and fit.outliers == [int(outlier_at[i])])
    n = len(ratio)
    error = np.asarray(ratio) - 1.0
    coverage = float(np.mean(covered)) if n else math.nan
    spread = float(np.diff(np.percentile(error, [16, 84]))[0] / 2) if n else math.nan
    return {
        "converged_fraction": n / len(series),
        "median_bias": float(np.median(error)) if n else math.nan,
        "median_bias_stderr": math.sqrt(math.pi / 2.0) * spread / math.sqrt(n) if n else math.nan,
        "spread": spread,
        "coverage": coverage,
        "coverage_stderr": math.sqrt(coverage * (1 - coverage) / n) if n else math.nan,
        "coverage_model_based": float(np.mean(model_covered)) if n else math.nan,
        "median_half_width": float(np.median(width)) if n else math.nan,
        "profile_fraction": float(np.mean(profiled)) if n else math.nan,
        "named_fraction": float(np.mean(named)) if n else math.nan,
        "named_right_fraction": float(np.mean(named_right)) if n else math.nan,
    }


_MEASURES: Final = {
    "converged_fraction": ("1", "share of the fits that converged"),
    "median_bias": ("1", "median of D_fitted / D_true - 1 over the converged fits"),
    "median_bias_stderr": (
        "1",
        "Monte Carlo standard error of the median bias, sqrt(pi / 2) spread / sqrt(n)",
    ),
    "spread": ("1", "half the 16-84 % range of D_fitted / D_true - 1"),
    "coverage": ("1", "share of converged fits whose confidence interval holds the true D"),
    "coverage_stderr": ("1", "binomial standard error of the coverage"),
    "coverage_model_based": (
        "1",
        "coverage of the model-based covariance interval alone (what main reported)",
    ),
    "median_half_width": ("1", "median half-width of the interval over the true D"),
    "profile_fraction": ("1", "share of the intervals from the profile likelihood"),
}
_OUTLIER_MEASURES: Final = {
    **{k: v for k, v in _MEASURES.items() if k != "profile_fraction"},
    "named_fraction": ("1", "share of the fits that left a point out as an outlier"),
    "named_right_fraction": ("1", "share of the fits that left out the contaminated point"),
}


def _rng(seed: int, *key: int) -> np.random.Generator:
    """A generator of its own for one case, from the case's values (not its place in a grid):
    a case draws the same series at every scale."""
    return np.random.default_rng([seed, *key])


def fits_atlas(
    grid: FitsGrid, *, confidence: float, profile_threshold: float,
    progress: Callable[[str], None] | None = None,
) -> xr.Dataset:  # fmt: skip
    """The atlas Dataset of ``grid`` (module docstring)."""
    shape = (len(WINDOWS), len(grid.points), len(KINDS), len(grid.noises))
    out = {k: np.full(shape, math.nan) for k in _MEASURES}
    for a, (window, (low, high)) in enumerate(WINDOWS.items()):
        for b, n in enumerate(grid.points):
            t = np.geomspace(low, high, n) / TRUE_D
            w = np.asarray(attrited_fraction(t, TRUE_D))
            for c, kind in enumerate(KINDS):
                for d, level in enumerate(grid.noises):
                    rng = _rng(grid.seed, a, n, c, round(1e4 * level))
                    count = grid.n_series if level > 0 else 1
                    series = noisy(w, kind, level, rng, count)
                    measures = _case(t, series, robust="none", confidence=confidence,
                                     profile_threshold=profile_threshold)  # fmt: skip
                    for k in _MEASURES:
                        out[k][a, b, c, d] = measures[k]
                    if level == 0:  # one exact series: no coverage to measure
                        for k in ("coverage", "coverage_stderr", "coverage_model_based"):
                            out[k][a, b, c, d] = math.nan
            if progress is not None:
                progress(f"{window}, {n} points")
    o_shape = (len(KINDS), len(grid.outlier_noises), len(CONTAMINATION), len(ROBUST_OPTIONS))
    o_out = {k: np.full(o_shape, math.nan) for k in _OUTLIER_MEASURES}
    low, high = WINDOWS["rise"]
    n = grid.outlier_points
    t = np.geomspace(low, high, n) / TRUE_D
    w = np.asarray(attrited_fraction(t, TRUE_D))
    for c, kind in enumerate(KINDS):
        for d, level in enumerate(grid.outlier_noises):
            rng = _rng(grid.seed, 99, n, c, round(1e4 * level))
            series = noisy(w, kind, level, rng, grid.n_series)
            where = rng.integers(0, n, grid.n_series)
            spoiled = series.copy()
            spoiled[np.arange(grid.n_series), where] *= OUTLIER_FACTOR
            for e, data in enumerate((series, spoiled)):
                for f, robust in enumerate(ROBUST_OPTIONS):
                    measures = _case(t, data, robust=robust, confidence=confidence,
                                     profile_threshold=profile_threshold,
                                     outlier_at=where if e == 1 else None)  # fmt: skip
                    for k in _OUTLIER_MEASURES:
                        o_out[k][c, d, e, f] = measures[k]
    dims = ("window", "points", "noise_kind", "noise")
    o_dims = ("noise_kind", "outlier_noise", "contamination", "robust")
    data = {k: variable(dims, out[k], units, name) for k, (units, name) in _MEASURES.items()}
    for k, (units, name) in _OUTLIER_MEASURES.items():
        data[f"outlier_{k}"] = variable(o_dims, o_out[k], units, f"outlier study: {name}")
    coords = {
        "window": text_variable("window", list(WINDOWS), "times the series spans"),
        "window_tau_start": variable(
            "window", [v[0] for v in WINDOWS.values()], "1", "D t at the first time"
        ),
        "window_tau_end": variable(
            "window", [v[1] for v in WINDOWS.values()], "1", "D t at the last time"
        ),
        "points": variable("points", np.asarray(grid.points), "1", "points per series"),
        "noise_kind": text_variable("noise_kind", list(KINDS), "W' (1 + s e), or W' + s max(W') e"),
        "noise": variable("noise", np.asarray(grid.noises), "1", "noise level s"),
        "outlier_noise": variable(
            "outlier_noise", np.asarray(grid.outlier_noises), "1", "noise level s of the study"
        ),
        "contamination": text_variable(
            "contamination", list(CONTAMINATION), "no outlier, or one point 50 % too high"
        ),
        "robust": text_variable("robust", list(ROBUST_OPTIONS), "the fit's robust option"),
    }
    attrs = {
        "title": "Stability atlas: fits of Eq. 3 (bias of D, coverage of its interval)",
        "equations": ["Eq. 3 (attrited fraction W', exact)"],
        "true_D": TRUE_D,
        "series_per_case": grid.n_series,
        "seed": grid.seed,
        "confidence_level": confidence,
        "profile_threshold": profile_threshold,
        "outlier_points": n,
        "outlier_window": "rise",
        "outlier_factor": OUTLIER_FACTOR,
        "fit": "attrition.fitting.fit_curve, model diffusion (log10 D, analytic Jacobian)",
    }
    return xr.Dataset(data, coords=coords, attrs=attrs)


def atlas_from_settings(section, *, scale: str) -> xr.Dataset:
    """The fits atlas at ``scale`` with the confidence level and profile threshold of
    ``literature.fit`` (the atlas fits with both robust options, whatever the settings say)."""
    fit = section("literature.fit", FitSettings)
    return fits_atlas(
        GRIDS[scale], confidence=fit.confidence, profile_threshold=fit.profile_threshold
    )
