"""The Hertz-Mindlin contact law, beside the paper's linear springs (``dem.contact.law: hertz``).

Normal force (Hertz 1882), with the overlap ``delta``, the effective radius ``R*`` (``r_i r_j /
(r_i + r_j)`` for a pair, the particle's ``r`` at a wall) and the effective modulus ``E*``::

    f_n = 4/3 E* sqrt(R*) delta^{3/2} + eta_n delta_dot,

tangential stiffness (Mindlin 1949, no micro-slip: the incremental no-slip stiffness) and the
dashpots of Tsuji et al. (1992) in the form LIGGGHTS 3.8's ``model hertz tangential history``
writes them::

    S_n = 2 E* sqrt(R* delta),  k_t = S_t = 8 G* sqrt(R* delta),
    eta_n = 2 sqrt(5/6) beta sqrt(S_n m*),  eta_t = 2 sqrt(5/6) beta sqrt(S_t m*),
    beta = |ln e| / sqrt(ln^2 e + pi^2).

The dashpot grows as ``delta^{1/4}``, so the restitution does not depend on the impact speed;
with this ``beta`` the continuous contact gives back the requested ``e`` exactly (measured:
the damped Hertz oscillator solved to a relative tolerance of 1e-13 returns e = 0.06, 0.3,
0.5, 0.9 to 1e-12, ``tests/dem/test_hertz.py``). So the one material table (``dem.materials``)
and one ``e`` serve this engine and LIGGGHTS alike; the discrete error is the integrator's.
The tangential spring is the same incremental history as the linear law's (Eqs. 7 and 9 with
the stiffness and dashpot above at the current overlap), capped by Coulomb's rule.

Two bodies of one material (the particles, and the wall, which is of the particles' material as
the paper gives one stiffness for both contacts): ``E* = E / (2 (1 - nu^2))``, ``G* = E /
(4 (2 - nu)(1 + nu))``. Real moduli make contacts short; DEM codes lower ``E`` by a stated
factor (``dem.contact.hertz.modulus_reduction``), which lengthens the contact time as
``reduction^{2/5}``.

Contact time (undamped, head-on at speed ``v``; the exact constant of Hertz's integral,
``(4/5) B(2/5, 1/2) (15/16)^{2/5} = 2.868``)::

    t_H = 2.868 (m*^2 / (R* E*^2 v))^{1/5}.

The time-step guard (:func:`attrition.dem.scene.time_step_limit`) takes ``t_H`` at the scene's
``design_impact_speed``, not the Rayleigh time that LIGGGHTS and EDEM report
(:func:`rayleigh_time`). The Rayleigh time is the transit of a surface wave across the sphere,
which a rigid-sphere DEM does not resolve, and it does not change with the impact speed; what the
integrator must resolve is the contact itself, and the fastest impact is the shortest and stiffest
(``k`` at its largest overlap). Slower impacts and resting contacts, at smaller overlaps, are
softer and so resolved the better.

Sub-step onset (``contact_onset: resolved``): as for the linear law
(:func:`attrition.dem.contact.window_overlap`), the force is averaged over the kick window
along the linearised overlap. Where only part of the window is in contact (the overlap climbs
from 0 to ``s``), the means of ``delta^{3/2}`` and ``delta^{1/4}`` over the window are
``w 2/5 s^{3/2}`` and ``w 4/5 s^{1/4}`` (``w`` the in-contact fraction), exact for that line.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba

from attrition.dem.contact import restitution_damping_factor, window_overlap
from attrition.io.checks import positive
from attrition.io.settings import HertzSettings, MaterialSettings

__all__ = [
    "HERTZ_TIME_FACTOR",
    "HertzMaterial",
    "effective_modulus",
    "effective_shear_modulus",
    "elastic_energy",
    "hertz_contact_time",
    "hertz_damping_factor",
    "hertz_forces",
    "hertz_material",
    "hertz_max_overlap",
    "hertz_window",
    "rayleigh_time",
]

HERTZ_TIME_FACTOR = 0.8 * math.gamma(0.4) * math.gamma(0.5) / math.gamma(0.9) * (15.0 / 16.0) ** 0.4
"""``(4/5) B(2/5, 1/2) (15/16)^{2/5}`` = 2.868: ``t_H = factor (m*^2 / (R* E*^2 v))^{1/5}``."""


@dataclass(frozen=True)
class HertzMaterial:
    """The material of a Hertz-Mindlin scene as the kernels use it.

    Attributes:
        name: the ``dem.materials`` entry.
        young_modulus: Pa, the modulus the contacts use (the material's over ``reduction``).
        poisson_ratio: in (-1, 0.5).
        reduction: the factor the material's modulus was lowered by (>= 1; 1: the real one).
        design_impact_speed: m/s, the fastest impact the time step resolves.
    """

    name: str
    young_modulus: float
    poisson_ratio: float
    reduction: float
    design_impact_speed: float

    def __post_init__(self) -> None:
        positive("dem.contact.hertz: young_modulus", self.young_modulus, units="Pa")
        if not (math.isfinite(self.poisson_ratio) and -1.0 < self.poisson_ratio < 0.5):
            raise ValueError(
                f"dem.materials {self.name!r}: poisson_ratio must be in (-1, 0.5), got "
                f"{self.poisson_ratio!r}"
            )
        if not (math.isfinite(self.reduction) and self.reduction >= 1.0):
            raise ValueError(
                "dem.contact.hertz.modulus_reduction must be a finite number >= 1 (the factor "
                f"the modulus is lowered by), got {self.reduction!r}"
            )
        positive("dem.contact.hertz.design_impact_speed", self.design_impact_speed, units="m/s")

    @property
    def effective_modulus(self) -> float:
        """E* of two bodies of this material (Pa)."""
        return effective_modulus(self.young_modulus, self.poisson_ratio)

    @property
    def effective_shear_modulus(self) -> float:
        """G* of two bodies of this material (Pa)."""
        return effective_shear_modulus(self.young_modulus, self.poisson_ratio)


def hertz_material(
    hertz: HertzSettings | None, materials: tuple[MaterialSettings, ...] | None
) -> HertzMaterial:
    """The material ``hertz.material`` names in ``materials`` (``dem.materials``), its modulus
    lowered by ``hertz.modulus_reduction``; ValueError naming the key when it is missing."""
    if hertz is None:
        raise ValueError("dem.contact.law = 'hertz' needs dem.contact.hertz (material, ...)")
    by_name = {m.name: m for m in materials or ()}
    if hertz.material not in by_name:
        known = ", ".join(sorted(by_name)) or "none"
        raise ValueError(
            f"dem.contact.hertz.material = {hertz.material!r} is not in dem.materials "
            f"(known: {known})"
        )
    material = by_name[hertz.material]
    positive(f"dem.materials {material.name!r}: young_modulus", material.young_modulus, units="Pa")
    positive("dem.contact.hertz.modulus_reduction", hertz.modulus_reduction)
    return HertzMaterial(
        name=material.name,
        young_modulus=material.young_modulus / hertz.modulus_reduction,
        poisson_ratio=material.poisson_ratio,
        reduction=hertz.modulus_reduction,
        design_impact_speed=hertz.design_impact_speed,
    )


def effective_modulus(young: float, poisson: float) -> float:
    """``E* = E / (2 (1 - nu^2))`` (Pa) of two bodies of one material."""
    return young / (2.0 * (1.0 - poisson * poisson))


def effective_shear_modulus(young: float, poisson: float) -> float:
    """``G* = E / (4 (2 - nu)(1 + nu))`` (Pa) of two bodies of one material."""
    return young / (4.0 * (2.0 - poisson) * (1.0 + poisson))


def hertz_damping_factor(e: float) -> float:
    """``sqrt(5/6) |ln e| / sqrt(ln^2 e + pi^2)``: ``eta = 2 factor sqrt(S m*)``; e in (0, 1]."""
    return math.sqrt(5.0 / 6.0) * restitution_damping_factor(e)


def hertz_contact_time(m_eff: float, r_eff: float, e_star: float, speed: float) -> float:
    """Undamped Hertz contact time (s) of a head-on impact at ``speed`` (m/s), reduced mass
    ``m_eff`` (kg), effective radius ``r_eff`` (m) and modulus ``e_star`` (Pa)."""
    positive("effective mass m_eff", m_eff, units="kg")
    positive("effective radius r_eff", r_eff, units="m")
    positive("effective modulus E*", e_star, units="Pa")
    positive("impact speed", speed, units="m/s")
    return HERTZ_TIME_FACTOR * (m_eff**2 / (r_eff * e_star**2 * speed)) ** 0.2


def hertz_max_overlap(m_eff: float, r_eff: float, e_star: float, speed: float) -> float:
    """Largest overlap (m) of an undamped head-on impact at ``speed`` (m/s):
    ``(15 m* v^2 / (16 E* sqrt(R*)))^{2/5}``."""
    return (15.0 * m_eff * speed**2 / (16.0 * e_star * math.sqrt(r_eff))) ** 0.4


def rayleigh_time(radius: float, density: float, young: float, poisson: float) -> float:
    """Rayleigh time ``pi r sqrt(rho / G) / (0.1631 nu + 0.8766)`` (s), ``G = E / (2 (1 + nu))``,
    as LIGGGHTS and EDEM report it (for comparison; the guard uses :func:`hertz_contact_time`)."""
    shear = young / (2.0 * (1.0 + poisson))
    return math.pi * radius * math.sqrt(density / shear) / (0.1631 * poisson + 0.8766)


def elastic_energy(delta: float, r_eff: float, e_star: float) -> float:
    """Energy (J) stored in a Hertz contact at overlap ``delta`` (m):
    ``8/15 E* sqrt(R*) delta^{5/2}``."""
    return 8.0 / 15.0 * e_star * math.sqrt(r_eff) * max(delta, 0.0) ** 2.5


@numba.njit(cache=True, inline="always")
def hertz_window(delta, delta_dot, dt):
    """``(delta_eff, w, m32, m14)`` over one kick window: the mean overlap and in-contact
    fraction of :func:`attrition.dem.contact.window_overlap`, and the window means of
    ``delta^{3/2}`` and ``delta^{1/4}`` along the same line (0 outside contact)."""
    de, w = window_overlap(delta, delta_dot, dt)
    if w == 0.0:
        return 0.0, 0.0, 0.0, 0.0
    if w == 1.0:
        root = math.sqrt(de)
        return de, w, de * root, math.sqrt(root)
    s = 2.0 * de / w
    root = math.sqrt(s)
    return de, w, 0.4 * w * s * root, 0.8 * w * math.sqrt(root)


@numba.njit(cache=True, inline="always")
def hertz_forces(de, w, m32, m14, rate, r_eff, m_eff, e_star, g_star, beta):
    """The Hertz-Mindlin contact at one step, from :func:`hertz_window`'s means.

    Returns ``(f_n, f_elastic, k_t, eta_t)``: the normal force (N, positive repulsive), its
    elastic part (N), and the tangential stiffness (N/m) and dashpot (kg/s) at the mean overlap
    in contact ``de / w``; ``beta`` is :func:`hertz_damping_factor` of the contact's ``e``.
    """
    sr = math.sqrt(r_eff)
    elastic = 4.0 / 3.0 * e_star * sr * m32
    eta_unit = 2.0 * beta * math.sqrt(2.0 * e_star * sr * m_eff)
    fn = elastic + eta_unit * m14 * rate
    k_t = 8.0 * g_star * sr * math.sqrt(de / w)
    eta_t = 2.0 * beta * math.sqrt(k_t * m_eff)
    return fn, elastic, k_t, eta_t
