"""The study configuration (``config/config.yaml``), validated against ``config/schema.yaml``.

Snakemake validates the same file with the same schema (``snakemake.utils.validate``); this module
does it for the command-line interface and the tests, with messages naming file, field and value.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import jsonschema
import yaml

__all__ = [
    "ConfigError",
    "default_config_path",
    "default_schema_path",
    "load_config",
    "validate_config",
]


class ConfigError(ValueError):
    """The configuration does not satisfy its schema."""


def default_schema_path() -> Path:
    """``config/schema.yaml`` of the source checkout this package was installed from."""
    return Path(__file__).resolve().parents[3] / "config" / "schema.yaml"


def default_config_path() -> Path:
    """``config/config.yaml`` of the source checkout this package was installed from."""
    return Path(__file__).resolve().parents[3] / "config" / "config.yaml"


def _read_yaml(path: Path) -> Any:
    try:
        with path.open() as handle:
            return yaml.safe_load(handle)
    except FileNotFoundError:
        raise ConfigError(f"{path}: file not found") from None
    except yaml.YAMLError as exc:
        raise ConfigError(f"{path}: not valid YAML: {exc}") from None


def validate_config(
    config: Any, *, source: str = "<config>", schema_path: str | os.PathLike[str] | None = None
) -> dict[str, Any]:
    """Check ``config`` against the schema; raise :class:`ConfigError` naming field and value."""
    schema = _read_yaml(Path(schema_path) if schema_path else default_schema_path())
    validator = jsonschema.Draft202012Validator(schema)
    errors = sorted(validator.iter_errors(config), key=lambda e: list(e.absolute_path))
    if errors:
        lines = []
        for error in errors:
            field = ".".join(str(p) for p in error.absolute_path) or "(top level)"
            lines.append(f"{source}: field '{field}' = {error.instance!r}: {error.message}")
        raise ConfigError("\n".join(lines))
    return config


def load_config(
    path: str | os.PathLike[str], *, schema_path: str | os.PathLike[str] | None = None
) -> dict[str, Any]:
    """Read and validate a YAML configuration file."""
    source = Path(path)
    return validate_config(_read_yaml(source), source=str(source), schema_path=schema_path)
