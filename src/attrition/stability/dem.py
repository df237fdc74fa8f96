"""Stability atlas of the DEM: where the engine's time step fails, against its guard.

Two sweeps, both run by the engine's own kernels with its guards off
(:func:`attrition.dem.engine.advance` and :func:`attrition.dem.recording.run` with
``unguarded=True``) and the study's ``dem.scene`` contact parameters (k_n = 1000 N/m, ...):

* **head-on impacts** (:mod:`attrition.stability.impacts`): a 2.8 mm particle on the wall, two
  particles, and the same with the smallest piece of the bend's pieces option
  (``bend.pieces.min_diameter``) on the wall and on a particle, the time step of the piece runs
  following the lightest piece as the bend does (:func:`attrition.bend.pieces.time_step_for_mass`,
  with the bend's gas step). Swept: the time step over the guard's contact time (``dt_ratio`` =
  dt / t_c of the lightest particle pair of the run, the t_c that
  :func:`attrition.dem.scene.check_time_step` holds to a tenth), the restitution coefficient
  and the impact speed. Measured, worst over the phases (where the contact begins within a
  step): the restitution error, the rebound energy over the incident, the largest overlap, and
  whether the run blew up (a non-finite state, an impact that gives back more energy than it
  received, spheres that passed through each other or never parted).
* **the pipe scene**: a short, closed section of the paper's pipe (the study's particles and
  solid fraction, inserted as the study inserts them, flying at the top wall as in the bend),
  a few ms: the growth of the total energy (which a dissipative system without gas cannot
  gain), the largest overlap, and what the guarded engine does at the same step (runs, refuses
  the step, or stops on an overlap, a NaN or runaway energy).

The guard (:func:`attrition.dem.scene.time_step_limit`) is ``dt <= t_c min(1/10, 0.07 / |ln e|)``:
t_c/10 for stability, and ``|ln e| dt / t_c = gamma dt`` (the dashpot's decay in one step) at
most 0.07 for accuracy, which binds below e = 0.5. The atlas also fits that form to its own 1 %
boundaries (:func:`proposed_guard`: the largest c of ``min(1/10, c / |ln e|)`` that keeps every
swept run it accepts within 1 %, 0.0717 on the full atlas): the restitution error of the damped
contact, not the stability, sets the step at low e.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import xarray as xr

from attrition.bend.pieces import time_step_for_mass
from attrition.conveying.development import run_time_step
from attrition.dem.engine import SimulationError, advance, diagnostics
from attrition.dem.recording import run
from attrition.dem.scene import (
    RESTITUTION_DECAY_LIMIT,
    STABILITY_FRACTION,
    Scene,
    TimeStepError,
    insert_particles,
    time_step_limit,
)
from attrition.dem.spheres import sphere_mass
from attrition.io.netcdf import text_variable, variable
from attrition.io.settings import BendSettings, DemSceneSettings
from attrition.stability.impacts import (
    exact_contact_time,
    pair_column,
    run_column,
    wall_column,
)

__all__ = [
    "CONTACTS",
    "SECTIONS",
    "DemAtlasRanges",
    "atlas_from_settings",
    "head_on_atlas",
    "pipe_atlas",
    "ranges",
]

SECTIONS = ("dem.scene", "bend")

CONTACTS = ("particle-wall", "particle-particle", "piece-wall", "piece-particle")
"""The head-on impacts: a whole particle or the smallest piece, on the wall or on a particle."""

ACCURACY = 0.01
"""A run is *wrong* when its restitution is more than 1 % off the requested one."""

ENERGY_TOLERANCE = 0.01
"""The pipe scene *blew up* when its total energy grew by more than 1 % of the initial kinetic
energy (it can only fall), or its state was no longer finite."""

GUARD_OUTCOMES = ("ran", "refused", "stopped: overlap", "stopped: energy", "stopped: non-finite")


@dataclass(frozen=True)
class DemAtlasRanges:
    """What an atlas sweeps: ``dt_ratios`` (dt / t_c), ``restitutions``, ``speeds`` (m/s),
    ``phases`` (fractions of a step), and the pipe scene's ``pipe_dt_ratios``,
    ``pipe_restitutions``, ``pipe_particles`` in a closed pipe of ``pipe_length`` (m) run for
    ``pipe_duration`` (s), recorded every ``pipe_record`` steps."""

    dt_ratios: tuple[float, ...]
    restitutions: tuple[float, ...]
    speeds: tuple[float, ...]
    phases: tuple[float, ...]
    pipe_dt_ratios: tuple[float, ...]
    pipe_restitutions: tuple[float, ...]
    pipe_particles: int
    pipe_length: float
    pipe_duration: float
    pipe_record: int


def ranges(scale: str) -> DemAtlasRanges:
    """The sweep of ``scale`` "full" (the README's atlas) or "reduced" (CI)."""
    if scale == "full":
        return DemAtlasRanges(
            dt_ratios=tuple(np.geomspace(0.005, 0.5, 41)),
            restitutions=(0.01, 0.02, 0.03, 0.06, 0.1, 0.2, 0.3, 0.4, 0.6, 0.8, 0.9, 0.99),
            speeds=(1.0, 3.0, 10.0, 30.0),
            phases=tuple(np.linspace(0.0, 1.0, 8, endpoint=False)),
            pipe_dt_ratios=tuple(np.geomspace(0.02, 0.6, 16)),
            pipe_restitutions=(0.06, 0.3, 0.9),
            pipe_particles=100,
            pipe_length=0.1,
            pipe_duration=8e-3,
            pipe_record=20,
        )
    if scale == "reduced":
        return DemAtlasRanges(
            dt_ratios=tuple(np.geomspace(0.005, 0.5, 9)),
            restitutions=(0.01, 0.06, 0.3, 0.9),
            speeds=(10.0, 30.0),
            phases=(0.0, 0.37, 0.74),
            pipe_dt_ratios=(0.05, 0.1, 0.2, 0.4),
            pipe_restitutions=(0.3,),
            pipe_particles=40,
            pipe_length=0.04,
            pipe_duration=3e-3,
            pipe_record=20,
        )
    raise ValueError(f"scale must be 'full' or 'reduced', got {scale!r}")


def _column(contact: str, r_full: float, r_piece: float, density: float, speed: float):
    small = r_piece if contact.startswith("piece") else r_full
    if contact.endswith("wall"):
        return lambda gap: wall_column(small, density, speed, gap)
    return lambda gap: pair_column(small, r_full, density, speed, gap)


def head_on_atlas(
    settings: DemSceneSettings, bend: BendSettings, ranges: DemAtlasRanges
) -> xr.Dataset:
    """The head-on sweep (module docstring) over ``ranges``, on dims (contact, restitution,
    dt_ratio, speed)."""
    r_full = 0.5 * settings.diameter
    r_piece = 0.5 * bend.pieces.min_diameter
    m_full = float(sphere_mass(r_full, settings.density))
    m_piece = float(sphere_mass(r_piece, settings.density))
    k = settings.stiffness_normal
    phases = np.asarray(ranges.phases)
    shape = (len(CONTACTS), len(ranges.restitutions), len(ranges.dt_ratios), len(ranges.speeds))
    signed = np.full(shape, np.nan)
    energy = np.full(shape, np.nan)
    overlap = np.full(shape, np.nan)
    unstable = np.zeros(shape, bool)
    own_ratio = np.full(shape[:3], np.nan)
    accepted = np.zeros(shape[:3], bool)
    study_ratio = np.full(shape[:2], np.nan)
    study_error = np.full(shape[:2], np.nan)
    guard_error = np.full(shape[:2], np.nan)
    guard_ratio = np.full(shape[:2], np.nan)
    for c, contact in enumerate(CONTACTS):
        piece = contact.startswith("piece")
        m_light = m_piece if piece else m_full
        for i, e in enumerate(ranges.restitutions):
            scene = Scene.from_settings(settings, restitution_pp=e, restitution_pw=e)
            t_c_full = time_step_limit(scene, m_full)[0]
            guard_t_c, guard = time_step_limit(scene, m_light)
            guard_ratio[c, i] = guard / guard_t_c
            own = _column(contact, r_full, r_piece, settings.density, 1.0)(0.0)
            t_c_own = exact_contact_time(e, own.m_eff, k)
            study_dt = _run_time_step(run_time_step(settings, e), piece, m_full, m_piece, bend)
            study_ratio[c, i] = study_dt / guard_t_c
            for j, x in enumerate(ranges.dt_ratios):
                dt = _run_time_step(x * t_c_full, piece, m_full, m_piece, bend)
                own_ratio[c, i, j] = dt / t_c_own
                accepted[c, i, j] = dt <= guard
                for s, speed in enumerate(ranges.speeds):
                    column = _column(contact, r_full, r_piece, settings.density, speed)
                    measured = _measure(settings, column, e, dt, phases, t_c_own)
                    signed[c, i, j, s], energy[c, i, j, s] = measured[:2]
                    overlap[c, i, j, s], unstable[c, i, j, s] = measured[2:]
            column = _column(contact, r_full, r_piece, settings.density, ranges.speeds[0])
            study_error[c, i] = abs(_measure(settings, column, e, study_dt, phases, t_c_own)[0])
            guard_error[c, i] = abs(_measure(settings, column, e, guard, phases, t_c_own)[0])
    error = np.abs(signed)
    dims4 = ("contact", "restitution", "dt_ratio", "speed")
    dims3 = dims4[:3]
    blow_up = _first_true(unstable.any(axis=3), np.asarray(ranges.dt_ratios))
    wrong = _first_true((error > ACCURACY).any(axis=3), np.asarray(ranges.dt_ratios))
    proposal, constant = proposed_guard(wrong, np.asarray(ranges.dt_ratios), ranges.restitutions)
    return xr.Dataset(
        {
            "restitution_error": variable(
                dims4, error, "1", "largest |e_measured / e - 1| over the phases"
            ),
            "restitution_error_signed": variable(
                dims4, signed, "1", "e_measured / e - 1 of the worst phase"
            ),
            "energy_ratio": variable(
                dims4,
                energy,
                "1",
                "largest rebound over incident kinetic energy of the relative motion, "
                "e_measured^2 (above 1: the contact created energy)",
            ),
            "largest_overlap": variable(
                dims4, overlap, "1", "largest overlap at a step point over the smaller radius"
            ),
            "unstable": variable(
                dims4,
                unstable.astype(np.int8),
                "1",
                "1 where a phase blew up: non-finite, created energy, passed through or never "
                "parted",
            ),
            "own_dt_ratio": variable(
                dims3, own_ratio, "1", "time step over the contact time of the impact itself"
            ),
            "accepted": variable(
                dims3,
                accepted.astype(np.int8),
                "1",
                "1 where the engine's guard accepts the time step (dt <= t_c min(1/10, "
                "0.07/|ln e|) of the run's lightest particle pair: time_step_limit)",
            ),
            "guard_dt_ratio": variable(
                ("contact", "restitution"),
                guard_ratio,
                "1",
                "the guard's largest time step over its contact time (time_step_limit)",
            ),
            "study_dt_ratio": variable(
                ("contact", "restitution"),
                study_ratio,
                "1",
                "the study's time step at this e (run_time_step, following the lightest piece "
                "in the piece runs) over the guard's contact time",
            ),
            "blow_up_dt_ratio": variable(
                ("contact", "restitution"),
                blow_up,
                "1",
                "smallest swept dt_ratio at which some speed or phase blew up",
            ),
            "wrong_dt_ratio": variable(
                ("contact", "restitution"),
                wrong,
                "1",
                f"smallest swept dt_ratio with a restitution error above {ACCURACY:g}",
            ),
            "restitution_error_at_guard": variable(
                ("contact", "restitution"),
                guard_error,
                "1",
                "largest restitution error at the guard's largest time step (time_step_limit)",
            ),
            "restitution_error_at_study_dt": variable(
                ("contact", "restitution"),
                study_error,
                "1",
                "largest restitution error at the study's time step at this e (run_time_step, "
                "following the lightest piece in the piece runs)",
            ),
            "proposed_guard_dt_ratio": variable(
                "restitution",
                proposal,
                "1",
                "largest dt / t_c of the form min(1/10, c / |ln e|) below every swept 1 % "
                "boundary (c: attribute proposed_guard_constant)",
                proposed_guard_constant=constant,
            ),
        },
        coords={
            "contact": text_variable("contact", list(CONTACTS), "impact"),
            "restitution": variable(
                "restitution",
                list(ranges.restitutions),
                "1",
                "requested coefficient of restitution e",
            ),
            "dt_ratio": variable(
                "dt_ratio",
                list(ranges.dt_ratios),
                "1",
                "time step over the contact time t_c of the run's lightest particle pair "
                "(the guard's t_c)",
            ),
            "speed": variable("speed", list(ranges.speeds), "m s-1", "impact (closing) speed"),
        },
    )


def _run_time_step(dt: float, piece: bool, m_full: float, m_piece: float, bend) -> float:
    """The time step of a run: ``dt`` (s), or, with a piece present, ``dt`` following the
    lightest piece as the bend's pieces option does (with the bend's gas step)."""
    if not piece:
        return dt
    return time_step_for_mass(dt, m_full, m_piece, bend.gas_time_step)


def _first_true(flags: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Along the last axis: the first ``x`` where ``flags`` is true (NaN where never)."""
    first = np.argmax(flags, axis=-1)
    return np.where(flags.any(axis=-1), x[first], np.nan)


def _measure(settings, column, e: float, dt: float, phases, t_c_own: float):
    """(signed restitution error of the worst phase, largest e_measured^2, largest overlap,
    blew up) of one impact at time step ``dt`` (s)."""
    out = run_column(
        settings, column, restitution=e, time_step=dt, phases=phases, contact_time=t_c_own
    )
    worst = int(np.argmax(np.abs(out.restitution / e - 1.0)))
    energy = float(np.max(out.restitution**2))
    blew = not (
        out.finite and out.separated.all() and not out.passed_through.any() and energy <= 1.0
    )
    return out.restitution[worst] / e - 1.0, energy, out.largest_overlap, blew


def proposed_guard(
    wrong: np.ndarray, dt_ratios: np.ndarray, restitutions: tuple[float, ...]
) -> tuple[np.ndarray, float]:
    """Per e, the guard ``min(1/10, c / |ln e|)``, and c, with the largest c that keeps below every
    measured 1 % boundary: c is the least, over the impacts and e whose boundary ``wrong``
    (contact, restitution) lies within the guard, of the last swept dt_ratio before that
    boundary times |ln e| (|ln e| dt / t_c is gamma dt, the dashpot's decay in one step)."""
    log_e = np.abs(np.log(np.asarray(restitutions)))
    before = np.full(wrong.shape, np.nan)
    for index, boundary in np.ndenumerate(wrong):
        below = dt_ratios[dt_ratios < boundary]
        if np.isfinite(boundary) and boundary <= 0.1 and below.size:
            before[index] = below[-1]
    if not np.isfinite(before).any():
        return np.full(log_e.shape, 0.1), math.inf
    constant = float(np.nanmin(before * log_e))
    return np.minimum(0.1, constant / np.maximum(log_e, 1e-300)), constant


def pipe_atlas(
    settings: DemSceneSettings, bend: BendSettings, ranges: DemAtlasRanges
) -> xr.Dataset:
    """The pipe scene (module docstring) on dims (pipe_restitution, pipe_dt_ratio)."""
    shape = (len(ranges.pipe_restitutions), len(ranges.pipe_dt_ratios))
    growth = np.full(shape, np.nan)
    overlap = np.full(shape, np.nan)
    finite = np.zeros(shape, bool)
    outcome = np.full(shape, "", dtype=object)
    stop_time = np.full(shape, np.nan)
    m_full = float(sphere_mass(0.5 * settings.diameter, settings.density))
    for i, e in enumerate(ranges.pipe_restitutions):
        for j, x in enumerate(ranges.pipe_dt_ratios):
            base = _pipe_scene(settings, bend, ranges, e, 1.0)
            dt = x * time_step_limit(base, m_full)[0]
            scene = _pipe_scene(settings, bend, ranges, e, dt)
            n_steps = max(ranges.pipe_record, round(ranges.pipe_duration / dt))
            growth[i, j], overlap[i, j], finite[i, j] = _unguarded_pipe_run(
                _pipe_state(settings, ranges, scene), scene, n_steps, ranges.pipe_record
            )
            outcome[i, j], stop_time[i, j] = _guarded_outcome(settings, ranges, scene, n_steps)
    blew = ~finite | (growth > ENERGY_TOLERANCE)
    dims = ("pipe_restitution", "pipe_dt_ratio")
    return xr.Dataset(
        {
            "pipe_energy_growth": variable(
                dims,
                growth,
                "1",
                "largest rise of the total energy (kinetic, rotational, elastic, "
                "gravitational) over the initial kinetic energy",
            ),
            "pipe_largest_overlap": variable(
                dims, overlap, "1", "largest overlap at a step point over the smaller radius"
            ),
            "pipe_unstable": variable(
                dims,
                blew.astype(np.int8),
                "1",
                f"1 where the energy grew by more than {ENERGY_TOLERANCE:g} of the initial "
                "kinetic energy or the state was no longer finite",
            ),
            "pipe_guard_outcome": text_variable(
                dims,
                outcome.astype(str),
                "what the guarded engine did: " + ", ".join(GUARD_OUTCOMES),
            ),
            "pipe_guard_stop_time": variable(
                dims,
                stop_time,
                "s",
                "simulated time at which the guarded run stopped (NaN: ran or refused)",
            ),
            "pipe_blow_up_dt_ratio": variable(
                "pipe_restitution",
                _first_true(blew, np.asarray(ranges.pipe_dt_ratios)),
                "1",
                "smallest swept pipe_dt_ratio at which the pipe scene blew up",
            ),
        },
        coords={
            "pipe_restitution": variable(
                "pipe_restitution",
                list(ranges.pipe_restitutions),
                "1",
                "coefficient of restitution of the pipe scene (both contact kinds)",
            ),
            "pipe_dt_ratio": variable(
                "pipe_dt_ratio",
                list(ranges.pipe_dt_ratios),
                "1",
                "time step over the guard's contact time t_c (particle pair)",
            ),
        },
        attrs={
            "pipe_particles": ranges.pipe_particles,
            "pipe_length_m": ranges.pipe_length,
            "pipe_duration_s": ranges.pipe_duration,
        },
    )


def _pipe_scene(settings, bend, ranges, e: float, dt: float) -> Scene:
    """The study's pipe, ``pipe_length`` long, closed at both ends (the bend's overlap limit)."""
    return Scene.from_settings(
        settings,
        length=ranges.pipe_length,
        periodic=False,
        bottom_wall=True,
        top_wall=True,
        restitution_pp=e,
        restitution_pw=e,
        time_step=dt,
        overlap_limit=bend.overlap_limit,
    )


def _pipe_state(settings: DemSceneSettings, ranges: DemAtlasRanges, scene: Scene):
    return insert_particles(
        scene,
        n_particles=ranges.pipe_particles,
        diameter=settings.diameter,
        density=settings.density,
        seed=settings.seed,
        velocity_mean=tuple(settings.velocity_mean),
        velocity_spread=tuple(settings.velocity_spread),
    )


def _unguarded_pipe_run(state, scene: Scene, n_steps: int, every: int) -> tuple[float, float, bool]:
    """Run unguarded; return the largest total-energy rise over the initial kinetic energy
    (at the records, every ``every`` steps), the largest overlap (radii) at any step, and
    whether the state stayed finite."""
    parts = ("kinetic_energy", "rotational_energy", "elastic_energy", "gravitational_energy")
    first = diagnostics(state, scene)
    start = sum(first[p] for p in parts)
    largest = np.zeros(1)
    rise = 0.0
    done = 0
    while done < n_steps:
        chunk = min(every, n_steps - done)
        advance(state, scene, n_steps=chunk, largest_overlap=largest, unguarded=True)
        done += chunk
        now = diagnostics(state, scene)
        total = sum(now[p] for p in parts)
        if not math.isfinite(total):
            return math.inf, float(largest[0]), False
        rise = max(rise, total - start)
    return rise / first["kinetic_energy"], float(largest[0]), True


def _guarded_outcome(settings, ranges, scene: Scene, n_steps: int) -> tuple[str, float]:
    """What the engine with its guards on does with the same run."""
    state = _pipe_state(settings, ranges, scene)
    try:
        run(state, scene, n_steps=n_steps, record_every=max(1, min(ranges.pipe_record, n_steps)))
    except SimulationError as stop:
        text = str(stop)
        kind = "overlap" if "overlap" in text else "energy" if "energy" in text else "non-finite"
        return f"stopped: {kind}", float(stop.state.time)
    except TimeStepError:
        return "refused", math.nan
    return "ran", math.nan


def atlas_from_settings(section: Callable[[str, type], object], *, scale: str) -> xr.Dataset:
    """The DEM atlas from the ``dem.scene`` and ``bend`` settings (the thin adapter)."""
    settings = section("dem.scene", DemSceneSettings)
    bend = section("bend", BendSettings)
    swept = ranges(scale)
    ds = xr.merge([head_on_atlas(settings, bend, swept), pipe_atlas(settings, bend, swept)])
    ds.attrs.update(
        title="Stability atlas: DEM time step (head-on impacts and a short pipe scene)",
        equations=[
            "zeta = |ln e| / sqrt(pi^2 + ln^2 e)",
            "t_c = pi / sqrt(k_n/m* (1 - zeta^2))",
            "guard: dt <= t_c min(1/10, 0.07 / |ln e|) (t_c of the lightest particle pair)",
            "e_exact = exp(-pi zeta / sqrt(1 - zeta^2))",
        ],
        guard_stability_fraction=STABILITY_FRACTION,
        guard_restitution_decay=RESTITUTION_DECAY_LIMIT,
        accuracy=ACCURACY,
        pipe_energy_tolerance=ENERGY_TOLERANCE,
        pipe_particles=swept.pipe_particles,
        pipe_length_m=swept.pipe_length,
        pipe_duration_s=swept.pipe_duration,
    )
    return ds
