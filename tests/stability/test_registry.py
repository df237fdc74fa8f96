"""Every atlas of attrition.stability.ATLASES has its module, its sections and its figure."""

from __future__ import annotations

import importlib

import pytest

from attrition.io.config import default_config_path, load_config
from attrition.stability import ATLASES


@pytest.mark.parametrize("solver", ATLASES)
def test_atlas_module_has_its_protocol(solver: str) -> None:
    module = importlib.import_module(f"attrition.stability.{solver}")
    assert callable(module.atlas_from_settings)
    config = load_config(default_config_path())
    for path in module.SECTIONS:
        node = config
        for key in path.split("."):
            assert key in node, f"{solver}: SECTIONS names {path!r}, not in the configuration"
            node = node[key]
    figure = importlib.import_module(f"attrition.figures.stability.{solver}")
    assert callable(figure.plot)
