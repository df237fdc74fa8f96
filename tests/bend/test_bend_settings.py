"""Bend settings: read from the config, checked at the door, and what each impacts choice counts."""

import dataclasses

import pytest
from bend_scenes import settings, small_config

from attrition.bend import run as bend_run
from attrition.io.settings import BendSettings, section


def test_unknown_choices_are_refused_with_the_choices():
    with pytest.raises(ValueError, match="impacts must be one of"):
        bend_run.check_settings(settings(impacts="everything"))
    with pytest.raises(ValueError, match="fragments must be one of"):
        bend_run.check_settings(settings(fragments="dust"))
    with pytest.raises(ValueError, match=r"pieces\.min_diameter .* got 0\.0"):
        bend_run.check_settings(settings(min_piece_diameter=0.0))
    with pytest.raises(ValueError, match=r"histogram\.bins"):
        bend_run.check_settings(settings(bins=0))
    with pytest.raises(ValueError, match="fragmentation_speed"):
        bend_run.check_settings(settings(fragmentation_speed=3.0))


def test_comparison_impacts_must_be_known():
    read = section(small_config(), "bend", BendSettings)
    with pytest.raises(ValueError, match="comparison_impacts must be one of"):
        bend_run.check_settings(dataclasses.replace(read, comparison_impacts="floor"))


def test_config_section_reads_into_settings():
    read = section(small_config(), "bend", BendSettings)
    bend_run.check_settings(read)
    assert read.impacts == "walls_and_particles" and read.fragments == "fines"
    assert read.comparison_impacts == "walls" and read.comparison_seeds == "first_seed"
    assert read.ghadiri.chipping_speed == 4.0 and read.ghadiri.fragmentation_speed == 13.0
    assert read.pieces.min_diameter == 5e-4 and read.pieces.growth_time == 5e-3


def test_each_impacts_choice_counts_its_targets():
    names = bend_run.TARGET_NAMES
    assert [names[c] for c in bend_run.counted_targets("top_wall")] == ["top"]
    assert [names[c] for c in bend_run.counted_targets("walls")] == ["pipe", "bottom", "top"]
    both = bend_run.counted_targets("walls_and_particles")
    assert [names[c] for c in both] == ["pipe", "bottom", "top", "particle"]
