"""D fitted to measured size distributions: Eq. 1 solved exactly from the data's own t = 0
distribution, every size class at every later time at once.

The model of each measured point (time t > 0, size x = d / d0) is W(x, t; D) of
:func:`attrition.model.initial_profile.weight_fraction`, started from the measured t = 0
distribution (piecewise linear between its sizes). One parameter, ``log10_D`` (D in 1/s, so
D > 0 without a bound at 0), is fitted by lmfit (``leastsq``) to the residuals of all
the points at t > 0 together, with the errors scaled by the reduced chi-square. The residuals are
``measured - model`` (``weighting="none"``: errors of one size in W, whatever W is)
or ``(measured - model) / measured`` (``weighting="relative"``: errors proportional to W, as a
multiplicative error gives; points measured as 0 after t = 0 are then left out and counted).
As in :mod:`attrition.fitting.fit`, D is reported with its standard error (delta method from
log10 D) and a confidence interval from the one function every one-parameter fit shares,
:func:`attrition.fitting.intervals.one_parameter_interval`: symmetric in log10 D with the HC2
sandwich standard error and Student's t at the Bell-McCaffrey degrees of freedom (right
whether the errors of the points are of one size or not), or the profile likelihood, scaled
by the same variance ratio, where that interval is wider than ``profile_threshold`` of D or
missing; the method is stored.

:func:`fit_size_distributions` gives a :class:`PsdFit`; :func:`psd_dataset` the Dataset that
``attrition fit-psd`` writes (dims ``time`` and ``size``: measured and fitted W, residuals, the
rms residual per time, D, its standard error and interval).
"""

from __future__ import annotations

import math
import time as _time
import warnings
from dataclasses import dataclass
from typing import Final

import lmfit
import numpy as np
import xarray as xr
from numpy.typing import NDArray

from attrition.fitting.intervals import one_parameter_interval
from attrition.io.netcdf import variable
from attrition.literature.psd import SizeDistributions
from attrition.model import initial_profile

__all__ = ["METHOD", "WEIGHTINGS", "PsdFit", "fit_size_distributions", "psd_dataset"]

METHOD: Final = (
    "Eq. 1 (dW/dt = D d2W/dx2, W(0, t) = 0, W(1, t) = 1) solved exactly (sine series, "
    "closed-form coefficients) from the measured t = 0 distribution, piecewise linear between "
    "its sizes; log10 D fitted by lmfit leastsq to the residuals of every size class at every "
    "t > 0 at once; standard error scaled by the reduced chi-square"
)

WEIGHTINGS: Final = ("none", "relative", "sigma")

LN10: Final = math.log(10.0)
_GRID_PER_DECADE: Final = 4  # log10 D values of the starting grid per decade


@dataclass(frozen=True)
class PsdFit:
    """D fitted to a set of size distributions. Values are NaN where the fit did not converge.

    ``D``, ``stderr``, ``ci_lower``, ``ci_upper`` in 1/s; ``fitted`` (k, m) W at every time and
    size of the data (W0 at t = 0); ``residual`` (k, m) measured - fitted, NaN where nothing was
    measured and at t = 0 (the initial condition, not fitted).
    """

    converged: bool
    message: str
    determined: bool
    D: float
    stderr: float
    ci_lower: float
    ci_upper: float
    ci_method: str
    confidence: float
    chisqr: float
    redchi: float
    n_points: int
    n_excluded: int
    weighting: str
    nfev: int
    seconds: float
    fitted: NDArray[np.float64]
    residual: NDArray[np.float64]


def _model(data: SizeDistributions, D: float) -> NDArray[np.float64]:
    x0, w0 = data.initial()
    return initial_profile.weight_fraction(data.x, data.time, D, x0, w0)


def _log10_D_range(data: SizeDistributions, low_tau: float, high_tau: float) -> tuple[float, float]:
    """log10 D from D t_max = ``low_tau`` to D t_min = ``high_tau`` (t > 0 times)."""
    later = data.time[1:]
    return math.log10(low_tau / later.max()), math.log10(high_tau / later.min())


def fit_points(
    data: SizeDistributions, weighting: str
) -> tuple[NDArray[np.bool_], NDArray[np.float64], NDArray[np.float64], int]:
    """(mask (k, m) of the points fitted, their measured W, the scale each residual is divided
    by, points left out) under ``weighting``: the points every size-distribution fit (Eq. 1,
    the population balance) fits, weighted alike, so that their AIC and BIC compare.

    ``none``: every measured point at t > 0, scale 1; ``relative``: those measured > 0, scale
    W; ``sigma``: scale the standard uncertainty of each W (replicates, ``data.sigma``).
    """
    if weighting not in WEIGHTINGS:
        raise ValueError(f"weighting must be one of {', '.join(WEIGHTINGS)}, got {weighting!r}")
    measured = np.isfinite(data.fraction)
    measured[0] = False
    n_excluded = 0
    if weighting == "relative":
        n_excluded = int(np.count_nonzero(measured & (data.fraction == 0)))
        measured &= data.fraction > 0
    if weighting == "sigma":
        if data.sigma is None:
            raise ValueError(f"{data.source}: weighting sigma needs replicates; the file has none")
        measured &= np.isfinite(data.sigma) & (data.sigma > 0)
    observed = data.fraction[measured]
    if observed.size < 2:
        raise ValueError(f"{data.source}: {observed.size} point(s) after t = 0: too few to fit")
    scale = np.ones_like(observed)
    if weighting == "relative":
        scale = observed
    elif data.sigma is not None and weighting == "sigma":
        scale = data.sigma[measured]
    return measured, observed, scale, n_excluded


def fit_size_distributions(
    data: SizeDistributions,
    *,
    weighting: str = "none",
    confidence: float = 0.95,
    profile_threshold: float = 0.25,
) -> PsdFit:
    """Fit D (1/s) to every measured point at t > 0 (see the module docstring).

    The start is the best log10 D on a grid from D t_max = 1e-4 (hardly any change yet) to
    D t_min = 10 (every profile at its steady state W = x); log10 D is bounded to that range
    widened by three decades each side (and to D t_min >= 1e-10, where the series still
    converges), and a fit that ends on a bound has not converged.
    """
    if not 0 < confidence < 1:
        raise ValueError(f"confidence must lie in (0, 1), got {confidence!r}")
    measured, observed, scale, n_excluded = fit_points(data, weighting)
    low, high = _log10_D_range(data, 1e-7, 1e4)
    low = max(low, math.log10(1e-10 / data.time[1]))  # the series needs D t_min >= 4e-12

    def residual_of(log10_D: float) -> NDArray[np.float64]:
        return (observed - _model(data, 10.0**log10_D)[measured]) / scale

    def residual(params: lmfit.Parameters) -> NDArray[np.float64]:
        return residual_of(params["log10_D"].value)

    start = _time.perf_counter()
    grid = np.arange(*_log10_D_range(data, 1e-4, 10.0), 1.0 / _GRID_PER_DECADE)
    costs = [np.sum(((observed - _model(data, 10.0**g)[measured]) / scale) ** 2) for g in grid]
    params = lmfit.Parameters()
    params.add("log10_D", value=float(grid[int(np.argmin(costs))]), min=low, max=high)
    minimizer = lmfit.Minimizer(residual, params, scale_covar=True)
    result = minimizer.minimize(method="leastsq", xtol=1e-12, ftol=1e-12)
    par = result.params["log10_D"]
    nan_grid = np.full(data.fraction.shape, math.nan)
    converged = bool(result.success) and np.isfinite(par.value)
    at_bound = math.isclose(par.value, low) or math.isclose(par.value, high)
    if not converged or at_bound:
        message = (
            f"did not converge: {result.message}"
            if not converged
            else f"did not converge: log10 D ran to the bound {par.value:.3g} of the D t "
            "scales the times resolve (the data do not constrain D)"
        )
        return PsdFit(
            converged=False, message=message, determined=False, D=math.nan, stderr=math.nan,
            ci_lower=math.nan, ci_upper=math.nan, ci_method="none", confidence=confidence,
            chisqr=math.nan, redchi=math.nan, n_points=int(observed.size), n_excluded=n_excluded,
            weighting=weighting, nfev=int(result.nfev),
            seconds=_time.perf_counter() - start, fitted=nan_grid, residual=nan_grid,
        )  # fmt: skip
    D = 10.0**par.value
    model_se = par.stderr if par.stderr is not None and np.isfinite(par.stderr) else math.nan
    step = 1e-6 * max(1.0, abs(par.value))
    jacobian = (residual_of(par.value - step) - residual_of(par.value + step)) / (2.0 * step)
    se, lower, upper, method = one_parameter_interval(
        lambda log10_D: float(np.sum(residual_of(log10_D) ** 2)),
        par.value, residual_of(par.value), jacobian, n_points=observed.size,
        model_se=model_se, confidence=confidence, profile_threshold=profile_threshold,
        bounds=(low, high), best_chisqr=float(result.chisqr),
    )  # fmt: skip
    lower, upper = 10.0**lower, 10.0**upper
    determined = "reaches bound" not in method
    message = str(result.message)
    if not determined:
        at_low = lower <= 10.0**low * (1 + 1e-9)
        at_high = upper >= 10.0**high * (1 - 1e-9)
        only = (
            "" if at_low and at_high
            else f"; the data say only D > {lower:.3g} 1/s" if at_high
            else f"; the data say only D < {upper:.3g} 1/s"
        )  # fmt: skip
        message = (
            f"D is not determined: its {100 * confidence:g} % interval reaches the bound "
            f"D = {10.0 ** (high if at_high else low):.3g} 1/s of the D t scales the times "
            f"resolve{only} (best value {D:.3g} 1/s)"
        )
    fitted = _model(data, D)
    residuals = np.where(measured, data.fraction - fitted, math.nan)  # unweighted, in W
    return PsdFit(
        converged=True,
        message=message,
        determined=determined,
        D=D,
        stderr=LN10 * D * se,
        ci_lower=lower,
        ci_upper=upper,
        ci_method=method,
        confidence=confidence,
        chisqr=float(result.chisqr),
        redchi=float(result.redchi),
        n_points=int(observed.size),
        n_excluded=n_excluded,
        weighting=weighting,
        nfev=int(result.nfev),
        seconds=_time.perf_counter() - start,
        fitted=fitted,
        residual=residuals,
    )


def psd_dataset(data: SizeDistributions, fit: PsdFit) -> xr.Dataset:
    """The fit-psd result: measured and fitted W on (time, size), residuals, rms per time, D."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # rms of a time with no residuals
        counts = np.sum(np.isfinite(fit.residual), axis=1)
        rms = np.where(counts > 0, np.sqrt(np.nanmean(fit.residual**2, axis=1)), math.nan)
    level = f"{100 * fit.confidence:g} %"
    return xr.Dataset(
        {
            "measured_W": variable(("time", "size"), data.fraction, "1",
                                   "measured cumulative mass fraction of size <= size",
                                   description="NaN where the time has no such size"),
            "fitted_W": variable(("time", "size"), fit.fitted, "1",
                                 "W(x, t) of Eq. 1 at the fitted D from the t = 0 distribution",
                                 description="the t = 0 row is the measured initial profile"),
            "residual": variable(("time", "size"), fit.residual, "1",
                                 "measured - fitted W",
                                 description="NaN at t = 0 (the initial condition, not fitted) "
                                 "and where nothing was measured"),
            "rms_residual": variable("time", rms, "1", "rms residual over the sizes of a time",
                                     description="NaN at t = 0"),
            "points_fitted": variable("time", counts, "1", "size classes fitted at each time"),
            "dimensionless_time": variable("time", fit.D * data.time, "1",
                                           "D t at the fitted D"),
            "D": variable((), fit.D, "s-1", "attrition diffusivity D fitted to every size class"),
            "D_stderr": variable((), fit.stderr, "s-1", "standard error of D",
                                 description="delta method from the standard error of log10 D"),
            "D_ci_lower": variable((), fit.ci_lower, "s-1", f"lower end of D's {level} interval",
                                   method=fit.ci_method),
            "D_ci_upper": variable((), fit.ci_upper, "s-1", f"upper end of D's {level} interval",
                                   method=fit.ci_method),
            "d0": variable((), data.d0, "m", "size d0 at x = 1"),
        },
        coords={
            "time": variable("time", data.time, "s", "attrition time"),
            "size": variable("size", data.size, "m", "particle size d"),
            "x": variable("size", data.x, "1", "dimensionless particle size d / d0"),
        },
        attrs={
            "method": METHOD,
            "converged": int(fit.converged),
            "message": fit.message,
            "confidence_level": fit.confidence,
            "ci_method": fit.ci_method,
            "chisqr": fit.chisqr,
            "redchi": fit.redchi,
            "n_points_fitted": fit.n_points,
            "weighting": fit.weighting,
            "n_points_excluded": fit.n_excluded,
            "nfev": fit.nfev,
            "fit_seconds": fit.seconds,
            "source_file": data.source,
            "units_of_csv": f"time {data.time_units}, size {data.size_units}, "
            f"fraction {data.fraction_units}",
            "truncation_tolerance": initial_profile.TOLERANCE,
        },
    )  # fmt: skip
