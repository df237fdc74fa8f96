"""Arbitrary-precision reference values of Eq. 3 (mpmath), for tests and the benchmark.

Both convergent forms of W'(tau) (see :mod:`attrition.model`) are summed in mpmath until the next
term is below ``10**-(digits + 5)``; the image form is used below ``tau = 1/2`` and the Fourier
form above. Where both are cheap (``1e-3 <= tau <= 3``) :func:`forms_disagreement` compares them,
which checks the image form's derivation against the paper's own series.
"""

from __future__ import annotations

import mpmath
import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["attrited_fraction_mp", "forms_disagreement", "reference_attrited_fraction"]


def _fourier_mp(tau: mpmath.mpf, tolerance: mpmath.mpf) -> mpmath.mpf:
    tail, n = mpmath.mpf(0), 1
    while True:
        term = mpmath.exp(-((n * mpmath.pi) ** 2) * tau) / n**2
        tail += term
        if term < tolerance:
            return mpmath.mpf(1) / 2 - 4 / mpmath.pi**2 * tail
        n += 2


def _image_mp(tau: mpmath.mpf, tolerance: mpmath.mpf) -> mpmath.mpf:
    s = 2 * mpmath.sqrt(tau)
    total, j = 1 / mpmath.sqrt(mpmath.pi), 1
    while True:
        z = j / s
        ierfc = mpmath.exp(-z * z) / mpmath.sqrt(mpmath.pi) - z * mpmath.erfc(z)
        total += 2 * (-1) ** j * ierfc
        if abs(ierfc) < tolerance:
            return s * total
        j += 1


def attrited_fraction_mp(tau: float | str, digits: int = 40) -> mpmath.mpf:
    """W'(tau) to ``digits`` significant digits (tau = D t, dimensionless)."""
    with mpmath.workdps(digits + 10):
        value = mpmath.mpf(tau)
        if value < 0:
            raise ValueError(f"tau must be >= 0, got {tau!r}")
        if value == 0:
            return mpmath.mpf(0)
        tolerance = mpmath.mpf(10) ** -(digits + 5)
        if value < mpmath.mpf(1) / 2:
            return +_image_mp(value, tolerance)
        return +_fourier_mp(value, tolerance)


def forms_disagreement(tau: float, digits: int = 40) -> float:
    """|image form - Fourier form| / W' at tau, both evaluated at ``digits`` digits."""
    with mpmath.workdps(digits + 10):
        tolerance = mpmath.mpf(10) ** -(digits + 5)
        value = mpmath.mpf(tau)
        image, fourier = _image_mp(value, tolerance), _fourier_mp(value, tolerance)
        return float(abs(image - fourier) / fourier)


def reference_attrited_fraction(tau: ArrayLike, digits: int = 40) -> NDArray[np.float64]:
    """:func:`attrited_fraction_mp` over an array, rounded to float64."""
    values = np.asarray(tau, dtype=float)
    flat = [float(attrited_fraction_mp(repr(float(v)), digits)) for v in values.ravel()]
    return np.array(flat).reshape(values.shape)
