"""The bend experiment of Lim & Wang (2005): attrition at a wall imposed on developed flow.

After 5 s of periodic conveying (:mod:`attrition.conveying`) "a sharp bend in the system was then
simulated by the imposition of a wall at the upper end of the vertical pipe". Here:

* **The wall.** The particle scene becomes non-periodic with a solid wall at z = L (the axial wrap
  stops there, so the periodic images vanish and the neighbour list is rebuilt). Particles that
  straddled the seam at the moment of imposition (z > L - r) are moved to z - L, their periodic
  image just below the inlet, so no particle starts inside the wall and every contact across the old
  seam keeps its geometry. The inlet (z = 0) stays open: a particle that falls more than one
  diameter below it has left the bend section and is taken out (counted, its mass kept as intact).
  **The gas stays periodic**: the wall stops particles only, not the gas (the paper's "imposition of
  a wall" for particles), so the gas keeps driving the particles into it.
* **Impacts** (Eqs. 19-20, :mod:`attrition.bend.breakage`). The engine logs every contact at its
  first step with its normal approach speed (:class:`attrition.dem.engine.ImpactLog`); which
  contacts count is ``bend.impacts``: ``"walls_and_particles"`` (the default: particle-wall and
  particle-particle impacts, as the paper's Ghadiri model "based on inter-particle or
  particle-wall impact velocities"; each pair impact strikes both particles at their relative
  normal approach speed, :data:`attrition.bend.output.PAIR_IMPACT_SPEED`), ``"walls"`` (every
  particle-wall impact: the imposed top wall and the pipe's cylinder) or ``"top_wall"`` (the
  imposed wall only). Comparison bends count ``bend.comparison_impacts``
  (:data:`COMPARISON_VARIANTS`). Nothing happens below ``chipping_speed``
  (4 m/s), one chip of the Eq. 19 size leaves the particle up to ``fragmentation_speed``
  (13 m/s), above it the particle fragments into pieces of the Eq. 20 size
  (:class:`attrition.bend.fragments.FinesTally`).
* **Fragments.** A chipped particle shrinks in place (:func:`attrition.dem.engine.set_radius`, mass
  conserved with its chip), a fragmented one is removed
  (:func:`attrition.dem.engine.remove_particles`, the held drag sliced with it). The pieces are
  either fines, tallied and removed from the flow (``fragments = "fines"``, the default), or
  (``"particles"``) those at least ``pieces.min_diameter`` across enter the flow as DEM particles of
  their own size and mass (:mod:`attrition.bend.pieces`: they start small where they overlap nothing
  and grow to their size over ``pieces.growth_time``; smaller pieces stay fines). The DEM time step
  then follows the lightest piece (:func:`attrition.bend.pieces.time_step_for_mass`: the ratio of
  contact time to time step of the developed run is kept), and the gas drag is renewed for every
  particle when pieces enter. Pieces collide but do not break again: W' counts mass lost by the
  original particles only.
* **Chunks.** The run advances ``chunk_interval`` s at a time (a whole number of gas steps) and
  applies the impacts of each chunk at its end: an impact changes the particle from the next chunk
  on, and the drag held on a chipped particle is renewed at the next gas step.

The result records W'(t) (:data:`attrition.bend.fragments.ATTRITED_FRACTION_DEFINITION`), the number
of pieces and of chipping and fragmentation events, histograms of the impact speeds per target
(pipe, bottom and top walls, particles), the impact rate above the chipping speed, and the granular
temperature of the particles within ``near_wall_distance`` of the wall, on a time grid starting at
the imposition of the wall (t = 0), and each particle's size and speed at the end. Every
``snapshot_interval`` s (whole records; t = 0 and the end included) it keeps a snapshot of every
particle in the flow (id, position, velocity, diameter, whether it has chipped or is a piece) for
:mod:`attrition.io.vtk` and :mod:`attrition.figures.animation`.

This module holds the scene, the checks and the driver loop (:func:`run_bend_state`); the run's
state and its steps are in :mod:`attrition.bend.state`, the result Dataset in
:mod:`attrition.bend.output`.
"""

from __future__ import annotations

import dataclasses
import math
import time as _time
from typing import Any, Final

import numpy as np
import xarray as xr

from attrition.bend import breakage
from attrition.bend.carry_over import carry_over, developed_springs, same_springs
from attrition.bend.output import bend_dataset
from attrition.bend.state import (
    TARGET_NAMES,
    bend_chunk,
    counted_targets,
    ghadiri,
    near_wall_temperature,
    record_row,
    record_snapshot,
    start_run,
)
from attrition.bend.variants import (
    COMPARISON_VARIANTS,
    IMPACT_CHOICES,
    PAPER_D,
    VARIANTS,
    paper_D,
)
from attrition.conveying import cfd_dem
from attrition.conveying.checkpoint import coupled_state_from_dataset
from attrition.conveying.development import (
    DEVELOPMENT_EQUATIONS,
    coupled_scene,
    particle_scene,
    run_time_step,
)
from attrition.dem import engine
from attrition.dem.scene import PAPER_LAW, ContactLaw, rebuild_neighbours
from attrition.io.checks import positive
from attrition.io.progress import Progress, Reporter, reporter
from attrition.io.settings import BendSettings, DemSceneSettings, GasSettings

__all__ = [
    "BEND_EQUATIONS",
    "COMPARISON_VARIANTS",
    "FRAGMENT_MODES",
    "IMPACT_CHOICES",
    "PAPER_D",
    "TARGET_NAMES",
    "VARIANTS",
    "bend_duration",
    "bend_scene",
    "check_settings",
    "counted_targets",
    "impose_wall",
    "near_wall_temperature",
    "paper_D",
    "run_bend",
    "run_bend_state",
    "time_step_variant",
]


FRAGMENT_MODES: Final = ("fines", "particles")

BEND_EQUATIONS = (
    *DEVELOPMENT_EQUATIONS,
    "Eq. 19 (chip size, Ghadiri's model as simplified by the paper)",
    "Eq. 20 (fragment size)",
)


def check_settings(settings: BendSettings) -> None:
    """Refuse bend settings a run cannot use: an unknown ``impacts`` or ``fragments`` choice,
    a duration, interval, distance, speed, limit or piece size that is not finite and > 0, a
    number of histogram bins below 1, or breakage thresholds out of order (ValueError naming
    the field and its value)."""
    if settings.impacts not in IMPACT_CHOICES:
        raise ValueError(f"impacts must be one of {IMPACT_CHOICES}, got {settings.impacts!r}")
    compared = settings.comparison_impacts
    if compared is not None and compared not in IMPACT_CHOICES:
        raise ValueError(f"comparison_impacts must be one of {IMPACT_CHOICES}, got {compared!r}")
    if settings.fragments not in FRAGMENT_MODES:
        raise ValueError(f"fragments must be one of {FRAGMENT_MODES}, got {settings.fragments!r}")
    for name, value in (
        ("duration", settings.duration),
        *((("transits", settings.transits),) if settings.transits is not None else ()),
        *((("max_duration", settings.max_duration),) if settings.max_duration is not None else ()),
        ("record_interval", settings.record_interval),
        ("snapshot_interval", settings.snapshot_interval),
        ("chunk_interval", settings.chunk_interval),
        ("near_wall_distance", settings.near_wall_distance),
        ("histogram.speed_max", settings.histogram.speed_max),
        ("overlap_limit", settings.overlap_limit),
        ("gas_time_step", settings.gas_time_step),
        ("pieces.min_diameter", settings.pieces.min_diameter),
        ("pieces.growth_time", settings.pieces.growth_time),
    ):
        positive(name, value)
    if settings.max_duration is not None and settings.max_duration < settings.duration:
        raise ValueError(
            f"max_duration ({settings.max_duration!r} s) must be at least duration "
            f"({settings.duration!r} s)"
        )
    if settings.histogram.bins < 1:
        raise ValueError(f"histogram.bins must be an integer >= 1, got {settings.histogram.bins!r}")
    ghadiri(settings)  # validates the thresholds


def bend_duration(settings: BendSettings, solids_velocity: float, pipe_length: float) -> float:
    """How long the bend lasts, s: ``settings.duration``, or longer where the particles are slow,
    ``settings.transits`` pipe transits (``pipe_length`` m) at the developed mean axial
    ``solids_velocity`` (m/s), so that the slowest flows still deliver every particle to the
    wall; at most ``settings.max_duration`` (also where the particles do not convey). Without
    ``transits`` (None), ``settings.duration``."""
    if settings.transits is None:
        return settings.duration
    cap = settings.max_duration if settings.max_duration is not None else math.inf
    if solids_velocity <= 0.0:
        return max(settings.duration, cap) if math.isfinite(cap) else settings.duration
    return min(max(settings.duration, settings.transits * pipe_length / solids_velocity), cap)


def impose_wall(state: cfd_dem.CoupledState, scene: cfd_dem.CoupledScene) -> int:
    """Turn a periodic state into one of the bend ``scene`` in place; return how many particles
    were moved from the seam to their image below the inlet (module docstring)."""
    particles = state.particles
    length = scene.particles.length
    seam = particles.position[:, 2] > length - particles.radius
    particles.position[seam, 2] -= length
    rebuild_neighbours(scene.particles, particles)
    return int(np.count_nonzero(seam))


def time_step_variant(time_step: float, developed: float) -> str:
    """'' at the developed run's DEM time step, '_halfdt' at half of it, else '_dt<value>'."""
    if math.isclose(time_step, developed, rel_tol=1e-9):
        return ""
    if math.isclose(time_step, 0.5 * developed, rel_tol=1e-9):
        return "_halfdt"
    return f"_dt{time_step:g}"


def bend_scene(
    scene: DemSceneSettings,
    gas: GasSettings,
    settings: BendSettings,
    *,
    restitution: float,
    time_step: float,
    law: ContactLaw = PAPER_LAW,
) -> cfd_dem.CoupledScene:
    """The conveying scene with the top wall and no wrap, and the bend's overlap limit
    (contact ``law``, default the paper's).

    Head-on impacts on the wall overlap far more than the glancing contacts of developed flow:
    a linear spring stops a particle of mass m arriving at v within v sqrt(m/k_n) (times a
    damping factor below 1), 0.76 radii at 10 m/s for the paper's 2.8 mm spheres and
    k_n = 1000 N/m, so the bend runs with its own ``overlap_limit``. The particles pile up at the
    wall and the gas speeds up through the pile, so the gas step is shorter than in development
    (``gas_time_step``, rounded to a whole number of DEM steps) to keep within its CFL limit."""
    conveying = coupled_scene(
        scene, gas, restitution=restitution, time_step=time_step, bend=True, law=law
    )
    particles = dataclasses.replace(conveying.particles, overlap_limit=settings.overlap_limit)
    interval = max(1, round(settings.gas_time_step / time_step))
    return cfd_dem.CoupledScene(particles, conveying.gas, interval)


def run_bend(
    developed: xr.Dataset,
    settings: BendSettings,
    scene: DemSceneSettings,
    gas: GasSettings,
    *,
    time_step: float | None = None,
    variant: str | None = None,
    progress: Reporter | bool | None = None,
    progress_seconds: float = 10.0,
    law: ContactLaw = PAPER_LAW,
) -> xr.Dataset:
    """Impose the wall on a developed state (a file of :func:`attrition.conveying.develop`) and
    run the bend for ``settings.duration`` s; return the result Dataset (module docstring).
    ``law`` is the contact law (default the paper's; it may differ from the developed run's,
    ``scene``'s stiffness too: a bend of a soft-spring state with stiff contacts).

    The restitution coefficient is the developed run's (its attribute ``restitution``), and so
    is the DEM time step unless ``time_step`` (s) is given (the bend of the same developed state
    at another step measures the numerical error of the bend alone) or the springs are not the
    developed run's (then :func:`attrition.conveying.development.run_time_step` of the bend's).
    ``variant`` labels the run for the fits (:data:`VARIANTS`; default from the time step). The
    rest of the scene comes from ``scene`` (``dem.scene``) and ``gas``. Progress lines go to
    stderr unless ``progress`` is False or a function that takes them.
    """
    restitution = float(developed.attrs["restitution"])
    developed_U = float(developed.attrs.get("superficial_velocity", gas.superficial_velocity))
    if not math.isclose(developed_U, gas.superficial_velocity, rel_tol=1e-12):
        raise ValueError(
            f"the developed state was run at a superficial gas velocity of {developed_U} m/s, "
            f"the bend's gas settings say {gas.superficial_velocity} m/s"
        )
    springs = developed_springs(developed)
    if time_step is None:
        time_step = float(developed.attrs["time_step"])
        probe = particle_scene(scene, restitution=restitution, time_step=time_step, law=law)
        if not same_springs(probe, springs):  # other springs: the step their guard accepts
            time_step = run_time_step(scene, restitution, law=law)
    coupled = bend_scene(
        scene, gas, settings, restitution=restitution, time_step=time_step, law=law
    )
    state = coupled_state_from_dataset(developed)
    particles = state.particles
    carried: dict[str, Any] = {}
    if not same_springs(coupled.particles, springs):
        moved = carry_over(particles, springs, coupled.particles)
        carried = {
            "carried_over_from": _springs_label(springs),
            "carried_over_contacts": f"{moved.wall_contacts} wall, {moved.pair_contacts} pair",
            "carried_over_largest_overlap_before": moved.largest_before,
            "carried_over_largest_overlap_after": moved.largest_after,
        }
    solids_velocity = float(particles.mass @ particles.velocity[:, 2] / particles.mass.sum())
    duration = bend_duration(settings, solids_velocity, scene.pipe_length)
    settings = dataclasses.replace(settings, duration=duration)
    return run_bend_state(
        state,
        coupled,
        settings,
        density=scene.density,
        progress=reporter(progress),
        progress_seconds=progress_seconds,
        attrs={
            "restitution": restitution,
            "seed": int(developed.attrs.get("seed", -1)),
            "superficial_velocity": gas.superficial_velocity,
            "variant": time_step_variant(time_step, float(developed.attrs["time_step"]))
            if variant is None
            else variant,
            "developed_time": float(state.particles.time),
            "developed_solids_velocity": solids_velocity,
            "bend_duration": duration,
            **({} if law == PAPER_LAW else {"contact_law": law.label}),
            **carried,
        },
    )


def _springs_label(springs: tuple[float, float, Any]) -> str:
    k_n, k_t, material = springs
    if material is not None:
        return f"hertz {material.name} E = {material.young_modulus:g} Pa"
    return f"linear k_n = {k_n:g} N/m, k_t = {k_t:g} N/m"


def run_bend_state(
    state: cfd_dem.CoupledState,
    scene: cfd_dem.CoupledScene,
    settings: BendSettings,
    *,
    density: float,
    progress: Reporter | bool | None = False,
    progress_seconds: float = 10.0,
    attrs: dict[str, Any] | None = None,
) -> xr.Dataset:
    """The bend run from a coupled ``state`` on a bend ``scene`` (top wall, no wrap).

    ``state`` is modified (its particles advanced, shrunk and removed). Also used by the tests with
    a scene without gas. Progress lines only where ``progress`` asks for them.
    """
    check_settings(settings)
    dem_scene = scene.particles
    if dem_scene.periodic or not dem_scene.top_wall:
        raise ValueError("the bend scene must be non-periodic with a top wall (bend=True)")
    mass = breakage.sphere_mass(2.0 * state.particles.radius, density)
    if not np.allclose(state.particles.mass, mass):
        raise ValueError(f"particle masses are not those of spheres of density {density!r} kg/m^3")
    moved = impose_wall(state, scene)
    run = start_run(state, scene, settings, density=density)
    per_record = max(1, round(settings.record_interval / run.chunk_seconds))
    n_records = max(1, round(settings.duration / (per_record * run.chunk_seconds)))
    line = Progress(
        "bend", start=0.0, end=settings.duration, say=reporter(progress), every=progress_seconds
    )
    per_snapshot = max(1, round(settings.snapshot_interval / (per_record * run.chunk_seconds)))
    record_row(run)
    record_snapshot(run)
    start = _time.perf_counter()
    stopped = ""
    for record in range(1, n_records + 1):
        try:
            for _ in range(per_record):
                bend_chunk(run)
                if run.state.particles.n_particles == 0:
                    break
        except engine.SimulationError as err:
            # the springs cannot carry these impacts: keep what was recorded, say why it stopped
            stopped = f"stopped at t = {run.rows['time'][-1]:.4g} s after the wall: {err}"
            reporter(progress)(f"bend: {stopped}")
            break
        record_row(run)
        if record % per_snapshot == 0:
            record_snapshot(run)
        line.update(
            run.rows["time"][-1],
            W=f"{run.tally.fines_mass / run.tally.initial_mass:.4g}",
            particles=str(run.state.particles.n_particles),
            dt=f"{run.dem_scene.time_step:.3g} s",
        )
        if run.state.particles.n_particles == 0:
            break
    if float(run.state.particles.time) - run.t0 > run.snapshots[-1]["time"]:
        record_snapshot(run)  # the end
    restitution = float((attrs or {}).get("restitution", math.nan))
    return bend_dataset(
        run,
        moved=moved,
        wall_seconds=_time.perf_counter() - start,
        paper_D=paper_D(restitution),
        attrs={**(attrs or {}), "completed": "false" if stopped else "true", "stopped": stopped},
    )
