"""Benchmarks of the DEM engine: throughput on the paper's pipe, its split, and cost vs accuracy.

Throughput is counted in particle-steps per second (particles times steps over seconds) of the
developed flow. The flow of a fresh insertion is not developed: particles drift to the pipe
wall and stay in frictional contact with it (at 1e5 particles from 2 % to 23 % of them over
about 15,000 steps), and wall contacts are the most costly part of a step, so a rate timed from
the insertion is that of a flow that does not last. Each particle count is therefore inserted
once and developed for a number of steps (:func:`develop`, on the benchmark's threads where
they pay: the threaded pass gives the serial result bit for bit); then, from copies of that one
developed state, a window of steps is timed at each thread count (:func:`timed_window`), so
that rates and speed-ups compare the same work. Every run is timed after its kernels were
compiled; the loop is also timed in CPU seconds of the process, which on a machine shared with
other jobs leaves out the time it waited for a core.

The split of a step comes from cycle counters compiled around its parts in a second run of the
same window on the serial kernels (:func:`split`): list builds (neighbours), the pair pass
(pairs), and the fused per-particle pass, divided into integration (the same pass timed alone
in free flight) and walls (the rest).
"""

from __future__ import annotations

import os
import time
from collections.abc import Sequence
from pathlib import Path

import numba
import numpy as np
import xarray as xr

from attrition.dem import kernels
from attrition.dem.contact import PAPER_CONTACT
from attrition.dem.engine import advance, diagnostics, kernel_arrays
from attrition.dem.hertz import HertzMaterial
from attrition.dem.ordering import sort_particles
from attrition.dem.scene import Scene, insert_particles
from attrition.dem.state import state_arrays, state_from_arrays
from attrition.io.netcdf import variable
from attrition.io.settings import DemAccuracySettings, DemContactSettings, DemSceneSettings

__all__ = [
    "accuracy_sweep",
    "benchmark_scene",
    "develop",
    "integration_cost",
    "split",
    "throughput",
    "throughput_dataset",
    "timed_window",
    "window_steps",
]

PROBE_STEPS = 50
"""Steps on which the development times the thread count it is not using."""
PROBE_EVERY = 4
"""Chunks between the development's first probes; each probe that confirms the choice doubles
the interval, one that overturns it sets it back to this."""


def benchmark_scene(
    settings: DemSceneSettings,
    n_particles: int,
    contact: DemContactSettings | None = None,
    material: HertzMaterial | None = None,
) -> tuple[Scene, dict]:
    """The issue's benchmark scene (the pipe of ``dem.scene``), the pipe lengthened so the solid
    fraction stays the same, with the contact law ``contact`` (None: the paper's) and, for the
    Hertz law, its ``material``; and the keyword arguments of its insertion."""
    b = settings
    length = b.pipe_length * n_particles / b.n_particles
    scene = Scene.from_settings(
        b, geometry="pipe", length=length, periodic=True, contact=contact or PAPER_CONTACT,
        material=material,
    )  # fmt: skip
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
            None, params, nl, busy, 1.5 * dt * 12.0, info, ratio, devbuf, rmax, None, None,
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


def window_steps(n_particles: int, *, timed_steps: int, timed_particle_steps: int) -> int:
    """Steps of each timed window for ``n_particles``: ``timed_steps``, or as many more as make
    ``timed_particle_steps`` particle-steps, so that a small N is timed over as much work."""
    return max(timed_steps, -(-timed_particle_steps // n_particles))


def _step(
    state, scene: Scene, *, steps: int, threads: int, sort_every: int | None,
    timers: np.ndarray | None = None,
) -> None:  # fmt: skip
    """Advance ``state`` by ``steps`` steps on ``threads`` Numba threads (1: the serial
    kernels), in chunks of ``sort_every`` steps each opened by
    :func:`~attrition.dem.ordering.sort_particles` (one chunk, unsorted, without it)."""
    numba.set_num_threads(threads)
    chunk = sort_every or steps
    done = 0
    while done < steps:
        if sort_every:
            sort_particles(state, scene)
        n = min(chunk, steps - done)
        advance(state, scene, n_steps=n, parallel=threads > 1, timers=timers)
        done += n


def _compile(state, scene: Scene, *, threads: int, timers: np.ndarray | None = None) -> None:
    """Compile (or load from Numba's cache) the kernels that run on ``threads`` threads, with
    or without cycle counters, by two steps of a throwaway copy of ``state``."""
    t = None if timers is None else timers.copy()
    _step(state.copy(), scene, steps=2, threads=threads, sort_every=None, timers=t)


def _timed_advance(state, scene: Scene, *, steps: int, threads: int) -> float:
    """Advance ``state`` by ``steps`` steps on ``threads`` threads; seconds per step."""
    numba.set_num_threads(threads)
    t0 = time.perf_counter()
    advance(state, scene, n_steps=steps, parallel=threads > 1)
    return (time.perf_counter() - t0) / steps


def _develop_steps(
    state, scene: Scene, *, steps: int, threads: int, sort_every: int | None,
    probe_steps: int = PROBE_STEPS, probe_every: int = PROBE_EVERY,
) -> int:  # fmt: skip
    """Advance ``state`` as :func:`_step` does (the same sorts, the same result bit for bit), in
    chunks of ``sort_every`` steps (``10 * probe_steps`` without sorts), each on whichever of
    one thread and ``threads`` threads was faster when last timed. The first ``probe_steps``
    steps of a probed chunk run on the other one, to time it: the first chunk (which starts on
    one thread), then chunks further and further apart while the choice holds (see
    :data:`PROBE_EVERY`). Returns the steps run on ``threads`` threads."""
    if threads == 1:
        _step(state, scene, steps=steps, threads=1, sort_every=sort_every)
        return 0
    chunk = sort_every or 10 * probe_steps
    per_step = {1: 0.0, threads: 0.0}  # seconds per step when last timed
    threaded = done = k = probe = 0
    interval = probe_every
    while done < steps:
        if sort_every:
            sort_particles(state, scene)
        rest = min(chunk, steps - done)
        best = min(per_step, key=per_step.get)  # one thread until timed
        plan = [(best, rest)]
        if k == probe:
            other = threads if best == 1 else 1
            plan = [(other, min(probe_steps, rest)), (best, rest - probe_steps)]
        for t, n in plan:
            if n > 0:
                per_step[t] = _timed_advance(state, scene, steps=n, threads=t)
                threaded += n if t > 1 else 0
        if k == probe:
            interval = 2 * interval if min(per_step, key=per_step.get) == best else probe_every
            probe = k + interval
        done += rest
        k += 1
    return threaded


def develop(
    scene: Scene, insertion: dict, *, steps: int, threads: int, sort_every: int | None = None
) -> tuple[object, dict[str, float]]:
    """Insert the particles and develop the flow for ``steps`` steps, on ``threads`` Numba
    threads where they pay (:func:`_develop_steps`: on a machine shared with other jobs a
    threaded step waits for a descheduled worker and can take several times the serial one;
    the threaded pass gives the serial result bit for bit, so the state does not depend on
    it). The developed state and:

    - ``development_rate``: particle-steps per second of those steps (after compilation);
    - ``development_seconds``: their seconds (s);
    - ``development_threaded_fraction``: the fraction of them run on ``threads`` threads;
    - ``process_rate``: the same particle-steps over the whole of it (insertion, compilation or
      cache load, development), what a fresh run of ``steps`` steps costs.
    """
    start = time.perf_counter()
    state = insert_particles(scene, **insertion)
    for t in {threads, 1}:
        _compile(state, scene, threads=t)
    t0 = time.perf_counter()
    threaded = _develop_steps(state, scene, steps=steps, threads=threads, sort_every=sort_every)
    end = time.perf_counter()
    n = state.n_particles
    return state, {
        "development_rate": n * steps / (end - t0),
        "development_seconds": end - t0,
        "development_threaded_fraction": threaded / steps,
        "process_rate": n * steps / (end - start),
    }


def save_developed(state, figures: dict[str, float], path: str | os.PathLike[str]) -> Path:
    """Write a developed state (:func:`develop`) and its figures to ``path`` (``.npz``,
    atomically): the state as :func:`attrition.dem.state.save_checkpoint` writes it, the figures
    under ``development/<name>``. The pipeline develops each N in a rule of its own, on one
    core beside the study, and times the windows from it in the rule that holds both cores."""
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    temporary = target.with_name(f".{target.name}.tmp.npz")
    extra = {f"{_FIGURE_KEY}{k}": np.float64(v) for k, v in figures.items()}
    np.savez(temporary, **state_arrays(state), **extra)
    os.replace(temporary, target)
    return target


def load_developed(path: str | os.PathLike[str]) -> tuple[object, dict[str, float]]:
    """The developed state and its figures written by :func:`save_developed`."""
    source = Path(path)
    if not source.is_file():
        raise FileNotFoundError(f"{source}: no such developed state")
    with np.load(source) as data:
        flat = {key: data[key] for key in data.files}
    figures = {
        k[len(_FIGURE_KEY) :]: float(flat.pop(k)) for k in list(flat) if k.startswith(_FIGURE_KEY)
    }
    if not figures:
        raise ValueError(f"{source}: not a developed state of the DEM benchmark (no figures)")
    return state_from_arrays(flat), figures


_FIGURE_KEY = "development/"


def timed_window(
    scene: Scene, developed, *, steps: int, threads: int, sort_every: int | None = None
) -> tuple[dict[str, float], object]:
    """Time ``steps`` steps on ``threads`` threads from a copy of ``developed`` (left as it was),
    after compiling their kernels; the figures and the state at the window's end.

    ``loop_rate`` is particle-steps per second of wall time, ``loop_rate_cpu`` per CPU second
    of the process (all threads), ``rebuild_interval`` steps per neighbour-list build.
    """
    state = developed.copy()
    _compile(state, scene, threads=threads)
    rebuilds_before = state.neighbours.rebuilds
    cpu0 = time.process_time()
    t0 = time.perf_counter()
    _step(state, scene, steps=steps, threads=threads, sort_every=sort_every)
    loop = time.perf_counter() - t0
    loop_cpu = time.process_time() - cpu0
    n = state.n_particles
    rebuilds = state.neighbours.rebuilds - rebuilds_before
    return {
        "loop_rate": n * steps / loop,
        "loop_rate_cpu": n * steps / loop_cpu,
        "loop_seconds": loop,
        "cost_per_particle_step": loop / (n * steps),
        "rebuild_interval": steps / max(rebuilds, 1),
    }, state


def split(scene: Scene, state, *, steps: int, sort_every: int | None = None) -> dict[str, float]:
    """Seconds per step in each part: neighbours (list builds), pairs, walls, integration, other.

    Cycle counters around the parts of a run of ``steps`` steps of the serial kernels (on a copy
    of ``state``, sorted every ``sort_every`` steps as a timed window is), converted to seconds
    by the run's wall time; the per-particle pass is then split into integration (timed alone,
    free flight) and walls (the rest of that pass). ``other`` is the rest of the wall time: the
    sorts and the calls between chunks.
    """
    s = state.copy()
    timers = np.zeros(kernels.N_TIMERS, np.uint64)
    _compile(s, scene, threads=1, timers=timers)
    c0 = kernels.read_cycles()
    t0 = time.perf_counter()
    _step(s, scene, steps=steps, threads=1, sort_every=sort_every, timers=timers)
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


def _same_state(a, b) -> bool:
    """Whether two states hold the same arrays bit for bit."""
    x, y = state_arrays(a), state_arrays(b)
    return x.keys() == y.keys() and all(np.array_equal(x[k], y[k]) for k in x)


def throughput(
    scene: Scene, insertion: dict, *, steps: int, threads: Sequence[int], timed_steps: int,
    timed_particle_steps: int, sort_every: int | None = None,
    developed: tuple[object, dict[str, float]] | None = None,
) -> dict:  # fmt: skip
    """Throughput of the developed flow at each thread count, compared like with like.

    The particles are inserted once and the flow developed for ``steps`` steps
    (:func:`develop`, on ``max(threads)`` threads where they pay); from that developed state,
    each thread count in turn times a window of :func:`window_steps` steps (:func:`timed_window`,
    on a copy: every window starts from the same state), and the serial kernels split the same
    window (:func:`split`). With ``sort_every``, every run is sorted every that many steps (the
    sorts' time counted).

    ``developed`` (a state and its figures, :func:`load_developed`) skips the development.

    Returns ``{"developed": {...}, "windows": {threads: {...}}}``: the development's figures
    (:func:`develop`), the window length and start, the developed state's list and contacts,
    ``same_end_state`` (1 when every window ended in the same state bit for bit: each timed the
    same work) and ``split_*`` (seconds per step); per thread count, the window's figures and
    ``thread_speedup`` (its rate over the one-thread window's).
    """
    n = insertion["n_particles"]
    window = window_steps(n, timed_steps=timed_steps, timed_particle_steps=timed_particle_steps)
    if developed is None:
        developed, dev = develop(
            scene, insertion, steps=steps, threads=max(threads), sort_every=sort_every
        )
    else:
        developed, dev = developed[0], dict(developed[1])
        if developed.n_particles != n or developed.step != steps:
            raise ValueError(
                f"the developed state has {developed.n_particles} particles at step "
                f"{developed.step}, not {n} at step {steps}"
            )
    d = diagnostics(developed, scene)
    windows, ends = {}, []
    for t in threads:
        r, end = timed_window(scene, developed, steps=window, threads=t, sort_every=sort_every)
        windows[t] = r
        ends.append(end)
    for r in windows.values():
        r["thread_speedup"] = r["loop_rate"] / windows[1]["loop_rate"] if 1 in windows else np.nan
    parts = split(scene, developed, steps=window, sort_every=sort_every)
    dev.update(
        window_steps=window,
        window_start_step=developed.step,
        pairs_listed_per_particle=developed.neighbours.index.size / n,
        pair_contacts_per_particle=d["pair_contacts"] / n,
        wall_contacts_per_particle=d["wall_contacts"] / n,
        same_end_state=float(all(_same_state(ends[0], e) for e in ends[1:])),
        **{f"split_{k}": v for k, v in parts.items()},
    )
    return {"developed": dev, "windows": windows}


_WINDOW = "window from the developed state"
_SPLIT = "split of the window (serial kernels)"
_PER_N = {
    "development_rate": (
        "1/s", "particle-steps per second, development from the insertion",
    ),
    "development_threaded_fraction": (
        "1", "fraction of the development's steps on the most threads (where timed faster)",
    ),
    "development_seconds": ("s", "seconds of the development from the insertion"),
    "process_rate": (
        "1/s",
        "particle-steps per second of the development, whole process (insertion, compilation "
        "or cache load, development)",
    ),
    "window_steps": ("1", "steps of each window (timed, then split)"),
    "window_start_step": ("1", "step at which every window starts (the developed state)"),
    "pairs_listed_per_particle": ("1", "Verlet-list pairs per particle, developed state"),
    "pair_contacts_per_particle": (
        "1", "particle-particle contacts per particle, developed state",
    ),
    "wall_contacts_per_particle": ("1", "particle-wall contacts per particle, developed state"),
    "same_end_state": (
        "1", "1 if every thread count's window ended in the same state bit for bit",
    ),
    "split_neighbours": ("s", f"seconds per step in neighbour-list builds (amortised), {_SPLIT}"),
    "split_pairs": ("s", f"seconds per step in the pair pass (Eqs. 6-9), {_SPLIT}"),
    "split_walls": ("s", f"seconds per step in wall contacts (fused particle pass), {_SPLIT}"),
    "split_integration": (
        "s", f"seconds per step integrating Eqs. 4-5 (fused particle pass), {_SPLIT}",
    ),
    "split_other": ("s", f"seconds per step outside the timed parts (sorts, calls), {_SPLIT}"),
}  # fmt: skip
_PER_N_THREADS = {
    "loop_rate": ("1/s", f"particle-steps per second, {_WINDOW}"),
    "loop_rate_cpu": (
        "1/s",
        f"particle-steps per CPU second (process time; all threads), {_WINDOW}: on a shared "
        "machine, the time the loop actually ran",
    ),
    "thread_speedup": (
        "1", f"speed-up: particle-steps per second over those on one thread, {_WINDOW}",
    ),
    "loop_seconds": ("s", f"seconds of the timed {_WINDOW}"),
    "cost_per_particle_step": ("s", f"seconds per particle-step, {_WINDOW}"),
    "rebuild_interval": ("1", f"steps between neighbour-list builds, {_WINDOW}"),
}  # fmt: skip


def throughput_dataset(results: dict[int, dict]) -> xr.Dataset:
    """Dataset of :func:`throughput` results by particle count: the development's figures and
    the split (a second run of the window, serial, with cycle counters compiled in) over
    ``n_particles``, the timed windows' over (``n_particles``, ``threads``)."""
    ns = sorted(results)
    ts = sorted({t for r in results.values() for t in r["windows"]})
    data = {}
    for name, (units, long_name) in _PER_N.items():
        values = [results[n]["developed"][name] for n in ns]
        data[name] = variable("n_particles", values, units, long_name)
    for name, (units, long_name) in _PER_N_THREADS.items():
        arr = np.full((len(ns), len(ts)), np.nan)
        for a, n in enumerate(ns):
            windows = results[n]["windows"]
            for b, t in enumerate(ts):
                if t in windows:
                    arr[a, b] = windows[t][name]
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
    (``settings.box_contact_times`` contact times), with that run's stepping seconds. A step
    the engine's guard refuses (``dt / t_c`` above ``0.07 / |ln e|`` at low e) has no error
    (NaN) and is marked ``refused``."""
    from attrition.dem.recording import run
    from attrition.dem.scene import TimeStepError, time_step_limit
    from attrition.dem.verification import RADIUS, head_on_impact

    restitutions = list(settings.restitutions)
    dt_fractions = list(settings.dt_fractions)
    box_particles = settings.box_particles
    box_contact_times = settings.box_contact_times
    err = np.full((len(restitutions), len(dt_fractions)), np.nan)
    refused = np.zeros(err.shape, dtype=bool)
    for a, e in enumerate(restitutions):
        for b, f in enumerate(dt_fractions):
            try:
                result = head_on_impact(e, wall=True, dt_fraction=f)
            except TimeStepError:  # a step the guard refuses: no error to show
                refused[a, b] = True
                continue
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
                "relative error of e, head-on particle-wall impact (NaN where refused)",
            ),
            "refused": variable(
                ("restitution", "dt_fraction"), refused.astype(np.int8), "1",
                "1 where the engine's guard refuses the step (attrition.dem.time_step_limit)",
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
