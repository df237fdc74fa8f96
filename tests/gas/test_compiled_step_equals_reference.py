"""The compiled gas step equals the NumPy/SciPy step it replaced (issue 11) to the pressure
tolerance, on random porosity fields: velocities, pressure and mean pressure gradient of one
step, from a stirred gas with a particle-like source. Both solve the pressure by conjugate
gradients preconditioned with the exact eps = 1 solver (an FFT there, dense eigenvectors
here), so they differ by rounding and by less than the tolerance ``pressure_rtol``."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from reference_gas import ReferencePoisson, reference_step

from attrition.gas import GasParameters, gas_step, init_gas, make_gas_model, make_grid

RTOL = 1.0e-8  # the study's pressure_rtol
U = 20.0


def _model(nz):
    grid = make_grid(0.02, 0.02 * nz, 8, nz)
    return make_gas_model(grid, GasParameters(1.205, 1.81e-5, U, pressure_rtol=RTOL))


MODELS = {nz: _model(nz) for nz in (2, 10, 50)}
POISSON = {nz: ReferencePoisson(model.grid) for nz, model in MODELS.items()}


def _relative(a, b):
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


@settings(max_examples=12, deadline=None)
@given(
    nz=st.sampled_from(sorted(MODELS)),
    lowest=st.floats(0.4, 0.99),
    seed=st.integers(0, 2**32 - 1),
)
def test_compiled_step_equals_the_reference_on_random_porosity(nz, lowest, seed):
    model = MODELS[nz]
    grid = model.grid
    rng = np.random.default_rng(seed)
    eps0 = rng.uniform(lowest, 1.0, grid.shape)
    eps1 = np.clip(eps0 + rng.normal(0.0, 0.05 * (1.0 - lowest), grid.shape), lowest, 1.0)
    source = rng.normal(0.0, 50.0, (*grid.shape, 3))  # N/m^3, a drag-like reaction
    gas = init_gas(model, eps0)
    dt = 2.0e-4
    gas, _ = gas_step(model, gas, dt, porosity=eps1, source=source)  # transverse flow
    eps2 = np.clip(eps1 + rng.normal(0.0, 0.05 * (1.0 - lowest), grid.shape), lowest, 1.0)
    new, info = gas_step(model, gas, dt, porosity=eps2, source=source)
    ref, iterations = reference_step(model, gas, dt, porosity=eps2, source=source,
                                     poisson=POISSON[nz])  # fmt: skip
    assert info.pressure_iterations > 0 and abs(info.pressure_iterations - iterations) <= 1
    speed = float(np.max(np.abs(ref.u_z)))
    for name in ("u_x", "u_y", "u_z"):
        difference = np.max(np.abs(getattr(new, name) - getattr(ref, name)))
        assert difference <= 5.0 * RTOL * speed, name
    assert _relative(new.pressure, ref.pressure) <= 5.0 * RTOL
    # G's change alpha rho / dt: alpha to the tolerance of the flow (U)
    assert abs(new.pressure_gradient - ref.pressure_gradient) <= 5.0 * RTOL * U * 1.205 / dt
    np.testing.assert_array_equal(new.porosity, ref.porosity)
    assert (new.time, new.steps) == (ref.time, ref.steps)


def test_uniform_porosity_is_solved_directly_as_before():
    model = MODELS[10]
    gas = init_gas(model, np.full(model.grid.shape, 0.9))
    new, info = gas_step(model, gas, 2.0e-4)
    ref, iterations = reference_step(model, gas, 2.0e-4, poisson=POISSON[10])
    assert info.pressure_iterations == iterations == 0
    for name in ("u_x", "u_y", "u_z"):
        assert np.max(np.abs(getattr(new, name) - getattr(ref, name))) <= 1e-12 * U
    assert abs(new.pressure_gradient - ref.pressure_gradient) <= 1e-9 * abs(ref.pressure_gradient)
