"""The projection kernel is compiled once (issue 11, cold compile time): ``init_gas`` and the
gas step's two solves (with the porosity change, and the controller's uniform axial flow
without one) call ``project_fields`` with the same argument types. A literal among them (say
a constant ``False`` for "no change") makes Numba compile the whole solve a second time."""

from __future__ import annotations

import numpy as np
from numba import types

from attrition.gas import (
    GasParameters,
    gas_step,
    init_gas,
    make_gas_model,
    make_grid,
    pressure_kernels,
)


def test_project_fields_has_no_literal_specialisation():
    nz = 10
    model = make_gas_model(make_grid(0.02, 0.02 * nz, 8, nz), GasParameters(1.205, 1.81e-5, 20.0))
    rng = np.random.default_rng(1)
    eps0 = rng.uniform(0.6, 1.0, model.grid.shape)
    gas = init_gas(model, eps0)  # project_fields called from Python
    eps1 = np.clip(eps0 + rng.normal(0.0, 0.02, model.grid.shape), 0.6, 1.0)
    _, info = gas_step(model, gas, 2.0e-4, porosity=eps1)  # both solves of project_step
    assert info.pressure_iterations > 0
    signatures = pressure_kernels.project_fields.signatures
    assert signatures
    literal = [s for s in signatures if any(isinstance(t, types.Literal) for t in s)]
    assert not literal, literal
