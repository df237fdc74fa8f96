"""The population balance (:mod:`attrition.model.population_balance`) fitted to measured size
distributions, on the same points and with the same weights as Eq. 1
(:func:`attrition.fitting.psd.fit_points`), and the two compared by AIC and BIC.

The classes are the data's own: every measured size below d0 bounds one (the union of the
sizes of all times), the top class reaches up to d0 and the finest down to 0. The initial class
masses are those of the measured t = 0 distribution at those sizes (piecewise linear between
its own sizes, as Eq. 1 starts from it). Five parameters are fitted by lmfit (``leastsq``):
``log10_S1`` (S_1 in 1/s), ``alpha`` in [-1, 6], ``phi`` in [0, 1], ``gamma`` in [0.05, 5]
and ``beta = gamma + delta`` with ``delta`` in [0, 20] (so beta >= gamma: the two terms of
B cannot swap). The start is the best of a small grid (S_1 over the time scales the data
resolve, three (gamma, beta) pairs, alpha = 1, phi = 0.5): leastsq runs from its three best
points and the run of least chi-square is kept.

AIC and BIC are lmfit's, ``n ln(chi2 / n) + 2 p`` and ``n ln(chi2 / n) + p ln n``, with n the
points fitted and p the parameters (1 for Eq. 1, 5 here); the model of smaller AIC is
preferred (a difference above 10 is decisive, Burnham & Anderson 2002).
"""

from __future__ import annotations

import math
import time as _time
from dataclasses import dataclass
from typing import Final

import lmfit
import numpy as np
from numpy.typing import NDArray

from attrition.fitting.psd import fit_points
from attrition.literature.psd import SizeDistributions
from attrition.model import initial_profile
from attrition.model import population_balance as pbm

__all__ = ["METHOD", "PbmFit", "fit_population_balance", "information_criteria", "pbm_model"]

METHOD: Final = (
    "linear population balance dm/dt = A m on the data's size classes (Austin's selection "
    "S_i = S_1 (x_i/x_1)^alpha and cumulative breakage B_ij = phi (x_{i-1}/x_j)^gamma + "
    "(1 - phi) (x_{i-1}/x_j)^beta), solved exactly by the matrix exponential; log10 S_1, alpha, "
    "phi, gamma, beta - gamma fitted by lmfit leastsq to the same points and weights as Eq. 1"
)

_START_PAIRS: Final = ((0.5, 2.0), (1.0, 3.0), (0.3, 6.0))  # (gamma, beta) of the grid
_STARTS: Final = 3  # leastsq runs, from the best points of the grid


@dataclass(frozen=True)
class PbmFit:
    """The population balance fitted to size distributions; NaN where it did not converge.

    ``values`` and ``stderr``: S1 (1/s), alpha, phi, gamma, beta; ``fitted`` and ``residual``
    (k, m) as in :class:`attrition.fitting.psd.PsdFit`; ``aic``, ``bic`` from the weighted
    chi-square over ``n_points``.
    """

    converged: bool
    message: str
    values: dict[str, float]
    stderr: dict[str, float]
    chisqr: float
    redchi: float
    aic: float
    bic: float
    n_points: int
    nfev: int
    seconds: float
    fitted: NDArray[np.float64]
    residual: NDArray[np.float64]


def information_criteria(chisqr: float, n_points: int, n_parameters: int) -> tuple[float, float]:
    """(AIC, BIC) of a least-squares fit: n ln(chi2 / n) + 2 p and n ln(chi2 / n) + p ln n."""
    n = n_points
    core = n * math.log(max(chisqr, 1e-250) / n)
    return core + 2 * n_parameters, core + math.log(n) * n_parameters


def _edges(data: SizeDistributions) -> tuple[NDArray[np.bool_], NDArray[np.float64]]:
    """(mask of the sizes below d0, the class lower edges on the data's sizes)."""
    below = data.size < data.d0 * (1 - 1e-12)
    return below, pbm.classes_of_sizes(data.size[below] / data.d0)


def pbm_model(data: SizeDistributions, values: dict[str, float]) -> NDArray[np.float64]:
    """(k, m) W of the population balance at every time and size of ``data`` (W0 at t = 0,
    1 at d0), with parameters ``values`` (S1 in 1/s, alpha, phi, gamma, beta)."""
    below, lower = _edges(data)
    x0, w0 = data.initial()
    x_nodes, w_nodes = initial_profile.profile_nodes(x0, w0)
    start = np.interp(data.x[below], x_nodes, w_nodes)
    A = pbm.rate_matrix(lower, *(values[name] for name in pbm.PARAMETERS))
    masses = pbm.solve(A, pbm.masses_of_cumulative(start), data.time)
    out = np.ones((data.time.size, data.size.size))
    out[:, below] = pbm.cumulative_undersize(masses)
    out[data.time == 0, :] = np.where(below, np.interp(data.x, x_nodes, w_nodes), 1.0)
    return out


def _values(params: lmfit.Parameters) -> dict[str, float]:
    return {
        "S1": 10.0 ** params["log10_S1"].value,
        "alpha": params["alpha"].value,
        "phi": params["phi"].value,
        "gamma": params["gamma"].value,
        "beta": params["gamma"].value + params["delta"].value,
    }


def fit_population_balance(data: SizeDistributions, *, weighting: str = "none") -> PbmFit:
    """Fit the population balance to every measured point at t > 0 (module docstring)."""
    measured, observed, scale, _ = fit_points(data, weighting)
    later = data.time[1:]
    low, high = math.log10(1e-4 / later.max()), math.log10(1e3 / later.min())

    def params_at(log10_S1: float, gamma: float, beta: float) -> lmfit.Parameters:
        params = lmfit.Parameters()
        params.add("log10_S1", value=log10_S1, min=low, max=high)
        params.add("alpha", value=1.0, min=-1.0, max=6.0)
        params.add("phi", value=0.5, min=0.0, max=1.0)
        params.add("gamma", value=gamma, min=0.05, max=5.0)
        params.add("delta", value=beta - gamma, min=0.0, max=20.0)
        return params

    def residual(params: lmfit.Parameters) -> NDArray[np.float64]:
        return (observed - pbm_model(data, _values(params))[measured]) / scale

    start = _time.perf_counter()
    grid = [
        params_at(g, gamma, beta)
        for g in np.arange(math.log10(1e-3 / later.max()), math.log10(3.0 / later.min()), 0.5)
        for gamma, beta in _START_PAIRS
    ]
    costs = [float(np.sum(residual(p) ** 2)) for p in grid]
    results = []
    for index in np.argsort(costs)[:_STARTS]:
        minimizer = lmfit.Minimizer(residual, grid[int(index)], scale_covar=True)
        results.append(minimizer.minimize(method="leastsq", xtol=1e-10, ftol=1e-10))
    finite = [r for r in results if np.isfinite(r.chisqr)]
    result = min(finite or results, key=lambda r: r.chisqr if np.isfinite(r.chisqr) else math.inf)
    nan_grid = np.full(data.fraction.shape, math.nan)
    values = _values(result.params)
    # leastsq's "tolerance too small" (no further reduction possible) ends at a minimum too
    converged = (bool(result.success) or result.ier in (6, 7, 8)) and all(
        np.isfinite(v) for v in values.values()
    )
    if not converged:
        return PbmFit(
            converged=False, message=f"did not converge: {result.message}",
            values={n: math.nan for n in pbm.PARAMETERS},
            stderr={n: math.nan for n in pbm.PARAMETERS}, chisqr=math.nan, redchi=math.nan,
            aic=math.nan, bic=math.nan, n_points=int(observed.size), nfev=int(result.nfev),
            seconds=_time.perf_counter() - start, fitted=nan_grid, residual=nan_grid,
        )  # fmt: skip

    def error(name: str) -> float:
        par = result.params[name]
        return float(par.stderr) if par.stderr is not None else math.nan

    stderr = {
        "S1": math.log(10.0) * values["S1"] * error("log10_S1"),
        "alpha": error("alpha"),
        "phi": error("phi"),
        "gamma": error("gamma"),
        "beta": math.nan,  # gamma + delta: their covariance is in result.covar
    }
    if result.covar is not None and "gamma" in result.var_names and "delta" in result.var_names:
        g, d = result.var_names.index("gamma"), result.var_names.index("delta")
        covar = result.covar
        stderr["beta"] = math.sqrt(max(0.0, covar[g, g] + covar[d, d] + 2 * covar[g, d]))
    chisqr = float(result.chisqr)
    aic, bic = information_criteria(chisqr, int(observed.size), len(pbm.PARAMETERS))
    fitted = pbm_model(data, values)
    return PbmFit(
        converged=True,
        message=str(result.message),
        values=values,
        stderr=stderr,
        chisqr=chisqr,
        redchi=float(result.redchi),
        aic=aic,
        bic=bic,
        n_points=int(observed.size),
        nfev=int(result.nfev),
        seconds=_time.perf_counter() - start,
        fitted=fitted,
        residual=np.where(measured, data.fraction - fitted, math.nan),
    )
