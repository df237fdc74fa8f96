"""The predictor's advection (Eq. 16 in flux form) moves the axial gas momentum sum(eps u_z V)
between nodes without changing it, in a flow with particle porosity varying in space and time
and transverse gas velocities; its stability rate is the advection CFL of a uniform flow."""

from __future__ import annotations

import numpy as np
import pytest
from gas_scenes import random_particles

from attrition.gas import GasParameters, gas_step, init_gas, make_gas_model, make_grid
from attrition.gas import solver as gas_solver
from attrition.gas.coupling import particle_drag, porosity_field, reaction_source
from attrition.gas.kernels import momentum_rate
from attrition.gas.poisson import face_porosity

R, L, R_P, U = 0.02, 0.1, 1.4e-3, 12.0


def _advection_only(grid, q, fluxes, eps, eps_new, dt):
    """(q* - q) / dt of u_z from advection and the porosity change alone, and the rates."""
    gx, gy, gz = fluxes
    zero = np.zeros_like(q)
    out, rates = np.empty_like(q), np.zeros(3)
    momentum_rate(q, gx, gy, gz, eps, eps_new, grid.cell_fluid, grid.theta_z, grid.h, grid.hz,
                  dt, 0.0, 0.0, zero, 1.0, out, rates)  # fmt: skip
    return out, rates


def test_advection_leaves_the_axial_momentum_unchanged():
    grid = make_grid(R, L, 8, 10)
    model = make_gas_model(grid, GasParameters(1.205, 1.81e-5, U))
    rng = np.random.default_rng(3)
    pos = random_particles(rng, 150, R, L, R_P)
    radius = np.full(pos.shape[0], R_P)
    velocity = np.zeros_like(pos)
    velocity[:, 2] = rng.uniform(2.0, 8.0, pos.shape[0])
    gas = init_gas(model, porosity_field(grid, pos, radius))
    dt = 2.0e-4
    for _ in range(20):  # particles stir the gas: transverse velocities appear
        drag, _ = particle_drag(model, gas, pos, velocity, radius)
        pos[:, 2] = (pos[:, 2] + velocity[:, 2] * dt) % L
        gas, _ = gas_step(model, gas, dt, porosity=porosity_field(grid, pos, radius),
                          source=reaction_source(grid, pos, drag))  # fmt: skip
    pos[:, 2] = (pos[:, 2] + velocity[:, 2] * dt) % L
    faces = face_porosity(gas.porosity)
    ez, ez_new = faces[2], face_porosity(porosity_field(grid, pos, radius))[2]
    fluxes = gas_solver._advecting_fluxes(gas.u_x, gas.u_y, gas.u_z, *faces)[2]
    fluid = np.broadcast_to(grid.cell_fluid[:, :, None], grid.shape)
    assert np.ptp(ez[fluid]) > 0.05 and np.ptp(ez_new - ez) > 1e-3  # porosity varies
    assert np.max(np.abs(gas.u_x)) > 1e-3 * U  # and the gas moves across the pipe
    rate, _ = _advection_only(grid, gas.u_z, fluxes, ez, ez_new, dt)
    q_new = gas.u_z + dt * rate
    before = float(np.sum((ez * gas.u_z)[fluid]))
    after = float(np.sum((ez_new * q_new)[fluid]))
    moved = float(np.sum(np.abs(ez_new * q_new - ez * gas.u_z)[fluid]))
    assert moved > 1e-6 * abs(before)  # the step does move momentum between nodes
    assert after == pytest.approx(before, rel=1e-13, abs=1e-13 * moved)


def test_cfl_rate_of_a_uniform_flow():
    grid = make_grid(R, L, 8, 10)
    shape = grid.shape
    q = np.where(grid.cell_fluid[:, :, None], U, 0.0) * np.ones(shape)
    ones = np.ones(shape)
    gx, gy = np.zeros((shape[0] + 1, *shape[1:])), np.zeros((shape[0], shape[1] + 1, shape[2]))
    _, rates = _advection_only(grid, q, (gx, gy, 0.9 * q), 0.9 * ones, 0.9 * ones, 1.0)
    assert rates[0] == pytest.approx(U / grid.hz, rel=1e-12)
