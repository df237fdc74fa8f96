"""A film of a bend: the particles at the top of the pipe and W'(t), one frame per snapshot.

:func:`bend_animation` draws, for each snapshot of a bend file (:mod:`attrition.bend.output`,
every ``bend.snapshot_interval`` s), a side view (the x-z projection) of the last ``window`` m of
the pipe below the imposed wall, the particles drawn to scale and coloured by their speed on one
colour scale for the whole film, those that have chipped (and the chips and fragments in the
flow) ringed in black; beside it W'(t)
(:data:`attrition.bend.fragments.ATTRITED_FRACTION_DEFINITION`) drawn up to the frame's time.
:func:`write_gif` writes it with matplotlib's Pillow writer.
The figure is a :class:`matplotlib.figure.Figure` (no pyplot state).
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import xarray as xr
from matplotlib.animation import FuncAnimation, PillowWriter
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import EllipseCollection
from matplotlib.colors import Normalize
from matplotlib.figure import Figure

from attrition.bend.state import CHIPPED, PIECE
from attrition.io.vtk import pipe_dimensions, snapshots

__all__ = ["WINDOW", "bend_animation", "write_gif"]

WINDOW = 0.15
"""Length of the pipe shown below the wall, m."""


def bend_animation(bend: xr.Dataset, *, window: float = WINDOW, dpi: int = 100) -> FuncAnimation:
    """The film of a bend file (module docstring): one frame per snapshot."""
    shots = snapshots(bend)
    if "attrited_fraction" not in bend or shots[0].attrited is None:
        raise ValueError("the film needs a bend file (snapshots and W'(t) of `attrition bend`)")
    diameter, length = pipe_dimensions(bend)
    bottom = max(0.0, length - window)
    speeds = [np.linalg.norm(s.velocity, axis=1) for s in shots]
    top_speed = max((float(v.max()) for v in speeds if v.size), default=1.0)
    norm = Normalize(0.0, top_speed if top_speed > 0 else 1.0)
    times = bend["time"].values
    w = bend["attrited_fraction"].values

    figure = Figure(figsize=(6.4, 4.8), dpi=dpi, layout="constrained")
    FigureCanvasAgg(figure)
    ratio = max(0.35, min(1.0, 2.5 * diameter / (length - bottom)))
    side, curve = figure.subplots(1, 2, gridspec_kw={"width_ratios": [ratio, 1.0]})
    r = 0.5 * diameter
    side.set(
        xlim=(-r, r),
        ylim=(bottom, length),
        aspect="equal",
        xlabel="x (m)",
        ylabel="z (m)",
    )
    side.axhline(length, color="k", lw=2)
    for x in (-r, r):
        side.axvline(x, color="0.4", lw=1)
    discs = EllipseCollection(
        [],
        [],
        np.zeros(0),
        units="xy",
        offsets=np.zeros((0, 2)),
        offset_transform=side.transData,
        cmap="viridis",
        norm=norm,
        linewidths=0.0,
    )
    side.add_collection(discs)
    figure.colorbar(discs, ax=side, label="speed (m/s)", location="bottom", shrink=0.9)
    title = figure.suptitle(" ")
    curve.set(
        xlim=(0.0, float(times[-1]) if times[-1] > 0 else 1.0),
        ylim=(0.0, max(float(np.nanmax(w)) * 1.1, 1e-6)),
        xlabel="t since the wall (s)",
        ylabel="W'",
    )
    (line,) = curve.plot([], [], color="C3")
    curve.plot(times, w, color="C3", alpha=0.15)
    figure.draw_without_rendering()  # lay the panels out once, then keep them for every frame
    figure.set_layout_engine("none")

    def draw(k: int):
        snap = shots[k]
        shown = snap.position[:, 2] > bottom - snap.diameter
        xz = snap.position[shown][:, [0, 2]]
        size = snap.diameter[shown]
        discs.set_offsets(xz)
        discs.set_widths(size)
        discs.set_heights(size)
        discs.set_angles(np.zeros(size.size))
        discs.set_array(speeds[k][shown])
        broken = np.isin(snap.attrited[shown], (CHIPPED, PIECE))
        discs.set_edgecolors(np.where(broken[:, None], [[0, 0, 0, 1]], [[0, 0, 0, 0]]))
        discs.set_linewidths(np.where(broken, 1.2, 0.0))
        upto = times <= snap.time + 1e-12
        line.set_data(times[upto], w[upto])
        title.set_text(
            f"bend, t = {1e3 * snap.time:.1f} ms after the wall (ringed: chipped, or a piece)"
        )
        return discs, line, title

    return FuncAnimation(figure, draw, frames=len(shots), blit=False, repeat=False)


def write_gif(
    bend: xr.Dataset, path: str | os.PathLike[str], *, dpi: int = 100, fps: int = 8
) -> Path:
    """Write the film of ``bend`` as a GIF (Pillow writer) at ``dpi``; return the path."""
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    film = bend_animation(bend, dpi=dpi)
    film.save(target, writer=PillowWriter(fps=fps), dpi=dpi)
    return target
