"""Verbs of the stability atlas.

``attrition stability-atlas <solver> --scale full|reduced --settings '<json>' --out X.nc``
    the atlas of one solver (:mod:`attrition.stability`), from the configuration sections the
    solver's module names in its ``SECTIONS``;
``attrition plot-stability <solver> X.nc --out X.png``
    its figure (:mod:`attrition.figures.stability`).
"""

from __future__ import annotations

import argparse
import importlib
from pathlib import Path

from attrition.cli.common import add_config_source, add_plot_verb, section_from_args
from attrition.io.netcdf import write_dataset
from attrition.stability import ATLASES, SCALES


def _atlas(args: argparse.Namespace) -> int:
    module = importlib.import_module(f"attrition.stability.{args.solver}")

    read: dict[str, object] = {}

    def section(path: str, cls: type) -> object:
        read[path] = section_from_args(args, path, cls)
        return read[path]

    ds = module.atlas_from_settings(section, scale=args.scale)
    # an atlas names its title and equations in attrs "title" and "equations" (a list)
    title = ds.attrs.pop("title", f"Stability atlas: {args.solver}")
    equations = tuple(ds.attrs.pop("equations", ()))
    write_dataset(
        ds,
        args.out,
        title=title,
        config={"stability": {"solver": args.solver, "scale": args.scale}, **read},
        equations=equations,
    )
    return 0


def _figure(solver: str):
    def load():
        return importlib.import_module(f"attrition.figures.stability.{solver}").plot

    return load


def register(subparsers: argparse._SubParsersAction) -> None:
    atlas = subparsers.add_parser(
        "stability-atlas", help="where one solver fails against where its guard refuses"
    )
    atlas.add_argument("solver", choices=list(ATLASES))
    atlas.add_argument("--scale", choices=list(SCALES), default="full")
    atlas.add_argument("--out", type=Path, required=True, help="netCDF file to write")
    add_config_source(atlas, "configuration")
    atlas.set_defaults(handler=_atlas)
    add_plot_verb(
        subparsers,
        "plot-stability",
        help="the figure of one stability atlas",
        figures={solver: _figure(solver) for solver in ATLASES},
        figure_settings="stability.figures",
    )
