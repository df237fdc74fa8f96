"""Verbs of the model stage: ``series-benchmark``, ``pde-verification``, ``model-limits``,
``plot-model`` and ``evaluate``.

``attrition series-benchmark --settings '{"model": {"series_benchmark": {...}}}' --out F.nc``
    (likewise ``pde-verification`` and ``model-limits``, each with its own ``model`` section; or
    ``--config FILE``, default ``config/config.yaml``).
``attrition plot-model series-benchmark|pde-verification|model-limits F.nc --out F.png``
``attrition evaluate T... --D D``: W'(t) and dW'/dt of Eq. 3 printed.

Each handler imports the code it runs, so that ``plot-model`` does not import the model's Numba
kernels, mpmath and scipy, nor the other verbs matplotlib.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from attrition.cli.common import add_config_source, add_plot_verb, settings_from_args
from attrition.io.netcdf import write_dataset
from attrition.io.settings import ModelSettings, StudySettings

EQUATIONS_3 = ("Eq. 3 (attrited fraction W', exact: Fourier and image forms)",)


def _study_settings(args: argparse.Namespace, name: str) -> Any:
    """The ``model.<name>`` settings of the verb's configuration source (an error if absent)."""
    settings = settings_from_args(args).model
    part = getattr(settings, name) if settings is not None else None
    if part is None:
        raise ValueError(f"the settings hold no model.{name} section")
    return part


def _provenance(name: str, part: Any) -> StudySettings:
    """What a model study's file records: the one section it was made from, nesting kept."""
    return StudySettings(model=ModelSettings(**{name: part}))


def _series_benchmark(args: argparse.Namespace) -> int:
    from attrition.model import studies

    settings = _study_settings(args, "series_benchmark")
    print(f"series benchmark: {settings}", file=sys.stderr)
    ds = studies.series_benchmark(settings)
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
        config=_provenance("series_benchmark", settings),
        equations=(*EQUATIONS_3, "Eq. 3 truncated as printed (baseline)"),
    )
    return 0


def _pde_verification(args: argparse.Namespace) -> int:
    from attrition.model import studies

    settings = _study_settings(args, "pde_verification")
    print(f"pde verification: {settings}", file=sys.stderr)
    ds = studies.pde_verification(settings)
    for scheme in ds.scheme.values:
        orders = ", ".join(f"{v:.3f}" for v in ds.order_max_error.sel(scheme=scheme).values)
        print(f"{scheme:>22}: observed orders of max error {orders}", file=sys.stderr)
    write_dataset(
        ds,
        args.out,
        title="Finite-difference solution of Eq. 1 against the exact Eqs. 2-3",
        config=_provenance("pde_verification", settings),
        equations=("Eq. 1 (diffusion in size space)", "Eq. 2 (W(x, t))", *EQUATIONS_3),
    )
    return 0


def _model_limits(args: argparse.Namespace) -> int:
    from attrition.model import studies

    settings = _study_settings(args, "model_limits")
    write_dataset(
        studies.model_limits(settings),
        args.out,
        title="W'(D t) with its short-time limit 2 sqrt(D t / pi) and its plateau 1/2",
        config=_provenance("model_limits", settings),
        equations=EQUATIONS_3,
    )
    return 0


def _figures():
    from attrition.figures import model as figures

    return figures


def _evaluate(args: argparse.Namespace) -> int:
    from attrition import model

    rows = [
        (t, model.attrited_fraction(t, args.D), model.attrition_rate(t, args.D)) for t in args.t
    ]
    print(f"{'t':>14} {'W_prime':>24} {'dW_prime_dt':>24}")  # after every refusal
    for t, w, rate in rows:
        print(f"{t:>14.6g} {w:>24.17g} {rate:>24.17g}")
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    out = {"type": Path, "required": True, "help": "netCDF file to write"}

    bench = subparsers.add_parser(
        "series-benchmark", help="run time against error of the truncated and exact Eq. 3"
    )
    add_config_source(bench, "model.series_benchmark")
    bench.add_argument("--out", **out)
    bench.set_defaults(handler=_series_benchmark)

    verify = subparsers.add_parser(
        "pde-verification", help="Crank-Nicolson and FTCS solutions of Eq. 1 against Eqs. 2-3"
    )
    add_config_source(verify, "model.pde_verification")
    verify.add_argument("--out", **out)
    verify.set_defaults(handler=_pde_verification)

    limits = subparsers.add_parser("model-limits", help="W'(D t) with its two limits")
    add_config_source(limits, "model.model_limits")
    limits.add_argument("--out", **out)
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
