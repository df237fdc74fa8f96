"""Developed periodic flow with a prescribed particle reaction F in place of particles: the
imposed mean pressure gradient times the gas volume balances the wall shear and the source,
within 2 % (the momentum budget of Eq. 16 closes). Gravity is left out here: the gas's own
weight, balanced trivially by a hydrostatic gradient, would dwarf the terms under test."""

from __future__ import annotations

import numpy as np
import pytest

from attrition.gas import (
    GasParameters,
    gas_step,
    init_gas,
    make_gas_model,
    make_grid,
    momentum_budget,
    stability_limits,
)


@pytest.mark.parametrize("porosity", [1.0, 0.9])
def test_budget_closes_with_a_prescribed_source(porosity):
    radius, n, nz = 0.02, 12, 2
    grid = make_grid(radius, nz * 2 * radius / n, n, nz)
    params = GasParameters(1.205, 1.81e-5, 0.01, gravity=(0.0, 0.0, 0.0))
    model = make_gas_model(grid, params)
    state = init_gas(model, np.full(grid.shape, porosity))
    # F: a drag-like axial load, larger where the gas is faster (radially varying)
    xc, yc = np.meshgrid(grid.x, grid.y, indexing="ij")
    source = np.zeros((*grid.shape, 3))
    source[..., 2] = (8.0e-3 * (1.0 - (xc**2 + yc**2) / radius**2).clip(0.0))[:, :, None]
    dt = 0.8 * stability_limits(model, state).combined
    for _ in range(3000):
        new, _info = gas_step(model, state, dt, source=source)
        change = float(np.max(np.abs(new.u_z - state.u_z)))
        state = new
        if change < 1e-13:
            break
    budget = momentum_budget(model, state, source)
    assert budget["source"] < 0.0 and budget["wall"] < 0.0
    assert abs(budget["source"]) > 0.3 * budget["pressure"]  # the source is a large term
    assert abs(budget["residual"]) < 0.02 * budget["pressure"]
