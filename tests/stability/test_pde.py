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


TINY = atlas.PdeGrid(points=(21,), ftcs_numbers=(0.45, 0.5, 0.55), cn_numbers=(1.0, 100.0))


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


def test_figure_draws(tiny_atlas):
    assert isinstance(pde_figure.plot(tiny_atlas), Figure)
    assert np.isfinite(tiny_atlas.cn_relative_error.sel(start=4)).all()
