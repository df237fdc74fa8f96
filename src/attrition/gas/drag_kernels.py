"""Numba kernels of the Di Felice drag, Eqs. 10-14, for use inside the coupled step.

The same formulae as :mod:`attrition.drag` (which documents them, with the zero-slip form of
Eq. 11 and the ``u_c`` misprint of Eq. 14), written as scalar functions and one loop over
particles, so that a compiled DEM step can call them. Tested equal to the numpy versions. No
argument checks here: the thin wrappers in :mod:`attrition.coupling` check their inputs.
"""

from __future__ import annotations

import math

import numba
import numpy as np

__all__ = ["di_felice_beta", "di_felice_drag_loop", "voidage_exponent_scalar"]


@numba.njit(cache=True, fastmath=False)
def voidage_exponent_scalar(reynolds: float) -> float:
    """Eq. 12 for one particle; ``reynolds >= 0`` (3.7 at 0)."""
    re = max(reynolds, 1.0e-300)
    t = 1.5 - math.log10(re)
    return 3.7 - 0.65 * math.exp(-0.5 * t * t)  # Eq. 12


@numba.njit(cache=True, fastmath=False)
def di_felice_beta(
    slip_speed: float, radius: float, porosity: float, fluid_density: float, viscosity: float
) -> float:
    """Drag per unit slip, kg/s: ``f_f = beta (u - v)`` with Eqs. 10, 11, 13, 14."""
    root = 0.63 * math.sqrt(slip_speed) + 4.8 * math.sqrt(
        viscosity / (2.0 * fluid_density * radius)
    )  # sqrt(c_d0 |w|), Eqs. 13-14
    beta0 = 0.5 * fluid_density * math.pi * radius * radius * root * root  # Eq. 11 / |w|
    re = 2.0 * fluid_density * radius * slip_speed / viscosity  # Eq. 14
    return beta0 * porosity ** (-voidage_exponent_scalar(re))  # Eq. 10


@numba.njit(cache=True, fastmath=False)
def di_felice_drag_loop(
    gas_velocity: np.ndarray,
    velocity: np.ndarray,
    radius: np.ndarray,
    porosity: np.ndarray,
    fluid_density: float,
    viscosity: float,
    drag: np.ndarray,
    beta: np.ndarray,
) -> None:
    """Drag (N) on each particle into ``drag[N, 3]``, and its ``beta[N]`` (kg/s), Eq. 10."""
    for p in range(velocity.shape[0]):
        wx = gas_velocity[p, 0] - velocity[p, 0]
        wy = gas_velocity[p, 1] - velocity[p, 1]
        wz = gas_velocity[p, 2] - velocity[p, 2]
        speed = math.sqrt(wx * wx + wy * wy + wz * wz)
        b = di_felice_beta(speed, radius[p], porosity[p], fluid_density, viscosity)
        beta[p] = b
        drag[p, 0] = b * wx
        drag[p, 1] = b * wy
        drag[p, 2] = b * wz
