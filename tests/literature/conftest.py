"""Shared helpers of the literature-stage tests: a valid metadata record to copy and break."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
LITERATURE = ROOT / "data" / "literature"


@pytest.fixture
def record_data() -> dict:
    """A valid metadata record (a copy of the 25 kPa silica series)."""
    return yaml.safe_load((LITERATURE / "silica_shear_25kpa.yaml").read_text())


@pytest.fixture
def write_record(tmp_path):
    """Write a record mapping to tmp_path/<id>.yaml and return its path."""

    def write(data: dict, name: str | None = None) -> Path:
        path = tmp_path / f"{name or data['id']}.yaml"
        path.write_text(yaml.safe_dump(data, sort_keys=False))
        return path

    return write
