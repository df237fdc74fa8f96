"""Run records become self-describing netCDF: diagnostics over time, snapshots over (time,
particle), impacts; long runs report progress."""

import numpy as np
from dem_helpers import RHO, D, frictional_pipe

from attrition.dem import ImpactLog, insert_particles, run
from attrition.dem.output import diagnostics_dataset, impacts_dataset, snapshots_dataset
from attrition.io.netcdf import read_dataset, write_dataset


def test_run_writes_diagnostics_snapshots_and_impacts(tmp_path, pipe_state):
    scene, state = pipe_state
    lines = []
    log = ImpactLog()
    record = run(
        state, scene, n_steps=600, record_every=100, snapshot_every=300, impacts=log,
        progress=lines.append, progress_seconds=0.0,
    )  # fmt: skip
    diag = diagnostics_dataset(record)
    snaps = snapshots_dataset(record)
    hits = impacts_dataset(log)
    assert diag.sizes["time"] == 7 and snaps.sizes["time"] == 3
    assert snaps.sizes["particle"] == state.n_particles
    np.testing.assert_array_equal(snaps.position.isel(time=-1).values, state.position)
    assert float(diag.kinetic_energy[0]) > 0 and float(diag.solids_velocity_z[0]) > 1.0
    for name, ds in (("diag", diag), ("snaps", snaps), ("hits", hits)):
        path = write_dataset(ds, tmp_path / f"{name}.nc", title=name, equations=("Eqs. 4-9",))
        back = read_dataset(path)
        assert set(back.data_vars) == set(ds.data_vars)
    assert lines and "particle-steps/s" in lines[-1] and "s left" in lines[-1]


def test_granular_temperature_of_a_uniform_spread():
    scene = frictional_pipe(length=1.0, pipe_diameter=0.04)
    state = insert_particles(
        scene, n_particles=3000, diameter=D, density=RHO, seed=2,
        velocity_mean=(0.0, 0.0, 10.0), velocity_spread=(1.0, 1.0, 1.0),
    )  # fmt: skip
    from attrition.dem import diagnostics

    d = diagnostics(state, scene)
    # U(-1, 1) per component has variance 1/3
    assert abs(d["granular_temperature"] - 1.0 / 3.0) < 0.02
    assert abs(d["solids_velocity_z"] - 10.0) < 0.05
