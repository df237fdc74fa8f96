"""The fits atlas (:mod:`attrition.stability.fits`): coverage of D's interval against the
points per series, per window, with the 90-98 % band the interval must stay in; and the outlier
study's median bias of D, least squares against each robust option."""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

__all__ = ["plot"]

_COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple")
_BARS = ("tab:red", "tab:blue", "tab:green")


def _coverage_panel(ax, ds: xr.Dataset, window: str) -> None:
    level = float(ds.attrs["confidence_level"])
    ax.axhspan(0.90, 0.98, color="0.9", zorder=0)
    ax.axhline(level, color="0.5", lw=0.8, ls=":")
    noisy = [s for s in ds.noise.values if s > 0]
    for colour, noise in zip(_COLOURS, noisy, strict=False):
        for kind, marker in zip(ds.noise_kind.values, ("o", "s"), strict=True):
            row = ds.sel(window=window, noise=noise, noise_kind=kind)
            label = f"{kind[:4]}. s = {noise:g}"
            ax.plot(ds.points, row.coverage, marker=marker, color=colour, label=label, ms=4)
            ax.plot(ds.points, row.coverage_model_based, marker=marker, color=colour, ls=":",
                    mfc="none", ms=4, lw=0.8)  # fmt: skip
    ax.set_xscale("log")
    ax.set_xticks(ds.points.values, [str(int(n)) for n in ds.points.values])
    ax.minorticks_off()
    ax.set_ylim(0.7, 1.01)
    tau = f"D t {float(ds.window_tau_start.sel(window=window)):g}-"
    tau += f"{float(ds.window_tau_end.sel(window=window)):g}"
    ax.set(xlabel="points per series", ylabel="coverage of the 95 % interval",
           title=f"{window} ({tau})")  # fmt: skip


def plot(ds: xr.Dataset) -> Figure:
    """Coverage per window (solid: the fit's interval; dotted: the model-based covariance
    interval alone; grey band 90-98 %) and the outlier study's median bias of D."""
    windows = list(ds.window.values)
    fig = Figure(figsize=(4.0 * (len(windows) + 1), 4.4), layout="constrained")
    axes = fig.subplots(1, len(windows) + 1)
    for ax, window in zip(axes, windows, strict=False):
        _coverage_panel(ax, ds, str(window))
    axes[0].legend(fontsize=7, loc="lower right")
    ax = axes[-1]
    labels, x = [], 0
    for kind in ds.noise_kind.values:
        for noise in ds.outlier_noise.values:
            labels.append(f"{str(kind)[:4]}. {noise:g}")
            options = list(ds.robust.values)
            width = 0.8 / len(options)
            for j, robust in enumerate(options):
                bias = ds.outlier_median_bias.sel(
                    noise_kind=kind, outlier_noise=noise, contamination="one outlier",
                    robust=robust,
                )  # fmt: skip
                ax.bar(x + width * (j - (len(options) - 1) / 2), 100 * float(bias),
                       width=0.95 * width, color=_BARS[j % len(_BARS)],
                       label=str(robust) if x == 0 else None)  # fmt: skip
            x += 1
    ax.axhspan(-3, 3, color="0.9", zorder=0)
    ax.axhline(0, color="k", lw=0.6)
    ax.set_xticks(np.arange(len(labels)), labels, rotation=45, fontsize=7)
    ax.set(ylabel="median bias of D [%]",
           title=f"one point 50 % high, {int(ds.attrs['outlier_points'])}-point rise")  # fmt: skip
    ax.legend(fontsize=8, title="robust", title_fontsize=8)
    fig.suptitle(
        f"Fits of Eq. 3: {int(ds.attrs['series_per_case'])} series per case "
        "(dotted: model-based covariance interval alone, as before)",
        fontsize=10,
    )
    return fig
