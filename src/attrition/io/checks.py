"""Checks at the door: one validator for every "must be positive" argument of the package.

Each raises :class:`ValueError` naming the argument and the offending value, so that a bad input
stops a run with a message that says what to fix.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from attrition.io.errors import shown

__all__ = ["positive", "positive_array"]


def positive(name: str, value: float, *, allow_zero: bool = False, units: str = "") -> float:
    """``value`` as a float, if finite and > 0 (>= 0 with ``allow_zero``); else ValueError
    (naming ``units`` after the value, where given)."""
    number = float(value)
    ok = math.isfinite(number) and (number >= 0.0 if allow_zero else number > 0.0)
    if not ok:
        bound = "finite and >= 0" if allow_zero else "finite and > 0"
        raise ValueError(
            f"{name} must be {bound}, got {shown(value)}" + (f" {units}" if units else "")
        )
    return number


def positive_array(name: str, value: ArrayLike, *, allow_zero: bool = False) -> NDArray[np.float64]:
    """``value`` as a float array, if every element is finite and > 0 (>= 0 with
    ``allow_zero``); else ValueError naming the first offending element."""
    array = np.asarray(value, dtype=float)
    ok = np.isfinite(array) & (array >= 0.0 if allow_zero else array > 0.0)
    if not np.all(ok):
        bad = array[~ok].flat[0]
        bound = "finite and >= 0" if allow_zero else "finite and > 0"
        raise ValueError(f"{name} must be {bound}, got {shown(bad)}")
    return array
