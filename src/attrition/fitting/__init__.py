"""Least-squares fits of attrition curves (Eq. 3, Gwyn, first order) and the fit files.

:mod:`~attrition.fitting.names` names the models and their parameters,
:mod:`~attrition.fitting.models` holds the lmfit models, :mod:`~attrition.fitting.fit` one fit
(:func:`fit_curve`) and a series' fits (:func:`fit_series`), :mod:`~attrition.fitting.intervals`
the profile-likelihood interval, the sandwich standard error and the outlier test that the fits
share, :mod:`~attrition.fitting.dataset`
the one builder of the fit variables (:func:`fit_variables`) and the literature fit file
(:func:`fits_dataset`). Size distributions: :mod:`~attrition.fitting.psd` (Eq. 1),
:mod:`~attrition.fitting.population_balance` (the comparison model),
:mod:`~attrition.fitting.lack_of_fit` (the verdict) and :mod:`~attrition.fitting.psd_comparison`
(both fits judged and compared, the fit-psd file).

The names are imported with the package; the rest on first use (``fitting.fit_curve``), since
lmfit takes most of a second to import and a verb that only offers the models as choices (the
command line) has no use for it.
"""

from __future__ import annotations

import importlib
from typing import Any, Final

from attrition.fitting.names import (
    MODEL_EQUATIONS,
    MODEL_NAMES,
    MODEL_PARAMETERS,
    PARAMETER_UNITS,
    PARAMETERS,
    ROBUST,
)

_LAZY: Final = {
    "attrition.fitting.dataset": ("fit_coords", "fit_variables", "fits_dataset", "padded"),
    "attrition.fitting.fit": ("FitResult", "fit_curve", "fit_rise", "fit_series", "rise_end"),
    "attrition.fitting.models": (
        "DiffusionModel",
        "FirstOrderModel",
        "FreePlateauModel",
        "GwynModel",
        "ShortTimeModel",
        "diffusion_of_log10_D",
        "make_model",
    ),
}
_MODULE_OF: Final = {name: module for module, lazy in _LAZY.items() for name in lazy}

__all__ = [
    "MODEL_EQUATIONS",
    "MODEL_NAMES",
    "MODEL_PARAMETERS",
    "PARAMETERS",
    "PARAMETER_UNITS",
    "ROBUST",
    "DiffusionModel",
    "FirstOrderModel",
    "FitResult",
    "FreePlateauModel",
    "GwynModel",
    "ShortTimeModel",
    "diffusion_of_log10_D",
    "fit_coords",
    "fit_curve",
    "fit_rise",
    "fit_series",
    "fit_variables",
    "fits_dataset",
    "make_model",
    "padded",
    "rise_end",
]


def __getattr__(name: str) -> Any:
    """The fitting code's names, imported on first use (PEP 562)."""
    module = _MODULE_OF.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return getattr(importlib.import_module(module), name)
