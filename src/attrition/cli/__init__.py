"""The ``attrition`` command line: ``attrition <verb> ...``, one verb per pipeline step.

Each verb lives in a module of :mod:`attrition.cli` that defines ``register(subparsers)``;
the verb's handler adapts its arguments to one package function. The Snakemake rules call these
verbs, and so can a user by hand.

A process that runs one verb registers (and so imports) that verb's module only
(:data:`VERB_MODULES`); ``attrition --help`` and an unknown verb register them all. The verb
modules import at their top only what every verb of theirs needs, the rest in the handler that
uses it, so that a pipeline step does not pay for the other stages' libraries at start-up.
"""

from __future__ import annotations

import argparse
import importlib
import re
import sys
from collections.abc import Sequence
from typing import Final

VERB_MODULES: Final = {
    "series-benchmark": "attrition.cli.model",
    "pde-verification": "attrition.cli.model",
    "model-limits": "attrition.cli.model",
    "plot-model": "attrition.cli.model",
    "evaluate": "attrition.cli.model",
    "digitise": "attrition.cli.literature",
    "digitise-image": "attrition.cli.literature",
    "fit": "attrition.cli.literature",
    "plot-literature": "attrition.cli.literature",
    "gas-benchmark": "attrition.cli.gas",
    "dem-benchmark": "attrition.cli.dem",
    "develop": "attrition.cli.conveying",
    "coupled-benchmark": "attrition.cli.conveying",
    "bend": "attrition.cli.bend",
    "fit-bend": "attrition.cli.bend",
    "plot-bend": "attrition.cli.bend",
    "animate": "attrition.cli.bend",
    "sweep-summary": "attrition.cli.sweep",
    "sweep-laws": "attrition.cli.sweep",
    "plot-sweep": "attrition.cli.sweep",
    "realism-summary": "attrition.cli.realism",
    "plot-realism": "attrition.cli.realism",
    "compare": "attrition.cli.compare",
    "inspect": "attrition.cli.inspect",
    "report-table": "attrition.cli.report",
    "fit-psd": "attrition.cli.psd",
    "export-vtk": "attrition.cli.export",
    "stability-atlas": "attrition.cli.stability",
    "plot-stability": "attrition.cli.stability",
    "crosscheck-liggghts": "attrition.cli.crosscheck",
    "plot-crosscheck": "attrition.cli.crosscheck",
    "pile-benchmark": "attrition.cli.pile",
}
"""Each verb and the module that registers it (a test checks this against the modules)."""

COMMAND_MODULES: Final = tuple(dict.fromkeys(VERB_MODULES.values()))
"""The verb modules, in the order ``attrition --help`` lists their verbs."""


class Parser(argparse.ArgumentParser):
    """An argument parser that reads every negative number (``-5``, ``-1e-3``, ``-.5``,
    ``-inf``) as a value, never as an option: argparse's own test knows ``-5`` and ``-0.5`` but
    not ``-1e-3``, so ``--D -1e-3`` was "expected one argument". The verbs' parsers are made of
    this class too (``add_subparsers`` makes its parsers of the parent's class)."""

    NEGATIVE_NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^-(inf|infinity|nan)$", re.I)

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = self.NEGATIVE_NUMBER


def build_parser(argv: Sequence[str] | None = None) -> argparse.ArgumentParser:
    """The parser of every verb or, when ``argv`` starts with a known verb, of that verb's
    module only (the other modules are not imported)."""
    parser = Parser(
        prog="attrition",
        description="Granular attrition as diffusion in particle-size space (Lim & Wang 2005).",
    )
    subparsers = parser.add_subparsers(dest="verb", required=True, metavar="<verb>")
    verb = argv[0] if argv else None
    modules = (VERB_MODULES[verb],) if verb in VERB_MODULES else COMMAND_MODULES
    for name in modules:
        importlib.import_module(name).register(subparsers)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    parser = build_parser(argv)
    args = parser.parse_args(argv)
    try:
        return int(args.handler(args) or 0)
    except (ValueError, OSError) as exc:  # InputError (a ValueError) and unwritable outputs
        print(f"attrition {args.verb}: error: {exc}", file=sys.stderr)
        return 2
