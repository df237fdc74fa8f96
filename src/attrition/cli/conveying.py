"""Verbs of the conveying stage: ``develop`` (the periodic CFD-DEM development run) and
``coupled-benchmark`` (its cost and error).

``attrition develop --settings {dem.scene, gas, conveying.development} --restitution E --seed S
--checkpoint CK.nc --out F`` (the checkpoint is deleted after a successful run) and
``attrition coupled-benchmark --settings {dem.scene, gas, conveying.benchmark} --out F``; either
takes ``--config FILE`` instead of ``--settings``.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
from pathlib import Path

from attrition.cli.common import add_config_source, bounded, settings_from_args
from attrition.conveying import development
from attrition.dem.scene import ContactLaw
from attrition.io.netcdf import remove_dataset, write_dataset
from attrition.io.settings import SettingsError, StudySettings


def _sections(settings: StudySettings, part: str):
    """(dem.scene, gas without its benchmark, conveying.<part>) of ``settings``, or an error
    naming what is missing."""
    conveying = settings.conveying
    missing = [
        name
        for name, value in (
            ("dem.scene", settings.dem),
            ("gas", settings.gas),
            (f"conveying.{part}", getattr(conveying, part) if conveying else None),
        )
        if value is None
    ]
    if missing:
        raise SettingsError(f"the settings lack {', '.join(missing)}")
    gas = dataclasses.replace(settings.gas, benchmark=None)
    return settings.dem.scene, gas, getattr(conveying, part)


def _develop(args: argparse.Namespace) -> int:
    study = settings_from_args(args)
    scene, gas, settings = _sections(study, "development")
    law = ContactLaw.from_settings(study.dem)
    step = args.time_step or development.run_time_step(scene, args.restitution, law=law)
    print(
        f"develop: e = {args.restitution}, seed = {args.seed}, {settings.duration} s, "
        f"time step {step:.4g} s, contact {law.label}",
        file=sys.stderr,
    )
    ds = development.develop(
        scene,
        gas,
        settings,
        restitution=args.restitution,
        seed=args.seed,
        time_step=args.time_step,
        checkpoint=args.checkpoint,
        law=law,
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
            "dem": law.provenance(study.dem),
            "gas": gas,
            "conveying": {"development": settings},
        },
        equations=development.DEVELOPMENT_EQUATIONS,
    )
    if args.checkpoint is not None:
        remove_dataset(args.checkpoint)
    return 0


def _coupled_benchmark(args: argparse.Namespace) -> int:
    from attrition.conveying.benchmark import coupled_benchmark

    scene, gas, settings = _sections(settings_from_args(args), "benchmark")
    ds = coupled_benchmark(scene, gas, settings)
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
        config={"dem": {"scene": scene}, "gas": gas, "conveying": {"benchmark": settings}},
        equations=development.DEVELOPMENT_EQUATIONS,
    )
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    develop = subparsers.add_parser(
        "develop", help="run the periodic CFD-DEM conveying scene until it is developed"
    )
    add_config_source(develop, "dem.scene, gas (without gas.benchmark), conveying.development")
    develop.add_argument(
        "--restitution",
        type=bounded(float, "conveying.restitutions[]"),
        required=True,
        help="e, both contacts",
    )
    develop.add_argument(
        "--seed",
        type=bounded(int, "conveying.seeds[]"),
        required=True,
        help="seed of the insertion",
    )
    develop.add_argument(
        "--time-step",
        type=bounded(float, "dem.scene.time_step"),
        default=None,
        help="DEM time step, s (default: the settings')",
    )
    develop.add_argument(
        "--checkpoint", type=Path, default=None, help="checkpoint file (deleted on success)"
    )
    develop.add_argument("--out", type=Path, required=True, help="netCDF file to write")
    develop.set_defaults(handler=_develop)

    bench = subparsers.add_parser(
        "coupled-benchmark", help="cost and error of the coupled CFD-DEM step"
    )
    add_config_source(bench, "dem.scene, gas (without gas.benchmark), conveying.benchmark")
    bench.add_argument("--out", type=Path, required=True, help="netCDF file to write")
    bench.set_defaults(handler=_coupled_benchmark)
