"""Verb of the gas stage: ``gas-benchmark`` (Poiseuille verification and step cost of the gas)."""

from __future__ import annotations

import argparse
import sys

import xarray as xr

from attrition.gas.benchmark import coupled_step_cost, poiseuille_study
from attrition.gas.drag import terminal_velocity
from attrition.io.netcdf import write_dataset

EQUATIONS = (
    "Eq. 15 (gas continuity with porosity)",
    "Eq. 16 (volume-averaged gas momentum)",
    "Eqs. 10-14 (Di Felice drag, Re_p with mu_f)",
)

_COST_UNITS = {
    "gas_seconds_per_step": ("s", "wall time per gas step, paper grid, moving particles"),
    "coupling_seconds_per_step": (
        "s",
        "wall time per step of porosity, drag and reaction (the coupling)",
    ),
    "gas_time_step": ("s", "gas time step used (half its stability limit)"),
    "pressure_iterations": ("1", "mean conjugate-gradient iterations per gas step"),
    "fluid_cells": ("1", "fluid cells of the paper grid"),
}


def gas_benchmark(args: argparse.Namespace) -> xr.Dataset:
    """The Poiseuille study and the coupled step cost as one dataset."""
    ds = poiseuille_study(
        args.cells_across,
        radius=0.5 * args.pipe_diameter,
        fluid_density=args.fluid_density,
        viscosity=args.viscosity,
        superficial_velocity=args.poiseuille_velocity,
        steady_tolerance=args.steady_tolerance,
    )
    cost = coupled_step_cost(
        radius=0.5 * args.pipe_diameter,
        length=args.pipe_length,
        cells_across=args.grid_cells_across,
        axial_cells=args.axial_cells,
        particles=args.particles,
        particle_diameter=args.particle_diameter,
        particle_speed=args.particle_speed,
        fluid_density=args.fluid_density,
        viscosity=args.viscosity,
        superficial_velocity=args.superficial_velocity,
        steps=args.steps,
    )
    for name, value in cost.items():
        units, long_name = _COST_UNITS[name]
        ds[name] = xr.DataArray(value, attrs={"units": units, "long_name": long_name})
    vt = terminal_velocity(
        args.particle_diameter, args.particle_density, args.fluid_density, args.viscosity
    )
    ds["terminal_velocity"] = xr.DataArray(
        vt,
        attrs={
            "units": "m s-1",
            "long_name": "terminal velocity in the gas: weight = drag of Eqs. 10-14",
        },
    )
    return ds


def _gas_benchmark(args: argparse.Namespace) -> int:
    settings = {k: v for k, v in vars(args).items() if k not in ("handler", "verb", "out")}
    print(f"gas benchmark: {settings}", file=sys.stderr)
    ds = gas_benchmark(args)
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
        config=settings,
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
    p.add_argument("--out", required=True, help="netCDF file to write")
    p.add_argument("--fluid-density", type=float, default=1.205, help="rho_f, kg/m^3")
    p.add_argument("--viscosity", type=float, default=1.81e-5, help="mu_f, Pa s")
    p.add_argument("--pipe-diameter", type=float, default=0.04, help="m")
    p.add_argument("--pipe-length", type=float, default=1.0, help="m (coupled cost)")
    p.add_argument(
        "--cells-across", type=int, nargs="+", default=[8, 12, 16, 24], help="Poiseuille grids"
    )
    p.add_argument("--poiseuille-velocity", type=float, default=0.01, help="U_s, m/s, laminar")
    p.add_argument("--steady-tolerance", type=float, default=1e-8, help="relative to U_s")
    p.add_argument("--grid-cells-across", type=int, default=8, help="paper grid, across")
    p.add_argument("--axial-cells", type=int, default=100, help="paper grid, along")
    p.add_argument("--superficial-velocity", type=float, default=20.0, help="U_s, m/s")
    p.add_argument("--particles", type=int, default=1000)
    p.add_argument("--particle-diameter", type=float, default=2.8e-3, help="m")
    p.add_argument("--particle-density", type=float, default=1000.0, help="kg/m^3")
    p.add_argument("--particle-speed", type=float, default=12.75, help="m/s")
    p.add_argument("--steps", type=int, default=200, help="gas steps timed")
    p.set_defaults(handler=_gas_benchmark)
