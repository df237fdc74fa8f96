"""The sweep summary's readings of an impact histogram: quantiles and fractions against the raw
speeds, the wall and pair groups."""

import math

import numpy as np
import pytest
import xarray as xr
from hypothesis import given, settings
from hypothesis import strategies as st

from attrition.sweep.summary import (
    histogram_fraction_at_or_above,
    histogram_quantile,
    impact_statistics,
)

WIDTH = 0.5
EDGES = np.arange(0.0, 60.0 + WIDTH / 2, WIDTH)  # speed_max 60, 120 bins


def binned(speeds):
    index = np.minimum(np.searchsorted(EDGES, speeds, side="right") - 1, EDGES.size - 1)
    counts = np.bincount(index, minlength=EDGES.size)
    lower = EDGES.copy()  # the last entry: the open bin's lower edge
    return counts, lower


@settings(max_examples=50, deadline=None)
@given(
    st.lists(st.floats(0.0, 59.9), min_size=1, max_size=300),
    st.floats(0.05, 0.95),
)
def test_a_quantile_lies_within_a_bin_of_the_raw_speeds_quantile(speeds, q):
    speeds = np.array(speeds)
    counts, lower = binned(speeds)
    estimate = histogram_quantile(counts, lower, WIDTH, q)
    exact = np.quantile(speeds, q, method="inverted_cdf")
    assert abs(estimate - exact) <= WIDTH + 1e-9


@settings(max_examples=50, deadline=None)
@given(st.lists(st.floats(0.0, 80.0), min_size=1, max_size=300), st.integers(0, 120))
def test_the_fraction_above_a_bin_edge_is_exact(speeds, k):
    speeds = np.array(speeds)
    counts, lower = binned(speeds)
    speed = EDGES[k]
    assert histogram_fraction_at_or_above(counts, lower, WIDTH, speed) == pytest.approx(
        np.mean(speeds >= speed), abs=1e-12
    )


def test_no_impacts_give_nan_and_a_quantile_in_the_open_bin_is_nan():
    counts, lower = binned(np.array([70.0, 80.0, 1.0]))
    assert math.isnan(histogram_quantile(counts, lower, WIDTH, 0.9))
    empty = np.zeros_like(counts)
    assert math.isnan(histogram_quantile(empty, lower, WIDTH, 0.5))
    assert math.isnan(histogram_fraction_at_or_above(empty, lower, WIDTH, 4.0))


def test_wall_and_pair_impacts_are_grouped_by_target():
    speeds = {
        "pipe": np.array([1.0, 2.0, 5.0]),
        "bottom": np.array([]),
        "top": np.array([8.0, 14.0]),
        "particle": np.array([3.0, 13.0, 20.0, 30.0]),
    }
    histogram = np.array([binned(v)[0] for v in speeds.values()])
    logged = np.array([v.size for v in speeds.values()])
    run = xr.Dataset(
        {
            "impact_speed_histogram": (("target", "speed_bin"), histogram),
            "impacts_logged": ("target", logged),
            "mean_impact_speed": (
                "target", [v.mean() if v.size else np.nan for v in speeds.values()]
            ),
            "impacts_above_chipping_speed": (
                "target", [int(np.sum(v >= 4.0)) for v in speeds.values()]
            ),
        },
        coords={"target": list(speeds), "speed_lower": ("speed_bin", EDGES)},
        attrs={"chipping_speed": 4.0},
    )  # fmt: skip
    stats = impact_statistics(run, chipping_speed=4.0, fragmentation_speed=13.0)
    walls = np.concatenate([speeds["pipe"], speeds["top"]])
    pairs = speeds["particle"]
    assert stats["wall_impact_count"] == 5 and stats["pair_impact_count"] == 4
    assert stats["wall_mean_impact_speed"] == pytest.approx(walls.mean())
    assert stats["pair_mean_impact_speed"] == pytest.approx(pairs.mean())
    assert stats["wall_fraction_above_chipping"] == pytest.approx(3 / 5)
    assert stats["pair_fraction_above_fragmentation"] == pytest.approx(3 / 4)
    assert stats["fraction_above_fragmentation"] == pytest.approx(4 / 9)
    assert stats["fraction_above_chipping"] == pytest.approx(6 / 9)
    with pytest.raises(ValueError, match="chipping speed"):
        impact_statistics(run, chipping_speed=3.0, fragmentation_speed=13.0)
