"""The gas atlas measures on the real step: the CFL check is off only by its keyword, growth
is found above the explicit limit and not below, the pressure solve and its guard are read
right, and the atlas is a described Dataset its figure draws."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from attrition.figures.stability.gas import plot
from attrition.gas import (
    GasParameters,
    gas_step,
    init_gas,
    make_gas_model,
    make_grid,
    stability_limits,
)
from attrition.gas.state import GasStabilityError
from attrition.io.config import default_config_path, load_config
from attrition.io.settings import DemSceneSettings, GasSettings, section
from attrition.stability import gas as atlas


@pytest.fixture(scope="module")
def model():
    grid = make_grid(0.02, 0.2, 6, 10)
    return make_gas_model(grid, GasParameters(1.205, 1.81e-5, 20.0, pressure_rtol=1e-8))


def test_the_check_is_off_only_by_its_keyword(model):
    state = init_gas(model)
    dt = 1.2 * stability_limits(model, state).combined
    with pytest.raises(GasStabilityError):
        gas_step(model, state, dt)
    new, _ = gas_step(model, state, dt, check_stability=False)
    assert np.isfinite(new.u_z).all()


def test_growth_only_above_the_explicit_limit(model):
    runs = atlas.cfl_sweep(model, init_gas(model), (0.1, 0.5, 1.5), window=0.01)
    excess = atlas.excess_growth(runs)
    assert excess[0] == 0.0
    assert excess[1] < atlas.EXCESS_GROWTH
    assert excess[2] > atlas.EXCESS_GROWTH
    failure = atlas.first_failure(
        np.array([g.cfl_number for g in runs]), excess, atlas.EXCESS_GROWTH
    )
    assert runs[1].cfl_number < failure <= runs[2].cfl_number


@settings(max_examples=25, deadline=None)
@given(
    st.lists(st.floats(0.0, 3.0), min_size=2, max_size=8, unique=True),
    st.floats(1e-3, 1.0),
)
def test_first_failure_lies_between_the_last_pass_and_the_first_failure(points, threshold):
    cfl = np.array(sorted(points))
    excess = np.linspace(-0.1, 2.0, cfl.size)  # increasing
    found = atlas.first_failure(cfl, excess, threshold)
    above = np.flatnonzero(excess > threshold)
    if above.size == 0:
        assert np.isnan(found)
    elif above[0] == 0:
        assert found == cfl[0]
    else:
        assert cfl[above[0] - 1] <= found <= cfl[above[0]]


@settings(max_examples=10, deadline=None)
@given(st.floats(1e-15, 1.0))
def test_pile_holds_its_porosity_in_the_wall_cells_only(eps_pile):
    grid = make_grid(0.02, 0.2, 8, 10)
    eps = atlas.pile_porosity(grid, eps_pile)
    pile = eps != 1.0
    assert np.all(eps[pile] == eps_pile)
    assert not np.any(pile & ~grid.cell_fluid[:, :, None])
    if eps_pile < 1.0:
        assert np.all(pile.any(axis=(0, 1)) == (np.arange(10) >= 8))
        x = grid.x[np.nonzero(pile.any(axis=(1, 2)))]
        assert np.all(x > 0.01)


def test_pressure_solve_and_its_guard(model):
    uniform = atlas.pressure_solve(model, 1.0, guard_maxiter=200)
    assert uniform.iterations == 0 and uniform.converged and not uniform.guard_refuses
    pile = atlas.pressure_solve(model, 0.36, guard_maxiter=200)
    assert pile.converged and 0 < pile.iterations < 200 and not pile.guard_refuses
    assert pile.residual < 1e-6
    tight = atlas.pressure_solve(model, 0.36, guard_maxiter=2)
    assert tight.guard_refuses and tight.converged


def test_atlas_is_described_and_drawn():
    config = load_config(default_config_path())
    gas = section(config, "gas", GasSettings)
    scene = dataclasses.replace(section(config, "dem.scene", DemSceneSettings), n_particles=50)
    ranges = atlas.GasAtlasRanges((0.2, 1.5), 0.004, (1.0, 0.36), (8,))
    ds = atlas.gas_atlas(scene, gas, ranges)
    for name, var in {**ds.data_vars, **ds.coords}.items():
        if var.dtype.kind in "fiu":
            assert "units" in var.attrs and "long_name" in var.attrs, name
    assert ds.excess_growth_per_step.sel(nominal_cfl=1.5).min() > atlas.EXCESS_GROWTH
    assert (ds.excess_growth_per_step.sel(nominal_cfl=0.2) == 0).all()
    assert ds.pressure_converged.all()
    assert plot(ds).axes
