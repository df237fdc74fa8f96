"""The linear population balance of breakage (Austin; Reid 1965) on a set of size classes: the
model users fit to breakage data instead of Eq. 1, and the one Eq. 1 is judged against.

Not the paper's model. The mass fraction ``m_i`` in size class ``i`` (classes numbered from the
largest, ``i = 1 .. n``) obeys the discretised linear breakage equation::

    dm_i/dt = -S_i m_i + sum_{j < i} b_ij S_j m_j,       i.e.  dm/dt = A m,

with

* the selection function (specific breakage rate, 1/s) ``S_i = S_1 (x_i / x_1)^alpha``;
* Austin's cumulative breakage function, the mass fraction of what breaks out of class ``j``
  that lands below the upper edge of class ``i`` (``i > j``)::

      B_ij = phi (x_{i-1} / x_j)^gamma + (1 - phi) (x_{i-1} / x_j)^beta,

  and ``b_ij = B_ij - B_{i+1,j}`` the fraction landing in class ``i``;

where ``x_i`` is the **lower edge** of class ``i`` (so ``x_{i-1}`` is its upper edge and
``B_{j+1,j} = 1``: whatever breaks leaves its class). The finest class reaches down to size 0
(``x_n = 0``): it is the sink, ``S_n = 0`` and ``B_{n+1,j} = 0``, so every column of ``A`` sums
to 0 and the total mass is conserved exactly (to round-off in the solution: the tests measure
below 1e-14).

``A`` is lower triangular and constant, so the solution is exact: ``m(t) = expm(A t) m(0)``,
by the eigen-decomposition of ``A`` (its eigenvalues are ``-S_i``) where its eigenvectors are
well conditioned, else by :func:`scipy.linalg.expm` (Padé approximation with scaling and
squaring, Al-Mohy & Higham 2009), which holds also when two classes have the same ``S`` (where
the eigen-decomposition is defective). On the data's classes (:func:`classes_of_sizes`): the
measured sizes ``s_1 < ... < s_m`` of a cumulative undersize ``W`` bound the classes, and the top
class holds what lies above ``s_m`` (the mass at ``d_o`` when ``s_m = d_o``); ``W(s_k, t)`` is the
sum of the classes below ``s_k``.

Sizes are dimensionless (any common scale: the ratios are what count); times in s and ``S_1``
in 1/s. Every function is pure.
"""

from __future__ import annotations

from typing import Final

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.linalg import expm

__all__ = [
    "PARAMETERS",
    "breakage_matrix",
    "classes_of_sizes",
    "cumulative_breakage",
    "cumulative_undersize",
    "masses_of_cumulative",
    "rate_matrix",
    "selection",
    "solve",
]

PARAMETERS: Final = ("S1", "alpha", "phi", "gamma", "beta")
"""The parameters: S_1 (1/s), alpha, phi, gamma, beta (dimensionless)."""

EIGEN_CONDITION: Final = 1e4
"""Largest condition number of the eigenvectors for which :func:`solve` uses them: the
error of that path is about the condition number times the machine epsilon (measured: 2.7e-14
in mass at 3.9e3), expm's about 2e-16."""


def classes_of_sizes(sizes: ArrayLike) -> NDArray[np.float64]:
    """The lower edges ``x_1 > ... > x_n = 0`` of the classes bounded by measured sizes.

    ``sizes`` (m,) strictly increasing, > 0, below the top size ``d_o`` (a size at ``d_o``
    itself bounds nothing: everything lies at or below it): the sizes at which a cumulative
    undersize is known. Class 1 (the top) lies above the largest size, up to ``d_o``; class
    ``k`` between two neighbours; class ``n = m + 1`` below the smallest (down to 0).
    """
    s = np.asarray(sizes, dtype=float)
    if s.ndim != 1 or s.size == 0 or not (s > 0).all() or not (np.diff(s) > 0).all():
        raise ValueError("sizes must be a non-empty, strictly increasing array of sizes > 0")
    return np.append(s[::-1], 0.0)


def masses_of_cumulative(undersize: ArrayLike) -> NDArray[np.float64]:
    """(..., m + 1) class masses, class 1 (the top) first, from (..., m) cumulative undersizes
    W(s_1) <= ... <= W(s_m) at the class edges (the inverse of :func:`cumulative_undersize`)."""
    W = np.asarray(undersize, dtype=float)
    ones = np.ones((*W.shape[:-1], 1))
    zeros = np.zeros((*W.shape[:-1], 1))
    below = np.diff(np.concatenate([zeros, W, ones], axis=-1), axis=-1)  # sink first
    return below[..., ::-1]


def selection(lower: ArrayLike, S1: float, alpha: float) -> NDArray[np.float64]:
    """S_i = S_1 (x_i / x_1)^alpha (1/s) of the classes of lower edges ``lower`` (x_1 first);
    0 for the sink (lower edge 0)."""
    x = np.asarray(lower, dtype=float)
    with np.errstate(divide="ignore"):
        rate = S1 * np.power(np.where(x > 0, x, 1.0) / x[0], alpha)
    return np.where(x > 0, rate, 0.0)


def cumulative_breakage(
    lower: ArrayLike, phi: float, gamma: float, beta: float
) -> NDArray[np.float64]:
    """(n + 1, n) Austin's B_ij, rows i = 1 .. n + 1, columns j = 1 .. n (0-based here):
    B_ij for i > j, 1 for i <= j (everything of class j lies below the upper edge of a class at
    or above it), and 0 in the last row (nothing below size 0)."""
    x = np.asarray(lower, dtype=float)
    n = x.size
    upper = np.concatenate([[np.inf], x[:-1]])  # upper edge of class i = x_{i-1}
    B = np.ones((n + 1, n))
    for j in range(n - 1):  # the sink breaks into nothing
        ratio = upper[j + 1 :] / x[j]
        B[j + 1 : n, j] = phi * ratio**gamma + (1.0 - phi) * ratio**beta
    B[n] = 0.0
    return B


def breakage_matrix(lower: ArrayLike, phi: float, gamma: float, beta: float) -> NDArray[np.float64]:
    """(n, n) b_ij = B_ij - B_{i+1,j}: the mass fraction of class j's breakage that lands in
    class i; 0 for i <= j. Each column j < n sums to B_{j+1,j} - 0 = 1."""
    B = cumulative_breakage(lower, phi, gamma, beta)
    b = B[:-1] - B[1:]
    return np.tril(b, k=-1)


def rate_matrix(
    lower: ArrayLike, S1: float, alpha: float, phi: float, gamma: float, beta: float
) -> NDArray[np.float64]:
    """(n, n) A = -diag(S) + b diag(S), lower triangular; columns sum to 0."""
    S = selection(lower, S1, alpha)
    b = breakage_matrix(lower, phi, gamma, beta)
    return b * S[np.newaxis, :] - np.diag(S)


def solve(A: NDArray[np.float64], m0: ArrayLike, times: ArrayLike) -> NDArray[np.float64]:
    """(k, n) class masses m(t) = expm(A t) m0 at each of ``times`` (s, >= 0).

    Where the eigenvectors of ``A`` are well conditioned (condition number below
    :data:`EIGEN_CONDITION`: distinct selection rates) the eigen-decomposition
    ``A = V diag(lambda) V^-1`` gives every time at once, ``m(t) = V (exp(lambda t) * V^-1 m0)``;
    elsewhere (rates equal or nearly so, a defective matrix) ``scipy.linalg.expm`` at each time.
    """
    start = np.asarray(m0, dtype=float)
    when = np.asarray(times, dtype=float)
    eigenvalues, vectors = np.linalg.eig(A)
    if not np.iscomplex(eigenvalues).any():  # a triangular A: its eigenvalues are its diagonal
        eigenvalues, vectors = eigenvalues.real, vectors.real
        condition = np.linalg.cond(vectors)
        if np.isfinite(condition) and condition < EIGEN_CONDITION:
            c = np.linalg.solve(vectors, start)
            return (vectors @ (c[:, np.newaxis] * np.exp(np.outer(eigenvalues, when)))).T
    return np.array([expm(A * float(t)) @ start for t in when])


def cumulative_undersize(masses: NDArray[np.float64]) -> NDArray[np.float64]:
    """(k, n - 1) W at the measured sizes s_1 < ... < s_m from class masses (k, n), class 1 the
    top: W(s_k) is the sum of the classes below s_k."""
    below = np.cumsum(masses[:, ::-1], axis=1)  # sink first
    return below[:, :-1]
