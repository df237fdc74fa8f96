"""The study configuration (``config/config.yaml``), validated against ``config/schema.yaml``.

Snakemake validates the same file with the same schema (``snakemake.utils.validate``); this module
does it for the command-line interface and the tests, with messages naming file, field and value.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from attrition.io.errors import InputError
from attrition.io.yaml_record import read_yaml, schema_problems

__all__ = [
    "ConfigError",
    "bound_problem",
    "default_config_path",
    "default_schema_path",
    "load_config",
    "validate_config",
]


class ConfigError(InputError):
    """The configuration does not satisfy its schema."""


def default_schema_path() -> Path:
    """``config/schema.yaml`` of the source checkout this package was installed from."""
    return Path(__file__).resolve().parents[3] / "config" / "schema.yaml"


def default_config_path() -> Path:
    """``config/config.yaml`` of the source checkout this package was installed from."""
    return Path(__file__).resolve().parents[3] / "config" / "config.yaml"


def _read_yaml(path: Path) -> Any:
    try:
        return read_yaml(path, what="configuration file", error=ConfigError)
    except FileNotFoundError:
        raise ConfigError(f"{path}: file not found") from None


def validate_config(
    config: Any, *, source: str = "<config>", schema_path: str | os.PathLike[str] | None = None
) -> dict[str, Any]:
    """Check ``config`` against the schema; raise :class:`ConfigError` naming field and value."""
    schema = _read_yaml(Path(schema_path) if schema_path else default_schema_path())
    problems = schema_problems(config, schema, source=source)
    if problems:
        raise ConfigError("\n".join(problems))
    return config


def load_config(
    path: str | os.PathLike[str], *, schema_path: str | os.PathLike[str] | None = None
) -> dict[str, Any]:
    """Read and validate a YAML configuration file."""
    source = Path(path)
    return validate_config(_read_yaml(source), source=str(source), schema_path=schema_path)


def bound_problem(
    value: Any, key: str, *, schema_path: str | os.PathLike[str] | None = None
) -> str | None:
    """What is wrong with ``value`` as the config key ``key`` (dotted; ``conveying.seeds[]``
    for an item of that list) by the schema's rule for that key, or None where nothing is: how
    a command-line option that stands for a key checks the same bound. A number must also be
    finite (JSON has no infinity or NaN)."""
    import math

    import jsonschema

    node = _read_yaml(Path(schema_path) if schema_path else default_schema_path())
    for part in key.split("."):
        items = part.endswith("[]")
        node = node["properties"][part.removesuffix("[]")]
        if items:
            node = node["items"]
    if isinstance(value, float) and not math.isfinite(value):
        return f"{value!r} is not a finite number"
    error = jsonschema.exceptions.best_match(
        jsonschema.Draft202012Validator(node).iter_errors(value)
    )
    return None if error is None else f"{error.message} (the bound of {key} in the schema)"
