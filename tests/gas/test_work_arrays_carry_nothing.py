"""The gas step's work arrays, held with the model and reused (issue 27), carry nothing from one
step to the next: a step from a given state gives the same bits on a fresh model and on one
that has just stepped another state, with another porosity change and a particle source (node
forces, porosity-change term and the controller's second solve all written), a step without a
source after one with it sees no force, and one whose porosity is uniform along z (no second
solve) sees no earlier solve's potential."""

from __future__ import annotations

import numpy as np

from attrition.gas import GasParameters, gas_step, init_gas, make_gas_model, make_grid

NZ = 10


def _model():
    return make_gas_model(make_grid(0.02, 0.02 * NZ, 8, NZ), GasParameters(1.205, 1.81e-5, 20.0))


def _fields(state):
    return [state.u_x, state.u_y, state.u_z, state.pressure]


def test_a_step_does_not_depend_on_the_models_previous_step():
    rng = np.random.default_rng(7)
    fresh, used = _model(), _model()
    shape = fresh.grid.shape
    eps0 = rng.uniform(0.6, 1.0, shape)
    start = init_gas(fresh, eps0)
    other = init_gas(used, rng.uniform(0.5, 1.0, shape))
    gas_step(used, other, 1.0e-4, porosity=rng.uniform(0.5, 1.0, shape),
             source=rng.normal(0.0, 80.0, (*shape, 3)))  # fmt: skip
    columns = np.repeat(rng.uniform(0.6, 1.0, shape[:2])[:, :, None], NZ, axis=2)
    cases = (
        {},
        {"porosity": np.clip(eps0 + rng.normal(0.0, 0.02, shape), 0.6, 1.0)},
        {"porosity": columns},  # uniform along z: the controller's solve is skipped
    )
    for kwargs in cases:
        new_fresh, info_fresh = gas_step(fresh, start, 1.0e-4, **kwargs)
        new_used, info_used = gas_step(used, start, 1.0e-4, **kwargs)
        for a, b in zip(_fields(new_fresh), _fields(new_used), strict=True):
            np.testing.assert_array_equal(a, b)
        assert new_fresh.pressure_gradient == new_used.pressure_gradient
        assert info_fresh == info_used
        gas_step(used, other, 1.0e-4, source=rng.normal(0.0, 80.0, (*shape, 3)))  # dirty again
