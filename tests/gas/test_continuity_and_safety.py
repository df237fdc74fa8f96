"""Continuity (Eq. 15) to the solver tolerance at every step of a flow whose porosity changes,
the flow-rate controller, and the safety checks: stability limit, porosity, pressure solve."""

from __future__ import annotations

import numpy as np
import pytest
from gas_scenes import random_particles

from attrition.gas import (
    GasParameters,
    GasStabilityError,
    PorosityError,
    PressureSolveError,
    continuity_residual,
    gas_step,
    init_gas,
    make_gas_model,
    make_grid,
    stability_limits,
)
from attrition.gas.coupling import particle_drag, porosity_field, reaction_source

R, L, R_P, U = 0.02, 0.1, 1.4e-3, 12.0


@pytest.fixture(scope="module")
def scene():
    grid = make_grid(R, L, 8, 10)
    model = make_gas_model(grid, GasParameters(1.205, 1.81e-5, U))
    rng = np.random.default_rng(11)
    pos = random_particles(rng, 150, R, L, R_P)
    return grid, model, pos, np.full(pos.shape[0], R_P)


def test_continuity_holds_at_every_step_with_moving_particles(scene):
    grid, model, pos, radius = scene
    pos = pos.copy()
    rng = np.random.default_rng(12)
    velocity = np.zeros_like(pos)
    velocity[:, 2] = rng.uniform(2.0, 8.0, pos.shape[0])
    velocity[:, :2] = rng.normal(0.0, 0.5, (pos.shape[0], 2))
    gas = init_gas(model, porosity_field(grid, pos, radius))
    dt = 0.5 * stability_limits(model, gas).combined
    for _ in range(12):
        drag, _ = particle_drag(model, gas, pos, velocity, radius)
        source = reaction_source(grid, pos, drag)
        pos[:, 2] = (pos[:, 2] + velocity[:, 2] * dt) % L
        pos[:, :2] *= 0.999  # stay in the pipe
        old_eps = gas.porosity
        new, info = gas_step(model, gas, dt, porosity=porosity_field(grid, pos, radius),
                             source=source)  # fmt: skip
        assert info.pressure_iterations > 0  # porosity varies: the iterative solve ran
        # residual of div(eps' u') + (eps' - eps)/dt, in units of U: solver tolerance
        assert continuity_residual(grid, new, old_eps, dt) < 1e-8 * U
        # without the porosity change the same field is far from divergence-free
        assert continuity_residual(grid, new, None, dt) > 1e3 * info.continuity_residual
        assert info.superficial_velocity == pytest.approx(U, rel=1e-12)
        gas = new


def test_time_step_above_the_stability_limit_is_refused(scene):
    grid, model, _, _ = scene
    gas = init_gas(model)
    limits = stability_limits(model, gas)
    assert limits.cfl < limits.viscous  # at 12 m/s advection binds
    with pytest.raises(GasStabilityError, match="CFL") as caught:
        gas_step(model, gas, 2.0 * limits.combined)
    assert "viscous limit" in str(caught.value)
    assert caught.value.state is gas
    slow = make_gas_model(grid, GasParameters(1.205, 0.5, 1e-3))  # very viscous, slow
    with pytest.raises(GasStabilityError, match="the viscous limit binds"):
        gas_step(slow, init_gas(slow), 1.0)


def test_porosity_outside_range_stops_with_the_state(scene):
    grid, model, _, _ = scene
    gas = init_gas(model)
    bad = np.ones(grid.shape)
    bad[5, 5, 3] = 1.2
    with pytest.raises(PorosityError, match=r"\(0, 1\]") as caught:
        gas_step(model, gas, 1e-5, porosity=bad)
    assert caught.value.state is gas


def test_unconverged_pressure_solve_stops_with_the_state(scene):
    grid = scene[0]
    model = make_gas_model(grid, GasParameters(1.205, 1.81e-5, U, pressure_maxiter=1))
    gas = init_gas(model)
    eps = np.where(np.random.default_rng(1).random(grid.shape) < 0.5, 0.3, 1.0)
    with pytest.raises(PressureSolveError, match="did not converge") as caught:
        gas_step(model, gas, 1e-5, porosity=eps)
    assert caught.value.state is gas


def test_bad_parameters_name_themselves():
    with pytest.raises(ValueError, match="viscosity"):
        GasParameters(1.2, -1.0, 1.0)
    with pytest.raises(ValueError, match="cfl"):
        GasParameters(1.2, 1e-5, 1.0, cfl=1.5)
    with pytest.raises(ValueError, match="cells_across"):
        make_grid(0.02, 0.1, 2, 4)


def test_parameters_from_the_study_settings():
    from pathlib import Path

    from attrition.io.config import load_config
    from attrition.io.settings import GasSettings, section

    config = load_config(Path(__file__).resolve().parents[2] / "config" / "config.yaml")
    params = GasParameters.from_settings(section(config, "gas", GasSettings))
    assert params.fluid_density == 1.205 and params.viscosity == 1.81e-5
    assert params.gravity[2] < 0.0
