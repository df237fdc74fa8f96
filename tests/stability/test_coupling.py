"""The coupling atlas: the held drag's exact bound (Jury's test on the recursion of the DEM's
velocity Verlet) is what the real DEM shows, the response times are right in the Stokes limit,
the CFL guard refuses long intervals, and the bisection brackets the crossing."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from attrition.figures.stability.coupling import plot
from attrition.io.config import default_config_path, load_config
from attrition.io.settings import DemSceneSettings, GasSettings, section
from attrition.stability import coupling as atlas


@pytest.fixture(scope="module")
def study():
    config = load_config(default_config_path())
    return section(config, "dem.scene", DemSceneSettings), section(config, "gas", GasSettings)


@settings(max_examples=60, deadline=None)
@given(st.integers(2, 10**6), st.floats(1e-7, 1e-3), st.floats(1e-3, 10.0))
def test_root_leaves_the_unit_circle_exactly_at_the_bound(interval, dt, tau):
    bound = atlas.held_drag_bound(dt, tau)
    root = atlas.held_drag_root(interval, dt, tau)
    if interval < bound * (1 - 1e-6):
        assert root < 1.0
    elif interval > bound * (1 + 1e-6):
        assert root > 1.0


def test_stokes_limit_of_the_response_times(study):
    scene, gas = study
    tiny = dataclasses.replace(scene, diameter=2e-7)
    times = atlas.linear_response_time(tiny, gas)
    # Di Felice's Eq. 11 at Re -> 0: c_d = 4.8^2 / Re = 23.04 / Re against Stokes' 24 / Re
    assert times.drag / times.stokes == pytest.approx(
        24.0 / 23.04, rel=2e-4
    )  # the 0.63 term: O(Re^0.5)
    assert times.linear == pytest.approx(times.drag, rel=2e-2)
    study_times = atlas.linear_response_time(scene, gas)
    assert study_times.linear < study_times.drag < study_times.stokes


def test_the_dem_follows_the_recursion_on_both_sides_of_the_bound(study):
    scene, gas = study
    times = atlas.linear_response_time(scene, gas)
    dt = float(scene.time_step)
    bound = atlas.held_drag_bound(dt, times.linear)
    for fraction in (0.6, 1.15):
        n = round(fraction * bound)
        measured = atlas.held_drag_amplification(scene, gas, n, cycles=4)
        assert measured == pytest.approx(atlas.held_drag_root(n, dt, times.linear), rel=5e-3)
        assert (measured > 1.0) == (fraction > 1.0)


def test_the_cfl_check_refuses_a_long_interval(study):
    scene, gas = study
    short = atlas.coupled_run(scene, gas, 10, n_particles=20, steps=100, sample=100)
    assert not short.refused and not short.failure
    long = atlas.coupled_run(scene, gas, 200, n_particles=20, steps=200, sample=200)
    assert long.refused and not long.failure  # refused, then run with the check off
    assert np.isfinite(long.diagnostics["slip_velocity"])
    assert np.isfinite(short.diagnostics["slip_velocity"])


@settings(max_examples=30, deadline=None)
@given(st.floats(3.0, 900.0), st.integers(0, 8))
def test_bisection_brackets_the_crossing(crossing, bisections):
    def measure(n: int) -> float:
        return n / crossing

    grid = np.array([1, 10, 100, 1000])
    low, high = atlas.measured_bound(grid, grid / crossing, measure, bisections)
    assert measure(low) < 1.0 <= measure(high)
    assert low < crossing <= high


def test_atlas_is_described_and_drawn(study):
    scene, gas = study
    ranges = atlas.CouplingAtlasRanges((1, 5), 20, 10, 5, (20000, 100000), 4, bisections=1)
    ds = atlas.coupling_atlas(scene, gas, ranges)
    for name, var in {**ds.data_vars, **ds.coords}.items():
        if var.dtype.kind in "fiu":
            assert "units" in var.attrs and "long_name" in var.attrs, name
    assert int(ds.held_bound_stable) < float(ds.held_bound_theory) <= int(ds.held_bound_unstable)
    assert plot(ds).axes


@settings(max_examples=30, deadline=None)
@given(st.floats(2e-6, 3e-3))
def test_the_held_drag_guard_refuses_before_the_exact_bound(study, diameter):
    """cfd_dem.check_held_drag refuses (interval - 1) dt >= m / beta: at or before the exact
    bound (interval - 1) dt = 2 tau_lin of the held drag, for every particle size."""
    from types import SimpleNamespace

    from attrition.conveying.cfd_dem import check_held_drag

    scene, gas = study
    times = atlas.linear_response_time(dataclasses.replace(scene, diameter=diameter), gas)
    dt = float(scene.time_step)
    exact = atlas.held_drag_bound(dt, times.linear)
    rate = np.array([1.0 / times.drag])  # beta / m at the terminal slip
    first_refused = int(np.ceil(1.0 + times.drag / dt))
    assert first_refused <= np.ceil(exact)
    for interval in (first_refused, first_refused + 1, max(int(np.ceil(exact)), 2)):
        with pytest.raises(ValueError, match="held drag would be unstable"):
            check_held_drag(
                SimpleNamespace(interval=interval, particles=SimpleNamespace(time_step=dt)),
                rate,
                np.ones(1),
            )
    if first_refused > 2:
        check_held_drag(
            SimpleNamespace(interval=first_refused - 1, particles=SimpleNamespace(time_step=dt)),
            rate,
            np.ones(1),
        )
