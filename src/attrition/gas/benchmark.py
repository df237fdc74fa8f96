"""Verification and cost of the gas solver: laminar Poiseuille flow, and a paper-scene step.

Poiseuille flow is the exact steady solution of Eqs. 15-16 with eps = 1, F = 0 in a periodic
pipe: ``u_z(r) = 2 U_s (1 - r^2 / R^2)`` with the mean pressure gradient ``G = 8 mu_f U_s / R^2``
(net of the gas's weight, which the controller carries as well). :func:`poiseuille_case`
runs the solver from plug flow to its steady state on one grid and measures the errors of G and
of the profile at the u_z nodes; :func:`poiseuille_study` does so over a refinement and fits the
convergence order. :func:`coupled_step_cost` times gas steps of the paper's grid with a moving
particle-laden porosity and the particles' drag as the source. :func:`gas_benchmark` runs both,
and the terminal velocity of the paper's particle (Eqs. 10-14), from the ``gas`` settings.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import xarray as xr

from attrition.gas.coupling import particle_drag, porosity_field, reaction_source
from attrition.gas.diagnostics import momentum_budget
from attrition.gas.drag import terminal_velocity
from attrition.gas.grid import make_grid
from attrition.gas.poisson import make_gas_model
from attrition.gas.solver import gas_step, init_gas, stability_limits
from attrition.gas.state import GasParameters
from attrition.io.netcdf import variable
from attrition.io.settings import GasSettings

__all__ = [
    "PoiseuilleResult",
    "convergence_order",
    "coupled_step_cost",
    "gas_benchmark",
    "poiseuille_case",
    "poiseuille_pressure_gradient",
    "poiseuille_profile",
    "poiseuille_study",
]


def poiseuille_profile(r: np.ndarray, radius: float, superficial_velocity: float) -> np.ndarray:
    """Laminar axial velocity (m/s) at radius ``r`` (m): ``2 U_s (1 - r^2 / R^2)``."""
    return 2.0 * superficial_velocity * (1.0 - np.asarray(r) ** 2 / radius**2)


def poiseuille_pressure_gradient(radius: float, viscosity: float, velocity: float) -> float:
    """Mean pressure gradient (Pa/m) of laminar pipe flow: ``8 mu_f U_s / R^2``."""
    return 8.0 * viscosity * velocity / radius**2


def convergence_order(h: Sequence[float], error: Sequence[float]) -> float:
    """Least-squares slope of log(error) against log(h)."""
    slope, _ = np.polyfit(np.log(np.asarray(h)), np.log(np.abs(np.asarray(error))), 1)
    return float(slope)


@dataclass(frozen=True)
class PoiseuilleResult:
    """One grid of the Poiseuille study (SI units; errors relative to the exact values)."""

    cells_across: int
    h: float
    pressure_gradient: float
    pressure_gradient_error: float
    profile_l2_error: float
    profile_max_error: float
    budget_error: float
    max_continuity_residual: float
    steps: int
    seconds_per_step: float


def poiseuille_case(
    cells_across: int,
    *,
    radius: float = 0.02,
    nz: int = 2,
    fluid_density: float = 1.205,
    viscosity: float = 1.81e-5,
    superficial_velocity: float = 0.01,
    gravity: float = 9.81,
    cfl: float = 0.8,
    steady_tolerance: float = 1.0e-8,
    max_steps: int = 100_000,
) -> PoiseuilleResult:
    """Run an empty periodic pipe from plug flow to steady laminar flow and measure errors.

    Steady when the remaining slowest-mode error, estimated as
    ``max|du| / (dt nu 5.78 / R^2)``, is below ``steady_tolerance * U_s``. The pipe length is
    ``nz`` cells of the cross-section's size (the flow does not depend on z). ``gravity``
    (m/s^2) acts along -z.
    """
    h = 2.0 * radius / cells_across
    grid = make_grid(radius, nz * h, cells_across, nz)
    params = GasParameters(
        fluid_density=fluid_density,
        viscosity=viscosity,
        superficial_velocity=superficial_velocity,
        gravity=(0.0, 0.0, -gravity),
        cfl=cfl,
    )
    model = make_gas_model(grid, params)
    state = init_gas(model)
    dt = cfl * stability_limits(model, state).combined
    decay = dt * params.kinematic_viscosity * 5.78 / radius**2
    worst_residual = 0.0
    start = time.perf_counter()
    steps = 0
    while True:
        new, info = gas_step(model, state, dt)
        steps += 1
        worst_residual = max(worst_residual, info.continuity_residual)
        change = float(np.max(np.abs(new.u_z - state.u_z)))
        state = new
        if change / decay < steady_tolerance * superficial_velocity:
            break
        if steps >= max_steps:
            raise RuntimeError(f"Poiseuille case n={cells_across}: not steady in {steps} steps")
    elapsed = time.perf_counter() - start
    exact_g = poiseuille_pressure_gradient(radius, viscosity, superficial_velocity)
    net_g = state.pressure_gradient + fluid_density * params.gravity[2]  # less the gas weight
    xc, yc = np.meshgrid(grid.x, grid.y, indexing="ij")
    exact_u = poiseuille_profile(np.sqrt(xc**2 + yc**2), radius, superficial_velocity)
    error = (state.u_z - exact_u[:, :, None])[grid.cell_fluid] / (2.0 * superficial_velocity)
    budget = momentum_budget(model, state)
    return PoiseuilleResult(
        cells_across=cells_across,
        h=h,
        pressure_gradient=net_g,
        pressure_gradient_error=net_g / exact_g - 1.0,
        profile_l2_error=float(np.sqrt(np.mean(error**2))),
        profile_max_error=float(np.max(np.abs(error))),
        budget_error=budget["residual"] / budget["pressure"],
        max_continuity_residual=worst_residual / superficial_velocity,
        steps=steps,
        seconds_per_step=elapsed / steps,
    )


def poiseuille_study(cells_across: Sequence[int], **kwargs: float) -> xr.Dataset:
    """:func:`poiseuille_case` over grids; the fitted orders as attributes."""
    results = [poiseuille_case(int(n), **kwargs) for n in cells_across]
    h = np.array([r.h for r in results])

    def column(name: str, units: str, long_name: str) -> xr.Variable:
        values = np.array([getattr(r, name) for r in results])
        return variable("cells_across", values, units, long_name)

    ds = xr.Dataset(
        {
            "h": column("h", "m", "cell size across the pipe"),
            "pressure_gradient": column("pressure_gradient", "Pa m-1", "mean pressure gradient"),
            "pressure_gradient_error": column(
                "pressure_gradient_error", "1", "relative error of G against 8 mu U / R^2"
            ),
            "profile_l2_error": column(
                "profile_l2_error", "1", "rms error of u_z over the centreline velocity"
            ),
            "profile_max_error": column(
                "profile_max_error", "1", "largest error of u_z over the centreline velocity"
            ),
            "budget_error": column(
                "budget_error", "1", "momentum budget residual over the pressure force"
            ),
            "max_continuity_residual": column(
                "max_continuity_residual", "1", "largest continuity residual over U_s, all steps"
            ),
            "steps": column("steps", "1", "time steps to the steady state"),
            "seconds_per_step": column("seconds_per_step", "s", "wall time per gas step"),
        },
        coords={
            "cells_across": column("cells_across", "1", "cells across the pipe diameter"),
        },
    )
    ds.attrs["order_pressure_gradient"] = convergence_order(
        h, [r.pressure_gradient_error for r in results]
    )
    ds.attrs["order_profile_l2"] = convergence_order(h, [r.profile_l2_error for r in results])
    ds.attrs["order_profile_max"] = convergence_order(h, [r.profile_max_error for r in results])
    return ds


def coupled_step_cost(
    *,
    radius: float,
    length: float,
    cells_across: int,
    axial_cells: int,
    particles: int,
    particle_diameter: float,
    particle_speed: float,
    fluid_density: float,
    viscosity: float,
    superficial_velocity: float,
    steps: int,
    gravity: float = 9.81,
    seed: int = 0,
) -> dict[str, float]:
    """Wall time (s) per gas step on the paper's grid with moving particles.

    Particles are placed at random in the pipe and moved axially at ``particle_speed``; each
    step deposits their porosity, computes their drag (Eq. 10) and its reaction, and takes one
    gas step at 80 % of its stability limit. Returns the time per step of the gas step and of
    the coupling (porosity, drag, reaction), the step size, and the mean CG iterations. The
    pressure solve runs at :class:`GasParameters`' default tolerance (1e-10), as it always has
    for this measurement.
    """
    rng = np.random.default_rng(seed)
    grid = make_grid(radius, length, cells_across, axial_cells)
    params = GasParameters(fluid_density, viscosity, superficial_velocity, (0.0, 0.0, -gravity))
    model = make_gas_model(grid, params)
    r_p = 0.5 * particle_diameter
    r = np.sqrt(rng.uniform(0.0, (radius - r_p) ** 2, particles))
    angle = rng.uniform(0.0, 2.0 * math.pi, particles)
    position = np.column_stack(
        [r * np.cos(angle), r * np.sin(angle), rng.uniform(0.0, length, particles)]
    )
    velocity = np.zeros_like(position)
    velocity[:, 2] = particle_speed
    radii = np.full(particles, r_p)
    state = init_gas(model, porosity_field(grid, position, radii))
    dt = 0.5 * stability_limits(model, state).combined
    coupling_time = gas_time = 0.0
    iterations = 0
    for _ in range(steps):
        t0 = time.perf_counter()
        drag, _beta = particle_drag(model, state, position, velocity, radii)
        source = reaction_source(grid, position, drag)
        position[:, 2] = (position[:, 2] + particle_speed * dt) % length
        eps = porosity_field(grid, position, radii)
        t1 = time.perf_counter()
        state, info = gas_step(model, state, dt, porosity=eps, source=source)
        t2 = time.perf_counter()
        coupling_time += t1 - t0
        gas_time += t2 - t1
        iterations += info.pressure_iterations
    return {
        "gas_seconds_per_step": gas_time / steps,
        "coupling_seconds_per_step": coupling_time / steps,
        "gas_time_step": dt,
        "pressure_iterations": iterations / steps,
        "fluid_cells": float(grid.n_fluid),
    }


_COST = {
    "gas_seconds_per_step": ("s", "wall time per gas step, paper grid, moving particles"),
    "coupling_seconds_per_step": (
        "s",
        "wall time per step of porosity, drag and reaction (the coupling)",
    ),
    "gas_time_step": ("s", "gas time step used (half its stability limit)"),
    "pressure_iterations": ("1", "mean conjugate-gradient iterations per gas step"),
    "fluid_cells": ("1", "fluid cells of the paper grid"),
}


def gas_benchmark(gas: GasSettings) -> xr.Dataset:
    """The Poiseuille study, the coupled step cost and the terminal velocity as one dataset.

    From ``gas`` (its ``benchmark`` part required): the Poiseuille pipe (diameter, grids, U_s,
    steady tolerance) with the study's gas properties, gravity and cfl; the cost on the study's
    gas grid and U_s in a pipe of the Poiseuille diameter and the coupled benchmark's length,
    with its particles; the terminal velocity of those particles in the gas (Eqs. 10-14).
    """
    if gas.benchmark is None:
        raise ValueError("gas-benchmark needs the gas.benchmark settings (poiseuille, coupled)")
    poiseuille, coupled = gas.benchmark.poiseuille, gas.benchmark.coupled
    radius = 0.5 * poiseuille.pipe_diameter
    ds = poiseuille_study(
        poiseuille.cells_across,
        radius=radius,
        fluid_density=gas.fluid_density,
        viscosity=gas.viscosity,
        superficial_velocity=poiseuille.superficial_velocity,
        gravity=gas.gravity,
        cfl=gas.cfl,
        steady_tolerance=poiseuille.steady_tolerance,
    )
    cost = coupled_step_cost(
        radius=radius,
        length=coupled.pipe_length,
        cells_across=gas.grid.cells_across,
        axial_cells=gas.grid.axial_cells,
        particles=coupled.particles,
        particle_diameter=coupled.particle_diameter,
        particle_speed=coupled.particle_speed,
        fluid_density=gas.fluid_density,
        viscosity=gas.viscosity,
        superficial_velocity=gas.superficial_velocity,
        steps=coupled.steps,
        gravity=gas.gravity,
    )
    for name, value in cost.items():
        ds[name] = variable((), value, *_COST[name])
    vt = terminal_velocity(
        coupled.particle_diameter,
        coupled.particle_density,
        gas.fluid_density,
        gas.viscosity,
        gas.gravity,
    )
    ds["terminal_velocity"] = variable(
        (), vt, "m s-1", "terminal velocity in the gas: weight = drag of Eqs. 10-14"
    )
    return ds
