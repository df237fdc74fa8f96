"""Verbs of the model stage: ``series-benchmark``, ``pde-verification``, ``model-limits``,
``plot-model`` and ``evaluate``."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from attrition import model
from attrition.cli.common import add_plot_verb
from attrition.io.netcdf import write_dataset
from attrition.model import studies

EQUATIONS_3 = ("Eq. 3 (attrited fraction W', exact: Fourier and image forms)",)


def _series_benchmark(args: argparse.Namespace) -> int:
    settings = {
        "tau_min": args.tau_min,
        "tau_max": args.tau_max,
        "n_error_points": args.n_error_points,
        "timing_array_size": args.timing_array_size,
        "naive_terms": args.naive_terms,
        "repeats": args.repeats,
        "max_timing_seconds": args.max_timing_seconds,
    }
    print(f"series benchmark: {settings}", file=sys.stderr)
    ds = studies.series_benchmark(**settings)
    for method in ds.evaluator.values:
        row = ds.sel(evaluator=method)
        print(
            f"{method:>14}: max relative error {float(row.max_relative_error):.3e}, "
            f"{float(row.seconds_per_array):.4g} s per {ds.attrs['timing_array_size']} values "
            f"(timed on {int(row.timed_elements)})",
            file=sys.stderr,
        )
    write_dataset(
        ds,
        args.out,
        title="Run time against error: truncated Eq. 3 against the exact evaluator",
        config=settings,
        equations=(*EQUATIONS_3, "Eq. 3 truncated as printed (baseline)"),
    )
    return 0


def _pde_verification(args: argparse.Namespace) -> int:
    settings = {
        "tau_end": args.tau_end,
        "space_points": args.space_points,
        "courant_cn": args.courant_cn,
        "lambda_ftcs": args.lambda_ftcs,
        "rannacher_steps": args.rannacher_steps,
    }
    print(f"pde verification: {settings}", file=sys.stderr)
    ds = studies.pde_verification(**settings)
    for scheme in ds.scheme.values:
        orders = ", ".join(f"{v:.3f}" for v in ds.order_max_error.sel(scheme=scheme).values)
        print(f"{scheme:>22}: observed orders of max error {orders}", file=sys.stderr)
    write_dataset(
        ds,
        args.out,
        title="Finite-difference solution of Eq. 1 against the exact Eqs. 2-3",
        config=settings,
        equations=("Eq. 1 (diffusion in size space)", "Eq. 2 (W(x, t))", *EQUATIONS_3),
    )
    return 0


def _model_limits(args: argparse.Namespace) -> int:
    settings = {"tau_min": args.tau_min, "tau_max": args.tau_max}
    write_dataset(
        studies.model_limits(**settings),
        args.out,
        title="W'(D t) with its short-time limit 2 sqrt(D t / pi) and its plateau 1/2",
        config=settings,
        equations=EQUATIONS_3,
    )
    return 0


def _figures():
    from attrition.figures import model as figures

    return figures


def _evaluate(args: argparse.Namespace) -> int:
    print(f"{'t':>14} {'W_prime':>24} {'dW_prime_dt':>24}")
    for t in args.t:
        w = model.attrited_fraction(t, args.D)
        rate = model.attrition_rate(t, args.D)
        print(f"{t:>14.6g} {w:>24.17g} {rate:>24.17g}")
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    out = {"type": Path, "required": True, "help": "netCDF file to write"}

    bench = subparsers.add_parser(
        "series-benchmark", help="run time against error of the truncated and exact Eq. 3"
    )
    bench.add_argument("--out", **out)
    bench.add_argument("--tau-min", type=float, required=True, help="smallest D t")
    bench.add_argument("--tau-max", type=float, required=True, help="largest D t")
    bench.add_argument("--n-error-points", type=int, required=True)
    bench.add_argument("--timing-array-size", type=int, required=True)
    bench.add_argument("--naive-terms", type=int, nargs="+", required=True)
    bench.add_argument("--repeats", type=int, required=True)
    bench.add_argument("--max-timing-seconds", type=float, required=True)
    bench.set_defaults(handler=_series_benchmark)

    verify = subparsers.add_parser(
        "pde-verification", help="Crank-Nicolson and FTCS solutions of Eq. 1 against Eqs. 2-3"
    )
    verify.add_argument("--out", **out)
    verify.add_argument("--tau-end", type=float, required=True)
    verify.add_argument("--space-points", type=int, nargs="+", required=True)
    verify.add_argument("--courant-cn", type=float, required=True)
    verify.add_argument("--lambda-ftcs", type=float, required=True)
    verify.add_argument("--rannacher-steps", type=int, required=True)
    verify.set_defaults(handler=_pde_verification)

    limits = subparsers.add_parser("model-limits", help="W'(D t) with its two limits")
    limits.add_argument("--out", **out)
    limits.add_argument("--tau-min", type=float, required=True)
    limits.add_argument("--tau-max", type=float, required=True)
    limits.set_defaults(handler=_model_limits)

    add_plot_verb(
        subparsers,
        "plot-model",
        help="draw a figure of the model stage",
        figures={
            "series-benchmark": lambda: _figures().series_benchmark_figure,
            "pde-verification": lambda: _figures().pde_verification_figure,
            "model-limits": lambda: _figures().model_limits_figure,
        },
    )

    evaluate = subparsers.add_parser(
        "evaluate", help="print W'(t) and dW'/dt of Eq. 3 (exact) at the given times"
    )
    evaluate.add_argument("t", type=float, nargs="+", help="times (any unit)")
    evaluate.add_argument("--D", type=float, required=True, help="diffusivity (1 / time unit)")
    evaluate.set_defaults(handler=_evaluate)
