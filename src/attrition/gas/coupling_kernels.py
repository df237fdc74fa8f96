"""Numba kernels of the particle-gas coupling: deposit to cells, interpolation to particles, and
the Di Felice drag (Eqs. 10-14) on every particle.

Particle to cell (porosity, reaction force): each particle's quantity is shared among the
eight cells whose centres surround its centre with trilinear ("cloud-in-cell") weights; weights
of solid cells are dropped and the rest rescaled to sum to one, so nothing is lost at the wall
(a particle none of whose eight cells is fluid goes whole to the nearest fluid cell of its
cross-section). The same weights bring the cell porosity back to the particle, so deposit and
gather are adjoint. Cell to particle (gas velocity): trilinear interpolation of each staggered
component from its own nodes, the no-slip value 0 standing at non-fluid nodes. z is periodic.
Drag: :func:`di_felice_drag_loop` applies the one scalar law of :mod:`attrition.gas.drag`.
Thin checked wrappers: :mod:`attrition.gas.coupling`.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from attrition.gas.drag import di_felice_beta

__all__ = [
    "cell_weights",
    "deposit",
    "di_felice_drag_loop",
    "gather_cells",
    "interpolate_staggered",
]


@numba.njit(cache=True)
def cell_weights(
    px: float,
    py: float,
    pz: float,
    x0: float,
    h: float,
    hz: float,
    fluid: np.ndarray,
    nearest: np.ndarray,
    nz: int,
    ii: np.ndarray,
    jj: np.ndarray,
    kk: np.ndarray,
    ww: np.ndarray,
) -> int:
    """Fill the (i, j, k, weight) of the fluid cells a point at (px, py, pz) is shared among.

    ``x0`` is the low x (and y) edge of the grid; ``fluid[nx, ny]`` the cell mask;
    ``nearest[nx, ny, 2]`` the nearest fluid cell of each column. Returns how many of the
    eight slots of ``ii, jj, kk, ww`` are used; the weights sum to 1.
    """
    nx, ny = fluid.shape
    fx = (px - x0) / h - 0.5
    fy = (py - x0) / h - 0.5
    fz = pz / hz - 0.5
    i0 = min(max(math.floor(fx), 0), nx - 2)
    j0 = min(max(math.floor(fy), 0), ny - 2)
    k0 = math.floor(fz)
    tx = min(max(fx - i0, 0.0), 1.0)
    ty = min(max(fy - j0, 0.0), 1.0)
    tz = fz - k0
    k0 = k0 % nz
    k1 = (k0 + 1) % nz
    used = 0
    total = 0.0
    for a in range(2):
        wa = tx if a == 1 else 1.0 - tx
        for b in range(2):
            wb = ty if b == 1 else 1.0 - ty
            if not fluid[i0 + a, j0 + b]:
                continue
            for c in range(2):
                w = wa * wb * (tz if c == 1 else 1.0 - tz)
                if w <= 0.0:
                    continue
                ii[used] = i0 + a
                jj[used] = j0 + b
                kk[used] = k1 if c == 1 else k0
                ww[used] = w
                total += w
                used += 1
    if used == 0 or total <= 0.0:
        i = min(max(math.floor((px - x0) / h), 0), nx - 1)
        j = min(max(math.floor((py - x0) / h), 0), ny - 1)
        ii[0] = nearest[i, j, 0]
        jj[0] = nearest[i, j, 1]
        kk[0] = math.floor(pz / hz) % nz
        ww[0] = 1.0
        return 1
    for s in range(used):
        ww[s] /= total
    return used


@numba.njit(cache=True)
def deposit(
    position: np.ndarray,
    values: np.ndarray,
    x0: float,
    h: float,
    hz: float,
    fluid: np.ndarray,
    nearest: np.ndarray,
    out: np.ndarray,
) -> None:
    """Add each particle's ``values[p, :]`` to ``out[nx, ny, nz, m]`` with its cell weights."""
    nz = out.shape[2]
    m = values.shape[1]
    ii = np.empty(8, dtype=np.int64)
    jj = np.empty(8, dtype=np.int64)
    kk = np.empty(8, dtype=np.int64)
    ww = np.empty(8)
    for p in range(position.shape[0]):
        used = cell_weights(
            position[p, 0], position[p, 1], position[p, 2], x0, h, hz, fluid, nearest, nz,
            ii, jj, kk, ww,
        )  # fmt: skip
        for s in range(used):
            for c in range(m):
                out[ii[s], jj[s], kk[s], c] += ww[s] * values[p, c]


@numba.njit(cache=True)
def gather_cells(
    position: np.ndarray,
    field: np.ndarray,
    x0: float,
    h: float,
    hz: float,
    fluid: np.ndarray,
    nearest: np.ndarray,
    out: np.ndarray,
) -> None:
    """``out[p]`` = the cell field ``field[nx, ny, nz]`` at each particle, same weights."""
    nz = field.shape[2]
    ii = np.empty(8, dtype=np.int64)
    jj = np.empty(8, dtype=np.int64)
    kk = np.empty(8, dtype=np.int64)
    ww = np.empty(8)
    for p in range(position.shape[0]):
        used = cell_weights(
            position[p, 0], position[p, 1], position[p, 2], x0, h, hz, fluid, nearest, nz,
            ii, jj, kk, ww,
        )  # fmt: skip
        value = 0.0
        for s in range(used):
            value += ww[s] * field[ii[s], jj[s], kk[s]]
        out[p] = value


@numba.njit(cache=True)
def interpolate_staggered(
    position: np.ndarray,
    q: np.ndarray,
    ox: float,
    oy: float,
    oz: float,
    h: float,
    hz: float,
    out: np.ndarray,
    column: int,
) -> None:
    """Trilinear interpolation of a staggered component ``q[mx, my, nz]`` whose node (0,0,0)
    lies at (ox, oy, oz) into ``out[:, column]``; periodic in z."""
    mx, my, nz = q.shape
    for p in range(position.shape[0]):
        fx = (position[p, 0] - ox) / h
        fy = (position[p, 1] - oy) / h
        fz = (position[p, 2] - oz) / hz
        i0 = min(max(math.floor(fx), 0), mx - 2)
        j0 = min(max(math.floor(fy), 0), my - 2)
        k0 = math.floor(fz)
        tx = min(max(fx - i0, 0.0), 1.0)
        ty = min(max(fy - j0, 0.0), 1.0)
        tz = fz - k0
        k0 = k0 % nz
        k1 = (k0 + 1) % nz
        value = 0.0
        for a in range(2):
            wa = tx if a == 1 else 1.0 - tx
            for b in range(2):
                wb = ty if b == 1 else 1.0 - ty
                value += wa * wb * ((1.0 - tz) * q[i0 + a, j0 + b, k0] + tz * q[i0 + a, j0 + b, k1])
        out[p, column] = value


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
