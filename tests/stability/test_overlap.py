"""The DEM overlap atlas: the engine's largest overlap against the damped oscillator's, where
spheres pass through each other, and the overlap guards stopping runs before they do."""

from __future__ import annotations

import math

import numpy as np
import pytest

from attrition.dem.spheres import sphere_mass
from attrition.figures.stability.overlap import plot
from attrition.io.config import default_config_path, load_config
from attrition.io.settings import BendSettings, DemSceneSettings, section
from attrition.stability import overlap

CONFIG = load_config(default_config_path())
SCENE = section(CONFIG, "dem.scene", DemSceneSettings)
BEND = section(CONFIG, "bend", BendSettings)
X = (0.1, 0.5, 1.5, 3.0, 6.0, 12.0)
E = (0.06, 0.9)


@pytest.fixture(scope="module")
def atlas():
    swept = overlap.OverlapRanges(reduced_speeds=X, restitutions=E, phases=(0.37,), dt_ratio=0.01)
    return overlap.overlap_atlas(SCENE, BEND, swept)


def test_single_contacts_overlap_exactly_as_the_damped_oscillator(atlas):
    """Below pass-through the largest overlap of one contact is x f(zeta), to 1e-3."""
    for contact in ("particle-wall", "particle-particle", "piece-particle"):
        d = atlas.sel(contact=contact)
        ok = d.passed_through.values == 0
        ratio = d.largest_overlap.values[ok] / d.exact_overlap.values[ok]
        assert ok.sum() >= 6 and np.allclose(ratio, 1.0, atol=1e-3), contact


def test_spheres_pass_through_where_the_overlap_reaches_the_sum_of_the_radii(atlas):
    """Two spheres pass through each other once x f(zeta) exceeds (r_a + r_b) / r_small."""
    r, r_p = 0.5 * SCENE.diameter, 0.5 * BEND.pieces.min_diameter
    depth = {"particle-particle": 2.0, "piece-particle": (r + r_p) / r_p}
    for contact, reach in depth.items():
        d = atlas.sel(contact=contact)
        expected = d.exact_overlap.values > reach
        assert np.array_equal(d.passed_through.values.astype(bool), expected), contact
    assert not atlas.passed_through.sel(contact="particle-wall").any()


def test_a_piece_at_the_wall_is_overrun_near_one_reduced_speed(atlas):
    """The particle reaches the wall through the piece where the piece's two overlaps add up
    to its diameter: x = v sqrt(m/(2 k)) / r_p near 1 (the piece's mass and dashpots aside)."""
    passed = atlas.passed_through.sel(contact="piece-at-wall").values.astype(bool)
    x = np.array(X)
    assert not passed[:, x < 0.9].any() and passed[:, x > 1.4].all()


def test_every_guard_stops_a_run_before_the_spheres_pass_through(atlas):
    """Wherever one step is shorter than a radius (the guard cannot see a pass-through within
    a step, which here needs v dt > 1.1 r: hundreds of m/s)."""
    first = atlas.guard_stops_first.values
    passed = np.broadcast_to(atlas.passed_through.values.astype(bool)[..., None], first.shape)
    short = np.broadcast_to((atlas.step_travel.values < 1.0)[..., None], first.shape)
    assert (short & passed).any()
    assert np.all(first[short & passed] == 1) and np.all(first[~passed] == -1)
    guards = atlas.guard_reduced_speed.values
    failures = atlas.failure_reduced_speed.values[..., None]
    assert np.all(~np.isfinite(failures) | (guards <= failures))


def test_the_atlas_describes_every_variable_and_its_speeds(atlas):
    for name, var in atlas.variables.items():
        assert "long_name" in var.attrs, name
    r = 0.5 * SCENE.diameter
    m = float(sphere_mass(r, SCENE.density))
    wall = atlas.impact_speed.sel(contact="particle-wall").values
    assert wall == pytest.approx(np.array(X) * r / math.sqrt(m / SCENE.stiffness_normal))


def test_the_figure_is_drawn(atlas, tmp_path, drawn_png):
    path = tmp_path / "overlap.png"
    plot(atlas).savefig(path, dpi=40)
    drawn_png(path, width_in=16, height_in=4.8, dpi=40)
