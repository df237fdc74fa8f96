"""The diffusion model of attrition, Eqs. 1-3 of Lim & Wang (2005).

:mod:`.diffusion` (the public API: W'(t) of Eq. 3 evaluated exactly, W(x, t) of Eq. 2, the limits,
the Gwyn and first-order comparison models), :mod:`.kernels` (the Numba series behind it),
:mod:`.pde` (a finite-difference solver of Eq. 1 that verifies Eqs. 2-3),
:mod:`.initial_profile` (Eq. 1 solved exactly from a measured initial distribution),
:mod:`.population_balance` (the linear breakage population balance Eq. 1 is judged against;
not the paper's model),
:mod:`.reference` (40-digit mpmath values of Eq. 3), :mod:`.studies` (the stage's benchmark and
verification datasets).
"""

from attrition.model.diffusion import (
    PLATEAU,
    TAU_SWITCH,
    attrited_fraction,
    attrited_fraction_of_tau,
    attrition_rate,
    d_attrited_fraction_d_D,
    first_order,
    gwyn,
    naive_series,
    short_time_limit,
    weight_fraction,
)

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
