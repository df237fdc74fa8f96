"""The developed state at the bend's door: a file of ``attrition develop`` whose scene and gas
are those the bend's settings describe.

:func:`read_developed` reads the file (:func:`attrition.io.netcdf.read_dataset`), refuses one of
another kind by name (a literature fit file is not a developed state) and compares the
``dem.scene`` and ``gas`` settings recorded in it (its ``config`` attribute) with the bend's own,
refusing a mismatch with every differing key and both values
(:class:`DevelopedStateError`). The gas benchmark's settings are left out on both sides: they
shape no run; so are the contact springs, which a bend may change on purpose
(:data:`CONTACT_KEYS`).
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path
from typing import Any

import xarray as xr

from attrition.io.errors import InputError, shown
from attrition.io.inspect import kind
from attrition.io.netcdf import config_json, parameters, read_dataset
from attrition.io.settings import DemSceneSettings, GasSettings

__all__ = ["CONTACT_KEYS", "DevelopedStateError", "read_developed", "scene_differences"]


class DevelopedStateError(InputError):
    """A file given as a developed state is not one, or not of the bend's scene."""


def _flat(data: Any, prefix: str) -> dict[str, Any]:
    if isinstance(data, dict):
        out: dict[str, Any] = {}
        for key, value in data.items():
            out.update(_flat(value, f"{prefix}.{key}"))
        return out
    return {prefix: data}


CONTACT_KEYS = (
    "dem.scene.stiffness_normal",
    "dem.scene.stiffness_tangential",
    "dem.scene.tangential_damping_ratio",
)
"""The keys of the contact springs, which a bend may change on purpose: a state developed with
the paper's soft springs bent with stiffer ones (or with the Hertz law, which is not a
``dem.scene`` key), its contacts carried over (:mod:`attrition.bend.carry_over`)."""


def scene_differences(
    recorded: dict[str, Any], scene: DemSceneSettings, gas: GasSettings
) -> list[tuple[str, Any, Any]]:
    """(dotted key, recorded value, the bend's value) of every ``dem.scene`` and ``gas`` key on
    which a developed file's recorded ``config`` and the bend's settings differ, the contact
    springs (:data:`CONTACT_KEYS`) aside."""
    own = json.loads(
        config_json({"dem": {"scene": scene}, "gas": dataclasses.replace(gas, benchmark=None)})
    )
    theirs = {
        "dem": {"scene": (recorded.get("dem") or {}).get("scene") or {}},
        "gas": {k: v for k, v in (recorded.get("gas") or {}).items() if k != "benchmark"},
    }
    mine, found = _flat(own, ""), _flat(theirs, "")
    keys = sorted(set(mine) | set(found))
    return [
        (k[1:], found.get(k), mine.get(k))
        for k in keys
        if found.get(k) != mine.get(k) and k[1:] not in CONTACT_KEYS
    ]


def read_developed(path: str | Path, scene: DemSceneSettings, gas: GasSettings) -> xr.Dataset:
    """The developed state in ``path`` (a file of ``attrition develop``), checked against the
    bend's ``scene`` (``dem.scene``) and ``gas`` settings: a file of another kind, or of another
    scene or gas, raises :class:`DevelopedStateError` naming the file (and the keys, with the
    file's value and the settings')."""
    source = Path(path)
    ds = read_dataset(source)
    if "state_position" not in ds or "restitution" not in ds.attrs:
        what = kind(ds)
        article = "an" if what[0] in "aeiou" else "a"
        raise DevelopedStateError(
            f"{source} is {article} {what} file, not a developed state (a file of "
            "`attrition develop`)"
        )
    recorded = parameters(ds)
    if "dem" not in recorded or "gas" not in recorded:
        raise DevelopedStateError(
            f"{source}: its config attribute does not record the dem.scene and gas it was "
            "developed with, so the bend cannot check them"
        )
    differences = scene_differences(recorded, scene, gas)
    if differences:
        listed = "; ".join(
            f"{key} = {shown(theirs)} there, {shown(mine)} in the bend's settings"
            for key, theirs, mine in differences
        )
        raise DevelopedStateError(
            f"{source} was developed with another scene than the bend's settings describe: {listed}"
        )
    return ds
