"""The PDE atlas: where the finite-difference solver of Eq. 1 (:mod:`attrition.model.pde`)
goes wrong, against its guards.

From the paper's start (W = 0 inside, W = 1 at x = 1) to D t = ``tau_end`` of
``model.pde_verification``, against the exact Eqs. 2-3:

FTCS
    through D dt/dx^2 = 1/2 (its guard refuses above it; the atlas passes ``unguarded=True``):
    the relative error of W'(t_end), the largest nodal error of W(x, t_end) and the growth per
    step of the nodal error, measured between 30 and 60 steps, beside the amplification
    |1 - 4 lambda sin^2(pi M / (2 (M + 1)))| of the grid's highest mode (M interior nodes);
Crank-Nicolson
    from D dt/dx^2 = 0.1 to 1e4, with the configured Rannacher start and without it
    (``rannacher_steps = 0``), run unguarded: the same errors, the full steps taken and whether
    the solver's guards (:func:`attrition.model.pde.crank_nicolson_refusal`: at least four full
    steps, the start's grid-scale mode damped to 5 %) accept the run. A D dt/dx^2 whose step
    leaves no full step after the Rannacher half steps cannot be run (NaN), nor is one that
    would take more than ``MAX_STEPS``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Final

import numpy as np
import xarray as xr

from attrition.io.netcdf import variable
from attrition.io.settings import PdeVerificationSettings
from attrition.model import attrited_fraction, pde, weight_fraction

__all__ = ["GRIDS", "SECTIONS", "PdeGrid", "atlas_from_settings", "crank_nicolson_errors",
           "ftcs_errors", "pde_atlas"]  # fmt: skip

SECTIONS: Final = ("model.pde_verification",)
MAX_STEPS: Final = 40_000
"""Runs that would take more steps are left out (NaN): the atlas's cost, not a failure."""
_GROWTH_STEPS: Final = (30, 60)


@dataclass(frozen=True)
class PdeGrid:
    """The sweeps of one scale: FTCS at ``ftcs_numbers``, Crank-Nicolson at ``cn_numbers``
    (D dt/dx^2), each on grids of ``points`` nodes."""

    points: tuple[int, ...]
    ftcs_numbers: tuple[float, ...]
    cn_numbers: tuple[float, ...]


GRIDS: Final = {
    "full": PdeGrid(
        points=(21, 41, 161, 641),
        ftcs_numbers=(
            0.3,
            0.4,
            0.45,
            0.48,
            0.49,
            0.495,
            0.5,
            0.5025,
            0.505,
            0.51,
            0.52,
            0.55,
            0.6,
            0.7,
        ),
        cn_numbers=tuple(float(v) for v in np.logspace(-1, 4, 21)),
    ),
    "reduced": PdeGrid(
        points=(21, 41),
        ftcs_numbers=(0.4, 0.5, 0.51, 0.6),
        cn_numbers=tuple(float(v) for v in np.logspace(-1, 4, 6)),
    ),
}


def _errors(solution: pde.PdeSolution, tau_end: float) -> tuple[float, float]:
    """(|W' / W'_exact - 1|, max |W - W_exact|) of a solution at D t = ``tau_end`` (inf where
    the solution overflowed)."""
    exact = np.asarray(weight_fraction(solution.x, tau_end, 1.0))
    with np.errstate(all="ignore"):
        nodal = float(np.max(np.abs(solution.weight_fraction - exact)))
        relative = abs(solution.attrited_fraction / attrited_fraction(tau_end, 1.0) - 1.0)
    return (
        relative if np.isfinite(relative) else math.inf,
        nodal if np.isfinite(nodal) else math.inf,
    )


def highest_mode_amplification(diffusion_number: float, n_points: int) -> float:
    """|1 - 4 lambda sin^2(pi M / (2 (M + 1)))|: FTCS's growth per step of the grid's highest
    mode (M = n_points - 2 interior nodes); above 1 the scheme is unstable."""
    interior = n_points - 2
    highest = math.sin(math.pi * interior / (2 * (interior + 1))) ** 2
    return abs(1.0 - 4.0 * diffusion_number * highest)


def ftcs_errors(diffusion_number: float, n_points: int, tau_end: float) -> tuple[float, ...]:
    """(relative W' error, max nodal error, measured growth per step) of FTCS at D dt/dx^2 =
    ``diffusion_number`` (unguarded), NaN where it would take more than MAX_STEPS."""
    dt = diffusion_number / (n_points - 1) ** 2
    if tau_end / dt > MAX_STEPS:
        return (math.nan, math.nan, math.nan)
    with np.errstate(all="ignore"):
        solution = pde.solve(scheme="ftcs", n_points=n_points, dt=dt, t_end=tau_end,
                             unguarded=True)  # fmt: skip
        nodal = []
        for steps in _GROWTH_STEPS:
            early = pde.solve(scheme="ftcs", n_points=n_points, dt=dt, t_end=steps * dt,
                              unguarded=True)  # fmt: skip
            nodal.append(_errors(early, steps * dt)[1])
        growth = (nodal[1] / nodal[0]) ** (1.0 / (_GROWTH_STEPS[1] - _GROWTH_STEPS[0]))
    return (*_errors(solution, tau_end), float(growth) if np.isfinite(growth) else math.nan)


def crank_nicolson_errors(
    diffusion_number: float, n_points: int, tau_end: float, rannacher_steps: int
) -> tuple[float, float, float, float]:
    """(relative W' error, max nodal error, full steps, 1 if the guards accept it else 0) of
    Crank-Nicolson at D dt/dx^2 = ``diffusion_number``, run unguarded; NaN where t_end falls
    within the Rannacher half steps or it would take more than MAX_STEPS."""
    dt = diffusion_number / (n_points - 1) ** 2
    if tau_end / dt > MAX_STEPS:
        return (math.nan, math.nan, math.nan, math.nan)
    try:
        solution = pde.solve(scheme="crank_nicolson", n_points=n_points, dt=dt, t_end=tau_end,
                             rannacher_steps=rannacher_steps, unguarded=True)  # fmt: skip
    except ValueError:  # t_end within the Rannacher half steps
        return (math.nan, math.nan, math.nan, math.nan)
    full = solution.n_steps - rannacher_steps
    refused = pde.crank_nicolson_refusal(solution.diffusion_number, n_points, rannacher_steps,
                                         full)  # fmt: skip
    return (*_errors(solution, tau_end), float(full), float(refused is None))


def pde_atlas(grid: PdeGrid, *, tau_end: float, rannacher_steps: int) -> xr.Dataset:
    """The atlas Dataset (module docstring) of ``grid``."""
    points = np.asarray(grid.points)
    ftcs = np.array([[ftcs_errors(lam, int(n), tau_end) for lam in grid.ftcs_numbers]
                     for n in points])  # fmt: skip
    theory = np.array([[highest_mode_amplification(lam, int(n)) for lam in grid.ftcs_numbers]
                       for n in points])  # fmt: skip
    starts = (0, rannacher_steps)
    cn = np.array([[[crank_nicolson_errors(lam, int(n), tau_end, r) for lam in grid.cn_numbers]
                    for n in points] for r in starts])  # fmt: skip
    f_dims, c_dims = ("points", "ftcs_number"), ("start", "points", "cn_number")
    data = {
        "ftcs_relative_error": variable(f_dims, ftcs[..., 0], "1",
                                        "FTCS: |W'(t_end) / W'_Eq3 - 1| (inf: overflowed)"),
        "ftcs_nodal_error": variable(f_dims, ftcs[..., 1], "1",
                                     "FTCS: max |W(x, t_end) - W_Eq2| over the nodes"),
        "ftcs_growth": variable(f_dims, ftcs[..., 2], "1",
                                "FTCS: measured growth per step of the nodal error "
                                f"(steps {_GROWTH_STEPS[0]} to {_GROWTH_STEPS[1]})"),
        "ftcs_amplification": variable(f_dims, theory, "1",
                                       "FTCS: amplification of the grid's highest mode"),
        "cn_relative_error": variable(c_dims, cn[..., 0], "1",
                                      "Crank-Nicolson: |W'(t_end) / W'_Eq3 - 1|"),
        "cn_nodal_error": variable(c_dims, cn[..., 1], "1",
                                   "Crank-Nicolson: max |W(x, t_end) - W_Eq2| over the nodes"),
        "cn_full_steps": variable(c_dims, cn[..., 2], "1",
                                  "Crank-Nicolson: full steps after the Rannacher half steps"),
        "cn_accepted": variable(c_dims, cn[..., 3], "1",
                                "Crank-Nicolson: 1 where its guards accept the run, 0 where "
                                "they refuse it (NaN: not run)"),
    }  # fmt: skip
    coords = {
        "points": variable("points", points, "1", "grid nodes, both boundaries included"),
        "ftcs_number": variable("ftcs_number", np.asarray(grid.ftcs_numbers), "1",
                                "FTCS diffusion number D dt / dx^2"),
        "cn_number": variable("cn_number", np.asarray(grid.cn_numbers), "1",
                              "Crank-Nicolson diffusion number D dt / dx^2"),
        "start": variable("start", np.asarray(starts), "1",
                          "backward-Euler half steps at the start (0: plain Crank-Nicolson)"),
    }  # fmt: skip
    return xr.Dataset(
        data,
        coords=coords,
        attrs={
            "title": "Stability atlas: finite differences of Eq. 1 (FTCS, Crank-Nicolson)",
            "equations": [
                "Eq. 1 (diffusion in size space)",
                "Eq. 2 (W(x, t), exact)",
                "Eq. 3 (attrited fraction W', exact)",
            ],
            "tau_end": tau_end,
            "ftcs_guard": pde.FTCS_STABILITY_LIMIT,
            "cn_min_full_steps": pde.CN_MIN_FULL_STEPS,
            "cn_max_grid_mode": pde.CN_MAX_GRID_MODE,
            "max_steps": MAX_STEPS,
        },
    )


def atlas_from_settings(section, *, scale: str) -> xr.Dataset:
    """The PDE atlas at ``scale``, to the ``tau_end`` and with the ``rannacher_steps`` of
    ``model.pde_verification``."""
    settings = section("model.pde_verification", PdeVerificationSettings)
    return pde_atlas(GRIDS[scale], tau_end=settings.tau_end,
                     rannacher_steps=settings.rannacher_steps)  # fmt: skip
