"""lmfit models of attrition curves: Eq. 3 (one parameter, D), Gwyn (K, m), first order.

Thin :class:`lmfit.Model` wrappers around the pure functions of :mod:`attrition.model`:

``diffusion``
    W' = Eq. 3 at D, fitted as ``log10_D`` (so D > 0 without a bound) with the analytic
    Jacobian ``dW'/dlog10_D = ln(10) D dW'/dD`` (:func:`attrition.model.d_attrited_fraction_d_D`).
    Its plateau is 1/2: data above 1/2 cannot be reached.
``gwyn``
    W' = K t^m (Gwyn 1969), K >= 0, 0 < m <= 10.
``first-order``
    W' = w_inf (1 - exp(-k t)) (Paramanathan & Bridgwater 1983), k >= 0, 0 <= w_inf <= 1.
``short-time``
    W' = 2 sqrt(D t / pi): Eq. 3's exact limit while W' << 1/2 (a Gwyn law with m = 1/2 and
    K = 2 sqrt(D / pi), so D = pi K^2 / 4), fitted as ``log10_D``.
``free-plateau``
    W' = 2 plateau W'_Eq3(D_free t): the shape of Eq. 3 with its extent left free (it levels off
    at ``plateau``, 0 < plateau <= 1, as first order's ``w_inf``), fitted as ``log10_D_free``.

Times are in seconds, so D, D_free and k are in 1/s and K in s^-m. Each model has a ``guess()``
that starts the fit; :func:`make_model` makes one by name (:mod:`.names` lists them). A
parameter fitted as ``log10_X`` is reported as ``X`` (``names.LOG10_PARAMETERS``).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, Final

import lmfit
import numpy as np
from numpy.typing import ArrayLike, NDArray

from attrition.model import (
    attrited_fraction,
    d_attrited_fraction_d_D,
    first_order,
    gwyn,
    short_time_limit,
)

__all__ = [
    "LN10",
    "LOG10_D_LIMIT",
    "DiffusionModel",
    "FirstOrderModel",
    "FreePlateauModel",
    "GwynModel",
    "ShortTimeModel",
    "diffusion_of_log10_D",
    "diffusivity",
    "make_model",
]

LN10: Final = math.log(10.0)
LOG10_D_LIMIT: Final = 300.0  # keeps 10**log10_D finite while the optimiser explores


def diffusivity(log10_D: ArrayLike) -> float | NDArray[np.float64]:
    """D (1/s) of ``log10_D`` (a number, or an array of them), clipped to +-LOG10_D_LIMIT
    decades so that it stays finite."""
    clipped = np.clip(np.asarray(log10_D, dtype=float), -LOG10_D_LIMIT, LOG10_D_LIMIT)
    return float(10.0**clipped) if clipped.ndim == 0 else 10.0**clipped


def diffusion_of_log10_D(t: ArrayLike, log10_D: ArrayLike) -> NDArray[np.float64]:
    """Eq. 3 as a function of log10(D / (1/s)); t in s (both broadcast)."""
    return np.asarray(attrited_fraction(t, diffusivity(log10_D)), dtype=float)


def _diffusion_residual_jacobian(
    params: lmfit.Parameters, data: NDArray[np.float64], weights: Any, **kwargs: Any
) -> NDArray[np.float64]:
    """d[(data - model) weights]/d log10_D, shape (n, 1): minus the analytic model derivative."""
    D = diffusivity(params["log10_D"].value)
    derivative = LN10 * D * np.asarray(d_attrited_fraction_d_D(kwargs["t"], D), dtype=float)
    return _residual_column(derivative, weights)


def _residual_column(derivative: NDArray[np.float64], weights: Any) -> NDArray[np.float64]:
    """The Jacobian column of ``(data - model) weights`` from ``d model / d parameter``."""
    column = -derivative if weights is None else -derivative * weights
    return column[:, np.newaxis]


def _log10_D_grid(model: lmfit.Model, y, x, name: str, **fixed: float) -> float:
    """The best ``name`` (a log10 D) on a grid spanning every D t scale the times resolve."""
    positive_t = x[x > 0]
    if positive_t.size == 0:
        return 0.0
    low = math.log10(1e-6 / positive_t.max())
    high = math.log10(1e2 / positive_t.min())
    grid = np.linspace(low, high, 121)
    # every grid value at once: model.func broadcasts (grid, 1) against (n,)
    curves = model.func(x, **{name: grid[:, np.newaxis]}, **fixed)
    cost = np.sum((curves - y) ** 2, axis=1)
    return float(grid[int(np.argmin(cost))])


def _positive(t: NDArray[np.float64], y: NDArray[np.float64]) -> NDArray[np.bool_]:
    return (t > 0) & (y > 0)


class DiffusionModel(lmfit.Model):
    """Eq. 3 with one parameter, ``log10_D`` (D in 1/s); analytic Jacobian via :meth:`jacobian`."""

    jacobian: Callable[..., NDArray[np.float64]] = staticmethod(_diffusion_residual_jacobian)

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(diffusion_of_log10_D, independent_vars=["t"], **kwargs)

    def guess(self, data: ArrayLike, t: ArrayLike, **kwargs: Any) -> lmfit.Parameters:
        """Best log10 D on a grid spanning every D t scale the times can resolve."""
        y, x = np.asarray(data, float), np.asarray(t, float)
        return self.make_params(log10_D=_log10_D_grid(self, y, x, "log10_D"))


class GwynModel(lmfit.Model):
    """Gwyn's power law W' = K t^m."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(gwyn, independent_vars=["t"], **kwargs)
        self.set_param_hint("K", min=0.0)
        self.set_param_hint("m", min=1e-6, max=10.0)

    def guess(self, data: ArrayLike, t: ArrayLike, **kwargs: Any) -> lmfit.Parameters:
        """A straight line through log W' against log t."""
        y, x = np.asarray(data, float), np.asarray(t, float)
        keep = _positive(x, y)
        if np.count_nonzero(keep) >= 2 and np.ptp(np.log(x[keep])) > 0:
            slope, intercept = np.polyfit(np.log(x[keep]), np.log(y[keep]), 1)
            m = float(np.clip(slope, 0.01, 5.0))
            return self.make_params(K=math.exp(intercept), m=m)
        return self.make_params(K=max(float(np.nanmax(y)), 1e-6), m=0.5)


class FirstOrderModel(lmfit.Model):
    """First-order kinetics W' = w_inf (1 - exp(-k t))."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(first_order, independent_vars=["t"], **kwargs)
        self.set_param_hint("k", min=0.0)
        self.set_param_hint("w_inf", min=0.0, max=1.0)

    def guess(self, data: ArrayLike, t: ArrayLike, **kwargs: Any) -> lmfit.Parameters:
        """w_inf a little above the largest W'; k from the time W' reaches half of it."""
        y, x = np.asarray(data, float), np.asarray(t, float)
        top = float(np.clip(1.2 * np.nanmax(y), 1e-6, 1.0))
        half = x[y >= 0.5 * np.nanmax(y)]
        t_half = float(half[half > 0].min()) if np.any(half > 0) else float(np.max(x) or 1.0)
        return self.make_params(k=math.log(2.0) / t_half, w_inf=top)


def short_time_of_log10_D(t: ArrayLike, log10_D: float) -> NDArray[np.float64]:
    """Eq. 3's short-time limit 2 sqrt(D t / pi) as a function of log10(D / (1/s)); t in s."""
    return np.asarray(short_time_limit(t, diffusivity(log10_D)), dtype=float)


def _short_time_residual_jacobian(
    params: lmfit.Parameters, data: NDArray[np.float64], weights: Any, **kwargs: Any
) -> NDArray[np.float64]:
    """d[(data - model) weights]/d log10_D of the short-time law: minus ln(10) W' / 2."""
    derivative = 0.5 * LN10 * short_time_of_log10_D(kwargs["t"], params["log10_D"].value)
    return _residual_column(derivative, weights)


class ShortTimeModel(lmfit.Model):
    """Eq. 3's short-time limit W' = 2 sqrt(D t / pi), one parameter ``log10_D``."""

    jacobian: Callable[..., NDArray[np.float64]] = staticmethod(_short_time_residual_jacobian)

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(short_time_of_log10_D, independent_vars=["t"], **kwargs)

    def guess(self, data: ArrayLike, t: ArrayLike, **kwargs: Any) -> lmfit.Parameters:
        """D from the least-squares K of W' = K sqrt(t) (D = pi K^2 / 4)."""
        y, x = np.asarray(data, float), np.asarray(t, float)
        k = float(np.sum(y * np.sqrt(x)) / np.sum(x)) if np.sum(x) > 0 else 0.0
        if k <= 0:
            return self.make_params(log10_D=0.0)
        return self.make_params(log10_D=math.log10(math.pi * k * k / 4.0))


def free_plateau(t: ArrayLike, log10_D_free: float, plateau: float) -> NDArray[np.float64]:
    """2 plateau W'_Eq3(D_free t): Eq. 3 scaled to level off at ``plateau``; t in s."""
    return 2.0 * plateau * diffusion_of_log10_D(t, log10_D_free)


class FreePlateauModel(lmfit.Model):
    """Eq. 3's shape with a free extent: W' = 2 plateau W'_Eq3(D_free t), 0 < plateau <= 1."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(free_plateau, independent_vars=["t"], **kwargs)
        self.set_param_hint("plateau", min=1e-12, max=1.0)

    def guess(self, data: ArrayLike, t: ArrayLike, **kwargs: Any) -> lmfit.Parameters:
        """The plateau a little above the largest W'; D_free on a grid at that plateau."""
        y, x = np.asarray(data, float), np.asarray(t, float)
        top = float(np.clip(1.05 * np.nanmax(y), 1e-9, 1.0))
        log10_D = _log10_D_grid(self, y, x, "log10_D_free", plateau=top)
        return self.make_params(log10_D_free=log10_D, plateau=top)


_MODELS: Final = {
    "diffusion": DiffusionModel,
    "gwyn": GwynModel,
    "first-order": FirstOrderModel,
    "free-plateau": FreePlateauModel,
    "short-time": ShortTimeModel,
}


def make_model(name: str) -> lmfit.Model:
    """The lmfit Model called ``name`` (one of :data:`MODEL_NAMES`)."""
    try:
        return _MODELS[name]()
    except KeyError:
        raise ValueError(f"unknown model {name!r}; choose from {', '.join(_MODELS)}") from None
