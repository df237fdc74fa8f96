"""The diffusion model of granular attrition (Lim & Wang 2005, Eqs. 1-3) and its comparison models.

Bulk attrition is diffusion of the weight fraction ``W(x, t)`` in dimensionless particle size
``x = d / d_o`` (Eq. 1)::

    dW/dt = D d2W/dx2,    W(0, t) = 0,   W(1, t) = 1,   W(x, 0) = 0.

Every quantity depends on ``t`` and ``D`` only through the dimensionless time ``tau = D t``.
The attrited fraction ``W'(tau)`` (Eq. 3) is the integral of ``W`` over ``0 <= x <= 1``.

Two slips of the paper are corrected here, not copied:

* ``W'`` tends to **1/2**, not 1, as ``t`` grows: the steady profile is ``W = x`` and its integral
  is 1/2 (the paper's text says 1.0).
* At short times ``W' ~ 2 sqrt(D t / pi)``: a Gwyn law with ``m = 1/2`` and an infinite initial
  rate. The paper's Eq. 21 (a Taylor expansion of every exponential of Eq. 3) diverges term by
  term and proves nothing; the image form below gives the limit exactly.

Eq. 3 as printed (the Fourier form) converges slowly at small ``tau``: truncated after ``N`` odd
terms, its error is about ``2 sqrt(tau / pi)`` whenever ``N << 1 / (pi sqrt(tau))``. So ``W'`` is
evaluated exactly from two convergent forms, each summed until the next term is below machine
epsilon:

* Fourier form (large ``tau``)::

      W' = 1/2 - (8 / pi^2) sum_{n odd} exp(-n^2 pi^2 tau) / n^2 / 2

* method-of-images form (small ``tau``), with ``s = 2 sqrt(tau)`` and
  ``ierfc(z) = exp(-z^2)/sqrt(pi) - z erfc(z)``::

      W  = sum_{k>=0} erfc((2k+1-x)/s) - erfc((2k+1+x)/s)
      W' = s [1/sqrt(pi) + 2 sum_{j>=1} (-1)^j ierfc(j/s)]

All functions take scalars or arrays (broadcast together) and return ``float`` for scalar input.
Times are in any unit; ``D`` is in the inverse of that unit.
"""

from __future__ import annotations

import math
from typing import Final

import numpy as np
from numpy.typing import ArrayLike, NDArray

from attrition.io.errors import shown
from attrition.model import kernels

__all__ = [
    "PLATEAU",
    "TAU_SWITCH",
    "attrited_fraction",
    "attrited_fraction_of_tau",
    "attrition_rate",
    "d_attrited_fraction_d_D",
    "first_order",
    "gwyn",
    "naive_series",
    "short_time_limit",
    "weight_fraction",
]

PLATEAU: Final = 0.5
"""Limit of W' as D t -> infinity: the integral of the steady profile W = x (the paper says 1)."""

TAU_SWITCH: Final = kernels.TAU_SWITCH
"""Dimensionless time D t below which the image form is used, above which the Fourier form."""


# --------------------------------------------------------------------------------------------
# input checks


def _as_array(value: ArrayLike, name: str) -> NDArray[np.float64]:
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be numeric, got {shown(value)}") from exc
    if np.isnan(array).any():
        raise ValueError(f"{name} must not be NaN, got {shown(value)}")
    if (array < 0).any():
        raise ValueError(f"{name} must be >= 0, got minimum {shown(array.min())}")
    return array


def _broadcast(**arrays: NDArray[np.float64]) -> list[NDArray[np.float64]]:
    try:
        return list(np.broadcast_arrays(*arrays.values()))
    except ValueError as exc:
        shapes = ", ".join(f"{name} {a.shape}" for name, a in arrays.items())
        raise ValueError(f"arguments have shapes that do not broadcast: {shapes}") from exc


def _finite_diffusivity(D: ArrayLike) -> NDArray[np.float64]:
    diffusivity = _as_array(D, "D")
    if np.isinf(diffusivity).any():
        raise ValueError("D must be finite, got inf")
    return diffusivity


def _dimensionless_time(t: ArrayLike, D: ArrayLike) -> NDArray[np.float64]:
    """tau = D t, with tau = 0 wherever D = 0 or t = 0 (so D = 0, t = inf gives 0)."""
    time = _as_array(t, "t")
    diffusivity = _finite_diffusivity(D)
    time, diffusivity = _broadcast(t=time, D=diffusivity)
    with np.errstate(over="ignore", invalid="ignore"):
        tau = time * diffusivity
    return np.where((time == 0) | (diffusivity == 0), 0.0, tau)


def _result(values: NDArray[np.float64], *inputs: ArrayLike) -> float | NDArray[np.float64]:
    if all(np.ndim(v) == 0 for v in inputs):
        return float(values)
    return values


# --------------------------------------------------------------------------------------------
# exact W'(tau) and dW'/dtau: the series are summed in attrition.model_kernels


def attrited_fraction_of_tau(tau: ArrayLike) -> float | NDArray[np.float64]:
    """W'(tau) of Eq. 3 as a function of the dimensionless time tau = D t alone (the master curve).

    Exact to a few ulp for every tau >= 0; W'(0) = 0 and W'(inf) = 1/2.
    """
    tau_array = _as_array(tau, "tau")
    return _result(kernels.attrited_fraction_tau(tau_array), tau)


def attrited_fraction(t: ArrayLike, D: ArrayLike) -> float | NDArray[np.float64]:
    """Attrited weight fraction W'(t) of Eq. 3, exact to a few ulp for every D t >= 0.

    Parameters
    ----------
    t : attrition time (any unit), >= 0, may be inf.
    D : attrition diffusivity (1 / unit of t), finite and >= 0.

    Returns
    -------
    W' in [0, 1/2], dimensionless; 0 at t = 0 and 1/2 as t -> inf.
    """
    return _result(kernels.attrited_fraction_tau(_dimensionless_time(t, D)), t, D)


def attrition_rate(t: ArrayLike, D: ArrayLike) -> float | NDArray[np.float64]:
    """dW'/dt (1 / unit of t), the attrition rate; infinite at t = 0 for D > 0 (Gwyn's m = 1/2)."""
    tau = _dimensionless_time(t, D)
    diffusivity = np.broadcast_to(_finite_diffusivity(D), tau.shape)
    scaled = kernels.scaled_rate_tau(tau)
    with np.errstate(divide="ignore", invalid="ignore"):
        rate = diffusivity * scaled / np.sqrt(tau)
    rate = np.where(tau == 0, np.where(diffusivity > 0, np.inf, 0.0), rate)
    rate = np.where(np.isinf(tau), 0.0, rate)
    return _result(rate, t, D)


def d_attrited_fraction_d_D(t: ArrayLike, D: ArrayLike) -> float | NDArray[np.float64]:
    """dW'/dD (unit of t), the sensitivity used as the fit Jacobian.

    dW'/dD = t dW'/dtau = sqrt(t / D) * [sqrt(tau) dW'/dtau], finite for t >= 0, D > 0;
    0 at t = 0 and at t = inf; inf at D = 0 for t > 0.
    """
    time = _as_array(t, "t")
    diffusivity = _finite_diffusivity(D)
    time, diffusivity = _broadcast(t=time, D=diffusivity)
    tau = _dimensionless_time(time, diffusivity)
    scaled = kernels.scaled_rate_tau(tau)
    with np.errstate(divide="ignore", invalid="ignore"):
        sensitivity = np.sqrt(time / diffusivity) * scaled
    sensitivity = np.where(time == 0, 0.0, sensitivity)
    sensitivity = np.where((diffusivity == 0) & (time > 0), np.inf, sensitivity)
    sensitivity = np.where(np.isinf(tau), 0.0, sensitivity)
    return _result(sensitivity, t, D)


# --------------------------------------------------------------------------------------------
# W(x, t): Eq. 2


def weight_fraction(x: ArrayLike, t: ArrayLike, D: ArrayLike) -> float | NDArray[np.float64]:
    """Weight fraction W(x, t) of Eq. 2, exact at every D t >= 0 (image form at small D t).

    Parameters
    ----------
    x : dimensionless particle size d / d_o in [0, 1].
    t : time (any unit), >= 0.   D : attrition diffusivity (1 / unit of t).
    """
    size = _as_array(x, "x")
    if (size > 1).any():
        raise ValueError(f"x must lie in [0, 1], got maximum {size.max()!r}")
    tau = _dimensionless_time(t, D)
    size, tau = _broadcast(x=size, tau=tau)
    return _result(kernels.weight_fraction_tau(size, tau), x, t, D)


# --------------------------------------------------------------------------------------------
# baselines and limits


def naive_series(t: ArrayLike, D: ArrayLike, n_terms: int) -> float | NDArray[np.float64]:
    """Eq. 3 exactly as printed, truncated after ``n_terms`` terms: n = 1, 2, ..., n_terms.

    Only odd n contribute (so 100 terms hold 50 non-zero ones). Kept only as the benchmark
    baseline: at small D t it is badly wrong for any practical ``n_terms`` (about 18 % low at
    D t = 1e-4 with 100 terms). ``1 - exp(-a)`` is evaluated as ``-expm1(-a)`` so that the error
    shown is truncation alone.
    """
    if int(n_terms) != n_terms or n_terms < 1:
        raise ValueError(f"n_terms must be a positive integer, got {n_terms!r}")
    tau = _dimensionless_time(t, D)
    total = np.zeros_like(tau)
    for n in range(1, int(n_terms) + 1, 2):
        total += -np.expm1(-((n * math.pi) ** 2) * tau) / n**2
    return _result(4.0 / math.pi**2 * total, t, D)


def short_time_limit(t: ArrayLike, D: ArrayLike) -> float | NDArray[np.float64]:
    """Short-time limit of Eq. 3, W' ~ 2 sqrt(D t / pi): Gwyn's law with K = 2 sqrt(D/pi), m = 1/2.

    Exact to within exp(-1/(4 D t)) relative, i.e. to machine precision for D t < 0.02.
    """
    tau = _dimensionless_time(t, D)
    return _result(2.0 * np.sqrt(tau / math.pi), t, D)


def gwyn(t: ArrayLike, K: ArrayLike, m: ArrayLike) -> float | NDArray[np.float64]:
    """Gwyn's (1969) power law W' = K t^m; K in (unit of t)^-m, m dimensionless and > 0."""
    time = _as_array(t, "t")
    coefficient = _as_array(K, "K")
    exponent = _as_array(m, "m")
    if (exponent == 0).any():
        raise ValueError("m must be > 0, got 0")
    time, coefficient, exponent = _broadcast(t=time, K=coefficient, m=exponent)
    return _result(coefficient * time**exponent, t, K, m)


def first_order(t: ArrayLike, k: ArrayLike, w_inf: ArrayLike = 1.0) -> float | NDArray[np.float64]:
    """First-order kinetics (Paramanathan & Bridgwater 1983): W' = w_inf (1 - exp(-k t)).

    ``k`` is the rate constant (1 / unit of t); ``w_inf`` the attrited fraction at infinite time
    (1 when all the intact material can attrit). Its initial rate k w_inf is finite.
    """
    time = _as_array(t, "t")
    rate = _as_array(k, "k")
    plateau = _as_array(w_inf, "w_inf")
    time, rate, plateau = _broadcast(t=time, k=rate, w_inf=plateau)
    with np.errstate(invalid="ignore", over="ignore"):
        product = rate * time
    product = np.where((rate == 0) | (time == 0), 0.0, product)
    return _result(-plateau * np.expm1(-product), t, k, w_inf)
