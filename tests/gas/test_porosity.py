"""Porosity of the particles per cell (volume-weighted cloud-in-cell) and the drag reaction F:
both conserve exactly what they share out, and interpolation reads fields back consistently."""

from __future__ import annotations

import math

import numpy as np
import pytest
from gas_scenes import random_particles

from attrition.gas import GasParameters, init_gas, make_gas_model, make_grid
from attrition.gas.coupling import gas_at_particles, porosity_field, reaction_source

R, L, R_P = 0.02, 0.2, 1.4e-3


@pytest.fixture(scope="module")
def grid():
    return make_grid(R, L, 8, 20)


def test_porosity_integrates_to_pipe_volume_less_particle_volume(grid):
    rng = np.random.default_rng(7)
    pos = random_particles(rng, 300, R, L, R_P)
    pos[:3, 2] = [0.0, L - 1e-9, 0.5 * grid.hz]  # across the periodic ends, on a cell centre
    pos[3] = [R - R_P, 0.0, 0.1]  # at the wall
    radius = rng.uniform(1.0e-3, R_P, pos.shape[0])
    eps = porosity_field(grid, pos, radius)
    fluid = eps[grid.cell_fluid]
    assert np.all((fluid > 0.0) & (fluid <= 1.0))
    gas_volume = float(np.sum(fluid)) * grid.cell_weight
    expected = math.pi * R**2 * L - float(np.sum(4.0 / 3.0 * math.pi * radius**3))
    assert gas_volume == pytest.approx(expected, rel=1e-13)
    assert np.all(eps[~grid.cell_fluid] == 1.0)


def test_reaction_source_sums_to_total_drag(grid):
    rng = np.random.default_rng(8)
    pos = random_particles(rng, 200, R, L, R_P)
    drag = rng.normal(0.0, 1e-3, pos.shape)
    source = reaction_source(grid, pos, drag)
    total = source.reshape(-1, 3)[grid.cell_fluid.repeat(grid.nz).ravel()].sum(axis=0)
    np.testing.assert_allclose(total * grid.cell_weight, drag.sum(axis=0), rtol=1e-12)
    assert np.all(source[~grid.cell_fluid] == 0.0)


def test_interpolation_reads_back_uniform_fields(grid):
    rng = np.random.default_rng(9)
    model = make_gas_model(grid, GasParameters(1.205, 1.81e-5, 3.0))
    eps = np.full(grid.shape, 0.8)
    gas = init_gas(model, eps)
    pos = random_particles(rng, 50, 0.4 * R, L, 0.0)  # away from the wall
    u, eps_p = gas_at_particles(grid, gas, pos)
    np.testing.assert_allclose(eps_p, 0.8, rtol=1e-14)
    plug = 3.0 / 0.8 * grid.area / grid.area_staircase
    np.testing.assert_allclose(u[:, 2], plug, rtol=1e-12)
    np.testing.assert_allclose(u[:, :2], 0.0, atol=1e-12)
    # at the wall the no-slip nodes pull the interpolated gas velocity down
    u_wall, _ = gas_at_particles(grid, gas, np.array([[R - R_P, 0.0, 0.05]]))
    assert 0.0 < u_wall[0, 2] < plug


def test_overfull_cell_and_outside_particle_are_refused(grid):
    crowd = np.tile([[0.0, 0.0, 0.05]], (200, 1))
    with pytest.raises(ValueError, match="porosity must stay in"):
        porosity_field(grid, crowd, np.full(200, R_P))
    with pytest.raises(ValueError, match="outside the pipe"):
        porosity_field(grid, np.array([[R, 0.01, 0.0]]), np.array([R_P]))
    with pytest.raises(ValueError, match="radius"):
        porosity_field(grid, np.zeros((1, 3)), np.array([-1.0]))


def test_held_drag_equals_fresh_drag_at_the_same_velocities(grid):
    from attrition.gas.coupling import held_drag, particle_drag

    rng = np.random.default_rng(10)
    model = make_gas_model(grid, GasParameters(1.205, 1.81e-5, 15.0))
    gas = init_gas(model)
    pos = random_particles(rng, 30, R, L, R_P)
    vel = rng.normal(5.0, 2.0, pos.shape)
    radius = np.full(30, R_P)
    drag, beta = particle_drag(model, gas, pos, vel, radius)
    u, _ = gas_at_particles(grid, gas, pos)
    np.testing.assert_allclose(held_drag(beta, u, vel), drag, rtol=1e-14)
