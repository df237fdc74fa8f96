"""Verbs of the DEM stage: ``dem-benchmark`` (throughput, split and cost against accuracy of the
engine on the paper's pipe, Eqs. 4-9)."""

from __future__ import annotations

import argparse
import sys

import xarray as xr

from attrition.cli.common import add_config_source, bounded, settings_from_args
from attrition.io.netcdf import write_dataset

EQUATIONS = (
    "Eqs. 4-5 (translation and rotation of each particle)",
    "Eqs. 6-9 (linear spring-dashpot contacts with Coulomb sliding and cohesion)",
)


def _develop_only(args: argparse.Namespace, dem, particles: list[int], steps: int) -> int:
    """``--develop-only``: insert and develop one particle count on one thread, write it."""
    from attrition.dem import benchmark

    if len(particles) != 1:
        raise ValueError(f"--develop-only develops one particle count, got {particles}")
    scene, insertion = benchmark.benchmark_scene(dem.scene, particles[0], dem.contact)
    state, figures = benchmark.develop(
        scene, insertion, steps=steps, threads=1, sort_every=dem.benchmark.sort_every
    )
    benchmark.save_developed(state, figures, args.out)
    print(
        f"dem benchmark: N = {particles[0]}: developed for {steps} steps on one thread, "
        f"{figures['development_rate']:.3g} particle-steps/s",
        file=sys.stderr,
    )
    return 0


def _dem_benchmark(args: argparse.Namespace) -> int:
    from attrition.dem import benchmark

    dem = settings_from_args(args).dem
    if dem is None or dem.benchmark is None:
        raise SystemExit("dem-benchmark needs the settings' dem.scene and dem.benchmark sections")
    bench = dem.benchmark
    particles = list(args.particles if args.particles is not None else bench.particles)
    threads = list(args.threads if args.threads is not None else bench.threads)
    steps = args.steps if args.steps is not None else bench.steps
    if args.develop_only:
        return _develop_only(args, dem, particles, steps)
    developed = {}
    for path in args.developed or ():
        state, figures = benchmark.load_developed(path)
        developed[state.n_particles] = (state, figures)
    results = {}
    for n in particles:
        scene, insertion = benchmark.benchmark_scene(dem.scene, n, dem.contact)
        r = benchmark.throughput(
            scene, insertion, steps=steps, threads=threads, timed_steps=bench.timed_steps,
            timed_particle_steps=bench.timed_particle_steps, sort_every=bench.sort_every,
            developed=developed.get(n),
        )  # fmt: skip
        results[n] = r
        d = r["developed"]
        print(
            f"dem benchmark: N = {n}: development of {steps} steps "
            f"{d['development_rate']:.3g} particle-steps/s ({d['process_rate']:.3g} with "
            f"insertion and compilation; {d['development_threaded_fraction']:.0%} of the steps on "
            f"{max(threads)} threads); developed: {d['wall_contacts_per_particle']:.3f} wall "
            f"contacts per particle; split of a step (serial): neighbours "
            f"{d['split_neighbours'] * 1e6:.2f} us, pairs {d['split_pairs'] * 1e6:.2f} us, "
            f"walls {d['split_walls'] * 1e6:.2f} us, integration "
            f"{d['split_integration'] * 1e6:.2f} us",
            file=sys.stderr,
        )
        for t, w in r["windows"].items():
            print(
                f"dem benchmark: N = {n}, threads = {t}, {d['window_steps']} steps from step "
                f"{d['window_start_step']}: {w['loop_rate']:.3g} particle-steps/s "
                f"(x{w['thread_speedup']:.2f} of one thread), {w['loop_rate_cpu']:.3g} per CPU "
                f"second",
                file=sys.stderr,
            )
        print(
            f"dem benchmark: N = {n}: every window ended in the same state: "
            f"{bool(d['same_end_state'])}",
            file=sys.stderr,
        )
    ds = benchmark.throughput_dataset(results)
    if not args.skip_accuracy:
        sweep = benchmark.accuracy_sweep(bench.accuracy, seed=dem.scene.seed)
        for f, drift in zip(sweep.dt_fraction.values, sweep.energy_drift.values, strict=True):
            errs = ", ".join(
                f"e={e}: {v:.2e}"
                for e, v in zip(
                    sweep.restitution.values,
                    sweep.restitution_error.sel(dt_fraction=f).values,
                    strict=True,
                )
            )
            print(
                f"dem accuracy: dt = t_c x {f}: energy drift {drift:.2e}; {errs}", file=sys.stderr
            )
        ds = xr.merge([ds, sweep], combine_attrs="drop_conflicts")
    ds.attrs["steps"] = steps
    ds.attrs["timed_steps"] = bench.timed_steps
    ds.attrs["timed_particle_steps"] = bench.timed_particle_steps
    ds.attrs["sort_every"] = bench.sort_every
    ds.attrs["development_threads"] = 1 if args.developed else max(threads)
    ds.attrs["windows"] = (
        "each particle count is inserted once and developed for `steps` steps (development_rate, "
        "process_rate), each chunk of sort_every steps on development_threads threads or one, "
        "whichever was timed faster (the same state bit for bit either way); every window then "
        "starts from a copy of that developed state (step window_start_step): for each thread "
        "count in turn, a timed window of window_steps steps (loop_rate, loop_rate_cpu, "
        "rebuild_interval), then the same window on the serial kernels with cycle counters "
        "(split_*); the windows run one after the other, so a change in the machine's load "
        "between them shows in their rates"
    )
    ds.attrs["kernels"] = (
        "threads = 1: serial kernels; threads > 1: the per-particle pass on that many Numba "
        "threads (numba.prange), pair pass and list builds serial"
    )
    write_dataset(
        ds,
        args.out,
        title="DEM engine throughput (particle-steps per second), its split, and cost vs error",
        config={"dem": dem, "particles": particles, "threads": threads, "steps": steps},
        equations=EQUATIONS,
    )
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "dem-benchmark",
        help="throughput and accuracy of the DEM engine on the paper's pipe",
        description=(
            "Particle-steps per second on the benchmark scene of config 'dem.scene' (the pipe "
            "lengthened with N at constant solid fraction), each N developed first and every "
            "thread count timed from that same developed state; the split of a step; and "
            "restitution error and energy drift against the time step."
        ),
    )
    add_config_source(p, "dem (scene and benchmark)")
    p.add_argument("--out", required=True, help="netCDF file to write")
    p.add_argument(
        "--particles",
        type=bounded(int, "dem.benchmark.particles[]"),
        nargs="+",
        default=None,
        help="override dem.benchmark.particles",
    )
    p.add_argument(
        "--threads",
        type=bounded(int, "dem.benchmark.threads[]"),
        nargs="+",
        default=None,
        help="override dem.benchmark.threads",
    )
    p.add_argument(
        "--steps",
        type=bounded(int, "dem.benchmark.steps"),
        default=None,
        help="override dem.benchmark.steps (development)",
    )
    p.add_argument("--skip-accuracy", action="store_true", help="throughput only")
    p.add_argument(
        "--develop-only",
        action="store_true",
        help="insert and develop one particle count (--particles N) on one thread and write the "
        "state to --out (.npz), for a later run to time",
    )
    p.add_argument(
        "--developed",
        nargs="+",
        default=None,
        help="developed states written by --develop-only: their particle counts are timed from "
        "them, not developed again",
    )
    p.set_defaults(handler=_dem_benchmark)
