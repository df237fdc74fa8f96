"""Diagnostics of the gas of Eqs. 15-16 (Lim & Wang 2005): flow rate, continuity residual of
Eq. 15, wall shear and the axial momentum budget of Eq. 16 integrated over the pipe."""

from __future__ import annotations

import numpy as np

from attrition.gas import step_kernels
from attrition.gas.grid import PipeGrid
from attrition.gas.kernels import momentum_rate
from attrition.gas.poisson import GasModel, face_porosity
from attrition.gas.state import GasState

__all__ = ["continuity_residual", "momentum_budget", "superficial_velocity", "wall_shear_force"]


def superficial_velocity(grid: PipeGrid, state: GasState) -> float:
    """``U_s = <eps u_z>``: the gas volume flow rate, averaged over z, over pi R^2 (m/s)."""
    flow = step_kernels.flow_sum(state.porosity, state.u_z) * grid.h * grid.h / grid.nz
    return float(flow / grid.area)


def continuity_residual(
    grid: PipeGrid, state: GasState, previous_porosity: np.ndarray | None, dt: float
) -> float:
    """``max |div(eps u) + (eps - eps_prev) / dt|`` over fluid cells, per face area (m/s)."""
    has = previous_porosity is not None
    worst = step_kernels.continuity_max(
        state.u_x, state.u_y, state.u_z, state.porosity,
        previous_porosity if has else state.porosity, has, grid.cell_weight, dt,
        grid.cell_fluid, grid.h, grid.hz,
    )  # fmt: skip
    return float(worst / (grid.h * grid.h))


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
    ez = face_porosity(state.porosity)[2]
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
