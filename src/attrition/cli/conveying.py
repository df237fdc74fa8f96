"""Verbs of the conveying stage: ``develop`` (the periodic CFD-DEM development run) and
``coupled-benchmark`` (its cost and error)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from attrition.cli.common import add_config_source, config_from_args
from attrition.conveying import development as conveying
from attrition.io.netcdf import write_dataset


def _develop(args: argparse.Namespace) -> int:
    config = config_from_args(args)
    settings = conveying.DevelopmentSettings.from_config(config["conveying"]["development"])
    print(
        f"develop: e = {args.restitution}, seed = {args.seed}, {settings.duration} s, "
        f"time step {args.time_step or config['dem']['scene']['time_step']} s",
        file=sys.stderr,
    )
    ds = conveying.develop(
        config,
        restitution=args.restitution,
        seed=args.seed,
        settings=settings,
        time_step=args.time_step,
        checkpoint=args.checkpoint,
    )
    print(
        f"develop: {ds.attrs['wall_seconds']:.1f} s wall; developed = {ds.attrs['developed']} "
        f"(solids velocity change {ds.attrs['developed_change_solids_velocity']:.3g}, "
        f"pressure gradient change {ds.attrs['developed_change_pressure_gradient']:.3g}); "
        f"solids {float(ds.solids_velocity[-1]):.3f} m/s, slip {float(ds.slip_velocity[-1]):.3f}"
        " m/s",
        file=sys.stderr,
    )
    write_dataset(
        ds,
        args.out,
        title=f"Developed periodic pneumatic conveying, e = {args.restitution}, seed {args.seed}",
        config={
            "restitution": args.restitution,
            "seed": args.seed,
            "time_step": ds.attrs["time_step"],
            "dem": config["dem"]["scene"],
            "gas": config["gas"],
            "development": config["conveying"]["development"],
        },
        equations=conveying.DEVELOPMENT_EQUATIONS,
    )
    if args.checkpoint is not None:
        Path(args.checkpoint).unlink(missing_ok=True)
    return 0


def _coupled_benchmark(args: argparse.Namespace) -> int:
    from attrition.conveying.benchmark import coupled_benchmark

    config = config_from_args(args)
    settings = config["conveying"]["benchmark"]
    ds = coupled_benchmark(config, **settings)
    for n in ds.threads.values:
        row = ds.sel(threads=n)
        print(
            f"{n} thread(s): {float(row.cost_total):.2f} s per simulated s (particles "
            f"{float(row.cost_particles):.2f}, gas {float(row.cost_gas):.2f}, coupling "
            f"{float(row.cost_coupling):.2f})",
            file=sys.stderr,
        )
    write_dataset(
        ds,
        args.out,
        title="Cost and error of the coupled CFD-DEM step",
        config={"benchmark": settings, "dem": config["dem"]["scene"], "gas": config["gas"]},
        equations=conveying.DEVELOPMENT_EQUATIONS,
    )
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    develop = subparsers.add_parser(
        "develop", help="run the periodic CFD-DEM conveying scene until it is developed"
    )
    add_config_source(develop, "dem, gas and conveying")
    develop.add_argument("--restitution", type=float, required=True, help="e, both contacts")
    develop.add_argument("--seed", type=int, required=True, help="seed of the insertion")
    develop.add_argument("--time-step", type=float, default=None, help="DEM time step, s")
    develop.add_argument("--checkpoint", type=Path, default=None, help="checkpoint file")
    develop.add_argument("--out", type=Path, required=True, help="netCDF file to write")
    develop.set_defaults(handler=_develop)

    bench = subparsers.add_parser(
        "coupled-benchmark", help="cost and error of the coupled CFD-DEM step"
    )
    add_config_source(bench, "dem, gas and conveying")
    bench.add_argument("--out", type=Path, required=True, help="netCDF file to write")
    bench.set_defaults(handler=_coupled_benchmark)
