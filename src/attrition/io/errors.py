"""The one error type of the readers at the door: a file, record or setting the package cannot use.

Every reader of an input (a netCDF result, :func:`attrition.io.netcdf.read_dataset`; a CSV table,
:func:`attrition.io.csv_table.csv_rows`; a YAML record or configuration,
:mod:`attrition.io.config`, :mod:`attrition.literature.records`) raises an :class:`InputError`
(or a subclass of it) whose message starts with the file and the key at fault, so that the
command line prints one line and no traceback. :func:`shown` is how a message shows a value:
numbers as numbers (never ``np.float64(...)``), long values cut.
"""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["InputError", "cut", "number_as_text_hint", "shown"]


class InputError(ValueError):
    """An input (file, record, setting or option) the package cannot use; the message names the
    file or option and the key, then the value and what was expected."""


def shown(value: Any, limit: int = 80) -> str:
    """``value`` as a message shows it: a numpy scalar as its Python number, the ``repr`` of
    anything else, cut to ``limit`` characters (with ``...``) where longer."""
    if isinstance(value, np.generic):
        value = value.item()
    return cut(repr(value), limit)


def cut(text: str, limit: int = 80) -> str:
    """``text``, cut to ``limit`` characters (ending ``...``) where longer."""
    return text if len(text) <= limit else text[: limit - 3] + "..."


def number_as_text_hint(value: Any) -> str:
    """Where ``value`` is text that reads as a number (``"1.0"`` in quotes, or ``1e-3``, which
    YAML 1.1 reads as text for want of a dot), the hint how to write it as a number; else ''."""
    if not isinstance(value, str):
        return ""
    try:
        float(value)
    except ValueError:
        return ""
    return (
        f"; {value!r} is text: write the number without quotes, with a dot before any "
        "exponent (1.0e-3, not 1e-3)"
    )
