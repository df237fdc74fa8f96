"""The lack-of-fit verdict: the exact runs test, and the verdict and AIC comparison on synthetic
data drawn from Eq. 2 (Eq. 1 describes them and is preferred) and from the population balance
(Eq. 1 does not describe them; the population balance is preferred)."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from psd_data import as_data

from attrition.figures.psd import psd_figure
from attrition.fitting.lack_of_fit import runs_test
from attrition.fitting.population_balance import pbm_model
from attrition.fitting.psd import fit_size_distributions
from attrition.fitting.psd_comparison import compare_models, comparison_dataset
from attrition.literature.psd import in_log_size
from attrition.model import diffusion

X = np.append(np.geomspace(0.05, 0.95, 30), 1.0)
TIMES = np.array([0.0, 30.0, 60.0, 120.0, 240.0, 480.0, 960.0])
NOISE = 0.05  # relative, of each class mass


@pytest.mark.parametrize(("n1", "n2"), [(4, 5), (6, 3), (5, 5)])
def test_the_runs_p_value_is_exact(n1, n2):
    """P(R <= r) against every arrangement of n1 + and n2 - signs."""
    n = n1 + n2
    arrangements = [np.where(np.isin(np.arange(n), plus), 1.0, -1.0)
                    for plus in itertools.combinations(range(n), n1)]  # fmt: skip
    runs = np.array([1 + np.count_nonzero(a[1:] != a[:-1]) for a in arrangements])
    for arrangement in arrangements[:: max(1, len(arrangements) // 15)]:
        r, expected, p = runs_test(arrangement)
        assert p == pytest.approx(np.mean(runs <= r), rel=1e-12)
        assert expected == pytest.approx(np.mean(runs), rel=1e-12)
    assert runs_test(np.ones(10))[2] == pytest.approx(2 * 0.5**10)


def noisy(W, seed):
    """W with its class masses (the differences along size) measured with NOISE relative
    error, as sieve weights or an instrument's densities are: monotonic, 1 at d0, and errors
    correlated along size in W, independent in the class masses."""
    masses = np.diff(W, axis=1, prepend=0.0)
    rng = np.random.default_rng(seed)
    masses = np.clip(masses * (1.0 + NOISE * rng.standard_normal(W.shape)), 0.0, None)
    out = np.cumsum(masses, axis=1)
    out[1:] /= out[1:, -1:]
    out[0] = W[0]
    return out


def eq2_data(seed=1):
    W = np.array([diffusion.weight_fraction(X, t, 2e-4) for t in TIMES])
    W[0] = 0.0  # the single-size feed: all the mass at d0
    return as_data(X, noisy(W, seed), TIMES)


def pbm_data(seed=2):
    truth = {"S1": 3e-3, "alpha": 1.0, "phi": 0.4, "gamma": 0.8, "beta": 3.0}
    W = pbm_model(as_data(X, np.zeros((TIMES.size, X.size)), TIMES), truth)
    return as_data(X, noisy(W, seed), TIMES)


@pytest.mark.parametrize("seed", [1, 5])
def test_data_from_eq_2_are_described_by_eq_1_and_it_is_preferred(seed):
    comparison = compare_models(eq2_data(seed))
    assert comparison.eq1_verdict.describes
    assert comparison.eq1_verdict.sentence.startswith("Eq. 1 describes these data:")
    assert comparison.preferred == "Eq. 1"
    assert comparison.eq1_aic < comparison.pbm.aic - 10
    assert comparison.eq1_bic < comparison.pbm.bic


@pytest.mark.parametrize("seed", [2, 7])
def test_data_from_the_population_balance_are_not_described_by_eq_1(seed):
    data = pbm_data(seed)
    comparison = compare_models(data)
    sentence = comparison.eq1_verdict.sentence
    assert not comparison.eq1_verdict.describes
    assert sentence.startswith("Eq. 1 does not describe these data: ")
    assert "runs test" in sentence and "% of the variance" in sentence
    assert comparison.pbm_verdict.describes
    assert comparison.preferred == "population balance"
    assert comparison.pbm.aic < comparison.eq1_aic - 10
    ds = comparison_dataset(data, comparison)
    assert ds.attrs["eq1_verdict"] == sentence and ds.attrs["eq1_describes"] == 0
    assert ds.attrs["preferred_by_aic"] == "population balance"
    assert np.isfinite(ds.eq1_runs_p.values[1:]).all()
    assert (ds.eq1_runs_p.values[1:] < ds.eq1_runs_p.attrs["level_per_time"]).any()


def test_a_fit_whose_interval_reaches_the_bound_says_D_is_not_determined():
    """Every later time near its steady state W = x: D is only bounded below."""
    x = np.linspace(0.05, 1.0, 20)
    t = np.array([0.0, 1000.0, 2000.0])
    W = np.array([diffusion.weight_fraction(x, s, 2e-3) for s in t])
    W[0] = 0.0
    measured = np.clip(W + 0.02 * np.random.default_rng(0).standard_normal(W.shape), 0.0, 1.0)
    measured[0], measured[:, -1] = 0.0, 1.0
    fit = fit_size_distributions(as_data(x, measured, t))
    assert fit.converged and not fit.determined
    assert fit.message.startswith("D is not determined: its 95 % interval reaches the bound")
    assert "the data say only D >" in fit.message
    data = as_data(x, measured, t)
    ds = comparison_dataset(data, compare_models(data, population_balance=False))
    assert ds.attrs["D_determined"] == 0
    assert "D is not determined" in psd_figure(ds).axes[0].get_title()


def test_the_log_size_variant_is_labelled_and_relates_its_D():
    data = in_log_size(pbm_data())
    # d_min one class below the smallest size: x = ln(d / d_min) / ln(d0 / d_min)
    assert data.x[0] == pytest.approx(math.log(X[1] / X[0]) / math.log(X[1] / X[0] ** 2))
    assert data.x[-1] == 1.0
    comparison = compare_models(data, population_balance=False)
    ds = comparison_dataset(data, comparison)
    assert ds.attrs["eq1_name"] == "Eq. 1 in log size (not the paper's model)"
    assert comparison.eq1_verdict.sentence.startswith("Eq. 1 in log size (not the paper's model)")
    assert float(ds.D_ln) == pytest.approx(comparison.eq1.D * math.log(data.d0 / data.d_min) ** 2)


def test_a_verdict_that_rejects_by_chi_square_and_runs_names_each_test_once():
    """Residuals in long stretches of one sign and far above the replicates' uncertainty: the
    sentence gives the chi-square once, as its own reason, and the runs test once."""
    from attrition.fitting.lack_of_fit import verdict

    size = np.linspace(1e-5, 1e-4, 20)
    time = np.array([0.0, 60.0, 120.0])
    initial = np.linspace(0.0, 1.0, 20)
    measured = np.vstack([initial, initial * 0.9, initial * 0.8])
    residual = np.vstack([np.full(20, np.nan), np.r_[np.full(10, 0.05), np.full(10, -0.05)],
                          np.r_[np.full(10, 0.04), np.full(10, -0.04)]])  # fmt: skip
    result = verdict("Eq. 1", time, size, measured, residual, initial, chi_square=(500.0, 38))
    assert not result.describes
    assert result.sentence.count("chi-square") == 1, result.sentence
    assert result.sentence.count("runs test") == 1, result.sentence
