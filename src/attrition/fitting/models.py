"""lmfit models of attrition curves: Eq. 3 (one parameter, D), Gwyn (K, m), first order.

Thin :class:`lmfit.Model` wrappers around the pure functions of :mod:`attrition.model`:

``diffusion``    W' = Eq. 3 at D, fitted as ``log10_D`` (so D > 0 without a bound) with the
                 analytic Jacobian ``dW'/dlog10_D = ln(10) D dW'/dD``
                 (:func:`attrition.model.d_attrited_fraction_d_D`). Its plateau is 1/2: data
                 above 1/2 cannot be reached.
``gwyn``         W' = K t^m (Gwyn 1969), K >= 0, 0 < m <= 10.
``first-order``  W' = w_inf (1 - exp(-k t)) (Paramanathan & Bridgwater 1983), k >= 0,
                 0 <= w_inf <= 1.

Times are in seconds, so D and k are in 1/s and K in s^-m. Each model has a ``guess()`` that
starts the fit; :func:`make_model` makes one by name (:mod:`.names` lists them).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, Final

import lmfit
import numpy as np
from numpy.typing import ArrayLike, NDArray

from attrition.fitting.names import MODEL_NAMES
from attrition.model import attrited_fraction, d_attrited_fraction_d_D, first_order, gwyn

__all__ = [
    "LN10",
    "LOG10_D_LIMIT",
    "DiffusionModel",
    "FirstOrderModel",
    "GwynModel",
    "diffusion_of_log10_D",
    "diffusivity",
    "make_model",
]

LN10: Final = math.log(10.0)
LOG10_D_LIMIT: Final = 300.0  # keeps 10**log10_D finite while the optimiser explores


def diffusivity(log10_D: float) -> float:
    """D (1/s) of ``log10_D``, clipped to +-LOG10_D_LIMIT decades so that it stays finite."""
    return 10.0 ** float(np.clip(log10_D, -LOG10_D_LIMIT, LOG10_D_LIMIT))


def diffusion_of_log10_D(t: ArrayLike, log10_D: float) -> NDArray[np.float64]:
    """Eq. 3 as a function of log10(D / (1/s)); t in s."""
    return np.asarray(attrited_fraction(t, diffusivity(log10_D)), dtype=float)


def _diffusion_residual_jacobian(
    params: lmfit.Parameters, data: NDArray[np.float64], weights: Any, **kwargs: Any
) -> NDArray[np.float64]:
    """d[(data - model) weights]/d log10_D, shape (n, 1): minus the analytic model derivative."""
    D = diffusivity(params["log10_D"].value)
    derivative = LN10 * D * np.asarray(d_attrited_fraction_d_D(kwargs["t"], D), dtype=float)
    column = -derivative if weights is None else -derivative * weights
    return column[:, np.newaxis]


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
        positive_t = x[x > 0]
        if positive_t.size == 0:
            return self.make_params(log10_D=0.0)
        low = math.log10(1e-6 / positive_t.max())
        high = math.log10(1e2 / positive_t.min())
        grid = np.linspace(low, high, 121)
        cost = [np.sum((diffusion_of_log10_D(x, g) - y) ** 2) for g in grid]
        return self.make_params(log10_D=float(grid[int(np.argmin(cost))]))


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


_MODELS: Final = {"diffusion": DiffusionModel, "gwyn": GwynModel, "first-order": FirstOrderModel}


def make_model(name: str) -> lmfit.Model:
    """The lmfit Model called ``name`` (one of :data:`MODEL_NAMES`)."""
    try:
        return _MODELS[name]()
    except KeyError:
        raise ValueError(f"unknown model {name!r}; choose from {', '.join(MODEL_NAMES)}") from None
