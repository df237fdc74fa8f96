"""``python killed_run.py WHERE N <attrition verb arguments>``: the verb, SIGKILLed at the N-th
``WHERE``: ``write`` (midway through writing a netCDF file: the temporary file half written),
``advance`` (inside a coupled CFD-DEM advance, between records) or ``chunk`` (inside a bend
chunk). For the kill test (test_killed_runs_resume.py)."""

import os
import signal
import sys

import xarray as xr

import attrition.bend.run as bend_run
from attrition.cli import main
from attrition.conveying import cfd_dem, development

where, at, argv = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
calls = 0


def dies(real, midway=None):
    def wrapper(*args, **kwargs):
        global calls
        calls += 1
        if calls == at:
            if midway is not None:
                midway(*args, **kwargs)
            os.kill(os.getpid(), signal.SIGKILL)
        return real(*args, **kwargs)

    return wrapper


def half_written(ds, path, *args, **kwargs):
    with open(path, "wb") as handle:  # what a write killed midway leaves
        handle.write(b"\x89HDF\r\n\x1a\n" + b"\0" * 100)


if where == "write":
    xr.Dataset.to_netcdf = dies(xr.Dataset.to_netcdf, half_written)
elif where == "advance":
    development.cfd_dem.advance = dies(cfd_dem.advance)
elif where == "chunk":
    bend_run.bend_chunk = dies(bend_run.bend_chunk)
sys.exit(main(argv))
