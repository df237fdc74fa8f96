"""Pieces every verb module shares."""

from __future__ import annotations

import argparse
from collections.abc import Callable, Mapping
from pathlib import Path

import xarray as xr
from matplotlib.figure import Figure

from attrition.netcdf import read_dataset

FigureFunction = Callable[[xr.Dataset], Figure]


def add_plot_verb(
    subparsers: argparse._SubParsersAction,
    verb: str,
    *,
    help: str,
    figures: Mapping[str, Callable[[], FigureFunction]],
    input_help: str = "netCDF result to draw",
) -> None:
    """Register ``attrition <verb> <figure> <input.nc> --out <png>``.

    ``figures`` maps each figure's name to a function returning its drawing function, so that
    matplotlib is imported only when a figure is drawn.
    """

    def handler(args: argparse.Namespace) -> int:
        draw = figures[args.figure]()
        figure = draw(read_dataset(args.input))
        args.out.parent.mkdir(parents=True, exist_ok=True)
        figure.savefig(args.out, dpi=args.dpi)
        return 0

    plot = subparsers.add_parser(verb, help=help)
    plot.add_argument("figure", choices=list(figures))
    plot.add_argument("input", type=Path, help=input_help)
    plot.add_argument("--out", type=Path, required=True, help="PNG file to write")
    plot.add_argument("--dpi", type=int, default=150)
    plot.set_defaults(handler=handler)
