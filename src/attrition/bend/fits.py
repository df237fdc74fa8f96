"""D per restitution coefficient from the bend runs (Fig. 3 of Lim & Wang 2005).

:func:`fit_bend_runs` fits Eq. 3 (and the other models of :mod:`attrition.fitting`, the code
that serves the literature stage, with its one builder of fit variables) to W'(t) of every bend
run of :mod:`attrition.bend`, and sums them up per restitution coefficient: the seed ensemble's
mean D and spread, the D at half the DEM time step, the D with particle-particle impacts counted
too, the paper's D and the ratios.
"""

from __future__ import annotations

import math
from typing import Final

import numpy as np
import xarray as xr

from attrition.bend.fragments import ATTRITED_FRACTION_DEFINITION
from attrition.bend.run import paper_D
from attrition.fitting.dataset import fit_coords, fit_variables, padded
from attrition.fitting.fit import fit_curve
from attrition.fitting.names import MODEL_PARAMETERS
from attrition.io.netcdf import text_variable, variable

__all__ = ["fit_bend_runs"]

_RUN_SCALARS: Final = {
    "final_attrited_fraction": ("1", "W' at the end of the run"),
    "pieces": ("1", "chips and fragments formed"),
    "chipping": ("1", "chipping events"),
    "fragmentation": ("1", "fragmentation events"),
    "top_wall_impacts": ("1", "impacts on the imposed wall"),
    "top_wall_impacts_above_chipping": ("1", "impacts on the imposed wall at >= chipping speed"),
    "top_wall_mean_impact_speed": ("m s-1", "mean normal impact speed on the imposed wall"),
    "top_wall_largest_impact_speed": ("m s-1", "largest normal impact speed on the imposed wall"),
    "pipe_largest_impact_speed": ("m s-1", "largest normal impact speed on the pipe wall"),
    "particle_impacts": ("1", "particle-particle impacts logged (walls_and_particles only)"),
    "particle_impacts_above_chipping": (
        "1",
        "particle-particle impacts at >= chipping speed (relative normal approach speed)",
    ),
    "pieces_inserted": ("1", "pieces inserted as DEM particles (fragments = particles only)"),
    "mean_near_wall_granular_temperature": (
        "m2 s-2",
        "time mean of the near-wall granular temperature",
    ),
    "bend_wall_seconds": ("s", "wall-clock time of the bend run"),
    "time_step": ("s", "DEM time step"),
}


def _run_scalars(run: xr.Dataset) -> dict[str, float]:
    top = run.sel(target="top")
    pipe = run.sel(target="pipe")
    pair = run.sel(target="particle")
    return {
        "final_attrited_fraction": float(run.attrited_fraction[-1]),
        "pieces": float(run.pieces_formed[-1]),
        "chipping": float(run.chipping_events[-1]),
        "fragmentation": float(run.fragmentation_events[-1]),
        "top_wall_impacts": float(top.impacts_logged),
        "top_wall_impacts_above_chipping": float(top.impacts_above_chipping_speed),
        "top_wall_mean_impact_speed": float(top.mean_impact_speed),
        "top_wall_largest_impact_speed": float(top.largest_impact_speed),
        "pipe_largest_impact_speed": float(pipe.largest_impact_speed),
        "particle_impacts": float(pair.impacts_logged),
        "particle_impacts_above_chipping": float(pair.impacts_above_chipping_speed),
        "pieces_inserted": float(run.attrs.get("pieces_inserted", 0)),
        "mean_near_wall_granular_temperature": float(
            np.nanmean(run.near_wall_granular_temperature.values)
        ),
        "bend_wall_seconds": float(run.attrs.get("wall_seconds", math.nan)),
        "time_step": float(run.attrs.get("time_step", math.nan)),
    }


def fit_bend_runs(
    runs: list[xr.Dataset],
    *,
    models: tuple[str, ...] = ("diffusion", "gwyn"),
    confidence: float = 0.95,
    profile_threshold: float = 0.25,
) -> xr.Dataset:
    """Fit Eq. 3 (and the other ``models``) to W'(t) of every bend run; D per restitution.

    Each run is a result of :func:`run_bend` (attributes ``restitution``, ``seed``, and
    ``variant``: ``""`` or ``"_halfdt"``). Per restitution: the mean and standard deviation of D
    over the seeds of the normal time step (failed fits left out and counted), the D of the first
    seed at half the time step and its relative change, the paper's D and the ratio mean / paper.
    A failed fit is stored as NaN with its message, never as a number.
    """
    if not runs:
        raise ValueError("no bend runs to fit")
    if "diffusion" not in models:
        raise ValueError("models must include 'diffusion' (Eq. 3, the D compared with the paper)")
    n_run = len(runs)
    n_time = max(r.sizes["time"] for r in runs)
    par_names = [p for m in models for p in MODEL_PARAMETERS[m]]
    e = np.array([float(r.attrs["restitution"]) for r in runs])
    seed = np.array([int(r.attrs["seed"]) for r in runs], dtype=np.int64)
    variant = np.array([str(r.attrs.get("variant", "")) for r in runs], dtype=object)
    scalars = {k: np.full(n_run, np.nan) for k in _RUN_SCALARS}
    fits = []
    for i, run in enumerate(runs):
        for k, v in _run_scalars(run).items():
            scalars[k][i] = v
        source = f"bend e = {e[i]}, seed {seed[i]}{variant[i]}"
        options = {"confidence": confidence, "profile_threshold": profile_threshold}
        t, y = run.time.values, run.attrited_fraction.values
        fits.append([fit_curve(t, y, model=m, source=source, **options) for m in models])
    table = fit_variables(
        fits,
        entry="run",
        parameters=par_names,
        per_model=False,
        n_point=n_time,
        confidence=confidence,
        value_long_name="best-fit value",
        warnings_in_message=True,
    )
    value = table["value"].values

    restitutions = np.unique(e)
    d_index = par_names.index("D")
    D = value[:, d_index]
    summary = {k: np.full(restitutions.size, np.nan) for k in _SUMMARY}
    for k, r in enumerate(restitutions):
        normal = (e == r) & (variant == "")  # the seed ensemble
        ok = normal & np.isfinite(D)
        summary["D_mean"][k] = np.mean(D[ok]) if ok.any() else math.nan
        summary["D_seed_std"][k] = np.std(D[ok], ddof=1) if ok.sum() > 1 else math.nan
        summary["seeds"][k] = normal.sum()
        summary["seeds_fitted"][k] = ok.sum()
        summary["final_attrited_fraction_mean"][k] = np.mean(
            scalars["final_attrited_fraction"][normal]
        )
        summary["paper_D"][k] = paper_D(r)
        summary["D_mean_over_paper"][k] = summary["D_mean"][k] / summary["paper_D"][k]
        half = np.flatnonzero((e == r) & (variant == "_halfdt"))
        if half.size and normal.any():
            first = np.flatnonzero(normal & (seed == seed[half[0]]))
            summary["D_halfdt"][k] = D[half[0]]
            if first.size:
                summary["D_first_seed"][k] = D[first[0]]
                summary["D_halfdt_relative_change"][k] = D[half[0]] / D[first[0]] - 1.0
        pairs = (e == r) & (variant == "_pairs")
        fitted = pairs & np.isfinite(D)
        if fitted.any():
            summary["D_pairs"][k] = np.mean(D[fitted])
            summary["D_pairs_seed_std"][k] = (
                np.std(D[fitted], ddof=1) if fitted.sum() > 1 else np.nan
            )
            summary["D_pairs_over_paper"][k] = summary["D_pairs"][k] / summary["paper_D"][k]
        if pairs.any():
            summary["pair_seeds"][k] = pairs.sum()
            summary["final_attrited_fraction_pairs"][k] = np.mean(
                scalars["final_attrited_fraction"][pairs]
            )
    time = padded([r.time.values for r in runs], n_time)
    observed = padded([r.attrited_fraction.values for r in runs], n_time)
    data = {
        **{k: table[k] for k in ("value", "stderr", "ci_lower", "ci_upper", "converged")},
        **{k: table[k] for k in ("message", "redchi")},
        "time": variable(("run", "point"), time, "s", "time since the wall"),
        "observed": variable(
            ("run", "point"),
            observed,
            "1",
            "attrited weight fraction W' of the run",
            definition=ATTRITED_FRACTION_DEFINITION,
        ),
        "best_fit": table["best_fit"],
    }
    for k, (units, long_name) in _RUN_SCALARS.items():
        data[k] = variable("run", scalars[k], units, long_name)
    for k, (units, long_name) in _SUMMARY.items():
        data[k] = variable("restitution", summary[k], units, long_name)
    coords = {
        "run_restitution": variable("run", e, "1", "coefficient of restitution"),
        "run_seed": variable("run", seed, "1", "seed of the development run"),
        "run_variant": text_variable(
            "run",
            variant,
            "'' seed ensemble, '_halfdt' half the DEM time step, '_pairs' "
            "particle-particle impacts counted too",
        ),
        "restitution": variable("restitution", restitutions, "1", "coefficient of restitution"),
        **fit_coords(models, par_names),
    }
    return xr.Dataset(
        data,
        coords=coords,
        attrs={
            "confidence_level": confidence,
            "attrited_fraction_definition": ATTRITED_FRACTION_DEFINITION,
            "impacts_counted": str(runs[0].attrs.get("impacts_counted", "")),
            "fragments_mode": str(runs[0].attrs.get("fragments_mode", "")),
            "paper_D_source": "Fig. 3 caption of Lim & Wang (2005)",
            "seed_spread": "D_seed_std: sample standard deviation of D over the seeds",
        },
    )


_SUMMARY: Final = {
    "D_mean": ("s-1", "mean over the seeds of the fitted D of Eq. 3"),
    "D_seed_std": ("s-1", "standard deviation of D over the seeds (initial conditions)"),
    "seeds": ("1", "seeds run at the configured time step"),
    "seeds_fitted": ("1", "seeds whose Eq. 3 fit converged"),
    "final_attrited_fraction_mean": ("1", "mean over the seeds of W' at the end"),
    "paper_D": ("s-1", "D reported by Lim & Wang (2005), Fig. 3"),
    "D_mean_over_paper": ("1", "D_mean divided by the paper's D"),
    "D_halfdt": ("s-1", "D of the first seed at half the DEM time step"),
    "D_first_seed": ("s-1", "D of the same seed at the configured time step"),
    "D_halfdt_relative_change": ("1", "D_halfdt / D_first_seed - 1 (numerical error of D)"),
    "D_pairs": ("s-1", "mean D over the seeds run with particle-particle impacts counted too"),
    "D_pairs_seed_std": ("s-1", "standard deviation of D_pairs over its seeds"),
    "pair_seeds": ("1", "seeds run with particle-particle impacts counted too"),
    "D_pairs_over_paper": ("1", "D_pairs divided by the paper's D"),
    "final_attrited_fraction_pairs": (
        "1",
        "mean W' at the end with particle-particle impacts counted too",
    ),
}
