"""Confidence intervals and residual diagnostics of one-parameter least-squares fits, shared by
the fits of W'(t) (:mod:`attrition.fitting.fit`) and of size distributions
(:mod:`attrition.fitting.psd`).

:func:`profile_interval`
    the profile-likelihood interval of a one-parameter fit (lmfit's ``conf_interval`` needs two
    parameters): the parameter values each side of the best one where the F test of chi-square
    against its minimum (1 and n - 1 degrees of freedom, as lmfit's ``f_compare``) reaches the
    confidence level. With ``inflation`` > 1 the chi-square rise the F test allows is multiplied
    by it: the profile widened by the ratio of a robust variance to the model-based one (the
    adjustment of a profile for a misspecified error model, Chandler & Bate 2007).
:func:`sandwich_stderr`
    the heteroscedasticity-consistent (HC3, MacKinnon & White 1985) standard errors of the
    parameters: correct whatever the error of each point, where the model-based covariance
    assumes one error size for every point. Unweighted fits of data with errors proportional to
    W' (a multiplicative error) need it: their model-based interval covers the true D in only
    76-84 % of series (the fits atlas, :mod:`attrition.stability.fits`).
:func:`leverages`, :func:`studentized_residuals`, :func:`outlier`
    the externally studentized residuals of a fit and the Bonferroni outlier test on them.

Every function is pure: residuals ``r`` (n,) and the Jacobian ``J`` (n, p) of the model with
respect to the fitted parameters, both weighted as the fit weights them.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Final

import numpy as np
from numpy.typing import NDArray
from scipy import optimize, stats

__all__ = [
    "OUTLIER_LEVEL",
    "leverages",
    "outlier",
    "profile_interval",
    "sandwich_stderr",
    "studentized_residuals",
]

OUTLIER_LEVEL: Final = 0.01
"""Family-wise level of the Bonferroni outlier test: the chance that a series without an
outlier loses a point to it (when its errors are normal and of one size)."""


def profile_interval(
    chisqr_of: Callable[[float], float],
    best: float,
    best_chisqr: float,
    n_points: int,
    confidence: float,
    bounds: tuple[float, float],
    step: float,
    *,
    inflation: float = 1.0,
) -> tuple[float, float, str]:
    """The profile-likelihood interval (low, high, method) of the one parameter of a fit.

    ``chisqr_of(v)`` is the chi-square at parameter value ``v`` (for a one-parameter fit, the
    profile itself), ``best`` the fitted value and ``best_chisqr`` its chi-square. Each end is
    where ``chisqr_of`` reaches ``best_chisqr (1 + inflation F / (n - 1))``, F the
    ``confidence`` quantile of the F distribution with 1 and n - 1 degrees of freedom, found by
    brentq after bracketing by steps from ``step`` doubling outwards. A side that reaches its
    bound in ``bounds`` first ends there (method '..., reaches bound'); the interval is then a
    one-sided bound, and its other end is found at the F quantile 2 ``confidence`` - 1 (the
    one-sided bound at ``confidence``; method '..., reaches bound, one-sided'). With
    ``inflation`` > 1 the method says 'sandwich-scaled'.
    """
    dof = max(n_points - 1, 1)

    def level_of(probability: float) -> float:
        return best_chisqr * (1.0 + inflation * float(stats.f.ppf(probability, 1, dof)) / dof)

    def side(bound: float, level: float) -> tuple[float, bool]:
        width = step
        while True:
            edge = best + math.copysign(width, bound - best)
            if (edge - bound) * (bound - best) >= 0:  # at or past the bound
                edge = bound
            if chisqr_of(edge) >= level:
                end = optimize.brentq(lambda v: chisqr_of(v) - level, best, edge, xtol=1e-10)
                return end, False
            if edge == bound:
                return bound, True
            width *= 2.0

    level = level_of(confidence)
    (low, low_reached), (high, high_reached) = (side(bound, level) for bound in bounds)
    method = "profile" + (", sandwich-scaled" if inflation > 1.0 else "")
    if low_reached and high_reached:
        return min(low, high), max(low, high), method + ", reaches bound"
    if low_reached or high_reached:
        one_sided = level_of(2.0 * confidence - 1.0) if confidence > 0.5 else best_chisqr
        if low_reached:
            high = side(bounds[1], one_sided)[0] if one_sided > best_chisqr else best
        else:
            low = side(bounds[0], one_sided)[0] if one_sided > best_chisqr else best
        method += ", reaches bound, one-sided"
    return min(low, high), max(low, high), method


def leverages(jacobian: NDArray[np.float64]) -> NDArray[np.float64]:
    """The leverage h_i of each point: the diagonal of J (J^T J)^-1 J^T (NaN if singular)."""
    J = np.atleast_2d(np.asarray(jacobian, dtype=float).T).T
    gram = J.T @ J
    if not np.isfinite(gram).all() or np.linalg.matrix_rank(gram) < J.shape[1]:
        return np.full(J.shape[0], math.nan)
    return np.einsum("ij,ij->i", J, np.linalg.solve(gram, J.T).T)


def sandwich_stderr(
    residual: NDArray[np.float64], jacobian: NDArray[np.float64]
) -> NDArray[np.float64]:
    """HC3 standard errors (p,) of the parameters: the square roots of the diagonal of
    (J^T J)^-1 J^T diag(r_i^2 / (1 - h_i)^2) J (J^T J)^-1 (NaN where that cannot be formed:
    a singular J^T J or a point of leverage 1)."""
    J = np.atleast_2d(np.asarray(jacobian, dtype=float).T).T
    r = np.asarray(residual, dtype=float)
    h = leverages(J)
    if not np.isfinite(h).all() or (h >= 1.0 - 1e-12).any():
        return np.full(J.shape[1], math.nan)
    inverse = np.linalg.inv(J.T @ J)
    meat = (J * (r / (1.0 - h))[:, np.newaxis]).T @ (J * (r / (1.0 - h))[:, np.newaxis])
    return np.sqrt(np.diag(inverse @ meat @ inverse))


def studentized_residuals(
    residual: NDArray[np.float64], jacobian: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Externally studentized residuals r_i / (s_(i) sqrt(1 - h_i)), s_(i) the residual scale
    of the fit without point i: each follows Student's t with n - p - 1 degrees of freedom
    when the errors are normal and of one size (NaN where n - p - 1 < 1 or h_i = 1)."""
    J = np.atleast_2d(np.asarray(jacobian, dtype=float).T).T
    r = np.asarray(residual, dtype=float)
    n, p = J.shape
    dof = n - p - 1
    if dof < 1:
        return np.full(n, math.nan)
    h = leverages(J)
    with np.errstate(divide="ignore", invalid="ignore"):
        left_out = (np.sum(r * r) - r * r / (1.0 - h)) / dof
        t = r / np.sqrt(left_out * (1.0 - h))
    return np.where((h < 1.0 - 1e-12) & (left_out > 0), t, math.nan)


def outlier(
    residual: NDArray[np.float64], jacobian: NDArray[np.float64], level: float = OUTLIER_LEVEL
) -> tuple[int, float] | None:
    """The point the Bonferroni test names as an outlier, as (index, p value), or None.

    The point of the largest |studentized residual| is an outlier when n times its two-sided
    p value under Student's t (n - p - 1 degrees of freedom) is below ``level``; the p value
    returned is that Bonferroni product (at most 1).
    """
    t = studentized_residuals(residual, jacobian)
    if not np.isfinite(t).any():
        return None
    J = np.atleast_2d(np.asarray(jacobian, dtype=float).T).T
    n, p = J.shape
    worst = int(np.nanargmax(np.abs(t)))
    p_value = min(1.0, n * 2.0 * float(stats.t.sf(abs(t[worst]), n - p - 1)))
    return (worst, p_value) if p_value < level else None
