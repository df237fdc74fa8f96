"""impacts = walls_and_particles: a head-on particle-particle impact chips both particles at their
relative normal approach speed; with the default (walls) the same impact does nothing."""

import math

import pytest
from bend_scenes import DENSITY, DIAMETER, head_on_pair, settings

from attrition.bend import breakage
from attrition.bend.run import run_bend_state


def run(impacts: str, relative_speed: float = 6.0):
    state, scene = head_on_pair(relative_speed)
    return run_bend_state(state, scene, settings(impacts=impacts), density=DENSITY)


def test_head_on_pair_chips_both_particles_at_the_relative_speed():
    ds = run("walls_and_particles")
    pair = ds.sel(target="particle")
    assert int(pair.impacts_logged) == 1  # one contact, logged once
    assert float(pair.largest_impact_speed) == pytest.approx(6.0, rel=1e-3)
    assert ds.sizes["piece"] == 2
    assert sorted(ds.piece_parent.values.tolist()) == [0, 1]
    assert set(ds.piece_mode.values.tolist()) == {breakage.CHIP}
    speed = float(ds.piece_impact_speed[0])
    expected = (2e-4 * DENSITY * speed**2 * DIAMETER**4) ** (1 / 3)  # Eq. 19
    assert ds.piece_diameter.values == pytest.approx([expected, expected], rel=1e-12)
    assert float(ds.attrited_fraction[-1]) == pytest.approx((expected / DIAMETER) ** 3, rel=1e-12)
    initial = float(ds.attrs["initial_mass"])
    total = float(ds.particle_mass[-1]) + float(ds.piece_mass.sum())
    assert abs(total - initial) / initial <= 1e-12
    assert ds.attrs["impacts_counted_targets"] == "pipe, bottom, top, particle"
    assert "relative normal approach speed" in ds.attrs["pair_impact_speed"]


def test_the_same_impact_counts_for_nothing_when_only_walls_count():
    ds = run("walls")
    assert int(ds.sel(target="particle").impacts_logged) == 0  # pairs are not even logged
    assert ds.sizes["piece"] == 0
    assert float(ds.attrited_fraction[-1]) == 0.0
    assert math.isclose(float(ds.particle_mass[-1]), float(ds.attrs["initial_mass"]))
