"""Digitised figure points -> checked arrays -> a self-describing series Dataset.

A figure digitiser (WebPlotDigitizer, Engauge, ...) exports a CSV in one of two forms:

* ``values``: a header row ``time,attrited_fraction`` (optionally ``,sigma``, the standard
  uncertainty of each fraction, used as a fit weight 1/sigma), then one point per line, in the
  axis units stated in the series' metadata (``axes.time_units``, ``axes.fraction_units``);
* ``pixels``: a header row ``x_pixel,y_pixel``, then image coordinates, with two calibration
  points per axis in the metadata (``digitisation.calibration``); each axis is linear or log.
  A linear axis maps ``v = v1 + (p - p1) (v2 - v1) / (p2 - p1)``; a log axis does the same to
  ``log10 v``. Pixel rows may increase downwards: the calibration carries the sign.

The columns may also come as digitisers export them (read by :func:`_layout`):

* **no header**: numbers on the first line, the columns in the order above (``time``,
  ``attrited_fraction``[, ``sigma``], or ``x_pixel``, ``y_pixel`` with a calibration);
* **WebPlotDigitizer, one dataset**: two columns x,y, with no header (WebPlotDigitizer 4 writes
  none) or a header ``x,y``;
* **WebPlotDigitizer, all datasets side by side**: a first row with each dataset's name over its
  two columns (``Series 1,,Series 2,``), a second row ``X,Y,X,Y,...``, then the points, a
  dataset with fewer points leaving its cells empty in the rows below its last. The record's
  ``digitisation.dataset`` names the dataset that is this series; it may be left out only when
  the file holds one dataset. This is the layout WebPlotDigitizer's own exporter writes
  (``generateCSV`` in ``app/javascript/services/dataExport.js`` of automeris-io/WebPlotDigitizer:
  the names joined with an empty cell per further axis, then the axes' labels, ``X,Y`` for an
  XY plot, then the rows, empty cells where a dataset has no more points).

x is the time and y the attrited fraction, in the units of ``axes`` (or pixels, with a
calibration). Blank lines and lines starting with ``#`` are skipped.

Every row is checked at the door: a missing column, a non-number, a negative time, a fraction
outside [0, 1] and a time that does not increase strictly from one row to the next each raise
:class:`DigitiseError` naming the file, the line and the value. Fractions above Eq. 3's plateau
1/2 are legal data but are counted (``n_above_plateau``): Eq. 3 cannot reach them and its fit
says so.

A series without points becomes a ``reported_curve`` Dataset: Eq. 3 at the paper's reported D,
sampled over the window stated in its metadata. It is labelled as such in the file and in every
figure, and never written to ``data/``.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Final

import numpy as np
import xarray as xr
from numpy.typing import NDArray

from attrition.io.csv_table import csv_number, csv_rows
from attrition.io.netcdf import variable
from attrition.literature.records import FRACTION_UNITS, TIME_UNITS, Record, points_path
from attrition.model import PLATEAU, attrited_fraction

__all__ = [
    "KIND_DIGITISED",
    "KIND_REPORTED",
    "KIND_USER",
    "AxisCalibration",
    "DigitiseError",
    "Points",
    "points_dataset",
    "read_points",
    "reported_curve_dataset",
    "series_dataset",
    "user_dataset",
]

KIND_DIGITISED: Final = "digitised"
KIND_REPORTED: Final = "reported_curve"
KIND_USER: Final = "user_data"

_VALUE_COLUMNS: Final = ("time", "attrited_fraction")
_PIXEL_COLUMNS: Final = ("x_pixel", "y_pixel")


class DigitiseError(ValueError):
    """A digitised CSV holds a row that cannot be a point of an attrition curve."""


@dataclass(frozen=True)
class AxisCalibration:
    """Two reference points ``(pixel, value)`` on one axis of a figure; linear or log scale."""

    scale: str
    p1: float
    v1: float
    p2: float
    v2: float

    def __post_init__(self) -> None:
        if self.scale not in ("linear", "log"):
            raise ValueError(f"axis scale must be 'linear' or 'log', got {self.scale!r}")
        if self.p1 == self.p2:
            raise ValueError(f"calibration pixels must differ, got {self.p1!r} twice")
        if self.v1 == self.v2:
            raise ValueError(f"calibration values must differ, got {self.v1!r} twice")
        if self.scale == "log" and (self.v1 <= 0 or self.v2 <= 0):
            raise ValueError(f"a log axis needs positive values, got {self.v1!r}, {self.v2!r}")

    @classmethod
    def from_mapping(cls, spec: Mapping[str, Any]) -> AxisCalibration:
        (p1, v1), (p2, v2) = spec["points"]
        return cls(spec["scale"], float(p1), float(v1), float(p2), float(v2))

    def to_value(self, pixel: float | NDArray[np.float64]) -> float | NDArray[np.float64]:
        """Axis value at ``pixel``."""
        fraction = (np.asarray(pixel, dtype=float) - self.p1) / (self.p2 - self.p1)
        if self.scale == "linear":
            out = self.v1 + fraction * (self.v2 - self.v1)
        else:
            low, high = math.log10(self.v1), math.log10(self.v2)
            out = 10.0 ** (low + fraction * (high - low))
        return float(out) if np.ndim(out) == 0 else out


@dataclass(frozen=True)
class Points:
    """Checked points of one curve: time in seconds, attrited fraction in [0, 1].

    ``sigma`` (the standard uncertainty of each fraction) is None when the CSV gives none;
    ``lines`` are the CSV line numbers the points came from.
    """

    time: NDArray[np.float64]
    fraction: NDArray[np.float64]
    sigma: NDArray[np.float64] | None
    lines: tuple[int, ...]
    source: str


def _error(path: Path, line: int, message: str) -> DigitiseError:
    return DigitiseError(f"{path}, line {line}: {message}")


def _number(path: Path, line: int, column: str, text: str) -> float:
    return csv_number(path, line, column, text, error=DigitiseError)


def _rows(path: Path) -> tuple[int, list[str], list[tuple[int, list[str]]]]:
    """(header line number, header, [(line number, cells)]) with blanks and comments dropped."""
    return csv_rows(path, what="digitised CSV", error=DigitiseError, rows="points")


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _side_by_side(header: list[str], rows: list[tuple[int, list[str]]]) -> bool:
    """A WebPlotDigitizer 'all datasets' export: names over column pairs, then X,Y,X,Y,..."""
    if not rows:
        return False
    second = [c.strip().lower() for c in rows[0][1]]
    while second and not second[-1]:
        second.pop()
    pairs = len(second) // 2
    return (
        pairs >= 1
        and len(second) == 2 * pairs
        and second == ["x", "y"] * pairs
        and any(header[2 * i] for i in range(pairs) if 2 * i < len(header))
        and not any(c for i, c in enumerate(header) if i % 2 == 1)
    )


def _layout(
    source: Path,
    header_line: int,
    header: list[str],
    rows: list[tuple[int, list[str]]],
    columns: tuple[str, str],
    dataset: str | None,
) -> tuple[dict[str, int], list[tuple[int, list[str]]]]:
    """({column: position}, data rows) for any of the accepted layouts (module docstring)."""
    lowered = [c.lower() for c in header]
    if _side_by_side(header, rows):
        names = {header[i]: i for i in range(0, len(header), 2) if header[i]}
        if dataset is None:
            if len(names) != 1:
                raise _error(
                    source,
                    header_line,
                    f"WebPlotDigitizer export of {len(names)} datasets "
                    f"({', '.join(repr(n) for n in names)}): say which one is this series "
                    "(digitisation.dataset)",
                )
            (dataset,) = names
        if dataset not in names:
            raise _error(
                source,
                header_line,
                f"no dataset {dataset!r} (digitisation.dataset) in this WebPlotDigitizer "
                f"export; it holds {', '.join(repr(n) for n in names)}",
            )
        x = names[dataset]
        kept = [
            (line, cells) for line, cells in rows[1:] if any(c.strip() for c in cells[x : x + 2])
        ]
        return {columns[0]: x, columns[1]: x + 1}, kept
    if dataset is not None:
        raise _error(
            source,
            header_line,
            f"digitisation.dataset = {dataset!r}, but this file is not a WebPlotDigitizer "
            "export of several named datasets (first row: names, second row: X,Y,...)",
        )
    if header and all(_is_number(c) for c in header if c) and _is_number(header[0]):
        index = {columns[0]: 0, columns[1]: 1}
        if columns == _VALUE_COLUMNS and len(header) >= 3:
            index["sigma"] = 2
        return index, [(header_line, header), *rows]
    if lowered[:2] == ["x", "y"] and not any(lowered[2:]):
        return {columns[0]: 0, columns[1]: 1}, rows
    missing = [c for c in columns if c not in lowered]
    if missing:
        raise _error(
            source,
            header_line,
            f"header {','.join(lowered)!r} lacks column(s) {', '.join(missing)} "
            f"(expected {','.join(columns)}{'' if columns == _PIXEL_COLUMNS else '[,sigma]'}"
            ", x,y, or no header)",
        )
    return {name: lowered.index(name) for name in (*columns, "sigma") if name in lowered}, rows


def read_points(
    path: str | os.PathLike[str],
    *,
    time_units: str = "s",
    fraction_units: str = "1",
    calibration: Mapping[str, AxisCalibration] | None = None,
    dataset: str | None = None,
) -> Points:
    """Read a digitised CSV, map pixels through ``calibration`` if given, and check every row.

    ``calibration`` (keys ``time`` and ``fraction``) switches to pixel columns; the calibrated
    values are then in ``time_units`` and ``fraction_units`` like a values export.
    ``dataset`` names the dataset of a WebPlotDigitizer side-by-side export that is this series.
    """
    source = Path(path)
    if time_units not in TIME_UNITS:
        raise ValueError(f"time units must be one of {sorted(TIME_UNITS)}, got {time_units!r}")
    if fraction_units not in FRACTION_UNITS:
        raise ValueError(
            f"fraction units must be one of {sorted(FRACTION_UNITS)}, got {fraction_units!r}"
        )
    header_line, header, rows = _rows(source)
    columns = _PIXEL_COLUMNS if calibration is not None else _VALUE_COLUMNS
    index, rows = _layout(source, header_line, header, rows, columns, dataset)
    time_scale = TIME_UNITS[time_units]
    fraction_scale = FRACTION_UNITS[fraction_units]

    times: list[float] = []
    fractions: list[float] = []
    sigmas: list[float] = []
    lines: list[int] = []
    for line, cells in rows:

        def cell(name: str, line: int = line, cells: list[str] = cells) -> float:
            position = index[name]
            if position >= len(cells) or not cells[position].strip():
                raise _error(source, line, f"column {name} is missing")
            return _number(source, line, name, cells[position].strip())

        if calibration is not None:
            x, y = cell("x_pixel"), cell("y_pixel")
            raw_time = calibration["time"].to_value(x)
            raw_fraction = calibration["fraction"].to_value(y)
            where = f" (from pixel x = {x:g}, y = {y:g})"
        else:
            raw_time, raw_fraction = cell("time"), cell("attrited_fraction")
            where = ""
        time = raw_time * time_scale
        fraction = raw_fraction * fraction_scale
        if time < 0:
            raise _error(source, line, f"time = {raw_time!r} {time_units} is negative{where}")
        if not 0 <= fraction <= 1:
            raise _error(
                source,
                line,
                f"attrited_fraction = {raw_fraction!r} ({fraction_units}) lies outside "
                f"[0, 1]{where}",
            )
        if times and not time > times[-1]:
            raise _error(
                source,
                line,
                f"time = {raw_time!r} {time_units} does not increase (previous row, line "
                f"{lines[-1]}: {times[-1] / time_scale!r}){where}",
            )
        if "sigma" in index:
            sigma = cell("sigma") * fraction_scale
            if not sigma > 0:
                raise _error(source, line, f"sigma = {sigma / fraction_scale!r} must be > 0")
            sigmas.append(sigma)
        times.append(time)
        fractions.append(fraction)
        lines.append(line)
    if not times:
        raise DigitiseError(f"{source}: header only, no points")
    return Points(
        time=np.array(times),
        fraction=np.array(fractions),
        sigma=np.array(sigmas) if "sigma" in index else None,
        lines=tuple(lines),
        source=str(source),
    )


def _calibration(record: Record) -> dict[str, AxisCalibration] | None:
    digitisation = record.digitisation
    if digitisation.get("format") != "pixels":
        return None
    spec = digitisation["calibration"]
    return {axis: AxisCalibration.from_mapping(spec[axis]) for axis in ("time", "fraction")}


def _series(
    time: NDArray[np.float64],
    fraction: NDArray[np.float64],
    sigma: NDArray[np.float64] | None,
    attrs: Mapping[str, Any],
) -> xr.Dataset:
    data_vars: dict[str, Any] = {
        "attrited_fraction": variable("point", fraction, "1", "attrited weight fraction W'"),
    }
    if sigma is not None:
        data_vars["sigma"] = variable(
            "point", sigma, "1", "standard uncertainty of the attrited fraction"
        )
    return xr.Dataset(
        data_vars,
        coords={"time": variable("point", time, "s", "attrition time")},
        attrs=dict(attrs),
    )


def points_dataset(record: Record, points: Points) -> xr.Dataset:
    """The Dataset of a digitised series (kind = 'digitised')."""
    return _series(
        points.time,
        points.fraction,
        points.sigma,
        {
            **record.attributes(),
            "kind": KIND_DIGITISED,
            "points_file": Path(points.source).name,
            "n_above_plateau": int(np.count_nonzero(points.fraction > PLATEAU)),
            "description": (
                f"Points digitised from {record.data['source']['citation']} "
                f"(Lim & Wang 2005, Fig. {record.figure})."
            ),
        },
    )


def reported_curve_dataset(record: Record, n_points: int) -> xr.Dataset:
    """The paper's reported curve (kind = 'reported_curve'): Eq. 3 at the reported D.

    ``n_points`` equally spaced times over the record's window (both ends included). These are
    not measurements: the file and every figure say so.
    """
    if int(n_points) != n_points or n_points < 3:
        raise ValueError(f"a reported curve needs an integer n_points >= 3, got {n_points!r}")
    start, stop = record.window_seconds
    time = np.linspace(start, stop, int(n_points))
    fraction = np.asarray(attrited_fraction(time, record.reported_D))
    return _series(
        time,
        fraction,
        None,
        {
            **record.attributes(),
            "kind": KIND_REPORTED,
            "points_file": "none",
            "n_above_plateau": 0,
            "description": (
                "NOT MEASURED: Eq. 3 of Lim & Wang (2005) evaluated at the D the paper reports "
                f"(Fig. {record.figure}), over a time window chosen by this project, because no "
                "digitised points of this series exist yet."
            ),
        },
    )


def series_dataset(
    record: Record, *, n_points: int, points: str | os.PathLike[str] | None = None
) -> xr.Dataset:
    """Digitised points when the series has a CSV, else the reported curve.

    ``points`` is the ``values`` CSV that ``attrition digitise-image`` made from the record's
    image (in the record's axes units); a record with an image needs it.
    """
    if points is not None:
        found = read_points(
            points, time_units=record.time_units, fraction_units=record.fraction_units
        )
        return points_dataset(record, found)
    if record.data.get("image"):
        raise ValueError(
            f"{record.path}: the points of this series come from its image "
            f"{record.data['image']['file']}: run `attrition digitise-image` and pass its CSV "
            "(--points)"
        )
    csv_path = points_path(record)
    if csv_path is None:
        return reported_curve_dataset(record, n_points)
    found = read_points(
        csv_path,
        time_units=record.time_units,
        fraction_units=record.fraction_units,
        calibration=_calibration(record),
        dataset=record.digitisation.get("dataset"),
    )
    return points_dataset(record, found)


def user_dataset(points: Points, series_id: str) -> xr.Dataset:
    """The Dataset of a user's own CSV (kind = 'user_data'), with no literature metadata."""
    return _series(
        points.time,
        points.fraction,
        points.sigma,
        {
            "series_id": series_id,
            "kind": KIND_USER,
            "points_file": Path(points.source).name,
            "n_above_plateau": int(np.count_nonzero(points.fraction > PLATEAU)),
            "description": f"Points read from {Path(points.source).name}.",
        },
    )
