"""The gas state as netCDF variables, for checkpoints that continue a run exactly.

:func:`gas_state_dataset` writes every field of :class:`attrition.gas.solver.GasState` (the
three staggered velocity components, the periodic pressure, the porosity, the mean pressure
gradient, the time and the step count) with ``units`` and ``long_name``, under names prefixed
``gas_`` (and dimensions ``gas_x, gas_y, gas_z`` of cell centres, ``gas_x_face`` ... of faces)
so that they merge with the particles' variables in one file. :func:`gas_state_from_dataset`
reads them back; the float64 fields round-trip bit for bit, and a gas step from the restored
state equals the step from the original (nothing else is carried between steps).
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from attrition.gas.grid import PipeGrid
from attrition.gas.state import GasState
from attrition.io.netcdf import variable

__all__ = ["gas_state_dataset", "gas_state_from_dataset"]


def gas_state_dataset(grid: PipeGrid, state: GasState) -> xr.Dataset:
    """The gas state as a Dataset of ``gas_*`` variables (SI units)."""
    x_face = -grid.radius - grid.h + np.arange(grid.nx + 1) * grid.h
    z_face = np.arange(grid.nz) * grid.hz

    def coord(name: str, values: np.ndarray, axis: str, long_name: str) -> xr.Variable:
        return variable(name, values, "m", long_name, axis=axis)

    coords = {
        "gas_x": coord("gas_x", grid.x, "X", "x of gas cell centres"),
        "gas_y": coord("gas_y", grid.y, "Y", "y of gas cell centres"),
        "gas_z": coord("gas_z", grid.z, "Z", "z (pipe axis) of gas cell centres"),
        "gas_x_face": coord("gas_x_face", x_face, "X", "x of gas cell faces normal to x"),
        "gas_y_face": coord("gas_y_face", x_face.copy(), "Y", "y of gas cell faces normal to y"),
        "gas_z_face": coord("gas_z_face", z_face, "Z", "z of gas cell faces normal to z"),
    }
    cells = ("gas_x", "gas_y", "gas_z")
    data = {
        "gas_u_x": variable(
            ("gas_x_face", "gas_y", "gas_z"), state.u_x, "m s-1", "gas velocity, x"
        ),
        "gas_u_y": variable(
            ("gas_x", "gas_y_face", "gas_z"), state.u_y, "m s-1", "gas velocity, y"
        ),
        "gas_u_z": variable(
            ("gas_x", "gas_y", "gas_z_face"), state.u_z, "m s-1", "gas velocity, z"
        ),
        "gas_pressure": variable(cells, state.pressure, "Pa", "periodic part of the gas pressure"),
        "gas_porosity": variable(cells, state.porosity, "1", "porosity of the gas cells"),
        "gas_pressure_gradient": variable((), state.pressure_gradient, "Pa m-1", "mean -dP/dz"),
        "gas_time": variable((), state.time, "s", "time of the gas state"),
        "gas_steps": variable((), np.int64(state.steps), "1", "gas steps taken"),
        "gas_fluid": variable(
            ("gas_x", "gas_y"),
            grid.cell_fluid.astype(np.int8),
            "1",
            "1 where the gas cell centre is inside the pipe",
        ),
    }
    return xr.Dataset(data, coords=coords)


def gas_state_from_dataset(ds: xr.Dataset) -> GasState:
    """The :class:`GasState` held by the ``gas_*`` variables of ``ds``."""
    missing = [
        name
        for name in ("gas_u_x", "gas_u_y", "gas_u_z", "gas_pressure", "gas_porosity")
        if name not in ds
    ]
    if missing:
        raise ValueError(f"dataset lacks the gas variables {', '.join(missing)}")
    return GasState(
        u_x=np.array(ds["gas_u_x"].values, dtype=np.float64),
        u_y=np.array(ds["gas_u_y"].values, dtype=np.float64),
        u_z=np.array(ds["gas_u_z"].values, dtype=np.float64),
        pressure=np.array(ds["gas_pressure"].values, dtype=np.float64),
        porosity=np.array(ds["gas_porosity"].values, dtype=np.float64),
        pressure_gradient=float(ds["gas_pressure_gradient"].values),
        time=float(ds["gas_time"].values),
        steps=int(ds["gas_steps"].values),
    )
