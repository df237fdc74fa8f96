"""Chips and fragments entering the flow as DEM particles: where they start and how they grow.

With ``bend.fragments = "particles"`` the pieces of an impact (:mod:`attrition.breakage`) at
least ``min_diameter`` across become DEM particles of their own size and mass; smaller ones stay
fines. A piece cannot appear at its full size without overlapping its mother or a neighbour (a
chipped mother and her chip, r1^3 + rc^3 = r0^3, never fit in the mother's old sphere, since
r1 + rc > r0), and a linear spring would fire an overlapping piece off at
sqrt(k/m) x overlap, several m/s for a 1 mm piece. So each piece **starts small and grows**
(radius expansion): it is placed where it overlaps nothing, with a start radius no larger than
the free room there, and its radius grows linearly to its final value over ``growth_time``
seconds, its mass being the final one from the start (mass is conserved at every instant).

* A **chip** is placed touching the shrunken mother on the side away from what she struck (the
  wall's inward normal, or the direction from the partner particle), or, when that side is
  blocked, in the freest of 26 lattice directions around her.
* **Fragments** fill the mother's old sphere on a simple cubic lattice (the points nearest its
  centre), all with one start radius that fits both the lattice and the sphere.

Pure functions over arrays; the bend loop (:mod:`attrition.bend`) applies them between chunks.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

__all__ = [
    "DIRECTIONS",
    "chip_position",
    "fragment_layout",
    "free_room",
    "grown_radius",
    "time_step_for_mass",
]

_LATTICE = np.array([d for d in itertools.product((-1.0, 0.0, 1.0), repeat=3) if any(d)])
#: the 26 unit directions of a 3 x 3 x 3 lattice around a point
DIRECTIONS: NDArray[np.float64] = _LATTICE / np.linalg.norm(_LATTICE, axis=1)[:, None]


def free_room(
    points: NDArray[np.float64],
    positions: NDArray[np.float64],
    radii: NDArray[np.float64],
    *,
    pipe_radius: float,
    top: float,
    tree: cKDTree | None = None,
    exclude: int = -1,
) -> NDArray[np.float64]:
    """Distance (m) from each point to the nearest particle surface (of ``positions``/``radii``,
    leaving out particle ``exclude``) or wall (the pipe's cylinder of ``pipe_radius``, the top
    wall at z = ``top``); negative when the point lies inside a particle or beyond a wall.
    ``tree``: a ``cKDTree`` of ``positions``, when several calls share it."""
    points = np.atleast_2d(points)
    room = np.minimum(pipe_radius - np.hypot(points[:, 0], points[:, 1]), top - points[:, 2])
    if positions.shape[0] == 0:
        return room
    tree = cKDTree(positions) if tree is None else tree
    k = min(12, positions.shape[0])
    dist, idx = tree.query(points, k=k)
    gap = dist.reshape(points.shape[0], k) - radii[idx.reshape(points.shape[0], k)]
    gap[idx.reshape(points.shape[0], k) == exclude] = np.inf
    return np.minimum(room, gap.min(axis=1))


def chip_position(
    mother: NDArray[np.float64],
    mother_radius: float,
    chip_radius: float,
    away: NDArray[np.float64],
    room_at,
) -> tuple[NDArray[np.float64], float]:
    """Centre (m) and start radius (m) of a chip of ``chip_radius`` beside a mother of (new)
    ``mother_radius`` at ``mother``: touching her in direction ``away`` if there is room for half
    the chip there, else in the freest of :data:`DIRECTIONS`. ``room_at(points)`` gives the free
    room at points, ignoring the mother. The start radius is the chip's radius or the room, if
    less (at least a tenth of the chip's radius)."""
    away = np.asarray(away, dtype=float)
    norm = np.linalg.norm(away)
    candidates = [away / norm] if norm > 0 else []
    candidates.extend(DIRECTIONS)
    centres = mother + (mother_radius + chip_radius) * np.array(candidates)
    room = room_at(centres)
    best = 0 if (norm > 0 and room[0] >= 0.5 * chip_radius) else int(np.argmax(room))
    start = float(np.clip(0.95 * room[best], 0.1 * chip_radius, chip_radius))
    return centres[best], start


def fragment_layout(
    centre: NDArray[np.float64], mother_radius: float, count: int
) -> tuple[NDArray[np.float64], float]:
    """Centres (m) of ``count`` pieces inside a sphere of ``mother_radius`` at ``centre``, on the
    points of a simple cubic lattice nearest it, and the start radius (m) with which they touch
    neither each other nor the sphere's surface."""
    if count < 1:
        raise ValueError(f"count must be >= 1, got {count!r}")
    if count == 1:
        return np.asarray(centre, dtype=float)[None, :], float(mother_radius)
    per_edge = math.ceil(count ** (1.0 / 3.0))
    while True:
        spacing = 2.0 * mother_radius / per_edge
        axis = (np.arange(per_edge) - 0.5 * (per_edge - 1)) * spacing
        lattice = np.array(list(itertools.product(axis, repeat=3)))
        order = np.argsort(np.linalg.norm(lattice, axis=1), kind="stable")[:count]
        chosen = lattice[order]
        reach = float(np.linalg.norm(chosen, axis=1).max())
        start = min(0.5 * spacing, mother_radius - reach)
        if start > 0.05 * mother_radius / per_edge:
            return np.asarray(centre, dtype=float) + chosen, 0.999 * start
        per_edge += 1


def grown_radius(
    start: NDArray[np.float64],
    final: NDArray[np.float64],
    age: NDArray[np.float64],
    growth_time: float,
) -> NDArray[np.float64]:
    """Radius (m) of growing pieces ``age`` seconds after they appeared: linear from ``start``
    to ``final`` over ``growth_time`` seconds, then ``final``."""
    fraction = np.clip(np.asarray(age, dtype=float) / growth_time, 0.0, 1.0)
    return start + (final - start) * fraction


def time_step_for_mass(
    time_step: float, reference_mass: float, smallest_mass: float, gas_time_step: float | None
) -> float:
    """DEM time step (s) keeping the ratio of contact time to time step that ``time_step`` has for
    ``reference_mass`` (kg), now for the ``smallest_mass``: t_c of a linear spring-dashpot scales
    as sqrt(m) at a fixed restitution coefficient. Never above ``time_step``; with gas, rounded
    down so that ``gas_time_step`` is a whole number of DEM steps."""
    wanted = time_step * math.sqrt(min(1.0, smallest_mass / reference_mass))
    if gas_time_step is None:
        return wanted
    return gas_time_step / math.ceil(gas_time_step / wanted * (1.0 - 1e-12))
