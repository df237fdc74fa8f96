"""Verbs of the literature stage: ``digitise``, ``digitise-image``, ``fit``, ``plot-literature``.

Each takes its part of the configuration as ``--settings JSON`` (as the rules pass it) or
``--config FILE`` (default ``config/config.yaml``):

``attrition digitise data/literature/<id>.yaml --settings '{"literature": {"reported_points": 60}}'
--out results/literature/<id>.nc``
    one series: its digitised CSV, checked, or (with no points yet) the paper's reported curve;
    ``--points <csv>`` gives the CSV that ``digitise-image`` made (a series with an image).
``attrition digitise-image data/literature/<id>.yaml --out results/literature/<id>_points.csv
--diagnostic results/figures/digitised_<id>.png``
    finds the series' markers in the image its record names and writes their points.
``attrition fit <csv or nc> ... --settings '{"literature": {"fit": {...}}}' [--out fits.nc]``
    fits each input (a series file from ``digitise``, or a user's own CSV with columns
    ``time,attrited_fraction[,sigma]``), prints a table and writes one netCDF of every fit.
    ``--model``, ``--confidence``, ``--profile-threshold`` and ``--robust`` override
    ``literature.fit`` by hand.
``attrition plot-literature fig1|fig2|gwyn-comparison <fits.nc> --settings '{"literature":
{"figures": {"dpi": 150}}}' --out <png>``
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
import xarray as xr

from attrition import fitting
from attrition.cli.common import (
    add_config_source,
    add_fit_options,
    add_plot_verb,
    bounded,
    fit_settings_from_args,
    settings_from_args,
)
from attrition.io.netcdf import read_dataset, write_dataset
from attrition.io.settings import LiteratureSettings
from attrition.literature import digitise, records

EQUATIONS = (
    "Eq. 3 (attrited fraction W', exact)",
    "Gwyn (1969) W' = K t^m",
    "first-order kinetics W' = w_inf (1 - exp(-k t))",
)


def _literature(args: argparse.Namespace) -> LiteratureSettings:
    settings = settings_from_args(args).literature
    if settings is None:
        raise ValueError("the settings hold no literature section")
    return settings


def _digitise(args: argparse.Namespace) -> int:
    reported_points = args.reported_points
    if reported_points is None:
        reported_points = _literature(args).reported_points
    if reported_points is None:
        raise ValueError("the settings hold no literature.reported_points")
    record = records.load_record(args.metadata)
    series = digitise.series_dataset(record, n_points=reported_points, points=args.points)
    kind = series.attrs["kind"]
    print(
        f"{record.id}: {series.sizes['point']} points, kind = {kind}"
        + (f" (from {series.attrs['points_file']})" if kind == digitise.KIND_DIGITISED else ""),
        file=sys.stderr,
    )
    title = f"Lim & Wang (2005) Fig. {record.figure}, {record.id}: " + (
        "digitised points" if kind == digitise.KIND_DIGITISED else "reported curve, NOT MEASURED"
    )
    write_dataset(
        series,
        args.out,
        title=title,
        config={
            "metadata": str(args.metadata),
            "reported_points": reported_points,
            **({"points": str(args.points)} if args.points is not None else {}),
        },
        equations=("Eq. 3 (attrited fraction W', exact)",),
    )
    return 0


def _digitise_image(args: argparse.Namespace) -> int:
    from attrition.literature import image

    record = records.load_record(args.metadata)
    spec = image.ImageSpec.from_record(record)
    found = image.digitise_image(spec)
    merged = int(np.count_nonzero(found.counts > 1))
    summary = (
        f"{found.time.size} markers of {spec.colour_text} (tolerance {spec.tolerance:g}) found "
        f"in {spec.path.name}, crop {list(spec.crop)}: {merged} blob(s) of merged markers "
        f"split, {found.specks} speck(s) dropped, one marker = {found.single_area:.0f} px"
    )
    image.write_points(
        found,
        args.out,
        note=f"{record.id}: digitised by `attrition digitise-image {args.metadata}`\n{summary}\n"
        f"time in {record.time_units}, attrited_fraction in {record.fraction_units!r}",
    )
    figure = image.diagnostic_figure(found, spec, title=record.id)
    args.diagnostic.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(args.diagnostic, dpi=100)
    print(f"{record.id}: {summary}; wrote {args.out} and {args.diagnostic}", file=sys.stderr)
    return 0


def _load_input(path: Path, args: argparse.Namespace) -> xr.Dataset:
    if path.suffix == ".nc":
        return read_dataset(path)
    if path.suffix == ".csv":
        points = digitise.read_points(
            path, time_units=args.time_units, fraction_units=args.fraction_units
        )
        return digitise.user_dataset(points, path.stem)
    raise ValueError(f"{path}: give a .csv (time,attrited_fraction[,sigma]) or a series .nc")


def _format(row: xr.Dataset, name: str) -> str:
    """'name = value ± stderr [ci_lower, ci_upper]' of one parameter of one fit."""
    par = row.sel(parameter=name)
    value, stderr = float(par.value), float(par.stderr)
    if not np.isfinite(value):
        return f"{name} = nan"
    spread = f"± {stderr:.2g}" if np.isfinite(stderr) else "± ?"
    return f"{name} = {value:.4g} {spread} [{float(par.ci_lower):.3g}, {float(par.ci_upper):.3g}]"


def fit_table(fits: xr.Dataset) -> str:
    """A plain-text table of every fit in a fits Dataset."""
    level = f"{100 * float(fits.attrs.get('confidence_level', 0.95)):g} %"
    header = (
        f"{'series':<28} {'kind':<15} {'model':<12} "
        f"{f'parameters ± standard error [{level} interval]':<72} "
        f"{'redchi':>10} {'AIC':>9} {'BIC':>9} {'ms':>6}  status"
    )
    lines = [header, "-" * len(header)]
    for series in fits.dataset.values:
        for model in fits.model.values:
            row = fits.sel(dataset=series, model=model)
            names = fitting.MODEL_PARAMETERS[str(model)]
            parameters = ", ".join(_format(row, name) for name in names)
            status = "ok" if int(row.converged) else str(row.message.values)
            if str(row.warning.values):
                status += f" [{row.warning.values}]"
            lines.append(
                f"{series!s:<28} {row.kind.values!s:<15} {model!s:<12} {parameters:<72} "
                f"{float(row.redchi):>10.3g} {float(row.aic):>9.4g} {float(row.bic):>9.4g} "
                f"{1e3 * float(row.fit_seconds):>6.1f}  {status}"
            )
    return "\n".join(lines)


def _fit(args: argparse.Namespace) -> int:
    settings = fit_settings_from_args(args, "literature.fit")
    series = [_load_input(Path(p), args) for p in args.inputs]
    options = {
        "confidence": settings.confidence,
        "profile_threshold": settings.profile_threshold,
        "robust": settings.robust,
    }
    results = [fitting.fit_series(s, settings.models, **options) for s in series]
    fits = fitting.fits_dataset(series, results, confidence=settings.confidence)
    print(fit_table(fits))
    out = args.out or Path(f"{Path(args.inputs[0]).stem}_fit.nc")
    write_dataset(
        fits,
        out,
        title="Fits of Eq. 3 (D), Gwyn (K, m) and first-order kinetics to attrition curves",
        config={
            "inputs": [str(p) for p in args.inputs],
            "models": list(settings.models),
            "time_units_of_csv": args.time_units,
            "fraction_units_of_csv": args.fraction_units,
            **options,
        },
        equations=EQUATIONS,
    )
    print(f"wrote {out}", file=sys.stderr)
    return 0


def _figures():
    from attrition.figures import literature as figures

    return figures


def register(subparsers: argparse._SubParsersAction) -> None:
    out = {"type": Path, "required": True, "help": "file to write"}

    dig = subparsers.add_parser(
        "digitise",
        help="one literature series: its digitised CSV (checked) or, with none, its reported curve",
    )
    dig.add_argument("metadata", type=Path, help="data/literature/<id>.yaml")
    add_config_source(dig, "literature.reported_points")
    dig.add_argument("--out", **out)
    dig.add_argument(
        "--reported-points",
        type=bounded(int, "literature.reported_points"),
        default=None,
        help="times at which a series without points samples the paper's reported curve "
        "(overrides literature.reported_points)",
    )
    dig.add_argument(
        "--points",
        type=Path,
        default=None,
        help="the points CSV that `attrition digitise-image` made from the record's image",
    )
    dig.set_defaults(handler=_digitise)

    image_parser = subparsers.add_parser(
        "digitise-image",
        help="find one series' markers in its figure image (record's image:), write its points",
    )
    image_parser.add_argument("metadata", type=Path, help="data/literature/<id>.yaml")
    image_parser.add_argument("--out", **out)
    image_parser.add_argument(
        "--diagnostic",
        type=Path,
        required=True,
        help="PNG to write: what was found, drawn over the image",
    )
    image_parser.set_defaults(handler=_digitise_image)

    fit_parser = subparsers.add_parser(
        "fit", help="fit Eq. 3 (D), Gwyn (K, m) and/or first-order kinetics; table and netCDF"
    )
    fit_parser.add_argument(
        "inputs",
        type=Path,
        nargs="+",
        help="series .nc files from `attrition digitise`, or CSVs time,attrited_fraction[,sigma]",
    )
    add_fit_options(
        fit_parser,
        models=fitting.MODEL_NAMES,
        section="literature.fit",
        help="models to fit",
    )
    fit_parser.add_argument(
        "--out", type=Path, default=None, help="netCDF to write (default: <first input>_fit.nc)"
    )
    fit_parser.add_argument(
        "--time-units",
        choices=sorted(records.TIME_UNITS),
        default="s",
        help="time units of a CSV input (default s)",
    )
    fit_parser.add_argument(
        "--fraction-units",
        choices=sorted(records.FRACTION_UNITS),
        default="1",
        help="units of the attrited fraction of a CSV input: 1 or %% (default 1)",
    )
    fit_parser.set_defaults(handler=_fit)

    add_plot_verb(
        subparsers,
        "plot-literature",
        help="draw Fig. 1, Fig. 2 or the Gwyn figure",
        figures={
            "fig1": lambda: _figures().figure_1,
            "fig2": lambda: _figures().figure_2,
            "gwyn-comparison": lambda: _figures().gwyn_comparison_figure,
        },
        figure_settings="literature.figures",
        input_help="results/fits/literature.nc",
    )
