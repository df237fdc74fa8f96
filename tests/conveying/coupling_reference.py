"""The coupling exchange as it was before it was fused (commit fe86b89), kept as the reference
of ``test_compiled_coupling``: separate kernels for the deposit, the gather, the staggered
interpolation and the drag loop, each computing the cell weights again, and the wrappers'
arithmetic (without their checks). Not a production path."""

from __future__ import annotations

import math

import numba
import numpy as np

from attrition.gas.drag import di_felice_beta


@numba.njit(cache=True)
def cell_weights(px, py, pz, x0, h, hz, fluid, nearest, nz, ii, jj, kk, ww):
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
def deposit(position, values, x0, h, hz, fluid, nearest, out):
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
def gather_cells(position, field, x0, h, hz, fluid, nearest, out):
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
def interpolate_staggered(position, q, ox, oy, oz, h, hz, out, column):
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
def di_felice_drag_loop(gas_velocity, velocity, radius, porosity, fluid_density, viscosity, drag,
                        beta):  # fmt: skip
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


def _x0(grid):
    return -grid.radius - grid.h


def porosity_field(grid, position, radius):
    volume = (4.0 / 3.0 * math.pi * radius**3)[:, None]
    solid = np.zeros((*grid.shape, 1))
    deposit(position, volume, _x0(grid), grid.h, grid.hz, grid.cell_fluid, grid.nearest_fluid,
            solid)  # fmt: skip
    eps = 1.0 - solid[..., 0] / grid.cell_weight
    eps[~grid.cell_fluid] = 1.0
    return eps


def reaction_source(grid, position, drag):
    out = np.zeros((*grid.shape, 3))
    deposit(position, drag, _x0(grid), grid.h, grid.hz, grid.cell_fluid, grid.nearest_fluid, out)
    return out / grid.cell_weight


def gas_at_particles(grid, state, position):
    x0, h, hz = _x0(grid), grid.h, grid.hz
    u = np.zeros_like(position)
    interpolate_staggered(position, state.u_x, x0, x0 + 0.5 * h, 0.5 * hz, h, hz, u, 0)
    interpolate_staggered(position, state.u_y, x0 + 0.5 * h, x0, 0.5 * hz, h, hz, u, 1)
    interpolate_staggered(position, state.u_z, x0 + 0.5 * h, x0 + 0.5 * h, 0.0, h, hz, u, 2)
    eps = np.empty(position.shape[0])
    gather_cells(position, state.porosity, x0, h, hz, grid.cell_fluid, grid.nearest_fluid, eps)
    return u, eps


def particle_drag(model, state, position, velocity, radius):
    u, eps = gas_at_particles(model.grid, state, position)
    drag = np.empty_like(position)
    beta = np.empty(position.shape[0])
    di_felice_drag_loop(u, velocity, radius, eps, model.params.fluid_density,
                        model.params.viscosity, drag, beta)  # fmt: skip
    return drag, beta
