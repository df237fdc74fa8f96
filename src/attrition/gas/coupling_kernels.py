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
  volume (porosity, Eqs. 15-16) and its drag (reaction F, Eq. 16) in the same loop, and turns
  the sums into eps and F per cell volume.
* :func:`drag_pass`, after the gas step, reads the porosity back with the stored weights,
  interpolates the staggered gas velocity and applies the one scalar law of
  :mod:`attrition.gas.drag` (:func:`~attrition.gas.drag.di_felice_beta`), Eq. 10.

The passes return -1, or the index of the first particle (or cell) that failed a check, for
the wrappers to explain. Thin checked wrappers:
:mod:`attrition.gas.coupling`.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from attrition.gas.drag import di_felice_beta

__all__ = ["cell_weights", "deposit_pass", "drag_pass"]


@numba.njit(cache=True, inline="always")
def _periodic(k: int, nz: int) -> tuple[int, int]:
    """``(k % nz, (k + 1) % nz)``, the integer division only for a k outside [0, nz) (a
    division costs tens of cycles, and k is almost always inside)."""
    if k < 0 or k >= nz:
        k = k % nz
    return k, (k + 1 if k + 1 < nz else 0)


@numba.njit(cache=True, inline="always")
def _corner(fx: float, fy: float, fz: float, mx: int, my: int, nz: int):
    """Lower corner ``(i0, j0, k0, k1)`` of the node cell around the point ``(fx, fy, fz)`` (in
    node spacings from node (0, 0, 0); clamped to ``[0, m - 2]`` across, periodic in z) and the
    point's fractions ``(tx, ty, tz)`` within it."""
    i0 = min(max(math.floor(fx), 0), mx - 2)
    j0 = min(max(math.floor(fy), 0), my - 2)
    k0 = math.floor(fz)
    tx = min(max(fx - i0, 0.0), 1.0)
    ty = min(max(fy - j0, 0.0), 1.0)
    tz = fz - k0
    k0, k1 = _periodic(k0, nz)
    return i0, j0, k0, k1, tx, ty, tz


@numba.njit(cache=True, inline="always")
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
    p: int,
) -> int:
    """Fill the flat cell index (``(i ny + j) nz + k``) and the weight of the fluid cells a
    point at (px, py, pz) (m) is shared among into row ``p`` of ``cells[N, 8]`` and
    ``ww[N, 8]``.

    ``x0`` is the low x (and y) edge of the grid (m); ``h``, ``hz`` the cell sides (m);
    ``fluid[nx, ny]`` the cell mask; ``nearest[nx, ny, 2]`` the nearest fluid cell of each
    column. Returns how many of the eight slots are used: 8 (the cells around the point, in a
    fixed order, weight 0 for a solid one: no branch on the mask), or 1 for a point with no
    fluid cell around it; the weights sum to 1.
    """
    nx, ny = fluid.shape
    fx = (px - x0) / h - 0.5
    fy = (py - x0) / h - 0.5
    fz = pz / hz - 0.5
    i0, j0, k0, k1, tx, ty, tz = _corner(fx, fy, fz, nx, ny, nz)
    total = 0.0
    slot = 0
    for a in range(2):
        wa = tx if a == 1 else 1.0 - tx
        for b in range(2):
            wet = 1.0 if fluid[i0 + a, j0 + b] else 0.0
            wb = ty if b == 1 else 1.0 - ty
            for c in range(2):
                w = wa * wb * (tz if c == 1 else 1.0 - tz) * wet
                cells[p, slot] = ((i0 + a) * ny + j0 + b) * nz + (k1 if c == 1 else k0)
                ww[p, slot] = w
                total += w
                slot += 1
    if total <= 0.0:
        i = min(max(math.floor((px - x0) / h), 0), nx - 1)
        j = min(max(math.floor((py - x0) / h), 0), ny - 1)
        k, _ = _periodic(math.floor(pz / hz), nz)
        cells[p, 0] = (nearest[i, j, 0] * ny + nearest[i, j, 1]) * nz + k
        ww[p, 0] = 1.0
        return 1
    for s in range(8):
        ww[p, s] /= total
    return 8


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
    cell_weight: float,
    cells: np.ndarray,
    weights: np.ndarray,
    used: np.ndarray,
    porosity: np.ndarray,
    source: np.ndarray,
) -> tuple[int, int]:
    """One pass over the particles (check, weigh, deposit), then eps and F per cell.

    ``position[N, 3]`` (m) must be finite and inside the pipe of ``pipe_radius`` (m),
    ``radius[N]`` (m) finite and > 0 (``radius`` may be empty: not checked), on a grid of ``nz``
    cells along the pipe with cells of ``cell_weight`` V_c (m^3). Fills the weights
    ``cells[N, 8]``, ``weights[N, 8]``, ``used[N]``; sums ``volume[N]`` (m^3) into
    ``porosity[nx * ny * nz]`` and ``force[N, 3]`` (N, finite) into ``source[nx * ny * nz, 3]``
    (both zero on entry), then makes them ``eps = 1 - V_s / V_c`` (1 in solid cells) and
    ``F / V_c`` (N/m^3). An empty ``volume`` or ``force`` is not deposited. Returns
    ``(particle, cell)``: the first particle that failed a check (then nothing is finished),
    the first cell of the least eps if that is <= 0, each -1 if none.
    """
    r2_max = pipe_radius * pipe_radius
    for p in range(position.shape[0]):
        px, py, pz = position[p, 0], position[p, 1], position[p, 2]
        if not (math.isfinite(px) and math.isfinite(py) and math.isfinite(pz)):
            return p, -1
        if px * px + py * py > r2_max:
            return p, -1
        if radius.size and not (radius[p] > 0.0 and math.isfinite(radius[p])):
            return p, -1
        if force.size and not (
            math.isfinite(force[p, 0]) and math.isfinite(force[p, 1]) and math.isfinite(force[p, 2])
        ):
            return p, -1
        n = cell_weights(px, py, pz, x0, h, hz, fluid, nearest, nz, cells, weights, p)
        used[p] = n
        for s in range(n):
            cell, w = cells[p, s], weights[p, s]
            if volume.size:
                porosity[cell] += w * volume[p]
            if force.size:
                source[cell, 0] += w * force[p, 0]
                source[cell, 1] += w * force[p, 1]
                source[cell, 2] += w * force[p, 2]
    return -1, _per_cell_volume(porosity, source, cell_weight, fluid, nz)


@numba.njit(cache=True)
def _per_cell_volume(
    porosity: np.ndarray, source: np.ndarray, cell_weight: float, fluid: np.ndarray, nz: int
) -> int:
    """The sums of :func:`deposit_pass` into eps and F per cell volume, in place (empty arrays
    skipped); returns -1, or the first cell of the least eps if that is <= 0. Solid cells,
    which nothing was deposited to, get eps = 1 and keep F = 0."""
    nx, ny = fluid.shape
    flat = source.reshape(-1)
    overfull = False
    for i in range(nx):
        for j in range(ny):
            start = (i * ny + j) * nz
            if porosity.size:
                eps = porosity[start : start + nz]
                if not fluid[i, j]:
                    for k in range(nz):
                        eps[k] = 1.0
                    continue
                for k in range(nz):  # from 0: the loop vectorises
                    eps[k] = 1.0 - eps[k] / cell_weight
                for k in range(nz):
                    overfull |= eps[k] <= 0.0
            if source.size and fluid[i, j]:
                force = flat[3 * start : 3 * (start + nz)]
                for k in range(3 * nz):
                    force[k] = force[k] / cell_weight
    return int(np.argmin(porosity)) if overfull else -1


@numba.njit(cache=True, inline="always")
def _trilinear(q: np.ndarray, fx: float, fy: float, fz: float) -> float:
    """Trilinear value of a staggered component ``q[mx, my, nz]`` at the point ``(fx, fy, fz)``
    in units of its node spacing from its node (0, 0, 0); periodic in z."""
    mx, my, nz = q.shape
    i0, j0, k0, k1, tx, ty, tz = _corner(fx, fy, fz, mx, my, nz)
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
    centre, z_centre = x0 + 0.5 * h, 0.5 * hz  # the first cell centre; faces from x0 and 0
    for p in range(position.shape[0]):
        px, py, pz = position[p, 0], position[p, 1], position[p, 2]
        # each node coordinate once: x and y faces and centres, z centres and faces
        fx_face, fx_centre = (px - x0) / h, (px - centre) / h
        fy_face, fy_centre = (py - x0) / h, (py - centre) / h
        fz_centre, fz_face = (pz - z_centre) / hz, (pz - 0.0) / hz
        ux = _trilinear(u_x, fx_face, fy_centre, fz_centre)
        uy = _trilinear(u_y, fx_centre, fy_face, fz_centre)
        uz = _trilinear(u_z, fx_centre, fy_centre, fz_face)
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
