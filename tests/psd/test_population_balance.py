"""The population balance (Austin/Reid linear breakage) against a case solved by hand, its
mass conservation, and its fit recovering its own parameters from noisy curves (synthetic data:
the curves are the model's own, drawn here)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from psd_data import as_data
from scipy.linalg import expm

from attrition.fitting.population_balance import fit_population_balance, pbm_model
from attrition.model import population_balance as pbm


def test_three_classes_follow_the_solution_by_hand():
    """Classes 1 > 2 > sink from all mass in class 1: m1 = exp(-S1 t),
    m2 = b21 S1 / (S2 - S1) (exp(-S1 t) - exp(-S2 t)), the sink the rest."""
    lower = pbm.classes_of_sizes([0.25, 0.5])  # edges 0.5, 0.25, 0
    S1, alpha, phi, gamma, beta = 0.02, 1.5, 0.3, 0.7, 2.5
    S2 = S1 * 0.5**alpha
    B31 = phi * 0.5**gamma + (1 - phi) * 0.5**beta  # products of class 1 below 0.25 = x_2
    b21 = 1.0 - B31
    t = np.array([0.0, 3.0, 30.0, 300.0])
    m = pbm.solve(pbm.rate_matrix(lower, S1, alpha, phi, gamma, beta), [1.0, 0.0, 0.0], t)
    m1 = np.exp(-S1 * t)
    m2 = b21 * S1 / (S2 - S1) * (np.exp(-S1 * t) - np.exp(-S2 * t))
    np.testing.assert_allclose(m[:, 0], m1, rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(m[:, 1], m2, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(m[:, 2], 1 - m1 - m2, rtol=1e-12, atol=1e-15)


def test_two_classes_by_hand_and_equal_rates_through_expm():
    lower = pbm.classes_of_sizes([0.5])
    m = pbm.solve(pbm.rate_matrix(lower, 0.1, 1.0, 0.5, 1.0, 2.0), [0.7, 0.3], [0.0, 5.0])
    np.testing.assert_allclose(m[1], [0.7 * np.exp(-0.5), 1 - 0.7 * np.exp(-0.5)], rtol=1e-14)
    # alpha = 0: every class breaks at S1, the eigen-decomposition is defective
    lower = pbm.classes_of_sizes(np.geomspace(0.1, 0.9, 8))
    A = pbm.rate_matrix(lower, 0.01, 0.0, 0.4, 0.8, 3.0)
    m0 = np.r_[1.0, np.zeros(8)]
    np.testing.assert_allclose(pbm.solve(A, m0, [50.0])[0], expm(50.0 * A) @ m0, atol=1e-15)


@pytest.mark.parametrize("alpha", [0.0, 0.7, 3.0])
def test_mass_is_conserved_to_round_off(alpha):
    lower = pbm.classes_of_sizes(np.geomspace(0.01, 0.95, 60))
    A = pbm.rate_matrix(lower, 5e-3, alpha, 0.35, 0.6, 4.0)
    np.testing.assert_allclose(A.sum(axis=0), 0.0, atol=1e-17)
    b = pbm.breakage_matrix(lower, 0.35, 0.6, 4.0)
    np.testing.assert_allclose(b[:, :-1].sum(axis=0), 1.0, rtol=1e-15)
    m0 = np.random.default_rng(3).dirichlet(np.ones(61))
    m = pbm.solve(A, m0, np.geomspace(1.0, 1e5, 12))
    assert np.abs(m.sum(axis=1) - 1.0).max() < 1e-13
    assert (m > -1e-13).all()


def test_cumulative_and_masses_are_inverse():
    W = np.array([[0.1, 0.3, 0.3, 0.9], [0.0, 0.0, 0.2, 1.0]])
    np.testing.assert_allclose(pbm.cumulative_undersize(pbm.masses_of_cumulative(W)), W)


X = np.append(np.geomspace(0.05, 0.95, 24), 1.0)
TIMES = np.array([0.0, 30.0, 60.0, 120.0, 240.0, 480.0, 960.0])
NOISE = 0.002


@settings(max_examples=12, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])  # fmt: skip
@given(
    S1=st.floats(1e-3, 1e-2),
    alpha=st.floats(0.3, 2.0),
    phi=st.floats(0.2, 0.8),
    gamma=st.floats(0.4, 1.2),
    spread=st.floats(1.5, 4.0),
    seed=st.integers(0, 2**16),
)
def test_the_fit_recovers_its_own_parameters_from_noisy_curves(S1, alpha, phi, gamma, spread,
                                                                seed):  # fmt: skip
    truth = {"S1": S1, "alpha": alpha, "phi": phi, "gamma": gamma, "beta": gamma + spread}
    blank = as_data(X, np.zeros((TIMES.size, X.size)), TIMES)
    exact = pbm_model(blank, truth)
    noisy = exact + NOISE * np.random.default_rng(seed).standard_normal(exact.shape)
    noisy[0], noisy[:, -1] = exact[0], 1.0
    fit = fit_population_balance(as_data(X, np.clip(noisy, 0.0, 1.0), TIMES))
    assert fit.converged
    # the curves are recovered to the noise, the rates and the main exponents closely
    assert np.sqrt(np.nanmean(fit.residual[1:] ** 2)) < 1.3 * NOISE
    assert fit.values["S1"] == pytest.approx(S1, rel=0.05)
    assert fit.values["alpha"] == pytest.approx(alpha, abs=0.1)
    for name in ("S1", "alpha", "phi", "gamma", "beta"):
        assert abs(fit.values[name] - truth[name]) < 5 * fit.stderr[name] + 1e-3 * truth[name]
