"""The bend records every particle in the flow every ``bend.snapshot_interval`` (t = 0 and the
end included): id, position, velocity, diameter and whether it has chipped or is a piece,
padded along ``snapshot_slot`` as particles leave."""

import numpy as np
import pytest
from bend_scenes import snapshot_bend

from attrition.bend.output import SNAPSHOT_VARIABLES
from attrition.bend.state import CHIPPED, INTACT, PIECE


@pytest.fixture(scope="module")
def bend(tmp_path_factory):
    return snapshot_bend(tmp_path_factory.mktemp("bend") / "bend.nc")


def test_snapshots_at_the_interval_from_the_wall_to_the_end(bend):
    np.testing.assert_allclose(bend.snapshot_time.values, [0.0, 0.002, 0.004, 0.006], atol=1e-12)
    assert bend.snapshot_time.values[-1] == pytest.approx(bend.time.values[-1], abs=1e-12)
    assert bend.attrs["snapshot_interval"] == 0.002


def test_every_snapshot_variable_is_described(bend):
    for name in (*SNAPSHOT_VARIABLES, "snapshot_time"):
        assert {"units", "long_name"} <= set(bend[name].attrs), name
    assert bend.snapshot_position.dims == ("snapshot_time", "snapshot_slot", "xyz")
    assert bend.snapshot_attrited.attrs["flag_meanings"] == "intact chipped piece"


def test_the_fragmented_particle_leaves_its_slot_empty_and_the_chipped_are_flagged(bend):
    ids = bend.snapshot_id.values
    flag = bend.snapshot_attrited.values
    np.testing.assert_array_equal(ids[0], [0, 1, 2, 3])
    np.testing.assert_array_equal(flag[0], [INTACT] * 4)
    # 14 m/s fragments (gone), 5 and 8 m/s chip, 2 m/s does nothing
    np.testing.assert_array_equal(ids[-1], [0, 2, 3, -1])
    np.testing.assert_array_equal(flag[-1], [CHIPPED, CHIPPED, INTACT, -1])
    assert np.isnan(bend.snapshot_position.values[-1, -1]).all()
    assert np.isnan(bend.snapshot_diameter.values[-1, -1])


def test_the_last_snapshot_is_the_final_state(bend):
    last = bend.isel(snapshot_time=-1)
    used = last.snapshot_id.values >= 0
    np.testing.assert_array_equal(last.snapshot_id.values[used], bend.particle.values)
    np.testing.assert_array_equal(last.snapshot_diameter.values[used], bend.final_diameter.values)
    speed = np.linalg.norm(last.snapshot_velocity.values[used], axis=1)
    np.testing.assert_allclose(speed, bend.final_speed.values, rtol=1e-14)
    # a chipped particle is smaller than it started
    initial = bend.initial_diameter.values[last.snapshot_id.values[used]]
    chipped = last.snapshot_attrited.values[used] == CHIPPED
    assert (last.snapshot_diameter.values[used][chipped] < initial[chipped]).all()


def test_chips_and_fragments_in_the_flow_are_flagged_as_pieces(tmp_path):
    ds = snapshot_bend(tmp_path / "pieces.nc", fragments="particles", min_piece_diameter=1e-5)
    flag = ds.snapshot_attrited.values[-1]
    assert ds.attrs["pieces_inserted"] > 0
    assert np.count_nonzero(flag == PIECE) == ds.attrs["final_particles"] - 3
