"""One Dataset of the realism stage: per contact choice, restitution and seed, every D
estimator, W' at the end, the impacts, the overlaps and the run's cost.

A contact choice is a label of the stage's rules (``kn<k_n>`` for linear springs of that normal
stiffness, ``hertz`` for the Hertz-Mindlin law, ``_own`` appended where the developed state was
made with the same contacts rather than the study's soft ones, carried over:
:mod:`attrition.bend.carry_over`). :func:`realism_summary` sums each choice up with the sweep's
own :func:`attrition.sweep.summary.sweep_summary` (so the estimators are the sweep's, one
function for both) and adds what changes with the contact: the deepest overlap of the bend, the
time step, the run's cost, the carried-over overlaps, and the seed mean, spread and ratio to the
paper's D of the headline estimators.
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from typing import Any, Final

import numpy as np
import xarray as xr

from attrition.bend.variants import paper_D
from attrition.io.netcdf import text_variable, variable
from attrition.io.settings import (
    BendFitSettings,
    DemSceneSettings,
    DemSettings,
    SettingsError,
    section,
)
from attrition.sweep.summary import sweep_summary

__all__ = ["HEADLINES", "RUN_ATTRIBUTES", "contact_of", "realism_summary"]

#: per-run attributes of the bend files kept: name -> (units, long_name)
RUN_ATTRIBUTES: Final = {
    "largest_overlap": ("1", "deepest overlap of the bend, in radii of the smaller particle"),
    "smallest_time_step": ("s", "shortest DEM time step of the bend"),
    "wall_seconds": ("s", "wall-clock seconds of the bend run"),
    "carried_over_largest_overlap_before": (
        "1",
        "deepest overlap of the developed state under its own springs, radii (NaN: not "
        "carried over)",
    ),
    "carried_over_largest_overlap_after": (
        "1",
        "deepest overlap of the developed state carried over to the bend's contacts, radii",
    ),
}

#: the estimators given a seed mean, spread and ratio to the paper's D
HEADLINES: Final = ("D_rise", "D_short_time", "D", "final_attrited_fraction")


def contact_of(bend: xr.Dataset) -> dict[str, Any]:
    """The contact law of a bend file: law, k_n (N/m; NaN for the Hertz law), and the modulus
    (Pa; NaN for the linear law), from its config attribute."""
    config = json.loads(bend.attrs["config"])
    try:
        dem = section(config, "dem", DemSettings, source="the bend's config")
    except SettingsError:  # written before the contact law was recorded: the paper's springs
        dem = DemSettings(scene=section(config, "dem", DemSceneSettings, source="the bend's"))
    hertz = dem.contact is not None and dem.contact.law == "hertz"
    young = math.nan
    if hertz:
        from attrition.dem.scene import ContactLaw

        young = ContactLaw.from_settings(dem).material.young_modulus
    return {
        "law": "hertz" if hertz else "linear",
        "stiffness_normal": math.nan if hertz else float(dem.scene.stiffness_normal),
        "young_modulus": young,
    }


def realism_summary(
    runs: Sequence[xr.Dataset],
    developed: Sequence[xr.Dataset],
    contacts: Sequence[str],
    fit: BendFitSettings,
    **measures: float,
) -> xr.Dataset:
    """The realism Dataset (module docstring) of the bend ``runs``, the ``developed`` state each
    started from and each run's contact choice ``contacts`` (same order); ``fit`` and
    ``measures`` are :func:`attrition.sweep.summary.sweep_summary`'s."""
    if not (len(runs) == len(developed) == len(contacts)) or not runs:
        raise ValueError(
            f"{len(runs)} bend runs, {len(developed)} developed states and {len(contacts)} "
            "contact choices: give one of each per run, in the same order"
        )
    choices = list(dict.fromkeys(contacts))
    parts = []
    described = []
    for choice in choices:
        chosen = [i for i, c in enumerate(contacts) if c == choice]
        part = sweep_summary([runs[i] for i in chosen], [developed[i] for i in chosen], fit,
                             **measures)  # fmt: skip
        if part.sizes["velocity"] != 1:
            raise ValueError(f"the runs of contact {choice!r} are at more than one gas velocity")
        part = part.isel(velocity=0)
        extra = {name: np.full((part.sizes["restitution"], part.sizes["seed"]), np.nan)
                 for name in RUN_ATTRIBUTES}  # fmt: skip
        laws = set()
        for i in chosen:
            run = runs[i]
            k = int(np.argmin(np.abs(part.restitution.values - float(run.attrs["restitution"]))))
            s = int(np.flatnonzero(part.seed.values == int(run.attrs["seed"]))[0])
            for name in RUN_ATTRIBUTES:
                extra[name][k, s] = float(run.attrs.get(name, math.nan))
            laws.add(tuple(sorted(contact_of(run).items())))
        if len(laws) != 1:
            raise ValueError(f"the runs of contact {choice!r} do not share one contact law")
        described.append(dict(next(iter(laws))))
        for name, (units, long_name) in RUN_ATTRIBUTES.items():
            part[name] = variable(("restitution", "seed"), extra[name], units, long_name)
        parts.append(part)
    ds = xr.concat(parts, dim="contact", join="outer", combine_attrs="override")
    ds = ds.assign_coords(
        contact=text_variable("contact", choices, "contact choice: kn<k_n in N/m> or hertz; "
                              "_own: developed with it too (else the study's state carried over)"),
        law=text_variable("contact", [d["law"] for d in described], "contact law"),
        stiffness_normal=variable("contact", [d["stiffness_normal"] for d in described], "N m-1",
                                  "linear normal stiffness k_n (NaN: Hertz)"),
        young_modulus=variable("contact", [d["young_modulus"] for d in described], "Pa",
                               "Young's modulus of the Hertz law, as lowered (NaN: linear)"),
        own_development=variable("contact", [c.endswith("_own") for c in choices], "1",
                                 "1: developed with the same contacts"),
    )  # fmt: skip
    paper = np.array([paper_D(float(e)) for e in ds.restitution.values])
    ds["paper_D"] = variable("restitution", paper, "s-1", "D of the paper's Fig. 3")
    for name in HEADLINES:
        values = ds[name]
        units = str(values.attrs.get("units", "1"))
        ds[f"{name}_mean"] = variable(
            ("contact", "restitution"), values.mean("seed").values, units,
            f"seed mean of {name}",
        )  # fmt: skip
        ds[f"{name}_std"] = variable(
            ("contact", "restitution"), values.std("seed", ddof=1).values, units,
            f"seed standard deviation of {name}",
        )  # fmt: skip
        if name != "final_attrited_fraction":
            ds[f"{name}_over_paper"] = variable(
                ("contact", "restitution"), (values.mean("seed") / ds.paper_D).values, "1",
                f"seed mean of {name} over the paper's D",
            )  # fmt: skip
    ds.attrs["runs"] = len(runs)
    return ds
