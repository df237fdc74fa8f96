"""Pieces every verb module shares: the one way a verb receives its configuration, plots, fits.

Every verb that depends on the configuration takes it the same way (:func:`add_config_source`):
``--settings JSON`` (the sections the step depends on, as the Snakemake rules pass them, so that a
rule reruns exactly when one of those keys changes) or ``--config FILE`` (a whole, validated
configuration file, for use by hand; the default is this checkout's ``config/config.yaml``). Both
become :class:`attrition.io.settings.StudySettings` through :func:`settings_from_args`.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeVar

import xarray as xr

from attrition.fitting.names import ROBUST
from attrition.io.netcdf import read_dataset
from attrition.io.settings import (
    FigureSettings,
    FitSettings,
    StudySettings,
    section,
    study_settings,
)

if TYPE_CHECKING:  # matplotlib is imported when a figure is drawn, not by every verb
    from matplotlib.figure import Figure

T = TypeVar("T")

FigureFunction = Callable[[xr.Dataset], "Figure"]


def bounded(kind: Callable[[str], T], key: str) -> Callable[[str], T]:
    """The ``type=`` of an option that stands for the config key ``key`` (dotted, ``[]`` for a
    list's item): the text read as ``kind``, then held to the schema's bound for that key
    (:func:`attrition.io.config.bound_problem`), so that argparse refuses it, naming the option,
    before the verb does anything."""

    def read(text: str) -> T:
        from attrition.io.config import bound_problem  # yaml and jsonschema: only when given

        value = kind(text)
        problem = bound_problem(value, key)
        if problem is not None:
            raise argparse.ArgumentTypeError(problem)
        return value

    read.__name__ = getattr(kind, "__name__", "value")  # argparse's "invalid float value"
    return read


def add_liggghts_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of a verb that runs LIGGGHTS beside this engine: ``--out`` (the netCDF file),
    ``--workdir`` (LIGGGHTS's decks, data files and dumps) and ``--liggghts`` (the program)."""
    parser.add_argument("--out", type=Path, required=True, help="netCDF file to write")
    parser.add_argument(
        "--workdir", type=Path, default=None,
        help="folder for LIGGGHTS's decks, data files and dumps (default: a temporary one)",
    )  # fmt: skip
    parser.add_argument("--liggghts", default=None, help="the liggghts program (default: PATH)")


def add_config_source(parser: argparse.ArgumentParser, sections: str) -> None:
    """``--settings JSON`` (``sections`` of the configuration) or ``--config FILE``."""
    source = parser.add_mutually_exclusive_group()
    source.add_argument(
        "--config",
        type=Path,
        help="a whole configuration file, validated (default: config/config.yaml)",
    )
    source.add_argument(
        "--settings", help=f"the {sections} sections as JSON (as the rules pass them)"
    )


def _config_source(args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    """The configuration mapping named by :func:`add_config_source`'s options, and its name."""
    if args.settings:
        return json.loads(args.settings), "--settings"
    # here: the rules pass --settings, and need not import jsonschema and yaml
    from attrition.io.config import default_config_path, load_config

    path = args.config or default_config_path()
    return load_config(path), str(path)


def settings_from_args(args: argparse.Namespace) -> StudySettings:
    """The typed settings named by :func:`add_config_source`'s options."""
    config, source = _config_source(args)
    return study_settings(config, source=source)


def section_from_args(args: argparse.Namespace, path: str, cls: type[T]) -> T:
    """One section (dotted ``path``, such as ``bend.fit``) of the configuration source, as
    ``cls``: for a verb that depends on that section only, where the rule passes nothing else
    (so that editing a fit option reruns the fits, not the runs)."""
    config, source = _config_source(args)
    return section(config, path, cls, source=source)


def save_figure(figure: Figure, args: argparse.Namespace, figure_settings: str | None) -> None:
    """Write ``figure`` to ``args.out`` at ``args.dpi``, or else at the resolution of the
    :class:`FigureSettings` section ``figure_settings`` (a dotted path such as ``bend.figures``)
    of the verb's configuration source, or else 150."""
    resolution = args.dpi
    if resolution is None and figure_settings is not None:
        resolution = section_from_args(args, figure_settings, FigureSettings).dpi
    elif resolution is None:
        resolution = 150
    args.out.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(args.out, dpi=resolution)


def add_plot_verb(
    subparsers: argparse._SubParsersAction,
    verb: str,
    *,
    help: str,
    figures: Mapping[str, Callable[[], FigureFunction]],
    figure_settings: str | None = None,
    input_help: str = "netCDF result to draw",
) -> None:
    """Register ``attrition <verb> <figure> <input.nc> --out <png>``.

    ``figures`` maps each figure's name to a function returning its drawing function, so that
    matplotlib is imported only when a figure is drawn. With ``figure_settings`` (the dotted path
    of a :class:`FigureSettings` section, such as ``literature.figures``), the verb takes that
    section of the configuration (:func:`add_config_source`) for the resolution; ``--dpi``
    overrides it by hand. Without, ``--dpi`` defaults to 150.
    """

    def handler(args: argparse.Namespace) -> int:
        draw = figures[args.figure]()
        save_figure(draw(read_dataset(args.input)), args, figure_settings)
        return 0

    plot = subparsers.add_parser(verb, help=help)
    plot.add_argument("figure", choices=list(figures))
    plot.add_argument("input", type=Path, help=input_help)
    plot.add_argument("--out", type=Path, required=True, help="PNG file to write")
    dpi = int if figure_settings is None else bounded(int, f"{figure_settings}.dpi")
    plot.add_argument("--dpi", type=dpi, default=None, help="resolution (overrides the settings)")
    if figure_settings is not None:
        add_config_source(plot, figure_settings)
    plot.set_defaults(handler=handler)


def add_fit_options(
    parser: argparse.ArgumentParser, *, models: Sequence[str], section: str, help: str
) -> None:
    """The configuration source (:func:`add_config_source`) of a fitting verb, whose fit options
    sit at ``section`` (``literature.fit``, ``bend.fit``), and ``--model``, ``--confidence``,
    ``--profile-threshold`` and ``--robust`` to override them by hand
    (:func:`fit_settings_from_args`)."""
    add_config_source(parser, section)
    parser.add_argument(
        "--model",
        nargs="+",
        choices=list(models),
        default=None,
        help=f"{help} (default: {section}.models)",
    )
    parser.add_argument(
        "--confidence",
        type=bounded(float, f"{section}.confidence"),
        default=None,
        help=f"confidence level (default: {section})",
    )
    parser.add_argument(
        "--profile-threshold",
        type=bounded(float, f"{section}.profile_threshold"),
        default=None,
        help="relative half-width of the covariance interval above which the "
        f"profile-likelihood interval is used instead (default: {section})",
    )
    parser.add_argument(
        "--robust",
        choices=list(ROBUST),
        default=None,
        help="none: least squares over every point; outlier-test: leave out the point a "
        "Bonferroni test of the studentized residuals names; bisquare: Tukey's bisquare "
        f"M-estimate, far points weighed less or left out (default: {section})",
    )


def fit_settings_from_args(args: argparse.Namespace, section: str, cls: type[T] = FitSettings) -> T:
    """The fit options (``cls``: :class:`FitSettings` or the bend's
    :class:`BendFitSettings`) at ``section`` of the configuration source, with those given by
    hand in their place (when all four are given to a :class:`FitSettings`, no configuration
    is read)."""
    given = {
        "models": tuple(args.model) if args.model is not None else None,
        "confidence": args.confidence,
        "profile_threshold": args.profile_threshold,
        "robust": args.robust,
    }
    if cls is FitSettings and all(value is not None for value in given.values()):
        return FitSettings(**given)
    settings = section_from_args(args, section, cls)
    return dataclasses.replace(settings, **{k: v for k, v in given.items() if v is not None})
