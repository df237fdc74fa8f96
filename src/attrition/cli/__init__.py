"""The ``attrition`` command line: ``attrition <verb> ...``, one verb per pipeline step.

Each verb lives in a module of :mod:`attrition.cli` that defines ``register(subparsers)``;
the verb's handler adapts its arguments to one package function. The Snakemake rules call these
verbs, and so can a user by hand.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

COMMAND_MODULES = (
    "attrition.cli.model",
    "attrition.cli.literature",
    "attrition.cli.gas",
    "attrition.cli.dem",
    "attrition.cli.conveying",
    "attrition.cli.bend",
    "attrition.cli.compare",
)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="attrition",
        description="Granular attrition as diffusion in particle-size space (Lim & Wang 2005).",
    )
    subparsers = parser.add_subparsers(dest="verb", required=True, metavar="<verb>")
    for name in COMMAND_MODULES:
        importlib.import_module(name).register(subparsers)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.handler(args) or 0)
    except (ValueError, FileNotFoundError) as exc:
        print(f"attrition {args.verb}: error: {exc}", file=sys.stderr)
        return 2
