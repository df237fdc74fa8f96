"""Fits -> Dataset: the one builder of the fit variables every stage writes.

:func:`fit_variables` turns a table of :class:`attrition.fitting.fit.FitResult` (one row per
fitted curve, one column per model) into the variables of a fit file: best values, standard
errors and confidence bounds per parameter (D, K, m in 1/s, s^-m and 1), how each interval was
found, chi-square, reduced chi-square, AIC, BIC, model evaluations, wall time, whether the fit
converged and the optimiser's message, the best-fit curve and the residuals. A stage keeps the
ones it writes: :func:`fits_dataset` here (the literature series, dataset x model x parameter)
and :func:`attrition.bend.fits.fit_bend_runs` (the bend runs, run x parameter).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any, Final

import numpy as np
import xarray as xr
from numpy.typing import ArrayLike, NDArray

from attrition.fitting.names import MODEL_EQUATIONS, MODEL_PARAMETERS, PARAMETER_UNITS
from attrition.io.netcdf import text_variable, variable

if TYPE_CHECKING:
    from attrition.fitting.fit import FitResult

__all__ = ["fit_coords", "fit_variables", "fits_dataset", "padded"]

#: units of a variable along ``parameter`` (each parameter has its own)
MIXED_UNITS: Final = "see parameter_units"
NOT_A_PARAMETER: Final = "not a parameter of this model"


def padded(rows: Sequence[ArrayLike | None], n_point: int) -> NDArray[np.float64]:
    """Curves of different lengths as one (rows, ``n_point``) array, NaN-padded (a row that is
    None stays NaN)."""
    out = np.full((len(rows), n_point), math.nan)
    for i, row in enumerate(rows):
        if row is not None:
            values = np.asarray(row)
            out[i, : values.size] = values
    return out


def fit_coords(models: Sequence[str], parameters: Sequence[str]) -> dict[str, xr.Variable]:
    """The ``model``, ``parameter`` and ``parameter_units`` coordinates of a fit file."""
    return {
        "model": text_variable("model", list(models), "fitted model"),
        "parameter": text_variable("parameter", list(parameters), "model parameter"),
        "parameter_units": text_variable(
            "parameter",
            [PARAMETER_UNITS[p] for p in parameters],
            "units of each parameter (times in s)",
        ),
    }


def model_equations(models: Sequence[str]) -> xr.Variable:
    """The ``model_equation`` coordinate: each model's equation."""
    return text_variable("model", [MODEL_EQUATIONS[m] for m in models], "model")


def fit_variables(
    fits: Sequence[Sequence[FitResult]],
    *,
    entry: str,
    parameters: Sequence[str],
    per_model: bool,
    n_point: int,
    confidence: float,
    value_long_name: str = "best-fit parameter value",
    warnings_in_message: bool = False,
) -> dict[str, xr.Variable]:
    """Every fit variable of the table ``fits[i][j]`` (curve i along dimension ``entry``, model j
    along ``model``).

    Parameter variables (value, stderr, ci_lower, ci_upper, ci_method) lie along ``parameter``
    (the names ``parameters``): with ``per_model`` as (entry, model, parameter), NaN where a
    parameter is not the model's; else as (entry, parameter), each parameter filled by the model
    that has it. Per-fit variables (chisqr, redchi, aic, bic, nfev, fit_seconds, converged,
    message, and warning unless ``warnings_in_message`` appends the warnings to the message) lie
    along (entry, model), curves (best_fit, residual) along (entry, model, point), NaN-padded to
    ``n_point``.
    """
    n_entry = len(fits)
    n_model = len(fits[0]) if fits else 0
    n_par = len(parameters)
    shape = (n_entry, n_model, n_par) if per_model else (n_entry, n_par)

    value, stderr, lower, upper = (np.full(shape, math.nan) for _ in range(4))
    ci_method = np.full(shape, NOT_A_PARAMETER, dtype=object)
    scalars = {k: np.full((n_entry, n_model), math.nan) for k in ("chisqr", "redchi", "aic", "bic")}
    seconds = np.full((n_entry, n_model), math.nan)
    nfev = np.zeros((n_entry, n_model), dtype=np.int64)
    converged = np.zeros((n_entry, n_model), dtype=np.int8)
    message = np.full((n_entry, n_model), "", dtype=object)
    warning = np.full((n_entry, n_model), "", dtype=object)
    best_fit = np.full((n_entry, n_model, n_point), math.nan)
    residual = np.full((n_entry, n_model, n_point), math.nan)

    for i, row in enumerate(fits):
        for j, fit in enumerate(row):
            for name, v in fit.values.items():
                k = list(parameters).index(name)
                at = (i, j, k) if per_model else (i, k)
                value[at] = v
                stderr[at] = fit.stderr[name]
                lower[at] = fit.ci_lower[name]
                upper[at] = fit.ci_upper[name]
                ci_method[at] = fit.ci_method[name]
            for key, column in scalars.items():
                column[i, j] = getattr(fit, key)
            seconds[i, j] = fit.seconds
            nfev[i, j] = fit.nfev
            converged[i, j] = int(fit.converged)
            notes = "; ".join(fit.warnings)
            if warnings_in_message:
                message[i, j] = fit.message + ("; " + notes if fit.warnings else "")
            else:
                message[i, j] = fit.message
                warning[i, j] = notes
            n = fit.best_fit.size
            best_fit[i, j, :n] = fit.best_fit
            residual[i, j, :n] = fit.residual

    level = f"{100 * confidence:g} %"
    par_dims = (entry, "model", "parameter") if per_model else (entry, "parameter")
    fit_dims = (entry, "model")
    curve_dims = (entry, "model", "point")
    out = {
        "value": variable(par_dims, value, MIXED_UNITS, value_long_name),
        "stderr": variable(par_dims, stderr, MIXED_UNITS, "standard error"),
        "ci_lower": variable(par_dims, lower, MIXED_UNITS, f"lower {level} bound"),
        "ci_upper": variable(par_dims, upper, MIXED_UNITS, f"upper {level} bound"),
        "ci_method": text_variable(
            par_dims, ci_method, "how the confidence interval was found (covariance or profile)"
        ),
        "chisqr": variable(fit_dims, scalars["chisqr"], "1", "chi-square"),
        "redchi": variable(fit_dims, scalars["redchi"], "1", "reduced chi-square"),
        "aic": variable(fit_dims, scalars["aic"], "1", "Akaike information criterion"),
        "bic": variable(fit_dims, scalars["bic"], "1", "Bayesian information criterion"),
        "nfev": variable(fit_dims, nfev, "1", "model evaluations"),
        "fit_seconds": variable(fit_dims, seconds, "s", "wall time of the fit"),
        "converged": variable(
            fit_dims, converged, "1", "fit converged (1) or not (0)", flag_values=[0, 1]
        ),
        "message": text_variable(
            fit_dims,
            message,
            "optimiser message and warnings" if warnings_in_message else "optimiser message",
        ),
        "best_fit": variable(curve_dims, best_fit, "1", "best-fit W'"),
        "residual": variable(curve_dims, residual, "1", "observed minus best-fit W'"),
    }
    if not warnings_in_message:
        out["warning"] = text_variable(fit_dims, warning, "warnings about the fit (empty if none)")
    return out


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

#: the fit variables of a literature fit file, in the order written
_LITERATURE_FIT_VARIABLES: Final = (
    *("value", "stderr", "ci_lower", "ci_upper", "ci_method", "chisqr", "redchi", "aic", "bic"),
    *("nfev", "fit_seconds", "converged", "message", "warning"),
)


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
    n_point = max(s.sizes["point"] for s in series)
    parameters = list(dict.fromkeys(p for m in models for p in MODEL_PARAMETERS[m]))
    fitted = fit_variables(
        [[fits[name] for name in models] for fits in results],
        entry="dataset",
        parameters=parameters,
        per_model=True,
        n_point=n_point,
        confidence=confidence,
    )
    n_points = np.array([s.sizes["point"] for s in series], dtype=np.int64)
    time = padded([s["time"].values for s in series], n_point)
    observed = padded([s["attrited_fraction"].values for s in series], n_point)
    sigma = padded([s["sigma"].values if "sigma" in s else None for s in series], n_point)

    reported = np.array([float(s.attrs.get("reported_D", math.nan)) for s in series])
    coords: dict[str, Any] = {
        "dataset": text_variable("dataset", ids, "literature series id"),
        **fit_coords(models, parameters),
        "model_equation": model_equations(models),
    }
    for key, (long_name, units) in _SERIES_COORDS.items():
        if units is None:
            column = [str(s.attrs.get(key, "not given")) for s in series]
            coords[key] = text_variable("dataset", np.array(column, dtype=object), long_name)
        else:
            column = [float(s.attrs.get(key, math.nan)) for s in series]
            coords[key] = variable("dataset", np.array(column, dtype=float), units, long_name)

    value = fitted["value"].values
    if "diffusion" in models:
        ratio = value[:, models.index("diffusion"), parameters.index("D")] / reported
    else:
        ratio = np.full_like(reported, math.nan)
    above = np.array([int(s.attrs.get("n_above_plateau", 0)) for s in series])
    data_vars = {
        **{name: fitted[name] for name in _LITERATURE_FIT_VARIABLES},
        "reported_D": variable(
            "dataset", reported, "s-1", "attrition diffusivity D reported by Lim & Wang 2005"
        ),
        "D_fitted_over_reported": variable(
            "dataset", ratio, "1", "fitted D of Eq. 3 divided by the D reported in the paper"
        ),
        "n_points": variable("dataset", n_points, "1", "points fitted"),
        "n_above_plateau": variable(
            "dataset", above, "1", "points with W' above the plateau 1/2 of Eq. 3"
        ),
        "time": variable(("dataset", "point"), time, "s", "attrition time"),
        "observed": variable(
            ("dataset", "point"), observed, "1", "attrited fraction fitted (NaN pads short series)"
        ),
        "sigma": variable(
            ("dataset", "point"),
            sigma,
            "1",
            "standard uncertainty of the fraction (NaN: none given)",
        ),
        "best_fit": fitted["best_fit"],
        "residual": fitted["residual"],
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
