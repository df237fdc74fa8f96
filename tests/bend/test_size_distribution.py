"""The simulated size distribution of a bend run (attrition.bend.distribution): W(x, t) rebuilt
from the initial diameters and the piece log equals the distribution of a known population, its
integral over x is 1 minus the mass-weighted mean of x, and Eq. 2 is compared at the run's D."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr
from hypothesis import given, settings
from hypothesis import strategies as st

from attrition.bend import distribution
from attrition.bend.breakage import CHIP, FRAGMENT
from attrition.model import weight_fraction

D0 = 2.8e-3
DENSITY = 1000.0


def _mass(d):
    return DENSITY * np.pi / 6.0 * np.asarray(d) ** 3


def _run(pieces, n=4):
    """A bend file of ``n`` equal particles and the ``pieces`` (time, parent, diameter, count,
    mode), each mother shrunk (or, for a fragmentation, emptied) by her pieces' mass."""
    time, parent, diameter, count, mode = (np.array(c) for c in zip(*pieces, strict=True))
    return xr.Dataset(
        {
            "initial_diameter": ("initial_particle", np.full(n, D0)),
            "piece_time": ("piece", time.astype(float)),
            "piece_parent": ("piece", parent.astype(np.int64)),
            "piece_diameter": ("piece", diameter.astype(float)),
            "piece_count": ("piece", count.astype(np.int64)),
            "piece_mass": ("piece", count * _mass(diameter)),
            "piece_mode": ("piece", mode.astype(np.int8)),
        },
        attrs={"initial_mass": float(n * _mass(D0))},
    )


def test_population_is_mothers_less_their_pieces_and_fragments_are_gone():
    chip = 0.3 * D0
    run = _run(
        [(0.01, 0, chip, 1, CHIP), (0.02, 1, 0.5 * D0, 8, FRAGMENT), (0.5, 2, chip, 1, CHIP)]
    )
    early, late = distribution.population(run, 0.005), distribution.population(run, 0.1)
    np.testing.assert_array_equal(early.x, np.ones(4))  # nothing formed yet
    mothers = np.sort(late.x[:3])
    chipped = np.cbrt(1.0 - 0.3**3)  # particle 0 lost one chip's mass
    np.testing.assert_allclose(mothers, [chipped, 1.0, 1.0], rtol=1e-12)
    assert late.x.size == 3 + 2  # particle 1 fragmented into 8 halves: gone, her pieces in
    np.testing.assert_allclose(np.sort(late.x[3:]), [0.3, 0.5], rtol=1e-12)
    assert late.mass.sum() == pytest.approx(float(run.attrs["initial_mass"]), rel=1e-12)


@settings(max_examples=40, deadline=None)
@given(st.lists(st.floats(0.01, 1.0), min_size=1, max_size=30), st.floats(0.0, 1.0))
def test_cumulative_undersize_of_a_known_population_and_its_integral(sizes, where):
    x = np.array(sizes)
    mass = x**3  # any positive masses
    bodies = distribution.Population(x=x, mass=mass)
    expected = mass[x <= where].sum() / mass.sum()
    assert distribution.cumulative_undersize(bodies, [where])[0] == pytest.approx(
        expected, abs=1e-15
    )
    # the integral of the step function W over [0, 1] is 1 - the mass-weighted mean of x
    edges = np.concatenate(([0.0], np.sort(x), [1.0]))
    levels = distribution.cumulative_undersize(bodies, edges[:-1])
    integral = float(np.sum(levels * np.diff(edges)))
    assert integral == pytest.approx(1.0 - np.sum(mass * x) / mass.sum(), abs=1e-12)


def test_three_readings_of_W():
    run = _run([(0.01, 0, 0.3 * D0, 1, CHIP), (0.02, 1, 0.6 * D0, 4, CHIP)])
    times = np.array([0.0, 0.015, 0.03])
    read = distribution.readings(run, times, sieve_size=0.5)
    total = float(run.attrs["initial_mass"])
    chip1, chip2 = _mass(0.3 * D0), 4 * _mass(0.6 * D0)
    np.testing.assert_allclose(read["fines"], [0.0, chip1 / total, (chip1 + chip2) / total])
    np.testing.assert_allclose(read["sieve"], [0.0, chip1 / total, chip1 / total])  # 0.6 > x_s
    bodies = distribution.population(run, 0.03)
    mean_x = np.sum(bodies.mass * bodies.x) / np.sum(bodies.mass)
    assert read["mean_size"][2] == pytest.approx(1.0 - mean_x, abs=1e-15)
    assert read["mean_size"][0] == 0.0
    with pytest.raises(ValueError, match="sieve_size"):
        distribution.readings(run, times, sieve_size=1.5)


def test_eq2_distance_is_zero_for_a_population_drawn_as_eq2_and_nan_without_D():
    D, t = 0.5, 0.1
    grid = np.linspace(0.0, 1.0, 201)
    # a fine population whose cumulative distribution is Eq. 2's at these grid points
    W = np.asarray(weight_fraction(grid, t, D))
    bodies = distribution.Population(x=grid[1:], mass=np.diff(W))
    simulated, model, gap = distribution.eq2_comparison(bodies, t, D, grid)
    np.testing.assert_array_equal(model, W)
    np.testing.assert_array_equal(simulated, distribution.cumulative_undersize(bodies, grid))
    assert gap < 1e-12 + W[0]
    _, model, gap = distribution.eq2_comparison(bodies, t, float("nan"), grid)
    assert np.isnan(gap) and np.isnan(model).all()
