"""Numba kernels of the exact evaluation of Eqs. 2-3; the checked public API is attrition.model.

Each kernel is a ufunc of the dimensionless time ``tau = D t`` (and the size ``x``), compiled
once and cached. Inputs are assumed checked (tau >= 0, 0 <= x <= 1); ``tau = inf`` is allowed.
Each series stops at the first term below machine epsilon relative to the sum's leading part.

Forms (derivations in :mod:`attrition.model`):

* Eq. 3, Fourier (tau >= TAU_SWITCH): ``W' = 1/2 - (4/pi^2) sum_{n odd} exp(-(n pi)^2 tau)/n^2``
* Eq. 3, images (tau < TAU_SWITCH): ``W' = s [1/sqrt(pi) + 2 sum_{j>=1} (-1)^j ierfc(j/s)]``,
  ``s = 2 sqrt(tau)``
* rate, Fourier: ``dW'/dtau = 4 sum_{n odd} exp(-(n pi)^2 tau)``
* rate, images: ``sqrt(tau) dW'/dtau = [1 + 2 sum_{j>=1} (-1)^j exp(-j^2/(4 tau))] / sqrt(pi)``
* Eq. 2, Fourier: ``W = x + (2/pi) sum_{n>=1} (-1)^n/n exp(-(n pi)^2 tau) sin(n pi x)``
* Eq. 2, images: ``W = sum_{k>=0} erfc((2k+1-x)/s) - erfc((2k+1+x)/s)``
"""

from __future__ import annotations

import math

from numba import vectorize

TAU_SWITCH = 0.1
"""D t below which the image forms are used; near it both forms need about four terms."""

_EPS = 2.220446049250313e-16
_PI = math.pi
_SQRT_PI = math.sqrt(math.pi)
_MAX_TERMS = 10_000  # a guard only: no form needs more than about ten terms
_TAU_SHORT = 1.0e-3
"""Below this D t the image corrections are below exp(-1/(4 D t)) < 1e-108: W' equals its
short-time limit 2 sqrt(D t / pi) to the last bit (and (j / s)^2 would overflow for D t near
the smallest float)."""
_TAU_SATURATED = 40.0
"""Beyond this D t, exp(-pi^2 D t) < 1e-171: the transients are below machine epsilon (and
(n pi)^2 tau would overflow for tau near the largest float)."""


@vectorize(["float64(float64)"], cache=True)
def attrited_fraction_tau(tau):
    """W'(tau), Eq. 3, to a few ulp."""
    if tau == 0.0:
        return 0.0
    if tau < _TAU_SHORT:
        return 2.0 * math.sqrt(tau) / _SQRT_PI
    if tau < TAU_SWITCH:
        inverse_s = 1.0 / (2.0 * math.sqrt(tau))
        total = 1.0 / _SQRT_PI
        sign = -1.0
        for j in range(1, _MAX_TERMS):
            z = j * inverse_s
            ierfc = math.exp(-z * z) / _SQRT_PI - z * math.erfc(z)  # int_z^inf erfc
            total += sign * 2.0 * ierfc
            if abs(ierfc) < _EPS:
                break
            sign = -sign
        return 2.0 * math.sqrt(tau) * total
    if tau > _TAU_SATURATED:
        return 0.5
    tail = 0.0
    for k in range(_MAX_TERMS):
        n = 2 * k + 1
        term = math.exp(-((n * _PI) ** 2) * tau) / (n * n)
        tail += term
        if term < _EPS:
            break
    return 0.5 - 4.0 / _PI**2 * tail


@vectorize(["float64(float64)"], cache=True)
def scaled_rate_tau(tau):
    """sqrt(tau) dW'/dtau: finite for every tau >= 0 (1/sqrt(pi) at 0, 0 at inf)."""
    if tau < TAU_SWITCH:
        if tau < _TAU_SHORT:
            return 1.0 / _SQRT_PI
        inverse_4tau = 1.0 / (4.0 * tau)
        total = 1.0
        sign = -1.0
        for j in range(1, _MAX_TERMS):
            term = math.exp(-(j * j) * inverse_4tau)
            total += sign * 2.0 * term
            if term < _EPS:
                break
            sign = -sign
        return total / _SQRT_PI
    if tau > _TAU_SATURATED:
        return 0.0  # sqrt(tau) exp(-pi^2 tau) < 1e-160
    first = math.exp(-(_PI**2) * tau)
    total = first
    for k in range(1, _MAX_TERMS):
        n = 2 * k + 1
        term = math.exp(-((n * _PI) ** 2) * tau)
        total += term
        if term < _EPS * first:
            break
    return math.sqrt(tau) * 4.0 * total


@vectorize(["float64(float64, float64)"], cache=True)
def weight_fraction_tau(x, tau):
    """W(x, tau), Eq. 2 (0 <= x <= 1)."""
    if tau == 0.0:
        return 1.0 if x == 1.0 else 0.0
    if tau < TAU_SWITCH:
        inverse_s = 1.0 / (2.0 * math.sqrt(tau))
        total = 0.0
        for k in range(_MAX_TERMS):
            term = math.erfc((2 * k + 1 - x) * inverse_s) - math.erfc((2 * k + 1 + x) * inverse_s)
            total += term
            if abs(term) < _EPS:
                break
        return total
    if tau > _TAU_SATURATED:
        return x
    transient = 0.0
    sign = -1.0
    for n in range(1, _MAX_TERMS):
        decay = math.exp(-((n * _PI) ** 2) * tau)
        transient += sign / n * decay * math.sin(n * _PI * x)
        if decay < _EPS:
            break
        sign = -sign
    return x + 2.0 / _PI * transient
