"""Figure of the coupling atlas (:mod:`attrition.stability.coupling`): the error of the coupled
run's diagnostics against the interval, with the CFL guard and the runs that failed; the held
drag's amplification per interval, measured and from its recursion, with the exact bound."""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from attrition.stability.coupling import DIAGNOSTICS

__all__ = ["plot"]

_COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:purple")


def _error_panel(ax, ds: xr.Dataset) -> None:
    intervals = ds.interval.values
    floor = 1e-7
    for i, name in enumerate(DIAGNOSTICS):
        error = ds[f"{name}_error"].values
        ax.plot(
            intervals[1:],
            np.maximum(error[1:], floor),
            "o-",
            ms=4,
            color=_COLOURS[i % len(_COLOURS)],
            label=name.replace("_", " "),
        )
    failed = ds.failed.values.astype(bool)
    if failed.any():
        ax.plot(
            intervals[failed], np.full(failed.sum(), 0.5), "kx", ms=9, label="unguarded run stopped"
        )
    accuracy = float(ds.attrs.get("accuracy", 0.01))
    ax.axhline(accuracy, color="k", ls="--", lw=1, label=f"{accuracy:.0%}")
    guard = float(ds.guard_interval)
    if np.isfinite(guard):
        ax.axvspan(
            guard,
            intervals.max() * 1.3,
            color="0.88",
            zorder=0,
            label=f"refused by the CFL check (from {guard:g})",
        )
    configured = int(ds.configured_interval)
    ax.axvline(configured, color="0.3", ls=":", lw=1)
    ax.annotate(
        f"configured {configured}", (configured, 2 * floor), rotation=90, fontsize=8, ha="right"
    )
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_ylim(floor, 1.0)
    ax.set_xlim(intervals[1] / 1.3, intervals.max() * 1.3)
    ax.set_xlabel("DEM steps per gas step")
    ax.set_ylabel("relative error against interval 1")
    ax.set_title(
        f"coupled run, {ds.attrs.get('n_particles')} particles, {ds.attrs.get('steps')} DEM steps",
        fontsize=10,
    )
    ax.legend(fontsize=7, loc="upper left")


def _held_panel(ax, ds: xr.Dataset) -> None:
    held = ds.held_interval.values
    span = np.geomspace(held.min(), held.max() * 1.5, 200)
    dt, tau = float(ds.dem_time_step), float(ds.tau_linear)
    c = dt / tau
    theory = [np.max(np.abs(np.roots([1.0, -(1.0 - (n - 0.5) * c), 0.5 * c]))) for n in span]
    ax.plot(span, theory, "-", color="tab:blue", label="dominant root of the recursion")
    ax.plot(held, ds.held_amplification.values, "o", color="tab:red", label="measured (DEM)")
    ax.axhline(1.0, color="k", lw=0.8)
    bound = float(ds.held_bound_theory)
    ax.axvline(bound, color="tab:blue", ls="--", lw=1, label=f"N* = 1 + 2 tau_lin/dt = {bound:.0f}")
    low, high = int(ds.held_bound_stable), int(ds.held_bound_unstable)
    if high > 0:
        ax.axvspan(
            low, high, color="tab:red", alpha=0.2, label=f"measured: stable {low}, unstable {high}"
        )
    ax.axvspan(1, float(ds.interval.max()), color="0.88", zorder=0, label="coupled sweep's range")
    guard = float(ds.guard_interval)
    if np.isfinite(guard):
        ax.axvline(guard, color="0.3", ls=":", lw=1.2, label=f"CFL check refuses from {guard:g}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlim(held.min() / 1.5, held.max() * 1.5)
    ax.set_xlabel("DEM steps per drag evaluation (drag held)")
    ax.set_ylabel("amplification of a slip perturbation per interval")
    ax.set_title(
        f"held drag, one particle: tau_p = {float(ds.tau_stokes):.3g} s, "
        f"m/beta = {float(ds.tau_drag):.3g} s, tau_lin = {tau:.3g} s",
        fontsize=10,
    )
    ax.legend(fontsize=7, loc="upper left")


def plot(ds: xr.Dataset) -> Figure:
    """Two panels: the coupled run's error, the held drag's amplification."""
    figure = Figure(figsize=(12.0, 4.8), layout="constrained")
    left, right = figure.subplots(1, 2)
    _error_panel(left, ds)
    _held_panel(right, ds)
    figure.suptitle("Coupling interval (drag held): where it fails against its guards")
    return figure
