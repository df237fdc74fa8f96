"""What sets D: laws of D against granular temperature, the variance each candidate explains, and
the gas velocity that best reproduces the paper's D.

All on log10 D (D spans decades; the seed spread is roughly a constant factor), over the sweep
runs that attrite (D finite and positive) and whose bend ran to its end (:func:`usable_D`):

* :func:`fit_laws`: D against one temperature-like quantity T by three laws (:data:`LAWS`):
  ``power`` D = A T^b; ``threshold`` D = A (T - T_c)^b, zero below T_c (Ghadiri's model has a
  threshold speed, so attrition could switch on at a temperature); ``activation`` D = A
  exp(-T_a / T) (how a mass diffusivity depends on temperature in the Arrhenius picture).
  Least squares in log10 D (lmfit), compared by AIC = n ln(RSS / n) + 2 k, and their Akaike
  weights.
* :func:`variance_explained`: the share R^2 of the variance of log10 D that a straight line in
  log10 of each candidate (:data:`CANDIDATES`) explains, with its slope: one candidate at a time.
* :func:`best_velocity`: the superficial gas velocity at which the sweep's seed-mean D best
  reproduces the paper's three D values, least squares in log10 D, on the sweep's grid and
  between its points (log D linear in log U).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Final

import numpy as np
import xarray as xr

from attrition.bend.variants import PAPER_D
from attrition.io.netcdf import text_variable, variable

__all__ = [
    "CANDIDATES",
    "LAWS",
    "TEMPERATURES",
    "best_velocity",
    "fit_laws",
    "seed_scatter",
    "sweep_analysis",
    "usable_D",
    "variance_explained",
    "variance_explained_with",
]


def _power(T: np.ndarray, log10_A: float, b: float) -> np.ndarray:
    return log10_A + b * np.log10(T)


def _threshold(T: np.ndarray, log10_A: float, b: float, T_c: float) -> np.ndarray:
    with np.errstate(invalid="ignore", divide="ignore"):
        return log10_A + b * np.log10(np.maximum(T - T_c, 1e-300))


def _activation(T: np.ndarray, log10_A: float, T_a: float) -> np.ndarray:
    return log10_A - T_a / (T * math.log(10.0))


#: the laws of log10 D against T: name -> (function, parameters, formula)
LAWS: Final[dict[str, tuple[Callable[..., np.ndarray], tuple[str, ...], str]]] = {
    "power": (_power, ("log10_A", "b"), "D = A T^b"),
    "threshold": (_threshold, ("log10_A", "b", "T_c"), "D = A (T - T_c)^b for T > T_c, else 0"),
    "activation": (_activation, ("log10_A", "T_a"), "D = A exp(-T_a / T)"),
}
_LAW_PARAMETERS: Final = ("log10_A", "b", "T_c", "T_a")

#: the temperature-like quantities the laws are fitted against (variables of the summary)
TEMPERATURES: Final = (
    "developed_granular_temperature",
    "developed_near_top_granular_temperature",
    "bend_near_wall_granular_temperature",
)

#: the candidates whose explained variance of log10 D is reported (variables of the summary,
#: and the two grid coordinates for reference)
CANDIDATES: Final = (
    *TEMPERATURES,
    "wall_mean_impact_speed",
    "pair_mean_impact_speed",
    "fraction_above_chipping",
    "developed_solids_fraction",
    "bend_near_wall_solids_fraction",
    "developed_solids_velocity",
    "velocity",
    "restitution",
)


def usable_D(summary: xr.Dataset, D_name: str) -> xr.DataArray:
    """The runs' ``D_name``, NaN where it is not positive or the bend stopped early (its D is
    of the part it ran, not of the bend)."""
    D = summary[D_name]
    keep = D > 0
    if "completed" in summary:
        keep = keep & (summary.completed == 1)
    return D.where(keep)


def _points(summary: xr.Dataset, D_name: str, x_name: str) -> tuple[np.ndarray, np.ndarray]:
    """log10 D and x of every run where both are finite and positive (bends run to their end)."""
    D, x = xr.broadcast(usable_D(summary, D_name), summary[x_name])
    D, x = D.values.ravel(), x.values.ravel()
    ok = np.isfinite(D) & (D > 0) & np.isfinite(x) & (x > 0)
    return np.log10(D[ok]), x[ok]


def variance_explained(summary: xr.Dataset, D_name: str, candidate: str) -> dict[str, float]:
    """R^2, slope and intercept of log10 D = a + s log10 x over the runs (``n``: how many);
    NaN where fewer than three."""
    y, x = _points(summary, D_name, candidate)
    if y.size < 3 or np.ptp(x) == 0:
        return {"r_squared": math.nan, "slope": math.nan, "intercept": math.nan, "n": y.size}
    slope, intercept = np.polyfit(np.log10(x), y, 1)
    residual = y - (intercept + slope * np.log10(x))
    total = np.sum((y - y.mean()) ** 2)
    return {
        "r_squared": float(1.0 - residual @ residual / total) if total > 0 else math.nan,
        "slope": float(slope),
        "intercept": float(intercept),
        "n": y.size,
    }


def variance_explained_with(
    summary: xr.Dataset, D_name: str, candidate: str, other: str = "restitution"
) -> float:
    """R^2 of log10 D = a + s log10 x + c log10 y, ``y`` the ``other`` variable, over the runs
    where all three are usable: what ``candidate`` leaves for ``other`` to explain (if D
    collapsed on the candidate alone, adding ``other`` would add nothing beyond noise)."""
    D, x, y = xr.broadcast(usable_D(summary, D_name), summary[candidate], summary[other])
    D, x, y = (a.values.ravel() for a in (D, x, y))
    ok = np.isfinite(D) & np.isfinite(x) & (x > 0) & np.isfinite(y) & (y > 0)
    if ok.sum() < 4:
        return math.nan
    design = np.column_stack([np.ones(ok.sum()), np.log10(x[ok]), np.log10(y[ok])])
    target = np.log10(D[ok])
    coefficients, *_ = np.linalg.lstsq(design, target, rcond=None)
    residual = target - design @ coefficients
    total = np.sum((target - target.mean()) ** 2)
    return float(1.0 - residual @ residual / total) if total > 0 else math.nan


def fit_laws(T: np.ndarray, log10_D: np.ndarray) -> dict[str, dict[str, float]]:
    """Each law of :data:`LAWS` fitted to (T, log10 D): its parameters, ``rss``, ``aic``,
    ``rms`` (log10 units), ``delta_aic`` (to the best law), ``weight`` (Akaike), and a
    ``message``; a law with at least as many parameters as points is not fitted (NaN)."""
    import lmfit  # the fit: this function only

    n = T.size
    out: dict[str, dict[str, float]] = {}
    for name, (function, parameters, _) in LAWS.items():
        result: dict[str, float] = dict.fromkeys(_LAW_PARAMETERS, math.nan)
        result.update(rss=math.nan, aic=math.nan, rms=math.nan, message="")
        if n <= len(parameters) or np.ptp(T) == 0:
            result["message"] = f"not fitted: {n} points for {len(parameters)} parameters"
            out[name] = result
            continue
        slope, intercept = np.polyfit(np.log10(T), log10_D, 1)
        start = {"log10_A": intercept, "b": slope, "T_c": 0.5 * T.min(), "T_a": T.mean()}
        model = lmfit.Model(function, independent_vars=["T"])
        params = model.make_params(**{p: start[p] for p in parameters})
        if "T_c" in parameters:
            params["T_c"].set(min=0.0, max=(1.0 - 1e-9) * T.min())
        if "T_a" in parameters:
            params["T_a"].set(min=0.0)
        fit = model.fit(log10_D, params, T=T)
        rss = float(np.sum(fit.residual**2))
        for p in parameters:
            result[p] = float(fit.params[p].value)
        result.update(
            rss=rss,
            aic=n * math.log(max(rss, 1e-300) / n) + 2 * len(parameters),
            rms=math.sqrt(rss / n),
            message=str(fit.message),
        )
        out[name] = result
    aics = np.array([out[name]["aic"] for name in LAWS])
    best = np.nanmin(aics) if np.isfinite(aics).any() else math.nan
    weights = np.exp(-0.5 * (aics - best))
    total = np.nansum(weights)
    for name, aic, w in zip(LAWS, aics, weights, strict=True):
        out[name]["delta_aic"] = float(aic - best)
        out[name]["weight"] = float(w / total) if np.isfinite(w) and total > 0 else math.nan
    return out


def best_velocity(D_mean: xr.DataArray, *, fine_points: int = 401) -> dict[str, float | np.ndarray]:
    """The superficial gas velocity whose seed-mean D (``D_mean`` over (velocity,
    restitution)) best reproduces the paper's D at its restitution coefficients that the sweep
    ran: minimum over U of the mean squared log10 ratio. ``cost`` on the grid; ``velocity`` and
    ``rms`` between the grid points (log10 D linear in log10 U); ``ratio`` D(U*)/paper per
    paper restitution (at the interpolated U*); ``matching_velocity`` per paper restitution, the
    U at which that restitution's interpolated D equals the paper's (NaN if none within the
    grid; the lowest if several)."""
    velocities = D_mean.velocity.values
    papers = [e for e in PAPER_D if np.isclose(D_mean.restitution.values, e).any()]
    n_e = len(papers)
    logs = np.full((n_e, velocities.size), np.nan)
    targets = np.array([math.log10(PAPER_D[e]) for e in papers])
    for k, e in enumerate(papers):
        column = D_mean.sel(restitution=e, method="nearest").values
        with np.errstate(divide="ignore", invalid="ignore"):
            logs[k] = np.where(column > 0, np.log10(column), np.nan)
    cost = (
        np.nanmean((logs - targets[:, None]) ** 2, axis=0)
        if n_e
        else np.full(velocities.size, np.nan)
    )
    usable = np.isfinite(logs).all(axis=0)
    cost = np.where(usable, cost, np.nan)
    result: dict[str, float | np.ndarray] = {
        "cost": cost,
        "velocity": math.nan,
        "grid_velocity": math.nan,
        "rms": math.nan,
        "ratio": np.full(n_e, np.nan),
        "matching_velocity": np.full(n_e, np.nan),
        "paper_restitution": np.array(papers, dtype=float),
    }
    if usable.sum() == 0:
        return result
    result["grid_velocity"] = float(velocities[np.nanargmin(cost)])
    u = velocities[usable]
    lu = np.log10(u)
    fine = np.linspace(lu.min(), lu.max(), fine_points)
    interpolated = np.array([np.interp(fine, lu, row[usable]) for row in logs])
    fine_cost = np.mean((interpolated - targets[:, None]) ** 2, axis=0)
    k = int(np.argmin(fine_cost))
    result["velocity"] = float(10 ** fine[k])
    result["rms"] = float(math.sqrt(fine_cost[k]))
    result["ratio"] = 10 ** (interpolated[:, k] - targets)
    for j in range(n_e):
        gap = interpolated[j] - targets[j]
        crossing = np.flatnonzero(np.sign(gap[1:]) != np.sign(gap[:-1]))
        if crossing.size:
            c = crossing[0]
            x = fine[c] - gap[c] * (fine[c + 1] - fine[c]) / (gap[c + 1] - gap[c])
            result["matching_velocity"][j] = 10**x
    return result


def seed_scatter(summary: xr.Dataset, D_name: str) -> float:
    """The pooled standard deviation of log10 D between the seeds of one grid point (the noise
    floor a law's residuals are measured against; NaN without two seeds anywhere)."""
    logs = np.log10(usable_D(summary, D_name)).values
    squares, dof = 0.0, 0
    for point in logs.reshape(-1, logs.shape[-1]):
        ok = point[np.isfinite(point)]
        if ok.size > 1:
            squares += float(np.sum((ok - ok.mean()) ** 2))
            dof += ok.size - 1
    return math.sqrt(squares / dof) if dof else math.nan


def sweep_analysis(summary: xr.Dataset, *, D_name: str = "D_rise") -> xr.Dataset:
    """The laws, the explained variances and the best velocity of a sweep summary
    (:func:`attrition.sweep.summary.sweep_summary`), for its D ``D_name`` and, for the best
    velocity, its D_rise by each reading of W'."""
    laws = list(LAWS)
    law_values = {
        key: np.full((len(TEMPERATURES), len(laws)), np.nan)
        for key in ("rss", "aic", "rms", "delta_aic", "weight")
    }
    law_parameters = np.full((len(TEMPERATURES), len(laws), len(_LAW_PARAMETERS)), np.nan)
    law_messages = np.empty((len(TEMPERATURES), len(laws)), dtype=object)
    law_points = np.zeros(len(TEMPERATURES), np.int64)
    for i, name in enumerate(TEMPERATURES):
        y, T = _points(summary, D_name, name)
        law_points[i] = y.size
        fitted = fit_laws(T, y)
        for j, law in enumerate(laws):
            for key, table in law_values.items():
                table[i, j] = fitted[law][key]
            law_parameters[i, j] = [fitted[law][p] for p in _LAW_PARAMETERS]
            law_messages[i, j] = fitted[law]["message"]
    explained = {key: np.full(len(CANDIDATES), np.nan) for key in ("r_squared", "slope", "n")}
    with_e = np.full(len(CANDIDATES), np.nan)
    for i, name in enumerate(CANDIDATES):
        for key, value in variance_explained(summary, D_name, name).items():
            if key in explained:
                explained[key][i] = value
        if name != "restitution":
            with_e[i] = variance_explained_with(summary, D_name, name)

    readings = [D_name, *(f"D_rise_{r}" for r in summary.reading.values)]
    with_readings = summary.assign(
        {f"D_rise_{r}": summary.D_rise_by_reading.sel(reading=r) for r in summary.reading.values}
    )
    means = {name: usable_D(with_readings, name).mean("seed") for name in readings}
    best = {name: best_velocity(means[name]) for name in readings}
    papers = best[D_name]["paper_restitution"]
    tv, lw = ("temperature", "law")
    data = {
        "seed_scatter_log10": variable(
            (), seed_scatter(summary, D_name), "1",
            "pooled standard deviation of log10 D between the seeds of a grid point (a law "
            "collapses the runs if its rms residual is not much above it)",
        ),
        "law_points": variable("temperature", law_points, "1", "runs the laws were fitted to"),
        "law_rss": variable((tv, lw), law_values["rss"], "1", "residual sum of squares, log10 D"),
        "law_aic": variable((tv, lw), law_values["aic"], "1", "AIC = n ln(RSS/n) + 2 k"),
        "law_delta_aic": variable((tv, lw), law_values["delta_aic"], "1", "AIC - best AIC"),
        "law_weight": variable((tv, lw), law_values["weight"], "1", "Akaike weight"),
        "law_rms": variable((tv, lw), law_values["rms"], "1", "rms residual in log10 D"),
        "law_parameter_value": variable(
            (tv, lw, "law_parameter"), law_parameters, "1",
            "best-fit parameter (log10_A: log10 of A in s-1 with T in m2 s-2; T_c, T_a: m2 s-2)",
        ),
        "law_message": text_variable((tv, lw), law_messages, "fit message"),
        "variance_explained": variable(
            "candidate", explained["r_squared"], "1",
            "R^2 of log10 D against log10 of the candidate (one straight line)",
        ),
        "variance_explained_with_restitution": variable(
            "candidate", with_e, "1",
            "R^2 of log10 D against log10 of the candidate and log10 e together (what e adds)",
        ),
        "variance_slope": variable(
            "candidate", explained["slope"], "1", "slope d log10 D / d log10 candidate"
        ),
        "variance_points": variable("candidate", explained["n"], "1", "runs used"),
        "best_velocity": variable(
            "estimate", [best[n]["velocity"] for n in readings], "m s-1",
            "U minimising the mean squared log10(D / paper's D) (between grid points)",
        ),
        "best_grid_velocity": variable(
            "estimate", [best[n]["grid_velocity"] for n in readings], "m s-1",
            "the sweep's grid velocity that minimises it",
        ),
        "best_rms_log10": variable(
            "estimate", [best[n]["rms"] for n in readings], "1",
            "rms log10(D / paper's D) at best_velocity (10^rms: the typical factor)",
        ),
        "best_ratio": variable(
            ("estimate", "paper_restitution"), np.array([best[n]["ratio"] for n in readings]),
            "1", "D / paper's D at best_velocity",
        ),
        "matching_velocity": variable(
            ("estimate", "paper_restitution"),
            np.array([best[n]["matching_velocity"] for n in readings]), "m s-1",
            "U at which this restitution's D equals the paper's (NaN: not within the sweep)",
        ),
        "velocity_cost": variable(
            ("estimate", "velocity"), np.array([best[n]["cost"] for n in readings]), "1",
            "mean squared log10(D / paper's D) at each grid velocity",
        ),
    }  # fmt: skip
    coords = {
        "temperature": text_variable("temperature", np.array(TEMPERATURES, dtype=object),
                                     "temperature-like quantity T of the laws"),
        "law": text_variable("law", np.array(laws, dtype=object),
                             "; ".join(f"{k}: {v[2]}" for k, v in LAWS.items())),
        "law_parameter": text_variable("law_parameter", np.array(_LAW_PARAMETERS, dtype=object),
                                       "parameter of a law (NaN where not the law's)"),
        "candidate": text_variable("candidate", np.array(CANDIDATES, dtype=object),
                                   "quantity of the summary tried as the one that sets D"),
        "estimate": text_variable("estimate", np.array(readings, dtype=object),
                                  f"the D compared with the paper's: {D_name}, and D_rise by "
                                  "each reading of W'"),
        "paper_restitution": variable("paper_restitution", papers, "1",
                                      "restitution coefficient of a D of the paper's Fig. 3"),
        "velocity": summary.velocity.variable,
    }  # fmt: skip
    return xr.Dataset(
        data,
        coords=coords,
        attrs={
            "D": D_name,
            "fitted_on": "log10 D of every run that attrites (D finite and positive)",
            "aic": "n ln(RSS/n) + 2 k, RSS in log10 D; lower is better, differences > 2 matter",
            "paper_D_source": "Fig. 3 caption of Lim & Wang (2005)",
        },
    )
