"""Confidence intervals and residual diagnostics of one-parameter least-squares fits, shared by
the fits of W'(t) (:mod:`attrition.fitting.fit`) and of size distributions
(:mod:`attrition.fitting.psd`).

:func:`one_parameter_interval`
    the interval of every one-parameter fit: the HC2 sandwich standard error with Student's t
    at the Bell-McCaffrey degrees of freedom (Bell & McCaffrey 2002; the small-sample interval
    Imbens & Kolesar 2016 recommend), symmetric in log10 D, or, where that is wide or missing,
    the profile scaled by the HC2-to-model variance ratio. The robust variance alone, not the
    larger of it and the model-based one: where the errors are of one size HC2 is unbiased, so
    the larger of two unbiased estimates over-covers (the fits atlas,
    :mod:`attrition.stability.fits`: up to 99.5 % for a 95 % interval); where they are not
    (errors proportional to W'), the model-based interval covers the true D in only 76-84 %
    of series.
:func:`profile_interval`
    the profile-likelihood interval of a one-parameter fit (lmfit's ``conf_interval`` needs two
    parameters): the parameter values each side of the best one where the F test of chi-square
    against its minimum (1 and n - 1 degrees of freedom, as lmfit's ``f_compare``) reaches the
    confidence level. With ``inflation`` the chi-square rise the F test allows is multiplied
    by it: the profile scaled by the ratio of a robust variance to the model-based one (the
    adjustment of a profile for a misspecified error model, Chandler & Bate 2007), with the
    robust variance's degrees of freedom.
:func:`sandwich_stderr`, :func:`bell_mccaffrey_dof`
    the heteroscedasticity-consistent standard errors of the parameters (HC2, or HC3;
    MacKinnon & White 1985): correct whatever the error of each point, where the model-based
    covariance assumes one error size for every point; and the degrees of freedom of HC2.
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
    "SANDWICHES",
    "bell_mccaffrey_dof",
    "leverages",
    "one_parameter_interval",
    "outlier",
    "profile_interval",
    "sandwich_stderr",
    "studentized_residuals",
]

SANDWICHES: Final = {"HC2": 1, "HC3": 2}
"""The heteroscedasticity-consistent variances :func:`sandwich_stderr` forms: the power of
1 - h_i that divides each squared residual."""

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
    quantile_dof: float | None = None,
    sandwich: str = "",
) -> tuple[float, float, str]:
    """The profile-likelihood interval (low, high, method) of the one parameter of a fit.

    ``chisqr_of(v)`` is the chi-square at parameter value ``v`` (for a one-parameter fit, the
    profile itself), ``best`` the fitted value and ``best_chisqr`` its chi-square. Each end is
    where ``chisqr_of`` reaches ``best_chisqr (1 + inflation F / (n - 1))``, F the
    ``confidence`` quantile of the F distribution with 1 and ``quantile_dof`` (n - 1 unless
    given) degrees of freedom, found by brentq after bracketing by steps from ``step`` doubling
    outwards. A side that reaches its bound in ``bounds`` first ends there (method '...,
    reaches bound'); the interval is then a one-sided bound, and its other end is found at the
    F quantile 2 ``confidence`` - 1 (the one-sided bound at ``confidence``; method '...,
    reaches bound, one-sided'). ``inflation`` is the ratio of a robust variance to the
    model-based one (``sandwich`` names it; the method then says 'sandwich-scaled (...)'): for
    a model linear in its parameter the interval is then exactly the robust one with the
    Student t quantile of ``quantile_dof`` degrees of freedom.
    """
    dof = max(n_points - 1, 1)
    denominator = dof if quantile_dof is None else quantile_dof

    def level_of(probability: float) -> float:
        quantile = float(stats.f.ppf(probability, 1, denominator))
        return best_chisqr * (1.0 + inflation * quantile / dof)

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
    method = "profile" + (f", sandwich-scaled ({sandwich})" if sandwich else "")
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


def one_parameter_interval(
    chisqr_of: Callable[[float], float],
    best: float,
    residual: NDArray[np.float64],
    jacobian: NDArray[np.float64],
    *,
    n_points: int,
    model_se: float,
    confidence: float,
    profile_threshold: float,
    bounds: tuple[float, float],
    sandwich: bool = True,
    best_chisqr: float | None = None,
    variance_factor: float = 1.0,
) -> tuple[float, float, float, str]:
    """(standard error, low, high, method) of the one parameter, a log10 D, of a least-squares
    fit: the interval of every one-parameter fit (Eq. 3 and its short-time law in
    :mod:`attrition.fitting.fit`, size distributions in :mod:`attrition.fitting.psd`).

    ``residual`` (n,) and ``jacobian`` (n,) or (n, 1) at the fit, weighted as the fit weights
    them; ``n_points`` the points fitted (those of weight > 0: a point of weight 0 counts for
    nothing); ``model_se`` the model-based standard error (NaN where the covariance is
    missing); ``best_chisqr`` the fit's chi-square as its fitter reports it (the sum of the
    squared residuals unless given: lmfit floors it at 1e-250); ``variance_factor``
    multiplies the HC2 variance (an M-estimate's bread over that of its final weights,
    :mod:`attrition.fitting.fit`). With ``sandwich`` (errors scaled by the residuals, not
    given) the standard error is the HC2 one (:func:`sandwich_stderr`) and the quantile
    Student's t with the Bell-McCaffrey degrees of freedom (:func:`bell_mccaffrey_dof`): the
    interval is right whether the errors are of one size or not (method 'covariance, sandwich
    (HC2, Bell-McCaffrey dof)'); without, or where HC2 cannot be formed (every residual 0, a
    point of leverage 1), the model-based error with n - 1 degrees of freedom ('covariance').
    The interval is symmetric in log10 D; where it is wider than ``profile_threshold`` of D
    (D = 10^value), or missing, it is the profile (:func:`profile_interval` over ``bounds``,
    scaled by the HC2-to-model variance ratio and with the same degrees of freedom).
    """
    J = _columns(jacobian)[:, 0]
    r = np.asarray(residual, dtype=float)
    dof: float = max(n_points - 1, 1)
    se, robust_variance, method = model_se, math.nan, "covariance"
    if sandwich:
        robust = float(sandwich_stderr(r, J, "HC2")[0])
        robust_dof = float(bell_mccaffrey_dof(J)[0])
        if np.isfinite(robust) and robust > 0 and np.isfinite(robust_dof):
            dof = max(robust_dof, 1.0)
            robust *= math.sqrt(variance_factor)
            se, robust_variance = robust, robust * robust
            method = "covariance, sandwich (HC2, Bell-McCaffrey dof)"
    quantile = float(stats.t.ppf(0.5 + confidence / 2.0, dof))
    low, high = best - quantile * se, best + quantile * se
    with np.errstate(over="ignore", invalid="ignore"):
        half_width = (np.power(10.0, np.float64(high)) - np.power(10.0, np.float64(low))) / 2.0
        poor = not half_width <= profile_threshold * np.power(10.0, np.float64(best))
    if not poor:
        return se, low, high, method
    best_chisqr = float(r @ r) if best_chisqr is None else best_chisqr
    gram = float(J @ J)
    inflation, scaled = 1.0, ""
    if np.isfinite(robust_variance) and gram > 0 and best_chisqr > 0:
        # the robust variance over the model-based one, s^2 / J^T J, s^2 = chi-square / (n - 1)
        inflation = robust_variance * gram * max(n_points - 1, 1) / best_chisqr
        scaled = "HC2"
    step = quantile * se if np.isfinite(se) and se > 0 else 0.01
    low, high, method = profile_interval(
        chisqr_of, best, best_chisqr, n_points, confidence, bounds, step,
        inflation=inflation, quantile_dof=dof if scaled else None, sandwich=scaled,
    )  # fmt: skip
    return se, low, high, method


def leverages(jacobian: NDArray[np.float64]) -> NDArray[np.float64]:
    """The leverage h_i of each point: the diagonal of J (J^T J)^-1 J^T (NaN if singular)."""
    J = _columns(jacobian)
    gram = J.T @ J
    if not np.isfinite(gram).all() or np.linalg.matrix_rank(gram) < J.shape[1]:
        return np.full(J.shape[0], math.nan)
    return np.einsum("ij,ij->i", J, np.linalg.solve(gram, J.T).T)


def _columns(jacobian: NDArray[np.float64]) -> NDArray[np.float64]:
    """The Jacobian as (n, p): a vector is one column."""
    return np.atleast_2d(np.asarray(jacobian, dtype=float).T).T


def sandwich_stderr(
    residual: NDArray[np.float64], jacobian: NDArray[np.float64], kind: str = "HC2"
) -> NDArray[np.float64]:
    """Heteroscedasticity-consistent standard errors (p,) of the parameters: the square roots
    of the diagonal of (J^T J)^-1 J^T diag(r_i^2 / (1 - h_i)^k) J (J^T J)^-1, k = 1 for
    ``kind="HC2"`` (MacKinnon & White 1985: unbiased when the errors are of one size, as
    E[r_i^2] = sigma^2 (1 - h_i) for a linear model) and k = 2 for ``"HC3"`` (the jackknife:
    larger, conservative in small samples). NaN where it cannot be formed: a singular J^T J
    or a point of leverage 1."""
    if kind not in SANDWICHES:
        raise ValueError(f"kind must be one of {', '.join(SANDWICHES)}, got {kind!r}")
    J = _columns(jacobian)
    r = np.asarray(residual, dtype=float)
    h = leverages(J)
    if not np.isfinite(h).all() or (h >= 1.0 - 1e-12).any():
        return np.full(J.shape[1], math.nan)
    inverse = np.linalg.inv(J.T @ J)
    scaled = J * (r / (1.0 - h) ** (SANDWICHES[kind] / 2.0))[:, np.newaxis]
    return np.sqrt(np.diag(inverse @ (scaled.T @ scaled) @ inverse))


def bell_mccaffrey_dof(jacobian: NDArray[np.float64]) -> NDArray[np.float64]:
    """The Bell & McCaffrey (2002) degrees of freedom (p,) of the HC2 variance of each
    parameter: the Satterthwaite match (tr Omega)^2 / tr(Omega^2) of the HC2 variance, a
    quadratic form e^T Omega e in the errors, to a scaled chi-square when the errors are
    normal and of one size (Omega = M diag(a_i^2 / (1 - h_i)) M, M = I - H, a the parameter's
    row of (J^T J)^-1 J^T). The Student t quantile with these degrees of freedom is the small-
    sample interval Imbens & Kolesar (2016) recommend with HC2; they are n - p or fewer, the
    fewer the more a few points of high leverage carry the parameter. NaN where HC2 is."""
    J = _columns(jacobian)
    p = J.shape[1]
    h = leverages(J)
    if not np.isfinite(h).all() or (h >= 1.0 - 1e-12).any():
        return np.full(p, math.nan)
    rows = np.linalg.solve(J.T @ J, J.T)  # (p, n): a of every parameter
    residual_maker = np.eye(J.shape[0]) - J @ rows  # M = I - H
    dof = np.empty(p)
    for k in range(p):
        # Omega = G G^T with G = M diag(g), g = a / sqrt(1 - h); G^T G = diag(g) M diag(g)
        # (M^T M = M): tr Omega = sum g_i^2 M_ii, tr Omega^2 = sum of the squares of G^T G
        g = rows[k] / np.sqrt(1.0 - h)
        inner = g[:, np.newaxis] * residual_maker * g[np.newaxis, :]
        trace, trace_squared = float(np.trace(inner)), float(np.sum(inner * inner))
        dof[k] = trace * trace / trace_squared if trace_squared > 0 else math.nan
    return dof


def studentized_residuals(
    residual: NDArray[np.float64], jacobian: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Externally studentized residuals r_i / (s_(i) sqrt(1 - h_i)), s_(i) the residual scale
    of the fit without point i: each follows Student's t with n - p - 1 degrees of freedom
    when the errors are normal and of one size (NaN where n - p - 1 < 1 or h_i = 1)."""
    J = _columns(jacobian)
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
    n, p = _columns(jacobian).shape
    worst = int(np.nanargmax(np.abs(t)))
    p_value = min(1.0, n * 2.0 * float(stats.t.sf(abs(t[worst]), n - p - 1)))
    return (worst, p_value) if p_value < level else None
