"""Head-on impacts run by the DEM engine itself, with its guards off, for the DEM atlases.

Every impact here is stepped by :func:`attrition.dem.engine.advance` (the study's compiled
kernels: velocity Verlet, the linear spring-dashpot of Eqs. 6 and 8 with the sub-step contact
window, the study's friction and tangential law, which a head-on impact does not load) with
``unguarded=True``, in a scene built from the study's ``dem.scene`` settings with gravity off.
Several copies of one impact run side by side in one scene (far apart across the pipe, so
they never meet), each beginning its contact at another fraction of a step (the *phase*):
the worst copy is the answer at that time step.

A *column* is one head-on impact along z: spheres on the pipe axis (bottom to top), with a
flat wall at z = 0 below them or not. Three columns serve the atlases
(:func:`wall_column`, :func:`pair_column`, :func:`sandwich_column`).

The exact answers of the linear spring-dashpot (mass m*, stiffness k, damping ratio zeta,
approach speed v; delta'' + 2 zeta w0 delta' + w0^2 delta = 0 with delta(0) = 0,
delta'(0) = v, w0 = sqrt(k/m*))::

    delta(t) = v / w exp(-zeta w0 t) sin(w t),   w = w0 sqrt(1 - zeta^2)
    t_c = pi / w,   e = exp(-pi zeta / sqrt(1 - zeta^2))
    delta_max = v sqrt(m*/k) f(zeta),   f(zeta) = exp(-zeta arccos(zeta) / sqrt(1 - zeta^2))

(the maximum is where delta' = 0, w t* = arccos(zeta); then sin(w t*) = sqrt(1 - zeta^2)
and exp(-zeta w0 t*) = exp(-zeta arccos(zeta) / sqrt(1 - zeta^2)); f(0) = 1, f -> 1/e as
zeta -> 1).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from attrition.dem.contact import contact_time, damping_from_restitution, effective_mass
from attrition.dem.contact import restitution_damping_factor as damping_ratio
from attrition.dem.engine import ImpactLog, SimulationError, advance
from attrition.dem.scene import Scene, TimeStepError, new_state
from attrition.dem.spheres import sphere_mass
from attrition.io.settings import DemSceneSettings

__all__ = [
    "Column",
    "ImpactOutcome",
    "damping_ratio",
    "exact_contact_time",
    "exact_overlap_factor",
    "pair_column",
    "run_column",
    "sandwich_column",
    "wall_column",
]


def exact_overlap_factor(zeta: float) -> float:
    """``f(zeta) = exp(-zeta arccos(zeta) / sqrt(1 - zeta^2))``: the largest overlap of a damped
    linear contact over ``v sqrt(m*/k)`` (module docstring); zeta in [0, 1)."""
    if not 0.0 <= zeta < 1.0:
        raise ValueError(f"damping ratio zeta must be in [0, 1), got {zeta!r}")
    if zeta == 0.0:
        return 1.0
    return math.exp(-zeta * math.acos(zeta) / math.sqrt(1.0 - zeta * zeta))


def exact_contact_time(e: float, m_eff: float, k: float) -> float:
    """``t_c = pi / sqrt(k/m* (1 - zeta^2))`` (s) of a contact of restitution ``e``, reduced
    mass ``m_eff`` (kg) and stiffness ``k`` (N/m) (:func:`attrition.dem.contact.contact_time`)."""
    return contact_time(k, m_eff, damping_from_restitution(e, m_eff, k))


@dataclass(frozen=True)
class Column:
    """One head-on impact along z: spheres of ``radius`` (m, bottom to top) and the study's
    density, at heights ``z`` (m) with velocities ``vz`` (m/s) when the run starts, the
    contact to be measured beginning one ``lead`` step later; ``wall``: a flat wall at z = 0.

    ``m_eff`` (kg) and ``closing_speed`` (m/s) are those of the measured contact (the lowest),
    ``rebound`` says how its restitution is read from the end state (:func:`run_column`).
    """

    radius: tuple[float, ...]
    z: tuple[float, ...]
    vz: tuple[float, ...]
    wall: bool
    m_eff: float
    closing_speed: float
    rebound: str  # "wall": -vz[0] / v; "pair": (vz[1] - vz[0]) / v; "top": vz[-1] / v


def wall_column(radius: float, density: float, speed: float, gap: float) -> Column:
    """A sphere of ``radius`` (m) falling at ``speed`` (m/s) on the wall, ``gap`` (m) above it."""
    return Column(
        radius=(radius,),
        z=(radius + gap,),
        vz=(-speed,),
        wall=True,
        m_eff=float(sphere_mass(radius, density)),
        closing_speed=speed,
        rebound="wall",
    )


def pair_column(radius_a: float, radius_b: float, density: float, speed: float, gap: float):
    """Sphere a (below) and b closing at ``speed`` (m/s) from ``gap`` (m), zero total momentum."""
    m_a, m_b = sphere_mass(radius_a, density), sphere_mass(radius_b, density)
    z_a = 0.0
    return Column(
        radius=(radius_a, radius_b),
        z=(z_a, z_a + radius_a + radius_b + gap),
        vz=(speed * m_b / (m_a + m_b), -speed * m_a / (m_a + m_b)),
        wall=False,
        m_eff=float(effective_mass(m_a, m_b)),
        closing_speed=speed,
        rebound="pair",
    )


def sandwich_column(
    radius_small: float, radius_large: float, density: float, speed: float, gap: float
) -> Column:
    """A small sphere resting on the wall, struck from above by a large one at ``speed``: a
    piece at the wall overrun by a whole particle (the bend's pieces option). ``m_eff`` is that
    of the two contacts in series under the large sphere, m_large / 2 (the small one's mass
    neglected), so that each overlap is about ``v sqrt(m*/k)``."""
    m_large = float(sphere_mass(radius_large, density))
    return Column(
        radius=(radius_small, radius_large),
        z=(radius_small, 2.0 * radius_small + radius_large + gap),
        vz=(0.0, -speed),
        wall=True,
        m_eff=0.5 * m_large,
        closing_speed=speed,
        rebound="top",
    )


@dataclass(frozen=True)
class ImpactOutcome:
    """What the copies of one impact gave (one value per copy unless said otherwise).

    ``restitution``: rebound over approach speed (read as the column's ``rebound`` says);
    ``largest_overlap``: over all copies and steps, in radii (of the smaller sphere of a pair;
    the engine's own ``largest_overlap``); ``passed_through``: the spheres' order along z
    changed (or, in a sandwich, the large sphere reached the wall at a step, all copies
    together); ``separated``: the contact
    had ended when the run stopped; ``finite``: the state stayed finite; ``stopped``: a guarded
    run was stopped by its overlap guard.
    """

    restitution: np.ndarray
    largest_overlap: float
    passed_through: np.ndarray
    separated: np.ndarray
    finite: bool
    stopped: bool = False


def impact_scene(
    settings: DemSceneSettings,
    *,
    restitution: float,
    time_step: float,
    wall: bool,
    width: float,
    length: float,
) -> Scene:
    """The study's scene (``dem.scene``: k_n, k_t, friction, damping ratio, skin) as a closed
    pipe of ``width`` and ``length`` (m) without gravity, restitution ``e`` for both contact
    kinds, a bottom wall if ``wall``."""
    return Scene.from_settings(
        settings,
        geometry="pipe",
        length=length,
        pipe_diameter=width,
        periodic=False,
        bottom_wall=wall,
        top_wall=False,
        restitution_pp=restitution,
        restitution_pw=restitution,
        time_step=time_step,
        gravity=(0.0, 0.0, 0.0),
    )


def run_column(
    settings: DemSceneSettings,
    column_of_gap,
    *,
    restitution: float,
    time_step: float,
    phases: np.ndarray,
    contact_time: float,
    overlap_limit: float | None = None,
) -> ImpactOutcome:
    """Run one copy of ``column_of_gap(gap)`` (a :class:`Column`) per phase in one unguarded
    scene. The measured contact begins ``3 + phase`` steps after the start; the run lasts until
    2.5 ``contact_time`` (s) later plus three steps.

    With ``overlap_limit`` the run is guarded instead, with that overlap limit: it may stop
    early (``stopped``), and the outcome describes the state where it stopped."""
    dt = time_step
    columns = [column_of_gap((3.0 + p) * dt * column_of_gap(0.0).closing_speed) for p in phases]
    first = columns[0]
    n_spheres = len(first.radius)
    r_max = max(first.radius)
    spacing = 4.0 * (2.0 * r_max + settings.skin)
    width = (len(columns) + 3) * spacing
    x = (np.arange(len(columns)) - 0.5 * (len(columns) - 1)) * spacing
    z0 = np.array([c.z for c in columns])
    lift = 2.0 * r_max + settings.skin - (0.0 if first.wall else z0.min())
    z0 = z0 + (0.0 if first.wall else lift)
    travel = first.closing_speed * (3.0 * contact_time + 10.0 * dt)
    length = float(z0.max() + r_max + travel + 4.0 * (2.0 * r_max + settings.skin))
    scene = impact_scene(
        settings,
        restitution=restitution,
        time_step=dt,
        wall=first.wall,
        width=width,
        length=length,
    )
    pos = np.zeros((len(columns) * n_spheres, 3))
    pos[:, 0] = np.repeat(x, n_spheres)
    pos[:, 2] = z0.ravel()
    vel = np.zeros_like(pos)
    vel[:, 2] = np.array([c.vz for c in columns]).ravel()
    radius = np.tile(np.array(first.radius), len(columns))
    state = new_state(scene, pos, vel, radius, settings.density)
    largest = np.zeros(1)
    n_steps = math.ceil(4.0 + phases.max() + 2.5 * contact_time / dt + 3.0)
    # in a sandwich the engine's impact log says whether the top sphere reached the wall
    log = ImpactLog() if first.rebound == "top" else None
    stopped = False
    if overlap_limit is None:
        advance(state, scene, n_steps=n_steps, impacts=log, largest_overlap=largest, unguarded=True)
    else:
        scene = dataclasses.replace(scene, overlap_limit=overlap_limit)
        try:
            advance(state, scene, n_steps=n_steps, impacts=log, largest_overlap=largest)
        except (SimulationError, TimeStepError):  # stopped by an overlap, or refused at once
            stopped = True
    z = state.position[:, 2].reshape(len(columns), n_spheres)
    vz = state.velocity[:, 2].reshape(len(columns), n_spheres)
    finite = bool(np.isfinite(state.position).all() and np.isfinite(state.velocity).all())
    v = first.closing_speed
    r = np.array(first.radius)
    if first.rebound == "wall":
        rebound = vz[:, 0] / v
        separated = z[:, 0] > r[0]
        passed = np.zeros(len(columns), bool)
    elif first.rebound == "pair":
        rebound = (vz[:, 1] - vz[:, 0]) / v
        separated = z[:, 1] - z[:, 0] > r.sum()
        passed = z[:, 1] < z[:, 0]
    else:
        rebound = vz[:, -1] / v
        separated = z[:, 1] - z[:, 0] > r.sum()
        struck = log.arrays()["particle"] % n_spheres == n_spheres - 1
        passed = (z[:, 1] < z[:, 0]) | bool(struck.any())
    return ImpactOutcome(
        restitution=rebound,
        largest_overlap=float(largest[0]),
        passed_through=passed,
        separated=separated,
        finite=finite,
        stopped=stopped,
    )
