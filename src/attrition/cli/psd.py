"""The verb that fits D to measured size distributions over time.

``attrition fit-psd distributions.csv --out results.nc [--figure fig.png] [--d0 400]
[--size-units um] [--time-units min] [--fraction-units 1] [--weighting none|relative|sigma]
[--layout long|wide] [--form auto|Q3|q3|q3lg|class] [--classes upper|lower|centre]
[--start-at-first] [--scale linear|log] [--d-min 1] [--errors-in class|cumulative]
[--no-population-balance]``
    reads a long-form CSV ``time,size,cumulative_undersize`` (:mod:`attrition.literature.psd`)
    or a wide export (:mod:`attrition.literature.psd_wide`), fits D to every size class at
    every t > 0 at once, Eq. 1 solved exactly from the t = 0 distribution
    (:mod:`attrition.fitting.psd`), and the population balance to the same points; prints D,
    each model's lack-of-fit verdict and their AIC comparison
    (:mod:`attrition.fitting.psd_comparison`), and writes the netCDF (and the figure).
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
from pathlib import Path

from attrition.cli.common import bounded
from attrition.io.netcdf import write_dataset
from attrition.literature.psd import SIZE_UNITS
from attrition.literature.records import FRACTION_UNITS, TIME_UNITS

EQUATIONS = (
    "Eq. 1 (dW/dt = D d2W/dx2, W(0, t) = 0, W(1, t) = 1) from a measured initial distribution, "
    "exact sine series (Eq. 2 for a single-size feed)",
)


def _read(args: argparse.Namespace):
    from attrition.literature import psd, psd_wide

    units = {"time_units": args.time_units, "size_units": args.size_units, "d0": args.d0}
    if args.layout == "wide":
        data = psd_wide.read_wide_distributions(
            args.input, form=args.form, classes=args.classes,
            start_at_first=args.start_at_first, fraction_units=args.fraction_units, **units,
        )  # fmt: skip
    else:
        data = psd.read_size_distributions(args.input, fraction_units=args.fraction_units, **units)
    data = dataclasses.replace(data, errors_in=args.errors_in)
    if args.scale == "log":
        d_min = None if args.d_min is None else args.d_min * psd.SIZE_UNITS[args.size_units]
        data = psd.in_log_size(data, d_min)
    return data


def _fit_psd(args: argparse.Namespace) -> int:
    from attrition.fitting.psd_comparison import compare_models, comparison_dataset, eq1_name

    data = _read(args)
    weighting = args.weighting or ("sigma" if data.sigma is not None else "none")
    comparison = compare_models(
        data,
        weighting=weighting,
        confidence=args.confidence,
        profile_threshold=args.profile_threshold,
        population_balance=not args.no_population_balance,
    )
    fit = comparison.eq1
    ds = comparison_dataset(data, comparison)
    if data.notes:
        print(f"{args.input}: {data.notes}")
    name = eq1_name(data)
    if fit.converged and fit.determined:
        print(
            f"{args.input}: {name}: D = {fit.D:.6g} ± {fit.stderr:.2g} 1/s, "
            f"{100 * fit.confidence:g} % interval [{fit.ci_lower:.6g}, {fit.ci_upper:.6g}] "
            f"({fit.ci_method}); {fit.n_points} points at {data.time.size - 1} times after "
            f"t = 0, d0 = {data.d0:.4g} m, weighting {fit.weighting}, reduced chi-square "
            f"{fit.redchi:.3g}"
        )
        if data.scale == "log":
            print(f"  in ln d: D_ln = D ln(d0/d_min)^2 = {float(ds.D_ln):.4g} 1/s "
                  f"(d_min = {data.d_min:.4g} m)")  # fmt: skip
    else:
        print(f"{args.input}: {name}: {fit.message}")
    print(f"  {ds.attrs['eq1_verdict']}")
    pbm = comparison.pbm
    if pbm is not None:
        if pbm.converged:
            values = ", ".join(f"{k} = {v:.4g}" for k, v in pbm.values.items())
            print(f"  population balance: {values} (S1 in 1/s); reduced chi-square "
                  f"{pbm.redchi:.3g}")  # fmt: skip
        print(f"  {ds.attrs['pbm_verdict']}")
        if ds.attrs.get("comparison"):
            print(f"  {ds.attrs['comparison']}.")
    write_dataset(
        ds,
        args.out,
        title="Attrition diffusivity D fitted to measured size distributions (Eq. 1, exact), "
        "judged against the population balance",
        config={
            "input": str(args.input),
            "layout": args.layout,
            "form": args.form,
            "classes": args.classes,
            "start_at_first": args.start_at_first,
            "scale": args.scale,
            "errors_in": args.errors_in,
            "d_min": args.d_min,
            "time_units": args.time_units,
            "size_units": args.size_units,
            "fraction_units": args.fraction_units,
            "d0": args.d0,
            "weighting": weighting,
            "confidence": args.confidence,
            "profile_threshold": args.profile_threshold,
            "population_balance": not args.no_population_balance,
        },
        equations=EQUATIONS,
    )
    print(f"wrote {args.out}", file=sys.stderr)
    if args.figure is not None:
        from attrition.figures.psd import psd_figure

        args.figure.parent.mkdir(parents=True, exist_ok=True)
        psd_figure(ds).savefig(args.figure, dpi=args.dpi)
        print(f"wrote {args.figure}", file=sys.stderr)
    return 0 if fit.converged else 1


def register(subparsers: argparse._SubParsersAction) -> None:
    fit = subparsers.add_parser(
        "fit-psd",
        help="fit D to measured size distributions over time (Eq. 1 from the t = 0 one)",
    )
    fit.add_argument("input", type=Path, help="CSV time,size,cumulative_undersize (first time 0)")
    fit.add_argument("--out", type=Path, required=True, help="netCDF file to write")
    fit.add_argument("--figure", type=Path, default=None, help="PNG of the fit to write")
    fit.add_argument(
        "--d0",
        type=float,
        default=None,
        help="size at x = 1, in --size-units (default: the largest size at t = 0)",
    )
    fit.add_argument("--size-units", choices=list(SIZE_UNITS), default="um", help="default um")
    fit.add_argument("--time-units", choices=list(TIME_UNITS), default="s", help="default s")
    fit.add_argument(
        "--fraction-units",
        choices=list(FRACTION_UNITS),
        default="1",
        help="units of cumulative_undersize: 1 or %% (default 1)",
    )
    fit.add_argument(
        "--weighting",
        choices=["none", "relative", "sigma"],
        default=None,
        help="residuals measured - model (none), divided by measured (relative: errors "
        "proportional to W) or by the replicates' spread (sigma); default sigma where the wide "
        "file has enough replicates, else none",
    )
    fit.add_argument(
        "--layout",
        choices=["long", "wide"],
        default="long",
        help="long: time,size,cumulative_undersize rows; wide: a size column and one column "
        "per time, as laser-diffraction and sieve exports come (default long)",
    )
    fit.add_argument(
        "--form",
        choices=["auto", "Q3", "q3", "q3lg", "class"],
        default="auto",
        help="wide layout: cumulative undersize (Q3), density per size (q3), per log10 size "
        "(q3lg) or fraction per class (class); auto tells Q3 and class apart (default auto)",
    )
    fit.add_argument(
        "--classes",
        choices=["upper", "lower", "centre"],
        default="upper",
        help="wide layout: the size column gives each class's upper edge, lower edge or centre "
        "(default upper)",
    )
    fit.add_argument(
        "--start-at-first",
        action="store_true",
        help="the first measured time is the initial distribution; later times count from it",
    )
    fit.add_argument(
        "--scale",
        choices=["linear", "log"],
        default="linear",
        help="x = d / d0 (linear: the paper's Eq. 1) or x = ln(d/d_min) / ln(d0/d_min) (log: "
        "Eq. 1 in log size, not the paper's model); default linear",
    )
    fit.add_argument(
        "--d-min",
        type=float,
        default=None,
        help="log scale: the size at x = 0, in --size-units (default one class below the "
        "smallest size)",
    )
    fit.add_argument(
        "--errors-in",
        choices=["class", "cumulative"],
        default="class",
        help="where the measurement's independent errors lie, for the runs test of the verdict: "
        "the class masses, which W sums (class: sieve weights, instrument densities; the "
        "default), or W itself (cumulative: a digitised cumulative curve)",
    )
    fit.add_argument(
        "--no-population-balance",
        action="store_true",
        help="fit Eq. 1 alone, without the population balance to compare it with",
    )
    fit.add_argument(  # the bounds of literature.fit's options of the same name
        "--confidence",
        type=bounded(float, "literature.fit.confidence"),
        default=0.95,
        help="confidence level",
    )
    fit.add_argument(
        "--profile-threshold",
        type=bounded(float, "literature.fit.profile_threshold"),
        default=0.25,
        help="relative half-width of the covariance interval above which lmfit's "
        "profile-likelihood interval is used instead",
    )
    fit.add_argument("--dpi", type=int, default=150, help="resolution of the figure")
    fit.set_defaults(handler=_fit_psd)
