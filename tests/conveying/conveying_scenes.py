"""A small version of the paper's conveying scene, cheap enough for the test suite."""

import copy
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[2]


def small_config(**development):
    """The shipped config with a 0.2 m pipe holding 100 particles (the paper's solid fraction)."""
    config = copy.deepcopy(yaml.safe_load((ROOT / "config" / "config.yaml").read_text()))
    config["dem"]["scene"].update(n_particles=100, pipe_length=0.2)
    config["gas"]["grid"]["axial_cells"] = 10
    config["conveying"]["development"].update(
        {"duration": 0.04, "record_interval": 0.01, "checkpoint_interval": 0.01, **development}
    )
    return config
