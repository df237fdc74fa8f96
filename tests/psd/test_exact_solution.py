"""Eq. 1 solved exactly from a piecewise-linear initial profile: Eq. 2 for a single-size feed,
the Crank-Nicolson solver from a two-mode feed, exact coefficients."""

import math

import numpy as np
import pytest
from psd_data import FEED_W, FEED_X
from scipy.integrate import quad

from attrition import model
from attrition.model import initial_profile, pde

X = np.linspace(0.0, 1.0, 201)


@pytest.mark.parametrize("tau", [1e-6, 1e-4, 1e-3, 1e-2, 0.1, 1.0, 10.0])
def test_a_single_size_feed_gives_eq_2(tau):
    """W0 = 0 below x = 1 (the one point x = 1, W0(1-) = 0) is the paper's feed: Eq. 2."""
    D = 3e-3
    exact = initial_profile.weight_fraction(X, [tau / D], D, [1.0], [0.0])[0]
    assert np.abs(exact - model.weight_fraction(X, tau / D, D)).max() < 1e-10


def test_at_t_0_the_profile_is_the_initial_one_and_at_long_times_x():
    w = initial_profile.weight_fraction(X, [0.0, 1e4], 1.0, FEED_X, FEED_W)
    assert np.array_equal(w[0], initial_profile.initial_weight_fraction(X, FEED_X, FEED_W))
    assert np.abs(w[1] - X).max() < 1e-12


@pytest.mark.parametrize("n", [1, 2, 7, 40, 333])
def test_the_coefficients_are_the_integrals(n):
    b = initial_profile.sine_coefficients(FEED_X, FEED_W, n)[-1]

    def f(x):
        return float(initial_profile.initial_weight_fraction(x, FEED_X, FEED_W)) - x

    numeric = 2 * quad(lambda x: f(x) * math.sin(n * math.pi * x), 0, 1, limit=800,
                       points=list(FEED_X[:-1]))[0]  # fmt: skip
    assert b == pytest.approx(numeric, abs=1e-12)


def test_crank_nicolson_from_a_two_mode_feed_converges_to_it():
    """CN (second order) from the same profile: its error falls four-fold per halving of dx and
    dt, and the exact solution lies within CN's own discretisation error (Richardson: the fine
    grid's error is about a third of the fine-coarse difference)."""
    tau, errors, solutions = 0.02, [], []
    for n_points in (81, 161, 321):
        grid = np.linspace(0.0, 1.0, n_points)
        start = initial_profile.initial_weight_fraction(grid, FEED_X, FEED_W)
        cn = pde.solve(scheme="crank_nicolson", n_points=n_points, dt=2 * tau / (n_points - 1),
                       t_end=tau, initial=start).weight_fraction  # fmt: skip
        exact = initial_profile.weight_fraction(grid, [tau], 1.0, FEED_X, FEED_W)[0]
        errors.append(np.abs(cn - exact).max())
        solutions.append(cn)
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert orders.min() > 1.9
    richardson = np.abs(solutions[-1][::2] - solutions[-2]).max() / 3
    assert 0.5 * richardson < errors[-1] < 1.5 * richardson
    assert errors[-1] < 1e-5
