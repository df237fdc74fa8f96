"""Least-squares fits of attrition curves (Eq. 3, Gwyn, first order) and the fit files.

:mod:`~attrition.fitting.models` holds the lmfit models, :mod:`~attrition.fitting.fit` one fit
(:func:`fit_curve`) and a series' fits (:func:`fit_series`), :mod:`~attrition.fitting.dataset`
the one builder of the fit variables (:func:`fit_variables`) and the literature fit file
(:func:`fits_dataset`).
"""

from attrition.fitting.dataset import fit_coords, fit_variables, fits_dataset, padded
from attrition.fitting.fit import FitResult, fit_curve, fit_rise, fit_series, rise_end
from attrition.fitting.models import (
    MODEL_EQUATIONS,
    MODEL_NAMES,
    MODEL_PARAMETERS,
    PARAMETER_UNITS,
    PARAMETERS,
    DiffusionModel,
    FirstOrderModel,
    GwynModel,
    diffusion_of_log10_D,
    make_model,
)

__all__ = [
    "MODEL_EQUATIONS",
    "MODEL_NAMES",
    "MODEL_PARAMETERS",
    "PARAMETERS",
    "PARAMETER_UNITS",
    "DiffusionModel",
    "FirstOrderModel",
    "FitResult",
    "GwynModel",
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
