"""Metadata records of the literature series of Lim & Wang (2005), Figs. 1-2, checked at the door.

Each of the eleven series that the paper compares with Eq. 3 is described by one YAML record in
``data/literature/<id>.yaml``: the material, the system, the operating condition, the source it
comes from, the figure of the paper it belongs to, the attrition diffusivity ``D`` that the paper
reports, the units of its axes and, once somebody digitises the source figure, the CSV file of its
points. The paper prints no data points, so until then ``points:`` is empty and the pipeline draws
the paper's reported curve (Eq. 3 at the reported ``D``) over a time window chosen by this project
and stated in the record.

Instead of a CSV, a record may name an image of the source figure (``image:``: the file, the plot
area, the axis calibration and the markers' colour), from which :mod:`attrition.literature.image`
finds the points; a series has one or the other.

:func:`load_record` reads one record and refuses a bad one with a message naming the file, the
field and the value; :func:`points_path` says which CSV (if any) holds its digitised points,
:func:`image_path` which image (if any) they are to be found in.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Final

import yaml

from attrition.io.errors import InputError, shown
from attrition.io.yaml_record import read_yaml, schema_problems

__all__ = [
    "FRACTION_UNITS",
    "TIME_UNITS",
    "MetadataError",
    "Record",
    "image_path",
    "load_record",
    "load_records",
    "points_path",
    "record_schema",
]

TIME_UNITS: Final = {"s": 1.0, "min": 60.0, "h": 3600.0, "d": 86400.0}
"""Accepted time-axis units and their length in seconds."""

FRACTION_UNITS: Final = {"1": 1.0, "%": 0.01}
"""Accepted units of the attrited-fraction axis: a fraction, or a percentage."""

CONDITION_QUANTITIES: Final = ("normal stress", "U/Umf", "gas velocity")

_NUMBER = {"type": "number"}
_TEXT = {"type": "string", "minLength": 1}
_CALIBRATION_AXIS = {
    "type": "object",
    "additionalProperties": False,
    "required": ["scale", "points"],
    "properties": {
        "scale": {"enum": ["linear", "log"]},
        "points": {
            "description": "two [pixel, value] pairs on this axis",
            "type": "array",
            "minItems": 2,
            "maxItems": 2,
            "items": {"type": "array", "minItems": 2, "maxItems": 2, "items": _NUMBER},
        },
    },
}

_SCHEMA: Final[dict[str, Any]] = {
    "type": "object",
    "additionalProperties": False,
    "required": [
        "id",
        "material",
        "size",
        "system",
        "condition",
        "source",
        "lim_wang_2005",
        "axes",
        "window",
        "points",
    ],
    "properties": {
        "id": {"type": "string", "pattern": "^[a-z0-9_]+$"},
        "material": _TEXT,
        "size": {"type": ["string", "null"]},
        "system": _TEXT,
        "condition": {
            "type": "object",
            "additionalProperties": False,
            "required": ["quantity", "value", "units"],
            "properties": {
                "quantity": {"enum": list(CONDITION_QUANTITIES)},
                "value": {"type": "number", "exclusiveMinimum": 0},
                "units": {"enum": ["kPa", "1", "m/s"]},
            },
        },
        "source": {
            "type": "object",
            "additionalProperties": False,
            "required": ["citation", "reference_number"],
            "properties": {
                "citation": _TEXT,
                "reference_number": {"type": "integer", "minimum": 1},
            },
        },
        "lim_wang_2005": {
            "type": "object",
            "additionalProperties": False,
            "required": ["figure", "marker", "reported_D", "reported_D_units"],
            "properties": {
                "figure": {"enum": ["1a", "1b", "2a", "2b"]},
                "marker": {"type": "string", "minLength": 1, "maxLength": 1},
                "reported_D": {"type": "number", "exclusiveMinimum": 0},
                "reported_D_units": {"const": "1/s"},
            },
        },
        "axes": {
            "type": "object",
            "additionalProperties": False,
            "required": ["time_units", "fraction_units", "origin"],
            "properties": {
                "time_units": {"enum": list(TIME_UNITS)},
                "fraction_units": {"enum": list(FRACTION_UNITS)},
                "origin": _TEXT,
            },
        },
        "window": {
            "type": "object",
            "additionalProperties": False,
            "required": ["start", "stop", "units", "chosen_by", "reason"],
            "properties": {
                "start": {"type": "number", "minimum": 0},
                "stop": {"type": "number", "exclusiveMinimum": 0},
                "units": {"enum": list(TIME_UNITS)},
                "chosen_by": _TEXT,
                "reason": _TEXT,
            },
        },
        "points": {"type": ["string", "null"], "pattern": "^[^/\\\\]+\\.csv$"},
        "digitisation": {
            "type": "object",
            "additionalProperties": False,
            "required": ["format"],
            "properties": {
                "format": {"enum": ["values", "pixels"]},
                "dataset": {
                    "description": "the dataset of a WebPlotDigitizer side-by-side export",
                    "type": "string",
                    "minLength": 1,
                },
                "tool": {"type": "string"},
                "digitised_by": {"type": "string"},
                "date": {"type": "string"},
                "calibration": {
                    "type": "object",
                    "additionalProperties": False,
                    "required": ["time", "fraction"],
                    "properties": {"time": _CALIBRATION_AXIS, "fraction": _CALIBRATION_AXIS},
                },
            },
        },
        "image": {
            "description": "the source figure as an image, its markers found by digitise-image",
            "type": "object",
            "additionalProperties": False,
            "required": ["file", "crop", "calibration", "markers"],
            "properties": {
                "file": {"type": "string", "pattern": "^[^/\\\\]+\\.(png|jpg|jpeg|PNG|JPG|JPEG)$"},
                "crop": {
                    "description": "plot area [x_min, y_min, x_max, y_max] in pixels, max excluded",
                    "type": "array",
                    "minItems": 4,
                    "maxItems": 4,
                    "items": {"type": "integer", "minimum": 0},
                },
                "calibration": {
                    "type": "object",
                    "additionalProperties": False,
                    "required": ["time", "fraction"],
                    "properties": {"time": _CALIBRATION_AXIS, "fraction": _CALIBRATION_AXIS},
                },
                "markers": {
                    "type": "object",
                    "additionalProperties": False,
                    "required": ["colour", "tolerance"],
                    "properties": {
                        "colour": _TEXT,
                        "tolerance": {"type": "number", "minimum": 0},
                        "size": {"type": "number", "exclusiveMinimum": 0},
                    },
                },
            },
        },
        "notes": {"type": "string"},
    },
}


class MetadataError(InputError):
    """A literature metadata record is missing a field or holds a bad value."""


def record_schema() -> dict[str, Any]:
    """The JSON schema every record satisfies (a copy)."""
    return yaml.safe_load(yaml.safe_dump(_SCHEMA))


@dataclass(frozen=True)
class Record:
    """One literature series: its metadata, as read from ``path``.

    Times in ``window_*`` are in seconds; ``reported_D`` is in 1/s.
    """

    path: Path
    data: Mapping[str, Any]

    @property
    def id(self) -> str:
        return str(self.data["id"])

    @property
    def figure(self) -> str:
        return str(self.data["lim_wang_2005"]["figure"])

    @property
    def reported_D(self) -> float:
        return float(self.data["lim_wang_2005"]["reported_D"])

    @property
    def time_units(self) -> str:
        return str(self.data["axes"]["time_units"])

    @property
    def fraction_units(self) -> str:
        return str(self.data["axes"]["fraction_units"])

    @property
    def window_seconds(self) -> tuple[float, float]:
        window = self.data["window"]
        scale = TIME_UNITS[window["units"]]
        return float(window["start"]) * scale, float(window["stop"]) * scale

    @property
    def digitisation(self) -> Mapping[str, Any]:
        return self.data.get("digitisation") or {"format": "values"}

    def condition_label(self) -> str:
        """The operating condition as the paper writes it: '25 kPa', '1.1 Umf', '2 m/s'."""
        condition = self.data["condition"]
        value = f"{condition['value']:g}"
        if condition["quantity"] == "U/Umf":
            return f"U = {value} Umf"
        return f"{value} {condition['units']}"

    def attributes(self) -> dict[str, str | float | int]:
        """Flat metadata for netCDF attributes and coordinates (strings and numbers only)."""
        d = self.data
        window = d["window"]
        start, stop = self.window_seconds
        return {
            "series_id": self.id,
            "material": d["material"],
            "size": d["size"] or "not stated",
            "system": d["system"],
            "condition_quantity": d["condition"]["quantity"],
            "condition_value": float(d["condition"]["value"]),
            "condition_units": d["condition"]["units"],
            "condition_label": self.condition_label(),
            "citation": d["source"]["citation"],
            "reference_number": int(d["source"]["reference_number"]),
            "paper_figure": self.figure,
            "paper_marker": d["lim_wang_2005"]["marker"],
            "reported_D": self.reported_D,
            "time_axis_units": self.time_units,
            "fraction_axis_units": self.fraction_units,
            "axes_origin": d["axes"]["origin"],
            "window_start_s": start,
            "window_stop_s": stop,
            "window_chosen_by": window["chosen_by"],
            "window_reason": window["reason"],
            "metadata_file": self.path.name,
        }


def _fail(path: Path, field: str, value: Any, why: str) -> MetadataError:
    return MetadataError(f"{path}: field '{field}' = {shown(value)}: {why}")


def load_record(path: str | os.PathLike[str]) -> Record:
    """Read and check one metadata record; raise :class:`MetadataError` naming file/field/value."""
    source = Path(path)
    data = read_yaml(source, what="metadata record", error=MetadataError)
    problems = schema_problems(data, _SCHEMA, source=str(source))
    if problems:
        raise MetadataError("\n".join(problems))
    if data["id"] != source.stem:
        raise _fail(source, "id", data["id"], f"must equal the file name stem {source.stem!r}")
    window = data["window"]
    if not window["stop"] > window["start"]:
        raise _fail(source, "window.stop", window["stop"], "must exceed window.start")
    for field, value in (
        ("lim_wang_2005.reported_D", data["lim_wang_2005"]["reported_D"]),
        ("condition.value", data["condition"]["value"]),
        ("window.stop", window["stop"]),
    ):
        if not math.isfinite(value):
            raise _fail(source, field, value, "must be finite")
    digitisation = data.get("digitisation") or {}
    if digitisation.get("format") == "pixels" and "calibration" not in digitisation:
        raise _fail(
            source,
            "digitisation.calibration",
            None,
            "pixel coordinates need two calibration points per axis",
        )
    image = data.get("image") or {}
    for section, calibration in (
        ("digitisation", digitisation.get("calibration") or {}),
        ("image", image.get("calibration") or {}),
    ):
        for axis, spec in calibration.items():
            field = f"{section}.calibration.{axis}.points"
            (p1, v1), (p2, v2) = spec["points"]
            if p1 == p2:
                raise _fail(source, field, spec["points"], "same pixel: does not invert")
            if spec["scale"] == "log" and (v1 <= 0 or v2 <= 0):
                raise _fail(
                    source, field, spec["points"], "a log axis needs positive calibration values"
                )
            if v1 == v2:
                raise _fail(source, field, spec["points"], "same value: does not invert")
    record = Record(path=source, data=data)
    named = data["points"]
    if named is not None and not (source.parent / named).is_file():
        raise _fail(source, "points", named, f"no such file {source.parent / named}")
    if image:
        if named is not None:
            raise _fail(source, "points", named, "a series has either points or an image, not both")
        picture = source.parent / image["file"]
        if not picture.is_file():
            raise _fail(source, "image.file", image["file"], f"no such image {picture}")
    return record


def image_path(record: Record) -> Path | None:
    """The figure image of a series whose points come from ``attrition digitise-image``."""
    image = record.data.get("image")
    return record.path.parent / image["file"] if image else None


def points_path(record: Record) -> Path | None:
    """The digitised CSV of a series, or None when it has no points yet.

    ``points:`` names it (relative to the record's folder); when ``points:`` is empty, a file
    ``<id>.csv`` beside the record is used, so that dropping a CSV in is enough.
    """
    named = record.data["points"]
    if named is not None:
        return record.path.parent / named
    beside = record.path.with_suffix(".csv")
    return beside if beside.is_file() else None


def load_records(directory: str | os.PathLike[str], ids: list[str]) -> list[Record]:
    """The records ``<directory>/<id>.yaml`` for every id, in the order given."""
    folder = Path(directory)
    return [load_record(folder / f"{series}.yaml") for series in ids]
