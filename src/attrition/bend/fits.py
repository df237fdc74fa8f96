"""D per restitution coefficient from the bend runs (Fig. 3 of Lim & Wang 2005).

:func:`fit_bend_runs` fits Eq. 3 (and the other models of :mod:`attrition.fitting`, the code
that serves the literature stage, with its one builder of fit variables) to W'(t) of every bend
run of :mod:`attrition.bend`, and sums them up per restitution coefficient: the seed ensemble's
mean D and spread, the D at half the DEM time step, the D of the comparison bends (other impacts
counted), the paper's D and the ratios.

Every bend curve rises within 0.02-0.15 s and is then flat, far below Eq. 3's plateau of 1/2,
so the D of a fit over the whole run depends on how long the run is. Beside it, each run gets
D estimates over a window its own curve defines (:data:`ESTIMATORS`):

``D_rise``        Eq. 3 fitted up to t_rise, where W' first reaches ``rise_fraction`` (0.9) of
                  its final value. **The headline D** (:data:`HEADLINE_D`): it is Eq. 3 itself,
                  fitted where the curve still rises, so it does not depend on the run's length.
``D_short_time``  Eq. 3's exact short-time limit W' = 2 sqrt(D t / pi) (D = pi K^2 / 4 of a
                  Gwyn law with m = 1/2) fitted up to where W' reaches ``short_time_fraction``
                  (0.5) of its final value: the initial t^1/2 regime alone. Where W' << 1/2
                  Eq. 3 *is* this law, so the two differ only by their windows.
``D_free``        (model ``free-plateau`` of the fit list) Eq. 3's shape scaled to a free plateau,
                  W' = 2 plateau W'_Eq3(D_free t), over the whole run: whether the shape of Eq. 3
                  fits once its extent is left free.

A curve that never rises gets failed estimates (NaN with a message), never numbers.
"""

from __future__ import annotations

import math
from typing import Final

import numpy as np
import xarray as xr

from attrition.bend import distribution
from attrition.bend.fragments import ATTRITED_FRACTION_DEFINITION
from attrition.bend.variants import COMPARISON_VARIANTS, paper_D
from attrition.fitting.dataset import fit_coords, fit_variables, padded
from attrition.fitting.fit import fit_curve, fit_rise
from attrition.fitting.names import MODEL_PARAMETERS
from attrition.io.netcdf import text_variable, variable
from attrition.io.settings import BendFitSettings

__all__ = ["ESTIMATORS", "HEADLINE_D", "fit_bend_runs", "fit_options"]

#: the window-free estimators: name -> (model, settings field of its level, what it is)
ESTIMATORS: Final = {
    "D_rise": (
        "diffusion",
        "rise_fraction",
        "D of Eq. 3 fitted over the rise, up to where W' reaches rise_fraction of its final value",
    ),
    "D_short_time": (
        "short-time",
        "short_time_fraction",
        "D of W' = 2 sqrt(D t / pi) (Eq. 3's short-time limit) fitted up to where W' reaches "
        "short_time_fraction of its final value",
    ),
}
#: the D this stage reports first (Fig. 3, the tables, the README)
HEADLINE_D: Final = "D_rise"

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
    "last_piece_time": (
        "s",
        "time the last chip or fragment formed (W' is flat after it; NaN: none formed)",
    ),
    "bend_wall_seconds": ("s", "wall-clock time of the bend run"),
    "time_step": ("s", "DEM time step"),
}


def _finite_mean(values: np.ndarray) -> float:
    """Mean of the finite ``values``; NaN if there are none (a run stopped at once)."""
    finite = values[np.isfinite(values)]
    return float(finite.mean()) if finite.size else math.nan


def _last(times: np.ndarray) -> float:
    return float(times.max()) if times.size else math.nan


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
        "mean_near_wall_granular_temperature": _finite_mean(
            run.near_wall_granular_temperature.values
        ),
        "last_piece_time": _last(run.piece_time.values) if "piece_time" in run else math.nan,
        "bend_wall_seconds": float(run.attrs.get("wall_seconds", math.nan)),
        "time_step": float(run.attrs.get("time_step", math.nan)),
    }


def fit_options(settings: BendFitSettings) -> dict:
    """The keyword arguments of :func:`fit_bend_runs` that the ``bend.fit`` settings give."""
    return {
        "models": tuple(settings.models),
        "confidence": settings.confidence,
        "profile_threshold": settings.profile_threshold,
        "robust": settings.robust,
        "rise_fraction": settings.rise_fraction,
        "short_time_fraction": settings.short_time_fraction,
        "sieve_size": settings.sieve_size,
        "snapshot_times": tuple(settings.snapshot_times),
    }


def fit_bend_runs(
    runs: list[xr.Dataset],
    *,
    models: tuple[str, ...] = ("diffusion", "gwyn"),
    confidence: float = 0.95,
    profile_threshold: float = 0.25,
    robust: str = "none",
    rise_fraction: float = 0.9,
    short_time_fraction: float = 0.5,
    sieve_size: float = 0.5,
    snapshot_times: tuple[float, ...] = (0.01, 0.05, 0.2),
) -> xr.Dataset:
    """Fit Eq. 3 (and the other ``models``) to W'(t) of every bend run, and the window-free
    estimators of :data:`ESTIMATORS` at their levels; D per restitution.

    Each run is a result of :func:`run_bend` (attributes ``restitution``, ``seed``, and
    ``variant``: ``""`` or ``"_halfdt"``). Per restitution: the mean and standard deviation of D
    over the seeds of the normal time step (failed fits left out and counted), the D of the first
    seed at half the time step and its relative change, the paper's D and the ratio mean / paper.
    A failed fit is stored as NaN with its message, never as a number.

    Runs whose files hold their initial diameters also get W' by its three readings
    (:mod:`attrition.bend.distribution`, ``sieve_size`` x_s), Eq. 3 and D_rise fitted to each,
    and their simulated size distribution W(x, t) against Eq. 2 at their headline D at
    ``snapshot_times`` (s; NaN past a run's end).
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
    levels = {"rise_fraction": rise_fraction, "short_time_fraction": short_time_fraction}
    estimates = {
        name: {part: np.full(n_run, np.nan) for part in _ESTIMATE_PARTS} for name in ESTIMATORS
    }
    messages = {name: np.empty(n_run, dtype=object) for name in ESTIMATORS}
    ci_methods = {name: np.empty(n_run, dtype=object) for name in ESTIMATORS}
    fits = []
    for i, run in enumerate(runs):
        for k, v in _run_scalars(run).items():
            scalars[k][i] = v
        source = f"bend e = {e[i]}, seed {seed[i]}{variant[i]}"
        options = {
            "confidence": confidence,
            "profile_threshold": profile_threshold,
            "robust": robust,
        }
        t, y = run.time.values, run.attrited_fraction.values
        fits.append(
            [fit_curve(t, y, model=m, source=source, too_few="fail", **options) for m in models]
        )
        for name, (model, level, _) in ESTIMATORS.items():
            fit, end = fit_rise(t, y, model=model, level=levels[level], source=source, **options)
            parts = estimates[name]
            parts["value"][i] = fit.values["D"]
            parts["stderr"][i] = fit.stderr["D"]
            parts["ci_lower"][i] = fit.ci_lower["D"]
            parts["ci_upper"][i] = fit.ci_upper["D"]
            parts["window_end"][i] = end
            messages[name][i] = fit.message
            ci_methods[name][i] = fit.ci_method["D"]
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
    D = value[:, par_names.index("D")]
    per_run_D = {"D": D, **{name: estimates[name]["value"] for name in ESTIMATORS}}
    if "D_free" in par_names:
        per_run_D["D_free"] = value[:, par_names.index("D_free")]
    summary_fields = {**_SUMMARY, **_estimator_summary(per_run_D)}
    summary = {k: np.full(restitutions.size, np.nan) for k in summary_fields}
    for k, r in enumerate(restitutions):
        normal = (e == r) & (variant == "")  # the seed ensemble
        compared = (e == r) & np.isin(variant, _COMPARISON)
        for name, values in per_run_D.items():
            for group, suffix in ((normal, "_mean"), (compared, "_comparison")):
                mean, spread = _mean_and_spread(values[group])
                summary[f"{name}{suffix}"][k] = mean
                summary[f"{name}{suffix.replace('_mean', '')}_seed_std"][k] = spread
                summary[f"{name}{suffix}_over_paper"][k] = mean / paper_D(r)
        ok = normal & np.isfinite(D)
        summary["seeds"][k] = normal.sum()
        summary["seeds_fitted"][k] = ok.sum()
        summary["final_attrited_fraction_mean"][k] = np.mean(
            scalars["final_attrited_fraction"][normal]
        )
        summary["paper_D"][k] = paper_D(r)
        half = np.flatnonzero((e == r) & (variant == "_halfdt"))
        if half.size and normal.any():
            first = np.flatnonzero(normal & (seed == seed[half[0]]))
            for name in ("D", HEADLINE_D):
                values = per_run_D[name]
                summary[f"{name}_halfdt"][k] = values[half[0]]
                if first.size:
                    summary[f"{name}_first_seed"][k] = values[first[0]]
                    summary[f"{name}_halfdt_relative_change"][k] = (
                        values[half[0]] / values[first[0]] - 1.0
                    )
        if compared.any():
            summary["comparison_seeds"][k] = compared.sum()
            summary["final_attrited_fraction_comparison"][k] = np.mean(
                scalars["final_attrited_fraction"][compared]
            )
    time = padded([r.time.values for r in runs], n_time)
    observed = padded([r.attrited_fraction.values for r in runs], n_time)
    data = {
        **{k: table[k] for k in ("value", "stderr", "ci_lower", "ci_upper", "ci_method")},
        "converged": table["converged"],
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
    for name, (_, level, long_name) in ESTIMATORS.items():
        parts = estimates[name]
        data[name] = variable("run", parts["value"], "s-1", long_name, level=levels[level])
        data[f"{name}_stderr"] = variable(
            "run", parts["stderr"], "s-1", f"standard error of {name}"
        )
        for side in ("ci_lower", "ci_upper"):
            data[f"{name}_{side}"] = variable(
                "run", parts[side], "s-1", f"{side.replace('_', ' ')} bound of the {confidence:g} "
                f"confidence interval of {name}",
            )  # fmt: skip
        data[f"{name}_window_end"] = variable(
            "run", parts["window_end"], "s", f"end of the window of {name} (NaN: W' never rises)"
        )
        data[f"{name}_ci_method"] = text_variable(
            "run", ci_methods[name], f"how the confidence interval of {name} was found"
        )
        data[f"{name}_message"] = text_variable(
            "run", messages[name], f"fit message of {name} (why it failed, if it did)"
        )
    for k, (units, long_name) in summary_fields.items():
        data[k] = variable("restitution", summary[k], units, long_name)
    by_reading, reading_coords = _reading_variables(
        runs,
        estimates[HEADLINE_D]["value"],
        n_time=n_time,
        restitutions=restitutions,
        normal=[(e == r) & (variant == "") for r in restitutions],
        sieve_size=sieve_size,
        snapshot_times=snapshot_times,
        options={
            "confidence": confidence,
            "profile_threshold": profile_threshold,
            "robust": robust,
        },
        rise_fraction=rise_fraction,
    )
    data.update(by_reading)
    coords = {
        "run_restitution": variable("run", e, "1", "coefficient of restitution"),
        "run_seed": variable("run", seed, "1", "seed of the development run"),
        "run_variant": text_variable(
            "run",
            variant,
            "'' seed ensemble, '_halfdt' half the DEM time step, '_walls', '_topwall', "
            "'_pairs': comparison bends counting walls, the top wall, walls and particles",
        ),
        "restitution": variable("restitution", restitutions, "1", "coefficient of restitution"),
        **reading_coords,
        **fit_coords(models, par_names),
    }
    return xr.Dataset(
        data,
        coords=coords,
        attrs={
            "confidence_level": confidence,
            "attrited_fraction_definition": ATTRITED_FRACTION_DEFINITION,
            "impacts_counted": _impacts(runs, variant, ("", "_halfdt")),
            "comparison_impacts": _impacts(runs, variant, _COMPARISON),
            "fragments_mode": str(runs[0].attrs.get("fragments_mode", "")),
            "paper_D_source": "Fig. 3 caption of Lim & Wang (2005)",
            "headline_D": f"{HEADLINE_D}: {ESTIMATORS[HEADLINE_D][2]} (rise_fraction = "
            f"{rise_fraction:g}); D, D_free: fits over the whole run, which depend on its length",
            "rise_fraction": rise_fraction,
            "short_time_fraction": short_time_fraction,
            "sieve_size": sieve_size,
            "seed_spread": "D_seed_std: sample standard deviation of D over the seeds",
        },
    )


_COMPARISON: Final = tuple(COMPARISON_VARIANTS.values())
_SIZES: Final = np.linspace(0.0, 1.0, 201)  # the x grid of W(x, t)


def _reading_variables(
    runs: list[xr.Dataset], headline: np.ndarray, *, n_time: int, restitutions: np.ndarray,
    normal: list[np.ndarray], sieve_size: float, snapshot_times: tuple[float, ...],
    options: dict, rise_fraction: float,
) -> tuple[dict[str, xr.Variable], dict[str, xr.Variable]]:  # fmt: skip
    """W' by reading, its fitted D, and W(x, t) against Eq. 2, per run (NaN for a run whose file
    has no initial diameters); the ensemble's mean D by reading per restitution."""
    n_run, n_read, n_snap = len(runs), len(distribution.READINGS), len(snapshot_times)
    fractions = np.full((n_run, n_read, n_time), np.nan)
    D_whole = np.full((n_run, n_read), np.nan)
    D_rise = np.full((n_run, n_read), np.nan)
    simulated = np.full((n_run, n_snap, _SIZES.size), np.nan)
    eq2 = np.full_like(simulated, np.nan)
    difference = np.full((n_run, n_snap), np.nan)
    for i, run in enumerate(runs):
        if "initial_diameter" not in run:
            continue
        t = run.time.values
        values = distribution.readings(run, t, sieve_size=sieve_size)
        for j, name in enumerate(distribution.READINGS):
            y = values[name]
            fractions[i, j, : t.size] = y
            source = f"run {i}, W' by {name}"
            whole = fit_curve(t, y, model="diffusion", source=source, too_few="fail", **options)
            D_whole[i, j] = whole.values["D"]
            rise, _ = fit_rise(
                t, y, model="diffusion", level=rise_fraction, source=source, **options
            )
            D_rise[i, j] = rise.values["D"]
        for k, when in enumerate(snapshot_times):
            if when > t[-1] + 1e-12:
                continue
            bodies = distribution.population(run, when)
            simulated[i, k], eq2[i, k], difference[i, k] = distribution.eq2_comparison(
                bodies, when, headline[i], _SIZES
            )
    means = np.array(
        [[_mean_and_spread(D_rise[group, j])[0] for j in range(n_read)] for group in normal]
    )
    papers = np.array([paper_D(r) for r in restitutions])
    readings_note = "fines: chips and fragments / initial mass; mean_size: 1 - mass-weighted "
    readings_note += f"mean of x = integral of W; sieve: mass below x_s = {sieve_size:g}"
    run_reading, run_snapshot = ("run", "reading"), ("run", "snapshot")
    data = {
        "attrited_fraction_by_reading": variable(
            (*run_reading, "point"), fractions, "1", "W' of the run by each reading",
            readings=readings_note,
        ),
        "D_by_reading": variable(
            run_reading, D_whole, "s-1", "D of Eq. 3 fitted to the whole run, by reading"
        ),
        "D_rise_by_reading": variable(
            run_reading, D_rise, "s-1", "D_rise (Eq. 3 over the rise) by reading"
        ),
        "D_rise_by_reading_mean": variable(
            ("restitution", "reading"), means, "s-1", "mean D_rise of the seed ensemble, by reading"
        ),
        "D_rise_by_reading_over_paper": variable(
            ("restitution", "reading"), means / papers[:, None], "1",
            "D_rise_by_reading_mean / the paper's D",
        ),
        "simulated_W": variable(
            (*run_snapshot, "size"), simulated, "1",
            "simulated cumulative mass fraction of bodies of size <= x, W(x, t)",
        ),
        "eq2_W": variable(
            (*run_snapshot, "size"), eq2, "1", "Eq. 2's W(x, t) at the run's headline D"
        ),
        "eq2_largest_difference": variable(
            run_snapshot, difference, "1", "max over x of |simulated W - Eq. 2's W|"
        ),
    }  # fmt: skip
    coords = {
        "reading": text_variable("reading", np.array(distribution.READINGS, dtype=object),
                                 "reading of W' (" + readings_note + ")"),
        "snapshot": variable("snapshot", np.array(snapshot_times, dtype=float), "s",
                             "time since the wall of each size distribution"),
        "size": variable("size", _SIZES, "1", "particle size x = d / d_o"),
    }  # fmt: skip
    return data, coords


def _impacts(runs: list[xr.Dataset], variant: np.ndarray, variants: tuple[str, ...]) -> str:
    """The impacts the runs of ``variants`` counted ('' if none; joined if they differ)."""
    found = {
        str(r.attrs.get("impacts_counted", ""))
        for r, v in zip(runs, variant, strict=True)
        if v in variants
    }
    return ", ".join(sorted(found - {""}))


_ESTIMATE_PARTS: Final = ("value", "stderr", "ci_lower", "ci_upper", "window_end")


def _mean_and_spread(values: np.ndarray) -> tuple[float, float]:
    """Mean and sample standard deviation of the finite ``values`` (NaN where too few)."""
    ok = values[np.isfinite(values)]
    return (
        float(np.mean(ok)) if ok.size else math.nan,
        float(np.std(ok, ddof=1)) if ok.size > 1 else math.nan,
    )


def _estimator_summary(per_run_D: dict[str, np.ndarray]) -> dict[str, tuple[str, str]]:
    """Units and long names of the per-restitution statistics of every D estimate."""
    fields = {}
    for name in per_run_D:
        what = "the full-run Eq. 3 fit's D" if name == "D" else name
        groups = (("_mean", "the seed ensemble"), ("_comparison", "the comparison runs"))
        for suffix, group in groups:
            std = f"{name}{suffix.replace('_mean', '')}_seed_std"
            fields[f"{name}{suffix}"] = ("s-1", f"mean of {what} over {group}")
            fields[std] = ("s-1", f"standard deviation of {what} over {group}")
            fields[f"{name}{suffix}_over_paper"] = ("1", f"{name}{suffix} / the paper's D")
    return fields


_SUMMARY: Final = {
    "seeds": ("1", "seeds run at the configured time step"),
    "seeds_fitted": ("1", "seeds whose Eq. 3 fit converged"),
    "final_attrited_fraction_mean": ("1", "mean over the seeds of W' at the end"),
    "paper_D": ("s-1", "D reported by Lim & Wang (2005), Fig. 3"),
    **{
        f"{name}_{key}": (units, long_name.format(name=name))
        for name in ("D", HEADLINE_D)
        for key, (units, long_name) in {
            "halfdt": ("s-1", "{name} of the first seed at half the DEM time step"),
            "first_seed": ("s-1", "{name} of the same seed at the configured time step"),
            "halfdt_relative_change": (
                "1",
                "{name}_halfdt / {name}_first_seed - 1 (numerical error of {name})",
            ),
        }.items()
    },
    "comparison_seeds": ("1", "seeds bent again with the comparison impacts"),
    "final_attrited_fraction_comparison": (
        "1",
        "mean W' at the end of the comparison runs",
    ),
}
