"""The PDE atlas: FTCS grows as its highest mode above 1/2, its guard refuses before the measured
failure, and what the solver accepts is within 1 % of Eq. 3."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from matplotlib.figure import Figure

from attrition.figures.stability import pde as pde_figure
from attrition.model import pde
from attrition.stability import pde as atlas

TAU = 0.1


@pytest.mark.parametrize("number", [0.55, 0.6, 0.7])
def test_ftcs_above_its_limit_grows_as_its_highest_mode(number):
    growth = atlas.ftcs_errors(number, 21, TAU)[2]
    assert growth == pytest.approx(atlas.highest_mode_amplification(number, 21), rel=0.02)
    assert growth > 1.0


def test_ftcs_below_its_limit_does_not_grow():
    relative, nodal, growth = atlas.ftcs_errors(0.4, 21, TAU)
    assert nodal < 0.01
    assert growth < 1.0
    assert relative < 0.01


@settings(max_examples=30, deadline=None)
@given(n_points=st.integers(5, 2000))
def test_the_guard_is_below_the_exact_stability_limit_of_every_grid(n_points):
    """The highest mode grows only above 1 / (2 sin^2(pi M / (2 (M + 1)))) > 1/2: the guard
    at 1/2 refuses before it, on any grid."""
    limit = pde.FTCS_STABILITY_LIMIT
    assert atlas.highest_mode_amplification(limit, n_points) < 1.0


def test_ftcs_is_still_refused_above_its_guard_by_default():
    with pytest.raises(ValueError, match="FTCS is unstable"):
        pde.solve(scheme="ftcs", n_points=21, dt=0.51 / 400, t_end=TAU)


TINY = atlas.PdeGrid(points=(21, 41), ftcs_numbers=(0.45, 0.5, 0.55),
                     cn_numbers=(1.0, 5.6, 10.0, 56.0))  # fmt: skip


@pytest.fixture(scope="module")
def tiny_atlas():
    return atlas.pde_atlas(TINY, tau_end=TAU, rannacher_steps=4)


def test_atlas_guard_refuses_before_the_measured_failure(tiny_atlas):
    error = tiny_atlas.ftcs_relative_error.sel(points=21)
    accepted = tiny_atlas.ftcs_number <= pde.FTCS_STABILITY_LIMIT
    assert (error.where(accepted, drop=True) < 0.01).all()
    assert (error.where(~accepted, drop=True) > 0.01).all()
    for name, var in {**tiny_atlas.data_vars, **tiny_atlas.coords}.items():
        assert "long_name" in var.attrs, name


def test_crank_nicolson_guards_refuse_every_run_more_than_one_percent_wrong(tiny_atlas):
    """Plain Crank-Nicolson at D dt/dx^2 = 5.6-10 (nodal error 2 %) and either start with one or
    two full steps (W' 1-2 % wrong) are refused; what is accepted is within 1 %."""
    worst = np.maximum(tiny_atlas.cn_relative_error, tiny_atlas.cn_nodal_error)
    accepted = tiny_atlas.cn_accepted == 1
    assert (worst.where(accepted) < 0.01).sum() == accepted.sum()
    assert ((worst > 0.01) & accepted).sum() == 0
    assert ((worst > 0.01) & (tiny_atlas.cn_accepted == 0)).sum() >= 3  # the failures exist


def test_crank_nicolson_refuses_too_few_steps_and_an_undamped_start():
    with pytest.raises(ValueError, match="full step"):
        pde.solve(scheme="crank_nicolson", n_points=21, dt=10.0 / 400, t_end=TAU)
    with pytest.raises(ValueError, match="grid-scale oscillation"):
        pde.solve(scheme="crank_nicolson", n_points=41, dt=10.0 / 1600, t_end=TAU,
                  rannacher_steps=0)  # fmt: skip
    # the same steps with the Rannacher start are accepted, and within 0.1 %
    solution = pde.solve(scheme="crank_nicolson", n_points=41, dt=10.0 / 1600, t_end=TAU)
    assert atlas._errors(solution, TAU)[0] < 1e-3


def test_grid_mode_damping_is_the_product_of_the_step_factors():
    a = 2.0 * 3.0 * np.sin(np.pi * 19 / 40) ** 2
    expected = (1 + a) ** -4 * (abs(1 - a) / (1 + a)) ** 7
    assert pde.grid_mode_left(3.0, 21, 4, 7) == pytest.approx(expected, rel=1e-14)


def test_figure_draws(tiny_atlas):
    assert isinstance(pde_figure.plot(tiny_atlas), Figure)
