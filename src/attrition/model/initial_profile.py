"""Eq. 1 solved exactly from a measured initial size distribution (any feed, not only one size).

With the paper's boundary conditions ``W(0, t) = 0`` and ``W(1, t) = 1`` and an initial profile
``W0(x)``, Eq. 1 (``dW/dt = D d2W/dx2`` on ``x = d / d_o`` in [0, 1]) has the solution::

    W(x, t) = x + sum_{n>=1} b_n exp(-n^2 pi^2 D t) sin(n pi x),
    b_n     = 2 * integral_0^1 (W0(x) - x) sin(n pi x) dx.

``W0`` is given at measured sizes and is piecewise linear between them, through ``W0(0) = 0``
and, where the largest size is below ``x = 1``, up to ``W0(1) = 1``. A measured point at
``x = 1`` itself is read as the left limit ``W0(1-)``, the mass fraction strictly below
``d_o``; the rest sits at ``d_o`` (so the paper's single-size feed, ``W0 = 0`` for ``x < 1``, is
the one point ``x = 1, W0 = 0`` and gives Eq. 2 exactly).

The coefficients are exact: on a segment ``[a, b]`` where ``f = W0 - x`` is linear with slope
``s`` (``k = n pi``)::

    integral_a^b f sin(k x) dx = (f(a) cos(k a) - f(b) cos(k b)) / k
                                 + s (sin(k b) - sin(k a)) / k^2,

with ``sin(k b) - sin(k a) = 2 cos(k (a + b) / 2) sin(k (b - a) / 2)`` (no cancellation on narrow
segments). The series is truncated where its tail is below :data:`TOLERANCE`: since
``|b_n| <= 2 max|f| <= 2``, the tail after ``N`` terms is at most
``2 sum_{n>N} exp(-n^2 pi^2 tau) <= erfc(N pi sqrt(tau)) / sqrt(pi tau)`` (``tau = D t``), which
:func:`terms_needed` solves for ``N``: a few terms at ``tau ~ 0.1``, about 6 / (pi sqrt(tau)) at
small ``tau``. At ``tau = 0`` the profile is ``W0`` itself; a ``tau`` so small that
:data:`MAX_TERMS` terms do not converge (below about 4e-12) is refused.

Sizes ``x`` and ``W`` are dimensionless; ``t`` is in any unit and ``D`` in its inverse. Every
function is pure and works on arrays.
"""

from __future__ import annotations

import math
from typing import Final

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.special import erfcinv

__all__ = [
    "MAX_TERMS",
    "TOLERANCE",
    "initial_weight_fraction",
    "profile_nodes",
    "series_weight_fraction",
    "sine_coefficients",
    "terms_needed",
    "weight_fraction",
]

TOLERANCE: Final = 1e-13
"""Bound on the truncation error of the series (absolute, in W) at every t > 0."""

MAX_TERMS: Final = 1_000_000
"""Most terms summed; a D t that needs more (below about 4e-12) is refused."""

_CHUNK: Final = 1 << 14  # terms evaluated at once (bounds the memory of the size x term matrix)


def profile_nodes(
    sizes: ArrayLike, values: ArrayLike
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The nodes of the piecewise-linear initial profile ``W0``: (x, W0) from 0 to 1.

    Parameters
    ----------
    sizes : measured dimensionless sizes d / d_o, strictly increasing, in (0, 1].
    values : W0 at those sizes (cumulative mass fraction of size <= x), in [0, 1].

    Returns
    -------
    x, w : the nodes, starting at (0, 0) and ending at x = 1, where ``w`` is the left limit
    ``W0(1-)`` (1 when the largest measured size is below 1; the measured value when it is 1).
    """
    x = np.asarray(sizes, dtype=float)
    w = np.asarray(values, dtype=float)
    if x.ndim != 1 or x.shape != w.shape or x.size == 0:
        raise ValueError(
            f"sizes and values must be 1-D of one length >= 1, got {x.shape}, {w.shape}"
        )
    if not (np.isfinite(x).all() and np.isfinite(w).all()):
        raise ValueError("sizes and values must be finite")
    if x[0] <= 0 or x[-1] > 1 or (np.diff(x) <= 0).any():
        raise ValueError(f"sizes must increase strictly within (0, 1], got {x.tolist()}")
    if (w < 0).any() or (w > 1).any():
        raise ValueError(f"values must lie in [0, 1], got {w.tolist()}")
    x_nodes = np.concatenate(([0.0], x))
    w_nodes = np.concatenate(([0.0], w))
    if x[-1] < 1:
        x_nodes = np.append(x_nodes, 1.0)
        w_nodes = np.append(w_nodes, 1.0)
    return x_nodes, w_nodes


def initial_weight_fraction(
    x: ArrayLike, sizes: ArrayLike, values: ArrayLike
) -> NDArray[np.float64]:
    """``W0(x)``: the piecewise-linear initial profile at ``x`` in [0, 1] (1 at x = 1, the
    boundary value, whatever the left limit)."""
    where = np.asarray(x, dtype=float)
    if (where < 0).any() or (where > 1).any():
        raise ValueError("x must lie in [0, 1]")
    x_nodes, w_nodes = profile_nodes(sizes, values)
    return np.where(where >= 1.0, 1.0, np.interp(where, x_nodes, w_nodes))


def sine_coefficients(sizes: ArrayLike, values: ArrayLike, n_terms: int) -> NDArray[np.float64]:
    """``b_1 ... b_{n_terms}`` of the profile: ``2 integral_0^1 (W0 - x) sin(n pi x) dx``,
    exact (closed form per linear segment), dimensionless."""
    if int(n_terms) != n_terms or n_terms < 1:
        raise ValueError(f"n_terms must be a positive integer, got {n_terms!r}")
    x_nodes, w_nodes = profile_nodes(sizes, values)
    a, b = x_nodes[:-1], x_nodes[1:]
    f_a, f_b = w_nodes[:-1] - a, w_nodes[1:] - b
    slope = (f_b - f_a) / (b - a)
    total = np.empty(int(n_terms))
    for start in range(0, int(n_terms), _CHUNK):
        k = math.pi * np.arange(start + 1, min(start + _CHUNK, int(n_terms)) + 1)[:, None]
        ends = (f_a * np.cos(k * a) - f_b * np.cos(k * b)) / k
        sines = 2.0 * np.cos(k * (a + b) / 2) * np.sin(k * (b - a) / 2)
        total[start : start + k.shape[0]] = 2.0 * np.sum(ends + slope * sines / k**2, axis=1)
    return total


def terms_needed(tau: float, tolerance: float = TOLERANCE) -> int:
    """The number of terms after which the series' tail is below ``tolerance`` at ``tau = D t``
    (> 0): the smallest N with ``erfc(N pi sqrt(tau)) / sqrt(pi tau) <= tolerance``."""
    if not (math.isfinite(tau) and tau > 0):
        raise ValueError(f"tau must be finite and > 0, got {tau!r}")
    if not 0 < tolerance < 1:
        raise ValueError(f"tolerance must lie in (0, 1), got {tolerance!r}")
    target = tolerance * math.sqrt(math.pi * tau)
    if target >= 1.0:
        return 1
    n = max(1, math.ceil(float(erfcinv(target)) / (math.pi * math.sqrt(tau))))
    if n > MAX_TERMS:
        raise ValueError(
            f"D t = {tau:.3g} is too small for the series: it needs {n} terms (at most "
            f"{MAX_TERMS}); the profile there is the initial one to within about sqrt(D t)"
        )
    return n


def series_weight_fraction(
    x: ArrayLike, tau: float, coefficients: ArrayLike
) -> NDArray[np.float64]:
    """``x + sum_n b_n exp(-n^2 pi^2 tau) sin(n pi x)`` with the given ``b_n`` (n = 1, 2, ...),
    at sizes ``x`` in [0, 1] and one dimensionless time ``tau = D t >= 0``."""
    where = np.asarray(x, dtype=float)
    b = np.asarray(coefficients, dtype=float)
    total = where.astype(float, copy=True)
    for start in range(0, b.size, _CHUNK):
        n = np.arange(start + 1, min(start + _CHUNK, b.size) + 1)
        decay = b[start : start + n.size] * np.exp(-((n * math.pi) ** 2) * tau)
        if not decay.any():
            break
        total += np.sin(math.pi * np.multiply.outer(where, n)) @ decay
    return total


def weight_fraction(
    x: ArrayLike, t: ArrayLike, D: float, sizes: ArrayLike, values: ArrayLike
) -> NDArray[np.float64]:
    """W(x, t) of Eq. 1 from the initial profile (``sizes``, ``values``), exact to
    :data:`TOLERANCE`.

    Parameters
    ----------
    x : dimensionless sizes d / d_o in [0, 1], shape (m,) (or any shape).
    t : times (any unit), >= 0, shape (k,) (or any shape).
    D : attrition diffusivity (1 / unit of t), finite and >= 0.
    sizes, values : the initial profile (:func:`profile_nodes`).

    Returns
    -------
    W, dimensionless, of shape ``t.shape + x.shape``: ``W0`` where ``D t = 0``, 0 at x = 0 and
    1 at x = 1 for every t.
    """
    where = np.asarray(x, dtype=float)
    times = np.asarray(t, dtype=float)
    if (where < 0).any() or (where > 1).any():
        raise ValueError("x must lie in [0, 1]")
    if not (np.isfinite(times).all() and (times >= 0).all()):
        raise ValueError("t must be finite and >= 0")
    if not (math.isfinite(D) and D >= 0):
        raise ValueError(f"D must be finite and >= 0, got {D!r}")
    initial = initial_weight_fraction(where, sizes, values)
    taus = D * times.ravel()
    positive = taus[taus > 0]
    n_terms = terms_needed(float(positive.min())) if positive.size else 1
    b = sine_coefficients(sizes, values, n_terms)
    out = np.empty((taus.size, *where.shape))
    for i, tau in enumerate(taus):
        if tau == 0:
            out[i] = initial
            continue
        # the tail beyond terms_needed(tau) is below TOLERANCE: fewer terms at later times
        out[i] = series_weight_fraction(where, tau, b[: terms_needed(float(tau))])
        out[i][where >= 1.0] = 1.0
        out[i][where <= 0.0] = 0.0
    return out.reshape(times.shape + where.shape)
