"""Contact laws of the DEM (Eqs. 6-9 of Lim & Wang 2005), pure functions usable alone.

Normal force (Eqs. 6 and 8), along the unit vector ``n`` from a particle towards its contact::

    f_n = -(k_n delta + eta_n delta_dot) n

with ``delta`` the overlap and ``delta_dot`` its rate (the normal approach speed). Tangential force
(Eqs. 7 and 9)::

    f_t = -k_t xi - eta_t v_t

with ``xi`` the tangential spring displacement, integrated from the tangential relative velocity
of the contact points ``v_t`` (the rotation term of Eq. 9 included) for as long as the contact
lasts. Coulomb sliding (the rule under Eq. 9): when ``|f_t| > |f_cn| tan(phi) + c`` the tangential
force is set to that bound, against the slip, and the spring is reset to carry it. Here ``f_cn`` is
the spring (contact) part of the normal force, as in the paper; its time integral over a contact
equals the whole normal impulse, because the dashpot's integral ``eta_n [delta]`` vanishes between
touching and parting. So a contact that slides throughout transfers ``tan(phi)`` times the normal
impulse, the classical result (for a solid sphere the surface velocity changes by
``7/2 tan(phi) (1 + e) v_n``).

Damping from a coefficient of restitution ``e`` (linear spring-dashpot, the exact solution of the
damped oscillator, e.g. Ting & Corkum 1992; Schaefer, Dippel & Wolf 1996)::

    eta = 2 sqrt(m* k) |ln e| / sqrt(pi^2 + ln^2 e),  t_c = pi / sqrt(k/m* - gamma^2),
    gamma = eta / (2 m*)

Sub-step contact resolution. The kick-drift-kick integrator (see :mod:`attrition.dem.kernels`)
applies the force sampled at step ``n`` over the kick window ``[t_n - dt/2, t_n + dt/2]``. A
contact that begins or ends inside that window would otherwise be charged with a whole or no
window of dashpot force, a first-order error that, for ``e = 0.06`` at ``dt = t_c/50``, is 10 %
of the rebound speed. :func:`window_overlap` instead averages the force over the window along the
linearised overlap ``delta(t) = delta_n + delta_dot (t - t_n)``, counting only the part in contact:
the spring sees the mean overlap ``delta_eff`` and the dashpot the in-contact fraction ``w``. Away
from onset and separation (``|delta| >= |delta_dot| dt / 2``) this is the plain law exactly.

Choices (:class:`attrition.io.settings.DemContactSettings`, config ``dem.contact``; the defaults
are the paper's law above, which every study result uses). Other codes write the same linear law
with other details; each detail LIGGGHTS 3.8 (``pair_style gran model hooke/stiffness
tangential history``, ``fix nve/sphere``) does differently is a choice here, so that the two can
be compared with the same law (:mod:`attrition.dem.liggghts`):

* ``coulomb_normal``: the normal force of Coulomb's bound, ``elastic`` (``k_n delta``, Eq. 9's
  f_cn) or ``total`` (``|k_n delta + eta_n delta_dot|``, LIGGGHTS's ``xmu * fabs(Fn)``). The
  time integrals differ: near separation the total force turns attractive (the dashpot pulls),
  and its absolute value adds friction impulse that the elastic force does not.
* ``sliding_force``: what the bound caps, ``spring_and_dashpot`` (the whole of Eqs. 7 + 9; the
  spring reset so that spring and dashpot together carry the bound) or ``spring`` (LIGGGHTS: the
  spring force ``k_t |xi|`` is compared with the bound; sliding, the force is the spring force
  scaled to the bound, the dashpot dropped and the spring truncated to carry it alone; sticking,
  spring plus dashpot, uncapped).
* ``lever_arm``: the arm of the tangential force about the centre, ``radius`` (r) or
  ``less_half_overlap`` (``r - delta/2``, LIGGGHTS, for pairs and walls alike; also in the slip
  velocity).
* ``force_velocity``: the velocity the dashpots and the spring increment see, ``predicted`` (the
  step-point prediction of :mod:`attrition.dem.kernels`) or ``half_step`` (``v_{n+1/2}``, as
  velocity Verlet codes evaluate forces, LIGGGHTS among them).
* ``contact_onset``: ``resolved`` (:func:`window_overlap`) or ``step`` (a contact is on exactly
  when the overlap at the step is positive, as in LIGGGHTS).

The rest is the same in both: a tangential spring per contact (pairs and walls), projected into
the current tangent plane at every step, kept for as long as the contact lasts and zeroed when
it ends (for the pipe wall, one spring per particle: LIGGGHTS's primitive ``zcylinder`` wall
keeps one per particle too); no rolling resistance (LIGGGHTS's ``rolling_friction off``, its
default); the normal force may turn attractive near separation (``limitForce off``, its default).

All functions are Numba-compiled so that the kernels call the very same code; they also accept
plain Python floats.
"""

from __future__ import annotations

import math

import numba

from attrition.io.checks import positive
from attrition.io.settings import DemContactSettings

__all__ = [
    "CONTACT_CHOICES",
    "PAPER_CONTACT",
    "check_contact_choices",
    "contact_time",
    "damping_coefficient",
    "damping_from_restitution",
    "effective_mass",
    "normal_force",
    "restitution_damping_factor",
    "restitution_from_damping",
    "tangential_force",
    "window_overlap",
]


CONTACT_CHOICES: dict[str, tuple[str, ...]] = {
    "coulomb_normal": ("elastic", "total"),
    "sliding_force": ("spring_and_dashpot", "spring"),
    "lever_arm": ("radius", "less_half_overlap"),
    "force_velocity": ("predicted", "half_step"),
    "contact_onset": ("resolved", "step"),
}
"""Each choice of the contact law and its values, the paper's (the default) first."""

PAPER_CONTACT = DemContactSettings()
"""The paper's law (Eqs. 6-9 as this module's docstring writes them): every default."""


def check_contact_choices(choices: DemContactSettings) -> None:
    """Refuse a value of a contact choice that is not one of :data:`CONTACT_CHOICES`."""
    for name, allowed in CONTACT_CHOICES.items():
        value = getattr(choices, name)
        if value not in allowed:
            raise ValueError(
                f"dem.contact.{name} must be one of {', '.join(allowed)}; got {value!r}"
            )


@numba.njit(cache=True, inline="always")
def effective_mass(m_i, m_j):
    """Reduced mass ``m_i m_j / (m_i + m_j)`` (kg); ``m_j = inf`` (a wall) gives ``m_i``."""
    if math.isinf(m_j):
        return m_i
    return m_i * m_j / (m_i + m_j)


@numba.njit(cache=True)
def restitution_damping_factor(e):
    """``beta = |ln e| / sqrt(pi^2 + ln^2 e)``, so that ``eta = 2 beta sqrt(m* k)``; e in (0, 1]."""
    log_e = math.log(e)
    return abs(log_e) / math.sqrt(math.pi**2 + log_e**2)


@numba.njit(cache=True, inline="always")
def damping_coefficient(beta, m_eff, k):
    """Normal dashpot coefficient ``eta = 2 beta sqrt(m* k)`` (kg/s)."""
    return 2.0 * beta * math.sqrt(m_eff * k)


def damping_from_restitution(e: float, m_eff: float, k: float) -> float:
    """Dashpot coefficient eta (kg/s) of a linear spring ``k`` (N/m) that gives restitution ``e``.

    ``eta = 2 sqrt(m* k) |ln e| / sqrt(pi^2 + ln^2 e)``, ``m*`` the reduced mass (kg).
    """
    if not 0.0 < e <= 1.0:
        raise ValueError(f"coefficient of restitution e must be in (0, 1], got {e!r}")
    positive("effective mass m_eff", m_eff, units="kg")
    positive("spring stiffness k", k, units="N/m")
    return damping_coefficient(restitution_damping_factor(e), m_eff, k)


def contact_time(k: float, m_eff: float, eta: float = 0.0) -> float:
    """Duration of a linear spring-dashpot contact, ``t_c = pi / sqrt(k/m* - gamma^2)`` (s).

    ``gamma = eta / (2 m*)``; an overdamped contact (``gamma^2 >= k/m*``) is refused.
    """
    positive("spring stiffness k", k, units="N/m")
    positive("effective mass m_eff", m_eff, units="kg")
    gamma = eta / (2.0 * m_eff)
    omega2 = k / m_eff - gamma**2
    if not omega2 > 0.0:
        raise ValueError(
            f"contact is overdamped (eta = {eta!r} kg/s >= 2 sqrt(m* k) = "
            f"{2.0 * math.sqrt(m_eff * k)!r} kg/s): no contact time"
        )
    return math.pi / math.sqrt(omega2)


def restitution_from_damping(eta: float, m_eff: float, k: float) -> float:
    """Inverse of :func:`damping_from_restitution`: ``e = exp(-gamma t_c)``."""
    return math.exp(-eta / (2.0 * m_eff) * contact_time(k, m_eff, eta))


@numba.njit(cache=True, inline="always")
def window_overlap(delta, delta_dot, dt):
    """Mean overlap ``delta_eff`` (m) and in-contact fraction ``w`` over one kick window.

    Along ``delta(t) = delta + delta_dot (t - t_n)``, ``t`` in ``[t_n - dt/2, t_n + dt/2]``, only
    ``delta(t) > 0`` counting. Exact for that line; equals ``(delta, 1)`` when the whole window is
    in contact and ``(0, 0)`` when none of it is.
    """
    half = 0.5 * abs(delta_dot) * dt
    if delta >= half and delta > 0.0:
        return delta, 1.0
    if delta <= -half:
        return 0.0, 0.0
    s = delta + half
    return s * s / (4.0 * half), s / (2.0 * half)


@numba.njit(cache=True, inline="always")
def normal_force(delta_eff, w, delta_dot, k_n, eta_n):
    """Magnitude of Eqs. 6 + 8 along ``-n`` (N, positive = repulsive): ``k delta + eta delta'``."""
    return k_n * delta_eff + eta_n * delta_dot * w


@numba.njit(cache=True, inline="always")
def tangential_force(xi, v_t, w, coulomb_normal, k_t, eta_t, tan_phi, cohesion, spring_only):
    """Eqs. 7 + 9 with Coulomb sliding, for one component triple (all float tuples of 3).

    ``xi`` is the spring displacement already advanced to this step, ``v_t`` the tangential
    relative velocity of the contact points (m/s), ``coulomb_normal`` the normal force of the
    bound (N; ``k_n delta_eff`` in the paper's law, see ``dem.contact.coulomb_normal``).
    ``spring_only`` (``dem.contact.sliding_force = spring``) compares the spring force alone with
    the bound and drops the dashpot while sliding. Returns ``(f_t, xi_new, sliding)``, with
    ``f_t`` the force on the particle (N).
    """
    bound = tan_phi * abs(coulomb_normal) + cohesion * w
    if spring_only:
        sx = -k_t * xi[0]
        sy = -k_t * xi[1]
        sz = -k_t * xi[2]
        s2 = sx * sx + sy * sy + sz * sz
        if s2 > bound * bound:
            scale = bound / math.sqrt(s2)
            return (
                (sx * scale, sy * scale, sz * scale),
                (xi[0] * scale, xi[1] * scale, xi[2] * scale),
                True,
            )
        damped = (sx - eta_t * v_t[0] * w, sy - eta_t * v_t[1] * w, sz - eta_t * v_t[2] * w)
        return damped, xi, False
    fx = -k_t * xi[0] - eta_t * v_t[0] * w
    fy = -k_t * xi[1] - eta_t * v_t[1] * w
    fz = -k_t * xi[2] - eta_t * v_t[2] * w
    f2 = fx * fx + fy * fy + fz * fz
    if f2 > bound * bound:
        scale = bound / math.sqrt(f2)
        fx *= scale
        fy *= scale
        fz *= scale
        inv_k = 1.0 / k_t
        xi_new = (
            -(fx + eta_t * v_t[0] * w) * inv_k,
            -(fy + eta_t * v_t[1] * w) * inv_k,
            -(fz + eta_t * v_t[2] * w) * inv_k,
        )
        return (fx, fy, fz), xi_new, True
    return (fx, fy, fz), xi, False
