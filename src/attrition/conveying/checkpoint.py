"""A coupled CFD-DEM state as netCDF variables: everything needed to continue a run exactly.

:func:`coupled_state_dataset` stores the particle state (every array of
:class:`attrition.dem.state.ParticleState`, including the neighbour list and the tangential
spring histories of every contact), the gas state (:mod:`attrition.gas.io`) and the drag held on
the particles, under names prefixed ``state_``. :func:`coupled_state_from_dataset` reads them
back; all fields are float64 or integers and round-trip bit for bit, so a run continued from a
file takes exactly the steps it would have taken without stopping.

:func:`checkpoint_identity` is what a development's checkpoint carries to say what made it (the
SHA-256 of the settings that shape the run, the seed, the package version) and
:func:`resumable_checkpoint` the one door a checkpoint comes back through: a checkpoint that
cannot be read, was made by other settings, another seed or another version of the package, or
runs past the end of the run now asked for is set aside (renamed ``<name>.stale``, not deleted)
with a one-line message naming it, and the run starts afresh.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
import xarray as xr

from attrition.conveying.cfd_dem import CoupledState
from attrition.dem.state import state_arrays, state_from_arrays
from attrition.gas.grid import PipeGrid
from attrition.gas.io import gas_state_dataset, gas_state_from_dataset
from attrition.io.errors import InputError
from attrition.io.netcdf import package_version, read_dataset, variable

__all__ = [
    "checkpoint_identity",
    "coupled_state_dataset",
    "coupled_state_from_dataset",
    "resumable_checkpoint",
    "set_aside",
]

PREFIX = "state_"

_UNITS = {
    "position": ("m", "particle centre"),
    "velocity": ("m s-1", "particle velocity"),
    "angular_velocity": ("rad s-1", "particle angular velocity"),
    "acceleration": ("m s-2", "particle acceleration at the last step"),
    "acceleration_prev": ("m s-2", "particle acceleration one step earlier"),
    "angular_acceleration": ("rad s-2", "particle angular acceleration at the last step"),
    "angular_acceleration_prev": ("rad s-2", "particle angular acceleration one step earlier"),
    "radius": ("m", "particle radius"),
    "mass": ("kg", "particle mass"),
    "inertia": ("kg m2", "particle moment of inertia"),
    "wall_history": ("m", "tangential spring against the pipe, bottom and top walls"),
    "wall_touch": ("1", "1 while touching the pipe, bottom, top wall"),
    "ids": ("1", "identity of each particle (its index at insertion)"),
    "nl_offsets": ("1", "neighbour list: first pair of each particle"),
    "nl_index": ("1", "neighbour list: partner of each listed pair"),
    "nl_bookkeeping": ("1", "neighbour list bookkeeping (SI units, see attrition.dem.state)"),
    "nl_rebuilds": ("1", "neighbour list builds so far"),
    "nl_pair_history": ("m", "tangential spring of each listed pair"),
    "nl_pair_touch": ("1", "1 while the listed pair is in contact"),
    "time": ("s", "simulated time of the particle state"),
    "step": ("1", "DEM steps taken"),
    "checkpoint_version": ("1", "version of the particle checkpoint layout"),
    "drag": ("N", "Di Felice drag held on each particle until the next gas step"),
}

_DIMS = {
    "position": ("particle", "xyz"),
    "velocity": ("particle", "xyz"),
    "angular_velocity": ("particle", "xyz"),
    "acceleration": ("particle", "xyz"),
    "acceleration_prev": ("particle", "xyz"),
    "angular_acceleration": ("particle", "xyz"),
    "angular_acceleration_prev": ("particle", "xyz"),
    "drag": ("particle", "xyz"),
    "radius": ("particle",),
    "mass": ("particle",),
    "inertia": ("particle",),
    "wall_history": ("particle", "wall", "xyz"),
    "wall_touch": ("particle", "wall"),
    "ids": ("particle",),
    "nl_offsets": ("particle_boundary",),
    "nl_index": ("pair",),
    "nl_pair_history": ("pair", "xyz"),
    "nl_pair_touch": ("pair",),
    "nl_bookkeeping": ("bookkeeping",),
}


def coupled_state_dataset(state: CoupledState, grid: PipeGrid | None) -> xr.Dataset:
    """The coupled state as a Dataset (``state_*`` particle variables, ``gas_*`` gas ones)."""
    flat = state_arrays(state.particles)
    flat["drag"] = np.asarray(state.drag, dtype=np.float64)
    variables = {}
    unknown = sorted(set(flat) - set(_UNITS))
    if unknown:
        raise ValueError(f"particle state arrays without units here: {', '.join(unknown)}")
    for name, value in flat.items():
        units, long_name = _UNITS[name]
        variables[PREFIX + name] = variable(_DIMS.get(name, ()), value, units, long_name)
    ds = xr.Dataset(variables)
    if state.gas is not None and grid is not None:
        ds = ds.merge(gas_state_dataset(grid, state.gas))
    return ds


def coupled_state_from_dataset(ds: xr.Dataset) -> CoupledState:
    """The :class:`CoupledState` held by a dataset written from :func:`coupled_state_dataset`."""
    names = [str(v) for v in ds.data_vars if str(v).startswith(PREFIX)]
    if not names:
        raise ValueError("dataset holds no coupled state (no state_* variables)")
    flat = {name[len(PREFIX) :]: np.asarray(ds[name].values) for name in names}
    drag = np.array(flat.pop("drag"), dtype=np.float64)
    particles = state_from_arrays(flat)
    gas = gas_state_from_dataset(ds) if "gas_u_z" in ds else None
    return CoupledState(particles, gas, drag)


def checkpoint_identity(digest: str, seed: int) -> dict[str, str | int]:
    """The attributes by which a checkpoint says what made it: ``run_identity_sha256`` (the
    SHA-256 of the settings that shape the run, :func:`attrition.conveying.development.
    run_identity`), ``checkpoint_seed`` and ``checkpoint_package_version``."""
    return {
        "run_identity_sha256": digest,
        "checkpoint_seed": int(seed),
        "checkpoint_package_version": package_version(),
    }


def set_aside(path: str | Path, why: str, say: Callable[[str], None]) -> Path:
    """Rename ``path`` to ``<path>.stale`` (replacing an older one) and say so in one line."""
    source = Path(path)
    stale = source.with_name(source.name + ".stale")
    source.replace(stale)
    say(f"checkpoint {source} set aside as {stale.name} ({why}); starting afresh")
    return stale


def resumable_checkpoint(
    path: str | Path,
    identity: dict[str, str | int],
    *,
    records: int,
    end_time: float,
    say: Callable[[str], None],
) -> xr.Dataset | None:
    """The checkpoint at ``path`` if it continues the run of ``identity``
    (:func:`checkpoint_identity`) and holds at most the run's ``records`` records (times,
    the start included), the last of which is at ``end_time`` (s); None where there is none, and
    where it cannot be read or belongs to another run it is set aside (:func:`set_aside`)."""
    source = Path(path)
    if not source.is_file():
        return None
    try:
        saved = read_dataset(source)
        held, reached = saved.sizes["time"], float(saved.time.values[-1])
    except (InputError, OSError, AttributeError, IndexError, KeyError) as exc:
        set_aside(source, f"unreadable: {(str(exc) or type(exc).__name__).splitlines()[0]}", say)
        return None
    for key, wanted in identity.items():
        found = saved.attrs.get(key)
        if str(found) != str(wanted):
            what = {"run_identity_sha256": "made with other settings"}.get(key, key)
            set_aside(source, f"{what}: {found} here, {wanted} for this run", say)
            return None
    if held > records:
        set_aside(
            source, f"it reaches t = {reached:g} s, past this run's end at {end_time:g} s", say
        )
        return None
    return saved
