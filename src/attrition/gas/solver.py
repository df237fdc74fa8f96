"""Volume-averaged incompressible gas in a periodic pipe: Eqs. 15-16 of Lim & Wang (2005).

Solved, for a gas of constant density rho_f and viscosity mu_f with the local porosity eps::

    d(eps)/dt + div(eps u) = 0                                                       (Eq. 15)
    d(rho_f eps u)/dt + div(rho_f eps u u)
        = -eps grad P + div(mu_f eps grad u) + rho_f eps g - F                       (Eq. 16)

on the staggered grid of :mod:`attrition.gas.grid`, no-slip at the circular wall, periodic in z.
The pressure is split as ``P = -G z + p`` with ``p`` periodic and ``G`` (Pa/m) the mean pressure
gradient driving the flow up the pipe (+z), set each step by a flow-rate controller so that the
superficial gas velocity ``U_s = <eps u_z> = Q / (pi R^2)`` equals its configured value exactly.
``F`` (N/m^3, cell-centred) is the force per unit volume of the gas on the particles (the sum of
the Eq. 10 drags in the cell over its volume; :mod:`attrition.gas.coupling` builds it).

Method: a first-order (Chorin) pressure projection. The predictor advances Eq. 16 in its
conservative form by one forward-Euler step, ``(eps' u* - eps u) / dt = -div(eps u u) +
div(nu eps grad u) + eps' (g + G e_z / rho_f) - F / rho_f`` with ``eps`` and ``eps'`` the
porosity at the start and the end of the step and the fluxes of the start
(:mod:`attrition.gas.kernels`: upwind face values, face volume fluxes built from the grid-face
fluxes ``eps u`` that Eq. 15 constrains); the projection then makes ``u`` satisfy Eq. 15 with
the porosity of the end of the step,

    div(eps' u') = -(eps' - eps) / dt,  u' = u* - (dt / rho_f) grad p,

so that ``div(eps' grad p) = (rho_f / dt) (div(eps' u*) + (eps' - eps) / dt)``; the
correction ``-(dt / rho_f) grad p`` is the ``-eps' grad p`` of Eq. 16 over ``rho_f eps'``.
Porosity enters this pressure equation as face weights, so its matrix changes with the
particles. It is solved by compiled conjugate gradients preconditioned with an exact solver of
the same matrix at eps = 1 (:class:`SpectralPoisson`: dense eigenvectors of the small
cross-section operator, periodic tridiagonal solves along the axis, built once): the
preconditioned matrix has its spectrum within the range of the face porosities, so CG takes a
few iterations; with a porosity uniform over the grid the preconditioner is exact and used
alone. The controller adds the projected response to a uniform axial velocity, scaled to hit
the flow rate, and books it as a change of ``G``. The whole step runs in two compiled calls, the
predictor (:func:`attrition.gas.step_kernels.predict`: face porosities, advecting fluxes, node
forces, the three momentum components) and the projection with the controller
(:func:`attrition.gas.pressure_kernels.project_step`), which write their intermediate fields
into work arrays made once with the model (:mod:`attrition.gas.work`); the NumPy/SciPy
step it replaced is kept as the reference of ``tests/gas/test_compiled_step_equals_reference.py``
(same predictor to rounding, same CG iterates, agreement far inside ``pressure_rtol``).

Discrete momentum: every interior face flux of the predictor leaves one node and enters the
next and none crosses the wall, so advection moves the axial gas momentum ``sum eps u_z V``
between nodes without changing it, and the step changes it by exactly ``dt`` times the mean
pressure gradient, the gravity, the viscous and the particle forces and ``-sum eps' dp/dz V``
(the periodic pressure's, zero where eps does not vary along z). The advective form
``-(u . grad) u`` used before lost about 15 % of the axial pressure force in a developed
suspension (the upwind stencil's losses where the transverse gas velocity and the porosity
vary; ``tests/conveying/test_coupled_momentum_budget.py``).

The gas stress is the molecular viscosity of Eq. 16 alone: the paper names no turbulence
model, although its pipe flow (Re_D = 5e4 at 20 m/s) is turbulent; on the coarse grid the
first-order upwind advection adds a numerical diffusion of order |u| h / 2.

Steady states do not depend on dt (a property of the Chorin splitting with explicit terms).
The explicit step is stable for ``dt (outflow + nu * diag) / eps <= 1`` at every node: the
volume outflow ``sum eps u . n / h_d`` over the control volume's faces (``sum_d |u_d| / h_d``
in a uniform flow; the advection CFL) plus the viscous limit (:func:`stability_limits`). Every
step checks it, with the safety factor ``cfl`` of :class:`GasParameters`, before changing
anything.

Modules: this one holds the step's driver (the predictor's Numba kernels in
:mod:`attrition.gas.kernels` and :mod:`attrition.gas.step_kernels`), the stability check,
:func:`init_gas` and :func:`gas_step`; the pressure solve and projection are in
:mod:`attrition.gas.poisson` (kernels in :mod:`attrition.gas.pressure_kernels`), the
parameters, state and errors in :mod:`attrition.gas.state`, the flow rate, residual and
momentum budget in :mod:`attrition.gas.diagnostics`.
"""

from __future__ import annotations

import math

import numpy as np

from attrition.gas import pressure_kernels, step_kernels
from attrition.gas.diagnostics import superficial_velocity
from attrition.gas.grid import PipeGrid
from attrition.gas.poisson import GasModel, face_porosity, project, unconverged
from attrition.gas.state import (
    GasStabilityError,
    GasState,
    GasStepInfo,
    PorosityError,
    StabilityLimits,
)
from attrition.io.checks import positive

__all__ = ["gas_step", "init_gas", "stability_limits"]


# ------------------------------------------------------------------------- momentum predictor


def _advecting_fluxes(ux, uy, uz, ex, ey, ez):
    """Volume fluxes ``eps u`` (m/s) through the low x, y, z faces of each component's
    control volumes: each the mean of the two grid-face fluxes it overlaps (0 outside), as
    ``((xx, xy, xz), (yx, yy, yz), (zx, zy, zz))``, new arrays
    (:func:`attrition.gas.step_kernels.advecting_fluxes_into`)."""
    nx, ny, nz = uz.shape
    face_fluxes = (np.empty(ux.shape), np.empty(uy.shape), np.empty(uz.shape))
    fluxes = (
        (np.zeros((nx + 2, ny, nz)), np.zeros((nx + 1, ny + 1, nz)), np.zeros(ux.shape)),
        (np.zeros((nx + 1, ny + 1, nz)), np.zeros((nx, ny + 2, nz)), np.zeros(uy.shape)),
        (np.zeros(ux.shape), np.zeros(uy.shape), np.zeros(uz.shape)),
    )
    step_kernels.advecting_fluxes_into(ux, uy, uz, ex, ey, ez, face_fluxes, fluxes)
    return fluxes


_NO_FORCE = np.zeros((1, 1, 1, 3))


def _predict(model: GasModel, state: GasState, eps_new: np.ndarray, force, dt: float):
    """(u*_x, u*_y, u*_z): Eq. 16's predictor from ``state`` to the porosity ``eps_new``
    (new arrays); the largest CFL, viscous and combined rates (1/s) over the nodes go to
    ``model.work.rates[1]``, the face porosities of ``eps_new`` to ``model.work.new_faces``."""
    grid, params, work = model.grid, model.params, model.work
    rho = params.fluid_density
    return step_kernels.predict(
        state.u_x, state.u_y, state.u_z, state.porosity, eps_new,
        _NO_FORCE if force is None else force, force is not None,
        grid.xface_fluid, grid.yface_fluid, grid.cell_fluid,
        grid.theta_x, grid.theta_y, grid.theta_z, grid.h, grid.hz, dt,
        params.kinematic_viscosity, np.asarray(params.gravity, dtype=np.float64),
        state.pressure_gradient / rho, rho,
        work.faces, work.new_faces, work.face_fluxes, work.fluxes, work.forces, work.rates,
    )  # fmt: skip


def _limits_from_rates(rates: np.ndarray) -> StabilityLimits:
    inverse = [1.0 / r if r > 0.0 else math.inf for r in rates.tolist()]  # Python floats
    return StabilityLimits(cfl=inverse[0], viscous=inverse[1], combined=inverse[2])


def stability_limits(model: GasModel, state: GasState) -> StabilityLimits:
    """The explicit step's largest stable dt (s) for ``state``: CFL, viscous and together."""
    _predict(model, state, state.porosity, None, 1.0)
    return _limits_from_rates(model.work.rates[1])


def _check_dt(model: GasModel, dt: float, rates: np.ndarray, state: GasState) -> None:
    limits = _limits_from_rates(rates)
    cfl = model.params.cfl
    if dt > cfl * limits.combined:
        binding = "CFL (advection)" if limits.cfl < limits.viscous else "viscous"
        raise GasStabilityError(
            f"gas time step dt={dt:.6g} s exceeds the explicit step's stability limit "
            f"cfl*dt_max={cfl * limits.combined:.6g} s (cfl={cfl}); CFL (advection) limit "
            f"{limits.cfl:.6g} s, viscous limit {limits.viscous:.6g} s, the {binding} limit "
            "binds; reduce the gas time step",
            state,
        )


def _validate_porosity(grid: PipeGrid, porosity: np.ndarray, state: GasState) -> np.ndarray:
    eps = np.ascontiguousarray(porosity, dtype=np.float64)  # one signature of the kernels
    if eps.shape != grid.shape:
        raise ValueError(f"porosity must have shape {grid.shape}, got {eps.shape}")
    eps, bad, first = step_kernels.checked_porosity(eps, grid.cell_fluid)  # a copy, solid 1
    if bad:
        where = np.unravel_index(first, grid.shape)
        raise PorosityError(
            f"porosity outside (0, 1] in {bad} fluid cell(s), e.g. cell "
            f"{tuple(int(w) for w in where)}: {eps.ravel()[first]!r}; the state before the "
            "step is attached",
            state,
        )
    return eps


def _validate_source(grid: PipeGrid, source: np.ndarray | None) -> np.ndarray | None:
    if source is None:
        return None
    force = np.ascontiguousarray(source, dtype=np.float64)  # one signature of the kernels
    if force.shape != (*grid.shape, 3):
        raise ValueError(f"source must have shape {(*grid.shape, 3)}, got {force.shape}")
    if not step_kernels.all_finite(force.ravel()):
        raise ValueError("source must be finite")
    return force


# -------------------------------------------------------------------------------- init and step


def init_gas(model: GasModel, porosity: np.ndarray | None = None) -> GasState:
    """A gas at the configured superficial velocity: plug flow, projected onto Eq. 15.

    ``porosity`` ``[nx, ny, nz]`` in (0, 1] (1 everywhere if omitted). The mean pressure
    gradient starts at the value that carries the gas's own weight, ``-rho_f g_z``.
    """
    grid, params = model.grid, model.params
    shape = grid.shape
    state = GasState(
        u_x=np.zeros((shape[0] + 1, shape[1], shape[2])),
        u_y=np.zeros((shape[0], shape[1] + 1, shape[2])),
        u_z=np.zeros(shape),
        pressure=np.zeros(shape),
        porosity=np.ones(shape),
        pressure_gradient=-params.fluid_density * params.gravity[2],
    )
    if porosity is not None:
        state.porosity = _validate_porosity(grid, porosity, state)
    ex, ey, ez = face_porosity(state.porosity)
    state.u_z[:] = np.where(grid.cell_fluid[:, :, None], 1.0, 0.0)
    project(model, state, state.u_x, state.u_y, state.u_z, (ex, ey, ez), None)
    scale = params.superficial_velocity / superficial_velocity(grid, state)
    for component in (state.u_x, state.u_y, state.u_z):
        component *= scale
    return state


def gas_step(
    model: GasModel,
    state: GasState,
    dt: float,
    *,
    porosity: np.ndarray | None = None,
    source: np.ndarray | None = None,
    check_stability: bool = True,
) -> tuple[GasState, GasStepInfo]:
    """Advance the gas by ``dt`` (s); return the new state and the step's diagnostics.

    ``porosity`` ``[nx, ny, nz]``: eps at the end of the step (unchanged if omitted); ``source``
    ``[nx, ny, nz, 3]``: F of Eq. 16 (N/m^3) over the step (none if omitted). ``state`` is not
    modified. Raises :class:`GasStabilityError` (dt above the CFL/viscous limit),
    :class:`PorosityError` (eps outside (0, 1]) or :class:`PressureSolveError`, each carrying
    ``state`` so that the caller can save it. ``check_stability=False`` skips the CFL/viscous
    check (only for :mod:`attrition.stability.gas`, which measures where the step fails).
    """
    positive("dt", dt)
    grid, params = model.grid, model.params
    rho = params.fluid_density
    eps_new = state.porosity if porosity is None else _validate_porosity(grid, porosity, state)
    force = _validate_source(grid, source)

    ux, uy, uz = _predict(model, state, eps_new, force, dt)
    rates = model.work.rates[1]
    cfl_rate, viscous_rate = float(rates[0]), float(rates[1])
    if check_stability:
        _check_dt(model, dt, rates, state)
    target = params.superficial_velocity * grid.area * grid.nz / (grid.h * grid.h)
    work = model.work
    potential, alpha, iterations, status, residual, flow = pressure_kernels.project_step(
        ux, uy, uz, state.porosity, eps_new, work.new_faces, porosity is not None,
        model.poisson.pattern, model.poisson.spectral, grid.h, grid.hz, grid.cell_weight, dt,
        params.pressure_rtol, params.pressure_maxiter, target, work.weights, work.cell,
        work.no_change, work.solve, work.phi, work.psi, work.velocity,
    )  # fmt: skip
    if status != 0:
        raise unconverged(params, iterations, state)
    potential *= rho / dt
    new = GasState(
        u_x=ux,
        u_y=uy,
        u_z=uz,
        pressure=potential,
        porosity=eps_new,
        pressure_gradient=state.pressure_gradient + alpha * rho / dt,
        time=state.time + dt,
        steps=state.steps + 1,
    )
    info = GasStepInfo(
        continuity_residual=residual / (grid.h * grid.h),
        pressure_iterations=iterations,
        superficial_velocity=flow * grid.h * grid.h / grid.nz / grid.area,
        pressure_gradient=new.pressure_gradient,
        cfl_rate=cfl_rate,
        viscous_rate=viscous_rate,
    )
    return new, info
