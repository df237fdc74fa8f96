"""The one reader of the small CSV inputs (digitised points, size distributions): numbered rows,
blank lines and ``#`` comments dropped, numbers checked with the file and line in the message."""

from __future__ import annotations

import csv
import math
from pathlib import Path

__all__ = ["csv_number", "csv_rows"]


def csv_rows(
    path: Path, *, what: str, error: type[ValueError], rows: str = "rows"
) -> tuple[int, list[str], list[tuple[int, list[str]]]]:
    """(line number of the first row, the first row with its cells stripped, [(line number,
    cells)] of the rest) of the CSV ``path`` (a ``what`` of ``rows``, for the messages), blank
    lines and lines starting with ``#`` dropped; ``error`` if nothing is left."""
    try:
        handle = path.open(newline="")
    except FileNotFoundError:
        raise FileNotFoundError(f"{path}: no such {what}") from None
    with handle:
        numbered = [
            (number, row)
            for number, row in enumerate(csv.reader(handle), start=1)
            if row and any(c.strip() for c in row) and not row[0].lstrip().startswith("#")
        ]
    if not numbered:
        raise error(f"{path}: no header and no {rows}")
    first_line, first = numbered[0]
    return first_line, [c.strip() for c in first], numbered[1:]


def csv_number(path: Path, line: int, column: str, text: str, *, error: type[ValueError]) -> float:
    """The finite number in ``text`` (cell ``column`` of ``line``), else ``error`` naming them."""
    try:
        value = float(text)
    except ValueError:
        raise error(f"{path}, line {line}: {column} = {text!r} is not a number") from None
    if not math.isfinite(value):
        raise error(f"{path}, line {line}: {column} = {text!r} is not a finite number")
    return value
