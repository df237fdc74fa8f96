"""DEM results as self-describing xarray Datasets (written with attrition.netcdf.write_dataset).

* :func:`diagnostics_dataset`: whole-system quantities over ``time``.
* :func:`snapshots_dataset`: particle positions, velocities, angular velocities and radii over
  ``(time, particle)``, subsampled as :func:`attrition.dem.engine.run` recorded them; the
  particle axis is the particle id (``ParticleState.ids``), whatever the arrays' order.
* :func:`impacts_dataset`: the impacts of an :class:`~attrition.dem.ImpactLog`.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from attrition.dem.engine import ImpactLog, RunRecord

__all__ = ["diagnostics_dataset", "impacts_dataset", "snapshots_dataset"]

_DIAGNOSTICS = {
    "kinetic_energy": ("J", "translational kinetic energy of all particles"),
    "rotational_energy": ("J", "rotational kinetic energy of all particles"),
    "elastic_energy": ("J", "energy stored in the contact springs"),
    "gravitational_energy": ("J", "gravitational potential energy, -sum m g.x"),
    "granular_temperature": ("m2 s-2", "granular temperature <|v - <v>|^2>/3"),
    "solids_velocity_x": ("m s-1", "mass-weighted mean particle velocity, x"),
    "solids_velocity_y": ("m s-1", "mass-weighted mean particle velocity, y"),
    "solids_velocity_z": ("m s-1", "mass-weighted mean particle velocity, z (pipe axis)"),
    "pair_contacts": ("1", "particle-particle contacts"),
    "wall_contacts": ("1", "particle-wall contacts"),
    "momentum_x": ("kg m s-1", "total momentum, x"),
    "momentum_y": ("kg m s-1", "total momentum, y"),
    "momentum_z": ("kg m s-1", "total momentum, z"),
}

_TIME = {"units": "s", "long_name": "simulated time", "axis": "T"}


def diagnostics_dataset(record: RunRecord) -> xr.Dataset:
    data = {
        name: ("time", np.array([d[name] for d in record.diagnostics]),
               {"units": units, "long_name": long_name})
        for name, (units, long_name) in _DIAGNOSTICS.items()
    }  # fmt: skip
    ds = xr.Dataset(data, coords={"time": ("time", np.array(record.times), _TIME)})
    ds.attrs["wall_seconds"] = record.wall_seconds
    ds.attrs["particle_steps"] = record.particle_steps
    return ds


def snapshots_dataset(record: RunRecord) -> xr.Dataset:
    if not record.snapshots:
        raise ValueError("the run recorded no snapshots (snapshot_every was None)")
    ids = record.snapshots[0]["id"]
    if any(not np.array_equal(s["id"], ids) for s in record.snapshots):
        raise ValueError("particles were removed during the run; snapshots hold different ones")
    stack = {k: np.stack([s[k] for s in record.snapshots]) for k in record.snapshots[0]}
    vec = ("time", "particle", "component")
    return xr.Dataset(
        {
            "position": (vec, stack["position"], {"units": "m", "long_name": "particle centre"}),
            "velocity": (vec, stack["velocity"], {"units": "m s-1", "long_name": "velocity"}),
            "angular_velocity": (
                vec,
                stack["angular_velocity"],
                {"units": "rad s-1", "long_name": "angular velocity"},
            ),
            "radius": (
                ("time", "particle"),
                stack["radius"],
                {"units": "m", "long_name": "particle radius"},
            ),
        },
        coords={
            "time": ("time", np.array(record.snapshot_times), _TIME),
            "particle": ("particle", ids, {"units": "1", "long_name": "particle id"}),
            "component": ("component", ["x", "y", "z"]),
        },
    )


def impacts_dataset(log: ImpactLog) -> xr.Dataset:
    a = log.arrays()
    return xr.Dataset(
        {
            "time": ("impact", a["time"], {"units": "s", "long_name": "time of first contact"}),
            "particle": ("impact", a["particle"], {"units": "1", "long_name": "particle index"}),
            "wall": (
                "impact",
                a["wall"].astype(np.int32),
                {"units": "1", "long_name": "struck: 0 pipe, 1 bottom, 2 top, 3 a particle"},
            ),
            "partner": (
                "impact",
                a["partner"],
                {"units": "1", "long_name": "index of the particle struck (-1: a wall)"},
            ),
            "speed": (
                "impact",
                a["speed"],
                {"units": "m s-1", "long_name": "normal approach speed at first contact"},
            ),
        },
    )
