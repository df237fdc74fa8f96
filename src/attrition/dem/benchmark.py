"""Benchmarks of the DEM engine: throughput on the paper's pipe, its split, and cost vs accuracy.

Throughput is counted in particle-steps per second: particles times steps over the seconds of
the stepping loop (after a warm-up call has compiled the kernels), and over the whole process
(import, compilation, set-up and stepping). The loop is also timed in CPU seconds of the
process, which on a machine shared with other jobs leaves out the time it waited for a core.

The split of a step comes from cycle counters compiled around its parts in a second, timed run
(:func:`split`): list builds (neighbours), the pair pass (pairs), and the fused per-particle
pass, divided into integration (the same pass timed alone in free flight) and walls (the rest).
"""

from __future__ import annotations

import time

import numba
import numpy as np
import xarray as xr

from attrition.dem import kernels
from attrition.dem.engine import advance, diagnostics, kernel_arrays
from attrition.dem.ordering import sort_particles
from attrition.dem.scene import Scene, insert_particles
from attrition.io.netcdf import variable
from attrition.io.settings import DemAccuracySettings, DemSceneSettings

__all__ = [
    "accuracy_sweep",
    "benchmark_scene",
    "integration_cost",
    "split",
    "throughput",
    "throughput_dataset",
]


def benchmark_scene(settings: DemSceneSettings, n_particles: int) -> tuple[Scene, dict]:
    """The issue's benchmark scene (the pipe of ``dem.scene``), the pipe lengthened so the solid
    fraction stays the same; and the keyword arguments of its insertion."""
    b = settings
    length = b.pipe_length * n_particles / b.n_particles
    scene = Scene.from_settings(b, geometry="pipe", length=length, periodic=True)
    insertion = {
        "n_particles": n_particles,
        "diameter": b.diameter,
        "density": b.density,
        "seed": b.seed,
        "velocity_mean": tuple(b.velocity_mean),
        "velocity_spread": tuple(b.velocity_spread),
    }
    return scene, insertion


@numba.njit(cache=True)
def _loop_particles(reps, dt, particles, rotation, domain, pipe, wall_touch, params, nl, busy):
    devbuf = np.empty(particles.position.shape[0])
    rmax = particles.radius.max()
    info = np.zeros(kernels.N_INFO, np.int64)
    ratio = np.zeros(1)
    for _ in range(reps):
        kernels._particle_pass(
            False, False, dt, 0.0, particles, rotation, domain, None, pipe, None, wall_touch,
            None, params, nl, busy, 1.5 * dt * 12.0, info, ratio, devbuf, rmax,
        )  # fmt: skip


def integration_cost(scene: Scene, state, *, steps: int) -> float:
    """Seconds per step of the per-particle pass without walls (free flight: integration, wrap
    and list bookkeeping only), on a copy of ``state``."""
    c = state.copy()
    particles, rotation, domain = kernel_arrays(c, scene)
    # no wall damping: a wall contact costs the same whatever its dashpot
    particles = particles._replace(wall_eta=np.zeros(c.n_particles))
    wall_touch = c.wall_touch if rotation is not None else None
    args = (
        scene.time_step, particles, rotation, domain, None, wall_touch, scene.params(),
        c.neighbours.bookkeeping, np.zeros(c.n_particles, np.uint8),
    )  # fmt: skip
    _loop_particles(1, *args)
    t0 = time.perf_counter()
    _loop_particles(steps, *args)
    return (time.perf_counter() - t0) / steps


def split(scene: Scene, state, *, steps: int) -> dict[str, float]:
    """Seconds per step in each part: neighbours (list builds), pairs, walls, integration.

    Cycle counters around the parts of a real run of ``steps`` steps (on a copy of ``state``),
    converted to seconds by the run's wall time; the per-particle pass is then split into
    integration (timed alone, free flight) and walls (the rest of that pass).
    """
    s = state.copy()
    timers = np.zeros(kernels.N_TIMERS, np.uint64)
    advance(s.copy(), scene, n_steps=2, timers=timers.copy())  # compile the timed variant
    c0 = kernels.read_cycles()
    t0 = time.perf_counter()
    advance(s, scene, n_steps=steps, timers=timers)
    seconds = time.perf_counter() - t0
    per_cycle = seconds / max(int(kernels.read_cycles()) - int(c0), 1)
    t = {k: float(timers[i]) * per_cycle / steps for i, k in enumerate(("p", "q", "n"))}
    integration = min(integration_cost(scene, state, steps=max(steps // 5, 100)), t["q"])
    return {
        "neighbours": t["n"],
        "pairs": t["p"],
        "walls": t["q"] - integration,
        "integration": integration,
        "other": max(seconds / steps - t["n"] - t["p"] - t["q"], 0.0),
    }


def throughput(
    scene: Scene, insertion: dict, *, steps: int, threads: int, warmup_steps: int = 50,
    split_steps: int = 2000, sort_every: int | None = None,
) -> dict[str, float]:  # fmt: skip
    """Particle-steps per second of one run: stepping loop after warm-up, and whole process
    (set-up, compilation or cache load, stepping), plus the split of a step (serial kernels).
    With ``threads > 1`` the per-particle pass runs on that many Numba threads. With
    ``sort_every``, the loop runs in chunks of that many steps with
    :func:`~attrition.dem.ordering.sort_particles` between them (its time counted)."""
    process_start = time.perf_counter()
    numba.set_num_threads(threads)
    parallel = threads > 1
    state = insert_particles(scene, **insertion)
    advance(state, scene, n_steps=warmup_steps, parallel=parallel)
    rebuilds_before = state.neighbours.rebuilds
    chunk = sort_every or steps
    cpu0 = time.process_time()
    t0 = time.perf_counter()
    done = 0
    while done < steps:
        if sort_every:
            sort_particles(state, scene)
        advance(state, scene, n_steps=min(chunk, steps - done), parallel=parallel)
        done += chunk
    loop = time.perf_counter() - t0
    loop_cpu = time.process_time() - cpu0
    process = time.perf_counter() - process_start
    n = state.n_particles
    d = diagnostics(state, scene)
    rebuilds = state.neighbours.rebuilds - rebuilds_before
    if sort_every:
        sort_particles(state, scene)
    parts = split(scene, state, steps=split_steps)
    return {
        "loop_rate": n * steps / loop,
        "loop_rate_cpu": n * steps / loop_cpu,
        "process_rate": n * (steps + warmup_steps) / process,
        "loop_seconds": loop,
        "cost_per_particle_step": loop / (n * steps),
        "rebuild_interval": steps / max(rebuilds, 1),
        "pairs_listed_per_particle": state.neighbours.index.size / n,
        "pair_contacts_per_particle": d["pair_contacts"] / n,
        "wall_contacts_per_particle": d["wall_contacts"] / n,
        **{f"split_{k}": v for k, v in parts.items()},
    }


def throughput_dataset(results: dict[tuple[int, int], dict[str, float]]) -> xr.Dataset:
    """Dataset over (n_particles, threads) of :func:`throughput` results."""
    ns = sorted({k[0] for k in results})
    ts = sorted({k[1] for k in results})
    meta = {
        "loop_rate": ("1/s", "particle-steps per second, stepping loop after JIT warm-up"),
        "loop_rate_cpu": (
            "1/s",
            "particle-steps per CPU second (process time; all threads), stepping loop: on a "
            "shared machine, the time the loop actually ran",
        ),
        "process_rate": ("1/s", "particle-steps per second, whole process"),
        "loop_seconds": ("s", "seconds of the stepping loop"),
        "rebuild_interval": ("1", "steps between neighbour-list builds"),
        "pairs_listed_per_particle": ("1", "Verlet-list pairs per particle"),
        "pair_contacts_per_particle": ("1", "particle-particle contacts per particle, at the end"),
        "cost_per_particle_step": ("s", "stepping-loop seconds per particle-step"),
        "wall_contacts_per_particle": ("1", "particle-wall contacts per particle, at the end"),
        "split_neighbours": ("s", "seconds per step in neighbour-list builds (amortised)"),
        "split_pairs": ("s", "seconds per step in the pair pass (Eqs. 6-9)"),
        "split_walls": ("s", "seconds per step in wall contacts (fused particle pass)"),
        "split_integration": ("s", "seconds per step integrating Eqs. 4-5 (fused particle pass)"),
        "split_other": ("s", "seconds per step outside the timed parts"),
    }
    data = {}
    for name, (units, long_name) in meta.items():
        arr = np.full((len(ns), len(ts)), np.nan)
        for (n, t), r in results.items():
            arr[ns.index(n), ts.index(t)] = r[name]
        data[name] = variable(("n_particles", "threads"), arr, units, long_name)
    return xr.Dataset(
        data,
        coords={
            "n_particles": variable("n_particles", ns, "1", "number of particles"),
            "threads": variable("threads", ts, "1", "Numba threads"),
        },
    )


def accuracy_sweep(settings: DemAccuracySettings, *, seed: int) -> xr.Dataset:
    """Run time against error as dt varies (``settings.dt_fractions`` of the contact time):
    restitution error of a head-on particle-wall impact (for each of ``settings.restitutions``)
    and relative energy drift of the elastic frictionless periodic box of
    ``settings.box_particles`` particles (inserted with ``seed``) over a fixed simulated time
    (``settings.box_contact_times`` contact times), with that run's stepping seconds."""
    from attrition.dem.recording import run
    from attrition.dem.scene import time_step_limit
    from attrition.dem.verification import RADIUS, head_on_impact

    restitutions = list(settings.restitutions)
    dt_fractions = list(settings.dt_fractions)
    box_particles = settings.box_particles
    box_contact_times = settings.box_contact_times
    err = np.zeros((len(restitutions), len(dt_fractions)))
    for a, e in enumerate(restitutions):
        for b, f in enumerate(dt_fractions):
            result = head_on_impact(e, wall=True, dt_fraction=f)
            err[a, b] = abs(result.restitution - e) / e
    drift = np.zeros(len(dt_fractions))
    seconds = np.zeros(len(dt_fractions))
    width = 10.0 * RADIUS * (box_particles / 60.0) ** (1.0 / 3.0)
    for b, f in enumerate(dt_fractions):
        probe = Scene(geometry="box", length=width, box_width=width, friction=0.0,
                      restitution_pp=1.0, restitution_pw=1.0, gravity=(0.0, 0.0, 0.0),
                      skin=0.5 * RADIUS)  # fmt: skip
        state = insert_particles(
            probe, n_particles=box_particles, diameter=2 * RADIUS, density=1000.0, seed=seed,
            velocity_spread=(0.3, 0.3, 0.3),
        )  # fmt: skip
        t_c, _ = time_step_limit(probe, float(state.mass.min()))
        scene = Scene(**{**probe.__dict__, "time_step": f * t_c})
        n_steps = round(box_contact_times / f)
        record = run(state, scene, n_steps=n_steps, record_every=max(n_steps // 200, 1))
        energy = np.array([d["kinetic_energy"] + d["elastic_energy"] for d in record.diagnostics])
        tenth = max(len(energy) // 10, 1)
        drift[b] = abs(energy[-tenth:].mean() - energy[:tenth].mean()) / energy.mean()
        seconds[b] = record.wall_seconds
    return xr.Dataset(
        {
            "restitution_error": variable(
                ("restitution", "dt_fraction"), err, "1",
                "relative error of e, head-on particle-wall impact",
            ),
            "energy_drift": variable(
                "dt_fraction", drift, "1", "relative energy drift, elastic periodic box"
            ),
            "box_run_seconds": variable(
                "dt_fraction", seconds, "s", "run time of the elastic box over the fixed time"
            ),
        },
        coords={
            "restitution": variable("restitution", restitutions, "1", "requested e"),
            "dt_fraction": variable("dt_fraction", dt_fractions, "1", "dt / t_c"),
        },
        attrs={"box_particles": box_particles, "box_contact_times": box_contact_times},
    )  # fmt: skip
