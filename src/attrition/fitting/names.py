"""The fitted models by name: their parameters, the parameters' units and the equations.

Plain data, without lmfit, so that the command line can offer the models as choices (and a
fit file's coordinates can be named) without importing the fitting code.
"""

from __future__ import annotations

from typing import Final

__all__ = ["MODEL_EQUATIONS", "MODEL_NAMES", "MODEL_PARAMETERS", "PARAMETERS", "PARAMETER_UNITS"]

MODEL_NAMES: Final = ("diffusion", "gwyn", "first-order")
PARAMETERS: Final = ("D", "K", "m", "k", "w_inf")
PARAMETER_UNITS: Final = {"D": "s-1", "K": "s-m", "m": "1", "k": "s-1", "w_inf": "1"}
MODEL_PARAMETERS: Final = {"diffusion": ("D",), "gwyn": ("K", "m"), "first-order": ("k", "w_inf")}
MODEL_EQUATIONS: Final = {
    "diffusion": "W' = Eq. 3 of Lim & Wang (2005) at D",
    "gwyn": "W' = K t^m (Gwyn 1969)",
    "first-order": "W' = w_inf (1 - exp(-k t)) (Paramanathan & Bridgwater 1983)",
}
