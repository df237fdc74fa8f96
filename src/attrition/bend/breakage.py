"""Ghadiri's attrition model as the paper simplifies it (Eqs. 17-20), over arrays of impacts.

An impact of speed ``v_s`` (the normal approach speed at first contact) on a particle of diameter
``d_so`` and density ``rho_s`` does, with the paper's thresholds (Lim & Wang 2005, after Han,
Levy & Kalman 2003):

* ``v_s < 4 m/s``: nothing;
* ``4 <= v_s < 13 m/s``: **chipping**. One chip of diameter (Eq. 19)
  ``d_s = (c rho_s v_s^2 d_so^4)^(1/3)`` leaves the mother, which shrinks so that mass is
  conserved (mother volume after = volume before - chip volume);
* ``v_s >= 13 m/s``: **fragmentation**. The mother breaks into pieces of diameter (Eq. 20)
  ``d_s = d_so (c rho_s v_s^2 d_so)^(1/2)``: ``floor((d_so/d_s)^3)`` whole pieces of that size and
  one remainder piece holding the rest of the mass (its diameter is recorded), so mass is
  conserved exactly.

Eqs. 17-18 are the general forms; with ``alpha_f H / K_c^2 = 2e-4 s^2/kg`` in Eq. 17 and
``zeta' = 1``, ``lambda' H / K_c^2 = 2e-4 s^2/kg`` in Eq. 18 they become Eqs. 19-20 with the
single coefficient ``c = 2e-4 s^2/kg``, which is what is implemented. Where a formula would give
a piece at least as large as its mother (very fast impacts or very small mothers), the whole
mother counts as attrited into one piece of its own size, and ``capped`` says so.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Final

import numpy as np
from numpy.typing import ArrayLike, NDArray

from attrition.io.checks import positive, positive_array

__all__ = [
    "CHIP",
    "FRAGMENT",
    "NONE",
    "GhadiriParameters",
    "ImpactOutcome",
    "breakage_mode",
    "chip_diameter",
    "fragment_diameter",
    "impact_outcome",
    "sphere_mass",
]

NONE: Final = 0
CHIP: Final = 1
FRAGMENT: Final = 2
MODE_NAMES: Final = {NONE: "none", CHIP: "chipping", FRAGMENT: "fragmentation"}


@dataclass(frozen=True)
class GhadiriParameters:
    """Thresholds and coefficient of Eqs. 19-20 (SI units).

    chipping_speed : impact speed at and above which chipping occurs, m/s (paper: 4).
    fragmentation_speed : impact speed at and above which the particle fragments, m/s (13).
    coefficient : c of Eqs. 19-20, s^2/kg (paper: 2e-4, "arbitrary but reasonable values").
    """

    chipping_speed: float = 4.0
    fragmentation_speed: float = 13.0
    coefficient: float = 2e-4

    def __post_init__(self) -> None:
        for name in ("chipping_speed", "fragmentation_speed", "coefficient"):
            positive(name, getattr(self, name))
        if self.fragmentation_speed <= self.chipping_speed:
            raise ValueError(
                f"fragmentation_speed ({self.fragmentation_speed!r}) must exceed "
                f"chipping_speed ({self.chipping_speed!r})"
            )


def sphere_mass(diameter: ArrayLike, density: ArrayLike) -> NDArray[np.float64]:
    """Mass of a sphere, kg, from its diameter (m) and density (kg/m^3), as Eqs. 19-20 speak.

    Not :func:`attrition.dem.spheres.sphere_mass` (from the radius): the two products round
    differently in the last bit, and the pieces' masses set the mothers' radii in a chaotic
    flow, so each path keeps the form its results were made with."""
    return np.pi / 6.0 * np.asarray(density, dtype=float) * np.asarray(diameter, dtype=float) ** 3


def chip_diameter(
    density: ArrayLike, speed: ArrayLike, diameter: ArrayLike, coefficient: float = 2e-4
) -> NDArray[np.float64]:
    """Eq. 19: chip diameter d_s = (c rho_s v_s^2 d_so^4)^(1/3), m."""
    rho = positive_array("density", density)
    v = positive_array("speed", speed, allow_zero=True)
    d = positive_array("diameter", diameter)
    return np.cbrt(coefficient * rho * v**2 * d**4)  # Eq. 19


def fragment_diameter(
    density: ArrayLike, speed: ArrayLike, diameter: ArrayLike, coefficient: float = 2e-4
) -> NDArray[np.float64]:
    """Eq. 20: 2 ln(d_s / d_so) = ln(c rho_s v_s^2 d_so), i.e. d_s = d_so sqrt(c rho_s v_s^2 d_so).

    Diameter in m."""
    rho = positive_array("density", density)
    v = positive_array("speed", speed, allow_zero=True)
    d = positive_array("diameter", diameter)
    return d * np.sqrt(coefficient * rho * v**2 * d)  # Eq. 20


def breakage_mode(speed: ArrayLike, parameters: GhadiriParameters) -> NDArray[np.int8]:
    """NONE below the chipping speed, CHIP up to the fragmentation speed, FRAGMENT above."""
    v = positive_array("speed", speed, allow_zero=True)
    mode = np.full(v.shape, NONE, dtype=np.int8)
    mode[v >= parameters.chipping_speed] = CHIP
    mode[v >= parameters.fragmentation_speed] = FRAGMENT
    return mode


@dataclass(frozen=True)
class ImpactOutcome:
    """What a set of impacts does; every array has one entry per impact.

    mode : NONE, CHIP or FRAGMENT.
    mother_diameter : diameter of the mother after the impact, m (0 when it fragmented).
    piece_diameter : diameter of each whole chip or fragment, m (0 for NONE).
    piece_count : number of whole pieces of ``piece_diameter`` (1 for a chip).
    remainder_diameter : diameter of the one remainder fragment, m (0 if none).
    attrited_mass : mass leaving the mother as chips and fragments, kg.
    capped : the formula gave a piece at least as large as the mother (see module docstring).
    """

    mode: NDArray[np.int8]
    mother_diameter: NDArray[np.float64]
    piece_diameter: NDArray[np.float64]
    piece_count: NDArray[np.int64]
    remainder_diameter: NDArray[np.float64]
    attrited_mass: NDArray[np.float64]
    capped: NDArray[np.bool_]


def impact_outcome(
    diameter: ArrayLike, density: ArrayLike, speed: ArrayLike, parameters: GhadiriParameters
) -> ImpactOutcome:
    """Apply Eqs. 19-20 to impacts of particles of ``diameter`` (m) and ``density`` (kg/m^3) at
    ``speed`` (m/s, the normal approach speed). Mass is conserved: for each impact, the mother's
    mass before equals her mass after plus the ``attrited_mass`` of the pieces."""
    d, rho, v = np.broadcast_arrays(
        positive_array("diameter", diameter),
        positive_array("density", density),
        positive_array("speed", speed, allow_zero=True),
    )
    mode = breakage_mode(v, parameters)
    c = parameters.coefficient
    piece = np.zeros(d.shape)
    count = np.zeros(d.shape, dtype=np.int64)
    mother = d.copy()
    remainder = np.zeros(d.shape)
    capped = np.zeros(d.shape, dtype=bool)

    chips = mode == CHIP
    if chips.any():
        chip = chip_diameter(rho[chips], v[chips], d[chips], c)
        too_big = chip >= d[chips]
        chip = np.where(too_big, d[chips], chip)
        piece[chips] = chip
        count[chips] = 1
        # the mother keeps the rest of the volume: d_after^3 = d^3 - d_s^3
        mother[chips] = np.cbrt(np.maximum(d[chips] ** 3 - chip**3, 0.0))
        capped[chips] = too_big

    fragments = mode == FRAGMENT
    if fragments.any():
        size = fragment_diameter(rho[fragments], v[fragments], d[fragments], c)
        too_big = size >= d[fragments]
        size = np.where(too_big, d[fragments], size)
        whole = np.floor((d[fragments] / size) ** 3).astype(np.int64)
        left_volume = np.maximum(d[fragments] ** 3 - whole * size**3, 0.0)
        piece[fragments] = size
        count[fragments] = whole
        remainder[fragments] = np.cbrt(left_volume)
        mother[fragments] = 0.0
        capped[fragments] = too_big

    attrited = sphere_mass(d, rho) - sphere_mass(mother, rho)
    return ImpactOutcome(
        mode=mode,
        mother_diameter=mother,
        piece_diameter=piece,
        piece_count=count,
        remainder_diameter=remainder,
        attrited_mass=attrited,
        capped=capped,
    )
