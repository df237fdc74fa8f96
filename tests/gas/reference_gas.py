"""The NumPy/SciPy gas step of commit fe86b89, kept as the reference of the compiled step.

``reference_step(model, state, dt, porosity=..., source=...)`` is the step as it was before the
step was compiled (issue 11): the same predictor kernel, NumPy face fluxes, the pressure solved
by ``scipy.sparse.linalg.cg`` preconditioned with the FFT/eigendecomposition solver at eps = 1,
and the flow-rate controller as a second projection. Only the tests use it
(``test_compiled_step_equals_reference.py``); the stability and porosity checks are left out.
"""

from __future__ import annotations

import numpy as np
import scipy.fft
import scipy.sparse.linalg as spla

from attrition.gas.kernels import momentum_rate
from attrition.gas.state import GasState, PressureSolveError


class ReferencePoisson:
    """Exact solver of the eps = 1 pressure matrix (FFT along z, eigenvectors across)."""

    def __init__(self, grid) -> None:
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
        self.inverse = np.repeat(inverse, 2, axis=1)
        self.n2, self.nz = n2, grid.nz

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        spectrum = scipy.fft.rfft(rhs.reshape(self.n2, self.nz), axis=1)
        parts = spectrum.view(np.float64)
        parts = self.vectors @ (self.inverse * (self.vectors.T @ parts))
        return scipy.fft.irfft(parts.view(np.complex128), n=self.nz, axis=1).ravel()


def face_porosity(eps):
    nx, ny, nz = eps.shape
    ex = np.ones((nx + 1, ny, nz))
    ex[1:-1] = 0.5 * (eps[:-1] + eps[1:])
    ey = np.ones((nx, ny + 1, nz))
    ey[:, 1:-1] = 0.5 * (eps[:, :-1] + eps[:, 1:])
    ez = 0.5 * (eps + np.roll(eps, 1, axis=2))
    return ex, ey, ez


def divergence(grid, ux, uy, uz, ex, ey, ez):
    h, hz = grid.h, grid.hz
    fx, fy, fz = ex * ux, ey * uy, ez * uz
    return (
        (fx[1:] - fx[:-1]) * h * hz
        + (fy[:, 1:] - fy[:, :-1]) * h * hz
        + (np.roll(fz, -1, axis=2) - fz) * h * h
    )


def advecting_fluxes(ux, uy, uz, ex, ey, ez):
    fx, fy, fz = ex * ux, ey * uy, ez * uz
    nx, ny, nz = uz.shape
    xx = np.zeros((nx + 2, ny, nz))
    xx[1:-1] = 0.5 * (fx[:-1] + fx[1:])
    xy = np.zeros((nx + 1, ny + 1, nz))
    xy[1:-1] = 0.5 * (fy[:-1] + fy[1:])
    xz = np.zeros((nx + 1, ny, nz))
    xz[1:-1] = 0.5 * (fz[:-1] + fz[1:])
    yx = np.zeros((nx + 1, ny + 1, nz))
    yx[:, 1:-1] = 0.5 * (fx[:, :-1] + fx[:, 1:])
    yy = np.zeros((nx, ny + 2, nz))
    yy[:, 1:-1] = 0.5 * (fy[:, :-1] + fy[:, 1:])
    yz = np.zeros((nx, ny + 1, nz))
    yz[:, 1:-1] = 0.5 * (fz[:, :-1] + fz[:, 1:])
    zx = 0.5 * (fx + np.roll(fx, 1, axis=2))
    zy = 0.5 * (fy + np.roll(fy, 1, axis=2))
    zz = 0.5 * (fz + np.roll(fz, 1, axis=2))
    return (xx, xy, xz), (yx, yy, yz), (zx, zy, zz)


def _node_forces(source):
    nx, ny, nz, _ = source.shape
    fx = np.zeros((nx + 1, ny, nz))
    fx[1:-1] = 0.5 * (source[:-1, :, :, 0] + source[1:, :, :, 0])
    fy = np.zeros((nx, ny + 1, nz))
    fy[:, 1:-1] = 0.5 * (source[:, :-1, :, 1] + source[:, 1:, :, 1])
    fz = 0.5 * (source[..., 2] + np.roll(source[..., 2], 1, axis=2))
    return fx, fy, fz


def _rates(model, state, force, faces_new, dt):
    grid, params = model.grid, model.params
    rho, nu = params.fluid_density, params.kinematic_viscosity
    gx, gy, gz = params.gravity
    ex, ey, ez = face_porosity(state.porosity)
    nx_, ny_, nz_ = faces_new
    fluxes = advecting_fluxes(state.u_x, state.u_y, state.u_z, ex, ey, ez)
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
    for (q, fluid, theta, eps, eps_new, body), (fa, fb, fc), fq in zip(
        components, fluxes, forces, strict=True
    ):
        dq = np.empty_like(q)
        momentum_rate(q, fa, fb, fc, eps, eps_new, fluid, theta, grid.h, grid.hz, dt, nu, body,
                      fq, rho, dq, np.zeros(3))  # fmt: skip
        out.append(dq)
    return out


def _solve_pressure(model, poisson, weights, rhs, state):
    params = model.params
    geometry = model.grid.face_geometry
    rhs = rhs - np.mean(rhs)
    ratio = weights / geometry
    if np.all(ratio == ratio[0]):
        return poisson.solve(rhs) / ratio[0], 0
    b = model.grid.incidence
    bt = b.T.tocsr()
    n = rhs.size
    operator = spla.LinearOperator(
        (n, n), matvec=lambda v: bt @ (weights * (b @ v)), dtype=np.float64
    )
    preconditioner = spla.LinearOperator((n, n), matvec=poisson.solve, dtype=np.float64)
    iterations = 0

    def count(_):
        nonlocal iterations
        iterations += 1

    phi, info = spla.cg(operator, rhs, x0=poisson.solve(rhs), rtol=params.pressure_rtol,
                        atol=0.0, maxiter=params.pressure_maxiter, M=preconditioner,
                        callback=count)  # fmt: skip
    if info != 0 or not np.all(np.isfinite(phi)):
        raise PressureSolveError("reference pressure solve did not converge", state)
    return phi, iterations


def _project(model, poisson, state, ux, uy, uz, faces, source_cells):
    grid = model.grid
    ex, ey, ez = faces
    div = divergence(grid, ux, uy, uz, ex, ey, ez)
    if source_cells is not None:
        div = div + source_cells
    rhs = -div.ravel()[grid.fluid_cells]
    eps_f = np.concatenate(
        [ex.ravel()[grid.xfaces], ey.ravel()[grid.yfaces], ez.ravel()[grid.zfaces]]
    )
    phi, iterations = _solve_pressure(model, poisson, eps_f * grid.face_geometry, rhs, state)
    grad = grid.incidence @ phi
    nxf, nyf = grid.xfaces.size, grid.yfaces.size
    ux.ravel()[grid.xfaces] -= grad[:nxf] / grid.h
    uy.ravel()[grid.yfaces] -= grad[nxf : nxf + nyf] / grid.h
    uz.ravel()[grid.zfaces] -= grad[nxf + nyf :] / grid.hz
    cells = np.zeros(grid.shape)
    cells.ravel()[grid.fluid_cells] = phi
    return cells, iterations


def _superficial(grid, porosity, uz):
    ez = 0.5 * (porosity + np.roll(porosity, 1, axis=2))
    return float(np.sum(ez * uz) * grid.h * grid.h / grid.nz / grid.area)


def reference_step(model, state, dt, *, porosity=None, source=None, poisson=None):
    """The gas step of fe86b89 (see the module docstring): (new state, pressure iterations)."""
    grid, params = model.grid, model.params
    poisson = ReferencePoisson(grid) if poisson is None else poisson
    rho = params.fluid_density
    eps_new = state.porosity if porosity is None else np.array(porosity, dtype=np.float64)
    eps_new[~grid.cell_fluid] = 1.0
    faces = face_porosity(eps_new)
    dux, duy, duz = _rates(model, state, source, faces, dt)
    ux, uy, uz = state.u_x + dt * dux, state.u_y + dt * duy, state.u_z + dt * duz
    change = None if porosity is None else (eps_new - state.porosity) * grid.cell_weight / dt
    phi, iterations = _project(model, poisson, state, ux, uy, uz, faces, change)
    ez = faces[2]
    ex_uz = np.where(grid.cell_fluid[:, :, None], 1.0, 0.0) * np.ones(grid.shape)
    ex_ux, ex_uy = np.zeros_like(ux), np.zeros_like(uy)
    psi = np.zeros(grid.shape)
    more = 0
    if not bool(np.all(ez == ez[:, :, :1])):
        psi, more = _project(model, poisson, state, ex_ux, ex_uy, ex_uz, faces, None)
    alpha = (params.superficial_velocity - _superficial(grid, eps_new, uz)) / _superficial(
        grid, eps_new, ex_uz
    )
    new = GasState(
        u_x=ux + alpha * ex_ux,
        u_y=uy + alpha * ex_uy,
        u_z=uz + alpha * ex_uz,
        pressure=(phi + alpha * psi) * rho / dt,
        porosity=eps_new,
        pressure_gradient=state.pressure_gradient + alpha * rho / dt,
        time=state.time + dt,
        steps=state.steps + 1,
    )
    return new, iterations + more
