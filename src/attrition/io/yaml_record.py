"""The one reader of YAML records (the study configuration, the literature metadata records):
the file read as UTF-8, parsed safely, checked against its JSON schema, every problem one line
that names the file and the key path first, then the value (cut to 80 characters) and the rule.

A number YAML reads as text (``"1.0"`` in quotes, or ``1e-3``, which YAML 1.1 reads as a string
for want of a dot) is named as such, with the way to write it.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import jsonschema
import yaml

from attrition.io.errors import InputError, cut, number_as_text_hint, shown

__all__ = ["read_yaml", "schema_problems"]


def read_yaml(path: Path, *, what: str, error: type[InputError]) -> Any:
    """The data of the YAML file ``path`` (a ``what``, for the messages): FileNotFoundError
    where it is missing, ``error`` naming the file where it cannot be read, is not UTF-8 (the
    line of the first bad byte) or is not YAML."""
    source = Path(path)
    try:
        text = source.read_bytes().decode("utf-8-sig")
    except FileNotFoundError:
        raise FileNotFoundError(f"{source}: no such {what}") from None
    except OSError as exc:
        raise error(f"{source}: cannot read this {what} ({exc.strerror or exc})") from None
    except UnicodeDecodeError as exc:
        line = source.read_bytes()[: exc.start].count(b"\n") + 1
        raise error(
            f"{source}, line {line}: byte 0x{exc.object[exc.start]:02x} is not UTF-8 text; "
            f"save the {what} as UTF-8"
        ) from None
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as exc:
        reason = " ".join(str(exc).split())
        raise error(f"{source}: not valid YAML: {cut(reason, 300)}") from None
    except (ValueError, RecursionError) as exc:  # PyYAML's own bugs on odd input
        raise error(f"{source}: not valid YAML: {type(exc).__name__}") from None


def _path(parts: Any) -> str:
    return ".".join(str(p) for p in parts)


def schema_problems(data: Any, schema: dict[str, Any], *, source: str) -> list[str]:
    """Every way ``data`` breaks ``schema``, one line each: ``<source>: field '<key path>' =
    <value, cut>: <rule>``; an unknown key is named as its own path, a missing one too."""
    validator = jsonschema.Draft202012Validator(schema)
    lines = []
    for error in sorted(validator.iter_errors(data), key=lambda e: [str(p) for p in e.path]):
        where = list(error.absolute_path)
        if error.validator == "additionalProperties" and isinstance(error.instance, dict):
            allowed = set(error.schema.get("properties", {}))
            for key in sorted(set(error.instance) - allowed, key=str):
                lines.append(
                    f"{source}: field '{_path([*where, key])}' = "
                    f"{shown(error.instance[key])}: unknown key"
                )
            continue
        if error.validator == "required" and isinstance(error.instance, dict):
            missing = [k for k in error.validator_value if k not in error.instance]
            for key in missing:
                lines.append(f"{source}: field '{_path([*where, key])}' is missing")
            continue
        field = _path(where) or "(top level)"
        rule = error.message.replace(repr(error.instance), "the value", 1)
        lines.append(
            f"{source}: field '{field}' = {shown(error.instance)}: {cut(rule, 200)}"
            + (number_as_text_hint(error.instance) if error.validator == "type" else "")
        )
    return lines
