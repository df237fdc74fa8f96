"""Verb ``compare``: do two results trees hold the same numbers?

``attrition compare results_old results_new [--rename OLD=NEW ...] [--ignore GLOB ...]``
    compares every netCDF file of the first tree with the file at the same path of the second
    (after the renames), variable by variable; provenance attributes and timings are left out by
    a rule that the report prints (:mod:`attrition.io.compare`). Exit status 0 when every file
    compared is identical (or within ``--rtol``/``--atol``) and no file is missing, 1 otherwise.
    PNG figures are compared too, for the report only.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from attrition.io.compare import Rules, compare_trees, format_report, parse_rename


def _compare(args: argparse.Namespace) -> int:
    for tree in (args.a, args.b):
        if not tree.is_dir():
            raise FileNotFoundError(f"{tree}: no such results folder")
    rules = Rules(
        ignore=tuple(args.ignore),
        ignore_long_names=tuple(args.ignore_long_name),
        rtol=args.rtol,
        atol=args.atol,
    )
    renames = [parse_rename(text) for text in args.rename]
    report = compare_trees(args.a, args.b, rules=rules, renames=renames, figures=not args.no_png)
    print(format_report(report, rules, verbose=args.verbose))
    return 0 if report.ok else 1


def register(subparsers: argparse._SubParsersAction) -> None:
    compare = subparsers.add_parser(
        "compare", help="compare two results trees variable by variable (exit 1 if they differ)"
    )
    compare.add_argument("a", type=Path, help="first results folder (e.g. the old layout's)")
    compare.add_argument("b", type=Path, help="second results folder")
    compare.add_argument(
        "--rename",
        action="append",
        default=[],
        metavar="OLD=NEW",
        help="map a path of the first tree onto the second: a regular expression matched against "
        r"the whole relative path, and its replacement (\1 for groups); repeatable, the first "
        r"match applies. Example: 'dem/bend_(.*)=bend/bend_\1'",
    )
    compare.add_argument(
        "--ignore",
        action="append",
        default=[],
        metavar="GLOB",
        help="also leave out variables and global attributes whose name matches (repeatable)",
    )
    compare.add_argument(
        "--ignore-long-name",
        action="append",
        default=[],
        metavar="REGEX",
        help="also leave out variables whose long_name matches (repeatable, case-insensitive)",
    )
    compare.add_argument("--rtol", type=float, default=0.0, help="relative tolerance (default 0)")
    compare.add_argument("--atol", type=float, default=0.0, help="absolute tolerance (default 0)")
    compare.add_argument("--no-png", action="store_true", help="leave the figures out")
    compare.add_argument(
        "--verbose", "-v", action="store_true", help="list every variable, not only differences"
    )
    compare.set_defaults(handler=_compare)
