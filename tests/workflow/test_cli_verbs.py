"""Which verbs the command line registers, and what a verb imports to start.

The pipeline starts some fifty ``attrition <verb>`` processes; each registers its own verb's
module only (``cli.VERB_MODULES``), and the verb modules leave the other verbs' libraries for
their handlers, so that a step does not pay for every stage at start-up.
"""

from __future__ import annotations

import argparse
import importlib
import os
import pkgutil
import subprocess
import sys
from pathlib import Path

import pytest

from attrition import cli, fitting

SRC = Path(__file__).resolve().parents[2] / "src"


def _verbs(parser: argparse.ArgumentParser) -> set[str]:
    (action,) = (a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return set(action.choices)


def _registered_by(module: str) -> set[str]:
    parser = argparse.ArgumentParser()
    importlib.import_module(module).register(parser.add_subparsers())
    return _verbs(parser)


def test_the_verb_table_is_what_each_module_registers():
    registered = {verb: module for module in cli.COMMAND_MODULES for verb in _registered_by(module)}
    assert registered == cli.VERB_MODULES
    assert _verbs(cli.build_parser()) == set(cli.VERB_MODULES)


def test_every_module_with_verbs_is_in_the_table():
    modules = [f"{cli.__name__}.{m.name}" for m in pkgutil.iter_modules(cli.__path__)]
    with_verbs = {
        name
        for name in modules
        if not name.endswith("__main__") and hasattr(importlib.import_module(name), "register")
    }
    assert with_verbs == set(cli.COMMAND_MODULES)


@pytest.mark.parametrize("argv", [[], ["--help"], ["-h", "bend"], ["no-such-verb"]])
def test_help_and_an_unknown_verb_get_every_verb(argv):
    assert _verbs(cli.build_parser(argv)) == set(cli.VERB_MODULES)


def test_a_verb_gets_the_verbs_of_its_module_only():
    for verb, module in cli.VERB_MODULES.items():
        expected = {v for v, m in cli.VERB_MODULES.items() if m == module}
        assert _verbs(cli.build_parser([verb, "--out", "x.nc"])) == expected, verb


def test_an_unknown_verb_is_refused_with_the_list_of_verbs(capsys):
    with pytest.raises(SystemExit) as exit_:
        cli.main(["no-such-verb"])
    assert exit_.value.code == 2
    assert "develop" in capsys.readouterr().err


def test_every_name_of_the_fitting_package_resolves():
    """``attrition.fitting`` imports its fitting code on first use (the verbs that only offer the
    models as choices do not import lmfit): each name it exports is there."""
    for name in fitting.__all__:
        assert getattr(fitting, name) is not None, name
    with pytest.raises(AttributeError):
        _ = fitting.no_such_name


# What a verb's process must not import to start: other stages' libraries (with every module
# registered, --help checks that no verb module imports lmfit or matplotlib at its top).
NOT_IMPORTED = {
    "develop": ("lmfit", "matplotlib", "scipy.optimize", "attrition.model"),
    "bend": ("lmfit", "matplotlib", "scipy.optimize", "scipy.spatial", "attrition.model"),
    "plot-model": ("lmfit", "numba", "attrition.model"),
    "--help": ("lmfit", "matplotlib"),
}


@pytest.mark.parametrize("verb", sorted(NOT_IMPORTED))
def test_a_verb_starts_without_the_other_stages_libraries(verb):
    code = (
        "import sys; from attrition.cli import build_parser; "
        f"build_parser([{verb!r}]); print(' '.join(sys.modules))"
    )
    path = os.pathsep.join(p for p in (str(SRC), os.environ.get("PYTHONPATH")) if p)
    result = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        check=True,
        env={**os.environ, "PYTHONPATH": path},
    )
    imported = set(result.stdout.split())
    assert imported & set(NOT_IMPORTED[verb]) == set()
