"""The finite-difference solver of Eq. 1 against Eqs. 2-3: convergence order and stability."""

import numpy as np
import pytest

from attrition import model
from attrition.io.settings import PdeVerificationSettings
from attrition.model import pde, studies

POINTS = [41, 81, 161, 321]


@pytest.fixture(scope="module")
def verification():
    return studies.pde_verification(
        PdeVerificationSettings(
            tau_end=0.1,
            space_points=tuple(POINTS),
            courant_cn=0.25,
            lambda_ftcs=0.4,
            rannacher_steps=4,
        )
    )


def test_crank_nicolson_second_order_in_space_and_time(verification):
    orders = verification.order_max_error.sel(scheme="crank_nicolson").values
    assert orders.min() >= 1.9
    assert verification.order_attrited_fraction.sel(scheme="crank_nicolson").min() >= 1.9


def test_ftcs_second_order_at_fixed_diffusion_number(verification):
    assert verification.order_max_error.sel(scheme="ftcs").min() >= 1.9


def test_plain_crank_nicolson_does_not_converge_from_the_discontinuous_start(verification):
    """Without the backward-Euler start the grid-scale error of the jump at x = 1 survives."""
    plain = verification.max_error.sel(scheme="crank_nicolson_plain").values
    assert plain.min() > 1e-2
    assert verification.max_error.sel(scheme="crank_nicolson").values[-1] < 1e-4


def test_crank_nicolson_second_order_in_time_alone():
    """Fixed grid; the reference is the same grid with a 64x smaller step (space error cancels)."""
    n_points, tau = 201, 0.1
    fine = pde.solve(scheme="crank_nicolson", n_points=n_points, dt=tau / 1280, t_end=tau)
    steps = np.array([tau / 10, tau / 20, tau / 40])
    errors = np.array(
        [
            np.abs(
                pde.solve(
                    scheme="crank_nicolson", n_points=n_points, dt=dt, t_end=tau
                ).weight_fraction
                - fine.weight_fraction
            ).max()
            for dt in steps
        ]
    )
    assert studies.observed_order(steps, errors).min() >= 1.9


def test_ftcs_first_order_in_time_alone():
    n_points, tau = 41, 0.1
    dx = 1 / (n_points - 1)
    fine = pde.solve(scheme="ftcs", n_points=n_points, dt=0.4 * dx**2 / 32, t_end=tau)
    steps = 0.4 * dx**2 / np.array([1, 2, 4])
    errors = np.array(
        [
            np.abs(
                pde.solve(scheme="ftcs", n_points=n_points, dt=dt, t_end=tau).weight_fraction
                - fine.weight_fraction
            ).max()
            for dt in steps
        ]
    )
    assert studies.observed_order(steps, errors).min() >= 0.9


def test_ftcs_above_its_stability_limit_is_refused_with_the_numbers():
    with pytest.raises(ValueError, match=r"D dt / dx\^2 = 0\.6 exceeds its stability limit 0\.5"):
        pde.solve(scheme="ftcs", n_points=11, dt=0.006, t_end=0.06)


@pytest.mark.parametrize("diffusion_number", [1e2, 1e4])
def test_crank_nicolson_stays_bounded_at_huge_steps(diffusion_number):
    """Unconditional stability, and the Rannacher start keeps W within [0, 1]."""
    n_points = 101
    dx = 1 / (n_points - 1)
    solution = pde.solve(
        scheme="crank_nicolson", n_points=n_points, dt=diffusion_number * dx**2, t_end=20.0
    )
    assert np.all(solution.weight_fraction >= -1e-12)
    assert np.all(solution.weight_fraction <= 1 + 1e-12)
    assert solution.attrited_fraction == pytest.approx(0.5, abs=1e-4)


def test_plateau_and_short_time_limit_from_the_pde():
    """The solver, knowing nothing of Eq. 3, finds W' -> 1/2 and W' ~ 2 sqrt(D t / pi)."""
    late = pde.solve(scheme="crank_nicolson", n_points=101, dt=0.01, t_end=5.0)
    assert late.attrited_fraction == pytest.approx(0.5, abs=1e-4)
    early = pde.solve(scheme="crank_nicolson", n_points=2001, dt=1e-6, t_end=1e-4)
    assert early.attrited_fraction == pytest.approx(model.short_time_limit(1e-4, 1.0), rel=2e-3)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"scheme": "leapfrog"}, "scheme"),
        ({"n_points": 2}, "n_points"),
        ({"dt": -1.0}, "dt"),
        ({"t_end": 0.0}, "t_end"),
        ({"D": float("nan")}, "D"),
        ({"rannacher_steps": -1}, "rannacher_steps"),
    ],
)
def test_bad_arguments_are_refused(kwargs, name):
    arguments = {"scheme": "crank_nicolson", "n_points": 11, "dt": 1e-3, "t_end": 0.1, **kwargs}
    with pytest.raises(ValueError, match=name):
        pde.solve(**arguments)
