"""The sweep's analysis on data whose answer is known: each law recovered from its own curve and
preferred by AIC, explained variance at its limits, the best velocity of a known scaling."""

import math

import numpy as np
import pytest
import xarray as xr

from attrition.bend.variants import PAPER_D
from attrition.sweep.laws import (
    LAWS,
    best_velocity,
    fit_laws,
    seed_scatter,
    variance_explained,
    variance_explained_with,
)

RNG = np.random.default_rng(12)
T = np.geomspace(0.05, 5.0, 40)
NOISE = 0.02  # log10 units


def noisy(log10_D):
    return log10_D + NOISE * RNG.standard_normal(log10_D.size)


@pytest.mark.parametrize(
    "law, truth",
    [
        ("power", {"log10_A": -2.0, "b": 1.5}),
        ("threshold", {"log10_A": -1.5, "b": 0.8, "T_c": 0.04}),
        ("activation", {"log10_A": -0.5, "T_a": 0.6}),
    ],
)
def test_each_law_is_recovered_from_its_own_curve_and_preferred_by_aic(law, truth):
    function = LAWS[law][0]
    fitted = fit_laws(T, noisy(function(T, **truth)))
    for name, value in truth.items():
        assert fitted[law][name] == pytest.approx(value, rel=0.1, abs=0.01), name
    assert fitted[law]["rms"] < 2 * NOISE
    assert fitted[law]["delta_aic"] < 2.0  # the truth is (one of) the best
    if law == "activation":
        assert fitted["power"]["delta_aic"] > 10.0
    assert sum(fitted[name]["weight"] for name in LAWS) == pytest.approx(1.0)


def test_a_sharp_threshold_is_told_from_a_power_law():
    truth = {"log10_A": -1.0, "b": 0.5, "T_c": 0.045}
    fitted = fit_laws(T, noisy(LAWS["threshold"][0](T, **truth)))
    assert fitted["power"]["delta_aic"] > 10.0
    assert fitted["threshold"]["weight"] > 0.99


def test_too_few_points_give_no_law_and_say_why():
    fitted = fit_laws(T[:2], np.array([-2.0, -1.0]))
    for law in LAWS:
        assert math.isnan(fitted[law]["aic"])
        assert "not fitted" in fitted[law]["message"]


def _summary(D, x):
    dims = ("velocity", "restitution", "seed")
    shape = D.shape
    coords = {
        "velocity": np.arange(1.0, shape[0] + 1),
        "restitution": np.linspace(0.1, 0.9, shape[1]),
        "seed": np.arange(shape[2]),
    }
    return xr.Dataset({"D_rise": (dims, D), "x": (dims, x)}, coords=coords)


def test_explained_variance_is_one_on_a_line_and_small_on_noise():
    x = np.geomspace(0.1, 10.0, 24).reshape(4, 3, 2)
    line = _summary(3e-3 * x**1.7, x)
    exact = variance_explained(line, "D_rise", "x")
    assert exact["r_squared"] == pytest.approx(1.0, abs=1e-12)
    assert exact["slope"] == pytest.approx(1.7)
    unrelated = _summary(10 ** RNG.standard_normal(24).reshape(4, 3, 2), x)
    assert variance_explained(unrelated, "D_rise", "x")["r_squared"] < 0.3


def test_runs_without_attrition_or_stopped_early_are_left_out_not_taken_as_numbers():
    x = np.geomspace(0.1, 10.0, 24).reshape(4, 3, 2)
    D = 3e-3 * x**1.7
    D[0, 0, :] = np.nan  # failed fits
    D[1, 0, 0] = 0.0
    assert variance_explained(_summary(D, x), "D_rise", "x")["n"] == 21
    stopped = _summary(D, x).assign(completed=(("velocity", "restitution", "seed"),
                                               np.ones(D.shape, np.int8)))  # fmt: skip
    stopped["completed"][2, 1, 1] = 0  # a bend the springs could not carry: its D is partial
    assert variance_explained(stopped, "D_rise", "x")["n"] == 20


def test_best_velocity_finds_the_velocity_of_a_known_scaling():
    velocities = np.array([14.0, 17.0, 20.0, 25.0, 30.0])
    restitutions = np.array([0.06, 0.3, 0.4, 0.9])
    U_star = 22.0
    D = np.array(
        [[PAPER_D.get(e, 0.5) * (U / U_star) ** 3 for e in restitutions] for U in velocities]
    )
    mean = xr.DataArray(
        D, dims=("velocity", "restitution"),
        coords={"velocity": velocities, "restitution": restitutions},
    )  # fmt: skip
    best = best_velocity(mean, fine_points=2001)
    assert best["velocity"] == pytest.approx(U_star, rel=0.01)
    assert best["grid_velocity"] == 20.0
    assert best["rms"] < 0.01
    assert np.allclose(best["ratio"], 1.0, atol=0.03)
    assert np.allclose(best["matching_velocity"], U_star, rtol=0.01)
    assert list(best["paper_restitution"]) == [0.06, 0.3, 0.4]


def test_seed_scatter_is_the_pooled_spread_of_log_d_between_seeds():
    x = np.ones((3, 2, 4))
    spread = 0.1 * np.array([-1.0, 1.0, -1.0, 1.0])  # sample std 0.1155 per point
    D = 1e-2 * 10 ** (np.arange(6.0).reshape(3, 2, 1) + spread)
    D[0, 0, 0] = np.nan  # a failed fit drops out of its point only
    expected = math.sqrt((5 * 0.04 + np.sum((spread[1:] - spread[1:].mean()) ** 2)) / 17)
    assert seed_scatter(_summary(D, x), "D_rise") == pytest.approx(expected)


def test_a_second_variable_adds_nothing_when_d_collapses_on_the_first():
    x = np.geomspace(0.1, 10.0, 24).reshape(4, 3, 2)
    collapsed = _summary(3e-3 * x**1.7, x)
    assert variance_explained_with(collapsed, "D_rise", "x") == pytest.approx(1.0)
    e = collapsed.restitution.broadcast_like(collapsed.x)
    split = _summary((3e-3 * x**1.7 * (e / 0.1) ** 2).values, x)  # D depends on e too
    alone = variance_explained(split, "D_rise", "x")["r_squared"]
    assert alone < 0.95
    assert variance_explained_with(split, "D_rise", "x") == pytest.approx(1.0)
