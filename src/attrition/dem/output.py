"""DEM results (Eqs. 4-9) as self-describing xarray Datasets (written with
:func:`attrition.io.netcdf.write_dataset`).

* :func:`diagnostics_dataset`: whole-system quantities over ``time``.
* :func:`snapshots_dataset`: particle positions, velocities, angular velocities and radii over
  ``(time, particle)``, subsampled as :func:`attrition.dem.engine.run` recorded them; the
  particle axis is the particle id (``ParticleState.ids``), whatever the arrays' order.
* :func:`impacts_dataset`: the impacts of an :class:`~attrition.dem.ImpactLog`.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from attrition.dem.impacts import ImpactLog
from attrition.dem.recording import RunRecord
from attrition.io.netcdf import variable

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


def _time(times) -> xr.Variable:
    return variable("time", np.array(times), "s", "simulated time", axis="T")


def diagnostics_dataset(record: RunRecord) -> xr.Dataset:
    data = {
        name: variable("time", np.array([d[name] for d in record.diagnostics]), units, long_name)
        for name, (units, long_name) in _DIAGNOSTICS.items()
    }
    ds = xr.Dataset(data, coords={"time": _time(record.times)})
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
            "position": variable(vec, stack["position"], "m", "particle centre"),
            "velocity": variable(vec, stack["velocity"], "m s-1", "velocity"),
            "angular_velocity": variable(
                vec, stack["angular_velocity"], "rad s-1", "angular velocity"
            ),
            "radius": variable(("time", "particle"), stack["radius"], "m", "particle radius"),
        },
        coords={
            "time": _time(record.snapshot_times),
            "particle": variable("particle", ids, "1", "particle id"),
            "component": ("component", ["x", "y", "z"]),
        },
    )


def impacts_dataset(log: ImpactLog) -> xr.Dataset:
    a = log.arrays()
    return xr.Dataset(
        {
            "time": variable("impact", a["time"], "s", "time of first contact"),
            "particle": variable("impact", a["particle"], "1", "particle index"),
            "wall": variable(
                "impact",
                a["wall"].astype(np.int32),
                "1",
                "struck: 0 pipe, 1 bottom, 2 top, 3 a particle",
            ),
            "partner": variable(
                "impact", a["partner"], "1", "index of the particle struck (-1: a wall)"
            ),
            "speed": variable(
                "impact", a["speed"], "m s-1", "normal approach speed at first contact"
            ),
        },
    )
