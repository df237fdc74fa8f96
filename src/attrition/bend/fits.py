"""D per restitution coefficient from the bend runs (Fig. 3 of Lim & Wang 2005).

:func:`fit_bend_runs` fits Eq. 3 (and the other models of :mod:`attrition.fitting`, the code
that serves the literature stage) to W'(t) of every bend run of :mod:`attrition.bend`, and sums
them up per restitution coefficient: the seed ensemble's mean D and spread, the D at half the
DEM time step, the D with particle-particle impacts counted too, the paper's D and the ratios.
"""

from __future__ import annotations

import math
from typing import Final

import numpy as np
import xarray as xr

from attrition.bend.fragments import ATTRITED_FRACTION_DEFINITION
from attrition.bend.run import paper_D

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
    from attrition.fitting import fit as fitting

    if not runs:
        raise ValueError("no bend runs to fit")
    if "diffusion" not in models:
        raise ValueError("models must include 'diffusion' (Eq. 3, the D compared with the paper)")
    n_run = len(runs)
    n_time = max(r.sizes["time"] for r in runs)
    par_names = [p for m in models for p in fitting.MODEL_PARAMETERS[m]]
    e = np.array([float(r.attrs["restitution"]) for r in runs])
    seed = np.array([int(r.attrs["seed"]) for r in runs], dtype=np.int64)
    variant = np.array([str(r.attrs.get("variant", "")) for r in runs], dtype=object)
    time = np.full((n_run, n_time), np.nan)
    observed = np.full((n_run, n_time), np.nan)
    best = np.full((n_run, len(models), n_time), np.nan)
    value, stderr, low, high = (np.full((n_run, len(par_names)), np.nan) for _ in range(4))
    converged = np.zeros((n_run, len(models)), np.int8)
    message = np.full((n_run, len(models)), "", dtype=object)
    redchi = np.full((n_run, len(models)), np.nan)
    scalars = {k: np.full(n_run, np.nan) for k in _RUN_SCALARS}
    for i, run in enumerate(runs):
        t = run.time.values
        y = run.attrited_fraction.values
        n = t.size
        time[i, :n], observed[i, :n] = t, y
        for k, v in _run_scalars(run).items():
            scalars[k][i] = v
        for j, model in enumerate(models):
            fit = fitting.fit_curve(
                t,
                y,
                model=model,
                confidence=confidence,
                profile_threshold=profile_threshold,
                source=f"bend e = {e[i]}, seed {seed[i]}{variant[i]}",
            )
            converged[i, j] = int(fit.converged)
            message[i, j] = fit.message + ("; " + "; ".join(fit.warnings) if fit.warnings else "")
            redchi[i, j] = fit.redchi
            best[i, j, :n] = fit.best_fit
            for name in fitting.MODEL_PARAMETERS[model]:
                k = par_names.index(name)
                value[i, k] = fit.values[name]
                stderr[i, k] = fit.stderr[name]
                low[i, k] = fit.ci_lower[name]
                high[i, k] = fit.ci_upper[name]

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
    mixed = "see parameter_units"
    data = {
        "value": (("run", "parameter"), value, {"units": mixed, "long_name": "best-fit value"}),
        "stderr": (("run", "parameter"), stderr, {"units": mixed, "long_name": "standard error"}),
        "ci_lower": (
            ("run", "parameter"),
            low,
            {"units": mixed, "long_name": f"lower {100 * confidence:g} % bound"},
        ),
        "ci_upper": (
            ("run", "parameter"),
            high,
            {"units": mixed, "long_name": f"upper {100 * confidence:g} % bound"},
        ),
        "converged": (
            ("run", "model"),
            converged,
            {"units": "1", "long_name": "fit converged (1) or not (0)", "flag_values": [0, 1]},
        ),
        "message": (("run", "model"), message, {"long_name": "optimiser message and warnings"}),
        "redchi": (("run", "model"), redchi, {"units": "1", "long_name": "reduced chi-square"}),
        "time": (("run", "point"), time, {"units": "s", "long_name": "time since the wall"}),
        "observed": (
            ("run", "point"),
            observed,
            {
                "units": "1",
                "long_name": "attrited weight fraction W' of the run",
                "definition": ATTRITED_FRACTION_DEFINITION,
            },
        ),
        "best_fit": (
            ("run", "model", "point"),
            best,
            {"units": "1", "long_name": "best-fit W'"},
        ),
    }
    for k, (units, long_name) in _RUN_SCALARS.items():
        data[k] = ("run", scalars[k], {"units": units, "long_name": long_name})
    for k, (units, long_name) in _SUMMARY.items():
        data[k] = ("restitution", summary[k], {"units": units, "long_name": long_name})
    coords = {
        "run_restitution": ("run", e, {"units": "1", "long_name": "coefficient of restitution"}),
        "run_seed": ("run", seed, {"units": "1", "long_name": "seed of the development run"}),
        "run_variant": (
            "run",
            variant,
            {
                "long_name": "'' seed ensemble, '_halfdt' half the DEM time step, '_pairs' "
                "particle-particle impacts counted too"
            },
        ),
        "restitution": (
            "restitution",
            restitutions,
            {"units": "1", "long_name": "coefficient of restitution"},
        ),
        "model": ("model", list(models), {"long_name": "fitted model"}),
        "parameter": ("parameter", par_names, {"long_name": "model parameter"}),
        "parameter_units": (
            "parameter",
            [fitting.PARAMETER_UNITS[p] for p in par_names],
            {"long_name": "units of each parameter (times in s)"},
        ),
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
