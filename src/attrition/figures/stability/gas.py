"""Figure of the gas atlas (:mod:`attrition.stability.gas`): the numerical growth of a small
perturbation against the CFL number, with the guard's ``cfl`` and the measured failure; the
pressure solve's iterations and residual against the pile's porosity contrast, per grid, with
the guard's ``pressure_maxiter``."""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

__all__ = ["plot"]

_COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple")


def _growth_panel(ax, ds: xr.Dataset) -> None:
    threshold = float(ds.attrs.get("excess_growth_threshold", 0.01))
    floor, ceiling = 1e-4, 1e2
    right = 1.1 * float(ds.nominal_cfl.max())
    for i, flow in enumerate(ds.flow.values):
        colour = _COLOURS[i % len(_COLOURS)]
        cfl = ds.cfl_number.isel(flow=i).values
        excess = ds.excess_growth_per_step.isel(flow=i).values
        shown = np.clip(np.where(np.isfinite(excess), excess, ceiling), floor, ceiling)
        inside = cfl <= right
        failure = float(ds.failure_cfl.isel(flow=i))
        told = f"fails at {failure:.2f}" if np.isfinite(failure) else "no failure"
        ax.plot(cfl[inside], shown[inside], "o-", color=colour, label=f"{flow}: {told}")
        ax.plot(np.full((~inside).sum(), right), shown[~inside], ">", color=colour, ms=8)
        if np.isfinite(failure):
            ax.axvline(failure, color=colour, ls=":", lw=1.2)
    guard = float(ds.guard_cfl)
    ax.axvspan(
        guard, right, color="0.88", zorder=0, label=f"refused by the guard (cfl = {guard:g})"
    )
    ax.axhline(threshold, color="k", ls="--", lw=1, label=f"failure: {threshold:g} per step")
    ax.set_yscale("log")
    ax.set_ylim(floor, ceiling)
    ax.set_xlim(0.0, right)
    ax.set_xlabel("CFL number, largest dt / dt_max over the run (>: beyond, blew up)")
    ax.set_ylabel(f"numerical growth per step, (sigma - sigma_0) dt (floor {floor:g})")
    ax.set_title("explicit step, CFL check off", fontsize=10)
    ax.legend(fontsize=8, loc="upper left")


def _pressure_panel(ax, ds: xr.Dataset) -> None:
    contrast = 1.0 / ds.pile_porosity.values
    maxiter = float(ds.guard_maxiter)
    twin = ax.twinx()
    for i, n in enumerate(ds.cells_across.values):
        colour = _COLOURS[i % len(_COLOURS)]
        iterations = ds.pressure_iterations.isel(cells_across=i).values
        ok = ds.pressure_converged.isel(cells_across=i).values.astype(bool)
        ax.plot(contrast, iterations, "o-", color=colour, label=f"{n} cells across")
        ax.plot(contrast[~ok], iterations[~ok], "x", color="k", ms=9)
        refused = ds.pressure_guard_refuses.isel(cells_across=i).values.astype(bool)
        ax.plot(contrast[refused], iterations[refused], "o", mfc="none", mec="tab:red", ms=11)
        residual = ds.pressure_residual.isel(cells_across=i).values
        twin.plot(contrast, np.maximum(residual, 1e-17), "s:", color=colour, ms=3, alpha=0.6)
    ax.axhline(
        maxiter,
        color="k",
        ls="--",
        lw=1,
        label=f"pressure_maxiter = {maxiter:g} (each solve; red ring: refused)",
    )
    ax.axvline(1.0 / 0.36, color="0.4", ls=":", lw=1)
    ax.annotate(
        "bend pile 0.36",
        (1.0 / 0.36, 0.5 * maxiter),
        rotation=90,
        fontsize=8,
        color="0.3",
        ha="right",
    )
    ax.set_xscale("log")
    ax.set_xlabel("porosity contrast 1 / eps_pile (1: uniform)")
    ax.set_ylabel("CG iterations, the step's two solves together (solid)")
    twin.set_yscale("log")
    twin.set_ylabel("continuity residual / U_s (dotted)")
    failures = ds.pressure_failure_porosity.values
    told = "no failure in the range" if np.all(np.isnan(failures)) else "x: not converged"
    ax.set_title(f"pressure solve through a wall pile ({told})", fontsize=10)
    ax.legend(fontsize=8, loc="upper left")


def plot(ds: xr.Dataset) -> Figure:
    """Two panels: growth against CFL, pressure solve against the porosity contrast."""
    figure = Figure(figsize=(12.0, 4.8), layout="constrained")
    left, right = figure.subplots(1, 2)
    _growth_panel(left, ds)
    _pressure_panel(right, ds)
    figure.suptitle("Gas step (Eqs. 15-16): where it fails against its guards")
    return figure
