"""The pressure equation of the gas step: the projection that enforces Eq. 15 (Lim & Wang 2005).

The projection makes the predicted velocity ``u*`` satisfy Eq. 15 with the porosity of the end
of the step, ``div(eps' u') = -(eps' - eps) / dt``, by ``u' = u* - grad phi``: it solves
``B^T W B phi = -(div(eps' u*) + (eps' - eps) / dt)`` over the fluid cells, with ``B`` the
cell-to-face incidence of :mod:`attrition.gas.grid` and ``W`` the face areas over the spacings
times the face porosities (so the matrix changes with the particles). Conjugate gradients
(``scipy.sparse.linalg.cg``) preconditioned with :class:`SpectralPoisson`, the exact solver of
the same matrix at eps = 1 (FFT along the periodic axis, a dense eigendecomposition of the small
cross-section operator, built once with the :class:`GasModel`); with a porosity uniform over the
grid the preconditioner is exact and used alone. ``phi`` is the pressure times ``dt / rho_f``,
the ``-eps grad P`` of Eq. 16 (:mod:`attrition.gas.solver` holds the method as a whole).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.fft
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from attrition.gas.grid import PipeGrid
from attrition.gas.state import GasParameters, GasState, PressureSolveError

__all__ = [
    "GasModel",
    "SpectralPoisson",
    "divergence",
    "face_porosity",
    "make_gas_model",
    "project",
]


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


def face_porosity(eps: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    nx, ny, nz = eps.shape
    ex = np.ones((nx + 1, ny, nz))
    ex[1:-1] = 0.5 * (eps[:-1] + eps[1:])
    ey = np.ones((nx, ny + 1, nz))
    ey[:, 1:-1] = 0.5 * (eps[:, :-1] + eps[:, 1:])
    ez = 0.5 * (eps + np.roll(eps, 1, axis=2))
    return ex, ey, ez


def divergence(grid: PipeGrid, ux, uy, uz, ex, ey, ez) -> np.ndarray:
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


def project(model: GasModel, state: GasState, ux, uy, uz, eps_faces, source_cells):
    """Remove from (ux, uy, uz) the gradient that makes div(eps u) = -source_cells.

    Solves ``B^T W B phi = -(div(eps u*) + source)`` and subtracts ``grad phi`` from the fluid
    faces (in place); returns ``(phi_cells, iterations)``, phi in m^2/s (the pressure times
    dt / rho_f).
    """
    grid = model.grid
    ex, ey, ez = eps_faces
    div = divergence(grid, ux, uy, uz, ex, ey, ez)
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
