"""Running the DEM (Eqs. 4-9): thin keyword-only wrappers around the compiled kernels, with
safety checks.

* :func:`advance` moves a state ``n_steps`` steps in one compiled call (the neighbour list is
  rebuilt inside it). An ``external_force`` array ``(N, 3)`` in newtons (the gas drag of Eq. 10,
  ``f_f`` of Eq. 4) is added to every particle on every step; a caller that updates it between
  calls (say, every few steps) couples the particles to a gas phase.
* :func:`diagnostics`: whole-system quantities at an instant.
* :func:`remove_particles`, :func:`add_particles`, :func:`set_radius`: particle changes between
  chunks (attrition, pieces entering the flow).
* :func:`attrition.dem.recording.run` advances in chunks, records diagnostics and snapshots,
  checks for NaN and runaway energy after every chunk and reports progress;
  :class:`~attrition.dem.impacts.ImpactLog` (re-exported here) records impacts.

Before any step the time step is checked against the contact time (refused above
``t_c min(1/10, 0.07/|ln e|)``, :func:`attrition.dem.scene.time_step_limit`) and against the
fastest particle (refused where it would move more than one smallest radius per step,
:func:`attrition.dem.scene.check_step_travel`);
during a run, an overlap beyond ``scene.overlap_limit`` times the radius, a NaN or a runaway of
the kinetic energy stops it with :class:`SimulationError`, the state saved when asked.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np

from attrition.dem import kernels
from attrition.dem.contact import restitution_damping_factor
from attrition.dem.impacts import PARTICLE, ImpactLog
from attrition.dem.scene import Scene, check_step_travel, check_time_step, rebuild_neighbours
from attrition.dem.spheres import sphere_inertia, sphere_mass
from attrition.dem.state import NeighbourList, ParticleState, save_checkpoint
from attrition.io.checks import positive, positive_array

__all__ = [
    "PARTICLE",
    "ImpactLog",
    "SimulationError",
    "add_particles",
    "advance",
    "diagnostics",
    "kernel_arrays",
    "kinetic_energy",
    "remove_particles",
    "set_radius",
]


class SimulationError(RuntimeError):
    """A run was stopped because its state became unphysical.

    Attributes: ``state`` (the state when stopped) and ``checkpoint`` (where it was saved, or None).
    """

    def __init__(self, message: str, state: ParticleState, checkpoint: Path | None):
        if checkpoint is not None:
            message += f"; state saved to {checkpoint}"
        super().__init__(message)
        self.state = state
        self.checkpoint = checkpoint


_EMPTY_HIST = np.zeros((0, 3))
_EMPTY_TOUCH = np.zeros(0, np.uint8)
_PARALLEL = np.zeros(1)


def _work(state: ParticleState, name: str, shape, dtype=np.float64) -> np.ndarray:
    arr = state._work.get(name)
    if arr is None or arr.shape != shape:
        arr = np.zeros(shape, dtype)
        state._work[name] = arr
    return arr


def _fail(state: ParticleState, message: str, checkpoint) -> SimulationError:
    path = save_checkpoint(state, checkpoint) if checkpoint is not None else None
    return SimulationError(message, state, path)


def kernel_arrays(
    state: ParticleState, scene: Scene
) -> tuple[kernels.Particles, kernels.Rotation | None, kernels.Domain]:
    """The kernels' argument groups for ``state`` in ``scene``: the per-particle arrays (the
    state's own, so that the kernels move it in place, plus work arrays), the rotation group
    (None without friction) and the domain (gravity, periodic bounds, cell grid)."""
    n = state.n_particles
    wall_eta = (
        2.0
        * restitution_damping_factor(scene.restitution_pw)
        * np.sqrt(state.mass * scene.stiffness_normal)
    )
    particles = kernels.Particles(
        state.position, state.velocity, state.acceleration, state.acceleration_prev,
        _work(state, "force", (n, 3)), state.radius, state.mass, 1.0 / state.mass, wall_eta,
    )  # fmt: skip
    rotation = None
    if scene.has_friction:
        rotation = kernels.Rotation(
            state.angular_velocity, state.angular_acceleration, state.angular_acceleration_prev,
            _work(state, "torque", (n, 3)), 1.0 / state.inertia, state.wall_history,
        )  # fmt: skip
    lo, hi = scene.wrap_bounds()
    glo, ghi = scene.grid_bounds()
    domain = kernels.Domain(
        np.asarray(scene.gravity, dtype=np.float64), lo, hi, scene.period(), glo, ghi
    )
    return particles, rotation, domain


def advance(
    state: ParticleState,
    scene: Scene,
    *,
    n_steps: int,
    external_force: np.ndarray | None = None,
    impacts: ImpactLog | None = None,
    failure_checkpoint: str | os.PathLike[str] | None = None,
    timers: np.ndarray | None = None,
    parallel: bool = False,
    largest_overlap: np.ndarray | None = None,
    unguarded: bool = False,
) -> int:
    """Advance ``state`` in place by ``n_steps`` time steps; return the neighbour-list rebuilds.

    ``timers`` (uint64 array of ``kernels.N_TIMERS``; benchmarks only) compiles in cycle
    counters around the parts of a step. ``parallel`` runs the per-particle pass on
    ``numba.get_num_threads()`` threads (same result bit for bit; not with ``impacts``).
    ``largest_overlap`` (a float64 array of shape (1,)) receives the largest overlap at a step
    point during the call, in radii (of the smaller particle of a pair), if larger than its
    value on entry.

    ``unguarded = True`` (the stability atlas only, :mod:`attrition.stability`; never reachable
    from a configuration) switches every guard off: the time step is not checked against its limit
    (:func:`attrition.dem.scene.time_step_limit`), no overlap stops the run, and a state that is no
    longer finite ends the call (before ``n_steps``, at the end of a compiled chunk) instead of
    raising.

    Raises ValueError for bad arguments or a time step above that limit, and
    :class:`SimulationError` when an overlap exceeds the scene's limit or the state is not finite.
    """
    if not (isinstance(n_steps, int | np.integer) and n_steps >= 0):
        raise ValueError(f"n_steps must be an integer >= 0, got {n_steps!r}")
    n = state.n_particles
    if n == 0 or n_steps == 0:
        return 0
    if not np.all(state.mass > 0) or not np.all(state.radius > 0):
        raise ValueError("every particle needs a positive radius and mass")
    if not unguarded:
        check_time_step(
            scene, float(state.mass.min()), pairs=n > 1, radius_min=float(state.radius.min())
        )
        speed2 = np.einsum("ij,ij->i", state.velocity, state.velocity)
        check_step_travel(scene, math.sqrt(float(speed2.max())), float(state.radius.min()))
    if largest_overlap is not None and (
        largest_overlap.shape != (1,) or largest_overlap.dtype != np.float64
    ):
        raise ValueError("largest_overlap must be a float64 array of shape (1,)")
    if external_force is not None:
        external_force = np.asarray(external_force)
        if external_force.shape != (n, 3) or external_force.dtype != np.float64:
            raise ValueError(
                f"external_force must be a float64 array of shape ({n}, 3), got "
                f"{external_force.dtype} {external_force.shape}"
            )
        external_force = np.ascontiguousarray(external_force)
    if scene.has_friction and (state.wall_history is None or state.neighbours.pair_history is None):
        raise ValueError("the scene has friction but the state carries no tangential histories")
    if parallel and impacts is not None:
        raise ValueError("parallel = True cannot record impacts (the event buffer is serial)")
    if impacts is not None and state.wall_touch is None:
        state.wall_touch = np.zeros((n, 3), np.uint8)
    if impacts is not None and impacts.pairs and not scene.has_friction:
        raise ValueError(
            "logging particle-particle impacts (ImpactLog(pairs=True)) needs a scene with "
            "friction: its pair contact flags say when a contact is new"
        )
    rotation = scene.has_friction
    particles, turning, domain = kernel_arrays(state, scene)
    params = scene.params()
    if unguarded:
        params[kernels.P_OVERLAP_LIMIT] = np.inf
    pipe = scene.pipe_array()
    end_walls = scene.end_wall_array()
    contact = scene.contact_array()
    hertz = scene.hertz_array()
    nl = state.neighbours
    info = np.zeros(kernels.N_INFO, np.int64)
    ratio = np.zeros(1)
    buffers = impacts.buffers(n, nl.index.size) if impacts is not None else (None, None)
    wall_touch = state.wall_touch if (rotation or impacts is not None) else None
    done = 0
    while done < n_steps:
        offsets, index, pair_hist, pair_touch = kernels.run_chunk(
            n_steps - done, scene.time_step, state.time, particles, turning, domain,
            external_force, pipe, end_walls, wall_touch, nl.offsets, nl.index,
            nl.pair_history if rotation else _EMPTY_HIST,
            nl.pair_touch if rotation else _EMPTY_TOUCH,
            *buffers, params, nl.bookkeeping, info, ratio, timers,
            _PARALLEL if parallel else None, contact, hertz,
        )  # fmt: skip
        nl.offsets, nl.index = offsets, index
        if rotation:
            nl.pair_history, nl.pair_touch = pair_hist, pair_touch
        if largest_overlap is not None:
            largest_overlap[0] = max(largest_overlap[0], ratio[0])
        steps = int(info[kernels.I_STEPS])
        done += steps
        state.step += steps
        state.time += steps * scene.time_step
        if impacts is not None:
            impacts.drain(buffers)
            if impacts.pairs and buffers[1].time.size < 2 * (index.size + n):
                buffers = impacts.buffers(n, index.size)
        status = int(info[kernels.I_STATUS])
        if status == kernels.STATUS_OVERLAP:
            i = int(info[kernels.I_PARTICLE])
            raise _fail(
                state,
                f"overlap of {ratio[0]:.3g} radii near particle {i} at t = {state.time:.6g} s "
                f"exceeds overlap_limit = {scene.overlap_limit!r} (time step too large or "
                "stiffness too low for these speeds)",
                failure_checkpoint,
            )
        if not (np.isfinite(state.position).all() and np.isfinite(state.velocity).all()):
            if unguarded:
                break
            raise _fail(
                state, f"non-finite positions or velocities at t = {state.time:.6g} s",
                failure_checkpoint,
            )  # fmt: skip
    nl.rebuilds += int(info[kernels.I_REBUILDS])
    return int(info[kernels.I_REBUILDS])


def kinetic_energy(state: ParticleState) -> tuple[float, float]:
    """Translational and rotational kinetic energy (J)."""
    trans = 0.5 * float(np.dot(state.mass, np.einsum("ij,ij->i", state.velocity, state.velocity)))
    w = state.angular_velocity
    rot = 0.5 * float(np.dot(state.inertia, np.einsum("ij,ij->i", w, w)))
    return trans, rot


def diagnostics(state: ParticleState, scene: Scene) -> dict[str, float]:
    """Whole-system quantities at this instant (SI units).

    ``granular_temperature`` is ``<|v - <v>|^2> / 3`` (m^2/s^2), ``<v>`` the mass-weighted mean.
    """
    trans, rot = kinetic_energy(state)
    total_mass = float(state.mass.sum())
    mean_v = state.mass @ state.velocity / total_mass
    fluct = state.velocity - mean_v
    temperature = float(np.dot(state.mass, np.einsum("ij,ij->i", fluct, fluct))) / (
        3.0 * total_mass
    )
    nl = state.neighbours
    friction = scene.has_friction
    n_pair, n_wall, elastic = kernels.contact_diagnostics(
        state.position, state.radius, scene.period(), nl.offsets, nl.index,
        nl.pair_history if friction else None, scene.pipe_array(), scene.end_wall_array(),
        state.wall_history if friction else None, scene.stiffness_normal,
        scene.stiffness_tangential,
    )  # fmt: skip
    g = np.asarray(scene.gravity)
    potential = -float(np.dot(state.mass, state.position @ g))
    return {
        "kinetic_energy": trans,
        "rotational_energy": rot,
        "elastic_energy": float(elastic),
        "gravitational_energy": potential,
        "granular_temperature": temperature,
        "solids_velocity_x": float(mean_v[0]),
        "solids_velocity_y": float(mean_v[1]),
        "solids_velocity_z": float(mean_v[2]),
        "pair_contacts": int(n_pair),
        "wall_contacts": int(n_wall),
        "momentum_x": float(state.mass @ state.velocity[:, 0]),
        "momentum_y": float(state.mass @ state.velocity[:, 1]),
        "momentum_z": float(state.mass @ state.velocity[:, 2]),
    }


def remove_particles(state: ParticleState, keep: np.ndarray) -> ParticleState:
    """A new state without the particles where ``keep`` is False (between chunks of a run).

    Contact histories of the remaining pairs are kept: the Verlet list stays valid, minus the
    removed particles' entries, so the run continues as if those particles had vanished.
    """
    keep = np.asarray(keep, dtype=bool)
    n = state.n_particles
    if keep.shape != (n,):
        raise ValueError(f"keep must be a boolean array of shape ({n},), got {keep.shape}")
    new_id = np.cumsum(keep) - 1
    nl = state.neighbours
    rows = np.repeat(np.arange(n), np.diff(nl.offsets))
    entry = keep[rows] & keep[nl.index]
    n_new = int(keep.sum())
    counts = np.bincount(new_id[rows[entry]], minlength=n_new)
    new_nl = NeighbourList(
        offsets=np.concatenate([[0], np.cumsum(counts)]).astype(np.int64),
        index=new_id[nl.index[entry]].astype(np.int64),
        pair_history=None if nl.pair_history is None else nl.pair_history[entry].copy(),
        pair_touch=None if nl.pair_touch is None else nl.pair_touch[entry].copy(),
        bookkeeping=nl.bookkeeping.copy(),
        rebuilds=nl.rebuilds,
    )
    sliced = {
        name: getattr(state, name)[keep].copy()
        for name in (
            "position", "velocity", "angular_velocity", "acceleration", "acceleration_prev",
            "angular_acceleration", "angular_acceleration_prev", "radius", "mass", "inertia",
        )
    }  # fmt: skip
    return ParticleState(
        **sliced,
        neighbours=new_nl,
        wall_history=None if state.wall_history is None else state.wall_history[keep].copy(),
        wall_touch=None if state.wall_touch is None else state.wall_touch[keep].copy(),
        ids=state.ids[keep].copy(),
        time=state.time,
        step=state.step,
    )


def add_particles(
    state: ParticleState,
    scene: Scene,
    *,
    position: np.ndarray,
    velocity: np.ndarray,
    radius: np.ndarray,
    mass: np.ndarray,
) -> ParticleState:
    """A new state with particles appended (between chunks of a run): pieces of a broken
    particle entering the flow. They start without rotation or contact history, with gravity as
    their acceleration and ids following the largest one present (the id of a particle removed
    earlier may come back); ``mass`` (kg) is given apart
    from ``radius`` (m), so a piece may start smaller than its final size (radius expansion).
    The neighbour list is rebuilt, carrying the histories of the existing pairs over."""
    position = np.ascontiguousarray(position, dtype=np.float64).reshape(-1, 3)
    k = position.shape[0]
    velocity = np.ascontiguousarray(velocity, dtype=np.float64).reshape(k, 3)
    radius = np.ascontiguousarray(radius, dtype=np.float64).reshape(k)
    mass = np.ascontiguousarray(mass, dtype=np.float64).reshape(k)
    if not (np.all(radius > 0) and np.all(mass > 0)):
        raise ValueError("added particles need a positive radius and mass")
    if not (np.isfinite(position).all() and np.isfinite(velocity).all()):
        raise ValueError("added particles need finite positions and velocities")
    if k == 0:
        return state
    zeros = np.zeros((k, 3))
    gravity = np.tile(np.asarray(scene.gravity, dtype=np.float64), (k, 1))
    new = {
        "position": position, "velocity": velocity, "angular_velocity": zeros,
        "acceleration": gravity, "acceleration_prev": gravity,
        "angular_acceleration": zeros, "angular_acceleration_prev": zeros,
        "radius": radius, "mass": mass, "inertia": sphere_inertia(mass, radius),
    }  # fmt: skip
    joined = {name: np.concatenate([getattr(state, name), values]) for name, values in new.items()}
    nl = state.neighbours
    grown = NeighbourList(
        offsets=np.concatenate([nl.offsets, np.full(k, nl.offsets[-1])]).astype(np.int64),
        index=nl.index.copy(),
        pair_history=None if nl.pair_history is None else nl.pair_history.copy(),
        pair_touch=None if nl.pair_touch is None else nl.pair_touch.copy(),
        bookkeeping=nl.bookkeeping.copy(),
        rebuilds=nl.rebuilds,
    )
    first_id = int(state.ids.max(initial=-1)) + 1
    result = ParticleState(
        **joined,
        neighbours=grown,
        wall_history=None
        if state.wall_history is None
        else np.concatenate([state.wall_history, np.zeros((k, 3, 3))]),
        wall_touch=None
        if state.wall_touch is None
        else np.concatenate([state.wall_touch, np.zeros((k, 3), np.uint8)]),
        ids=np.concatenate([state.ids, np.arange(first_id, first_id + k, dtype=np.int64)]),
        time=state.time,
        step=state.step,
    )
    rebuild_neighbours(scene, result)
    return result


def set_radius(
    state: ParticleState,
    scene: Scene,
    index: np.ndarray,
    radius: np.ndarray,
    density: float | None = None,
    *,
    mass: np.ndarray | None = None,
) -> None:
    """Give particles ``index`` new radii (m): attrition shrinking a particle, or a piece growing
    to its size, between chunks. Their mass is that of solid spheres of ``density`` (kg/m^3), or
    ``mass`` (kg) where given (a growing piece keeps its final mass); the inertia is 2/5 m r^2.
    A particle that grows triggers a neighbour-list rebuild; shrinking keeps the list (and contact
    histories) valid."""
    index = np.atleast_1d(np.asarray(index))
    radius = np.broadcast_to(positive_array("radius", radius), index.shape)
    if (density is None) == (mass is None):
        raise ValueError("give exactly one of density and mass")
    if mass is None:
        mass = sphere_mass(radius, positive("density", density))
    mass = np.broadcast_to(positive_array("mass", mass), index.shape)
    grew = bool(np.any(radius > state.radius[index]))
    state.radius[index] = radius
    state.mass[index] = mass
    state.inertia[index] = sphere_inertia(state.mass[index], radius)
    state._work.clear()
    if grew:
        rebuild_neighbours(scene, state)
