"""The gas grid: a staggered Cartesian (MAC) grid over a circular pipe, periodic along its axis.

The pipe of radius R and length L lies along z with its axis at x = y = 0. The cross-section
``[-R, R]^2`` is cut into ``n x n`` square cells of side ``h = 2R / n``; one ring of cells more on
every side (always solid) keeps every stencil inside the arrays, so the cell arrays have shape
``(nx, ny, nz) = (n + 2, n + 2, nz)``, with ``nz`` cells of length ``hz = L / nz`` along z.

The circular wall: a cell is fluid when its centre lies inside the circle (a staircase, or
"cell mask", representation). Mass (Eq. 15) and the pressure projection live on that staircase:
x- and y-faces between a fluid and a solid cell carry no flow. The no-slip condition of the
momentum equation (Eq. 16) is applied at the true circle instead: where a velocity node's
neighbour is not a fluid node, the wall is put at the distance along that grid line at which
the line meets the circle (``theta * h``, ``theta`` in ``[THETA_MIN, 1]``) and the viscous term
uses the Shortley-Weller unequal-arm difference. Costs: the staircase cross-section differs from
``pi R^2`` by O(h) (:attr:`PipeGrid.area_staircase`; 3.5 % at 8 and 16 cells across, 1 % at
12 and 24), so every fluid cell is taken to stand for the same share :attr:`PipeGrid.cell_weight`
of the true pipe volume in volume integrals (porosity, particle sources, budgets), while flow
rates are sums of face fluxes over the face areas ``h^2`` (exact for continuity, and accurate
because the velocity vanishes at the wall) referred to the true area ``pi R^2``. ``theta`` is
bounded below by ``THETA_MIN`` (a wall shift of at most ``THETA_MIN * h`` at few nodes) so that
the explicit viscous limit, which shrinks like ``theta``, stays finite. Measured on Poiseuille
flow (:mod:`attrition.gas.benchmark`, 8 to 32 cells across): the errors of the pressure gradient
and of the profile fall from 1e-2 to 1e-4 at a fitted order of about 3 (the scheme's nominal
order is 2), not monotonically, since the staircase's fit to the circle varies from grid to
grid.

Staggered unknowns (indices ``i, j, k`` of cells; ``x_i = -R - h + (i + 1/2) h``):

- ``u_x[i, j, k]``, shape ``(nx + 1, ny, nz)``: on the x-face between cells ``i - 1`` and ``i``;
- ``u_y[i, j, k]``, shape ``(nx, ny + 1, nz)``: on the y-face between cells ``j - 1`` and ``j``;
- ``u_z[i, j, k]``, shape ``(nx, ny, nz)``: on the z-face between cells ``k - 1`` (periodic)
  and ``k``;
- the pressure and the porosity at cell centres, shape ``(nx, ny, nz)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from attrition.io.checks import positive

__all__ = ["THETA_MIN", "PipeGrid", "make_grid"]

THETA_MIN = 0.02
"""Smallest wall distance used by the wall stencil, as a fraction of the cell size."""


def _wall_theta(px: np.ndarray, py: np.ndarray, radius: float, h: float) -> np.ndarray:
    """Distance along -x, +x, -y, +y from points inside the circle to it, over h, in [0, inf)."""
    half_x = np.sqrt(np.maximum(radius**2 - py**2, 0.0))
    half_y = np.sqrt(np.maximum(radius**2 - px**2, 0.0))
    return np.stack([px + half_x, half_x - px, py + half_y, half_y - py], axis=-1) / h


def _node_theta(fluid: np.ndarray, px: np.ndarray, py: np.ndarray, radius: float, h: float):
    """theta[..., 4] of one staggered component: 1 toward fluid neighbours, the cut otherwise."""
    theta = np.ones((*fluid.shape, 4))
    cut = np.clip(_wall_theta(px, py, radius, h), THETA_MIN, 1.0)
    padded = np.pad(fluid, 1, constant_values=False)
    neighbour = np.stack(
        [padded[:-2, 1:-1], padded[2:, 1:-1], padded[1:-1, :-2], padded[1:-1, 2:]], axis=-1
    )
    wall = fluid[..., None] & ~neighbour
    theta[wall] = cut[wall]
    return theta


@dataclass(frozen=True)
class PipeGrid:
    """Geometry, masks and the projection's incidence matrix of the pipe grid (SI units).

    Masks are two-dimensional (the same at every z): ``cell_fluid[nx, ny]``,
    ``xface_fluid[nx + 1, ny]``, ``yface_fluid[nx, ny + 1]`` (``u_z`` nodes share
    ``cell_fluid``). ``theta_x[nx + 1, ny, 4]``, ``theta_y``, ``theta_z`` give, per velocity
    node, the arm lengths over h toward -x, +x, -y, +y (1 toward a fluid node, the distance to
    the circle otherwise). ``incidence`` is the sparse ``[n_faces, n_cells]`` difference
    matrix of the fluid faces (x-faces, y-faces, z-faces, each in C order) over the fluid cells
    (C order, z fastest), +1 at the cell on the face's high side; ``face_geometry[n_faces]`` is
    ``A_f / h_d`` (m) of each face.
    """

    radius: float
    length: float
    cells_across: int
    nz: int
    h: float
    hz: float
    x: np.ndarray
    y: np.ndarray
    z: np.ndarray
    cell_fluid: np.ndarray
    xface_fluid: np.ndarray
    yface_fluid: np.ndarray
    theta_x: np.ndarray
    theta_y: np.ndarray
    theta_z: np.ndarray
    fluid_cells: np.ndarray = field(repr=False)
    xfaces: np.ndarray = field(repr=False)
    yfaces: np.ndarray = field(repr=False)
    zfaces: np.ndarray = field(repr=False)
    incidence: sp.csr_matrix = field(repr=False)
    face_geometry: np.ndarray = field(repr=False)
    nearest_fluid: np.ndarray = field(repr=False)

    @property
    def nx(self) -> int:
        return self.cells_across + 2

    @property
    def ny(self) -> int:
        return self.cells_across + 2

    @property
    def shape(self) -> tuple[int, int, int]:
        """Shape of the cell-centred arrays (porosity, pressure, sources)."""
        return (self.nx, self.ny, self.nz)

    @property
    def cell_volume(self) -> float:
        return self.h * self.h * self.hz

    @property
    def cell_weight(self) -> float:
        """The volume of the true pipe each fluid cell stands for (m^3): ``pi R^2 L / n_fluid``.

        Used for every volume integral of a cell field (porosity, sources, budgets), so that
        they refer to the true pipe volume rather than the staircase's."""
        return self.area * self.length / self.n_fluid

    @property
    def area(self) -> float:
        """The true pipe cross-section pi R^2 (m^2), to which flow rates are referred."""
        return math.pi * self.radius**2

    @property
    def area_staircase(self) -> float:
        """The cross-section of the fluid cells (m^2)."""
        return float(self.cell_fluid.sum()) * self.h * self.h

    @property
    def fluid_volume(self) -> float:
        """Volume of the fluid cells (m^3): the pipe volume as the grid represents it."""
        return self.area_staircase * self.length

    @property
    def n_fluid(self) -> int:
        return int(self.fluid_cells.size)


def make_grid(radius: float, length: float, cells_across: int, nz: int) -> PipeGrid:
    """Build the grid of a pipe of ``radius`` and ``length`` (m), ``cells_across`` cells over
    its diameter and ``nz`` along its axis."""
    positive("radius", radius)
    positive("length", length)
    if int(cells_across) != cells_across or cells_across < 3:
        raise ValueError(f"cells_across must be an integer >= 3, got {cells_across!r}")
    if int(nz) != nz or nz < 1:
        raise ValueError(f"nz must be an integer >= 1, got {nz!r}")
    n, nz = int(cells_across), int(nz)
    h, hz = 2.0 * radius / n, length / nz
    nx = ny = n + 2
    x = -radius - h + (np.arange(nx) + 0.5) * h
    y = x.copy()
    z = (np.arange(nz) + 0.5) * hz
    xc, yc = np.meshgrid(x, y, indexing="ij")
    cell_fluid = xc**2 + yc**2 < radius**2

    xface_fluid = np.zeros((nx + 1, ny), dtype=bool)
    xface_fluid[1:-1] = cell_fluid[:-1] & cell_fluid[1:]
    yface_fluid = np.zeros((nx, ny + 1), dtype=bool)
    yface_fluid[:, 1:-1] = cell_fluid[:, :-1] & cell_fluid[:, 1:]

    xf = -radius - h + np.arange(nx + 1) * h
    xfx, xfy = np.meshgrid(xf, y, indexing="ij")
    yfx, yfy = np.meshgrid(x, xf, indexing="ij")
    theta_x = _node_theta(xface_fluid, xfx, xfy, radius, h)
    theta_y = _node_theta(yface_fluid, yfx, yfy, radius, h)
    theta_z = _node_theta(cell_fluid, xc, yc, radius, h)

    mask3 = np.repeat(cell_fluid[:, :, None], nz, axis=2)
    fluid_cells = np.flatnonzero(mask3)
    index = np.full(mask3.shape, -1, dtype=np.int64)
    index.ravel()[fluid_cells] = np.arange(fluid_cells.size)

    xfaces = np.flatnonzero(np.repeat(xface_fluid[:, :, None], nz, axis=2))
    yfaces = np.flatnonzero(np.repeat(yface_fluid[:, :, None], nz, axis=2))
    zfaces = fluid_cells.copy()
    ix, jx, kx = np.unravel_index(xfaces, (nx + 1, ny, nz))
    iy, jy, ky = np.unravel_index(yfaces, (nx, ny + 1, nz))
    iz, jz, kz = np.unravel_index(zfaces, (nx, ny, nz))
    lower = np.concatenate([index[ix - 1, jx, kx], index[iy, jy - 1, ky], index[iz, jz, kz - 1]])
    upper = np.concatenate([index[ix, jx, kx], index[iy, jy, ky], index[iz, jz, kz]])
    geometry = np.concatenate(
        [
            np.full(xfaces.size, h * hz / h),
            np.full(yfaces.size, h * hz / h),
            np.full(zfaces.size, h * h / hz),
        ]
    )
    n_faces = lower.size
    rows = np.concatenate([np.arange(n_faces), np.arange(n_faces)])
    cols = np.concatenate([upper, lower])
    vals = np.concatenate([np.ones(n_faces), -np.ones(n_faces)])
    incidence = sp.csr_matrix((vals, (rows, cols)), shape=(n_faces, fluid_cells.size))
    incidence.sum_duplicates()  # a z-face of a one-cell-long grid joins a cell to itself: 0
    incidence.eliminate_zeros()

    fi, fj = np.nonzero(cell_fluid)
    distance = (xc[..., None] - x[fi]) ** 2 + (yc[..., None] - y[fj]) ** 2
    nearest = np.argmin(distance, axis=-1)
    nearest_fluid = np.stack([fi[nearest], fj[nearest]], axis=-1).astype(np.int64)

    return PipeGrid(
        radius=float(radius),
        length=float(length),
        cells_across=n,
        nz=nz,
        h=h,
        hz=hz,
        x=x,
        y=y,
        z=z,
        cell_fluid=cell_fluid,
        xface_fluid=xface_fluid,
        yface_fluid=yface_fluid,
        theta_x=theta_x,
        theta_y=theta_y,
        theta_z=theta_z,
        fluid_cells=fluid_cells,
        xfaces=xfaces,
        yfaces=yfaces,
        zfaces=zfaces,
        incidence=incidence,
        face_geometry=geometry,
        nearest_fluid=nearest_fluid,
    )
