"""Figures of the bend stage: Fig. 3 of Lim & Wang (2005) from this pipeline's own simulations,
and the bend runs on the master curve beside the literature series.

Functions of the bend fits Dataset (``attrition fit-bend``,
:func:`attrition.bend.fits.fit_bend_runs`) that return a :class:`matplotlib.figure.Figure` (no
pyplot state).
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from attrition.figures.literature import gwyn_comparison_figure
from attrition.model import attrited_fraction, attrited_fraction_of_tau

__all__ = ["figure_3", "gwyn_comparison_all"]

_COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown")
_MARKERS = ("o", "^", "s", "D", "v", "P")


def _runs(fits: xr.Dataset, e: float, variant: str = "") -> list[int]:
    return [
        i
        for i in range(fits.sizes["run"])
        if math.isclose(float(fits.run_restitution[i]), e)
        and str(fits.run_variant.values[i]) == variant
    ]


def _curve(fits: xr.Dataset, i: int) -> tuple[np.ndarray, np.ndarray]:
    t = fits.time.values[i]
    keep = np.isfinite(t)
    return t[keep], fits.observed.values[i][keep]


def _D(fits: xr.Dataset, i: int) -> float:
    return float(fits.value.sel(parameter="D").values[i])


def figure_3(fits: xr.Dataset) -> Figure:
    """(a) W'(t) of the seed ensembles (wall impacts), per restitution coefficient, with their
    Eq. 3 fits and Eq. 3 at the paper's D; (b) the runs that count particle-particle impacts too
    (``_pairs``), likewise; (c) every run against D t (its own D) on the Eq. 3 master curve.
    Without ``_pairs`` runs panel (b) says so."""
    fig = Figure(figsize=(18, 5.6), layout="constrained")
    ax, px, bx = fig.subplots(1, 3)
    t_end = float(np.nanmax(fits.time.values))
    dense = np.linspace(0.0, t_end, 400)
    tops = {ax: 0.0, px: 0.0}
    for k, e in enumerate(fits.restitution.values):
        colour = _COLOURS[k % len(_COLOURS)]
        marker = _MARKERS[k % len(_MARKERS)]
        row = fits.isel(restitution=k)
        D_mean, D_std = float(row.D_mean), float(row.D_seed_std)
        ensemble = (
            f"e = {e:g}: {int(row.seeds)} seeds, D = {D_mean:.3g} ± {D_std:.2g} 1/s"
            if np.isfinite(D_mean)
            else f"e = {e:g}: Eq. 3 fits failed"
        )
        groups = (
            (ax, _runs(fits, float(e)), ensemble, "none"),
            (px, _runs(fits, float(e), "_pairs"), None, colour),
        )
        paper = float(row.paper_D)
        for panel, runs, first_label, face in groups:
            for n, i in enumerate(runs):
                t, y = _curve(fits, i)
                D = _D(fits, i)
                label = first_label if n == 0 else None
                if first_label is None:
                    label = f"e = {e:g}, seed {int(fits.run_seed[i])}: " + (
                        f"D = {D:.3g} 1/s" if np.isfinite(D) else "Eq. 3 fit failed"
                    )
                style = dict(color=colour, lw=0, marker=marker, ms=2.5, mfc=face, alpha=0.6)
                panel.plot(t, y, label=label, **style)
                tops[panel] = max(tops[panel], float(np.nanmax(y)) if y.size else 0.0)
                if np.isfinite(D):
                    panel.plot(dense, attrited_fraction(dense, D), color=colour, lw=1.0)
                    keep = t > 0
                    bx.plot(D * t[keep], y[keep], label=label, **style)
            if np.isfinite(paper) and runs:
                panel.plot(
                    dense,
                    attrited_fraction(dense, paper),
                    color=colour,
                    ls=":",
                    lw=1.2,
                    label=f"  Eq. 3 at the paper's D = {paper:.3g} 1/s",
                )
    for panel, title in (
        (ax, "(a) wall impacts, every seed"),
        (px, "(b) particle-particle impacts counted too"),
    ):
        top = tops[panel]
        panel.set(
            xlabel="time since the wall was imposed, t (s)",
            ylabel="attrited weight fraction W'",
            title=title,
            xlim=(0, t_end),
            ylim=(0, 1.6 * top if top > 0 else 0.01),
        )
        if panel.get_legend_handles_labels()[0]:
            panel.legend(fontsize=7.5, loc="upper left")
        else:
            panel.text(0.5, 0.5, "no such runs (bend.pair_comparison: none)", ha="center",
                       transform=panel.transAxes)  # fmt: skip
    for panel in (ax, px):
        panel.title.set_fontsize(9)
    taus = np.geomspace(1e-7, 10, 400)
    bx.plot(
        taus,
        attrited_fraction_of_tau(taus),
        color="k",
        lw=6,
        alpha=0.15,
        zorder=0,
        label="Eq. 3 master curve W'(D t)",
    )
    bx.set(
        xscale="log",
        yscale="log",
        xlabel="dimensionless time D t (D of each run's Eq. 3 fit)",
        ylabel="W'",
        title="(c) every run against D t on the Eq. 3 master curve",
    )
    bx.title.set_fontsize(9)
    bx.legend(fontsize=7, loc="lower right")
    fig.suptitle(
        "Fig. 3 of Lim & Wang (2005) from this pipeline's CFD-DEM: attrition at a wall imposed "
        f"on developed conveying (pieces as {fits.attrs.get('fragments_mode', '?')})",
        fontsize=10,
    )
    fig.supxlabel(
        "Markers: W'(t) of the runs (open: wall impacts; filled: particle-particle impacts "
        "too); lines: their Eq. 3 fits; dotted: Eq. 3 at the paper's D.\n"
        "W' = mass of chips and fragments formed / initial particle mass. Ghadiri's model "
        "(Eqs. 19-20): chipping at 4-13 m/s, fragmentation above 13 m/s, normal impact speed "
        "(relative normal approach speed for particle pairs).\n"
        "Eq. 3 rises as 2 sqrt(D t / pi) towards a plateau of 1/2; a curve that levels off at a "
        "small W' cannot follow it, so its fitted D depends on the time window fitted.",
        fontsize=8,
    )
    return fig


def gwyn_comparison_all(literature: xr.Dataset, fits: xr.Dataset) -> Figure:
    """The literature stage's Gwyn figure with the bend runs added on its master-curve panel
    (each at its own Eq. 3 D; the literature figure itself is unchanged)."""
    fig = gwyn_comparison_figure(literature)
    ax = fig.axes[0]
    lows = []
    for k, e in enumerate(fits.restitution.values):
        colour = ("crimson", "darkorange", "darkgreen", "purple")[k % 4]
        for variant, marker, what in (("", "x", "wall impacts"), ("_pairs", "+", "pairs too")):
            for n, i in enumerate(_runs(fits, float(e), variant)):
                D = _D(fits, i)
                if not np.isfinite(D):
                    continue
                t, y = _curve(fits, i)
                keep = (t > 0) & (y > 0)
                lows.append((D * t[keep]).min() if keep.any() else np.inf)
                ax.plot(
                    D * t[keep],
                    y[keep],
                    color=colour,
                    lw=0,
                    marker=marker,
                    ms=3,
                    alpha=0.7,
                    label=f"this pipeline's bend DEM, e = {e:g}, {what}" if n == 0 else None,
                )
    low = min([*lows, ax.get_xlim()[0]])
    ax.set_xlim(low, ax.get_xlim()[1])
    taus = np.geomspace(low, ax.get_xlim()[1], 300)
    ax.plot(taus, attrited_fraction_of_tau(taus), color="k", lw=0.8, alpha=0.5, zorder=0)
    y_low = float(np.nanmin(fits.observed.values[fits.observed.values > 0], initial=1.0))
    ax.set_ylim(min(ax.get_ylim()[0], 0.5 * y_low), ax.get_ylim()[1])
    ax.legend(fontsize=7, loc="lower right")
    ax.set_title(
        ax.get_title() + "\n(bend DEM runs: x counting wall impacts, + particle-particle too)",
        fontsize=9,
    )
    return fig
