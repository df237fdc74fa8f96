"""Verb of the study report (``snakemake --report results/report.html``).

``attrition report-table results/fits/bend.nc --out results/tables/bend_D.html``
    the D table of a literature fits, bend fits or sweep summary file, as HTML (a report item)
    or CSV, by the suffix of ``--out`` (:mod:`attrition.io.tables`).
"""

from __future__ import annotations

import argparse
from pathlib import Path


def _table(args: argparse.Namespace) -> int:
    from attrition.io.netcdf import read_dataset
    from attrition.io.tables import d_table, write_table

    ds = read_dataset(args.file)
    title = args.title or f"D of {ds.attrs.get('title', args.file.name)}"
    write_table(d_table(ds), args.out, title=title, source=str(args.file))
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    table = subparsers.add_parser(
        "report-table", help="the D table of a fits or sweep summary file (HTML or CSV)"
    )
    table.add_argument("file", type=Path, help="results/fits/*.nc or results/sweep/summary.nc")
    table.add_argument("--out", type=Path, required=True, help="table file (.html or .csv)")
    table.add_argument("--title", default="", help="heading of the table (default: from the file)")
    table.set_defaults(handler=_table)
