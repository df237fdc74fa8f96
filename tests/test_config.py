"""The study configuration validates against its schema; bad values are named."""

import copy
from pathlib import Path

import pytest
import yaml

from attrition.io.config import ConfigError, load_config, validate_config

ROOT = Path(__file__).resolve().parents[1]


def test_shipped_config_is_valid():
    config = load_config(ROOT / "config" / "config.yaml")
    assert "model" in config


def test_every_schema_property_has_a_description():
    schema = yaml.safe_load((ROOT / "config" / "schema.yaml").read_text())
    missing = []

    def walk(node, where):
        for name, child in node.get("properties", {}).items():
            if "description" not in child:
                missing.append(f"{where}.{name}")
            walk(child, f"{where}.{name}")
        if isinstance(node.get("items"), dict):
            walk(node["items"], f"{where}[]")

    walk(schema, "config")
    assert not missing, missing


def test_bad_value_names_file_field_and_value(tmp_path):
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    broken = copy.deepcopy(config)
    broken["model"]["pde_verification"]["lambda_ftcs"] = 0.7
    path = tmp_path / "broken.yaml"
    path.write_text(yaml.safe_dump(broken))
    with pytest.raises(ConfigError) as error:
        load_config(path)
    message = str(error.value)
    assert str(path) in message
    assert "model.pde_verification.lambda_ftcs" in message
    assert "0.7" in message


def test_unknown_key_is_refused():
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    config["model"]["typo_key"] = 1
    with pytest.raises(ConfigError, match="typo_key"):
        validate_config(config)


def test_missing_file_is_named(tmp_path):
    with pytest.raises(ConfigError, match=r"nothing\.yaml: file not found"):
        load_config(tmp_path / "nothing.yaml")
