"""Verbs of the realism stage (does D survive a physical contact?).

``attrition realism-summary --bends B1.nc ... --developed S1.nc ... --contacts C1 ...
--settings '<json>' --out results/realism/contact.nc``
    every realism run's D estimators, W'(end), impacts, overlaps and cost per contact choice
    (:func:`attrition.realism.contact.realism_summary`); bend run i started from developed state
    i under contact choice i; the settings hold ``dem.scene``, ``conveying.development`` and
    ``bend``.
``attrition plot-realism contact results/realism/contact.nc --out X.png``
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from attrition.cli.common import add_config_source, save_figure
from attrition.cli.sweep import summary_inputs
from attrition.io.netcdf import read_dataset, write_dataset


def _summary(args: argparse.Namespace) -> int:
    from attrition.realism.contact import realism_summary  # lmfit: this verb only

    given = summary_inputs(args)
    ds = realism_summary(given.runs, given.developed, args.contacts, given.fit, **given.measures)
    for c in ds.contact.values:
        row = ds.sel(contact=c)
        cells = ", ".join(
            f"e = {e:g}: D_rise {float(row.D_rise_mean.sel(restitution=e)):.3g} "
            f"+- {float(row.D_rise_std.sel(restitution=e)):.2g}, W'(end) "
            f"{float(row.final_attrited_fraction_mean.sel(restitution=e)):.3g}"
            for e in ds.restitution.values
        )
        print(f"realism-summary: {c}: {cells}", file=sys.stderr)
    write_dataset(
        ds,
        args.out,
        title="Does D survive a physical contact? D, W' and the impacts per contact choice",
        config={**given.config, "contacts": list(args.contacts)},
        equations=("Eq. 3 (D fitted to W'(t) of each bend run)",),
    )
    return 0


def _plot(args: argparse.Namespace) -> int:
    from attrition.figures.realism import contact_figure

    figure = contact_figure(read_dataset(args.input))
    save_figure(figure, args, "realism.figures")
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    summary = subparsers.add_parser(
        "realism-summary", help="D, W'(end), impacts and overlaps per contact choice, one file"
    )
    summary.add_argument("--bends", type=Path, nargs="+", required=True, help="bend runs")
    summary.add_argument(
        "--developed", type=Path, nargs="+", required=True,
        help="the developed state of each bend run, in the same order",
    )  # fmt: skip
    summary.add_argument(
        "--contacts", nargs="+", required=True,
        help="the contact choice of each bend run (kn<k_n>, hertz; _own appended), same order",
    )  # fmt: skip
    add_config_source(summary, "dem.scene, conveying.development and bend")
    summary.add_argument("--out", type=Path, required=True, help="netCDF file to write")
    summary.set_defaults(handler=_summary)

    plot = subparsers.add_parser(
        "plot-realism", help="D and W'(end) against the contact stiffness, per restitution"
    )
    plot.add_argument("figure", choices=("contact",))
    plot.add_argument("input", type=Path, help="the file of `attrition realism-summary`")
    plot.add_argument("--out", type=Path, required=True, help="PNG file to write")
    plot.add_argument("--dpi", type=int, default=None, help="resolution (overrides the settings)")
    add_config_source(plot, "realism.figures")
    plot.set_defaults(handler=_plot)
