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

The functions above the line are pure, over arrays; below it are the helpers the bend loop
(:mod:`attrition.bend`) calls between chunks: :func:`place_pieces` (the tally's new pieces to
insert), :class:`GrowingPieces` (radii of pieces still growing) and :func:`overrun_hint`.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from attrition.bend import breakage
from attrition.bend.fragments import FinesTally
from attrition.dem import engine

if TYPE_CHECKING:
    from scipy.spatial import cKDTree

__all__ = [
    "DIRECTIONS",
    "GrowingPieces",
    "NewPieces",
    "chip_position",
    "fragment_layout",
    "free_room",
    "grown_radius",
    "overrun_hint",
    "place_pieces",
    "time_step_for_mass",
]

_LATTICE = np.array([d for d in itertools.product((-1.0, 0.0, 1.0), repeat=3) if any(d)])
#: the 26 unit directions of a 3 x 3 x 3 lattice around a point
DIRECTIONS: NDArray[np.float64] = _LATTICE / np.linalg.norm(_LATTICE, axis=1)[:, None]


def _kd_tree(positions: NDArray[np.float64]) -> cKDTree:
    """A ``cKDTree`` of ``positions`` (m). scipy.spatial is imported here, by the runs whose
    pieces enter the flow: it costs every other bend run ~0.3 s of start-up."""
    from scipy.spatial import cKDTree

    return cKDTree(positions)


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
    tree = _kd_tree(positions) if tree is None else tree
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
    # exactly ``final`` once grown (start + (final - start) can miss it by a rounding error,
    # and a piece a hair short of its size would be grown, and the list rebuilt, for ever)
    return np.where(fraction >= 1.0, final, start + (final - start) * fraction)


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


# ----------------------------------------------------------------------------------------------
# between chunks of a bend


@dataclass
class NewPieces:
    """Pieces to insert: start position (m), velocity (m/s), start and final radius (m), mass."""

    position: np.ndarray
    velocity: np.ndarray
    start_radius: np.ndarray
    final_radius: np.ndarray
    mass: np.ndarray

    @property
    def count(self) -> int:
        return int(self.mass.size)


def away_direction(particles, index: int, other: int, target: int) -> np.ndarray:
    """Unit vector from what particle ``index`` struck towards it (the side a chip leaves by)."""
    x = particles.position[index]
    if target == engine.PARTICLE:
        return x - particles.position[other]
    if target == 0:  # the pipe's cylinder: inwards
        return np.array([-x[0], -x[1], 0.0])
    return np.array([0.0, 0.0, -1.0 if target == 2 else 1.0])


def place_pieces(
    tally, first_row, particles, struck, other, target, row, min_diameter, dem_scene, density
) -> NewPieces:
    """Start positions and radii (module docstring) of the tally's pieces from row ``first_row``
    on that are at least ``min_diameter`` (m) across. ``struck``, ``other`` and ``target`` are
    the impacts just applied (particle index, what it struck, target code), ``row`` each
    particle's row in the tally; ``density`` in kg/m^3."""
    tree = _kd_tree(particles.position)
    index_of_row = {int(row[i]): int(i) for i in np.unique(struck)}
    impact_of = {int(row[s]): k for k, s in enumerate(struck)}
    placed_x: list[np.ndarray] = []
    placed_r: list[float] = []
    out: dict[str, list] = {k: [] for k in ("position", "velocity", "start", "final", "mass")}
    pipe_radius = 0.5 * dem_scene.pipe_diameter
    top = dem_scene.length

    def room_at(points: np.ndarray, mother: int) -> np.ndarray:
        room = free_room(
            points, particles.position, particles.radius, pipe_radius=pipe_radius, top=top,
            tree=tree, exclude=mother,
        )  # fmt: skip
        for x, r in zip(placed_x, placed_r, strict=True):
            room = np.minimum(room, np.linalg.norm(points - x, axis=1) - r)
        return room

    for parent, rows_here in rows_by_impact(tally, first_row):
        sizes = [
            (tally.piece_diameter[j], tally.count[j])
            for j in rows_here
            if tally.piece_diameter[j] >= min_diameter
        ]
        if not sizes:
            continue
        mother = index_of_row[parent]
        x = particles.position[mother].copy()
        if tally.mode[rows_here[0]] == breakage.CHIP:
            chip = 0.5 * sizes[0][0]
            j = impact_of[parent]
            away = away_direction(particles, mother, int(other[j]), int(target[j]))
            centre, start = chip_position(
                x, float(particles.radius[mother]), chip, away,
                lambda p, m=mother: room_at(p, m),
            )  # fmt: skip
            centres, starts, finals = centre[None, :], np.array([start]), np.array([chip])
        else:
            finals = np.concatenate([np.full(n, 0.5 * d) for d, n in sizes])
            centres, start = fragment_layout(x, float(particles.radius[mother]), finals.size)
            room = room_at(centres, mother)
            starts = np.minimum(np.clip(np.minimum(start, 0.95 * room), 0.1 * finals, None), finals)
        for c, s0, f in zip(centres, starts, finals, strict=True):
            out["position"].append(c)
            out["velocity"].append(particles.velocity[mother])
            out["start"].append(s0)
            out["final"].append(f)
            out["mass"].append(float(breakage.sphere_mass(2.0 * f, density)))
            placed_x.append(c)
            placed_r.append(s0)
    return NewPieces(
        np.array(out["position"]).reshape(-1, 3),
        np.array(out["velocity"]).reshape(-1, 3),
        np.array(out["start"]),
        np.array(out["final"]),
        np.array(out["mass"]),
    )


def rows_by_impact(tally: FinesTally, first_row: int):
    """(parent, rows) of each impact among the tally's rows from ``first_row`` on (the rows of
    one impact are consecutive and share parent and time)."""
    k = first_row
    while k < len(tally.time):
        end = k + 1
        while end < len(tally.time) and (
            tally.parent[end] == tally.parent[k] and tally.time[end] == tally.time[k]
        ):
            end += 1
        yield tally.parent[k], list(range(k, end))
        k = end


class GrowingPieces:
    """Inserted pieces still growing to their size, by particle identity."""

    def __init__(self, growth_time: float):
        self.growth_time = growth_time
        self.ids = np.zeros(0, np.int64)
        self.start = np.zeros(0)
        self.final = np.zeros(0)
        self.born = np.zeros(0)

    @property
    def active(self) -> bool:
        return self.ids.size > 0

    def add(self, ids, start, final, time: float) -> None:
        grow = start < final
        self.ids = np.concatenate([self.ids, np.asarray(ids)[grow]])
        self.start = np.concatenate([self.start, start[grow]])
        self.final = np.concatenate([self.final, final[grow]])
        self.born = np.concatenate([self.born, np.full(int(grow.sum()), time)])

    def keep(self, ids_left: np.ndarray) -> None:
        stay = np.isin(self.ids, ids_left)
        self.ids, self.start, self.final, self.born = (
            a[stay] for a in (self.ids, self.start, self.final, self.born)
        )

    def grow(self, particles, dem_scene, time: float) -> None:
        """Set the radii (mass kept) of the growing pieces at ``time``; drop the grown ones."""
        order = np.argsort(particles.ids, kind="stable")
        index = order[np.searchsorted(particles.ids[order], self.ids)]
        radius = grown_radius(self.start, self.final, time - self.born, self.growth_time)
        engine.set_radius(particles, dem_scene, index, radius, mass=particles.mass[index])
        self.keep(self.ids[radius < self.final])


def overrun_hint(dem_scene, mother_mass: float, piece_mass: float, density: float) -> str:
    """Why a run with inserted pieces may stop on an overlap: soft linear springs let a mother
    arriving at 10 m/s overlap v sqrt(m/k_n), which can exceed a piece's radius."""
    overlap = 10.0 * math.sqrt(mother_mass / dem_scene.stiffness_normal)
    piece_radius = (3.0 * piece_mass / (4.0 * math.pi * density)) ** (1.0 / 3.0)
    return (
        f"pieces are in the flow (smallest radius {piece_radius:.3g} m): a linear spring of "
        f"k_n = {dem_scene.stiffness_normal:g} N/m lets a particle of {mother_mass:.3g} kg at "
        f"10 m/s overlap v sqrt(m/k_n) = {overlap:.3g} m, so a piece between it and a wall or "
        "another particle is overrun; stiffen the springs (dem.scene.stiffness_normal) or keep "
        "the pieces as fines (bend.fragments = fines)"
    )
