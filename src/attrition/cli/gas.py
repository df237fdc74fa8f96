"""Verb of the gas stage: ``gas-benchmark`` (Poiseuille verification and step cost of the gas).

``attrition gas-benchmark --settings {gas (with gas.benchmark)} --out F`` (or ``--config FILE``).
"""

from __future__ import annotations

import argparse
import sys

from attrition.cli.common import add_config_source, settings_from_args
from attrition.gas.benchmark import gas_benchmark
from attrition.io.netcdf import write_dataset
from attrition.io.settings import SettingsError

EQUATIONS = (
    "Eq. 15 (gas continuity with porosity)",
    "Eq. 16 (volume-averaged gas momentum)",
    "Eqs. 10-14 (Di Felice drag, Re_p with mu_f)",
)


def _gas_benchmark(args: argparse.Namespace) -> int:
    gas = settings_from_args(args).gas
    if gas is None or gas.benchmark is None:
        raise SettingsError("gas-benchmark needs the gas section with gas.benchmark")
    print(f"gas benchmark: {gas.benchmark}", file=sys.stderr)
    ds = gas_benchmark(gas)
    for n in ds.cells_across.values:
        row = ds.sel(cells_across=n)
        print(
            f"n={int(n):3d}: G error {float(row.pressure_gradient_error):+.3e}, profile rms "
            f"{float(row.profile_l2_error):.3e}, max {float(row.profile_max_error):.3e}, "
            f"{int(row.steps)} steps, {float(row.seconds_per_step) * 1e3:.3f} ms/step",
            file=sys.stderr,
        )
    print(
        f"orders: G {ds.attrs['order_pressure_gradient']:.2f}, profile rms "
        f"{ds.attrs['order_profile_l2']:.2f}, max {ds.attrs['order_profile_max']:.2f}; "
        f"paper grid: gas {float(ds.gas_seconds_per_step) * 1e3:.2f} ms/step, coupling "
        f"{float(ds.coupling_seconds_per_step) * 1e3:.2f} ms/step at dt "
        f"{float(ds.gas_time_step):.3g} s",
        file=sys.stderr,
    )
    write_dataset(
        ds,
        args.out,
        title="Gas solver: Poiseuille convergence and the cost of a coupled gas step",
        config={"gas": gas},
        equations=EQUATIONS,
    )
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "gas-benchmark",
        help="Poiseuille verification of the gas solver and its cost per step",
        description=(
            "Run the gas solver (Eqs. 15-16) in an empty periodic pipe to laminar steady state "
            "on refined grids against Poiseuille's solution, and time gas and coupling steps "
            "on the paper's grid with moving particles."
        ),
    )
    add_config_source(p, "gas (with gas.benchmark)")
    p.add_argument("--out", required=True, help="netCDF file to write")
    p.set_defaults(handler=_gas_benchmark)
