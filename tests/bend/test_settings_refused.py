"""Options the bend cannot honour are refused with a clear message, never pretended."""

import pytest

from attrition import bend


def test_particle_particle_impacts_are_not_supported():
    with pytest.raises(ValueError, match="not supported"):
        bend.BendSettings(impacts="walls_and_particles")


def test_fragments_as_particles_are_not_implemented():
    with pytest.raises(ValueError, match="not implemented"):
        bend.BendSettings(fragments="particles")


def test_config_section_reads_into_settings():
    from bend_scenes import small_config

    settings = bend.BendSettings.from_config(small_config()["bend"])
    assert settings.impacts == "walls" and settings.fragments == "fines"
    assert settings.chipping_speed == 4.0 and settings.fragmentation_speed == 13.0


def test_top_wall_only_counts_no_pipe_impacts():
    assert bend.BendSettings(impacts="top_wall").walls() == (2,)
    assert 0 in bend.BendSettings(impacts="walls").walls()
