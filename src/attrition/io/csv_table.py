"""The one reader of the small CSV inputs (digitised points, size distributions): numbered rows,
blank lines and ``#`` comments dropped, numbers checked with the file and line in the message.

Encodings: a file is read as UTF-8, with or without a byte-order mark (Excel's "CSV UTF-8").
Any other encoding is refused, not guessed (Latin-1 and cp1252 cannot be told apart reliably,
and both decode any bytes at all): the message names the file, the line of the first byte that is
not UTF-8 and that byte, as does a NUL byte (UTF-16, or not a text file).
"""

from __future__ import annotations

import codecs
import csv
import io
import math
from pathlib import Path

__all__ = ["csv_number", "csv_rows", "csv_text"]


def csv_text(path: Path, *, what: str, error: type[ValueError]) -> str:
    """The text of the CSV ``path`` (a ``what``, for the messages): UTF-8 with or without a BOM,
    else ``error`` naming the file, the line and the first byte that is not UTF-8 text."""
    try:
        data = Path(path).read_bytes()
    except FileNotFoundError:
        raise FileNotFoundError(f"{path}: no such {what}") from None
    except (IsADirectoryError, PermissionError) as exc:
        raise error(f"{path}: cannot read this {what} ({exc.strerror})") from None
    body = data[len(codecs.BOM_UTF8) :] if data.startswith(codecs.BOM_UTF8) else data
    bad = body.find(b"\x00")
    try:
        text = body.decode("utf-8")
    except UnicodeDecodeError as exc:
        bad = exc.start if bad < 0 else min(bad, exc.start)
    else:
        if bad < 0:
            return text
    line = body[:bad].count(b"\n") + 1
    raise error(
        f"{path}, line {line}: byte 0x{body[bad]:02x} is not UTF-8 text; save the {what} as "
        "UTF-8 (with or without a byte-order mark)"
    )


def csv_rows(
    path: Path, *, what: str, error: type[ValueError], rows: str = "rows"
) -> tuple[int, list[str], list[tuple[int, list[str]]]]:
    """(line number of the first row, the first row with its cells stripped, [(line number,
    cells)] of the rest) of the CSV ``path`` (a ``what`` of ``rows``, for the messages), blank
    lines and lines starting with ``#`` dropped; ``error`` if nothing is left, or if the file is
    not UTF-8 text (:func:`csv_text`)."""
    text = csv_text(path, what=what, error=error)
    reader = csv.reader(io.StringIO(text, newline=""))
    try:
        numbered = [
            (number, row)
            for number, row in enumerate(reader, start=1)
            if row and any(c.strip() for c in row) and not row[0].lstrip().startswith("#")
        ]
    except csv.Error as exc:
        raise error(f"{path}, line {reader.line_num}: not a CSV row ({exc})") from None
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
