"""Benchmark of the coupled CFD-DEM (a measurement, not a test): cost and error.

* cost: wall seconds per simulated second of the paper's scene, split into particles (DEM),
  gas and coupling (porosity, reaction, drag), on 1 and 2 Numba threads (asked for: the DEM's
  per-particle pass takes them only where they pay,
  :data:`attrition.conveying.cfd_dem.PARALLEL_MIN_PARTICLES`; ``particle_pass_threads`` says
  how many it used);
* error: the mean slip velocity and mean pressure gradient over the same simulated window from
  the same initial state, for coarser gas grids and longer coupling intervals, against the
  finest configuration (the reference), beside each one's run time.

The scene is the ``dem.scene`` and ``gas`` settings' (Eqs. 4-16), the cases the
``conveying.benchmark`` settings' (:class:`attrition.io.settings.ConveyingBenchmarkSettings`).
"""

from __future__ import annotations

import dataclasses
import time

import numba
import numpy as np
import xarray as xr

from attrition.conveying import cfd_dem
from attrition.conveying.development import coupled_scene, flow_diagnostics, initial_state
from attrition.io.netcdf import variable
from attrition.io.settings import ConveyingBenchmarkSettings, DemSceneSettings, GasSettings

__all__ = ["coupled_benchmark"]

RESTITUTION = 0.3
"""Coefficient of restitution of both contacts in every benchmark run (the paper's middle case)."""


def _run(
    scene_settings: DemSceneSettings,
    gas: GasSettings,
    *,
    seed: int,
    duration: float,
    threads: int,
) -> dict[str, float]:
    scene = coupled_scene(scene_settings, gas, restitution=RESTITUTION)
    state = initial_state(scene_settings, scene, seed=seed)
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
        row = flow_diagnostics(scene, state)
        slip.append(row["slip_velocity"])
        gradient.append(row["pressure_gradient"])
    wall = time.perf_counter() - start
    simulated = steps * scene.particles.time_step
    threaded = cfd_dem.threaded(state.particles.n_particles, threads > 1)
    return {
        "particle_pass_threads": threads if threaded else 1,
        "wall_per_simulated_second": wall / simulated,
        "particles": timers.get("particles", 0.0) / simulated,
        "gas": timers.get("gas", 0.0) / simulated,
        "coupling": timers.get("coupling", 0.0) / simulated,
        "slip_velocity": float(np.mean(slip)),
        "pressure_gradient": float(np.mean(gradient)),
    }


def _variant(gas: GasSettings, across: int, axial: int, interval: int) -> GasSettings:
    """``gas`` on another grid and coupling interval."""
    return dataclasses.replace(
        gas,
        grid=dataclasses.replace(gas.grid, cells_across=int(across), axial_cells=int(axial)),
        coupling=dataclasses.replace(gas.coupling, interval=int(interval)),
    )


def coupled_benchmark(
    scene: DemSceneSettings, gas: GasSettings, settings: ConveyingBenchmarkSettings
) -> xr.Dataset:
    """Cost split per thread count, and error against the finest grid and shortest interval.

    ``settings.grids`` are (cells_across, axial_cells) pairs; the first grid and first interval
    in the lists are the reference (finest); every grid runs at the first interval and every
    interval on the configured grid. Runs start from the insertion of ``settings.seed``.
    """
    seed = settings.seed
    available = numba.config.NUMBA_NUM_THREADS
    cost = [
        _run(scene, gas, seed=seed, duration=settings.cost_duration, threads=min(n, available))
        for n in settings.threads
    ]
    numba.set_num_threads(1)

    cases = [(tuple(g), int(settings.intervals[0])) for g in settings.grids]
    configured = (gas.grid.cells_across, gas.grid.axial_cells)
    cases += [(configured, int(n)) for n in settings.intervals[1:]]
    results = [
        _run(
            scene,
            _variant(gas, across, axial, interval),
            seed=seed,
            duration=settings.error_duration,
            threads=1,
        )
        for (across, axial), interval in cases
    ]
    reference = results[0]

    def column(rows, key):
        return np.array([row[key] for row in rows])

    cost_vars = {
        f"cost_{part}": variable(
            "threads", column(cost, key), "s", f"wall seconds per simulated second: {label}"
        )
        for part, key, label in (
            ("total", "wall_per_simulated_second", "whole coupled step"),
            ("particles", "particles", "particles (DEM)"),
            ("gas", "gas", "gas solve"),
            ("coupling", "coupling", "coupling (porosity, reaction, drag)"),
        )
    }
    cost_vars["particle_pass_threads"] = variable(
        "threads",
        column(cost, "particle_pass_threads"),
        "1",
        "threads the DEM's per-particle pass ran on (1: serial, the particle count below the "
        "threshold at which threads pay)",
    )
    error_vars = {
        "case_run_time": variable(
            "case",
            column(results, "wall_per_simulated_second"),
            "s",
            "wall seconds per simulated second",
        ),
        "slip_velocity": variable(
            "case",
            column(results, "slip_velocity"),
            "m s-1",
            "mean slip velocity over the window",
        ),
        "pressure_gradient": variable(
            "case",
            column(results, "pressure_gradient"),
            "Pa m-1",
            "mean pressure gradient over the window",
        ),
        "slip_velocity_error": variable(
            "case",
            np.abs(column(results, "slip_velocity") / reference["slip_velocity"] - 1),
            "1",
            "relative error of the slip velocity (vs case 0)",
        ),
        "pressure_gradient_error": variable(
            "case",
            np.abs(column(results, "pressure_gradient") / reference["pressure_gradient"] - 1),
            "1",
            "relative error of the pressure gradient (vs case 0)",
        ),
    }
    threads = np.array([min(n, available) for n in settings.threads])
    return xr.Dataset(
        {**cost_vars, **error_vars},
        coords={
            "threads": variable("threads", threads, "1", "Numba threads"),
            "case": variable("case", np.arange(len(cases)), "1", "case"),
            "cells_across": variable(
                "case", np.array([c[0][0] for c in cases]), "1", "gas cells across the pipe"
            ),
            "axial_cells": variable(
                "case", np.array([c[0][1] for c in cases]), "1", "gas cells along the pipe"
            ),
            "coupling_interval": variable(
                "case", np.array([c[1] for c in cases]), "1", "DEM steps per gas step"
            ),
        },
        attrs={
            "cost_duration": settings.cost_duration,
            "error_duration": settings.error_duration,
            "comment": "case 0 (finest grid, shortest interval) is the reference; errors are "
            "relative to it over the same window from the same initial state",
        },
    )
