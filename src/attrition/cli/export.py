"""Verbs that export results for other programs.

``attrition export-vtk results/bend/bend_U20_e0.3_s20051030.nc --out DIR``
    the particle snapshots of a bend file (or the final state of a developed file) as a VTK
    time series for ParaView, with the pipe as a surface (:func:`attrition.io.vtk.export_vtk`);
    the times in the ``.pvd`` on the file's record interval (:func:`attrition.io.vtk.written_time`).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from attrition.io.netcdf import read_dataset


def counted(n: int, noun: str) -> str:
    """``n`` and ``noun``, plural unless ``n`` is 1: "1 snapshot", "2 snapshots"."""
    return f"{n} {noun}" if n == 1 else f"{n} {noun}s"


def _export_vtk(args: argparse.Namespace) -> int:
    from attrition.io.vtk import export_vtk

    ds = read_dataset(args.input)
    stem = args.stem or args.input.stem
    written = export_vtk(ds, args.out, stem=stem)
    size = sum(p.stat().st_size for p in written)
    print(
        f"export-vtk: {counted(len(written) - 2, 'snapshot')}, the pipe and {written[-1]} "
        f"({size / 1e6:.2f} MB in {args.out})",
        file=sys.stderr,
    )
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    vtk = subparsers.add_parser(
        "export-vtk",
        help="the particle snapshots of a bend or developed file as VTK files for ParaView",
    )
    vtk.add_argument("input", type=Path, help="a file of `attrition bend` or `attrition develop`")
    vtk.add_argument("--out", type=Path, required=True, help="folder to write the files into")
    vtk.add_argument(
        "--stem", default=None, help="start of the file names (default: the input's name)"
    )
    vtk.set_defaults(handler=_export_vtk)
