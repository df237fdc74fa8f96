"""Solid spheres: volume, mass and moment of inertia (SI units), the one place these formulas live.

Both are written in the exact floating-point form the DEM has always used (``density * 4.0 /
3.0 * math.pi * radius**3``, ``0.4 * mass * radius**2``, evaluated left to right): the DEM is
chaotic, and another order of the same product (say ``math.pi / 6.0 * density * d**3``) would
change a last bit of a mass and so every later number of a run.

They take floats or NumPy arrays (of radii, masses) and are also callable from Numba-compiled
code (:func:`numba.extending.register_jitable`). Called from Python they run as plain NumPy, the
form every simulation path uses; compiled, ``radius**3`` becomes Numba's integer power, which
need not round like NumPy's ``pow`` in the last bit.
"""

from __future__ import annotations

import math

from numba.extending import register_jitable

__all__ = ["sphere_inertia", "sphere_mass", "sphere_volume"]


@register_jitable
def sphere_mass(radius, density):
    """Mass (kg) of a solid sphere of ``radius`` (m) and ``density`` (kg/m^3)."""
    return density * 4.0 / 3.0 * math.pi * radius**3


@register_jitable
def sphere_volume(radius):
    """Volume (m^3) of a sphere of ``radius`` (m), ``4/3 pi r^3`` (the form the porosity and the
    flow diagnostics of the coupled runs have always used)."""
    return 4.0 / 3.0 * math.pi * radius**3


@register_jitable
def sphere_inertia(mass, radius):
    """Moment of inertia (kg m^2) of a solid sphere of ``mass`` (kg) and ``radius`` (m),
    ``2/5 m r^2``."""
    return 0.4 * mass * radius**2
