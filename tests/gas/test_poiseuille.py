"""The empty pipe at low Reynolds number: the steady profile and pressure gradient approach
Poiseuille's as the grid is refined, at second order or better (the measured order is asserted
as at least 2 - 0.1); continuity holds to the solver tolerance at every step."""

from __future__ import annotations

import pytest

from attrition.gas.benchmark import poiseuille_study

GRIDS = (8, 12, 16, 24)


@pytest.fixture(scope="module")
def study():
    return poiseuille_study(GRIDS)  # U_s = 0.01 m/s in air: Re_D = 27


def test_pressure_gradient_and_profile_converge_at_second_order(study):
    assert study.attrs["order_pressure_gradient"] >= 1.9
    assert study.attrs["order_profile_l2"] >= 1.9
    assert study.attrs["order_profile_max"] >= 1.9
    finest = study.sel(cells_across=GRIDS[-1])
    assert abs(float(finest.pressure_gradient_error)) < 1e-3
    assert float(finest.profile_max_error) < 1e-3
    errors = abs(study.pressure_gradient_error.values)
    assert errors[-1] < errors[0] / 10.0


def test_continuity_holds_at_every_step(study):
    assert float(study.max_continuity_residual.max()) < 1e-9


def test_momentum_budget_of_the_empty_pipe_closes(study):
    # G pi R^2 L + gas weight = wall shear: within 2 % on every grid, better as it refines
    assert float(abs(study.budget_error).max()) < 0.02
    assert abs(float(study.budget_error[-1])) < abs(float(study.budget_error[0]))
    # the wall shear is the viscous force the step applies: the steady budget closes to the
    # steadiness of the run and rounding
    assert float(abs(study.budget_error).max()) < 1e-10
