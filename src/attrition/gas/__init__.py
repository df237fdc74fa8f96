"""The gas phase of the coupled model: Eqs. 15-16 of Lim & Wang (2005) in a periodic pipe.

:mod:`.grid` (the staggered grid and the circular wall), :mod:`.solver` (state, init and step),
:mod:`.kernels` (the Numba momentum kernel), :mod:`.drag_kernels` (Eqs. 10-14 in Numba),
:mod:`.coupling_kernels` (deposit and interpolation), :mod:`.io` (the state as netCDF
variables, for exact restarts), :mod:`.benchmark` (Poiseuille verification and timing).
"""

from attrition.gas.grid import PipeGrid, make_grid
from attrition.gas.solver import (
    GasError,
    GasModel,
    GasParameters,
    GasStabilityError,
    GasState,
    GasStepInfo,
    PorosityError,
    PressureSolveError,
    StabilityLimits,
    continuity_residual,
    gas_step,
    init_gas,
    make_gas_model,
    momentum_budget,
    stability_limits,
    superficial_velocity,
    wall_shear_force,
)

__all__ = [
    "GasError",
    "GasModel",
    "GasParameters",
    "GasStabilityError",
    "GasState",
    "GasStepInfo",
    "PipeGrid",
    "PorosityError",
    "PressureSolveError",
    "StabilityLimits",
    "continuity_residual",
    "gas_step",
    "init_gas",
    "make_gas_model",
    "make_grid",
    "momentum_budget",
    "stability_limits",
    "superficial_velocity",
    "wall_shear_force",
]
