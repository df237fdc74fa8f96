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

from attrition.bend.variants import COMPARISON_VARIANTS
from attrition.figures.literature import gwyn_comparison_figure
from attrition.model import attrited_fraction, attrited_fraction_of_tau

__all__ = ["figure_3", "gwyn_comparison_all", "size_distribution_figure"]

_COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown")
_MARKERS = ("o", "^", "s", "D", "v", "P")


def _runs(fits: xr.Dataset, e: float, variant: str = "") -> list[int]:
    return [
        i
        for i in range(fits.sizes["run"])
        if math.isclose(float(fits.run_restitution[i]), e)
        and str(fits.run_variant.values[i]) == variant
    ]


def _comparison_runs(fits: xr.Dataset, e: float) -> list[int]:
    """The comparison bends at ``e`` (variants ``_walls``, ``_topwall``, ``_pairs``)."""
    return [i for variant in COMPARISON_VARIANTS.values() for i in _runs(fits, e, variant)]


def _curve(fits: xr.Dataset, i: int) -> tuple[np.ndarray, np.ndarray]:
    t = fits.time.values[i]
    keep = np.isfinite(t)
    return t[keep], fits.observed.values[i][keep]


def _D(fits: xr.Dataset, i: int, name: str | None = None) -> float:
    """Run ``i``'s D: the headline estimate (the file's ``headline_D``: D_rise) by default,
    ``"D"`` the full-run Eq. 3 fit."""
    name = name or _headline(fits)
    if name == "D":
        return float(fits.value.sel(parameter="D").values[i])
    return float(fits[name].values[i])


def _headline(fits: xr.Dataset) -> str:
    """The name of the headline D of a bend fits file (``D`` in files from before D_rise)."""
    return str(fits.attrs.get("headline_D", "D")).split(":")[0]


def figure_3(fits: xr.Dataset) -> Figure:
    """(a) W'(t) of the seed ensembles (the impacts of ``bend.impacts``), per restitution
    coefficient, with Eq. 3 at their headline D, their whole-run Eq. 3 fits and Eq. 3 at the
    paper's D; (b) the comparison runs (``bend.comparison_impacts``), likewise; (c) every run
    against D t (its own headline D) on the Eq. 3 master curve. Without comparison runs panel
    (b) says so."""
    fig = Figure(figsize=(18, 5.6), layout="constrained")
    ax, px, bx = fig.subplots(1, 3)
    t_end = float(np.nanmax(fits.time.values))
    dense = np.linspace(0.0, t_end, 400)
    tops = {ax: 0.0, px: 0.0}
    for k, e in enumerate(fits.restitution.values):
        colour = _COLOURS[k % len(_COLOURS)]
        marker = _MARKERS[k % len(_MARKERS)]
        row = fits.isel(restitution=k)
        headline = _headline(fits)
        D_mean, D_std = float(row[f"{headline}_mean"]), float(row[f"{headline}_seed_std"])
        ensemble = (
            f"e = {e:g}: {int(row.seeds)} seeds, {headline} = {D_mean:.3g} ± {D_std:.2g} 1/s"
            if np.isfinite(D_mean)
            else f"e = {e:g}: Eq. 3 fits failed"
        )
        groups = (
            (ax, _runs(fits, float(e)), ensemble, "none"),
            (px, _comparison_runs(fits, float(e)), None, colour),
        )
        paper = float(row.paper_D)
        for panel, runs, first_label, face in groups:
            for n, i in enumerate(runs):
                t, y = _curve(fits, i)
                D = _D(fits, i)
                label = first_label if n == 0 else None
                if first_label is None:
                    label = f"e = {e:g}, seed {int(fits.run_seed[i])}: " + (
                        f"{headline} = {D:.3g} 1/s" if np.isfinite(D) else "Eq. 3 fit failed"
                    )
                style = dict(color=colour, lw=0, marker=marker, ms=2.5, mfc=face, alpha=0.6)
                panel.plot(t, y, label=label, **style)
                tops[panel] = max(tops[panel], float(np.nanmax(y)) if y.size else 0.0)
                whole = _D(fits, i, "D")
                if np.isfinite(whole) and headline != "D":
                    panel.plot(dense, attrited_fraction(dense, whole), color=colour, lw=0.6,
                               ls="--", alpha=0.7)  # fmt: skip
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
        (ax, f"(a) impacts: {fits.attrs.get('impacts_counted', '?')}, every seed"),
        (px, f"(b) comparison, impacts: {fits.attrs.get('comparison_impacts') or 'none run'}"),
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
            panel.text(0.5, 0.5, "no such runs (bend.comparison_seeds: none)", ha="center",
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
        xlabel="dimensionless time D t (each run's headline D)",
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
        "Markers: W'(t) of the runs (open: the ensemble; filled: the comparison runs); solid "
        "lines: Eq. 3 at each run's headline D (D_rise: Eq. 3 fitted up to where W' "
        f"reaches {100 * float(fits.attrs.get('rise_fraction', math.nan)):g} % of its final "
        "value); dashed: Eq. 3 fitted to the whole run; dotted: Eq. 3 at the paper's D.\n"
        "W' = mass of chips and fragments formed / initial particle mass. Ghadiri's model "
        "(Eqs. 19-20): chipping at 4-13 m/s, fragmentation above 13 m/s, normal impact speed "
        "(relative normal approach speed for particle pairs).\n"
        "Eq. 3 rises as 2 sqrt(D t / pi) towards a plateau of 1/2; a curve that levels off at a "
        "small W' cannot follow it, so a D fitted to the whole run depends on the run's length; "
        "D_rise does not.",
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
        groups = (
            (_runs(fits, float(e)), "x", fits.attrs.get("impacts_counted", "?")),
            (_comparison_runs(fits, float(e)), "+", fits.attrs.get("comparison_impacts", "?")),
        )
        for runs, marker, what in groups:
            for n, i in enumerate(runs):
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
        ax.get_title() + "\n(bend DEM runs: x the seed ensemble, + the comparison runs)",
        fontsize=9,
    )
    return fig


def size_distribution_figure(fits: xr.Dataset) -> Figure:
    """Eq. 2 against the simulated size distribution: for the first run of each restitution
    coefficient's seed ensemble, W(x, t) at each snapshot time (steps) beside Eq. 2 at the run's
    headline D (lines), and the three readings of W' (legend)."""
    n = fits.sizes["restitution"]
    fig = Figure(figsize=(5.2 * n, 4.6), layout="constrained")
    panels = np.atleast_1d(fig.subplots(1, n))
    colours = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple")
    for panel, e in zip(panels, fits.restitution.values, strict=True):
        runs = _runs(fits, float(e))
        if not runs or not np.isfinite(fits.simulated_W.values[runs[0]]).any():
            panel.text(0.5, 0.5, "no size distribution (run files without initial diameters)",
                       ha="center", transform=panel.transAxes, fontsize=8)  # fmt: skip
            continue
        i = runs[0]
        x = fits["size"].values
        for k, when in enumerate(fits.snapshot.values):
            colour = colours[k % len(colours)]
            simulated = fits.simulated_W.values[i, k]
            if not np.isfinite(simulated).any():
                continue
            gap = float(fits.eq2_largest_difference.values[i, k])
            panel.step(x, simulated, where="post", color=colour, lw=1.2,
                       label=f"t = {when:g} s: simulated (max |diff| {gap:.2f})")  # fmt: skip
            panel.plot(x, fits.eq2_W.values[i, k], color=colour, ls="--", lw=1.0,
                       label=f"t = {when:g} s: Eq. 2")  # fmt: skip
        last = int(np.flatnonzero(np.isfinite(fits.time.values[i]))[-1])
        by_reading = fits.attrited_fraction_by_reading.values[i, :, last]
        readings = ", ".join(
            f"{name} {value:.3g}"
            for name, value in zip(fits.reading.values, by_reading, strict=True)
        )
        panel.set(
            yscale="log",
            ylim=(1e-4, 1.5),
            xlim=(0, 1.02),
            xlabel="particle size x = d / d_o",
            ylabel="W(x, t): mass fraction of size <= x",
            title=f"e = {e:g}, seed {int(fits.run_seed[i])}: {_headline(fits)} = "
            f"{_D(fits, i):.3g} 1/s\nW'(end) by reading: {readings}",
        )
        panel.title.set_fontsize(8)
        panel.legend(fontsize=6.5, loc="upper left")
    fig.suptitle(
        "Eq. 2 against the simulated size distribution of the bend runs (impacts: "
        f"{fits.attrs.get('impacts_counted', '?')}):\nchips sit at small x and their mothers "
        "just below x = 1; Eq. 2 spreads mass diffusively down from x = 1",
        fontsize=9,
    )
    return fig
