"""Verbs of the cross-check against LIGGGHTS (issue 14, item 7).

``attrition crosscheck-liggghts --settings '<json>' --out X.nc [--workdir DIR] [--liggghts PATH]``
    the pipe scene of ``dem.scene`` without gas, from the same initial state, in this engine
    (the study's contact law ``dem.contact``, each of LIGGGHTS's choices, all of them) and in
    LIGGGHTS (:mod:`attrition.dem.crosscheck`); needs the ``liggghts`` program
    (``scripts/install_liggghts.sh``).
``attrition plot-crosscheck liggghts X.nc --out X.png``
    its figure (:mod:`attrition.figures.crosscheck`).
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import tempfile
from pathlib import Path

from attrition.cli.common import (
    add_config_source,
    add_liggghts_arguments,
    add_plot_verb,
    settings_from_args,
)
from attrition.io.netcdf import write_dataset
from attrition.io.settings import as_config


def _crosscheck(args: argparse.Namespace) -> int:
    from attrition.dem import liggghts
    from attrition.dem.benchmark import benchmark_scene
    from attrition.dem.crosscheck import EQUATIONS, crosscheck
    from attrition.dem.scene import (
        ContactLaw,
        accepted_time_step,
        insert_particles,
        time_step_limit,
    )

    dem = settings_from_args(args).dem
    if dem is None or dem.crosscheck is None:
        raise ValueError("crosscheck-liggghts needs the settings' dem.scene and dem.crosscheck")
    program = args.liggghts or liggghts.executable()
    if program is None:
        raise FileNotFoundError(
            "liggghts is not on PATH: install it with scripts/install_liggghts.sh (as root)"
        )
    law = ContactLaw.from_settings(dem)
    scene, insertion = benchmark_scene(dem.scene, dem.scene.n_particles, law.contact, law.material)
    state = insert_particles(scene, **insertion)
    # the Hertz law's guard may need a shorter step than the configured one
    radius = 0.5 * dem.scene.diameter
    limit = time_step_limit(scene, float(state.mass.min()), radius_min=radius)[1]
    scene = dataclasses.replace(scene, time_step=accepted_time_step(scene.time_step, limit))

    def progress(line: str) -> None:
        print(f"crosscheck-liggghts: {line}", file=sys.stderr, flush=True)

    with tempfile.TemporaryDirectory(prefix="liggghts_") as scratch:
        workdir = args.workdir or Path(scratch)
        ds = crosscheck(
            scene, state, dem.crosscheck, seed=dem.scene.seed, workdir=workdir,
            program=program, progress=progress,
        )  # fmt: skip
    write_dataset(
        ds,
        args.out,
        title=(
            "This DEM engine against LIGGGHTS 3.8 on the pipe scene without gas, "
            f"contact {law.label}"
        ),
        config={
            "dem": {
                "scene": as_config(dem.scene),
                "contact": as_config(law.contact),
                **({"materials": as_config(dem.materials)} if law.material else {}),
                "crosscheck": as_config(dem.crosscheck),
            }
        },
        equations=EQUATIONS,
    )
    return 0


def _figure():
    from attrition.figures.crosscheck import crosscheck_figure

    return crosscheck_figure


def register(subparsers: argparse._SubParsersAction) -> None:
    check = subparsers.add_parser(
        "crosscheck-liggghts",
        help="the pipe scene without gas in this engine and in LIGGGHTS, same initial state",
    )
    add_liggghts_arguments(check)
    add_config_source(check, "dem")
    check.set_defaults(handler=_crosscheck)
    add_plot_verb(
        subparsers,
        "plot-crosscheck",
        help="the figure of the cross-check against LIGGGHTS",
        figures={"liggghts": _figure},
    )
