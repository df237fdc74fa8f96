"""Reordering the particle arrays for memory locality (between chunks of a run).

In a long run the particles' order in memory drifts away from their order in space, and with
10^5 particles the arrays no longer fit in cache: every pair then costs cache misses, and the
wall contacts, spread evenly through the arrays, make every cache line of a dozen arrays pass
through memory each step. :func:`sort_particles` renumbers the particles so that those within
``wall_band`` of the pipe wall come first and each group runs along z (by neighbour cell): the
wall work then streams over a compact block and pairs sit close in memory.

The physics is unchanged (the same pairs with the same contact histories, renumbered; a pair
whose order flips gets its tangential spring negated, as it is stored for the lower index). Not
bit for bit: forces are summed in another order. ``state.ids`` keeps each particle's identity;
the returned order lets a caller permute its own per-particle arrays (an external force) too.
"""

from __future__ import annotations

import math

import numpy as np

from attrition.dem.scene import Scene
from attrition.dem.state import ParticleState

__all__ = ["sort_particles"]

_PER_PARTICLE = (
    "position", "velocity", "angular_velocity", "acceleration", "acceleration_prev",
    "angular_acceleration", "angular_acceleration_prev", "radius", "mass", "inertia", "ids",
    "wall_history", "wall_touch",
)  # fmt: skip


def spatial_order(state: ParticleState, scene: Scene, *, wall_band: float) -> np.ndarray:
    """Indices that put near-wall particles first, each group ordered by neighbour cell."""
    lo, hi = scene.grid_bounds()
    cutoff = 2.0 * float(state.radius.max()) + scene.skin
    shape = np.maximum(np.floor((hi - lo) / cutoff).astype(np.int64), 1)
    cell = np.clip(((state.position - lo) / (hi - lo) * shape).astype(np.int64), 0, shape - 1)
    key = (cell[:, 2] * shape[1] + cell[:, 1]) * shape[0] + cell[:, 0]
    if scene.geometry == "pipe":
        rho = np.hypot(state.position[:, 0], state.position[:, 1])
        interior = (scene.half_width() - rho - state.radius) > wall_band
        key = key + interior.astype(np.int64) * int(np.prod(shape))
    return np.argsort(key, kind="stable")


def sort_particles(
    state: ParticleState, scene: Scene, *, wall_band: float | None = None
) -> np.ndarray:
    """Reorder ``state`` in place (see the module); return ``order``: new index k holds the
    particle that was at ``order[k]``. ``wall_band`` (m) defaults to one radius."""
    n = state.n_particles
    if n == 0:
        return np.zeros(0, np.int64)
    band = float(state.radius.max()) if wall_band is None else float(wall_band)
    if not (math.isfinite(band) and band >= 0):
        raise ValueError(f"wall_band must be a finite length >= 0, got {wall_band!r}")
    order = spatial_order(state, scene, wall_band=band)
    inverse = np.empty(n, np.int64)
    inverse[order] = np.arange(n)
    for name in _PER_PARTICLE:
        value = getattr(state, name)
        if value is not None:
            setattr(state, name, np.ascontiguousarray(value[order]))
    nl = state.neighbours
    rows = np.repeat(np.arange(n), np.diff(nl.offsets))
    a = inverse[rows]
    b = inverse[nl.index]
    flip = a > b
    first = np.where(flip, b, a)
    second = np.where(flip, a, b)
    entries = np.lexsort((second, first))
    nl.offsets = np.concatenate([[0], np.cumsum(np.bincount(first, minlength=n))]).astype(np.int64)
    nl.index = np.ascontiguousarray(second[entries], dtype=np.int64)
    if nl.pair_history is not None:
        hist = np.where(flip[:, None], -nl.pair_history, nl.pair_history)
        nl.pair_history = np.ascontiguousarray(hist[entries])
        nl.pair_touch = np.ascontiguousarray(nl.pair_touch[entries])
    state._work.clear()
    return order
