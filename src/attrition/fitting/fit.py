"""Least-squares fits of attrition curves: Eq. 3 (one parameter, D), Gwyn (K, m), first order.

Thin :class:`lmfit.Model` wrappers around the pure functions of :mod:`attrition.model`:

``diffusion``    W' = Eq. 3 at D, fitted as ``log10_D`` (so D > 0 without a bound) with the
                 analytic Jacobian ``dW'/dlog10_D = ln(10) D dW'/dD``
                 (:func:`attrition.model.d_attrited_fraction_d_D`). Its plateau is 1/2: data
                 above 1/2 cannot be reached, and such fits carry a warning.
``gwyn``         W' = K t^m (Gwyn 1969), K >= 0, 0 < m <= 10.
``first-order``  W' = w_inf (1 - exp(-k t)) (Paramanathan & Bridgwater 1983), k >= 0,
                 0 <= w_inf <= 1.

Times are in seconds, so D and k are in 1/s and K in s^-m.

Every fit reports best values, standard errors, a confidence interval (95 % by default),
chi-square, reduced chi-square, AIC, BIC, the best-fit curve and residuals. Intervals come from
the covariance matrix (Student t quantile; for D, symmetric in log10 D) unless the curvature is
poor, that is the covariance interval is wider than ``profile_threshold`` of the value or the
covariance is missing, in which case lmfit's profile-likelihood ``conf_interval`` is used; the
method used is stored with every interval. With measurement uncertainties ``sigma`` the weights
are 1/sigma and the errors are taken as given (``scale_covar=False``: the reduced chi-square then
tests them); without, the errors are scaled by the reduced chi-square.

A fit that does not converge is stored with ``converged = 0``, NaN values and lmfit's message,
never as numbers. A series with fewer points than parameters + 1 is refused.
"""

from __future__ import annotations

import math
import time as _time
import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Final

import lmfit
import numpy as np
import xarray as xr
from numpy.typing import ArrayLike, NDArray
from scipy import stats

from attrition.model import PLATEAU, attrited_fraction, d_attrited_fraction_d_D, first_order, gwyn

__all__ = [
    "MODEL_NAMES",
    "PARAMETERS",
    "PARAMETER_UNITS",
    "DiffusionModel",
    "FirstOrderModel",
    "FitResult",
    "GwynModel",
    "fit_curve",
    "fit_series",
    "fits_dataset",
    "make_model",
]

MODEL_NAMES: Final = ("diffusion", "gwyn", "first-order")
PARAMETERS: Final = ("D", "K", "m", "k", "w_inf")
PARAMETER_UNITS: Final = {"D": "s-1", "K": "s-m", "m": "1", "k": "s-1", "w_inf": "1"}
MODEL_PARAMETERS: Final = {"diffusion": ("D",), "gwyn": ("K", "m"), "first-order": ("k", "w_inf")}
MODEL_EQUATIONS: Final = {
    "diffusion": "W' = Eq. 3 of Lim & Wang (2005) at D",
    "gwyn": "W' = K t^m (Gwyn 1969)",
    "first-order": "W' = w_inf (1 - exp(-k t)) (Paramanathan & Bridgwater 1983)",
}

_LN10: Final = math.log(10.0)
_LOG10_D_LIMIT: Final = 300.0  # keeps 10**log10_D finite while the optimiser explores


# --------------------------------------------------------------------------------------------
# model functions and lmfit Models


def _diffusivity(log10_D: float) -> float:
    return 10.0 ** float(np.clip(log10_D, -_LOG10_D_LIMIT, _LOG10_D_LIMIT))


def diffusion_of_log10_D(t: ArrayLike, log10_D: float) -> NDArray[np.float64]:
    """Eq. 3 as a function of log10(D / (1/s)); t in s."""
    return np.asarray(attrited_fraction(t, _diffusivity(log10_D)), dtype=float)


def _diffusion_residual_jacobian(
    params: lmfit.Parameters, data: NDArray[np.float64], weights: Any, **kwargs: Any
) -> NDArray[np.float64]:
    """d[(data - model) weights]/d log10_D, shape (n, 1): minus the analytic model derivative."""
    D = _diffusivity(params["log10_D"].value)
    derivative = _LN10 * D * np.asarray(d_attrited_fraction_d_D(kwargs["t"], D), dtype=float)
    column = -derivative if weights is None else -derivative * weights
    return column[:, np.newaxis]


def _positive(t: NDArray[np.float64], y: NDArray[np.float64]) -> NDArray[np.bool_]:
    return (t > 0) & (y > 0)


class DiffusionModel(lmfit.Model):
    """Eq. 3 with one parameter, ``log10_D`` (D in 1/s); analytic Jacobian via :meth:`jacobian`."""

    jacobian: Callable[..., NDArray[np.float64]] = staticmethod(_diffusion_residual_jacobian)

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(diffusion_of_log10_D, independent_vars=["t"], **kwargs)

    def guess(self, data: ArrayLike, t: ArrayLike, **kwargs: Any) -> lmfit.Parameters:
        """Best log10 D on a grid spanning every D t scale the times can resolve."""
        y, x = np.asarray(data, float), np.asarray(t, float)
        positive_t = x[x > 0]
        if positive_t.size == 0:
            return self.make_params(log10_D=0.0)
        low = math.log10(1e-6 / positive_t.max())
        high = math.log10(1e2 / positive_t.min())
        grid = np.linspace(low, high, 121)
        cost = [np.sum((diffusion_of_log10_D(x, g) - y) ** 2) for g in grid]
        return self.make_params(log10_D=float(grid[int(np.argmin(cost))]))


class GwynModel(lmfit.Model):
    """Gwyn's power law W' = K t^m."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(gwyn, independent_vars=["t"], **kwargs)
        self.set_param_hint("K", min=0.0)
        self.set_param_hint("m", min=1e-6, max=10.0)

    def guess(self, data: ArrayLike, t: ArrayLike, **kwargs: Any) -> lmfit.Parameters:
        """A straight line through log W' against log t."""
        y, x = np.asarray(data, float), np.asarray(t, float)
        keep = _positive(x, y)
        if np.count_nonzero(keep) >= 2 and np.ptp(np.log(x[keep])) > 0:
            slope, intercept = np.polyfit(np.log(x[keep]), np.log(y[keep]), 1)
            m = float(np.clip(slope, 0.01, 5.0))
            return self.make_params(K=math.exp(intercept), m=m)
        return self.make_params(K=max(float(np.nanmax(y)), 1e-6), m=0.5)


class FirstOrderModel(lmfit.Model):
    """First-order kinetics W' = w_inf (1 - exp(-k t))."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(first_order, independent_vars=["t"], **kwargs)
        self.set_param_hint("k", min=0.0)
        self.set_param_hint("w_inf", min=0.0, max=1.0)

    def guess(self, data: ArrayLike, t: ArrayLike, **kwargs: Any) -> lmfit.Parameters:
        """w_inf a little above the largest W'; k from the time W' reaches half of it."""
        y, x = np.asarray(data, float), np.asarray(t, float)
        top = float(np.clip(1.2 * np.nanmax(y), 1e-6, 1.0))
        half = x[y >= 0.5 * np.nanmax(y)]
        t_half = float(half[half > 0].min()) if np.any(half > 0) else float(np.max(x) or 1.0)
        return self.make_params(k=math.log(2.0) / t_half, w_inf=top)


_MODELS: Final = {"diffusion": DiffusionModel, "gwyn": GwynModel, "first-order": FirstOrderModel}


def make_model(name: str) -> lmfit.Model:
    """The lmfit Model called ``name`` (one of :data:`MODEL_NAMES`)."""
    try:
        return _MODELS[name]()
    except KeyError:
        raise ValueError(f"unknown model {name!r}; choose from {', '.join(MODEL_NAMES)}") from None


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


def _external(model: str, name: str, value: float) -> tuple[str, float]:
    """lmfit parameter -> reported parameter (log10_D -> D)."""
    if model == "diffusion":
        return "D", _diffusivity(value)
    return name, value


def _profile_interval(result: lmfit.model.ModelResult, name: str, level: float):
    """lmfit's profile-likelihood interval for ``name`` as (low, high, method), or None.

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


def fit_curve(
    t: ArrayLike,
    fraction: ArrayLike,
    *,
    model: str,
    sigma: ArrayLike | None = None,
    confidence: float = 0.95,
    profile_threshold: float = 0.25,
    max_nfev: int | None = None,
    source: str = "<data>",
) -> FitResult:
    """Fit ``model`` to one curve W'(t) (t in s). See the module docstring for what is reported.

    ``max_nfev`` caps the model evaluations (lmfit's default when None); a fit that reaches it
    has not converged. Raises ValueError for a series with fewer points than the model's
    parameters + 1.
    """
    x, data, s = _checked(t, fraction, sigma, source)
    lm = make_model(model)
    n_parameters = len(lm.param_names)
    if x.size < n_parameters + 1:
        raise ValueError(
            f"{source}: {x.size} point(s) are too few for the {model} model, which has "
            f"{n_parameters} parameter(s) and needs at least {n_parameters + 1} points"
        )
    if not 0 < confidence < 1:
        raise ValueError(f"confidence must lie in (0, 1), got {confidence!r}")
    weights = None if s is None else 1.0 / s
    fit_kws: dict[str, Any] = {"xtol": 1e-12, "ftol": 1e-12}
    if model == "diffusion":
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
    notes: list[str] = []
    if model == "diffusion" and (data > PLATEAU).any():
        notes.append(
            f"{np.count_nonzero(data > PLATEAU)} of {data.size} fractions exceed the plateau "
            f"1/2 of Eq. 3 (largest {data.max():.3g}): Eq. 3 cannot describe them"
        )
    converged = bool(result.success) and all(
        np.isfinite(p.value) for p in result.params.values() if p.vary
    )
    message = _failure_message(result)
    if converged and model == "diffusion":
        log10_D = result.params["log10_D"].value
        if abs(log10_D) >= _LOG10_D_LIMIT - 1.0:
            converged = False
            message = (
                f"did not converge: D ran off to 1e{log10_D:+.0f} 1/s "
                "(the data do not constrain Eq. 3: all zero, or all at the plateau)"
            )
    names = MODEL_PARAMETERS[model]
    nan = dict.fromkeys(names, math.nan)
    if not converged:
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
            nfev=int(result.nfev),
            best_fit=np.full_like(data, math.nan),
            residual=np.full_like(data, math.nan),
            seconds=_time.perf_counter() - start,
            warnings=notes,
        )

    dof = max(x.size - n_parameters, 1)
    quantile = float(stats.t.ppf(0.5 + confidence / 2.0, dof))
    values, stderr, low, high, method = {}, {}, {}, {}, {}
    for name, par in result.params.items():
        out, value = _external(model, name, par.value)
        se = par.stderr if par.stderr is not None and np.isfinite(par.stderr) else math.nan
        if model == "diffusion":
            # interval symmetric in log10 D, mapped to D; standard error by the delta method
            stderr[out] = _LN10 * value * se
            lo, hi = (
                _diffusivity(par.value - quantile * se),
                _diffusivity(par.value + quantile * se),
            )
        else:
            stderr[out] = se
            lo, hi = value - quantile * se, value + quantile * se
        values[out] = value
        width = (hi - lo) / 2.0
        poor = not np.isfinite(width) or (value != 0 and width > profile_threshold * abs(value))
        method[out] = "covariance"
        if poor:
            profiled = _profile_interval(result, name, confidence)
            if profiled is not None:
                lo, hi = (_external(model, name, v)[1] for v in profiled[:2])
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
    return FitResult(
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


# --------------------------------------------------------------------------------------------
# many series, many models -> one Dataset


def fit_series(
    series: xr.Dataset, models: Sequence[str] = MODEL_NAMES, **options: Any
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


_SERIES_COORDS: Final = {
    # attribute: (long_name, units or None for text)
    "kind": ("digitised points, or the paper's reported curve (not measured)", None),
    "material": ("material", None),
    "size": ("particle size as stated in the paper", None),
    "system": ("attrition system", None),
    "condition_quantity": ("quantity that sets the operating condition", None),
    "condition_value": ("value of the operating condition", "see condition_units"),
    "condition_units": ("units of condition_value", None),
    "condition_label": ("operating condition", None),
    "citation": ("source of the series", None),
    "reference_number": ("number of the source in the reference list of Lim & Wang 2005", "1"),
    "paper_figure": ("figure of Lim & Wang 2005 the series belongs to", None),
    "paper_marker": ("matplotlib marker of the paper's symbol", None),
    "time_axis_units": ("units of the time axis of the digitised figure", None),
    "window_start_s": ("start of the time window of the reported curve", "s"),
    "window_stop_s": ("end of the time window of the reported curve", "s"),
    "window_chosen_by": ("who chose the time window", None),
    "points_file": ("digitised CSV the points came from", None),
    "description": ("what the series holds", None),
}


def fits_dataset(
    series: Sequence[xr.Dataset],
    results: Sequence[Mapping[str, FitResult]],
    *,
    confidence: float = 0.95,
) -> xr.Dataset:
    """One Dataset (dataset x model x parameter) of every fit, with each series' metadata.

    ``results[i]`` maps model names to the fits of ``series[i]``; every series must have been
    fitted with the same models.
    """
    if len(series) != len(results) or not series:
        raise ValueError("need one mapping of fits per series, and at least one series")
    models = list(results[0])
    if any(list(r) != models for r in results):
        raise ValueError("every series must be fitted with the same models, in the same order")
    ids = [str(s.attrs.get("series_id", f"series_{i}")) for i, s in enumerate(series)]
    if len(set(ids)) != len(ids):
        raise ValueError(f"series ids must be unique, got {ids}")
    n_series, n_models, n_par = len(series), len(models), len(PARAMETERS)
    n_point = max(s.sizes["point"] for s in series)

    def grid(*shape: int, fill: Any = math.nan, dtype: Any = float) -> NDArray[Any]:
        return np.full(shape, fill, dtype=dtype)

    value, stderr, lower, upper = (grid(n_series, n_models, n_par) for _ in range(4))
    ci_method = grid(n_series, n_models, n_par, fill="not a parameter of this model", dtype=object)
    scalars = {k: grid(n_series, n_models) for k in ("chisqr", "redchi", "aic", "bic", "seconds")}
    nfev = grid(n_series, n_models, fill=0, dtype=np.int64)
    converged = grid(n_series, n_models, fill=0, dtype=np.int8)
    message = grid(n_series, n_models, fill="", dtype=object)
    warning = grid(n_series, n_models, fill="", dtype=object)
    best_fit, residual = grid(n_series, n_models, n_point), grid(n_series, n_models, n_point)
    time, observed, sigma = (grid(n_series, n_point) for _ in range(3))
    n_points = np.zeros(n_series, dtype=np.int64)

    for i, (s, fits) in enumerate(zip(series, results, strict=True)):
        n = s.sizes["point"]
        n_points[i] = n
        time[i, :n] = s["time"].values
        observed[i, :n] = s["attrited_fraction"].values
        if "sigma" in s:
            sigma[i, :n] = s["sigma"].values
        for j, name in enumerate(models):
            fit = fits[name]
            for name_p, v in fit.values.items():
                k = PARAMETERS.index(name_p)
                value[i, j, k] = v
                stderr[i, j, k] = fit.stderr[name_p]
                lower[i, j, k] = fit.ci_lower[name_p]
                upper[i, j, k] = fit.ci_upper[name_p]
                ci_method[i, j, k] = fit.ci_method[name_p]
            for key in ("chisqr", "redchi", "aic", "bic", "seconds"):
                scalars[key][i, j] = getattr(fit, key)
            nfev[i, j] = fit.nfev
            converged[i, j] = int(fit.converged)
            message[i, j] = fit.message
            warning[i, j] = "; ".join(fit.warnings)
            best_fit[i, j, :n] = fit.best_fit
            residual[i, j, :n] = fit.residual

    reported = np.array([float(s.attrs.get("reported_D", math.nan)) for s in series])
    level = f"{100 * confidence:g} %"
    par_dims = ("dataset", "model", "parameter")
    fit_dims = ("dataset", "model")
    mixed = "see parameter_units"
    coords: dict[str, Any] = {
        "dataset": ("dataset", ids, {"long_name": "literature series id"}),
        "model": ("model", models, {"long_name": "fitted model"}),
        "parameter": ("parameter", list(PARAMETERS), {"long_name": "model parameter"}),
        "parameter_units": (
            "parameter",
            [PARAMETER_UNITS[p] for p in PARAMETERS],
            {"long_name": "units of each parameter (times in s)"},
        ),
        "model_equation": ("model", [MODEL_EQUATIONS[m] for m in models], {"long_name": "model"}),
    }
    for key, (long_name, units) in _SERIES_COORDS.items():
        attrs = {"long_name": long_name}
        if units is None:
            column = [str(s.attrs.get(key, "not given")) for s in series]
        else:
            attrs["units"] = units
            column = [float(s.attrs.get(key, math.nan)) for s in series]
        coords[key] = ("dataset", np.array(column, dtype=object if units is None else float), attrs)

    if "diffusion" in models:
        ratio = value[:, models.index("diffusion"), PARAMETERS.index("D")] / reported
    else:
        ratio = np.full_like(reported, math.nan)
    data_vars = {
        "value": (par_dims, value, {"units": mixed, "long_name": "best-fit parameter value"}),
        "stderr": (par_dims, stderr, {"units": mixed, "long_name": "standard error"}),
        "ci_lower": (par_dims, lower, {"units": mixed, "long_name": f"lower {level} bound"}),
        "ci_upper": (par_dims, upper, {"units": mixed, "long_name": f"upper {level} bound"}),
        "ci_method": (
            par_dims,
            ci_method,
            {"long_name": "how the confidence interval was found (covariance or profile)"},
        ),
        "chisqr": (fit_dims, scalars["chisqr"], {"units": "1", "long_name": "chi-square"}),
        "redchi": (fit_dims, scalars["redchi"], {"units": "1", "long_name": "reduced chi-square"}),
        "aic": (
            fit_dims,
            scalars["aic"],
            {"units": "1", "long_name": "Akaike information criterion"},
        ),
        "bic": (
            fit_dims,
            scalars["bic"],
            {"units": "1", "long_name": "Bayesian information criterion"},
        ),
        "nfev": (fit_dims, nfev, {"units": "1", "long_name": "model evaluations"}),
        "fit_seconds": (
            fit_dims,
            scalars["seconds"],
            {"units": "s", "long_name": "wall time of the fit"},
        ),
        "converged": (
            fit_dims,
            converged,
            {"units": "1", "long_name": "fit converged (1) or not (0)", "flag_values": [0, 1]},
        ),
        "message": (fit_dims, message, {"long_name": "optimiser message"}),
        "warning": (fit_dims, warning, {"long_name": "warnings about the fit (empty if none)"}),
        "reported_D": (
            "dataset",
            reported,
            {"units": "s-1", "long_name": "attrition diffusivity D reported by Lim & Wang 2005"},
        ),
        "D_fitted_over_reported": (
            "dataset",
            ratio,
            {"units": "1", "long_name": "fitted D of Eq. 3 divided by the D reported in the paper"},
        ),
        "n_points": ("dataset", n_points, {"units": "1", "long_name": "points fitted"}),
        "n_above_plateau": (
            "dataset",
            np.array([int(s.attrs.get("n_above_plateau", 0)) for s in series]),
            {"units": "1", "long_name": "points with W' above the plateau 1/2 of Eq. 3"},
        ),
        "time": (("dataset", "point"), time, {"units": "s", "long_name": "attrition time"}),
        "observed": (
            ("dataset", "point"),
            observed,
            {"units": "1", "long_name": "attrited fraction fitted (NaN pads short series)"},
        ),
        "sigma": (
            ("dataset", "point"),
            sigma,
            {"units": "1", "long_name": "standard uncertainty of the fraction (NaN: none given)"},
        ),
        "best_fit": (
            ("dataset", "model", "point"),
            best_fit,
            {"units": "1", "long_name": "best-fit W'"},
        ),
        "residual": (
            ("dataset", "model", "point"),
            residual,
            {"units": "1", "long_name": "observed minus best-fit W'"},
        ),
    }
    return xr.Dataset(
        data_vars,
        coords=coords,
        attrs={
            "confidence_level": confidence,
            "kinds": (
                "digitised: points read from a source figure; user_data: a user's own CSV; "
                "reported_curve: NOT MEASURED, Eq. 3 at the D reported by Lim & Wang (2005), so "
                "its diffusion fit is trivial"
            ),
        },
    )
