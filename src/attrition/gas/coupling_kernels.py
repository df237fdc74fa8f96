"""Numba kernels of the particle-gas coupling: deposit to cells, interpolation to particles, and
the Di Felice drag (Eqs. 10-14) on every particle.

Particle to cell (porosity, reaction force): each particle's quantity is shared among the
eight cells whose centres surround its centre with trilinear ("cloud-in-cell") weights; weights
of solid cells are dropped and the rest rescaled to sum to one, so nothing is lost at the wall
(a particle none of whose eight cells is fluid goes whole to the nearest fluid cell of its
cross-section). The same weights bring the cell porosity back to the particle, so deposit and
gather are adjoint. Cell to particle (gas velocity): trilinear interpolation of each staggered
component from its own nodes, the no-slip value 0 standing at non-fluid nodes. z is periodic.

One exchange is two passes over the particles, because the gas step lies between them:

* :func:`deposit_pass` checks each particle, computes its cell weights once and stores them
  (``cells[N, 8]`` flat cell indices, ``weights[N, 8]``, ``used[N]`` slots), and deposits its
  volume (porosity, Eqs. 15-16) and its drag (reaction F, Eq. 16) in the same loop;
  :func:`finish_deposit` turns the sums into eps and F per cell volume.
* :func:`drag_pass`, after the gas step, reads the porosity back with the stored weights,
  interpolates the staggered gas velocity and applies the one scalar law of
  :mod:`attrition.gas.drag` (:func:`~attrition.gas.drag.di_felice_beta`), Eq. 10.

The passes return -1, or the index of the first particle (cell, for :func:`finish_deposit`)
that failed a check, for the wrappers to explain. Thin checked wrappers:
:mod:`attrition.gas.coupling`.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from attrition.gas.drag import di_felice_beta

__all__ = ["cell_weights", "deposit_pass", "drag_pass", "finish_deposit"]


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
    cells: np.ndarray,
    ww: np.ndarray,
) -> int:
    """Fill the flat cell index (``(i ny + j) nz + k``) and the weight of the fluid cells a
    point at (px, py, pz) (m) is shared among into ``cells[8]`` and ``ww[8]``.

    ``x0`` is the low x (and y) edge of the grid (m); ``h``, ``hz`` the cell sides (m);
    ``fluid[nx, ny]`` the cell mask; ``nearest[nx, ny, 2]`` the nearest fluid cell of each
    column. Returns how many of the eight slots are used; the weights sum to 1.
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
                cells[used] = ((i0 + a) * ny + j0 + b) * nz + (k1 if c == 1 else k0)
                ww[used] = w
                total += w
                used += 1
    if used == 0 or total <= 0.0:
        i = min(max(math.floor((px - x0) / h), 0), nx - 1)
        j = min(max(math.floor((py - x0) / h), 0), ny - 1)
        cells[0] = (nearest[i, j, 0] * ny + nearest[i, j, 1]) * nz + math.floor(pz / hz) % nz
        ww[0] = 1.0
        return 1
    for s in range(used):
        ww[s] /= total
    return used


@numba.njit(cache=True)
def deposit_pass(
    position: np.ndarray,
    radius: np.ndarray,
    volume: np.ndarray,
    force: np.ndarray,
    pipe_radius: float,
    x0: float,
    h: float,
    hz: float,
    fluid: np.ndarray,
    nearest: np.ndarray,
    nz: int,
    cells: np.ndarray,
    weights: np.ndarray,
    used: np.ndarray,
    solid: np.ndarray,
    source: np.ndarray,
) -> int:
    """One pass over the particles: check, weigh, deposit.

    ``position[N, 3]`` (m) must be finite and inside the pipe of ``pipe_radius`` (m),
    ``radius[N]`` (m) finite and > 0 (``radius`` may be empty: not checked), on a grid of ``nz``
    cells along the pipe. Fills the weights
    ``cells[N, 8]``, ``weights[N, 8]``, ``used[N]`` and adds ``volume[N]`` (m^3) to
    ``solid[nx * ny * nz]`` and ``force[N, 3]`` (N, finite) to ``source[nx * ny * nz, 3]``; an
    empty ``volume`` or ``force`` is not deposited. Returns -1, or the first bad particle.
    """
    r2_max = pipe_radius * pipe_radius
    for p in range(position.shape[0]):
        px, py, pz = position[p, 0], position[p, 1], position[p, 2]
        if not (math.isfinite(px) and math.isfinite(py) and math.isfinite(pz)):
            return p
        if px * px + py * py > r2_max:
            return p
        if radius.size and not (radius[p] > 0.0 and math.isfinite(radius[p])):
            return p
        if force.size and not (
            math.isfinite(force[p, 0]) and math.isfinite(force[p, 1]) and math.isfinite(force[p, 2])
        ):
            return p
        n = cell_weights(px, py, pz, x0, h, hz, fluid, nearest, nz, cells[p], weights[p])
        used[p] = n
        for s in range(n):
            cell, w = cells[p, s], weights[p, s]
            if volume.size:
                solid[cell] += w * volume[p]
            if force.size:
                source[cell, 0] += w * force[p, 0]
                source[cell, 1] += w * force[p, 1]
                source[cell, 2] += w * force[p, 2]
    return -1


@numba.njit(cache=True)
def finish_deposit(
    solid: np.ndarray,
    source: np.ndarray,
    cell_weight: float,
    fluid: np.ndarray,
    porosity: np.ndarray,
) -> int:
    """``porosity = 1 - solid / V_c`` in fluid cells, 1 elsewhere (all ``[nx * ny * nz]``), and
    ``source /= V_c`` (N/m^3) in place, with ``cell_weight`` V_c (m^3); empty arrays are
    skipped. Returns -1, or the first cell of the least porosity if that is <= 0."""
    nx, ny = fluid.shape
    nz = porosity.size // (nx * ny)
    lowest, where = math.inf, -1
    for i in range(nx):
        for j in range(ny):
            wet = fluid[i, j]
            for k in range(nz):
                c = (i * ny + j) * nz + k
                eps = 1.0 - solid[c] / cell_weight if wet else 1.0
                porosity[c] = eps
                if eps < lowest:
                    lowest, where = eps, c
    for c in range(source.shape[0]):
        for m in range(3):
            source[c, m] = source[c, m] / cell_weight
    return where if lowest <= 0.0 else -1


@numba.njit(cache=True, inline="always")
def _staggered(
    q: np.ndarray, px: float, py: float, pz: float, ox: float, oy: float, oz: float,
    h: float, hz: float,
) -> float:  # fmt: skip
    """Trilinear value at (px, py, pz) of a staggered component ``q[mx, my, nz]`` whose node
    (0, 0, 0) lies at (ox, oy, oz); periodic in z."""
    mx, my, nz = q.shape
    fx = (px - ox) / h
    fy = (py - oy) / h
    fz = (pz - oz) / hz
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
    return value


@numba.njit(cache=True, fastmath=False)
def drag_pass(
    position: np.ndarray,
    velocity: np.ndarray,
    radius: np.ndarray,
    u_x: np.ndarray,
    u_y: np.ndarray,
    u_z: np.ndarray,
    porosity: np.ndarray,
    cells: np.ndarray,
    weights: np.ndarray,
    used: np.ndarray,
    x0: float,
    h: float,
    hz: float,
    fluid_density: float,
    viscosity: float,
    gas_velocity: np.ndarray,
    particle_porosity: np.ndarray,
    drag: np.ndarray,
    beta: np.ndarray,
) -> int:
    """One pass over the particles: gas at each, then its drag.

    Fills ``gas_velocity[N, 3]`` (m/s, the staggered ``u_x, u_y, u_z`` interpolated) and
    ``particle_porosity[N]`` (the cell ``porosity[nx * ny * nz]`` with the stored weights of
    :func:`deposit_pass`); with a non-empty ``velocity[N, 3]`` (m/s, finite) also the drag
    ``drag[N, 3]`` (N) and ``beta[N]`` (kg/s) of Eq. 10 for the particles' ``radius[N]`` (m),
    gas density (kg/m^3) and viscosity (Pa s). Returns -1, or the first particle of a
    non-finite velocity or a radius not finite and > 0.
    """
    half = 0.5 * h
    for p in range(position.shape[0]):
        px, py, pz = position[p, 0], position[p, 1], position[p, 2]
        ux = _staggered(u_x, px, py, pz, x0, x0 + half, 0.5 * hz, h, hz)
        uy = _staggered(u_y, px, py, pz, x0 + half, x0, 0.5 * hz, h, hz)
        uz = _staggered(u_z, px, py, pz, x0 + half, x0 + half, 0.0, h, hz)
        gas_velocity[p, 0], gas_velocity[p, 1], gas_velocity[p, 2] = ux, uy, uz
        eps = 0.0
        for s in range(used[p]):
            eps += weights[p, s] * porosity[cells[p, s]]
        particle_porosity[p] = eps
        if not velocity.size:
            continue
        vx, vy, vz = velocity[p, 0], velocity[p, 1], velocity[p, 2]
        if not (math.isfinite(vx) and math.isfinite(vy) and math.isfinite(vz)):
            return p
        if not (radius[p] > 0.0 and math.isfinite(radius[p])):
            return p
        wx, wy, wz = ux - vx, uy - vy, uz - vz
        speed = math.sqrt(wx * wx + wy * wy + wz * wz)
        b = di_felice_beta(speed, radius[p], eps, fluid_density, viscosity)  # Eq. 10
        beta[p] = b
        drag[p, 0] = b * wx
        drag[p, 1] = b * wy
        drag[p, 2] = b * wz
    return -1
