"""A gas state written to netCDF and read back continues the run exactly."""

from __future__ import annotations

import numpy as np
from gas_scenes import random_particles

from attrition.gas import GasParameters, gas_step, init_gas, make_gas_model, make_grid
from attrition.gas.coupling import porosity_field
from attrition.gas.io import gas_state_dataset, gas_state_from_dataset
from attrition.io.netcdf import read_dataset, write_dataset


def test_restored_state_steps_bit_for_bit(tmp_path):
    grid = make_grid(0.02, 0.1, 8, 10)
    model = make_gas_model(grid, GasParameters(1.205, 1.81e-5, 12.0))
    rng = np.random.default_rng(5)
    pos = random_particles(rng, 80, 0.02, 0.1, 1.4e-3)
    radius = np.full(80, 1.4e-3)
    gas = init_gas(model, porosity_field(grid, pos, radius))
    for _ in range(3):
        pos[:, 2] = (pos[:, 2] + 1e-3) % 0.1
        gas, _ = gas_step(model, gas, 1e-4, porosity=porosity_field(grid, pos, radius))
    path = write_dataset(gas_state_dataset(grid, gas), tmp_path / "gas.nc", title="gas state")
    restored = gas_state_from_dataset(read_dataset(path))
    pos[:, 2] = (pos[:, 2] + 1e-3) % 0.1
    eps = porosity_field(grid, pos, radius)
    a, _ = gas_step(model, gas, 1e-4, porosity=eps)
    b, _ = gas_step(model, restored, 1e-4, porosity=eps)
    for name in ("u_x", "u_y", "u_z", "pressure", "porosity"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))
    assert (a.pressure_gradient, a.time, a.steps) == (b.pressure_gradient, b.time, b.steps)
