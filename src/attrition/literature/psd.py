"""Measured size distributions over time, read from a CSV and checked at the door.

The file (long form, one measured point a line)::

    # optional comment lines (and blank lines) anywhere
    time,size,cumulative_undersize
    0,100,0.00
    0,200,0.40
    0,400,1.00
    30,100,0.05
    30,200,0.46
    30,400,1.00

* ``time``: the attrition time of the distribution, in ``time_units`` (``s``, ``min``, ``h``,
  ``d``; the CLI's ``--time-units``, default s); >= 0. The rows of one time come together and
  the times increase from one block to the next; the **first time must be 0**: the initial
  distribution, from which Eq. 1 is solved.
* ``size``: a particle size (a sieve aperture, a bin's upper edge), in ``size_units`` (``um``,
  ``mm``, ``m``; ``--size-units``, default um); > 0 and strictly increasing within a time. The
  sizes may differ from one time to the next.
* ``cumulative_undersize``: the mass fraction of particles of size <= ``size``, in [0, 1] (or in
  % with ``fraction_units = "%"``).

``d0`` (the size that maps to x = 1) is given (``--d0``, in ``size_units``) or taken as the
largest size of the t = 0 distribution; no size may exceed it. At x = 1 the model holds W = 1
(the paper's boundary condition), and a t = 0 fraction below 1 at ``d0`` is read as the fraction
strictly below ``d0`` (:mod:`attrition.model.initial_profile`).

Every row is checked: a missing column, a non-number, a negative time, a time that decreases, a
first time that is not 0, a size that is not > 0, does not increase within its time or exceeds
``d0``, a fraction outside [0, 1] and a fraction below that of the smaller size before it (a
cumulative undersize cannot fall with size) each raise :class:`SizeDistributionError` (a ValueError)
naming the file, the line and the value. A file with no distribution after t = 0 is refused.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Final

import numpy as np
from numpy.typing import NDArray

from attrition.io.csv_table import csv_number, csv_rows
from attrition.literature.records import FRACTION_UNITS, TIME_UNITS

__all__ = [
    "COLUMNS",
    "SIZE_UNITS",
    "SizeDistributionError",
    "SizeDistributions",
    "in_log_size",
    "read_size_distributions",
]

COLUMNS: Final = ("time", "size", "cumulative_undersize")

SIZE_UNITS: Final = {"um": 1e-6, "mm": 1e-3, "m": 1.0}
"""Accepted size units and their length in metres."""


class SizeDistributionError(ValueError):
    """A size-distribution CSV holds a row that cannot be a point of a cumulative distribution."""


@dataclass(frozen=True)
class SizeDistributions:
    """Checked distributions, one per measured time, on the union of their sizes.

    Attributes
    ----------
    time : (k,) times in s, strictly increasing, the first 0.
    size : (m,) every size measured at any time, m, increasing.
    fraction : (k, m) cumulative undersize W, dimensionless; NaN where a time lacks a size.
    line : (k, m) the CSV line of each point; 0 where none.
    d0 : the size at x = 1, m.
    source : the file read.   time_units, size_units, fraction_units : the file's units.
    sigma : (k, m) standard uncertainty of each W (from replicates), or None where none.
    scale : ``"linear"``, x = d / d0 (the paper's Eq. 1), or ``"log"``, x = ln(d / d_min) /
        ln(d0 / d_min) (Eq. 1 in log size: not the paper's model, :func:`in_log_size`).
    d_min : the size at x = 0 of the log scale, m (NaN on the linear one).
    notes : how the file was read (the wide layout's form, classes, replicates), for the output.
    errors_in : where the measurement's independent errors lie: ``"class"`` (the default: W is
        the sum of class masses, sieve weights or an instrument's densities, whose errors are
        independent from class to class) or ``"cumulative"`` (errors independent in W itself,
        as in a digitised cumulative curve). The verdict's runs test takes its residuals there.
    """

    time: NDArray[np.float64]
    size: NDArray[np.float64]
    fraction: NDArray[np.float64]
    line: NDArray[np.int64]
    d0: float
    source: str
    time_units: str
    size_units: str
    fraction_units: str
    sigma: NDArray[np.float64] | None = None
    scale: str = "linear"
    d_min: float = math.nan
    notes: str = ""
    errors_in: str = "class"

    @property
    def x(self) -> NDArray[np.float64]:
        """(m,) dimensionless sizes on the fit's scale (d / d0 on the linear one)."""
        return self.x_of_size(self.size)

    def x_of_size(self, size: NDArray[np.float64]) -> NDArray[np.float64]:
        """Dimensionless x of sizes ``size`` (m) on this scale."""
        if self.scale == "log":
            return np.log(size / self.d_min) / math.log(self.d0 / self.d_min)
        return size / self.d0

    def size_of_x(self, x: NDArray[np.float64]) -> NDArray[np.float64]:
        """Sizes (m) of dimensionless x on this scale."""
        if self.scale == "log":
            return self.d_min * (self.d0 / self.d_min) ** x
        return x * self.d0

    def initial(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """The t = 0 distribution: (x, W0) at its measured sizes."""
        measured = np.isfinite(self.fraction[0])
        return self.x[measured], self.fraction[0, measured]


def _error(path: Path, line: int, message: str) -> SizeDistributionError:
    return SizeDistributionError(f"{path}, line {line}: {message}")


def _rows(path: Path) -> tuple[int, list[str], list[tuple[int, list[str]]]]:
    """(header line, lower-case header, [(line, cells)]) with blank lines and comments dropped."""
    line, header, rows = csv_rows(path, what="size-distribution CSV", error=SizeDistributionError)
    return line, [c.lower() for c in header], rows


def _units(name: str, value: str, table: dict[str, float]) -> float:
    if value not in table:
        raise ValueError(f"{name} must be one of {sorted(table)}, got {value!r}")
    return table[value]


def read_size_distributions(
    path: str | os.PathLike[str],
    *,
    time_units: str = "s",
    size_units: str = "um",
    fraction_units: str = "1",
    d0: float | None = None,
) -> SizeDistributions:
    """Read and check a size-distribution CSV (format: the module docstring).

    ``d0`` is in ``size_units``; None takes the largest size of the t = 0 distribution.
    """
    source = Path(path)
    time_scale = _units("time units", time_units, TIME_UNITS)
    size_scale = _units("size units", size_units, SIZE_UNITS)
    fraction_scale = _units("fraction units", fraction_units, FRACTION_UNITS)
    if d0 is not None and not (math.isfinite(d0) and d0 > 0):
        raise ValueError(f"d0 must be finite and > 0, got {d0!r} {size_units}")
    header_line, header, rows = _rows(source)
    missing = [c for c in COLUMNS if c not in header]
    if missing:
        raise _error(
            source,
            header_line,
            f"header {','.join(header)!r} lacks column(s) {', '.join(missing)} "
            f"(expected {','.join(COLUMNS)})",
        )
    index = {name: header.index(name) for name in COLUMNS}

    def cell(line: int, cells: list[str], name: str) -> float:
        position = index[name]
        if position >= len(cells) or not cells[position].strip():
            raise _error(source, line, f"column {name} is missing")
        return csv_number(source, line, name, cells[position].strip(), error=SizeDistributionError)

    blocks: list[tuple[float, list[tuple[int, float, float]]]] = []
    for line, cells in rows:
        time, size, fraction = (cell(line, cells, name) for name in COLUMNS)
        if time < 0:
            raise _error(source, line, f"time = {time!r} {time_units} is negative")
        if not blocks and time != 0:
            raise _error(
                source,
                line,
                f"the first time is {time!r} {time_units}, not 0: the file has no t = 0 "
                "(initial) distribution",
            )
        if size <= 0:
            raise _error(source, line, f"size = {size!r} {size_units} is not > 0")
        if not 0 <= fraction * fraction_scale <= 1:
            raise _error(
                source,
                line,
                f"cumulative_undersize = {fraction!r} ({fraction_units}) lies outside [0, 1]",
            )
        if blocks and time == blocks[-1][0]:
            previous_line, previous_size, previous_fraction = blocks[-1][1][-1]
            if not size > previous_size:
                raise _error(
                    source,
                    line,
                    f"size = {size!r} {size_units} does not increase within time {time!r} "
                    f"{time_units} (line {previous_line}: {previous_size!r})",
                )
            if fraction < previous_fraction:
                raise _error(
                    source,
                    line,
                    f"cumulative_undersize = {fraction!r} at size {size!r} {size_units} is below "
                    f"{previous_fraction!r} at the smaller size {previous_size!r} {size_units} "
                    f"(line {previous_line}): a cumulative undersize cannot fall with size",
                )
            blocks[-1][1].append((line, size, fraction))
        elif blocks and time < blocks[-1][0]:
            raise _error(
                source,
                line,
                f"time = {time!r} {time_units} is earlier than the block before it "
                f"({blocks[-1][0]!r}, line {blocks[-1][1][-1][0]}): rows must come in "
                "increasing time",
            )
        else:
            blocks.append((time, [(line, size, fraction)]))
    if not blocks:
        raise SizeDistributionError(f"{source}: header only, no rows")
    if len(blocks) < 2:
        raise SizeDistributionError(
            f"{source}: only the t = 0 distribution; D needs at least one later time"
        )

    largest_initial = blocks[0][1][-1][1]
    top = largest_initial if d0 is None else float(d0)
    for _, points in blocks:
        for line, size, _ in points:
            if size > top:
                raise _error(
                    source,
                    line,
                    f"size = {size!r} {size_units} exceeds d0 = {top!r} {size_units}"
                    + (" (the largest size at t = 0)" if d0 is None else ""),
                )
    sizes = np.unique([size for _, points in blocks for _, size, _ in points])
    fraction_grid = np.full((len(blocks), sizes.size), math.nan)
    line_grid = np.zeros((len(blocks), sizes.size), dtype=np.int64)
    for k, (_, points) in enumerate(blocks):
        for line, size, fraction in points:
            j = int(np.searchsorted(sizes, size))
            fraction_grid[k, j] = fraction * fraction_scale
            line_grid[k, j] = line
    return SizeDistributions(
        time=np.array([time for time, _ in blocks]) * time_scale,
        size=sizes * size_scale,
        fraction=fraction_grid,
        line=line_grid,
        d0=top * size_scale,
        source=str(source),
        time_units=time_units,
        size_units=size_units,
        fraction_units=fraction_units,
    )


def in_log_size(data: SizeDistributions, d_min: float | None = None) -> SizeDistributions:
    """The same distributions on the log-size scale x = ln(d / d_min) / ln(d0 / d_min).

    Eq. 1 on this x is **not the paper's model** (the paper diffuses in d / d0); it is the
    natural reading of a distribution that spreads over decades of size. ``d_min`` (m, below
    every size) is the size at x = 0, where Eq. 1 holds W = 0; None takes one class below the
    smallest size, d_1^2 / d_2 (the smallest size over the ratio of the two smallest). A D on
    this scale is a diffusivity in ln d divided by ln(d0 / d_min)^2: D_ln = D ln(d0 / d_min)^2
    (1/s), which near a size d acts as a diffusivity D_ln d^2 in d, i.e. as the linear
    scale's D (in d / d0) of D_ln (d / d0)^2.
    """
    if d_min is None:
        first, second = data.size[0], data.size[1] if data.size.size > 1 else 2 * data.size[0]
        d_min = float(first * first / second)
    if not (math.isfinite(d_min) and 0 < d_min < data.size[0]):
        raise ValueError(
            f"d_min must lie in (0, {data.size[0]!r}) m, below every size, got {d_min!r} m"
        )
    return replace(data, scale="log", d_min=float(d_min))
