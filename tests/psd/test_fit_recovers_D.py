"""fit-psd recovers D from a two-mode feed's distributions: exactly without noise, within 1 %
with 2 % multiplicative noise (fixed seed), its interval covering the true D."""

import numpy as np
import pytest
from psd_data import D_TRUE, as_data, distributions, sizes

from attrition.fitting.psd import fit_size_distributions

X = sizes()


@pytest.mark.parametrize("weighting", ["none", "relative"])
def test_noise_free_distributions_give_D_to_the_optimiser_tolerance(weighting):
    fit = fit_size_distributions(as_data(X, distributions(X)), weighting=weighting)
    assert fit.converged
    assert fit.D == pytest.approx(D_TRUE, rel=1e-8)


def test_two_percent_multiplicative_noise_gives_D_within_one_percent():
    """Relative weighting (the estimator for an error proportional to W) over 81 size classes
    at 7 times after t = 0; 1 % is several standard errors, which the test checks too."""
    noisy = distributions(X, noise=0.02, seed=20051)
    fit = fit_size_distributions(as_data(X, noisy), weighting="relative")
    assert fit.converged
    assert abs(fit.D / D_TRUE - 1) < 0.01
    assert fit.ci_lower < D_TRUE < fit.ci_upper
    assert fit.stderr < 0.01 * D_TRUE / 3
    assert fit.n_points == 81 * 7


def test_unweighted_fit_of_the_noisy_data_covers_the_true_D():
    noisy = distributions(X, noise=0.02, seed=20051)
    fit = fit_size_distributions(as_data(X, noisy), weighting="none")
    assert fit.converged
    assert fit.ci_lower < D_TRUE < fit.ci_upper
    rms = np.sqrt(np.nanmean(fit.residual[1:] ** 2))
    assert rms == pytest.approx(np.sqrt(fit.chisqr / fit.n_points))


def test_the_profile_interval_agrees_with_the_covariance_one_where_both_hold():
    """Well-determined data: forcing the profile-likelihood interval (threshold 0) gives the
    covariance interval (the problem is nearly linear in log10 D over its width)."""
    data = as_data(X, distributions(X, noise=0.02, seed=20051))
    covariance = fit_size_distributions(data, weighting="relative")
    profile = fit_size_distributions(data, weighting="relative", profile_threshold=0.0)
    assert covariance.ci_method == "covariance, sandwich (HC2, Bell-McCaffrey dof)"
    assert profile.ci_method == "profile, sandwich-scaled (HC2)"
    width = covariance.ci_upper - covariance.ci_lower
    assert abs(profile.ci_lower - covariance.ci_lower) < 0.01 * width
    assert abs(profile.ci_upper - covariance.ci_upper) < 0.01 * width
