"""The DEM overlap atlas (:mod:`attrition.stability.overlap`): the largest overlap of a head-on
impact against v sqrt(m*/k_n), where the spheres pass through, and the overlap guards."""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

__all__ = ["plot"]


def plot(ds: xr.Dataset) -> Figure:
    """One panel per impact: the measured largest overlap (markers, one colour per e, filled
    where the spheres passed through), the exact single-contact overlap x f(zeta) (lines; for
    the piece at the wall the undamped series limit x, dotted), the overlap guards (horizontal,
    dashed) and the smallest reduced speed that passed through (vertical, per e)."""
    fig = Figure(figsize=(16, 4.8), layout="constrained")
    axes = fig.subplots(1, ds.sizes["contact"], sharey=True)
    x = ds.reduced_speed.values
    for c, ax in enumerate(axes):
        contact = str(ds.contact.values[c])
        for i, e in enumerate(ds.restitution.values):
            colour = f"C{i}"
            measured = ds.largest_overlap.isel(contact=c, restitution=i).values
            passed = ds.passed_through.isel(contact=c, restitution=i).values.astype(bool)
            ax.plot(x[~passed], measured[~passed], "o", ms=3.5, color=colour, mfc="none")
            ax.plot(x[passed], measured[passed], "o", ms=3.5, color=colour, label=f"e = {e:g}")
            if contact != "piece-at-wall":
                ax.plot(x, ds.exact_overlap.isel(restitution=i), color=colour, lw=0.8)
            if "guard_stops_first" in ds:
                missed = (ds.guard_stops_first.isel(contact=c, restitution=i) == 0).any("guard")
                label = "guard missed: passed within one step" if i == 0 else None
                ax.plot(x[missed.values], measured[missed.values], "x", color="red", ms=7,
                        label=label)  # fmt: skip
            fail = float(ds.failure_reduced_speed.isel(contact=c, restitution=i))
            if np.isfinite(fail):
                ax.axvline(fail, color=colour, lw=0.8, ls=":")
        if contact == "piece-at-wall":
            ax.plot(x, x, color="grey", lw=0.8, ls=":", label="x (undamped, in series)")
        for g, name in enumerate(ds.guard.values):
            limit = float(ds.overlap_limit.isel(guard=g))
            ax.axhline(limit, color="black", ls="--", lw=1.2 - 0.4 * g)
            ax.text(x[0], limit * 1.08, f"guard {name}.overlap_limit = {limit:g}", fontsize=7)
        speed = float(np.interp(1.0, x, ds.impact_speed.isel(contact=c).values))
        ax.set(xscale="log", yscale="log", title=f"{contact} (x = 1: {speed:.3g} m/s)",
               xlabel="reduced speed x = v sqrt(m*/k_n) / r_small")  # fmt: skip
        ax.legend(fontsize=7, loc="lower right")
    axes[0].set_ylabel("largest overlap / smaller radius")
    fig.suptitle(
        "filled: passed through (piece at the wall: the particle reached the wall through it); "
        "lines: exact x f(zeta); dotted verticals: first pass-through; dashed: overlap guards; "
        "red x: passed through before a guard could stop the run"
    )
    return fig
