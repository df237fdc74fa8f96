"""Recording a DEM run (Eqs. 4-9 stepped by :func:`attrition.dem.engine.advance`): whole-system
diagnostics and particle snapshots at fixed steps, safety checks after every chunk (NaN,
runaway energy) and a progress line (:mod:`attrition.io.progress`)."""

from __future__ import annotations

import math
import os
import time as _time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from attrition.dem.engine import _fail, advance, diagnostics
from attrition.dem.impacts import ImpactLog
from attrition.dem.scene import Scene
from attrition.dem.state import ParticleState
from attrition.io.progress import Progress, reporter

__all__ = ["RunRecord", "run"]


@dataclass
class RunRecord:
    """What :func:`run` recorded: diagnostics per record step, snapshots, impacts, timing."""

    times: list[float] = field(default_factory=list)
    diagnostics: list[dict[str, float]] = field(default_factory=list)
    snapshot_times: list[float] = field(default_factory=list)
    snapshots: list[dict[str, np.ndarray]] = field(default_factory=list)
    wall_seconds: float = 0.0
    particle_steps: int = 0


def _snapshot(state: ParticleState) -> dict[str, np.ndarray]:
    """Per-particle arrays in order of particle id (indices change when arrays are sorted)."""
    order = np.argsort(state.ids, kind="stable")
    return {
        "id": state.ids[order],
        "position": state.position[order],
        "velocity": state.velocity[order],
        "angular_velocity": state.angular_velocity[order],
        "radius": state.radius[order],
    }


def run(
    state: ParticleState,
    scene: Scene,
    *,
    n_steps: int,
    record_every: int,
    snapshot_every: int | None = None,
    external_force: np.ndarray | None = None,
    impacts: ImpactLog | None = None,
    progress: bool | Callable[[str], None] = False,
    progress_seconds: float = 10.0,
    failure_checkpoint: str | os.PathLike[str] | None = None,
) -> RunRecord:
    """Advance ``n_steps`` steps, recording diagnostics every ``record_every`` steps.

    Snapshots (positions, velocities, radii) are kept every ``snapshot_every`` steps (a multiple
    of ``record_every``). Progress (simulated time, particle-steps per second, time left) goes to
    ``progress`` (a callable taking a line, or True for standard error) every
    ``progress_seconds``.
    """
    if not (isinstance(record_every, int | np.integer) and record_every > 0):
        raise ValueError(f"record_every must be a positive integer, got {record_every!r}")
    if snapshot_every is not None and (snapshot_every <= 0 or snapshot_every % record_every):
        raise ValueError(
            f"snapshot_every = {snapshot_every!r} must be a positive multiple of "
            f"record_every = {record_every!r}"
        )
    record = RunRecord()
    first = diagnostics(state, scene)
    reference = first["kinetic_energy"] + first["rotational_energy"]
    extent = scene.length if scene.geometry == "pipe" else 0.0
    reference += float(state.mass.sum()) * float(np.linalg.norm(scene.gravity)) * extent
    reference = max(reference, 1e-300)
    record.times.append(state.time)
    record.diagnostics.append(first)
    if snapshot_every is not None:
        record.snapshot_times.append(state.time)
        record.snapshots.append(_snapshot(state))
    start = _time.perf_counter()
    t_end = state.time + n_steps * scene.time_step
    line = Progress(
        "dem", start=state.time, end=t_end, say=reporter(progress), every=progress_seconds
    )
    done = 0
    while done < n_steps:
        chunk = min(record_every, n_steps - done)
        advance(
            state, scene, n_steps=chunk, external_force=external_force, impacts=impacts,
            failure_checkpoint=failure_checkpoint,
        )  # fmt: skip
        done += chunk
        d = diagnostics(state, scene)
        record.times.append(state.time)
        record.diagnostics.append(d)
        energy = d["kinetic_energy"] + d["rotational_energy"]
        if not math.isfinite(energy) or energy > scene.max_energy_ratio * reference:
            raise _fail(
                state,
                f"runaway energy at t = {state.time:.6g} s: kinetic energy {energy:.4g} J "
                f"exceeds max_energy_ratio = {scene.max_energy_ratio!r} times the reference "
                f"{reference:.4g} J",
                failure_checkpoint,
            )
        if snapshot_every is not None and done % snapshot_every == 0:
            record.snapshot_times.append(state.time)
            record.snapshots.append(_snapshot(state))
        rate = done * state.n_particles / max(_time.perf_counter() - start, 1e-12)
        line.update(state.time, rate=f"{rate:.3g} particle-steps/s")
    record.wall_seconds = _time.perf_counter() - start
    record.particle_steps = n_steps * state.n_particles
    return record
