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
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from attrition.dem.spheres import sphere_volume
from attrition.gas.coupling_kernels import (
    deposit,
    di_felice_drag_loop,
    gather_cells,
    interpolate_staggered,
)
from attrition.gas.grid import PipeGrid
from attrition.gas.poisson import GasModel
from attrition.gas.state import GasState, PorosityError
from attrition.io.checks import positive_array

__all__ = [
    "CouplingParameters",
    "gas_at_particles",
    "held_drag",
    "particle_drag",
    "porosity_field",
    "reaction_source",
]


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


def _positions(grid: PipeGrid, position: np.ndarray) -> np.ndarray:
    pos = np.ascontiguousarray(position, dtype=np.float64)
    if pos.ndim != 2 or pos.shape[1] != 3:
        raise ValueError(f"position must have shape [N, 3], got {pos.shape}")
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
    return pos


def _per_particle(name: str, value: np.ndarray, n: int) -> np.ndarray:
    return np.ascontiguousarray(np.broadcast_to(positive_array(name, value), (n,)))


def _x0(grid: PipeGrid) -> float:
    return -grid.radius - grid.h


def porosity_field(grid: PipeGrid, position: np.ndarray, radius: np.ndarray) -> np.ndarray:
    """Cell porosity ``eps[nx, ny, nz]`` in (0, 1] of particles (1 in solid cells).

    Raises :class:`attrition.gas.PorosityError` (a ValueError) if a cell would reach eps <= 0.
    """
    pos = _positions(grid, position)
    r = _per_particle("radius", radius, pos.shape[0])
    volume = sphere_volume(r)[:, None]
    solid = np.zeros((*grid.shape, 1))
    deposit(pos, volume, _x0(grid), grid.h, grid.hz, grid.cell_fluid, grid.nearest_fluid, solid)
    eps = 1.0 - solid[..., 0] / grid.cell_weight
    eps[~grid.cell_fluid] = 1.0
    if np.any(eps <= 0.0):
        where = np.unravel_index(int(np.argmin(eps)), eps.shape)
        raise PorosityError(
            f"porosity must stay in (0, 1]: cell {tuple(int(w) for w in where)} holds more "
            f"particle volume than its volume {grid.cell_weight:.6g} m^3 (eps = "
            f"{eps[where]:.6g}); use larger gas cells"
        )
    return eps


def reaction_source(grid: PipeGrid, position: np.ndarray, drag: np.ndarray) -> np.ndarray:
    """F of Eq. 16, ``[nx, ny, nz, 3]`` N/m^3: the particles' drags ``drag[N, 3]`` (N, the
    force of the gas on each particle) per cell volume; ``sum(F V_c) = sum(drag)``."""
    pos = _positions(grid, position)
    force = np.ascontiguousarray(drag, dtype=np.float64)
    if force.shape != pos.shape:
        raise ValueError(f"drag must have shape {pos.shape}, got {force.shape}")
    if not np.all(np.isfinite(force)):
        raise ValueError("drag must be finite")
    out = np.zeros((*grid.shape, 3))
    deposit(pos, force, _x0(grid), grid.h, grid.hz, grid.cell_fluid, grid.nearest_fluid, out)
    return out / grid.cell_weight


def gas_at_particles(
    grid: PipeGrid, state: GasState, position: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Gas velocity ``u[N, 3]`` (m/s) and porosity ``eps[N]`` at the particle centres."""
    pos = _positions(grid, position)
    x0, h, hz = _x0(grid), grid.h, grid.hz
    u = np.zeros_like(pos)
    interpolate_staggered(pos, state.u_x, x0, x0 + 0.5 * h, 0.5 * hz, h, hz, u, 0)
    interpolate_staggered(pos, state.u_y, x0 + 0.5 * h, x0, 0.5 * hz, h, hz, u, 1)
    interpolate_staggered(pos, state.u_z, x0 + 0.5 * h, x0 + 0.5 * h, 0.0, h, hz, u, 2)
    eps = np.empty(pos.shape[0])
    gather_cells(pos, state.porosity, x0, h, hz, grid.cell_fluid, grid.nearest_fluid, eps)
    return u, eps


def particle_drag(
    model: GasModel,
    state: GasState,
    position: np.ndarray,
    velocity: np.ndarray,
    radius: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """Di Felice drag (Eq. 10) on each particle, ``drag[N, 3]`` (N), and ``beta[N]`` (kg/s)."""
    grid, params = model.grid, model.params
    pos = _positions(grid, position)
    vel = np.ascontiguousarray(velocity, dtype=np.float64)
    if vel.shape != pos.shape or not np.all(np.isfinite(vel)):
        raise ValueError(f"velocity must be finite with shape {pos.shape}, got {vel.shape}")
    r = _per_particle("radius", radius, pos.shape[0])
    u, eps = gas_at_particles(grid, state, pos)
    drag = np.empty_like(pos)
    beta = np.empty(pos.shape[0])
    di_felice_drag_loop(u, vel, r, eps, params.fluid_density, params.viscosity, drag, beta)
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
