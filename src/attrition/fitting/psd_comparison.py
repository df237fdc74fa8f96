"""Eq. 1 judged on measured size distributions: its fit, the population balance fitted to the
same points, each one's lack-of-fit verdict, and the two compared by AIC and BIC.

:func:`compare_models` runs both fits (:mod:`attrition.fitting.psd`,
:mod:`attrition.fitting.population_balance`) and their verdicts
(:mod:`attrition.fitting.lack_of_fit`); :func:`comparison_dataset` is the Dataset
``attrition fit-psd`` writes: that of :func:`attrition.fitting.psd.psd_dataset`, plus the
population balance's fitted W and residuals, its parameters, both models' AIC and BIC, the
per-time verdict diagnostics of each model, and the verdict sentences as attributes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import xarray as xr

from attrition.fitting.lack_of_fit import LEVEL, MIN_EXPLAINED, Verdict, verdict
from attrition.fitting.population_balance import (
    METHOD as PBM_METHOD,
)
from attrition.fitting.population_balance import (
    PbmFit,
    fit_population_balance,
    information_criteria,
)
from attrition.fitting.psd import PsdFit, fit_size_distributions, psd_dataset
from attrition.io.netcdf import variable
from attrition.literature.psd import SIZE_UNITS, SizeDistributions
from attrition.model import initial_profile

__all__ = ["Comparison", "compare_models", "comparison_dataset", "eq1_name"]


@dataclass(frozen=True)
class Comparison:
    """Eq. 1's fit and verdict, the population balance's (None when not fitted), and the
    information criteria of both (NaN where a fit failed)."""

    eq1: PsdFit
    eq1_verdict: Verdict | None
    eq1_aic: float
    eq1_bic: float
    pbm: PbmFit | None
    pbm_verdict: Verdict | None

    @property
    def preferred(self) -> str:
        """'Eq. 1', 'population balance' (smaller AIC), or '' when either AIC is missing."""
        if self.pbm is None or not (np.isfinite(self.eq1_aic) and np.isfinite(self.pbm.aic)):
            return ""
        return "Eq. 1" if self.eq1_aic <= self.pbm.aic else "population balance"

    def sentence(self) -> str:
        """The comparison in one sentence (empty without the population balance)."""
        if not self.preferred or self.pbm is None:
            return ""
        named = self.preferred if self.preferred == "Eq. 1" else f"the {self.preferred}"
        return (
            f"AIC prefers {named} (AIC Eq. 1 {self.eq1_aic:.1f}, population "
            f"balance {self.pbm.aic:.1f}; BIC {self.eq1_bic:.1f} and {self.pbm.bic:.1f})"
        )


def eq1_name(data: SizeDistributions) -> str:
    """How the verdict names Eq. 1: the paper's, or its log-size variant (not the paper's)."""
    return "Eq. 1 in log size (not the paper's model)" if data.scale == "log" else "Eq. 1"


def _verdict(
    name: str, data: SizeDistributions, residual: np.ndarray, chi_square: tuple[float, int] | None
) -> Verdict:
    x0, w0 = data.initial()
    initial = initial_profile.weight_fraction(data.x, np.zeros(1), 0.0, x0, w0)[0]
    return verdict(
        name, data.time, data.size, data.fraction, residual, initial,
        time_text=data.time_units, size_text=(data.size_units, SIZE_UNITS[data.size_units]),
        class_masses=data.errors_in == "class", chi_square=chi_square,
    )  # fmt: skip


def compare_models(
    data: SizeDistributions,
    *,
    weighting: str = "none",
    confidence: float = 0.95,
    profile_threshold: float = 0.25,
    population_balance: bool = True,
) -> Comparison:
    """Fit Eq. 1 (and the population balance) to ``data``; judge each; compare them."""
    eq1 = fit_size_distributions(
        data, weighting=weighting, confidence=confidence, profile_threshold=profile_threshold
    )
    known = weighting == "sigma"  # the weights are the measurement's own uncertainties

    def chi(chisqr: float, n: int, p: int) -> tuple[float, int] | None:
        return (chisqr, n - p) if known else None

    eq1_verdict = (
        _verdict(eq1_name(data), data, eq1.residual, chi(eq1.chisqr, eq1.n_points, 1))
        if eq1.converged
        else None
    )
    aic, bic = (
        information_criteria(eq1.chisqr, eq1.n_points, 1) if eq1.converged else (math.nan,) * 2
    )
    pbm = fit_population_balance(data, weighting=weighting) if population_balance else None
    pbm_verdict = (
        _verdict(
            "The population balance",
            data,
            pbm.residual,
            chi(pbm.chisqr, pbm.n_points, len(pbm.values)),
        )
        if pbm is not None and pbm.converged
        else None
    )
    return Comparison(eq1, eq1_verdict, aic, bic, pbm, pbm_verdict)


def _verdict_variables(prefix: str, v: Verdict, label: str) -> dict[str, xr.Variable]:
    return {
        f"{prefix}largest_residual": variable("time", v.largest_residual, "1",
                                              f"largest residual of {label} at each time",
                                              description="signed; NaN at t = 0"),
        f"{prefix}largest_residual_size": variable("time", v.largest_at, "m",
                                                   f"size of {label}'s largest residual"),
        f"{prefix}runs": variable("time", v.runs, "1",
                                  f"runs of one residual sign along size ({label})"),
        f"{prefix}runs_expected": variable("time", v.runs_expected, "1",
                                           "runs expected of random signs"),
        f"{prefix}runs_p": variable("time", v.runs_p, "1",
                                    f"exact p value of so few runs ({label})",
                                    level_per_time=v.level_per_time),
    }  # fmt: skip


def comparison_dataset(data: SizeDistributions, comparison: Comparison) -> xr.Dataset:
    """The fit-psd result (module docstring)."""
    ds = psd_dataset(data, comparison.eq1)
    v = comparison.eq1_verdict
    ds.attrs.update(
        model_scale=data.scale,
        eq1_name=eq1_name(data),
        eq1_verdict=v.sentence if v is not None else f"{eq1_name(data)}: {comparison.eq1.message}",
        eq1_describes=int(v.describes) if v is not None else 0,
        eq1_explained=v.explained if v is not None else math.nan,
        D_determined=int(comparison.eq1.determined),
        eq1_aic=comparison.eq1_aic,
        eq1_bic=comparison.eq1_bic,
        verdict_rule=(
            f"describes unless the runs test of the residual signs along size rejects at some "
            f"time at the family-wise level {LEVEL:g} (Bonferroni over the times) or the share "
            f"of the variance of the change since t = 0 explained is below {MIN_EXPLAINED:g}"
        ),
        reading=data.notes,
    )
    if data.scale == "log":
        ds["d_min"] = variable((), data.d_min, "m", "size d_min at x = 0 of the log scale")
        ds["D_ln"] = variable((), comparison.eq1.D * math.log(data.d0 / data.d_min) ** 2,
                              "s-1", "diffusivity in ln d: D ln(d0 / d_min)^2")  # fmt: skip
    if v is not None:
        ds.update(_verdict_variables("eq1_", v, eq1_name(data)))
    pbm, pv = comparison.pbm, comparison.pbm_verdict
    if pbm is not None:
        ds.attrs.update(
            pbm_method=PBM_METHOD,
            pbm_converged=int(pbm.converged),
            pbm_message=pbm.message,
            pbm_aic=pbm.aic,
            pbm_bic=pbm.bic,
            pbm_verdict=pv.sentence if pv is not None else f"population balance: {pbm.message}",
            pbm_describes=int(pv.describes) if pv is not None else 0,
            preferred_by_aic=comparison.preferred,
            comparison=comparison.sentence(),
        )
        ds["pbm_fitted_W"] = variable(
            ("time", "size"),
            pbm.fitted,
            "1",
            "W of the population balance at its fitted parameters",
        )
        ds["pbm_residual"] = variable(("time", "size"), pbm.residual, "1",
                                      "measured - population balance W")  # fmt: skip
        units = {"S1": "s-1", "alpha": "1", "phi": "1", "gamma": "1", "beta": "1"}
        for name, value in pbm.values.items():
            ds[f"pbm_{name}"] = variable((), value, units[name],
                                         f"population balance {name}",
                                         stderr=pbm.stderr[name])  # fmt: skip
        if pv is not None:
            ds.update(_verdict_variables("pbm_", pv, "the population balance"))
    return ds
