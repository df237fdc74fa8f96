"""Pieces every verb module shares."""

from __future__ import annotations

import argparse
import json
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import xarray as xr
from matplotlib.figure import Figure

from attrition.io.config import load_config
from attrition.io.netcdf import read_dataset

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


def add_config_source(parser: argparse.ArgumentParser, sections: str) -> None:
    """``--config FILE`` (validated) or ``--settings JSON`` (``sections`` of it, from a rule)."""
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument("--config", type=Path, help="config/config.yaml (validated)")
    source.add_argument(
        "--settings", help=f"the {sections} sections as JSON (as the rules pass them)"
    )


def config_from_args(args: argparse.Namespace) -> dict[str, Any]:
    """The configuration named by :func:`add_config_source`'s options."""
    return load_config(args.config) if args.config else json.loads(args.settings)


def add_fit_options(
    parser: argparse.ArgumentParser, *, models: Sequence[str], default: Sequence[str], help: str
) -> None:
    """``--model``, ``--confidence`` and ``--profile-threshold`` of every fitting verb."""
    parser.add_argument(
        "--model", nargs="+", choices=list(models), default=list(default), help=help
    )
    parser.add_argument("--confidence", type=float, default=0.95, help="confidence level")
    parser.add_argument(
        "--profile-threshold",
        type=float,
        default=0.25,
        help="relative half-width of the covariance interval above which lmfit's "
        "profile-likelihood conf_interval is used instead",
    )
