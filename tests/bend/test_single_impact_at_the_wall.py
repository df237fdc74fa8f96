"""One particle against the imposed wall, through the DEM engine, its impact log and the bend
loop: nothing at 3 m/s, one chip of the Eq. 19 size at 5 m/s, fragments of the Eq. 20 size at
14 m/s; particles plus fines keep the initial mass to 1e-12 in every case."""

import math

import numpy as np
import pytest
from bend_scenes import DENSITY, DIAMETER, settings, shot

from attrition.bend import breakage
from attrition.bend.run import run_bend_state


def run(speed):
    state, scene = shot([speed])
    ds = run_bend_state(state, scene, settings(), density=DENSITY)
    return ds, state


def mass_balance(ds) -> float:
    initial = float(ds.attrs["initial_mass"])
    total = float(ds.particle_mass[-1]) + float(ds.piece_mass.sum())
    return abs(total - initial) / initial


def test_three_metres_per_second_does_nothing():
    ds, _ = run(3.0)
    top = ds.sel(target="top")
    assert int(top.impacts_logged) == 1  # it did strike the wall
    assert float(top.largest_impact_speed) == pytest.approx(3.0, rel=1e-3)
    assert ds.sizes["piece"] == 0
    assert float(ds.attrited_fraction[-1]) == 0.0
    assert float(ds.particles[-1]) == 1
    assert mass_balance(ds) <= 1e-12


def test_five_metres_per_second_makes_one_chip_of_the_eq19_size():
    ds, _ = run(5.0)
    assert int(ds.sel(target="top").impacts_logged) == 1
    assert ds.sizes["piece"] == 1
    speed = float(ds.piece_impact_speed[0])
    assert speed == pytest.approx(5.0, rel=1e-3)  # the normal approach speed at first contact
    assert int(ds.piece_mode[0]) == breakage.CHIP
    assert int(ds.piece_count[0]) == 1
    expected = (2e-4 * DENSITY * speed**2 * DIAMETER**4) ** (1 / 3)  # Eq. 19
    assert float(ds.piece_diameter[0]) == pytest.approx(expected, rel=1e-12)
    # the mother stays in the flow, smaller by the chip's volume
    mother = math.pi / 6 * DENSITY * (DIAMETER**3 - expected**3)
    assert float(ds.particle_mass[-1]) == pytest.approx(mother, rel=1e-12)
    assert float(ds.particles[-1]) == 1
    assert mass_balance(ds) <= 1e-12
    assert float(ds.attrited_fraction[-1]) == pytest.approx((expected / DIAMETER) ** 3, rel=1e-12)


def test_fourteen_metres_per_second_fragments_into_eq20_pieces():
    ds, _ = run(14.0)
    assert ds.sizes["piece"] >= 1
    speed = float(ds.piece_impact_speed[0])
    assert speed == pytest.approx(14.0, rel=1e-3)
    assert set(ds.piece_mode.values.tolist()) == {breakage.FRAGMENT}
    size = DIAMETER * math.sqrt(2e-4 * DENSITY * speed**2 * DIAMETER)  # Eq. 20
    whole = math.floor((DIAMETER / size) ** 3)
    assert float(ds.piece_diameter[0]) == pytest.approx(size, rel=1e-12)
    assert int(ds.piece_count[0]) == whole
    remainder = np.cbrt(DIAMETER**3 - whole * size**3)
    if ds.sizes["piece"] == 2:
        assert float(ds.piece_diameter[1]) == pytest.approx(remainder, rel=1e-9)
    # the particle has left the flow: everything is fines
    assert float(ds.particles[-1]) == 0
    assert float(ds.particle_mass[-1]) == 0.0
    assert float(ds.fragmentation_events[-1]) == 1
    assert float(ds.attrited_fraction[-1]) == pytest.approx(1.0, rel=1e-12)
    assert mass_balance(ds) <= 1e-12
