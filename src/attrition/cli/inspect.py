"""Verb ``inspect``: a one-screen summary of each result file of the pipeline named.

``attrition inspect results/fits/bend.nc [more paths ...] [--width 100] [--all]``
    For each path, in the order given, separated by a blank line:

    * a result file: its ``file:`` and ``title:`` lines, its kind and its headline numbers
      first (chosen by what the file holds, :mod:`attrition.io.inspect`: a fit of the paper's
      reported curve says "reported curve, not data"; a benchmark gives its rates, timings and
      errors), then its provenance (source, git commit, config digest, creation time,
      equations, complete flag), its dimensions and its variables (dims, units, long_name).
      The summary fits one screen (40 lines): the variable listing is capped, with a line
      saying how many were left out; ``--all`` lists every variable (and every headline row
      and equation). Lines keep within ``--width`` (default 100) by breaking between entries
      and shortening only descriptive text (long_name): a number is never cut;
    * a directory: a ``directory:`` line saying it is a directory, not a result file, then the
      ``.nc`` files in it and its subfolders that hold some (with how many), to inspect by
      name (``attrition inspect DIR/*.nc``); it is not inspected, and is no error;
    * a path that is missing, unreadable, not netCDF or cannot be summarised: one error line
      on stderr naming it (``attrition inspect: error: PATH: ...``); the other paths are still
      reported, and the exit status is 2 if any path failed (0 otherwise).
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from attrition.io.inspect import LINES, WIDTH, summary

_SMALLEST_WIDTH = 20


def open_result(path: Path):
    """The file's Dataset, loaded (incomplete files too: the summary says so).

    Raises FileNotFoundError (missing), PermissionError (unreadable), IsADirectoryError or
    ValueError (not a netCDF file), each naming ``path``.
    """
    import xarray as xr

    if path.is_dir():
        raise IsADirectoryError(f"{path}: a directory, not a result file")
    if not path.exists():
        raise FileNotFoundError(f"{path}: no such result file")
    if not path.is_file():
        raise ValueError(f"{path}: not a regular file, so not a result file")
    if not os.access(path, os.R_OK):
        raise PermissionError(f"{path}: cannot be read (permission denied)")
    try:
        with xr.open_dataset(path, engine="netcdf4") as ds:
            return ds.load()
    except PermissionError as exc:
        raise PermissionError(f"{path}: cannot be read ({exc})") from exc
    except Exception as exc:  # netCDF4 and xarray raise many kinds
        raise ValueError(f"{path}: not a netCDF result file ({exc})") from exc


def directory_listing(path: Path, *, full: bool = False) -> str:
    """What ``inspect`` prints for a directory: that it is one, and the ``.nc`` files in it
    (hidden ones, such as a killed write's temporary files, left out) and its subfolders that
    hold some, at most :data:`~attrition.io.inspect.LINES` lines unless ``full``."""
    entries = sorted(path.iterdir(), key=lambda p: p.name)
    files = [p.name for p in entries if p.suffix == ".nc" and p.is_file() and p.name[0] != "."]
    folders = []
    for sub in entries:
        if sub.is_dir() and sub.name[0] != ".":
            count = sum(1 for p in sub.rglob("*.nc") if p.is_file() and p.name[0] != ".")
            if count:
                folders.append(f"{sub.name}/ ({count} .nc files)")
    lines = [f"directory: {path}", "  a directory, not a result file: inspect its files by name"]
    if files:
        lines.append(f"  its .nc result files ({len(files)}; attrition inspect {path}/*.nc):")
        lines += [f"    {name}" for name in files]
    else:
        lines.append("  no .nc result files in it")
    if folders:
        lines.append(f"  its subfolders with .nc files ({len(folders)}):")
        lines += [f"    {folder}" for folder in folders]
    if not full and len(lines) > LINES:
        left = len(lines) - (LINES - 1)
        lines = [*lines[: LINES - 1], f"    ... {left} more lines (--all shows them)"]
    return "\n".join(lines)


def _report(path: Path, args: argparse.Namespace) -> str:
    if path.is_dir():
        return directory_listing(path, full=args.all)
    ds = open_result(path)
    try:
        return summary(ds, name=str(path), width=args.width, full=args.all)
    except Exception as exc:  # one odd file must not hide the others
        raise ValueError(f"{path}: cannot be summarised ({type(exc).__name__}: {exc})") from exc


def _inspect(args: argparse.Namespace) -> int:
    failed = 0
    shown = 0
    try:
        for path in args.files:
            try:
                text = _report(path, args)
            except (OSError, ValueError) as exc:
                failed += 1
                sys.stdout.flush()  # keep the order of the paths on a terminal
                print(f"attrition {args.verb}: error: {exc}", file=sys.stderr, flush=True)
                continue
            print(("\n" if shown else "") + text, flush=True)
            shown += 1
    except BrokenPipeError:  # `attrition inspect ... | head`: the reader has what it wanted
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
    return 2 if failed else 0


def _width(text: str) -> int:
    width = int(text)
    if width < _SMALLEST_WIDTH:
        raise argparse.ArgumentTypeError(f"must be at least {_SMALLEST_WIDTH}, got {width}")
    return width


def register(subparsers: argparse._SubParsersAction) -> None:
    inspect = subparsers.add_parser(
        "inspect",
        help="summarise result files: headline numbers, provenance, variables",
        description=(
            "Summarise each result file named, in one screen: its headline numbers first, then "
            "its provenance, dimensions and variables. A directory is not inspected: its .nc "
            "files are listed. A path that fails (missing, unreadable, not netCDF) gets an "
            "error line naming it; the others are still reported; exit status 2 if any failed."
        ),
    )
    inspect.add_argument(
        "files", type=Path, nargs="+", metavar="PATH",
        help="netCDF result file(s); a directory lists its .nc files",
    )  # fmt: skip
    inspect.add_argument(
        "--width", type=_width, default=WIDTH,
        help=f"keep lines to this width, never cutting a number (default {WIDTH})",
    )  # fmt: skip
    inspect.add_argument(
        "--all", action="store_true",
        help=f"every variable, headline row and equation (default: one screen, {LINES} lines)",
    )  # fmt: skip
    inspect.set_defaults(handler=_inspect)
