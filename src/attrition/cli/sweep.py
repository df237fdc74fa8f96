"""Verbs of the sweep (what sets D).

``attrition sweep-summary --bends B1.nc B2.nc ... --developed S1.nc S2.nc ... --settings '<json>'
--out results/sweep/summary.nc``
    every sweep run's D estimators and the flow and impact quantities D might depend on
    (:func:`attrition.sweep.summary.sweep_summary`); bend run i started from developed state i;
    the settings hold ``dem.scene``, ``conveying.development`` and ``bend``.
``attrition sweep-laws results/sweep/summary.nc --out results/sweep/laws.nc``
    laws of D against granular temperature by AIC, the variance each candidate explains, the
    gas velocity closest to the paper's D (:func:`attrition.sweep.laws.sweep_analysis`).
``attrition plot-sweep temperature|velocity results/sweep/summary.nc --laws laws.nc --out X.png``
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from attrition.cli.common import add_config_source, bounded, save_figure, section_from_args
from attrition.io.netcdf import read_dataset, write_dataset
from attrition.io.settings import (
    BendFitSettings,
    BendSettings,
    DemSceneSettings,
    DevelopmentSettings,
)

FIGURES = ("temperature", "velocity")


@dataclass(frozen=True)
class SummaryInputs:
    """What a summary of bend runs reads (``sweep-summary``, ``realism-summary``): the bend runs
    and their developed states, the fit settings and the measures of
    :func:`attrition.sweep.summary.sweep_summary`, and the config they record."""

    runs: list
    developed: list
    fit: BendFitSettings
    measures: dict[str, float]
    config: dict[str, Any]


def summary_inputs(args: argparse.Namespace) -> SummaryInputs:
    """The :class:`SummaryInputs` of a summary verb's ``--bends``, ``--developed`` and
    settings (``dem.scene``, ``conveying.development``, ``bend``)."""
    scene = section_from_args(args, "dem.scene", DemSceneSettings)
    development = section_from_args(args, "conveying.development", DevelopmentSettings)
    bend = section_from_args(args, "bend", BendSettings)
    if bend.fit is None:
        raise ValueError("--settings: bend.fit is missing (the summary's fits are the bend's)")
    measures = {
        "pipe_length": scene.pipe_length,
        "pipe_diameter": scene.pipe_diameter,
        "near_wall_distance": bend.near_wall_distance,
        "developed_window": development.developed_window,
        "chipping_speed": bend.ghadiri.chipping_speed,
        "fragmentation_speed": bend.ghadiri.fragmentation_speed,
    }
    config = {
        "bends": [str(p) for p in args.bends],
        "developed": [str(p) for p in args.developed],
        "dem": {"scene": scene},
        "conveying": {"development": development},
        "bend": bend,
    }
    runs = [read_dataset(p) for p in args.bends]
    developed = [read_dataset(p) for p in args.developed]
    return SummaryInputs(runs, developed, bend.fit, measures, config)


def _summary(args: argparse.Namespace) -> int:
    from attrition.sweep.summary import sweep_summary  # lmfit: this verb only

    given = summary_inputs(args)
    runs = given.runs
    summary = sweep_summary(runs, given.developed, given.fit, **given.measures)
    flagged = {
        name: int((summary.has_run - summary[name]).clip(min=0).sum())
        for name in ("conveys", "attrites", "levelled_off", "developed_flag")
    }
    print(
        f"sweep-summary: {len(runs)} runs over {summary.sizes['velocity']} velocities x "
        f"{summary.sizes['restitution']} restitutions x {summary.sizes['seed']} seeds; runs "
        f"that do not convey / attrite / level off / develop: {flagged['conveys']} / "
        f"{flagged['attrites']} / {flagged['levelled_off']} / {flagged['developed_flag']}",
        file=sys.stderr,
    )
    write_dataset(
        summary,
        args.out,
        title="The sweep: D and the flow and impact quantities of every run",
        config=given.config,
        equations=("Eq. 3 (D fitted to W'(t) of each bend run)",),
    )
    return 0


def _laws(args: argparse.Namespace) -> int:
    from attrition.sweep.laws import sweep_analysis  # lmfit: this verb only

    summary = read_dataset(args.input)
    analysis = sweep_analysis(summary)
    print(analysis_table(analysis), file=sys.stderr)
    write_dataset(
        analysis,
        args.out,
        title="What sets D: laws against granular temperature, explained variance, best U",
        config={"input": str(args.input)},
        equations=("Eq. 3 (the D of each run)",),
    )
    return 0


def analysis_table(analysis) -> str:
    """The analysis as plain text: explained variance per candidate, laws per temperature, the
    best velocity per estimate."""
    lines = [
        f"seed scatter of log10 D: {float(analysis.seed_scatter_log10):.3f}",
        "candidate                                 R^2  R^2 with e    slope   runs",
    ]
    for name in analysis.candidate.values:
        row = analysis.sel(candidate=name)
        lines.append(
            f"{name:<40} {float(row.variance_explained):6.3f} "
            f"{float(row.variance_explained_with_restitution):11.3f} "
            f"{float(row.variance_slope):8.3f} {int(row.variance_points):6d}"
        )
    for T in analysis.temperature.values:
        for law in analysis.law.values:
            row = analysis.sel(temperature=T, law=law)
            lines.append(
                f"{T} {law}: delta AIC {float(row.law_delta_aic):.2f}, weight "
                f"{float(row.law_weight):.3f}, rms {float(row.law_rms):.3f} (log10 D)"
            )
    for name in analysis.estimate.values:
        row = analysis.sel(estimate=name)
        lines.append(
            f"{name}: best U {float(row.best_velocity):.3g} m/s (grid "
            f"{float(row.best_grid_velocity):g}), rms log10 {float(row.best_rms_log10):.3f}"
        )
    return "\n".join(lines)


def _plot(args: argparse.Namespace) -> int:
    from attrition.figures import sweep as figures

    summary = read_dataset(args.input)
    laws = read_dataset(args.laws)
    draw = {"temperature": figures.temperature_figure, "velocity": figures.velocity_figure}
    figure = draw[args.figure](summary, laws)
    save_figure(figure, args, "sweep.figures")
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    summary = subparsers.add_parser(
        "sweep-summary", help="every sweep run's D and what it might depend on, one file"
    )
    summary.add_argument("--bends", type=Path, nargs="+", required=True, help="bend runs")
    summary.add_argument(
        "--developed",
        type=Path,
        nargs="+",
        required=True,
        help="the developed state of each bend run, in the same order",
    )
    add_config_source(summary, "dem.scene, conveying.development and bend")
    summary.add_argument("--out", type=Path, required=True, help="netCDF file to write")
    summary.set_defaults(handler=_summary)

    laws = subparsers.add_parser(
        "sweep-laws", help="laws of D against granular temperature, explained variance, best U"
    )
    laws.add_argument("input", type=Path, help="the summary of `attrition sweep-summary`")
    laws.add_argument("--out", type=Path, required=True, help="netCDF file to write")
    laws.set_defaults(handler=_laws)

    plot = subparsers.add_parser(
        "plot-sweep", help="D against granular temperature, or against the gas velocity"
    )
    plot.add_argument("figure", choices=FIGURES)
    plot.add_argument("input", type=Path, help="the summary of `attrition sweep-summary`")
    plot.add_argument("--laws", type=Path, required=True, help="the file of `sweep-laws`")
    plot.add_argument("--out", type=Path, required=True, help="PNG file to write")
    plot.add_argument(
        "--dpi",
        type=bounded(int, "sweep.figures.dpi"),
        default=None,
        help="resolution (overrides the settings)",
    )
    add_config_source(plot, "sweep.figures")
    plot.set_defaults(handler=_plot)
