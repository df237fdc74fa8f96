"""Stability atlas of the DEM overlap: the largest overlap of a head-on impact against
v sqrt(m*/k_n), up to where a particle passes through a smaller one, against the overlap guard.

Each impact is run by the engine's own kernels with its guards off (:mod:`attrition.stability.
impacts`), the study's ``dem.scene`` contact parameters, at a time step of ``dt_ratio`` times
the contact time of the run's lightest particle pair (the t_c the time-step guard uses; the
guard's own limit where that is shorter, at e = 0.01), so that what is measured is the contact
law, not the integrator. Four impacts:

``particle-wall``
    a 2.8 mm particle on the wall (m* = m); no pass-through: the wall's force grows without end;
``particle-particle``
    two particles (m* = m/2); they pass through each other where the overlap reaches 2 r;
``piece-particle``
    the bend's smallest piece (``bend.pieces.min_diameter``) struck by a particle
    (m* = m_p m / (m_p + m)); passes through at r_p + r;
``piece-at-wall``
    that piece resting on the wall, struck by a particle: the failure the bend's pieces option
    met. The two contacts in series carry the particle (m* = m/2 for the reduced speed), the
    piece's dashpots are sized for its own mass; the particle *overruns* the piece where it
    reaches the wall through it (the piece's overlaps then add up to its diameter).

The reduced speed is ``x = v sqrt(m*/k_n) / r_small`` (r_small: the smaller radius). For a
single linear spring-dashpot contact the exact largest overlap is ``x f(zeta)`` radii,
``f(zeta) = exp(-zeta arccos(zeta) / sqrt(1 - zeta^2))`` (:mod:`attrition.stability.impacts`).
The guards drawn: ``dem.scene.overlap_limit`` and ``bend.overlap_limit`` (a run stops when an
overlap at a step exceeds that fraction of the smaller radius).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import xarray as xr

from attrition.dem.scene import Scene, time_step_limit
from attrition.dem.spheres import sphere_mass
from attrition.io.netcdf import text_variable, variable
from attrition.io.settings import BendSettings, DemSceneSettings
from attrition.stability.impacts import (
    damping_ratio,
    exact_contact_time,
    exact_overlap_factor,
    pair_column,
    run_column,
    sandwich_column,
    wall_column,
)

__all__ = [
    "CONTACTS",
    "SECTIONS",
    "OverlapRanges",
    "atlas_from_settings",
    "overlap_atlas",
    "ranges",
]

SECTIONS = ("dem.scene", "bend")

CONTACTS = ("particle-wall", "particle-particle", "piece-particle", "piece-at-wall")


@dataclass(frozen=True)
class OverlapRanges:
    """``reduced_speeds`` (x, see the module docstring), ``restitutions``, ``phases`` (fractions
    of a step) and ``dt_ratio`` (dt over the lightest pair's contact time)."""

    reduced_speeds: tuple[float, ...]
    restitutions: tuple[float, ...]
    phases: tuple[float, ...]
    dt_ratio: float


def ranges(scale: str) -> OverlapRanges:
    """The sweep of ``scale`` "full" (the README's atlas) or "reduced" (CI)."""
    if scale == "full":
        return OverlapRanges(
            reduced_speeds=tuple(np.geomspace(0.03, 30.0, 61)),
            restitutions=(0.01, 0.06, 0.3, 0.9, 0.99),
            phases=(0.0, 0.5),
            dt_ratio=0.02,
        )
    if scale == "reduced":
        return OverlapRanges(
            reduced_speeds=tuple(np.geomspace(0.03, 30.0, 16)),
            restitutions=(0.06, 0.9),
            phases=(0.37,),
            dt_ratio=0.02,
        )
    raise ValueError(f"scale must be 'full' or 'reduced', got {scale!r}")


def _time_step(settings: DemSceneSettings, e: float, m_light: float, dt_ratio: float) -> float:
    """The atlas's step (s): ``dt_ratio`` times the lightest pair's contact time, or the
    time-step guard's limit where that is shorter (e = 0.01: 0.015 t_c), so that the guarded
    runs of the same impacts meet only the overlap guard."""
    scene = Scene.from_settings(settings, restitution_pp=e, restitution_pw=e)
    t_c, limit = time_step_limit(scene, m_light)
    return min(dt_ratio * t_c, limit)


def _column(contact: str, r_full: float, r_piece: float, density: float, speed: float):
    if contact == "particle-wall":
        return lambda gap: wall_column(r_full, density, speed, gap)
    if contact == "particle-particle":
        return lambda gap: pair_column(r_full, r_full, density, speed, gap)
    if contact == "piece-particle":
        return lambda gap: pair_column(r_piece, r_full, density, speed, gap)
    return lambda gap: sandwich_column(r_piece, r_full, density, speed, gap)


def _small_radius(contact: str, r_full: float, r_piece: float) -> float:
    return r_piece if contact.startswith("piece") else r_full


def overlap_atlas(
    settings: DemSceneSettings, bend: BendSettings, ranges: OverlapRanges
) -> xr.Dataset:
    """The sweep (module docstring) on dims (contact, restitution, reduced_speed)."""
    r_full = 0.5 * settings.diameter
    r_piece = 0.5 * bend.pieces.min_diameter
    k = settings.stiffness_normal
    x = np.asarray(ranges.reduced_speeds)
    phases = np.asarray(ranges.phases)
    shape = (len(CONTACTS), len(ranges.restitutions), x.size)
    overlap = np.full(shape, np.nan)
    passed = np.zeros(shape, bool)
    rebound = np.full(shape, np.nan)
    speed = np.full(shape[::2], np.nan)
    travel = np.full(shape, np.nan)
    steps = np.full(shape[:2], np.nan)  # the time step of each (contact, restitution), s
    exact = np.full(shape[1:], np.nan)
    for i, e in enumerate(ranges.restitutions):
        exact[i] = x * exact_overlap_factor(damping_ratio(e))
    for c, contact in enumerate(CONTACTS):
        r_small = _small_radius(contact, r_full, r_piece)
        m_light = float(sphere_mass(r_small, settings.density))
        m_eff = _column(contact, r_full, r_piece, settings.density, 1.0)(0.0).m_eff
        speed[c] = x * r_small / math.sqrt(m_eff / k)
        for i, e in enumerate(ranges.restitutions):
            dt = steps[c, i] = _time_step(settings, e, m_light, ranges.dt_ratio)
            t_c = exact_contact_time(e, m_eff, k)
            travel[c, i] = speed[c] * dt / r_small
            for j, v in enumerate(speed[c]):
                out = run_column(
                    settings,
                    _column(contact, r_full, r_piece, settings.density, float(v)),
                    restitution=e,
                    time_step=dt,
                    phases=phases,
                    contact_time=t_c,
                )
                overlap[c, i, j] = out.largest_overlap
                passed[c, i, j] = bool(out.passed_through.any())
                rebound[c, i, j] = float(np.median(out.restitution))
    guards = {"dem.scene": settings.overlap_limit, "bend": bend.overlap_limit}
    first = np.full((*shape, len(guards)), -1, np.int8)
    for c, contact in enumerate(CONTACTS):
        for i, e in enumerate(ranges.restitutions):
            m_eff = _column(contact, r_full, r_piece, settings.density, 1.0)(0.0).m_eff
            for j in np.flatnonzero(passed[c, i]):
                for g, limit in enumerate(guards.values()):
                    out = run_column(
                        settings,
                        _column(contact, r_full, r_piece, settings.density, float(speed[c, j])),
                        restitution=e,
                        time_step=float(steps[c, i]),
                        phases=phases,
                        contact_time=exact_contact_time(e, m_eff, k),
                        overlap_limit=limit,
                    )
                    first[c, i, j, g] = int(out.stopped and not out.passed_through.any())
    failure = np.where(passed.any(axis=2), x[np.argmax(passed, axis=2)], np.nan)
    stops = {name: _first_above(overlap, limit, x) for name, limit in guards.items()}
    dims = ("contact", "restitution", "reduced_speed")
    return xr.Dataset(
        {
            "largest_overlap": variable(
                dims, overlap, "1", "largest overlap at a step point over the smaller radius"
            ),
            "exact_overlap": variable(
                dims[1:],
                exact,
                "1",
                "largest overlap of one linear spring-dashpot contact, x f(zeta)",
            ),
            "passed_through": variable(
                dims,
                passed.astype(np.int8),
                "1",
                "1 where the spheres passed through each other (piece-at-wall: the particle "
                "reached the wall through the piece)",
            ),
            "rebound": variable(
                dims,
                rebound,
                "1",
                "rebound over approach speed of the measured contact (median over phases)",
            ),
            "step_travel": variable(
                dims,
                travel,
                "1",
                "approach in one time step over the smaller radius, v dt / r_small (a guard "
                "cannot see a pass-through that happens within one step)",
            ),
            "impact_speed": variable(
                ("contact", "reduced_speed"),
                speed,
                "m s-1",
                "impact speed of the reduced speed with the study's spheres",
            ),
            "failure_reduced_speed": variable(
                dims[:2],
                failure,
                "1",
                "smallest swept reduced speed at which the spheres passed through",
            ),
            "guard_reduced_speed": variable(
                ("contact", "restitution", "guard"),
                np.stack(list(stops.values()), axis=-1),
                "1",
                "smallest swept reduced speed at which the overlap guard stops the run",
            ),
            "guard_stops_first": variable(
                (*dims, "guard"),
                first,
                "1",
                "where the spheres pass through unguarded: 1 if the guarded engine stopped the "
                "run before they did, 0 if not; -1 where they do not pass through",
            ),
            "overlap_limit": variable(
                "guard",
                list(guards.values()),
                "1",
                "overlap guard: a run stops above this fraction of the smaller radius",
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
            "reduced_speed": variable(
                "reduced_speed", list(x), "1", "reduced impact speed x = v sqrt(m*/k_n) / r_small"
            ),
            "guard": text_variable("guard", list(guards), "configuration section of the guard"),
        },
        attrs={"dt_ratio": ranges.dt_ratio},
    )


def _first_above(overlap: np.ndarray, limit: float, x: np.ndarray) -> np.ndarray:
    above = overlap > limit
    return np.where(above.any(axis=-1), x[np.argmax(above, axis=-1)], np.nan)


def atlas_from_settings(section: Callable[[str, type], object], *, scale: str) -> xr.Dataset:
    """The overlap atlas from the ``dem.scene`` and ``bend`` settings (the thin adapter)."""
    settings = section("dem.scene", DemSceneSettings)
    bend = section("bend", BendSettings)
    ds = overlap_atlas(settings, bend, ranges(scale))
    ds.attrs.update(
        title="Stability atlas: DEM overlap of head-on impacts against the overlap guard",
        equations=[
            "x = v sqrt(m*/k_n) / r_small",
            "zeta = |ln e| / sqrt(pi^2 + ln^2 e)",
            "delta_max / r_small = x exp(-zeta arccos(zeta) / sqrt(1 - zeta^2))",
            "guard: delta > overlap_limit r_small stops the run",
        ],
    )
    return ds
