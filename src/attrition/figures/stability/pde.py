"""The PDE atlas (:mod:`attrition.stability.pde`): FTCS's errors and growth per step through its
guard D dt/dx^2 = 1/2, and Crank-Nicolson's errors up to D dt/dx^2 = 1e4 with and without the
Rannacher start, each against the 1 % line."""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

__all__ = ["plot"]

_COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:red")
_FLOOR = 1e-8  # errors below it at the bottom of the log axis
_CEILING = 1e3  # overflowed runs at the top


def _shown(values: xr.DataArray) -> np.ndarray:
    return np.clip(np.where(np.isinf(values), _CEILING, values), _FLOOR, _CEILING)


def plot(ds: xr.Dataset) -> Figure:
    """(a) FTCS errors, (b) FTCS growth per step, (c) Crank-Nicolson W' error, (d) its nodal
    error; the guard as a vertical line, 1 % as a horizontal one."""
    fig = Figure(figsize=(16, 4.4), layout="constrained")
    ax_f, ax_g, ax_c, ax_n = fig.subplots(1, 4)
    guard = float(ds.attrs["ftcs_guard"])
    for colour, n in zip(_COLOURS, ds.points.values, strict=False):
        row = ds.sel(points=n)
        ran = bool(np.isfinite(row.ftcs_growth).any())  # FTCS is left out of the finest grids
        ax_f.semilogy(ds.ftcs_number, _shown(row.ftcs_relative_error), "o-", color=colour,
                      ms=3, label=f"{n} nodes: W'" if ran else None)  # fmt: skip
        ax_f.semilogy(ds.ftcs_number, _shown(row.ftcs_nodal_error), "s:", color=colour, ms=3,
                      mfc="none", label=f"{n} nodes: max nodal" if ran else None)  # fmt: skip
        ax_g.plot(ds.ftcs_number, row.ftcs_growth, "o", color=colour, ms=4,
                  label=f"{n} nodes" if ran else None)  # fmt: skip
        if ran:
            ax_g.plot(ds.ftcs_number, row.ftcs_amplification, "-", color=colour, lw=0.8)
        for start, style in zip(ds.start.values, (":", "-"), strict=True):
            cell = row.sel(start=start)
            name = "plain" if start == 0 else f"Rannacher {start}"
            refused = cell.cn_accepted == 0
            for ax, error in ((ax_c, cell.cn_relative_error), (ax_n, cell.cn_nodal_error)):
                ax.loglog(ds.cn_number, _shown(error), style, color=colour, lw=1,
                          label=f"{n} nodes, {name}" if ax is ax_c else None)  # fmt: skip
                ax.loglog(ds.cn_number.where(~refused), _shown(error.where(~refused)), "o",
                          color=colour, ms=3)  # fmt: skip
                ax.loglog(ds.cn_number.where(refused), _shown(error.where(refused)), "x",
                          color=colour, ms=5)  # fmt: skip
    for ax in (ax_f, ax_g):
        ax.axvline(guard, color="k", lw=1.2)
        ax.text(guard, 0.02, " guard", transform=ax.get_xaxis_transform(), fontsize=8)
    for ax in (ax_f, ax_c, ax_n):
        ax.axhline(0.01, color="grey", ls="--", lw=0.8)
        ax.set_ylim(_FLOOR / 2, _CEILING * 3)
    ax_g.axhline(1.0, color="grey", ls="--", lw=0.8)
    ax_g.set_ylim(0.0, 2.0)
    ax_f.set(xlabel="D dt / dx^2", ylabel="error at t_end (top: overflow)",
             title="(a) FTCS: W' (o), nodal (s) error")  # fmt: skip
    ax_g.set(xlabel="D dt / dx^2", ylabel="growth of the nodal error per step",
             title="(b) FTCS growth per step (line: theory)")  # fmt: skip
    ax_c.set(xlabel="D dt / dx^2", ylabel="|W'/W'_Eq3 - 1| at t_end",
             title="(c) CN: W' error (x: refused)")  # fmt: skip
    ax_n.set(xlabel="D dt / dx^2", ylabel="max |W - Eq. 2| at t_end",
             title="(d) CN: nodal error (dotted: plain)")  # fmt: skip
    ax_f.legend(fontsize=6)
    ax_g.legend(fontsize=7)
    ax_c.legend(fontsize=6)
    fig.suptitle(f"Eq. 1 by finite differences to D t = {ds.attrs['tau_end']:g} "
                 "(1 % dashed)", fontsize=10)  # fmt: skip
    return fig
