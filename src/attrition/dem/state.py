"""The DEM state: flat arrays, a dataclass that says what each holds, and checkpoints.

A checkpoint holds everything a run depends on (the arrays below, the neighbour list with its
tangential spring histories, the list's bookkeeping and the wall histories), so that a run
restored from it continues bit for bit as if it had not stopped.
"""

from __future__ import annotations

import dataclasses
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

__all__ = [
    "NeighbourList",
    "ParticleState",
    "load_checkpoint",
    "save_checkpoint",
    "state_arrays",
    "state_from_arrays",
]

CHECKPOINT_VERSION = 1


@dataclass
class NeighbourList:
    """Verlet half list (see :mod:`attrition.dem.neighbours`).

    Attributes:
        offsets: int64 (N+1,); pairs of particle ``i`` are ``index[offsets[i]:offsets[i+1]]``.
        index: int64 (M,), the partner ``j > i`` of each listed pair.
        pair_history: float64 (M, 3), m, tangential spring displacement of each listed pair
            (None in a scene without tangential forces).
        pair_touch: uint8 (M,), 1 while the pair is in contact (None without tangential forces).
        bookkeeping: float64 (6,): displacement bound since the last build (m), reference velocity
            (3, m/s), skin (m), largest speed relative to the reference (m/s).
        rebuilds: number of builds so far.
    """

    offsets: np.ndarray
    index: np.ndarray
    pair_history: np.ndarray | None
    pair_touch: np.ndarray | None
    bookkeeping: np.ndarray
    rebuilds: int = 0


@dataclass
class ParticleState:
    """Positions, velocities and everything else the DEM advances, at a whole time step.

    Vectors are ``(N, 3)`` float64 arrays (x, y, z; z along the pipe), scalars ``(N,)`` float64.

    Attributes:
        position: m. Wrapped into the domain along periodic axes.
        velocity: m/s, at the time step ``time``.
        angular_velocity: rad/s (stays zero in a scene without tangential forces).
        acceleration: m/s^2, total at ``time`` (contacts, external force and gravity).
        acceleration_prev: m/s^2, the same one step earlier (for the velocity predictor).
        angular_acceleration, angular_acceleration_prev: rad/s^2, likewise.
        radius: m.  mass: kg.  inertia: kg m^2 (solid spheres, 2/5 m r^2).
        time: s.  step: steps done.
        neighbours: the Verlet list and its contact histories.
        wall_history: float64 (N, 3, 3), m: tangential spring of each particle against the pipe,
            the bottom and the top wall (None without tangential forces).
        wall_touch: uint8 (N, 3), 1 while touching that wall (None if neither tangential forces
            nor impact records need it).
        ids: int64 (N,), each particle's identity (its index at creation); indices change when
            :func:`attrition.dem.ordering.sort_particles` reorders the arrays or particles are
            removed, ids do not.
    """

    position: np.ndarray
    velocity: np.ndarray
    angular_velocity: np.ndarray
    acceleration: np.ndarray
    acceleration_prev: np.ndarray
    angular_acceleration: np.ndarray
    angular_acceleration_prev: np.ndarray
    radius: np.ndarray
    mass: np.ndarray
    inertia: np.ndarray
    neighbours: NeighbourList
    wall_history: np.ndarray | None = None
    wall_touch: np.ndarray | None = None
    ids: np.ndarray | None = None
    time: float = 0.0
    step: int = 0
    _work: dict = field(default_factory=dict, repr=False, compare=False)

    def __post_init__(self) -> None:
        if self.ids is None:
            self.ids = np.arange(self.radius.shape[0], dtype=np.int64)

    @property
    def n_particles(self) -> int:
        return int(self.radius.shape[0])

    def copy(self) -> ParticleState:
        """A deep copy (work arrays not shared)."""
        return state_from_arrays(state_arrays(self))


_ARRAYS = (
    "position",
    "velocity",
    "angular_velocity",
    "acceleration",
    "acceleration_prev",
    "angular_acceleration",
    "angular_acceleration_prev",
    "radius",
    "mass",
    "inertia",
)
_OPTIONAL = ("wall_history", "wall_touch", "ids")
_NL_OPTIONAL = ("pair_history", "pair_touch")


def state_arrays(state: ParticleState) -> dict[str, np.ndarray]:
    """Every array (and scalar) a state holds, by name: what a checkpoint stores."""
    flat = {name: np.array(getattr(state, name)) for name in _ARRAYS}
    for name in _OPTIONAL:
        value = getattr(state, name)
        if value is not None:
            flat[name] = np.array(value)
    nl = state.neighbours
    flat["nl_offsets"] = np.array(nl.offsets)
    flat["nl_index"] = np.array(nl.index)
    flat["nl_bookkeeping"] = np.array(nl.bookkeeping)
    flat["nl_rebuilds"] = np.array(nl.rebuilds, np.int64)
    for name in _NL_OPTIONAL:
        value = getattr(nl, name)
        if value is not None:
            flat["nl_" + name] = np.array(value)
    flat["time"] = np.array(state.time, np.float64)
    flat["step"] = np.array(state.step, np.int64)
    flat["checkpoint_version"] = np.array(CHECKPOINT_VERSION, np.int64)
    return flat


def state_from_arrays(flat) -> ParticleState:
    """The state held by a mapping of :func:`state_arrays`."""
    nl = NeighbourList(
        offsets=np.array(flat["nl_offsets"]),
        index=np.array(flat["nl_index"]),
        pair_history=np.array(flat["nl_pair_history"]) if "nl_pair_history" in flat else None,
        pair_touch=np.array(flat["nl_pair_touch"]) if "nl_pair_touch" in flat else None,
        bookkeeping=np.array(flat["nl_bookkeeping"]),
        rebuilds=int(flat["nl_rebuilds"]),
    )
    kwargs = {name: np.array(flat[name]) for name in _ARRAYS}
    for name in _OPTIONAL:
        kwargs[name] = np.array(flat[name]) if name in flat else None
    return ParticleState(**kwargs, neighbours=nl, time=float(flat["time"]), step=int(flat["step"]))


def save_checkpoint(state: ParticleState, path: str | os.PathLike[str]) -> Path:
    """Write the whole state to ``path`` (NumPy ``.npz``), atomically."""
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    temporary = target.with_name(f".{target.name}.tmp.npz")
    np.savez(temporary, **state_arrays(state))
    os.replace(temporary, target)
    return target


def load_checkpoint(path: str | os.PathLike[str]) -> ParticleState:
    """Read a state written by :func:`save_checkpoint`."""
    source = Path(path)
    if not source.is_file():
        raise FileNotFoundError(f"{source}: no such checkpoint")
    with np.load(source) as data:
        flat = {key: data[key] for key in data.files}
    version = int(flat.get("checkpoint_version", -1))
    if version != CHECKPOINT_VERSION:
        raise ValueError(f"{source}: checkpoint version {version}, expected {CHECKPOINT_VERSION}")
    return state_from_arrays(flat)


def replace(state: ParticleState, **changes) -> ParticleState:
    """``dataclasses.replace`` for a state (work arrays dropped)."""
    return dataclasses.replace(state, _work={}, **changes)
