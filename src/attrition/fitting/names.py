"""The fitted models by name: their parameters, the parameters' units and the equations.

Plain data, without lmfit, so that the command line can offer the models as choices (and a
fit file's coordinates can be named) without importing the fitting code.
"""

from __future__ import annotations

from typing import Final

__all__ = [
    "LOG10_PARAMETERS",
    "MODEL_EQUATIONS",
    "MODEL_NAMES",
    "MODEL_PARAMETERS",
    "PARAMETERS",
    "PARAMETER_UNITS",
    "ROBUST",
]

#: the models a fit list may hold (``short-time`` is fitted over the rise only, by
#: :func:`attrition.fitting.fit.fit_rise`: its D would clash with Eq. 3's in one table)
MODEL_NAMES: Final = ("diffusion", "gwyn", "first-order", "free-plateau")
PARAMETERS: Final = ("D", "K", "m", "k", "w_inf", "D_free", "plateau")
PARAMETER_UNITS: Final = {
    "D": "s-1",
    "K": "s-m",
    "m": "1",
    "k": "s-1",
    "w_inf": "1",
    "D_free": "s-1",
    "plateau": "1",
}
MODEL_PARAMETERS: Final = {
    "diffusion": ("D",),
    "gwyn": ("K", "m"),
    "first-order": ("k", "w_inf"),
    "free-plateau": ("D_free", "plateau"),
    "short-time": ("D",),
}
MODEL_EQUATIONS: Final = {
    "diffusion": "W' = Eq. 3 of Lim & Wang (2005) at D",
    "gwyn": "W' = K t^m (Gwyn 1969)",
    "first-order": "W' = w_inf (1 - exp(-k t)) (Paramanathan & Bridgwater 1983)",
    "free-plateau": "W' = 2 plateau W'_Eq3(D_free t) (Eq. 3's shape, extent left free)",
    "short-time": "W' = 2 sqrt(D t / pi) (Eq. 3's short-time limit; D = pi K^2 / 4)",
}
#: lmfit parameter fitted in log10 -> the parameter reported
LOG10_PARAMETERS: Final = {"log10_D": "D", "log10_D_free": "D_free"}
#: the ``robust`` options of a fit: least squares over every point, least squares after a
#: Bonferroni outlier test on the studentized residuals, or Tukey's bisquare M-estimate
#: (:func:`attrition.fitting.fit_curve`)
ROBUST: Final = ("none", "outlier-test", "bisquare")
