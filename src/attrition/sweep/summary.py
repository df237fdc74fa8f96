"""One Dataset of the sweep: per run (velocity x restitution x seed) its D estimators and what D
might depend on.

:func:`sweep_summary` takes the bend runs of the sweep and the developed states they started
from (pairs, any order) and returns a Dataset with dimensions ``(velocity, restitution, seed)``:

* D by every estimator of :func:`attrition.bend.fits.fit_bend_runs` (the headline ``D_rise``, the
  short-time, whole-run and free-plateau fits), the first-order k and w_inf, Gwyn's K and m, W' at
  the end, ``D_rise`` by the three readings of W';
* the developed flow (:func:`developed_flow`): granular temperature over the whole pipe and near
  the top before the wall, solids velocity, slip velocity, the solids fraction around a particle;
* the bend (:func:`bend_conditions`, :func:`impact_statistics`): near-wall granular temperature
  and solids fraction over the rise, mean and 90th percentile of the wall and the pair impact
  speeds, fractions of impacts at or above the chipping and the fragmentation speeds;
* flags, never a dropped point: ``conveys`` (developed solids velocity above zero), ``attrites``
  (W' above zero at the end), ``levelled_off`` (W' grew by less than 2 % of its final value over
  the bend's last quarter), ``completed`` (the bend ran its whole duration; ``stopped`` says why
  one did not), ``developed_flag`` (the development run's own criterion).

A grid point with no run is NaN throughout (``has_run`` 0).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Final

import numpy as np
import xarray as xr

from attrition.bend.fits import ESTIMATORS, HEADLINE_D, fit_bend_runs, fit_options
from attrition.bend.state import near_wall_temperature
from attrition.dem.spheres import sphere_volume
from attrition.io.netcdf import text_variable, variable
from attrition.io.settings import BendFitSettings

__all__ = [
    "LEVELLED_GROWTH",
    "SWEEP_VARIABLES",
    "bend_conditions",
    "developed_flow",
    "histogram_fraction_at_or_above",
    "histogram_quantile",
    "impact_statistics",
    "sweep_summary",
]

#: targets of the impact histogram that are walls (the rest: 'particle')
_WALLS: Final = ("pipe", "bottom", "top")

#: per-run variables besides the fits': name -> (units, long_name)
SWEEP_VARIABLES: Final = {
    "developed_granular_temperature": (
        "m2 s-2",
        "granular temperature <|v - <v>|^2>/3 of the whole pipe (<v> its mean), time mean over "
        "the development's last developed_window",
    ),
    "developed_near_top_granular_temperature": (
        "m2 s-2",
        "granular temperature of the particles within near_wall_distance of the pipe's top, "
        "developed state (where the wall is imposed, before it is)",
    ),
    "developed_solids_velocity": (
        "m s-1",
        "mean axial solids velocity, time mean over the last developed_window",
    ),
    "developed_slip_velocity": (
        "m s-1",
        "mean gas-minus-particle axial velocity at the particles, last developed_window",
    ),
    "developed_solids_fraction": (
        "1",
        "solids volume fraction around a particle: particle-weighted mean over the equal-area "
        "radial annuli of the developed state (the pipe mean is fixed by the particle count)",
    ),
    "developed_flag": ("1", "1: the development met its developed-flow criterion"),
    "bend_near_wall_granular_temperature": (
        "m2 s-2",
        "mean near-wall granular temperature over the rise (up to D_rise's window end; the "
        "whole bend if W' never rises)",
    ),
    "bend_near_wall_solids_fraction": (
        "1",
        "mean solids volume fraction within near_wall_distance of the wall over the rise",
    ),
    "wall_mean_impact_speed": ("m s-1", "mean normal speed of the particle-wall impacts"),
    "wall_p90_impact_speed": (
        "m s-1",
        "90th percentile of the particle-wall normal impact speeds (from the histogram, linear "
        "within a bin)",
    ),
    "pair_mean_impact_speed": (
        "m s-1",
        "mean relative normal approach speed of the particle-particle impacts",
    ),
    "pair_p90_impact_speed": (
        "m s-1",
        "90th percentile of the particle-particle relative normal approach speeds",
    ),
    "wall_impact_count": ("1", "particle-wall impacts logged"),
    "pair_impact_count": ("1", "particle-particle impacts logged"),
    "wall_fraction_above_chipping": ("1", "fraction of wall impacts at >= the chipping speed"),
    "pair_fraction_above_chipping": ("1", "fraction of pair impacts at >= the chipping speed"),
    "fraction_above_chipping": (
        "1",
        "fraction of all impacts (walls and pairs) at >= the chipping speed",
    ),
    "wall_fraction_above_fragmentation": (
        "1",
        "fraction of wall impacts at >= the fragmentation speed",
    ),
    "pair_fraction_above_fragmentation": (
        "1",
        "fraction of pair impacts at >= the fragmentation speed",
    ),
    "fraction_above_fragmentation": (
        "1",
        "fraction of all impacts at >= the fragmentation speed",
    ),
    "bend_duration": ("s", "simulated time of the bend"),
    "late_growth": (
        "1",
        "growth of W' over the bend's last quarter, as a fraction of its final value (NaN: "
        "W' = 0 at the end)",
    ),
}

#: per-run variables taken from the fits (fit_bend_runs): name in the summary -> (model or None,
#: parameter or the fits' run variable)
_FIT_PARAMETERS: Final = {
    "D": ("diffusion", "D"),
    "D_free": ("free-plateau", "D_free"),
    "plateau": ("free-plateau", "plateau"),
    "first_order_k": ("first-order", "k"),
    "first_order_w_inf": ("first-order", "w_inf"),
    "gwyn_K": ("gwyn", "K"),
    "gwyn_m": ("gwyn", "m"),
}
_FIT_RUN_VARIABLES: Final = (
    *ESTIMATORS,
    *(f"{name}_stderr" for name in ESTIMATORS),
    *(f"{name}_window_end" for name in ESTIMATORS),
    "final_attrited_fraction",
    "last_piece_time",
    "pieces",
)

#: the largest growth of W' over a bend's last quarter, as a fraction of its final value, of a
#: curve that has levelled off
LEVELLED_GROWTH: Final = 0.02

#: the flags: name -> what 1 means
FLAGS: Final = {
    "has_run": "a run exists at this grid point",
    "conveys": "the developed solids velocity is above zero",
    "attrites": "W' is above zero at the end of the bend",
    "levelled_off": (
        "W' grew by less than LEVELLED_GROWTH (2 %) of its final value over the bend's last "
        "quarter (late_growth)"
    ),
    "completed": (
        "the bend ran its whole duration (else an impact overlapped past the bend's "
        "overlap_limit, the springs too soft for it, and the run stopped: see stopped)"
    ),
}


def _window_mean(diagnostics: xr.Dataset, name: str, window: float) -> float:
    t = diagnostics.time.values
    late = t > t[-1] - window
    return float(np.mean(diagnostics[name].values[late]))


def developed_flow(
    developed: xr.Dataset, *, pipe_length: float, near_wall_distance: float, window: float
) -> dict[str, float]:
    """The developed flow of one development run (a file of :func:`attrition.conveying.develop`):
    the quantities of :data:`SWEEP_VARIABLES` that start with ``developed_``. ``pipe_length`` (m)
    places the top, ``near_wall_distance`` (m) the slab below it, ``window`` (s) the time mean."""
    position = developed.state_position.values
    velocity = developed.state_velocity.values
    mass = developed.state_mass.values
    near_top, _, _ = near_wall_temperature(
        position, velocity, mass, pipe_length, near_wall_distance
    )
    phi = developed.profile_solids_volume_fraction.values
    seen = float(np.sum(phi**2) / np.sum(phi)) if np.sum(phi) > 0 else math.nan
    return {
        "developed_granular_temperature": _window_mean(developed, "granular_temperature", window),
        "developed_near_top_granular_temperature": near_top,
        "developed_solids_velocity": _window_mean(developed, "solids_velocity", window),
        "developed_slip_velocity": _window_mean(developed, "slip_velocity", window),
        "developed_solids_fraction": seen,
        "developed_flag": 1.0 if developed.attrs.get("developed") == "true" else 0.0,
    }


def histogram_quantile(counts: np.ndarray, lower: np.ndarray, width: float, q: float) -> float:
    """The ``q`` quantile of values binned in ``counts`` (bins from ``lower`` edges, each
    ``width`` wide, the last the open bin of everything above), linear within a bin; NaN if
    there are no values or the quantile falls in the open bin."""
    total = counts.sum()
    if total == 0:
        return math.nan
    cumulative = np.cumsum(counts)
    k = int(np.searchsorted(cumulative, q * total, side="left"))
    if k >= counts.size - 1:
        return math.nan
    before = cumulative[k] - counts[k]
    return float(lower[k] + width * (q * total - before) / counts[k])


def histogram_fraction_at_or_above(
    counts: np.ndarray, lower: np.ndarray, width: float, speed: float
) -> float:
    """Fraction of the binned values at or above ``speed`` (exact when ``speed`` is a bin edge;
    a bin it splits is split linearly); NaN if there are none."""
    total = counts.sum()
    if total == 0:
        return math.nan
    regular = counts[:-1]
    share = np.clip((lower[:-1] + width - speed) / width, 0.0, 1.0)
    return float((regular @ share + counts[-1] * (speed <= lower[-1])) / total)


def impact_statistics(
    run: xr.Dataset, *, chipping_speed: float, fragmentation_speed: float
) -> dict[str, float]:
    """Impact speeds of one bend run by kind (wall: pipe, bottom, top; pair: particle): mean,
    90th percentile, count, and the fractions at or above the two Ghadiri speeds (m/s)."""
    histogram = run.impact_speed_histogram
    lower = run.speed_lower.values
    width = float(lower[1] - lower[0])
    out: dict[str, float] = {}
    groups = {"wall": list(_WALLS), "pair": ["particle"], "": [*_WALLS, "particle"]}
    for kind, targets in groups.items():
        counts = histogram.sel(target=targets).sum("target").values
        logged = run.impacts_logged.sel(target=targets).values
        means = np.nan_to_num(run.mean_impact_speed.sel(target=targets).values)
        prefix = f"{kind}_" if kind else ""
        total = float(logged.sum())
        above = float(run.impacts_above_chipping_speed.sel(target=targets).sum())
        out[f"{prefix}fraction_above_chipping"] = above / total if total else math.nan
        out[f"{prefix}fraction_above_fragmentation"] = histogram_fraction_at_or_above(
            counts, lower, width, fragmentation_speed
        )
        if kind:
            out[f"{kind}_impact_count"] = total
            out[f"{kind}_mean_impact_speed"] = float(logged @ means / total) if total else math.nan
            out[f"{kind}_p90_impact_speed"] = histogram_quantile(counts, lower, width, 0.9)
    if not math.isclose(chipping_speed, float(run.attrs.get("chipping_speed", chipping_speed))):
        raise ValueError(
            f"the run's chipping speed {run.attrs['chipping_speed']} m/s is not the settings' "
            f"{chipping_speed} m/s"
        )
    return out


def bend_conditions(
    run: xr.Dataset, *, until: float, pipe_diameter: float, near_wall_distance: float
) -> dict[str, float]:
    """Near-wall granular temperature and solids fraction of one bend run, time means over the
    records at t <= ``until`` (s; the whole run where NaN)."""
    t = run.time.values
    chosen = t <= until if np.isfinite(until) else np.ones(t.size, bool)
    slab = math.pi * pipe_diameter**2 / 4.0 * near_wall_distance
    particle = float(np.mean(sphere_volume(0.5 * run.initial_diameter.values)))
    temperature = run.near_wall_granular_temperature.values[chosen]
    near = run.particles_near_wall.values[chosen]
    w = run.attrited_fraction.values
    late = w[np.searchsorted(t, 0.75 * t[-1])]
    return {
        "bend_near_wall_granular_temperature": float(np.nanmean(temperature))
        if np.isfinite(temperature).any()
        else math.nan,
        "bend_near_wall_solids_fraction": float(np.mean(near) * particle / slab),
        "bend_duration": float(t[-1]),
        "late_growth": float((w[-1] - late) / w[-1]) if w[-1] > 0 else math.nan,
    }


def _grid(values: Sequence[float]) -> np.ndarray:
    return np.array(sorted(set(values)))


def _index(grid: np.ndarray, value: float) -> int:
    k = int(np.argmin(np.abs(grid - value)))
    if not math.isclose(grid[k], value, rel_tol=1e-9, abs_tol=1e-12):
        raise ValueError(f"{value!r} is not on the sweep's grid {grid.tolist()}")
    return k


def sweep_summary(
    runs: Sequence[xr.Dataset],
    developed: Sequence[xr.Dataset],
    fit: BendFitSettings,
    *,
    pipe_length: float,
    pipe_diameter: float,
    near_wall_distance: float,
    developed_window: float,
    chipping_speed: float,
    fragmentation_speed: float,
) -> xr.Dataset:
    """The sweep's Dataset (module docstring) from the bend ``runs`` and the ``developed`` state
    each started from (same order); the fits with ``fit`` (the bend stage's fit settings)."""
    if len(runs) != len(developed) or not runs:
        raise ValueError(
            f"{len(runs)} bend runs and {len(developed)} developed states: give one developed "
            "state per bend run, in the same order"
        )
    keys = []
    for i, (run, start) in enumerate(zip(runs, developed, strict=True)):
        key = tuple(float(run.attrs[k]) for k in ("superficial_velocity", "restitution", "seed"))
        start_key = tuple(
            float(start.attrs[k]) for k in ("superficial_velocity", "restitution", "seed")
        )
        if key != start_key:
            raise ValueError(
                f"bend run {i} (U, e, seed = {key}) did not start from developed state {i} "
                f"({start_key})"
            )
        if str(run.attrs.get("variant", "")) != "":
            raise ValueError(f"bend run {i} is a {run.attrs['variant']!r} variant, not a sweep run")
        keys.append(key)
    if len(set(keys)) != len(keys):
        raise ValueError("two bend runs share a (velocity, restitution, seed)")
    velocity, restitution, seed = (_grid(column) for column in zip(*keys, strict=True))
    shape = (velocity.size, restitution.size, seed.size)
    where = [tuple(_index(g, v) for g, v in zip((velocity, restitution, seed), key, strict=True))
             for key in keys]  # fmt: skip

    # the sweep keeps no size distributions: Eq. 2 snapshots would be work for nothing
    fits = fit_bend_runs(list(runs), **{**fit_options(fit), "snapshot_times": ()})
    names = [*_FIT_PARAMETERS, *_FIT_RUN_VARIABLES, *SWEEP_VARIABLES]
    values = {name: np.full(shape, np.nan) for name in names}
    flags = {name: np.zeros(shape, np.int8) for name in FLAGS}
    readings = fits.reading.values
    stopped = np.full(shape, "", dtype=object)
    by_reading = np.full((*shape, readings.size), np.nan)
    for i, (run, start) in enumerate(zip(runs, developed, strict=True)):
        at = where[i]
        row = fits.isel(run=i)
        for name, (_, parameter) in _FIT_PARAMETERS.items():
            if parameter in row.parameter.values:
                values[name][at] = float(row.value.sel(parameter=parameter))
        for name in _FIT_RUN_VARIABLES:
            values[name][at] = float(row[name])
        by_reading[at] = row.D_rise_by_reading.values
        measured = {
            **developed_flow(
                start,
                pipe_length=pipe_length,
                near_wall_distance=near_wall_distance,
                window=developed_window,
            ),
            **bend_conditions(
                run,
                until=float(row[f"{HEADLINE_D}_window_end"]),
                pipe_diameter=pipe_diameter,
                near_wall_distance=near_wall_distance,
            ),
            **impact_statistics(
                run, chipping_speed=chipping_speed, fragmentation_speed=fragmentation_speed
            ),
        }
        for name, value in measured.items():
            values[name][at] = value
        growth = values["late_growth"][at]
        stopped[at] = str(run.attrs.get("stopped", ""))
        flags["completed"][at] = str(run.attrs.get("completed", "true")) == "true"
        flags["has_run"][at] = 1
        flags["conveys"][at] = values["developed_solids_velocity"][at] > 0.0
        flags["attrites"][at] = values["final_attrited_fraction"][at] > 0.0
        flags["levelled_off"][at] = (not np.isfinite(growth)) or growth < LEVELLED_GROWTH
    dims = ("velocity", "restitution", "seed")
    data = {}
    for name in names:
        units, long_name = _describe(name, fits)
        data[name] = variable(dims, values[name], units, long_name)
    for name, meaning in FLAGS.items():
        data[name] = variable(
            dims, flags[name], "1", meaning, flag_values=[0, 1], flag_meanings="no yes"
        )
    data["stopped"] = text_variable(dims, stopped, "why the bend stopped early ('': it did not)")
    data["D_rise_by_reading"] = variable(
        (*dims, "reading"), by_reading, "s-1", "D_rise (Eq. 3 over the rise) by reading of W'"
    )
    coords = {
        "velocity": variable("velocity", velocity, "m s-1", "superficial gas velocity U"),
        "restitution": variable("restitution", restitution, "1", "coefficient of restitution"),
        "seed": variable("seed", seed.astype(np.int64), "1", "seed of the development run"),
        "reading": text_variable("reading", readings, str(fits.reading.attrs["long_name"])),
    }
    return xr.Dataset(
        data,
        coords=coords,
        attrs={
            "headline_D": fits.attrs["headline_D"],
            "impacts_counted": fits.attrs["impacts_counted"],
            "attrited_fraction_definition": fits.attrs["attrited_fraction_definition"],
            "chipping_speed": chipping_speed,
            "fragmentation_speed": fragmentation_speed,
            "near_wall_distance": near_wall_distance,
            "runs": len(runs),
        },
    )


def _describe(name: str, fits: xr.Dataset) -> tuple[str, str]:
    if name in SWEEP_VARIABLES:
        return SWEEP_VARIABLES[name]
    if name in _FIT_PARAMETERS:
        model, parameter = _FIT_PARAMETERS[name]
        units = {"D": "s-1", "D_free": "s-1", "k": "s-1", "K": "s-m"}.get(parameter, "1")
        return units, f"{parameter} of the {model} model fitted to the whole bend"
    source = fits[name]
    return str(source.attrs.get("units", "1")), str(source.attrs.get("long_name", name))
