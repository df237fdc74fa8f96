"""The DEM time-step atlas (:mod:`attrition.stability.dem`): restitution error and blow-up
against dt / t_c, with the guard min(1/10, 0.07/|ln e|) and the measured boundaries on one
picture."""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib import colormaps
from matplotlib.colors import LogNorm
from matplotlib.figure import Figure
from matplotlib.ticker import LogLocator, NullLocator

__all__ = ["plot"]


def _edges(values: np.ndarray) -> np.ndarray:
    """Cell edges (geometric midpoints) of log-spaced centres."""
    logs = np.log(values)
    mid = 0.5 * (logs[1:] + logs[:-1])
    return np.exp(np.concatenate([[2 * logs[0] - mid[0]], mid, [2 * logs[-1] - mid[-1]]]))


def plot(ds: xr.Dataset) -> Figure:
    """Top: per impact, the worst restitution error (over speeds and phases) on dt / t_c x e,
    the 1 % contour, the runs that blew up (x), the guard (dashed) and where the study's
    time step sits (white dots). Bottom: the restitution error of two particles against dt / t_c
    for each e; the largest overlap at the top speed; the pipe scene's energy growth."""
    fig = Figure(figsize=(17, 9), layout="constrained")
    top = fig.subfigures(2, 1, height_ratios=[1.1, 1])
    heat = top[0].subplots(1, ds.sizes["contact"], sharey=True)
    x = ds.dt_ratio.values
    e = ds.restitution.values
    stable = float(ds.attrs.get("guard_stability_fraction", 0.1))
    decay = float(ds.attrs.get("guard_restitution_decay", np.inf))

    def guard_of(value: float) -> float:
        """The guard's dt / t_c at restitution ``value``."""
        log_e = abs(np.log(value))
        return min(stable, decay / log_e) if log_e > 0 else stable

    accuracy = float(ds.attrs.get("accuracy", 0.01))
    error = ds.restitution_error.max("speed").values
    norm = LogNorm(1e-6, 1e2)
    ey = np.arange(e.size)
    mesh = None
    for c, ax in enumerate(heat):
        mesh = ax.pcolormesh(
            _edges(x), np.arange(e.size + 1) - 0.5, np.clip(error[c], 1e-6, 1e2), norm=norm,
            cmap="viridis", shading="flat",
        )  # fmt: skip
        ax.contour(x, ey, error[c], levels=[accuracy], colors="white", linewidths=1.5)
        bad = ds.unstable.isel(contact=c).max("speed").values.astype(bool)
        jj, ii = np.nonzero(bad.T)
        ax.plot(x[jj], ii, "x", color="red", ms=4, mew=1.0)
        ax.step(ds.guard_dt_ratio.isel(contact=c).values, ey, where="mid", color="black",
                ls="--", lw=1.5)  # fmt: skip
        if "proposed_guard_dt_ratio" in ds:
            ax.step(ds.proposed_guard_dt_ratio.values, ey, where="mid", color="orange", lw=1.5)
        ax.plot(ds.study_dt_ratio.isel(contact=c).values, ey, "o", mfc="white", mec="k", ms=5)
        ax.set(xscale="log", title=str(ds.contact.values[c]), xlabel="dt / t_c (lightest pair)")
    heat[0].set(yticks=ey, yticklabels=[f"{v:g}" for v in e], ylabel="restitution e")
    top[0].colorbar(mesh, ax=heat, label="restitution error |e_measured/e - 1| (worst)")
    top[0].suptitle(
        f"white line: {accuracy:.0%} error; red x: blew up (created energy, passed through, "
        f"non-finite); white dots: the study's dt\ndashed: the guard dt = t_c min({stable:g}, "
        f"{decay:g}/|ln e|); orange: "
        f"min(1/10, c/|ln e|) with the largest c within every 1 % boundary (the atlas's own fit)"
    )
    lines, overlap, pipe = top[1].subplots(1, 3)
    pair = list(ds.contact.values).index("particle-particle")
    shades = colormaps["plasma"](np.linspace(0.0, 0.9, e.size))
    for i, value in enumerate(e):
        lines.plot(x, ds.restitution_error.isel(contact=pair, restitution=i).max("speed"),
                   marker=".", lw=1, color=shades[i], label=f"e = {value:g}")  # fmt: skip
    lines.axhline(accuracy, color="grey", lw=1)
    lines.plot(ds.guard_dt_ratio.isel(contact=pair).values,
               ds.restitution_error_at_guard.isel(contact=pair).values, "D", mfc="none",
               mec="black", ms=5, label="at the guard (each e)")  # fmt: skip
    lines.axvline(stable, color="black", ls="--", lw=1.5, label=f"t_c x {stable:g}")
    lines.set(xscale="log", yscale="log", xlabel="dt / t_c", ylabel="restitution error",
              title="two particles, head on", ylim=(1e-8, 1e3))  # fmt: skip
    lines.legend(fontsize=7, ncol=2)
    fast = ds.isel(speed=-1)
    for c, name in enumerate(ds.contact.values):
        overlap.plot(x, fast.largest_overlap.isel(contact=c).max("restitution"), marker=".",
                     label=str(name))  # fmt: skip
    overlap.axvline(stable, color="black", ls="--", lw=1.5)
    overlap.set(xscale="log", yscale="log", xlabel="dt / t_c",
                ylabel="largest overlap / smaller radius (all e)",
                title=f"largest overlap at {float(ds.speed[-1]):g} m/s")  # fmt: skip
    overlap.legend(fontsize=7)
    px = ds.pipe_dt_ratio.values
    for i, value in enumerate(ds.pipe_restitution.values):
        growth = np.maximum(ds.pipe_energy_growth.isel(pipe_restitution=i).values, 1e-12)
        pipe.plot(px, growth, marker="o", label=f"pipe scene, e = {value:g}")
    pipe.axhline(float(ds.attrs.get("pipe_energy_tolerance", 0.01)), color="grey", lw=1)
    for i, value in enumerate(ds.pipe_restitution.values):
        pipe.axvline(guard_of(float(value)), color=f"C{i}", ls="--", lw=1.2,
                     label=f"guard, e = {value:g}")  # fmt: skip
        if value in e:
            blow = float(ds.blow_up_dt_ratio.sel(contact="particle-particle", restitution=value))
            if np.isfinite(blow):
                pipe.axvline(blow, color=f"C{i}", lw=1, ls=":",
                             label=f"two particles blow up, e = {value:g}")  # fmt: skip
        stopped = np.char.startswith(
            ds.pipe_guard_outcome.isel(pipe_restitution=i).values.astype(str), "stopped"
        )
        if stopped.any():
            pipe.plot(px[stopped], np.full(stopped.sum(), 3e-12), "v", color=f"C{i}", ms=5,
                      label=f"guarded run stopped (overlap), e = {value:g}")  # fmt: skip
    pipe.set(xscale="log", yscale="log", xlabel="dt / t_c", ylim=(1e-12, 1e3),
             xlim=(min(x.min(), px.min()), max(x.max(), px.max()) * 1.1),
             ylabel="largest total-energy rise / initial kinetic energy (0 at 1e-12)",
             title=f"pipe scene: {ds.attrs.get('pipe_particles')} particles, "
                   f"{1e3 * float(ds.attrs.get('pipe_duration_s', np.nan)):g} ms")  # fmt: skip
    pipe.legend(fontsize=7)
    for ax in (lines, pipe):  # a decade per tick on these wide axes (minor ticks cost seconds)
        ax.yaxis.set_major_locator(LogLocator(numticks=8))
        ax.yaxis.set_minor_locator(NullLocator())
    return fig
