"""Verb of the bend's pile as a benchmark scene (issue 27, item 2).

``attrition pile-benchmark --settings '<json>' --out X.nc [--workdir DIR] [--liggghts PATH]``
    the dem.scene particles packed by a body force against a wall closing the top of the pipe,
    no gas, then this engine (one thread) and LIGGGHTS timed over the same steps from that same
    pile (:mod:`attrition.dem.pile`); needs the ``liggghts`` program
    (``scripts/install_liggghts.sh``).
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

from attrition.cli.common import add_config_source, add_liggghts_arguments, settings_from_args
from attrition.io.netcdf import write_dataset
from attrition.io.settings import as_config


def _pile_benchmark(args: argparse.Namespace) -> int:
    from attrition.dem.pile import EQUATIONS, pile_benchmark

    dem = settings_from_args(args).dem
    if dem is None or dem.pile is None:
        raise ValueError("pile-benchmark needs the settings' dem.scene and dem.pile")

    def progress(line: str) -> None:
        print(f"pile-benchmark: {line}", file=sys.stderr, flush=True)

    with tempfile.TemporaryDirectory(prefix="liggghts_pile_") as scratch:
        ds = pile_benchmark(
            dem.scene, dem.pile, workdir=args.workdir or Path(scratch), program=args.liggghts,
            progress=progress,
        )  # fmt: skip
    write_dataset(
        ds,
        args.out,
        title=(
            "The bend's pile as a benchmark scene: this DEM engine (one thread) against "
            "LIGGGHTS 3.8, the same pile, the same steps"
        ),
        config={"dem": {"scene": as_config(dem.scene), "pile": as_config(dem.pile)}},
        equations=EQUATIONS,
    )
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "pile-benchmark",
        help="the bend's pile against the top wall, timed in this engine and in LIGGGHTS",
        description=(
            "The particles of config 'dem.scene' packed by the body force of 'dem.pile' against "
            "a wall closing the top of the pipe (no gas), then this engine on one thread and "
            "LIGGGHTS timed over the same steps from that same pile: particle-steps per second "
            "of both (median of the repeats), their ratio, and the contacts per particle of "
            "both runs."
        ),
    )
    add_liggghts_arguments(p)
    add_config_source(p, "dem (scene and pile)")
    p.set_defaults(handler=_pile_benchmark)
