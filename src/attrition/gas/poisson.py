"""The pressure equation of the gas step: the projection that enforces Eq. 15 (Lim & Wang 2005).

The projection makes the predicted velocity ``u*`` satisfy Eq. 15 with the porosity of the end
of the step, ``div(eps' u') = -(eps' - eps) / dt``, by ``u' = u* - grad phi``: it solves
``B^T W B phi = -(div(eps' u*) + (eps' - eps) / dt)`` over the fluid cells, with ``B`` the
cell-to-face incidence of :mod:`attrition.gas.grid` and ``W`` the face areas over the spacings
times the face porosities (so the matrix changes with the particles). Conjugate gradients
preconditioned with :class:`SpectralPoisson`, the exact solver of the same matrix at eps = 1
(dense eigendecompositions of the small cross-section operator and of the periodic axial
second difference, built once with the :class:`GasModel`), compiled in
:mod:`attrition.gas.pressure_kernels`; with a porosity uniform over the grid the
preconditioner is exact and used alone. ``phi`` is the pressure times ``dt / rho_f``, the
``-eps grad P`` of Eq. 16 (:mod:`attrition.gas.solver` holds the method as a whole).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from attrition.gas import pressure_kernels, step_kernels
from attrition.gas.grid import PipeGrid
from attrition.gas.state import GasParameters, GasState, PressureSolveError
from attrition.gas.work import StepWork

__all__ = [
    "GasModel",
    "SpectralPoisson",
    "divergence",
    "face_porosity",
    "make_gas_model",
    "project",
    "unconverged",
]


class SpectralPoisson:
    """Exact solver of the eps = 1 pressure matrix ``K1 = B^T diag(A_f / h_d) B`` of a grid.

    ``K1 = K2 (x) I + (h^2 / hz) I (x) Lz``: the cross-section's graph Laplacian ``K2`` (fluid
    cells, weights ``hz``) and the periodic second difference ``Lz`` along z, each diagonalised
    once by a dense symmetric eigendecomposition (``K2`` has a few hundred rows at most, ``Lz``
    ``nz``), so a solve is four small dense products. The constant, the null space of every
    pressure matrix here, is mapped to 0 (the pseudo-inverse), so the solution has zero mean.
    Also holds the fluid pattern the compiled kernels use: ``cells[n2, 2]`` (i, j) of the fluid
    cells of the cross-section (C order) and ``xpairs``, ``ypairs`` (low, high cell of each
    fluid x- and y-face).
    """

    def __init__(self, grid: PipeGrid) -> None:
        fluid = grid.cell_fluid
        index = np.full(fluid.shape, -1, dtype=np.int64)
        index[fluid] = np.arange(int(fluid.sum()))
        n2, nz = int(fluid.sum()), grid.nz
        pair_x = fluid[:-1, :] & fluid[1:, :]
        pair_y = fluid[:, :-1] & fluid[:, 1:]
        self.cells = np.ascontiguousarray(np.argwhere(fluid).astype(np.int64))
        self.xpairs = np.ascontiguousarray(np.column_stack([index[:-1, :][pair_x],
                                                            index[1:, :][pair_x]]))  # fmt: skip
        self.ypairs = np.ascontiguousarray(np.column_stack([index[:, :-1][pair_y],
                                                            index[:, 1:][pair_y]]))  # fmt: skip
        k2 = np.zeros((n2, n2))
        for pairs in (self.xpairs, self.ypairs):
            _add_edges(k2, pairs[:, 0], pairs[:, 1], grid.hz)
        lz = np.zeros((nz, nz))
        low = (np.arange(nz) - 1) % nz
        keep = low != np.arange(nz)  # a one-cell-long grid: the face joins a cell to itself
        _add_edges(lz, low[keep], np.arange(nz)[keep], 1.0)
        mu, vectors = np.linalg.eigh(k2)
        lam, zbasis = np.linalg.eigh(lz)
        denominator = mu[:, None] + grid.h * grid.h / grid.hz * lam[None, :]
        tiny = 1.0e-10 * float(np.max(np.abs(denominator)))
        inverse = np.where(np.abs(denominator) > tiny, 1.0 / denominator, 0.0)
        dense = tuple(
            np.ascontiguousarray(a) for a in (vectors, vectors.T, zbasis, zbasis.T, inverse)
        )
        self.spectral = dense + _axial_factors(mu, grid.h * grid.h / grid.hz, nz)
        self.pattern = (self.cells, self.xpairs, self.ypairs)
        self.n2, self.nz = n2, nz

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        """``K1^+ rhs`` for ``rhs`` over the fluid cells (C order, z fastest)."""
        x = np.ascontiguousarray(rhs, dtype=np.float64).reshape(self.n2, self.nz)
        out, a, b = np.empty_like(x), np.empty_like(x), np.empty_like(x)
        pressure_kernels.spectral_solve(x, self.spectral, out, a, b)
        return out.ravel()


def _axial_factors(mu: np.ndarray, c: float, nz: int):
    """The factors of the axial solves ``(mu_i I + c Lz) z = y`` of
    :func:`attrition.gas.pressure_kernels.spectral_solve` (empty below ``nz = 3``, where the
    axial eigenvectors serve): Thomas factors of the periodic tridiagonal matrix with its
    corners moved into ``u v^T`` (Sherman-Morrison, ``gamma = -(mu_i + 2 c)``), and for the
    null mode ``mu_0 = 0`` of the cross-section those of the Dirichlet system ``z_0 = 0``."""
    n2 = mu.size
    if nz < 3:
        empty = np.zeros((n2, 0))
        return empty, empty, 0.0, empty, np.zeros(n2), np.zeros(n2)
    diagonal = np.repeat((mu + 2.0 * c)[:, None], nz, axis=1)
    gamma = -diagonal[:, 0]
    ratio = -c / gamma  # v = (1, 0, ..., beta / gamma), beta = -c
    diagonal[:, 0] -= gamma
    diagonal[:, -1] -= c * c / gamma
    diagonal[0] = 2.0 * c  # the null mode: Dirichlet at k = 0 (its row 0 pinned below)
    lower = np.zeros((n2, nz))
    pivot = diagonal.copy()
    for k in range(1, nz):
        lower[:, k] = -c / pivot[:, k - 1]
        lower[0, 1] = 0.0  # the null mode: row 1 does not see the pinned z_0
        pivot[:, k] = diagonal[:, k] + c * lower[:, k]
    inv_pivot = 1.0 / pivot
    inv_pivot[0, 0] = 0.0
    corner = np.zeros((n2, nz))
    corner[:, 0], corner[:, -1] = gamma, -c
    spike = corner.copy()
    for k in range(1, nz):
        spike[:, k] -= lower[:, k] * spike[:, k - 1]
    spike[:, -1] *= inv_pivot[:, -1]
    for k in range(nz - 2, -1, -1):
        spike[:, k] = (spike[:, k] + c * spike[:, k + 1]) * inv_pivot[:, k]
    correction = 1.0 / (1.0 + spike[:, 0] + ratio * spike[:, -1])
    correction[0] = 0.0
    return lower, inv_pivot, -c, np.ascontiguousarray(spike), correction, ratio


def _add_edges(matrix: np.ndarray, a: np.ndarray, b: np.ndarray, weight: float) -> None:
    np.add.at(matrix, (a, a), weight)
    np.add.at(matrix, (b, b), weight)
    np.add.at(matrix, (a, b), -weight)
    np.add.at(matrix, (b, a), -weight)


@dataclass(frozen=True)
class GasModel:
    """The grid, the parameters and the exact eps = 1 pressure solver (built once), with the
    step's work arrays (:class:`attrition.gas.work.StepWork`, made here: one step at a time)."""

    grid: PipeGrid
    params: GasParameters
    poisson: SpectralPoisson = field(repr=False)
    work: StepWork = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        poisson = self.poisson
        work = StepWork(self.grid.shape, poisson.n2, len(poisson.xpairs), len(poisson.ypairs))
        object.__setattr__(self, "work", work)


def make_gas_model(grid: PipeGrid, params: GasParameters) -> GasModel:
    """Prepare the eps = 1 pressure solver of ``grid`` (the preconditioner) once."""
    return GasModel(grid=grid, params=params, poisson=SpectralPoisson(grid))


def face_porosity(eps: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Porosities (1) of the x-, y- and z-faces of the cell porosity ``eps``."""
    return step_kernels.face_porosity(np.ascontiguousarray(eps, dtype=np.float64))


def divergence(grid: PipeGrid, ux, uy, uz, ex, ey, ez) -> np.ndarray:
    """Net outflow of eps u from each cell (m^3/s), shape (nx, ny, nz)."""
    out = np.empty(grid.shape)
    step_kernels.divergence_into(ux, uy, uz, ex, ey, ez, grid.h, grid.hz, out)
    return out


def unconverged(params: GasParameters, iterations: int, state: GasState) -> PressureSolveError:
    """The error of a pressure solve that did not converge, carrying ``state``."""
    return PressureSolveError(
        f"pressure solve did not converge: conjugate gradients stopped after {iterations} "
        f"iterations (pressure_maxiter={params.pressure_maxiter}, "
        f"pressure_rtol={params.pressure_rtol:g}); the state before the step is attached",
        state,
    )


def project(model: GasModel, state: GasState, ux, uy, uz, eps_faces, source_cells):
    """Remove from (ux, uy, uz) the gradient that makes div(eps u) = -source_cells.

    Solves ``B^T W B phi = -(div(eps u*) + source)`` and subtracts ``grad phi`` from the fluid
    faces (in place); returns ``(phi_cells, iterations)``, phi in m^2/s (the pressure times
    dt / rho_f). Raises :class:`PressureSolveError` (carrying ``state``) when it fails.
    """
    grid, params, poisson, work = model.grid, model.params, model.poisson, model.work
    ex, ey, ez = eps_faces
    change = work.no_change if source_cells is None else np.asarray(source_cells, dtype=np.float64)
    uniform = pressure_kernels.face_weights(ex, ey, ez, *poisson.pattern, grid.h * grid.hz / grid.h,
                                            grid.h * grid.h / grid.hz, *work.weights)  # fmt: skip
    phi, iterations, ok = pressure_kernels.project_fields(
        ux, uy, uz, ex, ey, ez, (*work.weights, uniform), change, poisson.pattern,
        poisson.spectral, grid.h, grid.hz, params.pressure_rtol, params.pressure_maxiter,
        work.phi, work.cell[0], work.solve,
    )  # fmt: skip
    if not ok:
        raise unconverged(params, iterations, state)
    cells = np.zeros(grid.shape)
    cells.ravel()[grid.fluid_cells] = phi.ravel()
    return cells, iterations
