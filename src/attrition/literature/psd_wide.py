"""Size distributions over time from a wide export, as laser-diffraction instruments and sieve
tables write them: one size column, then one column per time (``fit-psd --layout wide``)::

    Sample: breakage test 3          <- lines before the header are a preamble, skipped
    # comments and blank lines are skipped anywhere
    Size (um),10 s,10 s,10 s,60 s,60 s,60 s,
    0.5,0.0,0.0,0.0,0.01,0.0,0.02,
    ...

* **Header**: the last row before the first row of numbers. Its first cell names the size
  column; every other cell names a time: the first number in the cell (``10``, ``10 s``,
  ``t=10``) in ``time_units``. Columns with the same time are **replicates** of one
  measurement. Empty trailing columns (trailing commas) are dropped.
* **Sizes** (``size_units``) strictly increasing or strictly decreasing (sieve tables list the
  coarsest first); ``classes`` says what each size is: the ``upper`` edge of its class (the
  default; sieve apertures, Q3 at that size), the ``lower`` edge, or the ``centre``. Edges of
  centres are their geometric means; the one missing end edge (the finest class's lower edge,
  the coarsest's upper edge, or both for centres) is extrapolated geometrically from its
  neighbours, as for the log-spaced classes of laser diffraction.
* **Form** of the values, ``form``: ``Q3`` the cumulative undersize at each class's upper edge
  (fraction, or % where a column ends near 100); ``class`` the fraction of the mass in each
  class (% or fraction); ``q3`` the density per unit size (mass of a class = q3 times its
  width); ``q3lg`` the density per log10 size (q3 times log10(upper / lower)). ``auto`` reads
  ``Q3`` where every column ends within 2 % of 1 or of 100, ``class`` where every column sums
  to within 2 % of 1 or 100, and refuses anything else, asking for ``q3`` or ``q3lg``: the two
  densities cannot be told apart from the numbers. Class masses are normalised to 1 per
  column (their sums are stated); a cumulative undersize is read as given and must not fall
  with size (refused with the file, the line and both values).
* **Classes empty at every time** at either end (the tens of empty channels of a laser
  diffraction export) are dropped and counted; d0 (x = 1) is then the upper edge of the
  coarsest class left (or ``d0``), where W = 1. Empty classes inside the range are kept.
* **Replicates**: W is their mean; with at least :data:`MIN_REPLICATES` at every time after the
  first, the standard error of that mean (their standard deviation over the square root of
  their number, per point, floored at a tenth of that time's rms so that a point where the
  replicates agree exactly does not take all the weight) is each point's uncertainty
  ``sigma``, which ``fit-psd`` then uses as the weights; with fewer, no sigma, and the notes
  say why.
* The errors of an instrument's export lie in the class masses (a Q3 column is their sum),
  independent from class to class; W has errors correlated along size. ``errors_in`` is left
  at ``"class"``, and the verdict's runs test takes the residuals of the class masses.
* **Times**: the first must be 0 (the initial distribution), unless ``start_at_first``: then
  the first measured time is the initial distribution and later times count from it.

A cell that is not a number, an empty cell in a time column that has values, a header cell
without a time, sizes that are not monotonic, a negative value, or a falling cumulative each
raise :class:`attrition.literature.psd.SizeDistributionError` naming the file, the line (and
column) and the value. The result is the :class:`SizeDistributions` the long form gives, with
``notes`` saying how the file was read.
"""

from __future__ import annotations

import math
import os
import re
from pathlib import Path
from typing import Final

import numpy as np
from numpy.typing import NDArray

from attrition.io.csv_table import csv_number, csv_rows
from attrition.literature.psd import SIZE_UNITS, SizeDistributionError, SizeDistributions
from attrition.literature.records import FRACTION_UNITS, TIME_UNITS

__all__ = ["CLASSES", "FORMS", "MIN_REPLICATES", "read_wide_distributions"]

FORMS: Final = ("auto", "Q3", "class", "q3", "q3lg")
CLASSES: Final = ("upper", "lower", "centre")
MIN_REPLICATES: Final = 3
"""Fewest replicates at every time for their spread to weight the fit."""

_CLOSE: Final = 0.02  # auto: a column ends (Q3) or sums (class) within 2 % of 1 or 100
_NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")


def _error(path: Path, line: int, message: str) -> SizeDistributionError:
    return SizeDistributionError(f"{path}, line {line}: {message}")


def _is_number(text: str) -> bool:
    try:
        return math.isfinite(float(text))
    except ValueError:
        return False


def _edges(sizes: NDArray[np.float64], classes: str) -> tuple[NDArray, NDArray]:
    """(lower, upper) edges of the classes of increasing ``sizes`` read as ``classes``."""
    s = sizes
    if classes == "upper":
        return np.r_[s[0] * s[0] / s[1], s[:-1]], s
    if classes == "lower":
        return s, np.r_[s[1:], s[-1] * s[-1] / s[-2]]
    inner = np.sqrt(s[:-1] * s[1:])
    return np.r_[s[0] * s[0] / inner[0], inner], np.r_[inner, s[-1] * s[-1] / inner[-1]]


def _table(source: Path) -> tuple[int, list[str], list[tuple[int, list[str]]], int]:
    """(header line, header, data rows, preamble lines) with trailing empty columns dropped."""
    first_line, first, rest = csv_rows(source, what="wide size-distribution CSV",
                                       error=SizeDistributionError)  # fmt: skip
    rows = [(first_line, first), *rest]
    start = next((i for i, (_, cells) in enumerate(rows) if cells and _is_number(cells[0])), None)
    if start is None:
        raise SizeDistributionError(f"{source}: no row of numbers (a size, then values)")
    if start == 0:
        raise _error(source, rows[0][0], "no header row of times before the first row of numbers")
    header_line, header = rows[start - 1]
    header = [c.strip() for c in header]
    data = [(line, [c.strip() for c in cells]) for line, cells in rows[start:]]
    width = max(len(header), *(len(cells) for _, cells in data))
    used = [
        c
        for c in range(width)
        if (c < len(header) and header[c]) or any(c < len(r) and r[c] for _, r in data)
    ]
    width = used[-1] + 1 if used else 0
    return header_line, (header + [""] * width)[:width], data, start - 1


def read_wide_distributions(
    path: str | os.PathLike[str],
    *,
    form: str = "auto",
    classes: str = "upper",
    start_at_first: bool = False,
    time_units: str = "s",
    size_units: str = "um",
    fraction_units: str = "1",
    d0: float | None = None,
) -> SizeDistributions:
    """Read a wide export (format: the module docstring). ``d0`` in ``size_units``; None takes
    the upper edge of the coarsest class that holds mass at some time."""
    source = Path(path)
    if form not in FORMS:
        raise ValueError(f"form must be one of {', '.join(FORMS)}, got {form!r}")
    if classes not in CLASSES:
        raise ValueError(f"classes must be one of {', '.join(CLASSES)}, got {classes!r}")
    time_scale, size_scale = TIME_UNITS[time_units], SIZE_UNITS[size_units]
    header_line, header, data, preamble = _table(source)
    times: list[float] = []
    for c, cell in enumerate(header[1:], start=1):
        found = _NUMBER.search(cell)
        if found is None:
            raise _error(source, header_line, f"column {c + 1} header {cell!r} names no time")
        times.append(float(found.group()))
    if not times:
        raise _error(source, header_line, "no time columns after the size column")
    values = np.full((len(data), len(times)), math.nan)
    sizes = np.empty(len(data))
    lines = np.array([line for line, _ in data], dtype=np.int64)
    for r, (line, cells) in enumerate(data):
        cells = cells + [""] * (len(header) - len(cells))
        sizes[r] = csv_number(source, line, header[0] or "size", cells[0],
                              error=SizeDistributionError)  # fmt: skip
        for c in range(1, len(header)):
            name = f"column {c + 1} ({header[c]!r})"
            if not cells[c]:
                raise _error(source, line, f"{name} is empty")
            values[r, c - 1] = csv_number(source, line, name, cells[c],
                                          error=SizeDistributionError)  # fmt: skip
            if values[r, c - 1] < 0:
                raise _error(source, line, f"{name} = {cells[c]!r} is negative")
    if len(data) < 2:
        raise SizeDistributionError(f"{source}: {len(data)} size class(es): too few")
    steps = np.diff(sizes)
    if (steps < 0).all():
        sizes, values, lines = sizes[::-1], values[::-1], lines[::-1]
    elif not (steps > 0).all():
        bad = int(np.argmax(steps <= 0 if steps[0] > 0 else steps >= 0)) + 1
        raise _error(source, int(lines[bad]), f"size {sizes[bad]!r} {size_units} breaks the "
                     f"monotonic order of the size column (line {lines[bad - 1]}: "
                     f"{sizes[bad - 1]!r})")  # fmt: skip
    if sizes[0] <= 0:
        raise _error(source, int(lines[0]), f"size {sizes[0]!r} {size_units} is not > 0")
    lower, upper = _edges(sizes, classes)

    detected = ""
    if form == "auto":
        ends, sums = values[-1], values.sum(axis=0)
        for name, test in (("Q3", ends), ("class", sums)):
            for scale in (1.0, 100.0):
                if (np.abs(test / scale - 1.0) <= _CLOSE).all():
                    form, detected = name, f"detected: every column {_why(name, scale)}"
                    break
            if form != "auto":
                break
        else:
            raise SizeDistributionError(
                f"{source}: cannot tell the form of the values: the columns neither end near 1 "
                "or 100 (Q3) nor sum to it (class); give --form q3 (density per size) or q3lg "
                "(density per log10 size), or Q3 / class"
            )
    note_form = f"form {form}" + (f" ({detected})" if detected else " (--form)")
    if form == "Q3":
        percent = fraction_units == "%" or (fraction_units == "1" and values.max() > 1.0 + _CLOSE)
        W = values * (FRACTION_UNITS["%"] if percent else FRACTION_UNITS[fraction_units])
        for c in range(W.shape[1]):
            falls = np.nonzero(np.diff(W[:, c]) < 0)[0]
            if falls.size:
                r = int(falls[0]) + 1
                message = (
                    f"column {c + 2} ({header[c + 1]!r}): Q3 = {values[r, c]!r} at size "
                    f"{sizes[r]!r} {size_units} is below {values[r - 1, c]!r} at the smaller "
                    f"size {sizes[r - 1]!r} (line {lines[r - 1]}): a cumulative undersize "
                    "cannot fall with size"
                )
                raise _error(source, int(lines[r]), message)
            if W[-1, c] > 1.0 + 1e-9:
                raise _error(source, int(lines[-1]), f"column {c + 2}: Q3 = {values[-1, c]!r} "
                             f"exceeds {'100 %' if percent else '1'}")  # fmt: skip
        masses = np.diff(np.vstack([np.zeros(W.shape[1]), W]), axis=0)
        note_form += ", in %" if percent else ""
    else:
        width = {"class": np.ones_like(sizes), "q3": upper - lower,
                 "q3lg": np.log10(upper / lower)}[form]  # fmt: skip
        masses = values * width[:, np.newaxis]
        totals = masses.sum(axis=0)
        if not (totals > 0).all():
            c = int(np.argmin(totals > 0))
            raise SizeDistributionError(
                f"{source}: column {c + 2} ({header[c + 1]!r}) holds no mass"
            )
        masses = masses / totals
        spread = f"{totals.min():.4g}-{totals.max():.4g}"
        note_form += f", each column normalised to 1 (sums {spread})"

    full = np.abs(masses) > 1e-12
    occupied = np.nonzero(full.any(axis=1))[0]
    low, high = int(occupied[0]), int(occupied[-1])
    dropped = (low, len(sizes) - 1 - high)
    keep = slice(low, high + 1)
    masses, upper, lines = masses[keep], upper[keep], lines[keep]
    W = np.clip(np.cumsum(masses, axis=0), 0.0, 1.0)  # at the upper edges

    order = sorted(set(times))
    groups = [[c for c, t in enumerate(times) if t == when] for when in order]
    fraction = np.array([W[:, g].mean(axis=1) for g in groups])
    counts = [len(g) for g in groups]
    sigma = None
    if len(groups) >= 2 and min(counts[1:]) >= MIN_REPLICATES:
        spread = np.array([W[:, g].std(axis=1, ddof=1) / math.sqrt(len(g)) if len(g) > 1
                           else np.zeros(len(W)) for g in groups])  # fmt: skip
        floor = 0.1 * np.sqrt(np.mean(spread**2, axis=1, keepdims=True))
        sigma = np.sqrt(spread**2 + floor**2)
        weights = f"replicate spread used as weights ({min(counts[1:])}+ at every time)"
    elif max(counts) > 1:
        weights = (f"replicates averaged; too few (fewest {min(counts[1:] or counts)}, "
                   f"{MIN_REPLICATES} needed at every time) to weight the fit")  # fmt: skip
    else:
        weights = "no replicates"
    when = np.array(order) * time_scale
    if start_at_first:
        shift = when[0]
        when = when - shift
        timing = f"times counted from the first, {order[0]:g} {time_units} (--start-at-first)"
    elif when[0] != 0:
        raise _error(source, header_line, f"the first time is {order[0]!r} {time_units}, not 0:"
                     " the file has no t = 0 (initial) distribution (--start-at-first takes the "
                     "first measured one as the initial distribution)")  # fmt: skip
    else:
        timing = "first time 0"
    if len(order) < 2:
        raise SizeDistributionError(f"{source}: only one time; D needs at least one later time")
    top = float(upper[-1]) if d0 is None else float(d0)
    if top < upper[-1] * (1 - 1e-12):
        raise _error(source, int(lines[-1]), f"the coarsest class reaches {upper[-1]!r} "
                     f"{size_units}, above d0 = {top!r} {size_units}")  # fmt: skip
    notes = (
        f"wide layout: {note_form}; sizes read as class {classes} edges"
        + (" (centres, edges their geometric means)" if classes == "centre" else "")
        + f" (--classes); {len(times)} time columns at {len(order)} times, {weights}; "
        f"{dropped[0]} empty classes dropped at the fine end and {dropped[1]} at the coarse end"
        + (f"; {preamble} preamble line(s) skipped" if preamble else "")
        + f"; {timing}"
    )
    return SizeDistributions(
        time=when,
        size=upper * size_scale,
        fraction=fraction,
        line=np.tile(lines, (len(order), 1)),
        d0=top * size_scale,
        source=str(source),
        time_units=time_units,
        size_units=size_units,
        fraction_units=fraction_units,
        sigma=sigma,
        notes=notes,
    )


def _why(form: str, scale: float) -> str:
    target = "100" if scale == 100.0 else "1"
    return f"ends at {target}" if form == "Q3" else f"sums to {target}"
