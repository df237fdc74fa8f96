"""Bend settings: read from the config, checked at the door, and what each impacts choice counts."""

import pytest

from attrition.bend import run as bend


def test_unknown_choices_are_refused_with_the_choices():
    with pytest.raises(ValueError, match="impacts must be one of"):
        bend.BendSettings(impacts="everything")
    with pytest.raises(ValueError, match="fragments must be one of"):
        bend.BendSettings(fragments="dust")
    with pytest.raises(ValueError, match="min_piece_diameter"):
        bend.BendSettings(min_piece_diameter=0.0)


def test_config_section_reads_into_settings():
    from bend_scenes import small_config

    settings = bend.BendSettings.from_config(small_config()["bend"])
    assert settings.impacts == "walls" and settings.fragments == "fines"
    assert settings.chipping_speed == 4.0 and settings.fragmentation_speed == 13.0
    assert settings.min_piece_diameter == 5e-4 and settings.growth_time == 5e-3


def test_each_impacts_choice_counts_its_targets():
    names = bend.TARGET_NAMES
    assert [names[c] for c in bend.BendSettings(impacts="top_wall").targets()] == ["top"]
    assert [names[c] for c in bend.BendSettings(impacts="walls").targets()] == [
        "pipe", "bottom", "top",
    ]  # fmt: skip
    both = bend.BendSettings(impacts="walls_and_particles").targets()
    assert [names[c] for c in both] == ["pipe", "bottom", "top", "particle"]
