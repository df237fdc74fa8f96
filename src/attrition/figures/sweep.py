"""Figures of the sweep: D against granular temperature (the paper's conjecture), D against the
superficial gas velocity per restitution coefficient.

Functions of the sweep summary (:func:`attrition.sweep.summary.sweep_summary`) and its analysis
(:func:`attrition.sweep.laws.sweep_analysis`) that return a :class:`matplotlib.figure.Figure`.
Runs that do not attrite (no finite, positive D) cannot sit on log axes, and runs whose bend
stopped early are left out: each panel says how many there are.
"""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from attrition.bend.variants import PAPER_D
from attrition.sweep.laws import LAWS, usable_D

__all__ = ["temperature_figure", "velocity_figure"]

_COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown")
_MARKERS = ("o", "^", "s", "D", "v", "P", "X", "*")

#: the temperatures drawn, with their axis labels
_PANELS = {
    "developed_granular_temperature": "granular temperature of the developed flow, m$^2$/s$^2$",
    "bend_near_wall_granular_temperature": "near-wall granular temperature in the bend, "
    "m$^2$/s$^2$",
}


def _D_name(laws: xr.Dataset) -> str:
    return str(laws.attrs.get("D", "D_rise"))


def temperature_figure(summary: xr.Dataset, laws: xr.Dataset) -> Figure:
    """log D against log T for two temperatures (panels), colour restitution, marker velocity,
    and the three laws fitted to each (legend: their Akaike weights)."""
    name = _D_name(laws)
    figure = Figure(figsize=(11.0, 4.8), layout="constrained")
    axes = figure.subplots(1, len(_PANELS), sharey=True)
    D = usable_D(summary, name)
    for ax, (T_name, label) in zip(axes, _PANELS.items(), strict=True):
        T = summary[T_name]
        missing = 0
        for i in range(summary.sizes["velocity"]):
            for j, e in enumerate(summary.restitution.values):
                d = D.isel(velocity=i, restitution=j).values
                t = T.isel(velocity=i, restitution=j).values
                ok = np.isfinite(d) & (d > 0) & np.isfinite(t) & (t > 0)
                point = {"velocity": i, "restitution": j}
                has = summary.has_run.isel(point).values.astype(bool)
                level = summary.levelled_off.isel(point).values.astype(bool)
                missing += int(np.count_nonzero(has & ~ok))
                colour = _COLOURS[j % len(_COLOURS)]
                for chosen, face in ((ok & level, colour), (ok & ~level, "none")):
                    ax.scatter(
                        t[chosen], d[chosen], edgecolors=colour, facecolors=face,
                        marker=_MARKERS[i % len(_MARKERS)], s=28, alpha=0.85,
                        label=f"e = {e:g}" if i == 0 and face is colour else None,
                    )  # fmt: skip
        if T_name in laws.temperature.values:
            row = laws.sel(temperature=T_name)
            shown = np.isfinite(D.values) & np.isfinite(T.values) & (T.values > 0)
            finite = T.values[shown]
            if finite.size:
                grid = np.geomspace(finite.min(), finite.max(), 200)
                for law, style in zip(LAWS, ("-", "--", ":"), strict=True):
                    function, parameters, formula = LAWS[law]
                    values = row.law_parameter_value.sel(law=law)
                    arguments = {p: float(values.sel(law_parameter=p)) for p in parameters}
                    if not all(np.isfinite(list(arguments.values()))):
                        continue
                    weight = float(row.law_weight.sel(law=law))
                    ax.plot(
                        grid, 10 ** function(grid, **arguments), "k", linestyle=style, lw=1.0,
                        label=f"{formula} (Akaike weight {weight:.2f})",
                    )  # fmt: skip
        ax.set_xscale("log")
        ax.set_yscale("log")
        drawn = D.values[np.isfinite(D.values)]
        if drawn.size:  # the laws' curves do not set the scale
            ax.set_ylim(drawn.min() / 3.0, drawn.max() * 3.0)
        ax.set_xlabel(label)
        title = (
            f"{missing} runs not shown (no attrition, or the bend stopped early)"
            if missing
            else "every run shown"
        )
        ax.set_title(title, fontsize=9)
        ax.legend(fontsize=7, loc="best")
    for i, U in enumerate(summary.velocity.values):
        axes[0].scatter([], [], color="0.4", marker=_MARKERS[i % len(_MARKERS)],
                        label=f"U = {U:g} m/s")  # fmt: skip
    axes[0].scatter([], [], edgecolors="0.4", facecolors="none", marker="o",
                    label="open: W' still rising at the end")  # fmt: skip
    axes[0].legend(fontsize=7, loc="best")
    axes[0].set_ylabel(f"{name}, 1/s")
    figure.suptitle("Sweep: does D collapse on granular temperature? (this pipeline's CFD-DEM)")
    return figure


def velocity_figure(summary: xr.Dataset, laws: xr.Dataset) -> Figure:
    """D (seed mean and spread) against U per restitution, the paper's D as lines, and the U
    that best reproduces them."""
    name = _D_name(laws)
    figure = Figure(figsize=(7.5, 5.0), layout="constrained")
    ax = figure.subplots()
    U = summary.velocity.values
    for j, e in enumerate(summary.restitution.values):
        colour = _COLOURS[j % len(_COLOURS)]
        d = usable_D(summary, name).isel(restitution=j)
        mean = d.mean("seed", skipna=True).values
        spread = d.std("seed", ddof=1, skipna=True).values if d.sizes["seed"] > 1 else None
        ax.errorbar(U, mean, yerr=spread, color=colour, marker="o", capsize=3,
                    label=f"e = {e:g}")  # fmt: skip
        for paper_e, paper in PAPER_D.items():
            if np.isclose(e, paper_e):
                ax.axhline(paper, color=colour, linestyle="--", lw=1.0,
                           label=f"paper, e = {e:g}")  # fmt: skip
    row = laws.sel(estimate=name)
    best = float(row.best_velocity)
    if np.isfinite(best):
        ax.axvline(best, color="0.3", linestyle=":", lw=1.2,
                   label=f"closest to the paper: U = {best:.3g} m/s "
                   f"(typical factor {10 ** float(row.best_rms_log10):.2g})")  # fmt: skip
    ax.set_yscale("log")
    ax.set_xlabel("superficial gas velocity U, m/s")
    ax.set_ylabel(f"{name}, 1/s (mean over seeds, bars: seed spread)")
    ax.set_title("Sweep: D against the gas velocity (the paper gives no U)", fontsize=10)
    ax.legend(fontsize=7, ncol=2)
    return figure
