"""Least-squares fits of attrition curves: Eq. 3 (one parameter, D), Gwyn (K, m), first order,
Eq. 3 with a free plateau, and Eq. 3's short-time limit (the models of
:mod:`attrition.fitting.models`; times in s, D in 1/s). Eq. 3's plateau is 1/2: data above 1/2
cannot be reached, and such fits carry a warning.

:func:`fit_curve` fits one model to a whole curve; :func:`fit_rise` fits it over the curve's rise
only, up to the time the curve reaches a fraction of its final value (:func:`rise_end`): a
window the data define, for curves that level off for reasons of their own.

Every fit reports best values, standard errors, a confidence interval (95 % by default),
chi-square, reduced chi-square, AIC, BIC, the best-fit curve and residuals. Intervals come from
the covariance matrix (Student t quantile; for D, symmetric in log10 D) unless the curvature is
poor, that is the covariance interval is wider than ``profile_threshold`` of the value or the
covariance is missing, in which case the profile likelihood gives it. The method used is stored
with every interval (``ci_method``):

``covariance``
    the model-based covariance (errors of one size, scaled by the reduced chi-square; with
    ``sigma``, the errors given);
``covariance, sandwich (HC2, Bell-McCaffrey dof)``
    one-parameter fits without ``sigma`` (Eq. 3, the short-time law): the HC2 sandwich standard
    error (:func:`attrition.fitting.intervals.sandwich_stderr`; unbiased when the errors are of
    one size, consistent when they are not) and Student's t at the Bell & McCaffrey (2002)
    degrees of freedom (:func:`attrition.fitting.intervals.bell_mccaffrey_dof`), the
    small-sample interval of Imbens & Kolesar (2016). It replaces the model-based error, which
    covers the true D in only 76-84 % of series with errors proportional to W' (the fits
    atlas), and the larger of the model-based and HC3 errors used before, which over-covered
    (up to 99.5 %) where the model-based one was right;
``profile`` (``, sandwich-scaled (HC2)``) (``, reaches bound`` (``, one-sided``))
    one-parameter fits: :func:`attrition.fitting.intervals.profile_interval` (the F test of
    chi-square; sandwich-scaled: its chi-square rise multiplied by the HC2-to-model variance
    ratio, at the same degrees of freedom, so that for a model linear in its parameter it is
    the HC2 interval exactly), over the D t scales the times resolve; an interval open on one
    side (D t beyond the scales the times resolve: a window on the plateau gives no upper
    bound) is a one-sided 95 % bound; fits of two parameters or more: lmfit's ``conf_interval``;
``covariance (profile failed)``, ``unavailable``
    lmfit's profile could not be found (two parameters or more).

Every one-parameter interval, of these fits and of the size distributions'
(:mod:`attrition.fitting.psd`), is that of one function,
:func:`attrition.fitting.intervals.one_parameter_interval`.

With measurement uncertainties ``sigma`` the weights are 1/sigma and the errors are taken as
given (``scale_covar=False``: the reduced chi-square then tests them, and no sandwich is used);
without, the errors are scaled by the reduced chi-square.

``robust="outlier-test"`` fits by least squares, tests the point of the largest studentized
residual (Bonferroni, :func:`attrition.fitting.intervals.outlier`) and, where the test names
it, fits again without it: the point is named in the warnings and in ``FitResult.outliers``.
``robust="bisquare"`` is Tukey's bisquare M-estimate (Beaton & Tukey 1974; tuning constant
4.685, 95 % efficiency under normal errors) with the MAD scale, by iteratively reweighted least
squares from the least-squares fit through a Huber stage: a point is weighed less the farther
out it lies, so that an outlier too near the noise for the test still pulls D less; points of
weight 0 (beyond 4.685 scales) are named as outliers, and the interval is that of the
weighted least-squares fit at the final weights.

A fit that does not converge is stored with ``converged = 0``, NaN values and lmfit's message,
never as numbers. A series with fewer points than parameters + 1 is refused.
"""

from __future__ import annotations

import math
import time as _time
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, Final

import lmfit
import numpy as np
import xarray as xr
from numpy.typing import ArrayLike, NDArray
from scipy import optimize, stats

from attrition.fitting import intervals
from attrition.fitting.models import LN10, LOG10_D_LIMIT, diffusivity, make_model
from attrition.fitting.names import LOG10_PARAMETERS, MODEL_PARAMETERS, ROBUST
from attrition.model import PLATEAU

__all__ = ["FitResult", "fit_curve", "fit_rise", "fit_series", "rise_end"]

# --------------------------------------------------------------------------------------------
# one fit


@dataclass
class FitResult:
    """One model fitted to one curve. Values are NaN where the fit did not converge.

    ``values``/``stderr``/``ci_lower``/``ci_upper``/``ci_method`` map the model's parameters
    (D, not log10 D, for the diffusion model) to numbers; D and k in 1/s, K in s^-m.
    """

    model: str
    converged: bool
    message: str
    values: dict[str, float]
    stderr: dict[str, float]
    ci_lower: dict[str, float]
    ci_upper: dict[str, float]
    ci_method: dict[str, str]
    chisqr: float
    redchi: float
    aic: float
    bic: float
    nfev: int
    best_fit: NDArray[np.float64]
    residual: NDArray[np.float64]
    seconds: float
    warnings: list[str] = field(default_factory=list)
    outliers: list[int] = field(default_factory=list)


def _checked(t: ArrayLike, y: ArrayLike, sigma: ArrayLike | None, source: str):
    x = np.asarray(t, dtype=float)
    data = np.asarray(y, dtype=float)
    if x.ndim != 1 or x.shape != data.shape:
        raise ValueError(f"{source}: time and fraction must be 1-D of one length")
    if not (np.isfinite(x).all() and np.isfinite(data).all()):
        raise ValueError(f"{source}: time and fraction must be finite numbers")
    if (x < 0).any():
        raise ValueError(f"{source}: times must be >= 0")
    if sigma is None:
        return x, data, None
    s = np.asarray(sigma, dtype=float)
    if s.shape != x.shape or not (np.isfinite(s).all() and (s > 0).all()):
        raise ValueError(f"{source}: sigma must be finite, > 0 and one per point")
    return x, data, s


def _external(name: str, value: float) -> tuple[str, float]:
    """lmfit parameter -> reported parameter (log10_D -> D, log10_D_free -> D_free)."""
    if name in LOG10_PARAMETERS:
        return LOG10_PARAMETERS[name], diffusivity(value)
    return name, value


def _failed(model: str, message: str, n_points: int, *, nfev: int = 0, seconds: float = 0.0,
            notes: list[str] | None = None) -> FitResult:  # fmt: skip
    """A fit that gives no numbers: NaN values with its ``message``."""
    names = MODEL_PARAMETERS[model]
    nan = dict.fromkeys(names, math.nan)
    return FitResult(
        model=model,
        converged=False,
        message=message,
        values=dict(nan),
        stderr=dict(nan),
        ci_lower=dict(nan),
        ci_upper=dict(nan),
        ci_method=dict.fromkeys(names, "none"),
        chisqr=math.nan,
        redchi=math.nan,
        aic=math.nan,
        bic=math.nan,
        nfev=nfev,
        best_fit=np.full(n_points, math.nan),
        residual=np.full(n_points, math.nan),
        seconds=seconds,
        warnings=list(notes or []),
    )


def _profile_interval(result: lmfit.model.ModelResult, name: str, level: float):
    """lmfit's profile-likelihood interval for ``name`` as (low, high, method), or None (fits
    of two parameters or more: lmfit refuses one).

    A side on which the profile reaches a bound of the parameter before the level is met ends
    at that bound (method 'profile, reaches bound'); a side with no bound may be infinite.
    """
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)  # "Bound reached": handled below
            ci = result.conf_interval(p_names=[name], sigmas=[level])
    except (ValueError, RuntimeError, ZeroDivisionError, lmfit.minimizer.MinimizerException):
        return None
    values = [float(v) for _, v in ci[name]]
    low, high = values[0], values[-1]
    if np.isnan(low) or np.isnan(high):
        return None
    par = result.params[name]
    method = "profile"
    if np.isinf(low) and par.min is not None and np.isfinite(par.min):
        low, method = float(par.min), "profile, reaches bound"
    if np.isinf(high) and par.max is not None and np.isfinite(par.max):
        high, method = float(par.max), "profile, reaches bound"
    return low, high, method


def _failure_message(result: lmfit.model.ModelResult) -> str:
    if getattr(result, "aborted", False):
        return f"did not converge: stopped by the limit on model evaluations ({result.nfev} made)"
    detail = str(getattr(result, "lmdif_message", "") or "").strip()
    return f"did not converge: {result.message}" + (f" ({detail})" if detail else "")


def _jacobian(lm: lmfit.Model, result: lmfit.model.ModelResult, x: NDArray[np.float64],
              weights: NDArray[np.float64] | None) -> NDArray[np.float64]:  # fmt: skip
    """d(weighted model)/d(varying lmfit parameters) at the fit, shape (n, p): the model's
    analytic Jacobian where it has one, else central differences."""
    if hasattr(lm, "jacobian"):
        return -lm.jacobian(result.params, result.data, weights, t=x)
    names = [name for name, par in result.params.items() if par.vary]
    columns = []
    for name in names:
        value = result.params[name].value
        h = 1e-6 * max(1.0, abs(value))
        params = result.params.copy()
        params[name].set(value=value + h, min=-np.inf, max=np.inf)
        up = lm.eval(params, t=x)
        params[name].set(value=value - h)
        down = lm.eval(params, t=x)
        columns.append((up - down) / (2.0 * h))
    jacobian = np.column_stack(columns)
    return jacobian if weights is None else jacobian * weights[:, np.newaxis]


def _one_parameter_interval(
    lm: lmfit.Model, result: lmfit.model.ModelResult, x: NDArray[np.float64],
    weights: NDArray[np.float64] | None, *, confidence: float, profile_threshold: float,
    sandwich: bool, variance_factor: float = 1.0,
) -> tuple[float, float, float, str]:  # fmt: skip
    """(standard error, low, high, method) of the one parameter of a fit, a log10 D, in log10 D:
    :func:`attrition.fitting.intervals.one_parameter_interval` (HC2 with the Bell-McCaffrey
    degrees of freedom where ``sandwich``: an unweighted fit), its profile over the D t scales
    the times resolve (1e-7 at the last time to 1e4 at the first, widened to hold the fit)."""
    ((name, par),) = ((n, p) for n, p in result.params.items() if p.vary)
    best = float(par.value)
    model_se = par.stderr if par.stderr is not None and np.isfinite(par.stderr) else math.nan
    if not result.errorbars or not model_se > 0:
        model_se = math.nan  # no curvature where it was fitted (every point at the plateau)
    w = 1.0 if weights is None else weights
    residual = (result.data - result.best_fit) * w
    positive = x[x > 0]
    bounds = (min(math.log10(1e-7 / positive.max()), best - 1.0),
              max(math.log10(1e4 / positive.min()), best + 1.0))  # fmt: skip

    def chisqr_of(value: float) -> float:
        return float(np.sum(((result.data - lm.func(x, **{name: value})) * w) ** 2))

    return intervals.one_parameter_interval(
        chisqr_of, best, residual, _jacobian(lm, result, x, weights), n_points=x.size,
        model_se=model_se, confidence=confidence, profile_threshold=profile_threshold,
        bounds=bounds, sandwich=sandwich, best_chisqr=float(result.chisqr),
        variance_factor=variance_factor,
    )  # fmt: skip


def _least_squares(
    lm: lmfit.Model, model: str, x: NDArray[np.float64], data: NDArray[np.float64],
    s: NDArray[np.float64] | None, *, confidence: float, profile_threshold: float,
    max_nfev: int | None, notes: list[str], robust_weights: NDArray[np.float64] | None = None,
    variance_factor: float = 1.0,
) -> tuple[FitResult, lmfit.model.ModelResult]:  # fmt: skip
    """One least-squares fit of ``lm`` to every point given, and lmfit's result; each squared
    residual weighted by ``robust_weights`` (> 0) where given, and the sandwich variance of a
    one-parameter fit multiplied by ``variance_factor`` (an M-estimate's bread)."""
    n_parameters = len(lm.param_names)
    weights = None if s is None else 1.0 / s
    if robust_weights is not None:
        weights = np.sqrt(robust_weights) * (1.0 if weights is None else weights)
    fit_kws: dict[str, Any] = {"xtol": 1e-12, "ftol": 1e-12}
    if hasattr(lm, "jacobian"):
        fit_kws["Dfun"] = lm.jacobian
    start = _time.perf_counter()
    params = lm.guess(data, t=x)
    result = lm.fit(
        data,
        params,
        t=x,
        weights=weights,
        method="leastsq",
        scale_covar=s is None,
        max_nfev=max_nfev,
        fit_kws=fit_kws,
    )
    converged = bool(result.success) and all(
        np.isfinite(p.value) for p in result.params.values() if p.vary
    )
    message = _failure_message(result)
    for name in LOG10_PARAMETERS.keys() & result.params.keys():
        log10_D = result.params[name].value
        if converged and abs(log10_D) >= LOG10_D_LIMIT - 1.0:
            converged = False
            message = (
                f"did not converge: {LOG10_PARAMETERS[name]} ran off to 1e{log10_D:+.0f} 1/s "
                f"(the data do not constrain the {model} model: all zero, or all at the plateau)"
            )
    if not converged:
        failed = _failed(model, message, data.size, nfev=int(result.nfev),
                         seconds=_time.perf_counter() - start, notes=notes)  # fmt: skip
        return failed, result

    dof = max(x.size - n_parameters, 1)
    quantile = float(stats.t.ppf(0.5 + confidence / 2.0, dof))
    values, stderr, low, high, method = {}, {}, {}, {}, {}
    for name, par in result.params.items():
        out, value = _external(name, par.value)
        se = par.stderr if par.stderr is not None and np.isfinite(par.stderr) else math.nan
        if n_parameters == 1:
            se, lo, hi, method[out] = _one_parameter_interval(
                lm, result, x, weights, confidence=confidence,
                profile_threshold=profile_threshold, sandwich=s is None,
                variance_factor=variance_factor,
            )  # fmt: skip
            lo, hi = diffusivity(lo), diffusivity(hi)
            stderr[out] = LN10 * value * se
        elif name in LOG10_PARAMETERS:
            # interval symmetric in log10 D, mapped to D; standard error by the delta method
            stderr[out] = LN10 * value * se
            lo, hi = (
                diffusivity(par.value - quantile * se),
                diffusivity(par.value + quantile * se),
            )
        else:
            stderr[out] = se
            lo, hi = value - quantile * se, value + quantile * se
        values[out] = value
        width = (hi - lo) / 2.0
        poor = not np.isfinite(width) or (value != 0 and width > profile_threshold * abs(value))
        if n_parameters > 1:
            method[out] = "covariance"
        if poor and n_parameters > 1:
            profiled = _profile_interval(result, name, confidence)
            if profiled is not None:
                lo, hi = (_external(name, v)[1] for v in profiled[:2])
                method[out] = profiled[2]
            elif not np.isfinite(width):
                lo, hi, method[out] = math.nan, math.nan, "unavailable"
            else:
                method[out] = "covariance (profile failed)"
        low[out], high[out] = lo, hi
        if par.min is not None and np.isfinite(par.min) and np.isclose(par.value, par.min):
            notes.append(f"{out} is at its lower bound {par.min:g}")
        if par.max is not None and np.isfinite(par.max) and np.isclose(par.value, par.max):
            notes.append(f"{out} is at its upper bound {par.max:g}")
    if not result.errorbars:
        notes.append("the covariance matrix could not be estimated")
    fit = FitResult(
        model=model,
        converged=True,
        message=str(result.message),
        values=values,
        stderr=stderr,
        ci_lower=low,
        ci_upper=high,
        ci_method=method,
        chisqr=float(result.chisqr),
        redchi=float(result.redchi),
        aic=float(result.aic),
        bic=float(result.bic),
        nfev=int(result.nfev),
        best_fit=np.asarray(result.best_fit, dtype=float),
        residual=data - np.asarray(result.best_fit, dtype=float),
        seconds=_time.perf_counter() - start,
        warnings=notes,
    )
    return fit, result


def fit_curve(
    t: ArrayLike,
    fraction: ArrayLike,
    *,
    model: str,
    sigma: ArrayLike | None = None,
    confidence: float = 0.95,
    profile_threshold: float = 0.25,
    robust: str = "none",
    max_nfev: int | None = None,
    source: str = "<data>",
    too_few: str = "raise",
) -> FitResult:
    """Fit ``model`` to one curve W'(t) (t in s). See the module docstring for what is reported.

    ``robust`` is "none" (least squares over every point), "outlier-test" (least squares, then
    the Bonferroni test of :func:`attrition.fitting.intervals.outlier` on the studentized
    residuals; a point it names is left out, the fit redone without it, and the point named in
    the warnings and in ``outliers``; at most one point, and only where the rest still has
    parameters + 2 points) or "bisquare" (Tukey's bisquare M-estimate with a MAD scale, by
    iteratively reweighted least squares: points far out get less weight, those beyond 4.685
    scales none and are named as outliers; any number of points, series of parameters + 3
    points or more). ``max_nfev`` caps the model evaluations (lmfit's default when None);
    a fit that reaches it has not converged. A series with fewer points than the model's
    parameters + 1 raises ValueError, or with ``too_few="fail"`` gives a failed fit saying so
    (a simulated run that stopped early: a result, not bad input).
    """
    x, data, s = _checked(t, fraction, sigma, source)
    if robust not in ROBUST:
        raise ValueError(f"robust must be one of {', '.join(ROBUST)}, got {robust!r}")
    lm = make_model(model)
    n_parameters = len(lm.param_names)
    if x.size < n_parameters + 1:
        message = (
            f"{source}: {x.size} point(s) are too few for the {model} model, which has "
            f"{n_parameters} parameter(s) and needs at least {n_parameters + 1} points"
        )
        if too_few == "fail":
            return _failed(model, message, x.size)
        raise ValueError(message)
    if not 0 < confidence < 1:
        raise ValueError(f"confidence must lie in (0, 1), got {confidence!r}")
    notes: list[str] = []
    if model == "diffusion" and (data > PLATEAU).any():
        notes.append(
            f"{np.count_nonzero(data > PLATEAU)} of {data.size} fractions exceed the plateau "
            f"1/2 of Eq. 3 (largest {data.max():.3g}): Eq. 3 cannot describe them"
        )
    options = {"confidence": confidence, "profile_threshold": profile_threshold,
               "max_nfev": max_nfev}  # fmt: skip
    fit, result = _least_squares(lm, model, x, data, s, notes=notes, **options)
    if robust == "none" or not fit.converged or x.size < n_parameters + 3:
        return fit
    if robust == "bisquare":
        return _bisquare(lm, model, x, data, s, fit, result, notes=notes, **options)
    weights = None if s is None else 1.0 / s
    residual = (data - result.best_fit) * (1.0 if weights is None else weights)
    found = intervals.outlier(residual, _jacobian(lm, result, x, weights))
    if found is None:
        return fit
    index, p_value = found
    keep = np.arange(x.size) != index
    note = (
        f"point {index} (t = {x[index]:.4g} s, W' = {data[index]:.4g}) left out as an outlier "
        f"(Bonferroni p = {p_value:.2g} < {intervals.OUTLIER_LEVEL:g} for its studentized "
        f"residual, {data[index] - result.best_fit[index]:+.3g} from the fit to every point)"
    )
    refit, again = _least_squares(lm, model, x[keep], data[keep], None if s is None else s[keep],
                                  notes=[*notes, note], **options)  # fmt: skip
    return _after_refit(refit, fit, again, x, data, [index])


def _after_refit(refit, fit, again, x: np.ndarray, data: np.ndarray, outliers: list[int]):
    """A refit without ``outliers``, completed: the first fit's cost added, the points named,
    and its curve and residuals over every point (NaN where the refit failed)."""
    refit.seconds += fit.seconds
    refit.nfev += fit.nfev
    refit.outliers = outliers
    if refit.converged:
        refit.best_fit = np.asarray(again.eval(t=x), dtype=float)
        refit.residual = data - refit.best_fit
    else:
        refit.best_fit = refit.residual = np.full(x.size, math.nan)
    return refit


HUBER_C: Final = 1.345
"""Huber's tuning constant (in robust scales): 95 % efficiency when the errors are normal."""
BISQUARE_C: Final = 4.685
"""Tukey's bisquare tuning constant (in robust scales): 95 % efficiency when the errors are
normal (Beaton & Tukey 1974; the default of MASS's ``rlm`` and of statsmodels' ``RLM``)."""
IRLS_ITERATIONS: Final = 100


def _robust_scale(residual: NDArray[np.float64]) -> float:
    """The MAD scale of residuals about 0, median |r| / 0.6745 (statsmodels' RLM): sigma for
    normal errors, whatever a few of the points are."""
    return float(np.median(np.abs(residual))) / 0.6745


def _irls_weight(u: NDArray[np.float64], psi: str) -> NDArray[np.float64]:
    """The IRLS weight psi(u) / u of Huber's or Tukey's bisquare psi at u = r / (c scale)."""
    a = np.abs(u)
    if psi == "huber":
        return np.where(a <= 1.0, 1.0, 1.0 / np.maximum(a, 1.0))
    return np.where(a < 1.0, (1.0 - a * a) ** 2, 0.0)


def _bisquare_bread(
    lm: lmfit.Model, x: NDArray[np.float64], values: NDArray[np.float64], names: list[str],
    fixed: dict[str, float], residual: NDArray[np.float64], base: NDArray[np.float64],
    scale: float, weight: NDArray[np.float64],
) -> float:  # fmt: skip
    """(sum w J^2 / sum psi' J^2)^2 of a one-parameter bisquare fit (1 for more parameters):
    the M-estimate's sandwich (Huber 1981, Sec. 7.6; bread sum psi'(u) J^2) over that of
    weighted least squares at the final weights w (bread sum w J^2); their meats are one. A
    point's weight falls as its residual grows, which the fixed weights ignore."""
    if len(names) != 1:
        return 1.0
    ((name,),) = (names,)
    h = 1e-6 * max(1.0, abs(float(values[0])))
    up = lm.func(x, **{name: float(values[0]) + h}, **fixed)
    down = lm.func(x, **{name: float(values[0]) - h}, **fixed)
    jacobian = np.asarray((up - down) / (2.0 * h), float) * base
    u = residual / (BISQUARE_C * scale)
    slope = np.where(np.abs(u) < 1.0, (1.0 - u * u) * (1.0 - 5.0 * u * u), 0.0)
    bread, fixed_bread = float(slope @ jacobian**2), float(weight @ jacobian**2)
    return (fixed_bread / bread) ** 2 if bread > 0 else 1.0


def _weighted(curve: Callable[[NDArray[np.float64]], NDArray[np.float64]],
              data: NDArray[np.float64], root: NDArray[np.float64]):  # fmt: skip
    """The weighted residual function (data - curve(v)) root of one IRLS step."""
    return lambda values: (data - curve(values)) * root


def _bisquare(
    lm: lmfit.Model, model: str, x: NDArray[np.float64], data: NDArray[np.float64],
    s: NDArray[np.float64] | None, fit: FitResult, result: lmfit.model.ModelResult, *,
    notes: list[str], **options: Any,
) -> FitResult:  # fmt: skip
    """The bisquare M-estimate (``robust="bisquare"``): iteratively reweighted least squares
    from the least-squares ``fit``, first with Huber's psi, then Tukey's bisquare, the scale
    the MAD of the (1/sigma-weighted) residuals at every step (as statsmodels' RLM and MASS's
    rlm). The points of weight 0 (|r| >= 4.685 scales) are named as outliers and left out; the
    rest are fitted by least squares at their final weights, which gives the estimate (the
    fixed point of the iteration) and its interval."""
    base = np.ones_like(data) if s is None else 1.0 / s
    n_parameters = len(lm.param_names)
    names = [name for name, par in result.params.items() if par.vary]
    low = [-np.inf if result.params[n].min is None else result.params[n].min for n in names]
    high = [np.inf if result.params[n].max is None else result.params[n].max for n in names]
    fixed = {n: p.value for n, p in result.params.items() if not p.vary}

    def curve(values: NDArray[np.float64]) -> NDArray[np.float64]:
        return np.asarray(lm.func(x, **dict(zip(names, values, strict=True)), **fixed), float)

    values = np.array([result.params[n].value for n in names])
    best_fit, weight, settled, scale = (
        np.asarray(result.best_fit, float),
        np.ones_like(data),
        False,
        math.nan,
    )
    for psi, c in (("huber", HUBER_C), ("bisquare", BISQUARE_C)):
        settled = False
        for _ in range(IRLS_ITERATIONS):
            residual = (data - best_fit) * base
            scale = _robust_scale(residual)
            if not scale > 0:  # more than half the points fitted exactly: nothing to weigh
                return fit
            weight = _irls_weight(residual / (c * scale), psi)
            if np.count_nonzero(weight) < n_parameters + 1:
                break
            step = optimize.least_squares(
                _weighted(curve, data, base * np.sqrt(weight)), values, bounds=(low, high),
                xtol=1e-12, ftol=1e-12,
            )  # fmt: skip
            if not (step.success and np.isfinite(step.x).all()):
                break
            moved = np.abs(step.x - values) <= 1e-9 * (1.0 + np.abs(values))
            values, best_fit = step.x, curve(step.x)
            if moved.all():
                settled = True
                break
        if not settled:
            break
    if not settled:
        notes = [*notes, "the bisquare iteration did not settle: the least-squares fit is given"]
        fit.warnings = notes
        return fit
    keep = weight > 0
    outliers = [int(i) for i in np.flatnonzero(~keep)]
    notes = list(notes)
    for i in outliers:
        notes.append(
            f"point {i} (t = {x[i]:.4g} s, W' = {data[i]:.4g}) left out as an outlier (bisquare "
            f"weight 0: residual {data[i] - best_fit[i]:+.3g}, beyond {BISQUARE_C:g} "
            f"times the robust scale {scale * (1.0 if s is None else s[i]):.3g})"
        )
    factor = _bisquare_bread(lm, x, values, names, fixed, residual, base, scale, weight)
    refit, again = _least_squares(lm, model, x[keep], data[keep], None if s is None else s[keep],
                                  notes=notes, robust_weights=weight[keep],
                                  variance_factor=factor, **options)  # fmt: skip
    return _after_refit(refit, fit, again, x, data, outliers)


def rise_end(t: ArrayLike, fraction: ArrayLike, level: float) -> float:
    """The first time (s) at which W' reaches ``level`` (0 < level <= 1) of its final value;
    NaN when the curve never rises (its final value is not > 0)."""
    x, y = np.asarray(t, dtype=float), np.asarray(fraction, dtype=float)
    if not 0 < level <= 1:
        raise ValueError(f"level must lie in (0, 1], got {level!r}")
    if y.size == 0 or not np.isfinite(y[-1]) or y[-1] <= 0:
        return math.nan
    return float(x[np.argmax(y >= level * y[-1])])


def fit_rise(
    t: ArrayLike, fraction: ArrayLike, *, model: str, level: float, source: str = "<data>",
    **options: Any,
) -> tuple[FitResult, float]:  # fmt: skip
    """Fit ``model`` over the rise of a curve only: the points up to :func:`rise_end` at
    ``level`` (a window the curve itself defines, not a chosen time). Returns the fit and the
    window's end (s). A curve that never rises, or whose rise holds too few points for the
    model, gives a failed fit (NaN values, a message saying why) and, for the former, NaN."""
    x, y, _ = _checked(t, fraction, None, source)
    end = rise_end(x, y, level)
    if not np.isfinite(end):
        return _failed(model, f"W' never rises above 0 (final W' = {y[-1]:.3g})", 0), end
    keep = x <= end
    needed = len(MODEL_PARAMETERS[model]) + 1
    if np.count_nonzero(keep) < needed:
        message = (
            f"{np.count_nonzero(keep)} point(s) up to t = {end:.3g} s, where W' reaches "
            f"{level:g} of its final value: too few for the {model} model (needs {needed})"
        )
        return _failed(model, message, 0), end
    return fit_curve(x[keep], y[keep], model=model, source=source, **options), end


def fit_series(
    series: xr.Dataset,
    models: Sequence[str] = ("diffusion", "gwyn", "first-order"),
    **options: Any,
) -> dict[str, FitResult]:
    """Fit every model to one series Dataset (``time`` in s, ``attrited_fraction``, ``sigma``?)."""
    sigma = series["sigma"].values if "sigma" in series else None
    source = str(series.attrs.get("series_id", "<series>"))
    return {
        name: fit_curve(
            series["time"].values,
            series["attrited_fraction"].values,
            model=name,
            sigma=sigma,
            source=source,
            **options,
        )
        for name in models
    }
