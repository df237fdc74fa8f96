"""The verb that fits D to measured size distributions over time.

``attrition fit-psd distributions.csv --out results.nc [--figure fig.png] [--d0 400]
[--size-units um] [--time-units min] [--fraction-units 1] [--weighting none|relative]``
    reads a long-form CSV ``time,size,cumulative_undersize`` (:mod:`attrition.literature.psd`),
    fits D to every size class at every t > 0 at once, Eq. 1 solved exactly from the t = 0
    distribution (:mod:`attrition.fitting.psd`), prints D and writes the netCDF (and the figure).
"""

from __future__ import annotations

import argparse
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


def _fit_psd(args: argparse.Namespace) -> int:
    from attrition.fitting.psd import fit_size_distributions, psd_dataset  # lmfit: here only
    from attrition.literature.psd import read_size_distributions

    data = read_size_distributions(
        args.input,
        time_units=args.time_units,
        size_units=args.size_units,
        fraction_units=args.fraction_units,
        d0=args.d0,
    )
    fit = fit_size_distributions(
        data,
        weighting=args.weighting,
        confidence=args.confidence,
        profile_threshold=args.profile_threshold,
    )
    ds = psd_dataset(data, fit)
    if fit.converged:
        print(
            f"{args.input}: D = {fit.D:.6g} ± {fit.stderr:.2g} 1/s, "
            f"{100 * fit.confidence:g} % interval [{fit.ci_lower:.6g}, {fit.ci_upper:.6g}] "
            f"({fit.ci_method}); {fit.n_points} points at {data.time.size - 1} times after "
            f"t = 0, d0 = {data.d0:.4g} m, weighting {fit.weighting}, reduced chi-square "
            f"{fit.redchi:.3g}"
        )
    else:
        print(f"{args.input}: {fit.message}")
    write_dataset(
        ds,
        args.out,
        title="Attrition diffusivity D fitted to measured size distributions (Eq. 1, exact)",
        config={
            "input": str(args.input),
            "time_units": args.time_units,
            "size_units": args.size_units,
            "fraction_units": args.fraction_units,
            "d0": args.d0,
            "weighting": args.weighting,
            "confidence": args.confidence,
            "profile_threshold": args.profile_threshold,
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
        choices=["none", "relative"],
        default="none",
        help="residuals measured - model (none) or divided by measured (relative: errors "
        "proportional to W); default none",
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
