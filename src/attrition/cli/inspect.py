"""Verb ``inspect``: a one-screen summary of any result file of the pipeline.

``attrition inspect results/fits/bend.nc [--width 100]``
    its title, provenance (source, git commit, config digest, creation time, equations, complete
    flag), dimensions, every variable on one line (dims, units, long_name) and its headline
    numbers, chosen by what the file holds (:mod:`attrition.io.inspect`). A file that is not
    netCDF, or is missing, is an error that names it (exit status 2).
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from attrition.io.inspect import WIDTH, summary


def open_result(path: Path):
    """The file's Dataset, loaded (incomplete files too: the summary says so)."""
    import xarray as xr

    if not path.is_file():
        raise FileNotFoundError(f"{path}: no such result file")
    try:
        with xr.open_dataset(path, engine="netcdf4") as ds:
            return ds.load()
    except (OSError, ValueError) as exc:
        raise ValueError(f"{path}: not a netCDF result file ({exc})") from exc


def _inspect(args: argparse.Namespace) -> int:
    texts = [summary(open_result(path), name=str(path), width=args.width) for path in args.files]
    try:
        print("\n\n".join(texts))
    except BrokenPipeError:  # `attrition inspect ... | head`: the reader has what it wanted
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    inspect = subparsers.add_parser(
        "inspect", help="summarise a result file: provenance, variables, headline numbers"
    )
    inspect.add_argument("files", type=Path, nargs="+", help="netCDF result file(s)")
    inspect.add_argument(
        "--width", type=int, default=WIDTH, help=f"cut lines to this width (default {WIDTH})"
    )
    inspect.set_defaults(handler=_inspect)
