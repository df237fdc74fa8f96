"""Two-way particle-gas coupling (Lim & Wang 2005): eps and F of Eqs. 15-16, the drag of Eq. 10.

For a caller holding particle arrays ``position[N, 3]`` (m, pipe axis along z, axis at
x = y = 0), ``velocity[N, 3]`` (m/s) and ``radius[N]`` (m), one coupled gas step is::

    eps = porosity_field(grid, position, radius)                 # eps of Eqs. 10, 15-16
    drag, beta = particle_drag(model, gas, position, velocity, radius)  # Eq. 10, N
    gas, info = gas_step(model, gas, dt_gas, porosity=eps,
                         source=reaction_source(grid, position, drag))  # F of Eq. 16

and ``drag`` is the external force on the particles (Eq. 4's f_f). Between gas steps (one every
``interval`` particle steps) the caller may hold ``drag`` fixed, or hold ``beta`` (kg/s) and the
gas velocity at the particles and update ``drag = beta (u - v)`` with the new particle
velocities, which is cheaper than a full re-evaluation and keeps the drag's response to v.

Porosity, Eq. 10's eps and Eq. 15-16's eps: volume-weighted cloud-in-cell. Each particle's
volume (4/3 pi R^3, its centre standing for the whole sphere) is shared among the eight cells
around its centre with trilinear weights renormalised over fluid cells; ``eps = 1 - V_s / V_c``
with V_c the true pipe volume per cell (:attr:`attrition.gas.grid.PipeGrid.cell_weight`). So
``sum(eps V_c) = pi R^2 L - sum(4/3 pi R_p^3)`` exactly, and eps <= 1 always; eps <= 0 (more
particle volume shared to a cell than it holds) is refused with a ValueError. The reaction
F (N/m^3) uses the same weights: ``sum(F V_c) = sum(drag)`` exactly, and the gas and porosity at a
particle are read back with them (the gas velocity by trilinear interpolation of each staggered
component). Numba kernels: :mod:`attrition.gas.coupling_kernels` (the drag law itself:
:mod:`attrition.gas.drag`).

A coupled step does the exchange in two compiled passes over the particles, each one call:
:func:`cell_fields` (eps and F together, the weights computed once per particle and returned as
:class:`ParticleCells`) before the gas step, and :func:`particle_drag` with those cells after it
(the gas velocity and eps read at the particles, then Eq. 10), the particles not having moved.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from attrition.dem.spheres import sphere_volume
from attrition.gas.coupling_kernels import deposit_pass, drag_pass
from attrition.gas.grid import PipeGrid
from attrition.gas.poisson import GasModel
from attrition.gas.state import GasState, PorosityError
from attrition.io.checks import positive_array

__all__ = [
    "CouplingParameters",
    "ParticleCells",
    "cell_fields",
    "gas_at_particles",
    "held_drag",
    "particle_drag",
    "porosity_field",
    "reaction_source",
]

_NO_VALUES = np.empty(0)
_NO_VECTORS = np.empty((0, 3))


@dataclass(frozen=True)
class CouplingParameters:
    """``interval``: particle (DEM) steps per gas step (>= 1); ``hold``: ``"drag"`` (the force
    is held between gas steps) or ``"beta"`` (the drag per slip and the gas velocity are held,
    the force follows the particle velocity)."""

    interval: int = 10
    hold: str = "beta"

    def __post_init__(self) -> None:
        if int(self.interval) != self.interval or self.interval < 1:
            raise ValueError(f"interval must be an integer >= 1, got {self.interval!r}")
        if self.hold not in ("drag", "beta"):
            raise ValueError(f"hold must be 'drag' or 'beta', got {self.hold!r}")


@dataclass(frozen=True)
class ParticleCells:
    """The fluid cells each of N particles is shared among, at the positions they were computed
    for: flat cell indices ``cells[N, 8]`` (int32, into ``[nx, ny, nz]``), their weights
    ``weights[N, 8]`` (summing to 1) and the slots used, ``used[N]``."""

    cells: np.ndarray
    weights: np.ndarray
    used: np.ndarray


def _positions(position: np.ndarray) -> np.ndarray:
    pos = np.ascontiguousarray(position, dtype=np.float64)
    if pos.ndim != 2 or pos.shape[1] != 3:
        raise ValueError(f"position must have shape [N, 3], got {pos.shape}")
    return pos


def _explain_positions(grid: PipeGrid, pos: np.ndarray) -> None:
    if not np.all(np.isfinite(pos)):
        raise ValueError("position must be finite")
    r2 = pos[:, 0] ** 2 + pos[:, 1] ** 2
    outside = np.flatnonzero(r2 > grid.radius**2)
    if outside.size:
        p = int(outside[0])
        raise ValueError(
            f"position: particle {p} at r = {np.sqrt(r2[p]):.6g} m lies outside the pipe "
            f"(radius {grid.radius:.6g} m)"
        )


def _per_particle(name: str, value: np.ndarray, n: int) -> np.ndarray:
    array = np.asarray(value, dtype=np.float64)
    if array.shape != (n,):
        array = np.broadcast_to(positive_array(name, array), (n,))
    return np.ascontiguousarray(array)


def _vectors(name: str, value: np.ndarray, shape: tuple[int, ...]) -> np.ndarray:
    array = np.ascontiguousarray(value, dtype=np.float64)
    if array.shape != shape:
        raise ValueError(f"{name} must have shape {shape}, got {array.shape}")
    return array


def _x0(grid: PipeGrid) -> float:
    return -grid.radius - grid.h


def _deposit(
    grid: PipeGrid, position: np.ndarray, radius, drag
) -> tuple[np.ndarray, np.ndarray, ParticleCells]:
    """The one call of :func:`deposit_pass`: ``(eps, F, cells)`` (``radius`` or ``drag`` None:
    not deposited, an empty array returned)."""
    pos = _positions(position)
    n = pos.shape[0]
    r = _NO_VALUES if radius is None else _per_particle("radius", radius, n)
    force = _NO_VECTORS if drag is None else _vectors("drag", drag, pos.shape)
    cells = ParticleCells(np.empty((n, 8), np.int32), np.empty((n, 8)), np.empty(n, np.int32))
    eps = np.zeros(grid.shape) if radius is not None else _NO_VALUES
    source = np.zeros((*grid.shape, 3)) if drag is not None else _NO_VECTORS
    bad, where = deposit_pass(
        pos, r, sphere_volume(r), force, grid.radius, _x0(grid), grid.h, grid.hz,
        grid.cell_fluid, grid.nearest_fluid, grid.nz, grid.cell_weight, cells.cells,
        cells.weights, cells.used, eps.reshape(-1), source.reshape(-1, 3),
    )  # fmt: skip
    if bad >= 0:
        _explain_positions(grid, pos)
        if radius is not None:
            positive_array("radius", r)
        raise ValueError("drag must be finite")
    if where >= 0:
        cell = np.unravel_index(where, grid.shape)
        raise PorosityError(
            f"porosity must stay in (0, 1]: cell {tuple(int(w) for w in cell)} holds more "
            f"particle volume than its volume {grid.cell_weight:.6g} m^3 (eps = "
            f"{eps[cell]:.6g}); use larger gas cells"
        )
    return eps, source, cells


def cell_fields(
    grid: PipeGrid, position: np.ndarray, radius: np.ndarray, drag: np.ndarray
) -> tuple[np.ndarray, np.ndarray, ParticleCells]:
    """One pass over the particles: ``(eps, F, cells)``, :func:`porosity_field` and
    :func:`reaction_source` of the same particles and the cells they were shared among (for
    :func:`particle_drag` and :func:`gas_at_particles` at the same positions)."""
    return _deposit(grid, position, radius, drag)


def porosity_field(grid: PipeGrid, position: np.ndarray, radius: np.ndarray) -> np.ndarray:
    """Cell porosity ``eps[nx, ny, nz]`` in (0, 1] of particles (1 in solid cells).

    Raises :class:`attrition.gas.PorosityError` (a ValueError) if a cell would reach eps <= 0.
    """
    return _deposit(grid, position, radius, None)[0]


def reaction_source(grid: PipeGrid, position: np.ndarray, drag: np.ndarray) -> np.ndarray:
    """F of Eq. 16, ``[nx, ny, nz, 3]`` N/m^3: the particles' drags ``drag[N, 3]`` (N, the
    force of the gas on each particle) per cell volume; ``sum(F V_c) = sum(drag)``."""
    return _deposit(grid, position, None, drag)[1]


def _gather(
    grid: PipeGrid,
    state: GasState,
    position: np.ndarray,
    cells: ParticleCells | None,
    velocity=None,
    radius=None,
    params=None,
):
    """The pass of :func:`drag_pass`: ``(u, eps, drag, beta)`` (drag and beta with velocity)."""
    pos = _positions(position)
    n = pos.shape[0]
    if cells is None:
        cells = _deposit(grid, pos, None, None)[2]
    elif cells.used.shape != (n,):
        raise ValueError(f"cells are of {cells.used.shape[0]} particles, position of {n}")
    if velocity is None:
        vel, r, rho, mu = _NO_VECTORS, _NO_VALUES, 1.0, 1.0
    else:
        vel = _vectors("velocity", velocity, pos.shape)
        r = _per_particle("radius", radius, n)
        rho, mu = params.fluid_density, params.viscosity
    u = np.empty_like(pos)
    eps = np.empty(n)
    drag = np.empty_like(vel)
    beta = np.empty(vel.shape[0])
    bad = drag_pass(
        pos, vel, r, state.u_x, state.u_y, state.u_z, state.porosity.reshape(-1), cells.cells,
        cells.weights, cells.used, _x0(grid), grid.h, grid.hz, rho, mu, u, eps, drag, beta,
    )  # fmt: skip
    if bad >= 0:
        if not np.all(np.isfinite(vel)):
            raise ValueError(f"velocity must be finite with shape {pos.shape}")
        positive_array("radius", r)
    return u, eps, drag, beta


def gas_at_particles(
    grid: PipeGrid, state: GasState, position: np.ndarray, cells: ParticleCells | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Gas velocity ``u[N, 3]`` (m/s) and porosity ``eps[N]`` at the particle centres
    (``cells``: those of :func:`cell_fields` at the same positions, else computed here)."""
    u, eps, _, _ = _gather(grid, state, position, cells)
    return u, eps


def particle_drag(
    model: GasModel,
    state: GasState,
    position: np.ndarray,
    velocity: np.ndarray,
    radius: np.ndarray,
    cells: ParticleCells | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Di Felice drag (Eq. 10) on each particle, ``drag[N, 3]`` (N), and ``beta[N]`` (kg/s)
    (``cells`` as :func:`gas_at_particles`)."""
    _, _, drag, beta = _gather(model.grid, state, position, cells, velocity, radius, model.params)
    return drag, beta


def held_drag(beta: np.ndarray, gas_velocity: np.ndarray, velocity: np.ndarray) -> np.ndarray:
    """Drag ``beta (u - v)`` (N, ``[N, 3]``) with ``beta[N]`` (kg/s) and the gas velocity
    ``u[N, 3]`` held from the last gas step and the particles' current ``velocity[N, 3]``:
    the ``"beta"`` option of :class:`CouplingParameters` between gas steps."""
    b = np.asarray(beta, dtype=np.float64)
    u = np.asarray(gas_velocity, dtype=np.float64)
    v = np.asarray(velocity, dtype=np.float64)
    if u.shape != v.shape or b.shape != v.shape[:1]:
        raise ValueError(
            f"beta [N], gas_velocity and velocity [N, 3] must agree, got {b.shape}, "
            f"{u.shape}, {v.shape}"
        )
    return b[:, None] * (u - v)  # Eq. 10 with beta and u held
