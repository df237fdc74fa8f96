"""Benchmark of the coupled CFD-DEM (a measurement, not a test): cost and error.

* cost: wall seconds per simulated second of the paper's scene, split into particles (DEM),
  gas and coupling (porosity, reaction, drag), on 1 and 2 Numba threads (the DEM's per-particle
  pass is the only multi-threaded part; the gas solve is serial NumPy/SciPy);
* error: the mean slip velocity and mean pressure gradient over the same simulated window from
  the same initial state, for coarser gas grids and longer coupling intervals, against the
  finest configuration (the reference), beside each one's run time.
"""

from __future__ import annotations

import copy
import time
from collections.abc import Sequence
from typing import Any

import numba
import numpy as np
import xarray as xr

from attrition.conveying import cfd_dem
from attrition.conveying import development as conveying

__all__ = ["coupled_benchmark"]


def _run(config: dict[str, Any], *, seed: int, duration: float, threads: int) -> dict[str, float]:
    scene = conveying.coupled_scene(config, restitution=0.3)
    state = conveying.initial_state(config, scene, seed=seed)
    warm = cfd_dem.advance(state, scene, n_steps=scene.interval, parallel=threads > 1)
    numba.set_num_threads(threads)
    timers: dict[str, float] = {}
    steps = scene.interval * max(1, round(duration / scene.gas_time_step))
    slip, gradient = [], []
    start = time.perf_counter()
    state = warm
    for _ in range(steps // scene.interval):
        state = cfd_dem.advance(
            state, scene, n_steps=scene.interval, timers=timers, parallel=threads > 1
        )
        row = conveying.flow_diagnostics(scene, state)
        slip.append(row["slip_velocity"])
        gradient.append(row["pressure_gradient"])
    wall = time.perf_counter() - start
    simulated = steps * scene.particles.time_step
    return {
        "wall_per_simulated_second": wall / simulated,
        "particles": timers.get("particles", 0.0) / simulated,
        "gas": timers.get("gas", 0.0) / simulated,
        "coupling": timers.get("coupling", 0.0) / simulated,
        "slip_velocity": float(np.mean(slip)),
        "pressure_gradient": float(np.mean(gradient)),
    }


def coupled_benchmark(
    config: dict[str, Any],
    *,
    seed: int,
    cost_duration: float,
    threads: Sequence[int],
    error_duration: float,
    grids: Sequence[Sequence[int]],
    intervals: Sequence[int],
) -> xr.Dataset:
    """Cost split per thread count, and error against the finest grid and shortest interval.

    ``grids`` are (cells_across, axial_cells) pairs; the first grid and first interval in the
    lists are the reference (finest); every grid runs at the first interval and every interval
    on the configured grid.
    """
    available = numba.config.NUMBA_NUM_THREADS
    cost = [
        _run(config, seed=seed, duration=cost_duration, threads=min(n, available)) for n in threads
    ]
    numba.set_num_threads(1)

    cases = [(tuple(g), int(intervals[0])) for g in grids]
    configured = (config["gas"]["grid"]["cells_across"], config["gas"]["grid"]["axial_cells"])
    cases += [(configured, int(n)) for n in intervals[1:]]
    results = []
    for (across, axial), interval in cases:
        variant = copy.deepcopy(config)
        variant["gas"]["grid"].update(cells_across=int(across), axial_cells=int(axial))
        variant["gas"]["coupling"]["interval"] = interval
        results.append(_run(variant, seed=seed, duration=error_duration, threads=1))
    reference = results[0]

    def column(rows, key):
        return np.array([row[key] for row in rows])

    per_s = {"units": "s", "long_name": ""}
    cost_vars = {
        f"cost_{part}": (
            "threads",
            column(cost, key),
            {**per_s, "long_name": f"wall seconds per simulated second: {label}"},
        )
        for part, key, label in (
            ("total", "wall_per_simulated_second", "whole coupled step"),
            ("particles", "particles", "particles (DEM)"),
            ("gas", "gas", "gas solve"),
            ("coupling", "coupling", "coupling (porosity, reaction, drag)"),
        )
    }
    error_vars = {
        "case_run_time": (
            "case",
            column(results, "wall_per_simulated_second"),
            {**per_s, "long_name": "wall seconds per simulated second"},
        ),
        "slip_velocity": (
            "case",
            column(results, "slip_velocity"),
            {"units": "m s-1", "long_name": "mean slip velocity over the window"},
        ),
        "pressure_gradient": (
            "case",
            column(results, "pressure_gradient"),
            {"units": "Pa m-1", "long_name": "mean pressure gradient over the window"},
        ),
        "slip_velocity_error": (
            "case",
            np.abs(column(results, "slip_velocity") / reference["slip_velocity"] - 1),
            {"units": "1", "long_name": "relative error of the slip velocity (vs case 0)"},
        ),
        "pressure_gradient_error": (
            "case",
            np.abs(column(results, "pressure_gradient") / reference["pressure_gradient"] - 1),
            {"units": "1", "long_name": "relative error of the pressure gradient (vs case 0)"},
        ),
    }
    return xr.Dataset(
        {**cost_vars, **error_vars},
        coords={
            "threads": (
                "threads",
                np.array([min(n, available) for n in threads]),
                {"units": "1", "long_name": "Numba threads"},
            ),
            "case": ("case", np.arange(len(cases)), {"units": "1", "long_name": "case"}),
            "cells_across": (
                "case",
                np.array([c[0][0] for c in cases]),
                {"units": "1", "long_name": "gas cells across the pipe"},
            ),
            "axial_cells": (
                "case",
                np.array([c[0][1] for c in cases]),
                {"units": "1", "long_name": "gas cells along the pipe"},
            ),
            "coupling_interval": (
                "case",
                np.array([c[1] for c in cases]),
                {"units": "1", "long_name": "DEM steps per gas step"},
            ),
        },
        attrs={
            "cost_duration": cost_duration,
            "error_duration": error_duration,
            "comment": "case 0 (finest grid, shortest interval) is the reference; errors are "
            "relative to it over the same window from the same initial state",
        },
    )
