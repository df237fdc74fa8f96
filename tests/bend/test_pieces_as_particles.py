"""fragments = particles: chips and fragments enter the flow as DEM particles of their own size
and mass, the time step follows the lightest, mass stays in the flow to 1e-12, and the run
survives a growing particle count."""

import math

import numpy as np
import pytest
from bend_scenes import DENSITY, DIAMETER, settings, shot

from attrition.bend.run import run_bend_state


def run(speeds, **overrides):
    state, scene = shot(speeds)
    options = {"fragments": "particles", "growth_time": 1e-3, **overrides}
    ds = run_bend_state(state, scene, settings(**options), density=DENSITY)
    return ds, scene


def test_a_chip_joins_the_flow_at_its_size_and_the_time_step_follows_it():
    ds, scene = run([5.0])
    assert ds.sizes["piece"] == 1
    chip = float(ds.piece_diameter[0])
    assert chip == pytest.approx((2e-4 * DENSITY * 25.0 * DIAMETER**4) ** (1 / 3), rel=1e-3)
    assert int(ds.attrs["pieces_inserted"]) == 1
    assert float(ds.particles[-1]) == 2  # the mother and her chip
    initial = float(ds.attrs["initial_mass"])
    assert abs(float(ds.particle_mass[-1]) - initial) / initial <= 1e-12  # all mass in the flow
    assert float(ds.attrited_fraction[-1]) == pytest.approx((chip / DIAMETER) ** 3, rel=1e-12)
    assert float(ds.attrs["dem_mass_balance_error"]) <= 1e-12
    # the chip has grown to its size, and the step keeps t_c / dt: dt ~ sqrt(m)
    mother = float(np.cbrt(DIAMETER**3 - chip**3))
    assert sorted(ds.final_diameter.values) == pytest.approx(sorted([chip, mother]), rel=1e-12)
    ratio = float(ds.attrs["smallest_time_step"]) / float(ds.attrs["time_step"])
    assert ratio == pytest.approx((chip / DIAMETER) ** 1.5, rel=1e-9)
    assert math.isclose(float(ds.attrs["time_step"]), scene.particles.time_step)


def test_fragments_join_the_flow_without_an_explosion():
    ds, _ = run([14.0])
    whole = int(ds.piece_count[0])
    expected = whole + (1 if ds.sizes["piece"] == 2 else 0)
    assert int(ds.attrs["pieces_inserted"]) == expected
    assert float(ds.particles[-1]) == expected  # the mother is gone, her pieces are in the flow
    initial = float(ds.attrs["initial_mass"])
    assert abs(float(ds.particle_mass[-1]) - initial) / initial <= 1e-12
    assert float(ds.attrited_fraction[-1]) == pytest.approx(1.0, rel=1e-12)
    # pieces start where they overlap nothing: no piece is fired off faster than the impact
    assert float(ds.final_speed.max()) < 14.0
    sizes = np.repeat(ds.piece_diameter.values, ds.piece_count.values)
    assert np.sort(ds.final_diameter.values) == pytest.approx(np.sort(sizes), rel=1e-12)


def test_many_fragmentations_grow_the_particle_count_and_the_run_survives():
    ds, _ = run([14.0, 14.5, 15.0, 15.5, 16.0, 16.5], duration=0.008)
    assert float(ds.fragmentation_events[-1]) == 6
    inserted = int(ds.attrs["pieces_inserted"])
    assert inserted >= 6 * 20
    # every piece is in the flow or has fallen out through the open inlet
    assert ds.sizes["particle"] + int(ds.attrs["particles_left_through_inlet"]) == inserted
    assert float(ds.final_speed.max()) < 16.5
    assert float(ds.attrs["dem_mass_balance_error"]) <= 1e-12
    assert np.all(np.diff(ds.attrited_fraction.values) >= 0)
    assert np.isfinite(ds.final_speed.values).all()


def test_pieces_below_the_smallest_inserted_size_stay_fines():
    ds, _ = run([14.0], min_piece_diameter=2e-3)
    assert int(ds.attrs["pieces_inserted"]) == 0
    assert ds.sizes["particle"] == 0
    assert float(ds.attrs["dem_mass_balance_error"]) <= 1e-12
    assert float(ds.attrs["smallest_time_step"]) == float(ds.attrs["time_step"])


def test_pair_impact_chips_enter_the_flow_and_impacts_on_pieces_do_not_count():
    from bend_scenes import head_on_pair

    state, scene = head_on_pair(6.0)
    options = {"fragments": "particles", "growth_time": 1e-3, "impacts": "walls_and_particles"}
    ds = run_bend_state(state, scene, settings(**options), density=DENSITY)
    assert ds.sizes["piece"] == 2 and int(ds.attrs["pieces_inserted"]) == 2
    assert ds.sizes["particle"] == 4  # two mothers, two chips
    initial = float(ds.attrs["initial_mass"])
    assert abs(float(ds.particle_mass[-1]) - initial) / initial <= 1e-12
    # no piece is fired off faster than the impact
    assert float(ds.final_speed.max()) < 6.0
    assert int(ds.attrs["impacts_applied"]) == 2
