"""Stability atlas of the gas step (Eqs. 15-16 of Lim & Wang 2005): CFL and the pressure solve.

Two sweeps of the project's own step (:func:`attrition.gas.gas_step`), the study's ``gas`` and
``dem.scene`` settings:

**CFL.** The explicit step is guarded by ``dt <= cfl * dt_max`` (:func:`attrition.gas.
stability_limits`: the advection outflow plus the viscous limit at every node; ``cfl`` = 0.8 in
the configuration). With the check off (``check_stability=False``), ``dt`` = (CFL number) x
``dt_max`` of the start state, CFL 0.1-1.5, for two flows: the *uniform flow* (eps = 1, the
plug flow of :func:`attrition.gas.init_gas`) and the *developed suspension*, a frozen particle
field: the scene's ``n_particles`` spheres inserted at its seed (the real insertion and the
real porosity of :func:`attrition.gas.coupling.porosity_field`), their Di Felice reaction F
held over the run. A frozen field, because the CFL question is the gas step's: a coupled run
would move the particles between the two runs compared below and mix the DEM's own divergence
into the measure. A small random perturbation (``amplitude`` U_s, seeded) is added to the
velocity, the perturbed and the unperturbed flow are stepped side by side and the difference
is renormalised every step (the largest-Lyapunov method): the growth rate sigma (1/s) is the
mean of ``ln(|du_k| / |du_{k-1}|) / dt`` over the second half of ``window`` s (the same
physical time at every CFL). The flows themselves grow perturbations at a rate that does not
depend on dt (the plug flow's wall shear layer at Re_D = 5e4 with no turbulence model is
physically unstable), so the *numerical* excess is ``(sigma - sigma_0) dt`` per step, sigma_0
the rate at the smallest CFL; the step **fails** where that excess exceeds
:data:`EXCESS_GROWTH` per step, or the flow stops being finite. The CFL number of a run is the
largest ``dt / dt_max`` over its steps (what the guard compares with ``cfl``; it rises as the
plug flow accelerates in the core).

**Pressure solve.** Conjugate gradients preconditioned with the exact eps = 1 solver
(:mod:`attrition.gas.poisson`): the iterations and the continuity residual
``max |div(eps u) + d(eps)/dt|`` (over U_s) of one step through a packed pile at the wall (the
fluid cells at ``x > R / 2`` over the top fifth of the pipe, porosity ``eps_pile``; 0.36 is the
bend's pile) from eps_pile = 1 (uniform: the preconditioner is exact, no iteration) down far
below any packing (1e-15), on grids of several sizes (``hz / h`` as in the configuration). The
solve runs with ``pressure_maxiter`` raised to :data:`UNGUARDED_MAXITER`; it **fails** where CG
does not converge there or the residual exceeds 1 % of U_s; the guard (the configuration's
``pressure_maxiter``) refuses where a solve needs more iterations than that (then the guarded
step is rerun to confirm that it raises).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import xarray as xr

from attrition.conveying import development
from attrition.gas import GasModel, GasState, coupling, gas_step, init_gas, stability_limits
from attrition.gas.grid import PipeGrid, make_grid
from attrition.gas.poisson import make_gas_model
from attrition.gas.state import GasError, PressureSolveError
from attrition.io.netcdf import variable
from attrition.io.settings import DemSceneSettings, GasSettings

__all__ = [
    "EXCESS_GROWTH",
    "SECTIONS",
    "UNGUARDED_MAXITER",
    "GasAtlasRanges",
    "atlas_from_settings",
    "cfl_sweep",
    "gas_atlas",
    "perturbation_growth",
    "pile_porosity",
    "pressure_sweep",
]

SECTIONS = ("gas", "dem.scene")

EXCESS_GROWTH = 0.01
"""Numerical growth per step (ln of the amplification, beyond the flow's own) that counts as
unstable: a factor e in 100 steps."""

UNGUARDED_MAXITER = 5000
"""Conjugate-gradient iterations allowed when measuring where the pressure solve fails."""

RESIDUAL_FAILURE = 1.0e-2
"""Continuity residual (over U_s) above which a pressure solve counts as wrong."""


_FULL_CFL = (0.1, 0.2, 0.4, 0.6, 0.7, 0.8, 0.85, 0.9, 0.95, 1.0, 1.05, 1.1, 1.2, 1.3, 1.5)
_FULL_PILES = (1.0, 0.7, 0.5, 0.36, 0.1, 1e-2, 1e-4, 1e-6, 1e-8, 1e-10, 1e-12, 1e-15)


@dataclass(frozen=True)
class GasAtlasRanges:
    """What the gas atlas sweeps: CFL numbers (1), the measuring window (s), the pile
    porosities (1) and the grids (cells across the diameter)."""

    cfl_numbers: tuple[float, ...]
    window: float
    pile_porosities: tuple[float, ...]
    cells_across: tuple[int, ...]
    amplitude: float = 1.0e-6
    seed: int = 0

    @classmethod
    def of_scale(cls, scale: str) -> GasAtlasRanges:
        if scale == "full":
            return cls(
                cfl_numbers=_FULL_CFL,
                window=0.1,
                pile_porosities=_FULL_PILES,
                cells_across=(8, 12, 16),
            )
        if scale == "reduced":
            return cls(
                cfl_numbers=(0.2, 0.8, 1.0, 1.2, 1.5),
                window=0.02,
                pile_porosities=(1.0, 0.36, 1e-6, 1e-15),
                cells_across=(8, 12),
            )
        raise ValueError(f"scale must be 'full' or 'reduced', got {scale!r}")


# ------------------------------------------------------------------------------------- CFL


def _copy(state: GasState) -> GasState:
    return dataclasses.replace(
        state, u_x=state.u_x.copy(), u_y=state.u_y.copy(), u_z=state.u_z.copy()
    )


def _difference(a: GasState, b: GasState) -> float:
    """L2 norm (m/s) of the velocity difference over all faces."""
    return float(
        np.sqrt(
            sum(np.sum((p - q) ** 2) for p, q in ((a.u_x, b.u_x), (a.u_y, b.u_y), (a.u_z, b.u_z)))
        )
    )


def _perturbed(grid: PipeGrid, state: GasState, amplitude: float, seed: int) -> GasState:
    """``state`` plus seeded Gaussian noise of ``amplitude`` (m/s) on the fluid faces."""
    rng = np.random.default_rng(seed)
    out = _copy(state)
    masks = (grid.xface_fluid, grid.yface_fluid, grid.cell_fluid)
    for component, mask in zip((out.u_x, out.u_y, out.u_z), masks, strict=True):
        component += amplitude * rng.standard_normal(component.shape) * mask[:, :, None]
    return out


@dataclass(frozen=True)
class Growth:
    """One run of :func:`perturbation_growth`: growth rate sigma (1/s) over the window's second
    half, dt (s), the largest dt / dt_max over the steps, steps done and whether it stayed
    finite to the end."""

    rate: float
    dt: float
    cfl_number: float
    steps: int
    finite: bool


def perturbation_growth(
    model: GasModel,
    state: GasState,
    *,
    dt: float,
    window: float,
    porosity: np.ndarray | None = None,
    source: np.ndarray | None = None,
    amplitude: float = 1.0e-6,
    seed: int = 0,
) -> Growth:
    """Growth rate of a small perturbation of ``state`` under the unguarded gas step ``dt``.

    ``amplitude`` in units of U_s. The perturbed and unperturbed flows are stepped together
    (``porosity`` and ``source`` held) for ``window`` s; the difference is scaled back to its
    first size after every step. A run that stops being finite (or whose pressure solve fails)
    ends there, its rate from the steps it made.
    """
    grid = model.grid
    n_steps = max(4, round(window / dt))
    reference = state
    perturbed = _perturbed(grid, state, amplitude * model.params.superficial_velocity, seed)
    size = _difference(perturbed, reference)
    logs: list[float] = []
    largest = 0.0
    finite = True
    for _ in range(n_steps):
        largest = max(largest, dt / stability_limits(model, reference).combined)
        try:
            reference, _ = gas_step(
                model, reference, dt, porosity=porosity, source=source, check_stability=False
            )
            perturbed, _ = gas_step(
                model, perturbed, dt, porosity=porosity, source=source, check_stability=False
            )
        except GasError:
            finite = False
            break
        now = _difference(perturbed, reference)
        if not (np.isfinite(now) and now > 0.0 and np.isfinite(reference.u_z).all()):
            finite = False
            break
        logs.append(float(np.log(now / size)))
        for p, q in (
            (perturbed.u_x, reference.u_x),
            (perturbed.u_y, reference.u_y),
            (perturbed.u_z, reference.u_z),
        ):
            p[:] = q + (p - q) * (size / now)
    half = logs[len(logs) // 2 :]
    rate = float(np.mean(half) / dt) if half else float("inf")
    if not finite:
        rate = max(rate, float(np.max(logs) / dt) if logs else float("inf"))
    return Growth(rate, dt, largest, len(logs), finite)


def frozen_suspension(
    scene: DemSceneSettings, gas: GasSettings
) -> tuple[GasModel, GasState, np.ndarray, np.ndarray]:
    """The study's grid with its particles frozen where the insertion put them: ``(model,
    gas state, porosity, F)``, F the reaction of their Di Felice drag in that gas (N/m^3)."""
    coupled = development.coupled_scene(scene, gas, restitution=float(scene.restitution_pp))
    state = development.initial_state(scene, coupled, seed=int(scene.seed))
    grid = coupled.gas.grid
    particles = state.particles
    porosity, source, _ = coupling.cell_fields(
        grid, particles.position, particles.radius, state.drag
    )
    return coupled.gas, state.gas, porosity, source


def uniform_flow(scene: DemSceneSettings, gas: GasSettings) -> tuple[GasModel, GasState]:
    """The study's grid and gas without particles: the plug flow at U_s (eps = 1)."""
    coupled = development.coupled_scene(scene, gas, restitution=float(scene.restitution_pp))
    return coupled.gas, init_gas(coupled.gas)


def cfl_sweep(
    model: GasModel,
    state: GasState,
    cfl_numbers: tuple[float, ...],
    *,
    window: float,
    porosity: np.ndarray | None = None,
    source: np.ndarray | None = None,
    amplitude: float = 1.0e-6,
    seed: int = 0,
) -> list[Growth]:
    """:func:`perturbation_growth` at ``dt = c dt_max(state)`` for each CFL number ``c``."""
    dt_max = stability_limits(model, state).combined
    return [
        perturbation_growth(
            model,
            state,
            dt=c * dt_max,
            window=window,
            porosity=porosity,
            source=source,
            amplitude=amplitude,
            seed=seed,
        )
        for c in cfl_numbers
    ]


def excess_growth(runs: list[Growth]) -> np.ndarray:
    """Numerical growth per step beyond the flow's own: ``(sigma - sigma_0) dt``, sigma_0
    the rate of the run with the smallest dt (inf for a run that blew up)."""
    base = min(runs, key=lambda g: g.dt).rate
    return np.array([(g.rate - base) * g.dt if g.finite else np.inf for g in runs])


def first_failure(cfl: np.ndarray, excess: np.ndarray, threshold: float) -> float:
    """The CFL number where ``excess`` first exceeds ``threshold``, linear between the sweep's
    points (by CFL number); NaN when it never does."""
    order = np.argsort(cfl)
    c, e = cfl[order], np.minimum(excess[order], 1e300)
    above = np.flatnonzero(e > threshold)
    if above.size == 0:
        return float("nan")
    k = int(above[0])
    if k == 0:
        return float(c[0])
    fraction = (threshold - e[k - 1]) / (e[k] - e[k - 1])
    return float(c[k - 1] + min(1.0, fraction) * (c[k] - c[k - 1]))


# --------------------------------------------------------------------------- pressure solve


def pile_porosity(grid: PipeGrid, eps_pile: float) -> np.ndarray:
    """eps[nx, ny, nz]: 1, and ``eps_pile`` in the fluid cells at ``x > R / 2`` over the top
    fifth of the pipe (a packed pile against the wall, as in the bend)."""
    xx = np.broadcast_to(grid.x[:, None], grid.cell_fluid.shape)
    wall = (xx > 0.5 * grid.radius) & grid.cell_fluid
    z = (np.arange(grid.nz) + 0.5) * grid.hz
    pile = wall[:, :, None] & (z > 0.8 * grid.nz * grid.hz)[None, None, :]
    return np.where(pile, eps_pile, 1.0)


@dataclass(frozen=True)
class PressureSolve:
    """One pile of :func:`pressure_solve`: CG iterations of the step (both of its solves),
    continuity residual over U_s, converged within :data:`UNGUARDED_MAXITER`, and whether the
    guard (the configured ``pressure_maxiter``) refused it."""

    iterations: int
    residual: float
    converged: bool
    guard_refuses: bool


def pressure_solve(model: GasModel, eps_pile: float, guard_maxiter: int) -> PressureSolve:
    """The step through the pile of :func:`pile_porosity`: the flow projected through it
    (:func:`attrition.gas.init_gas`), then one step of half its stability limit, the pile
    held; solved with ``pressure_maxiter`` = :data:`UNGUARDED_MAXITER`."""
    params = dataclasses.replace(model.params, pressure_maxiter=UNGUARDED_MAXITER)
    loose = dataclasses.replace(model, params=params)
    eps = pile_porosity(model.grid, eps_pile)
    try:
        start = init_gas(loose, eps)
        dt = 0.5 * stability_limits(loose, start).combined
        _, info = gas_step(loose, start, dt)
    except PressureSolveError:
        return PressureSolve(UNGUARDED_MAXITER, float("nan"), False, True)
    refuses = False
    if info.pressure_iterations > guard_maxiter:  # each of the two solves may still pass
        guarded = dataclasses.replace(model.params, pressure_maxiter=guard_maxiter)
        try:
            gas_step(dataclasses.replace(model, params=guarded), start, dt)
        except PressureSolveError:
            refuses = True
    residual = info.continuity_residual / model.params.superficial_velocity
    return PressureSolve(info.pressure_iterations, residual, True, refuses)


def pressure_sweep(
    scene: DemSceneSettings, gas: GasSettings, ranges: GasAtlasRanges
) -> dict[str, np.ndarray]:
    """:func:`pressure_solve` over ``ranges.cells_across`` x ``ranges.pile_porosities``."""
    params = development.coupled_scene(scene, gas, restitution=float(scene.restitution_pp))
    base = params.gas
    shape = (len(ranges.cells_across), len(ranges.pile_porosities))
    out = {k: np.zeros(shape) for k in ("iterations", "residual", "converged", "refuses")}
    aspect = gas.grid.axial_cells / gas.grid.cells_across
    for i, n in enumerate(ranges.cells_across):
        grid = make_grid(base.grid.radius, base.grid.length, n, max(3, round(aspect * n)))
        model = make_gas_model(grid, base.params)
        for j, eps in enumerate(ranges.pile_porosities):
            solve = pressure_solve(model, eps, int(gas.pressure_maxiter))
            out["iterations"][i, j] = solve.iterations
            out["residual"][i, j] = solve.residual
            out["converged"][i, j] = solve.converged
            out["refuses"][i, j] = solve.guard_refuses
    return out


# ---------------------------------------------------------------------------------- the atlas


def _largest(values: np.ndarray, where: np.ndarray) -> float:
    """The largest of ``values`` where ``where`` holds; NaN if nowhere."""
    return float(values[where].max()) if where.any() else float("nan")


def gas_atlas(scene: DemSceneSettings, gas: GasSettings, ranges: GasAtlasRanges) -> xr.Dataset:
    """Both sweeps of the module docstring over ``ranges`` (:meth:`GasAtlasRanges.of_scale`)."""
    flows = {
        "uniform flow": (*uniform_flow(scene, gas), None, None),
        "developed suspension (frozen particles)": frozen_suspension(scene, gas),
    }
    rate, step, cfl, excess, failure = [], [], [], [], []
    for model, state, porosity, source in flows.values():
        runs = cfl_sweep(
            model,
            state,
            ranges.cfl_numbers,
            window=ranges.window,
            porosity=porosity,
            source=source,
            amplitude=ranges.amplitude,
            seed=ranges.seed,
        )
        c = np.array([g.cfl_number for g in runs])
        e = excess_growth(runs)
        rate.append([g.rate for g in runs])
        step.append([g.dt for g in runs])
        cfl.append(c)
        excess.append(e)
        failure.append(first_failure(c, e, EXCESS_GROWTH))
    pressure = pressure_sweep(scene, gas, ranges)
    piles = np.array(ranges.pile_porosities)
    wrong = (pressure["converged"] == 0) | ~(pressure["residual"] <= RESIDUAL_FAILURE)
    pressure_failure = [_largest(piles, row) for row in wrong]
    pressure_guard = [_largest(piles, row) for row in pressure["refuses"] > 0]
    flow_dims = ("flow", "nominal_cfl")
    ds = xr.Dataset(
        {
            "growth_rate": variable(
                flow_dims, np.array(rate), "s-1", "growth rate of a small perturbation"
            ),
            "excess_growth_per_step": variable(
                flow_dims,
                np.array(excess),
                "1",
                "numerical growth per step beyond the flow's own, (sigma - sigma_0) dt",
            ),
            "time_step": variable(flow_dims, np.array(step), "s", "gas time step"),
            "cfl_number": variable(
                flow_dims, np.array(cfl), "1", "largest dt / dt_max over the run's steps"
            ),
            "failure_cfl": variable(
                "flow",
                np.array(failure),
                "1",
                f"CFL number where the excess growth first exceeds {EXCESS_GROWTH} per step",
            ),
            "guard_cfl": variable(
                (), float(gas.cfl), "1", "CFL number above which the gas step refuses (gas.cfl)"
            ),
            "pressure_iterations": variable(
                ("cells_across", "pile_porosity"),
                pressure["iterations"],
                "1",
                "conjugate-gradient iterations of the step through the pile",
            ),
            "pressure_residual": variable(
                ("cells_across", "pile_porosity"),
                pressure["residual"],
                "1",
                "continuity residual max |div(eps u) + d(eps)/dt| over U_s",
            ),
            "pressure_converged": variable(
                ("cells_across", "pile_porosity"),
                pressure["converged"].astype(np.int8),
                "1",
                f"1 where CG converged within {UNGUARDED_MAXITER} iterations",
            ),
            "pressure_guard_refuses": variable(
                ("cells_across", "pile_porosity"),
                pressure["refuses"].astype(np.int8),
                "1",
                "1 where the configured pressure_maxiter stops the step",
            ),
            "pressure_failure_porosity": variable(
                "cells_across",
                np.array(pressure_failure),
                "1",
                "largest pile porosity at which the solve fails (NaN: none in the range)",
            ),
            "pressure_guard_porosity": variable(
                "cells_across",
                np.array(pressure_guard),
                "1",
                "largest pile porosity at which pressure_maxiter refuses (NaN: none)",
            ),
            "guard_maxiter": variable(
                (), int(gas.pressure_maxiter), "1", "configured pressure_maxiter"
            ),
        },
        coords={
            "flow": ("flow", list(flows)),
            "nominal_cfl": variable(
                "nominal_cfl",
                np.array(ranges.cfl_numbers),
                "1",
                "dt over dt_max of the start state",
            ),
            "cells_across": variable(
                "cells_across",
                np.array(ranges.cells_across),
                "1",
                "gas cells across the pipe diameter",
            ),
            "pile_porosity": variable(
                "pile_porosity",
                np.array(ranges.pile_porosities),
                "1",
                "porosity of the packed pile at the wall",
            ),
        },
    )
    ds.attrs.update(
        title="Stability atlas: the gas step (CFL and pressure solve)",
        equations=[
            "Eq. 15: d(eps)/dt + div(eps u) = 0",
            "Eq. 16: d(rho_f eps u)/dt + div(rho_f eps u u) = -eps grad P + div(mu_f eps grad u)"
            " + rho_f eps g - F",
            "explicit limit: dt (outflow + nu diag) / eps <= 1 at every node",
        ],
        excess_growth_threshold=EXCESS_GROWTH,
        residual_failure=RESIDUAL_FAILURE,
        unguarded_maxiter=UNGUARDED_MAXITER,
        window_s=ranges.window,
        perturbation_amplitude=ranges.amplitude,
    )
    return ds


def atlas_from_settings(section: Callable[[str, type], object], *, scale: str) -> xr.Dataset:
    """The gas atlas from the ``gas`` and ``dem.scene`` settings."""
    gas = section("gas", GasSettings)
    scene = section("dem.scene", DemSceneSettings)
    return gas_atlas(scene, gas, GasAtlasRanges.of_scale(scale))
