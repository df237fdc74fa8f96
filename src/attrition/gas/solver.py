"""Volume-averaged incompressible gas in a periodic pipe: Eqs. 15-16 of Lim & Wang (2005).

Solved, for a gas of constant density rho_f and viscosity mu_f with the local porosity eps:

    d(eps)/dt + div(eps u) = 0                                                       (Eq. 15)
    d(rho_f eps u)/dt + div(rho_f eps u u)
        = -eps grad P + div(mu_f eps grad u) + rho_f eps g - F                       (Eq. 16)

on the staggered grid of :mod:`attrition.gas.grid`, no-slip at the circular wall, periodic in z.
The pressure is split as ``P = -G z + p`` with ``p`` periodic and ``G`` (Pa/m) the mean pressure
gradient driving the flow up the pipe (+z), set each step by a flow-rate controller so that the
superficial gas velocity ``U_s = <eps u_z> = Q / (pi R^2)`` equals its configured value exactly.
``F`` (N/m^3, cell-centred) is the force per unit volume of the gas on the particles (the sum of
the Eq. 10 drags in the cell over its volume; :mod:`attrition.coupling` builds it).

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
particles. It is solved by conjugate gradients (``scipy.sparse.linalg.cg``) preconditioned
with an exact solver of the same matrix at eps = 1 (:class:`SpectralPoisson`: FFT along the
periodic axis, a dense eigendecomposition of the small cross-section operator, built once): the
preconditioned matrix has its spectrum within the range of the face porosities, so CG takes a
few iterations; with a porosity uniform over the grid the preconditioner is exact and used
alone. The controller adds the projected response to a uniform axial velocity, scaled to hit
the flow rate, and books it as a change of ``G``.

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
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import scipy.fft
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from attrition.gas.grid import PipeGrid
from attrition.gas.kernels import momentum_rate

__all__ = [
    "GasError",
    "GasModel",
    "GasParameters",
    "GasStabilityError",
    "GasState",
    "GasStepInfo",
    "PorosityError",
    "PressureSolveError",
    "SpectralPoisson",
    "StabilityLimits",
    "continuity_residual",
    "gas_step",
    "init_gas",
    "make_gas_model",
    "momentum_budget",
    "stability_limits",
    "superficial_velocity",
    "wall_shear_force",
]


class GasError(ValueError):
    """A gas step refused or failed; ``state`` is the last good state, for saving."""

    def __init__(self, message: str, state: GasState | None = None) -> None:
        super().__init__(message)
        self.state = state


class GasStabilityError(GasError):
    """The time step exceeds the explicit step's CFL or viscous limit."""


class PorosityError(GasError):
    """A fluid cell's porosity left (0, 1]."""


class PressureSolveError(GasError):
    """The pressure equation did not converge (or gave non-finite values)."""


@dataclass(frozen=True)
class GasParameters:
    """Physical and numerical parameters of the gas (SI units).

    ``fluid_density`` rho_f (kg/m^3), ``viscosity`` mu_f (Pa s), ``superficial_velocity`` U_s
    (m/s) held by the controller, ``gravity`` (m/s^2, 3-vector; the pipe axis is +z),
    ``cfl`` the fraction of the explicit stability limit a step may use, ``pressure_rtol`` and
    ``pressure_maxiter`` of the conjugate-gradient pressure solve.
    """

    fluid_density: float
    viscosity: float
    superficial_velocity: float
    gravity: tuple[float, float, float] = (0.0, 0.0, -9.81)
    cfl: float = 0.8
    pressure_rtol: float = 1.0e-10
    pressure_maxiter: int = 200

    def __post_init__(self) -> None:
        for name in ("fluid_density", "viscosity"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                raise ValueError(f"{name} must be finite and > 0, got {value!r}")
        if not math.isfinite(self.superficial_velocity):
            raise ValueError(
                f"superficial_velocity must be finite, got {self.superficial_velocity!r}"
            )
        if len(self.gravity) != 3 or not all(math.isfinite(g) for g in self.gravity):
            raise ValueError(f"gravity must be three finite numbers, got {self.gravity!r}")
        if not (0.0 < self.cfl <= 1.0):
            raise ValueError(f"cfl must lie in (0, 1], got {self.cfl!r}")
        if not (0.0 < self.pressure_rtol < 1.0):
            raise ValueError(f"pressure_rtol must lie in (0, 1), got {self.pressure_rtol!r}")
        if int(self.pressure_maxiter) != self.pressure_maxiter or self.pressure_maxiter < 1:
            raise ValueError(
                f"pressure_maxiter must be an integer >= 1, got {self.pressure_maxiter!r}"
            )

    @property
    def kinematic_viscosity(self) -> float:
        return self.viscosity / self.fluid_density

    @classmethod
    def from_config(cls, gas: dict) -> GasParameters:
        """From the ``gas`` section of ``config/config.yaml`` (gravity along -z)."""
        return cls(
            fluid_density=float(gas["fluid_density"]),
            viscosity=float(gas["viscosity"]),
            superficial_velocity=float(gas["superficial_velocity"]),
            gravity=(0.0, 0.0, -float(gas["gravity"])),
            cfl=float(gas["cfl"]),
            pressure_rtol=float(gas["pressure_rtol"]),
            pressure_maxiter=int(gas["pressure_maxiter"]),
        )


@dataclass
class GasState:
    """The gas at one instant. Shapes from the grid (``nx, ny, nz``; see :mod:`.grid`).

    ``u_x[nx + 1, ny, nz]``, ``u_y[nx, ny + 1, nz]``, ``u_z[nx, ny, nz]``: face velocities
    (m/s), zero at non-fluid faces. ``pressure[nx, ny, nz]``: the periodic part p of the
    pressure (Pa, zero mean over the fluid cells). ``porosity[nx, ny, nz]``: eps of each cell
    (1; set to 1 in solid cells). ``pressure_gradient``: G = -d<P>/dz (Pa/m) of the last step.
    ``time`` (s) and ``steps`` taken.
    """

    u_x: np.ndarray
    u_y: np.ndarray
    u_z: np.ndarray
    pressure: np.ndarray
    porosity: np.ndarray
    pressure_gradient: float
    time: float = 0.0
    steps: int = 0


@dataclass(frozen=True)
class GasStepInfo:
    """Diagnostics of one step: the continuity residual ``max |div(eps u) + d(eps)/dt|`` of
    the new state in units of ``U_s`` (m/s, a velocity: the residual volume flux per cell face
    area), pressure-solve iterations (0 for a direct solve), the superficial velocity after the
    step (m/s), the imposed mean pressure gradient (Pa/m) and the stability rates (1/s)."""

    continuity_residual: float
    pressure_iterations: int
    superficial_velocity: float
    pressure_gradient: float
    cfl_rate: float
    viscous_rate: float


@dataclass(frozen=True)
class StabilityLimits:
    """Largest stable explicit time steps (s): advection alone, viscosity alone, together."""

    cfl: float
    viscous: float
    combined: float


class SpectralPoisson:
    """Exact solver of the eps = 1 pressure matrix ``K1 = B^T diag(A_f / h_d) B`` of a grid.

    ``K1 = K2 (x) I + (h^2 / hz) I (x) Lz``: the cross-section's graph Laplacian ``K2`` (fluid
    cells, weights ``hz``) and the periodic second difference ``Lz`` along z. ``Lz`` is
    diagonalised by the discrete Fourier transform (eigenvalues ``2 - 2 cos(2 pi m / nz)``),
    ``K2`` once by a dense symmetric eigendecomposition (it has a few hundred rows at most), so
    a solve is a real FFT along z, two small dense products and an inverse FFT. The constant,
    the null space of every pressure matrix here, is mapped to 0 (the pseudo-inverse), so the
    solution has zero mean.
    """

    def __init__(self, grid: PipeGrid) -> None:
        fluid = grid.cell_fluid
        index = np.full(fluid.shape, -1, dtype=np.int64)
        index[fluid] = np.arange(int(fluid.sum()))
        n2 = int(fluid.sum())
        k2 = np.zeros((n2, n2))
        pair_x = fluid[:-1, :] & fluid[1:, :]
        pair_y = fluid[:, :-1] & fluid[:, 1:]
        for a, b in (
            (index[:-1, :][pair_x], index[1:, :][pair_x]),
            (index[:, :-1][pair_y], index[:, 1:][pair_y]),
        ):
            np.add.at(k2, (a, a), grid.hz)
            np.add.at(k2, (b, b), grid.hz)
            np.add.at(k2, (a, b), -grid.hz)
            np.add.at(k2, (b, a), -grid.hz)
        mu, self.vectors = np.linalg.eigh(k2)
        modes = np.arange(grid.nz // 2 + 1)
        lam = 2.0 - 2.0 * np.cos(2.0 * np.pi * modes / grid.nz)
        denominator = mu[:, None] + grid.h * grid.h / grid.hz * lam[None, :]
        tiny = 1.0e-10 * float(np.max(np.abs(denominator)))
        inverse = np.where(np.abs(denominator) > tiny, 1.0 / denominator, 0.0)
        self.inverse = np.repeat(inverse, 2, axis=1)  # real and imaginary parts side by side
        self.n2, self.nz = n2, grid.nz

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        """``K1^+ rhs`` for ``rhs`` over the fluid cells (C order, z fastest)."""
        spectrum = scipy.fft.rfft(rhs.reshape(self.n2, self.nz), axis=1)
        parts = spectrum.view(np.float64)  # (n2, 2 modes): real arithmetic with real vectors
        parts = self.vectors @ (self.inverse * (self.vectors.T @ parts))
        return scipy.fft.irfft(parts.view(np.complex128), n=self.nz, axis=1).ravel()


@dataclass(frozen=True)
class GasModel:
    """The grid, the parameters and the exact eps = 1 pressure solver (built once)."""

    grid: PipeGrid
    params: GasParameters
    poisson: SpectralPoisson = field(repr=False)
    incidence_t: sp.csr_matrix = field(repr=False)


def make_gas_model(grid: PipeGrid, params: GasParameters) -> GasModel:
    """Prepare the eps = 1 pressure solver of ``grid`` (the preconditioner) once."""
    return GasModel(
        grid=grid,
        params=params,
        poisson=SpectralPoisson(grid),
        incidence_t=grid.incidence.T.tocsr(),
    )


# ---------------------------------------------------------------------------------- interpolation


def _face_porosity(eps: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    nx, ny, nz = eps.shape
    ex = np.ones((nx + 1, ny, nz))
    ex[1:-1] = 0.5 * (eps[:-1] + eps[1:])
    ey = np.ones((nx, ny + 1, nz))
    ey[:, 1:-1] = 0.5 * (eps[:, :-1] + eps[:, 1:])
    ez = 0.5 * (eps + np.roll(eps, 1, axis=2))
    return ex, ey, ez


def _advecting_fluxes(ux, uy, uz, ex, ey, ez):
    """Volume fluxes ``eps u`` (m/s) through the low x, y, z faces of each component's
    control volumes: each the mean of the two grid-face fluxes it overlaps (0 outside)."""
    fx, fy, fz = ex * ux, ey * uy, ez * uz  # on the grid faces
    shape = uz.shape
    nx, ny, nz = shape
    # u_x nodes (x-faces): the volume spans cells i - 1 and i
    xx = np.zeros((nx + 2, ny, nz))
    xx[1:-1] = 0.5 * (fx[:-1] + fx[1:])
    xy = np.zeros((nx + 1, ny + 1, nz))
    xy[1:-1] = 0.5 * (fy[:-1] + fy[1:])
    xz = np.zeros((nx + 1, ny, nz))
    xz[1:-1] = 0.5 * (fz[:-1] + fz[1:])
    # u_y nodes (y-faces): cells j - 1 and j
    yx = np.zeros((nx + 1, ny + 1, nz))
    yx[:, 1:-1] = 0.5 * (fx[:, :-1] + fx[:, 1:])
    yy = np.zeros((nx, ny + 2, nz))
    yy[:, 1:-1] = 0.5 * (fy[:, :-1] + fy[:, 1:])
    yz = np.zeros((nx, ny + 1, nz))
    yz[:, 1:-1] = 0.5 * (fz[:, :-1] + fz[:, 1:])
    # u_z nodes (z-faces): cells k - 1 and k, periodic
    zx = 0.5 * (fx + np.roll(fx, 1, axis=2))
    zy = 0.5 * (fy + np.roll(fy, 1, axis=2))
    zz = 0.5 * (fz + np.roll(fz, 1, axis=2))
    return (xx, xy, xz), (yx, yy, yz), (zx, zy, zz)


def _node_forces(source: np.ndarray):
    nx, ny, nz, _ = source.shape
    fx = np.zeros((nx + 1, ny, nz))
    fx[1:-1] = 0.5 * (source[:-1, :, :, 0] + source[1:, :, :, 0])
    fy = np.zeros((nx, ny + 1, nz))
    fy[:, 1:-1] = 0.5 * (source[:, :-1, :, 1] + source[:, 1:, :, 1])
    fz = 0.5 * (source[..., 2] + np.roll(source[..., 2], 1, axis=2))
    return fx, fy, fz


# ------------------------------------------------------------------------------------ projection


def _divergence(grid: PipeGrid, ux, uy, uz, ex, ey, ez) -> np.ndarray:
    """Net outflow of eps u from each cell (m^3/s), shape (nx, ny, nz)."""
    h, hz = grid.h, grid.hz
    fx = ex * ux
    fy = ey * uy
    fz = ez * uz
    return (
        (fx[1:] - fx[:-1]) * h * hz
        + (fy[:, 1:] - fy[:, :-1]) * h * hz
        + (np.roll(fz, -1, axis=2) - fz) * h * h
    )


def _face_weights(grid: PipeGrid, ex, ey, ez) -> np.ndarray:
    eps_f = np.concatenate(
        [ex.ravel()[grid.xfaces], ey.ravel()[grid.yfaces], ez.ravel()[grid.zfaces]]
    )
    return eps_f * grid.face_geometry


def _solve_pressure(model: GasModel, weights: np.ndarray, rhs: np.ndarray, state: GasState):
    """Solve ``B^T W B phi = rhs`` for zero-mean phi; return (phi, iterations)."""
    params = model.params
    geometry = model.grid.face_geometry
    rhs = rhs - np.mean(rhs)  # compatibility: the rows of B^T W B sum to zero
    ratio = weights / geometry
    if np.all(ratio == ratio[0]):
        return model.poisson.solve(rhs) / ratio[0], 0
    b, bt = model.grid.incidence, model.incidence_t
    n = rhs.size
    operator = spla.LinearOperator(
        (n, n), matvec=lambda v: bt @ (weights * (b @ v)), dtype=np.float64
    )
    preconditioner = spla.LinearOperator((n, n), matvec=model.poisson.solve, dtype=np.float64)
    iterations = 0

    def count(_: np.ndarray) -> None:
        nonlocal iterations
        iterations += 1

    phi, info = spla.cg(
        operator,
        rhs,
        x0=model.poisson.solve(rhs),
        rtol=params.pressure_rtol,
        atol=0.0,
        maxiter=params.pressure_maxiter,
        M=preconditioner,
        callback=count,
    )
    if info != 0 or not np.all(np.isfinite(phi)):
        raise PressureSolveError(
            f"pressure solve did not converge: conjugate gradients stopped with info={info} "
            f"after {iterations} iterations (pressure_maxiter={params.pressure_maxiter}, "
            f"pressure_rtol={params.pressure_rtol:g}); the state before the step is attached",
            state,
        )
    return phi, iterations


def _project(model: GasModel, state: GasState, ux, uy, uz, eps_faces, source_cells):
    """Remove from (ux, uy, uz) the gradient that makes div(eps u) = -source_cells.

    Solves ``B^T W B phi = -(div(eps u*) + source)`` and subtracts ``grad phi`` from the fluid
    faces (in place); returns ``(phi_cells, iterations)``, phi in m^2/s (the pressure times
    dt / rho_f).
    """
    grid = model.grid
    ex, ey, ez = eps_faces
    div = _divergence(grid, ux, uy, uz, ex, ey, ez)
    if source_cells is not None:
        div = div + source_cells
    rhs = -div.ravel()[grid.fluid_cells]
    weights = _face_weights(grid, ex, ey, ez)
    phi, iterations = _solve_pressure(model, weights, rhs, state)
    grad = grid.incidence @ phi
    nxf, nyf = grid.xfaces.size, grid.yfaces.size
    ux.ravel()[grid.xfaces] -= grad[:nxf] / grid.h
    uy.ravel()[grid.yfaces] -= grad[nxf : nxf + nyf] / grid.h
    uz.ravel()[grid.zfaces] -= grad[nxf + nyf :] / grid.hz
    cells = np.zeros(grid.shape)
    cells.ravel()[grid.fluid_cells] = phi
    return cells, iterations


# ----------------------------------------------------------------------------------- diagnostics


def superficial_velocity(grid: PipeGrid, state: GasState) -> float:
    """``U_s = <eps u_z>``: the gas volume flow rate, averaged over z, over pi R^2 (m/s)."""
    ez = 0.5 * (state.porosity + np.roll(state.porosity, 1, axis=2))
    flow = np.sum(ez * state.u_z) * grid.h * grid.h / grid.nz
    return float(flow / grid.area)


def continuity_residual(
    grid: PipeGrid, state: GasState, previous_porosity: np.ndarray | None, dt: float
) -> float:
    """``max |div(eps u) + (eps - eps_prev) / dt|`` over fluid cells, per face area (m/s)."""
    ex, ey, ez = _face_porosity(state.porosity)
    div = _divergence(grid, state.u_x, state.u_y, state.u_z, ex, ey, ez)
    if previous_porosity is not None:
        div = div + (state.porosity - previous_porosity) * grid.cell_weight / dt
    return float(np.max(np.abs(div.ravel()[grid.fluid_cells])) / (grid.h * grid.h))


def _validate_porosity(grid: PipeGrid, porosity: np.ndarray, state: GasState) -> np.ndarray:
    eps = np.array(porosity, dtype=np.float64)
    if eps.shape != grid.shape:
        raise ValueError(f"porosity must have shape {grid.shape}, got {eps.shape}")
    fluid = eps.ravel()[grid.fluid_cells]
    bad = ~(np.isfinite(fluid) & (fluid > 0.0) & (fluid <= 1.0))
    if np.any(bad):
        first = int(grid.fluid_cells[np.flatnonzero(bad)[0]])
        where = np.unravel_index(first, grid.shape)
        raise PorosityError(
            f"porosity outside (0, 1] in {int(bad.sum())} fluid cell(s), e.g. cell "
            f"{tuple(int(w) for w in where)}: {eps.ravel()[first]!r}; the state before the "
            "step is attached",
            state,
        )
    eps[~grid.cell_fluid] = 1.0
    return eps


def _validate_source(grid: PipeGrid, source: np.ndarray | None) -> np.ndarray | None:
    if source is None:
        return None
    force = np.asarray(source, dtype=np.float64)
    if force.shape != (*grid.shape, 3):
        raise ValueError(f"source must have shape {(*grid.shape, 3)}, got {force.shape}")
    if not np.all(np.isfinite(force)):
        raise ValueError("source must be finite")
    return force


def _rates(
    model: GasModel,
    state: GasState,
    force: np.ndarray | None,
    faces_new: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None,
    dt: float = 1.0,
):
    """((q* - q) / dt of u_x, u_y, u_z; CFL, viscous, combined rates) of the state, Eq. 16.

    ``faces_new``: the face porosities at the end of the step (those of the state if omitted);
    ``dt`` only scales the porosity change.
    """
    grid, params = model.grid, model.params
    rho, nu = params.fluid_density, params.kinematic_viscosity
    gx, gy, gz = params.gravity
    ex, ey, ez = _face_porosity(state.porosity)
    nx_, ny_, nz_ = (ex, ey, ez) if faces_new is None else faces_new
    fluxes = _advecting_fluxes(state.u_x, state.u_y, state.u_z, ex, ey, ez)
    if force is None:
        forces = (np.zeros_like(state.u_x), np.zeros_like(state.u_y), np.zeros_like(state.u_z))
    else:
        forces = _node_forces(force)
    components = (
        (state.u_x, grid.xface_fluid, grid.theta_x, ex, nx_, gx),
        (state.u_y, grid.yface_fluid, grid.theta_y, ey, ny_, gy),
        (state.u_z, grid.cell_fluid, grid.theta_z, ez, nz_, gz + state.pressure_gradient / rho),
    )
    out = []
    worst = np.zeros(3)
    rates = np.zeros(3)
    for (q, fluid, theta, eps, eps_new, body), (fa, fb, fc), fq in zip(
        components, fluxes, forces, strict=True
    ):
        dq = np.empty_like(q)
        momentum_rate(q, fa, fb, fc, eps, eps_new, fluid, theta, grid.h, grid.hz, dt, nu, body,
                      fq, rho, dq, rates)  # fmt: skip
        worst = np.maximum(worst, rates)
        out.append(dq)
    return out, worst


def _limits_from_rates(rates: np.ndarray) -> StabilityLimits:
    inverse = [1.0 / r if r > 0.0 else math.inf for r in rates]
    return StabilityLimits(cfl=inverse[0], viscous=inverse[1], combined=inverse[2])


def stability_limits(model: GasModel, state: GasState) -> StabilityLimits:
    """The explicit step's largest stable dt (s) for ``state``: CFL, viscous and together."""
    _, rates = _rates(model, state, None)
    return _limits_from_rates(rates)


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
    ex, ey, ez = _face_porosity(state.porosity)
    state.u_z[:] = np.where(grid.cell_fluid[:, :, None], 1.0, 0.0)
    _project(model, state, state.u_x, state.u_y, state.u_z, (ex, ey, ez), None)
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
) -> tuple[GasState, GasStepInfo]:
    """Advance the gas by ``dt`` (s); return the new state and the step's diagnostics.

    ``porosity`` ``[nx, ny, nz]``: eps at the end of the step (unchanged if omitted); ``source``
    ``[nx, ny, nz, 3]``: F of Eq. 16 (N/m^3) over the step (none if omitted). ``state`` is not
    modified. Raises :class:`GasStabilityError` (dt above the CFL/viscous limit),
    :class:`PorosityError` (eps outside (0, 1]) or :class:`PressureSolveError`, each carrying
    ``state`` so that the caller can save it.
    """
    if not (math.isfinite(dt) and dt > 0.0):
        raise ValueError(f"dt must be finite and > 0, got {dt!r}")
    grid, params = model.grid, model.params
    rho = params.fluid_density
    eps_new = state.porosity if porosity is None else _validate_porosity(grid, porosity, state)
    force = _validate_source(grid, source)

    faces = _face_porosity(eps_new)
    (dux, duy, duz), rates = _rates(model, state, force, faces, dt)
    _check_dt(model, dt, rates, state)
    ux = state.u_x + dt * dux
    uy = state.u_y + dt * duy
    uz = state.u_z + dt * duz

    change = None
    if porosity is not None:
        change = (eps_new - state.porosity) * grid.cell_weight / dt
    phi, iterations = _project(model, state, ux, uy, uz, faces, change)

    # flow-rate controller: add alpha * P(e_z), the projected uniform axial flow
    ez = faces[2]
    ex_uz = np.where(grid.cell_fluid[:, :, None], 1.0, 0.0) * np.ones(grid.shape)
    ex_ux, ex_uy = np.zeros_like(ux), np.zeros_like(uy)
    column_uniform = bool(np.all(ez == ez[:, :, :1]))
    psi = np.zeros(grid.shape)
    more = 0
    if not column_uniform:
        psi, more = _project(model, state, ex_ux, ex_uy, ex_uz, faces, None)
    trial = GasState(ux, uy, uz, phi, eps_new, state.pressure_gradient)
    unit = GasState(ex_ux, ex_uy, ex_uz, psi, eps_new, 0.0)
    alpha = (params.superficial_velocity - superficial_velocity(grid, trial)) / (
        superficial_velocity(grid, unit)
    )
    ux += alpha * ex_ux
    uy += alpha * ex_uy
    uz += alpha * ex_uz
    delta_g = alpha * rho / dt
    new = GasState(
        u_x=ux,
        u_y=uy,
        u_z=uz,
        pressure=(phi + alpha * psi) * rho / dt,
        porosity=eps_new,
        pressure_gradient=state.pressure_gradient + delta_g,
        time=state.time + dt,
        steps=state.steps + 1,
    )
    residual = continuity_residual(grid, new, state.porosity if porosity is not None else None, dt)
    info = GasStepInfo(
        continuity_residual=residual,
        pressure_iterations=iterations + more,
        superficial_velocity=superficial_velocity(grid, new),
        pressure_gradient=new.pressure_gradient,
        cfl_rate=float(rates[0]),
        viscous_rate=float(rates[1]),
    )
    return new, info


def wall_shear_force(model: GasModel, state: GasState) -> float:
    """Axial force of the wall on the gas (N, negative when it holds the gas back).

    The viscous term of Eq. 16 for ``u_z`` integrated over the pipe as the step applies it,
    ``sum div(mu_f eps grad u_z) V``. Its fluxes between nodes cancel in pairs (the
    Shortley-Weller difference of a wall node is the difference of its interior flux and a wall
    flux over h: the slope, at the staircase face, of the quadratic through the wall, the node
    and the node opposite), so the sum is that of the wall fluxes alone: the wall shear the
    scheme exerts, the counterpart of the axial momentum the step loses to the wall. A slope
    taken at the circle instead gives the same force in laminar Poiseuille flow but, in the
    under-resolved near-wall layer of the developed suspension of
    ``tests/conveying/test_coupled_momentum_budget.py``, 9 % less than the scheme applies.
    """
    grid, params = model.grid, model.params
    ez = _face_porosity(state.porosity)[2]
    q = state.u_z
    zero = np.zeros_like(q)
    fx = np.zeros((q.shape[0] + 1, *q.shape[1:]))
    fy = np.zeros((q.shape[0], q.shape[1] + 1, q.shape[2]))
    viscous = np.empty_like(q)
    momentum_rate(q, fx, fy, zero, ez, ez, grid.cell_fluid, grid.theta_z, grid.h, grid.hz, 1.0,
                  params.kinematic_viscosity, 0.0, zero, 1.0, viscous, np.zeros(3))  # fmt: skip
    force = (ez * viscous).ravel()[grid.fluid_cells]  # nu div(eps grad u_z) per node
    return float(np.sum(force)) * params.fluid_density * grid.cell_weight


def momentum_budget(
    model: GasModel, state: GasState, source: np.ndarray | None = None
) -> dict[str, float]:
    """Axial momentum budget of the gas (N): the terms of Eq. 16 integrated over the pipe.

    ``pressure`` = G sum(eps V) (the imposed mean gradient on the gas), ``gravity`` =
    rho_f g_z sum(eps V), ``wall`` = :func:`wall_shear_force`, ``source`` = -sum(F_z V), and
    ``residual`` = their sum, zero in a developed steady flow (the periodic pressure adds
    nothing when eps does not vary along z; where it does, its force ``-sum eps dp/dz V`` is
    left out: 1e-5 N of the 0.02 N terms in the developed suspension of the conveying tests).
    Each term is the step's own (the flux-form advection adds nothing; ``wall`` is the viscous
    term as the step applies it), so the controller, holding the gas momentum, leaves in the
    residual only that periodic-pressure force and the terms' change over one step.
    """
    grid, params = model.grid, model.params
    eps = state.porosity.ravel()[grid.fluid_cells]
    volume = float(np.sum(eps)) * grid.cell_weight
    pressure = state.pressure_gradient * volume
    gravity = params.fluid_density * params.gravity[2] * volume
    wall = wall_shear_force(model, state)
    reaction = 0.0
    if source is not None:
        reaction = -float(np.sum(source[..., 2].ravel()[grid.fluid_cells])) * grid.cell_weight
    return {
        "pressure": pressure,
        "gravity": gravity,
        "wall": wall,
        "source": reaction,
        "residual": pressure + gravity + wall + reaction,
    }
