"""The realism stage's figure: D and W'(end) against the contact stiffness."""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

__all__ = ["contact_figure"]


def contact_figure(ds: xr.Dataset) -> Figure:
    """D_rise (left) and W' at the end of the bend (right) against the linear stiffness k_n,
    per restitution: seed mean with the seed standard deviation, the paper's D as a dashed line;
    the Hertz law at the right edge (its own marker), the whole run at one stiffness open."""
    figure = Figure(figsize=(13, 4.5), layout="constrained")
    axes = figure.subplots(1, 2)
    linear = (ds.law.values == "linear") & (ds.own_development.values == 0)
    own = ds.own_development.values == 1
    hertz = ds.law.values == "hertz"
    k = ds.stiffness_normal.values
    k_max = np.nanmax(k) if np.isfinite(k).any() else 1.0
    for name, ax, label in (
        ("D_rise", axes[0], "D_rise (1/s)"),
        ("final_attrited_fraction", axes[1], "W' at the end of the bend"),
    ):
        for r, e in enumerate(ds.restitution.values):
            mean = ds[f"{name}_mean"].isel(restitution=r).values
            std = ds[f"{name}_std"].isel(restitution=r).values
            order = np.argsort(k[linear])
            line = ax.errorbar(k[linear][order], mean[linear][order], yerr=std[linear][order],
                               marker="o", capsize=3, label=f"e = {e:g}, linear")  # fmt: skip
            colour = line[0].get_color()
            if own.any():
                ax.errorbar(k[own], mean[own], yerr=std[own], marker="s", mfc="white",
                            color=colour, ls="none", capsize=3,
                            label=f"e = {e:g}, developed at that k_n")  # fmt: skip
            if hertz.any():
                ax.errorbar(np.full(hertz.sum(), 3.0 * k_max), mean[hertz], yerr=std[hertz],
                            marker="*", ms=11, color=colour, ls="none", capsize=3,
                            label=f"e = {e:g}, Hertz")  # fmt: skip
            if name == "D_rise":
                ax.axhline(float(ds.paper_D.isel(restitution=r)), color=colour, ls="--", lw=1)
        ax.set(xscale="log", yscale="log", xlabel="k_n (N/m); Hertz at the right", ylabel=label)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_title("D_rise (dashed: the paper's D)")
    axes[1].set_title("W' per bend")
    axes[1].legend(fontsize=7, loc="center left", bbox_to_anchor=(1.02, 0.5))
    figure.suptitle(
        f"Does D survive a physical contact? (bends at U = {float(ds.velocity):g} m/s, "
        f"{ds.sizes['seed']} seeds)"
    )
    return figure
