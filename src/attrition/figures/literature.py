"""Figures of the literature stage: Figs. 1-2 of Lim & Wang (2005) redrawn, and the Gwyn figure.

Every figure is a function of the fits Dataset (``results/fits/literature.nc``, written by
``attrition fit``) that returns a :class:`matplotlib.figure.Figure` (no pyplot state).

A series of kind ``reported_curve`` has no digitised points: it is drawn as a line, labelled
"reported fit (Lim & Wang 2005), no digitised points", never as markers. Digitised points are
drawn as markers (the paper's symbols) with this pipeline's Eq. 3 fit as a line.
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from attrition.model import PLATEAU, attrited_fraction, attrited_fraction_of_tau, short_time_limit

__all__ = ["figure_1", "figure_2", "gwyn_comparison_figure"]

REPORTED_LABEL = "reported fit (Lim & Wang 2005), no digitised points"
PLATEAU_LABEL = "W' → 1/2 (the paper says 1)"
_COLOURS = (
    "tab:blue",
    "tab:orange",
    "tab:green",
    "tab:red",
    "tab:purple",
    "tab:brown",
    "tab:pink",
    "tab:olive",
    "tab:cyan",
    "navy",
    "darkgoldenrod",
    "black",
)  # distinct on white; no grey, which the reference lines use
_PANELS = {
    "1": (("1a", "(a) NaCl and molecular sieve, 41 kPa"), ("1b", "(b) porous silica beads")),
    "2": (("2a", "(a) soda glass agglomerates"), ("2b", "(b) lime sorbent, CFB")),
}
_TITLES = {
    "1": "Fig. 1 of Lim & Wang (2005), redrawn: annular shear cells",
    "2": "Fig. 2 of Lim & Wang (2005), redrawn: fluidized beds",
}


def _marker(row) -> str:
    """The paper's marker of a series, or a circle for a series the paper does not have (a
    user's own CSV, whose ``paper_marker`` is "not given")."""
    marker = str(row.paper_marker.values)
    return "o" if marker == "not given" else marker


def _time_unit(seconds: float) -> tuple[str, float]:
    """A readable unit for a time axis ending at ``seconds``."""
    if seconds > 3 * 3600:
        return "h", 3600.0
    if seconds > 300:
        return "min", 60.0
    return "s", 1.0


def _param(row: xr.Dataset, model: str, name: str) -> float:
    if model not in row.model.values:
        return math.nan
    return float(row.value.sel(model=model, parameter=name))


def _converged(row: xr.Dataset, model: str) -> bool:
    return model in row.model.values and bool(int(row.converged.sel(model=model)))


def _points(row: xr.Dataset) -> tuple[np.ndarray, np.ndarray]:
    n = int(row.n_points)
    return row.time.values[:n], row.observed.values[:n]


def _series_label(row: xr.Dataset, with_material: bool) -> str:
    condition = str(row.condition_label.values)
    if with_material:
        return f"{row.material.values}, {condition}"
    return condition


def _draw_panel(ax, fits: xr.Dataset, panel: str, title: str) -> tuple[int, int]:
    """One panel; returns (number of series, number of them that are reported curves)."""
    rows = [
        fits.sel(dataset=d)
        for d in fits.dataset.values
        if str(fits.paper_figure.sel(dataset=d).values) == panel
    ]
    rows.sort(key=lambda r: (str(r.material.values), float(r.condition_value)))
    if not rows:
        ax.text(0.5, 0.5, f"no series of Fig. {panel}", ha="center", transform=ax.transAxes)
        return 0, 0
    t_end = max(max(float(r.window_stop_s), float(np.nanmax(r.time.values))) for r in rows)
    unit, scale = _time_unit(t_end)
    dense = np.linspace(0.0, t_end, 400)
    materials = {str(r.material.values) for r in rows}
    reported = 0
    for colour, row in zip(_COLOURS, rows, strict=False):
        label = _series_label(row, with_material=len(materials) > 1)
        D_paper = float(row.reported_D)
        if str(row.kind.values) == "reported_curve":
            reported += 1
            ax.plot(
                dense / scale,
                attrited_fraction(dense, D_paper),
                color=colour,
                lw=1.8,
                label=f"{label}, D = {D_paper:.3g} 1/s\n{REPORTED_LABEL}",
            )
            continue
        t, y = _points(row)
        ax.plot(
            t / scale,
            y,
            ls="none",
            marker=_marker(row),
            mfc="none",
            color=colour,
            label=f"{label}: digitised ({row.points_file.values})",
        )
        if _converged(row, "diffusion"):
            D_fit = _param(row, "diffusion", "D")
            se = float(row.stderr.sel(model="diffusion", parameter="D"))
            ax.plot(
                dense / scale,
                attrited_fraction(dense, D_fit),
                color=colour,
                lw=1.5,
                label=f"  Eq. 3 fit, D = {D_fit:.3g} ± {se:.2g} 1/s",
            )
        else:
            ax.plot([], [], color=colour, label="  Eq. 3 fit did not converge")
        ax.plot(
            dense / scale,
            attrited_fraction(dense, D_paper),
            color=colour,
            lw=0.9,
            ls=":",
            label=f"  paper's D = {D_paper:.3g} 1/s",
        )
    ax.axhline(PLATEAU, color="grey", ls="--", lw=1, label=PLATEAU_LABEL)
    ax.set(
        xlabel=f"attrition time t ({unit})",
        ylabel="attrited weight fraction W'",
        title=title,
        xlim=(0, t_end / scale),
        ylim=(0, 0.6),
    )
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncols=2)
    return len(rows), reported


def _footnote(n_series: int, n_reported: int) -> str:
    if n_reported == 0:
        return f"All {n_series} series are digitised points (markers) with their Eq. 3 fits."
    return (
        f"{n_reported} of {n_series} series have no digitised points: their lines are the paper's "
        "reported fits (Eq. 3 at the D of its caption),\nNOT MEASURED DATA, drawn over time "
        "windows chosen by this project (data/literature/*.yaml)."
    )


def _paper_figure(fits: xr.Dataset, number: str) -> Figure:
    fig = Figure(figsize=(12, 5.2), layout="constrained")
    axes = fig.subplots(1, 2)
    totals = np.zeros(2, dtype=int)
    for ax, (panel, title) in zip(axes, _PANELS[number], strict=True):
        totals += _draw_panel(ax, fits, panel, title)
    fig.suptitle(_TITLES[number])
    fig.supxlabel(_footnote(*totals), fontsize=8.5, color="darkred")
    return fig


def figure_1(fits: xr.Dataset) -> Figure:
    """Fig. 1: annular shear cells, (a) NaCl and molecular sieve at 41 kPa, (b) silica beads."""
    return _paper_figure(fits, "1")


def figure_2(fits: xr.Dataset) -> Figure:
    """Fig. 2: fluidized beds, (a) soda glass at 1.1-1.3 Umf, (b) lime sorbent at 2 and 4 m/s."""
    return _paper_figure(fits, "2")


def _collapse_D(row: xr.Dataset) -> tuple[float, str]:
    """The D that puts a series on the master curve: its own Eq. 3 fit, else the paper's."""
    if _converged(row, "diffusion"):
        return _param(row, "diffusion", "D"), "fit"
    return float(row.reported_D), "paper"


def gwyn_comparison_figure(fits: xr.Dataset) -> Figure:
    """Every series against D t on log-log axes, on the master curve W'(D t), with Gwyn fits.

    Replaces the paper's Eq. 21 argument (the Taylor series of every exponential of Eq. 3,
    which diverges term by term): Eq. 3's short-time limit is Gwyn's law with m = 1/2 exactly,
    and a power law fitted over a window that reaches the plateau reports a smaller m.
    """
    fig = Figure(figsize=(14, 6.5), layout="constrained")
    grid = fig.add_gridspec(1, 2, width_ratios=(1.0, 1.05))
    ax = fig.add_subplot(grid[0])
    table_ax = fig.add_subplot(grid[1])
    table_ax.axis("off")

    taus = []
    rows_text = []
    # one colour per series, repeated in the table
    colours = [_COLOURS[i % len(_COLOURS)] for i in range(fits.sizes["dataset"])]
    for colour, series in zip(colours, fits.dataset.values, strict=True):
        row = fits.sel(dataset=series)
        D, origin = _collapse_D(row)
        t, y = _points(row)
        keep = (t > 0) & (y > 0)
        tau = D * t[keep]
        taus.append(tau)
        kind = str(row.kind.values)
        if kind == "reported_curve":
            ax.plot(tau, y[keep], color=colour, lw=1.5)
        else:
            ax.plot(
                tau,
                y[keep],
                ls="none",
                marker=_marker(row),
                mfc="none",
                color=colour,
            )
        K, m = _param(row, "gwyn", "K"), _param(row, "gwyn", "m")
        if _converged(row, "gwyn"):
            t_line = np.geomspace(t[keep].min(), t[keep].max(), 100)
            ax.plot(D * t_line, K * t_line**m, color=colour, lw=1.0, ls="--")
            gwyn_text = (f"{K:.3g}", f"{m:.3f}")
        else:
            gwyn_text = ("no fit", "no fit")
        rows_text.append(
            [
                str(series),
                "reported curve" if kind == "reported_curve" else kind,
                f"{float(row.reported_D):.3g}",
                f"{D:.3g} ({origin})",
                *gwyn_text,
                f"{tau.max():.2g}" if tau.size else "-",
            ]
        )

    low = min((t.min() for t in taus if t.size), default=1e-4) / 2
    grid_tau = np.geomspace(low, 10, 400)
    ax.plot(
        grid_tau,
        attrited_fraction_of_tau(grid_tau),
        color="k",
        lw=7,
        alpha=0.15,
        zorder=0,
        label="Eq. 3 master curve W'(D t)",
    )
    short = grid_tau[grid_tau < 0.3]
    ax.plot(
        short,
        short_time_limit(short, 1.0),
        color="0.2",
        ls="-.",
        lw=1.0,
        zorder=1,
        label="short-time limit 2 √(D t / π): Gwyn with m = 1/2",
    )
    ax.axhline(PLATEAU, color="grey", ls="--", lw=1, label=PLATEAU_LABEL)
    ax.plot([], [], color="0.3", lw=1.2, label=f"series line: {REPORTED_LABEL}")
    ax.plot(
        [], [], color="0.3", ls="none", marker="o", mfc="none", label="markers: digitised points"
    )
    ax.plot([], [], color="0.3", ls="--", lw=1.0, label="dashed: the series' own Gwyn fit K t^m")
    ax.set(
        xscale="log",
        yscale="log",
        xlabel="dimensionless time D t (D of each series' Eq. 3 fit)",
        ylabel="attrited weight fraction W'",
        title=f"All {fits.sizes['dataset']} series on the master curve W'(D t); "
        "Gwyn's m depends on the window",
        xlim=(low, 10),
        ylim=(min(1e-2, float(attrited_fraction_of_tau(low))), 1.0),
    )
    ax.legend(fontsize=7, loc="lower right")
    n_reported = int(np.count_nonzero(fits.kind.values == "reported_curve"))
    fig.suptitle(_footnote(fits.sizes["dataset"], n_reported), fontsize=9, color="darkred")

    columns = [
        "series",
        "kind",
        "paper D (1/s)",
        "D used (1/s)",
        "Gwyn K (s^-m)",
        "Gwyn m",
        "max D t",
    ]
    table = table_ax.table(
        cellText=rows_text, colLabels=columns, loc="upper center", cellLoc="left", colLoc="left"
    )
    table.auto_set_font_size(False)
    table.set_fontsize(7)
    table.auto_set_column_width(list(range(len(columns))))
    table.scale(1.0, 1.35)
    for i, colour in enumerate(colours, start=1):
        table[i, 0].get_text().set_color(colour)
    table_ax.set_title("Gwyn fits W' = K t^m of each series (t in s)", fontsize=9)
    table_ax.text(
        0.0,
        0.02,
        "This figure replaces the paper's Eq. 21, a term-by-term Taylor expansion of Eq. 3 that\n"
        "diverges. Eq. 3 is Gwyn's law with m = 1/2 exactly at short times (D t << 0.1) and\n"
        "saturates at W' = 1/2; a power law fitted over a window that reaches the plateau\n"
        "reports m < 1/2. 'reported curve': no digitised points exist; the line is Eq. 3 at the\n"
        "paper's D over a window chosen by this project, not measured data, so it lies on the\n"
        "master curve by construction. Its Gwyn fit uses the same equally spaced times.",
        transform=table_ax.transAxes,
        fontsize=7.5,
        va="bottom",
    )
    return fig
