"""Single-collision set-ups with known answers, shared by the tests and the benchmark.

* :func:`head_on_impact`: a sphere against the bottom wall, or two equal spheres, closing at
  ``speed``; the coefficient of restitution and contact duration of a linear spring-dashpot are
  known exactly (:mod:`attrition.dem.contact`).
* :func:`oblique_impact`: a sphere striking the wall obliquely; in the sliding regime the
  surface velocity changes by ``7/2 tan(phi) (1 + e) v_n``.
* :func:`damped_contact_error`: integrator error at ``t_c / 2`` into a contact against the
  exact damped-oscillator solution, for the convergence order.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from attrition.dem import spheres
from attrition.dem.contact import contact_time, damping_from_restitution
from attrition.dem.engine import advance
from attrition.dem.hertz import HertzMaterial, hertz_contact_time
from attrition.dem.scene import Scene, new_state
from attrition.io.settings import DemContactSettings, HertzSettings

__all__ = ["ImpactResult", "damped_contact_error", "head_on_impact", "oblique_impact"]

RADIUS = 1.4e-3
DENSITY = 1000.0


def sphere_mass(radius: float = RADIUS, density: float = DENSITY) -> float:
    """Mass (kg) of the test sphere (:func:`attrition.dem.spheres.sphere_mass`)."""
    return spheres.sphere_mass(radius, density)


@dataclass
class ImpactResult:
    restitution: float  # measured
    duration: float  # s, measured contact duration (interpolated)
    contact_time: float  # s, analytic t_c
    time_step: float  # s
    tangential_surface_change: float = math.nan  # m/s, change of the contact point's velocity
    max_friction_ratio: float = math.nan  # max over the contact of |f_t| / (tan(phi) k_n delta)


def _law(material: HertzMaterial | None) -> dict:
    """The Scene fields of the linear springs (None) or of the Hertz law of ``material``."""
    if material is None:
        return {}
    hertz = HertzSettings(material.name, material.reduction, material.design_impact_speed)
    return {"contact": DemContactSettings(law="hertz", hertz=hertz), "material": material}


def _wall_scene(
    dt: float, e: float, k: float, friction: float = 0.0, material: HertzMaterial | None = None
) -> Scene:
    return Scene(
        geometry="pipe", length=0.05, pipe_diameter=0.04, periodic=False, bottom_wall=True,
        stiffness_normal=k, stiffness_tangential=2.0 / 7.0 * k, friction=friction,
        restitution_pp=e, restitution_pw=e, time_step=dt, gravity=(0.0, 0.0, 0.0),
        skin=RADIUS, **_law(material),
    )  # fmt: skip


def _crossings(times: np.ndarray, gap: np.ndarray) -> float:
    """Duration for which ``gap < 0``, with linear interpolation of both crossings."""
    inside = np.flatnonzero(gap < 0)
    if inside.size == 0:
        return 0.0
    a, b = inside[0], inside[-1]
    t_on = times[a - 1] + (times[a] - times[a - 1]) * gap[a - 1] / (gap[a - 1] - gap[a])
    t_off = times[b] + (times[b + 1] - times[b]) * gap[b] / (gap[b] - gap[b + 1])
    return float(t_off - t_on)


def head_on_impact(
    e: float,
    *,
    dt_fraction: float = 1.0 / 50.0,
    wall: bool,
    k: float = 1000.0,
    speed: float = 1.0,
    phase: float = 0.37,
    seam: bool = False,
    material: HertzMaterial | None = None,
    time_step: float | None = None,
) -> ImpactResult:
    """Head-on impact at closing ``speed`` (m/s), ``dt = dt_fraction * t_c`` (or ``time_step``,
    s); contact begins ``phase`` of a step after a step point. ``seam`` (pair only) puts the
    contact across the periodic boundary of a box. With a ``material`` the contact is the Hertz
    law's (:mod:`attrition.dem.hertz`) and ``t_c`` its undamped contact time at ``speed``."""
    m = sphere_mass()
    m_eff = m if wall else 0.5 * m
    r = RADIUS
    if material is None:
        eta = damping_from_restitution(e, m_eff, k)
        t_c = contact_time(k, m_eff, eta)
    else:
        r_eff = r if wall else 0.5 * r
        t_c = hertz_contact_time(m_eff, r_eff, material.effective_modulus, speed)
    dt = t_c * dt_fraction if time_step is None else time_step
    lead = (3.0 + phase) * dt * speed
    if wall:
        scene = _wall_scene(dt, e, k, material=material)
        pos = np.array([[0.0, 0.0, r + lead]])
        vel = np.array([[0.0, 0.0, -speed]])
    else:
        scene = Scene(
            geometry="box", length=0.03, box_width=0.03, stiffness_normal=k, friction=0.0,
            restitution_pp=e, restitution_pw=e, time_step=dt, gravity=(0.0, 0.0, 0.0), skin=r,
            **_law(material),
        )  # fmt: skip
        zc = 0.0 if seam else 0.015
        z = np.array([zc - r - lead / 2, zc + r + lead / 2]) % 0.03
        pos = np.array([[0.015, 0.015, z[0]], [0.015, 0.015, z[1]]])
        vel = np.array([[0.0, 0.0, 0.5 * speed], [0.0, 0.0, -0.5 * speed]])
    state = new_state(scene, pos, vel, np.full(len(pos), r), DENSITY)
    # a damped Hertz contact outlasts the undamped t_c (by 60 % at e = 0.06)
    n_steps = math.ceil(3.0 + phase + (1.5 if material is None else 2.5) * t_c / dt + 3.0)
    times = [state.time]
    gaps = [_gap(state, wall, scene)]
    for _ in range(n_steps):
        advance(state, scene, n_steps=1)
        times.append(state.time)
        gaps.append(_gap(state, wall, scene))
    if wall:
        e_measured = state.velocity[0, 2] / speed
    else:
        e_measured = (state.velocity[1, 2] - state.velocity[0, 2]) / speed
    duration = _crossings(np.array(times), np.array(gaps))
    return ImpactResult(e_measured, duration, t_c, dt)


def _gap(state, wall: bool, scene: Scene) -> float:
    if wall:
        return float(state.position[0, 2] - state.radius[0])
    dz = state.position[1, 2] - state.position[0, 2]
    dz -= scene.length * round(dz / scene.length)
    return float(abs(dz) - 2.0 * state.radius[0])


def oblique_impact(
    e: float,
    *,
    friction: float,
    normal_speed: float,
    tangential_speed: float,
    dt_fraction: float = 1.0 / 50.0,
    k: float = 1000.0,
) -> ImpactResult:
    """A non-rotating sphere strikes the bottom wall with velocity ``(v_t, 0, -v_n)``."""
    m = sphere_mass()
    eta = damping_from_restitution(e, m, k)
    t_c = contact_time(k, m, eta)
    dt = t_c * dt_fraction
    r = RADIUS
    scene = _wall_scene(dt, e, k, friction=friction)
    lead = 3.37 * dt * normal_speed
    pos = np.array([[0.0, 0.0, r + lead]])
    vel = np.array([[tangential_speed, 0.0, -normal_speed]])
    state = new_state(scene, pos, vel, np.array([r]), DENSITY)

    def surface() -> float:  # x-velocity of the contact point, v + omega x (-r z)
        return float(state.velocity[0, 0] - r * state.angular_velocity[0, 1])

    u0 = surface()
    ratio = 0.0
    n_steps = math.ceil(3.37 + 1.5 * t_c / dt + 3.0)
    times = [state.time]
    gaps = [_gap(state, True, scene)]
    for _ in range(n_steps):
        advance(state, scene, n_steps=1)
        delta = r - state.position[0, 2]
        # well inside the contact (away from the sub-step onset and separation windows)
        if delta > 2.0 * abs(state.velocity[0, 2]) * dt:
            f_t = abs(m * state.acceleration[0, 0])
            ratio = max(ratio, f_t / (friction * k * delta))
        times.append(state.time)
        gaps.append(_gap(state, True, scene))
    e_measured = state.velocity[0, 2] / normal_speed
    return ImpactResult(
        e_measured, _crossings(np.array(times), np.array(gaps)), t_c, dt,
        tangential_surface_change=u0 - surface(), max_friction_ratio=ratio,
    )  # fmt: skip


def damped_contact_error(e: float, n_per_contact: int, k: float = 1000.0) -> tuple[float, float]:
    """Position and velocity errors at ``t_c / 2`` into a wall contact (the contact begins
    exactly at a step point), against ``delta(t) = v0/omega exp(-gamma t) sin(omega t)``."""
    if n_per_contact % 2:
        raise ValueError(f"n_per_contact must be even, got {n_per_contact!r}")
    m = sphere_mass()
    eta = damping_from_restitution(e, m, k)
    t_c = contact_time(k, m, eta)
    dt = t_c / n_per_contact
    v0 = 1.0
    r = RADIUS
    scene = _wall_scene(dt, e, k)
    lead_steps = 4
    pos = np.array([[0.0, 0.0, r + lead_steps * dt * v0]])
    state = new_state(scene, pos, np.array([[0.0, 0.0, -v0]]), np.array([r]), DENSITY)
    advance(state, scene, n_steps=lead_steps + n_per_contact // 2)
    gamma = eta / (2.0 * m)
    omega = math.pi / t_c
    t = t_c / 2.0
    delta = v0 / omega * math.exp(-gamma * t) * math.sin(omega * t)
    decay = v0 * math.exp(-gamma * t)
    delta_dot = decay * (math.cos(omega * t) - gamma / omega * math.sin(omega * t))
    z_exact = r - delta
    vz_exact = -delta_dot
    return abs(state.position[0, 2] - z_exact), abs(state.velocity[0, 2] - vz_exact)
