"""The gas phase of the coupled model: Eqs. 15-16 of Lim & Wang (2005) in a periodic pipe.

:mod:`.grid` (the staggered grid and the circular wall), :mod:`.state` (parameters, state,
errors), :mod:`.solver` (init and step, Eq. 16's predictor), :mod:`.poisson` (the pressure
projection onto Eq. 15), :mod:`.diagnostics` (flow rate, residual, momentum budget),
:mod:`.kernels` (the Numba momentum kernel), :mod:`.step_kernels` (the rest of the step in
Numba: face porosities and fluxes, divergence, correction, checks), :mod:`.pressure_kernels`
(the compiled pressure solve: matrix-free operator, exact porosity-1 preconditioner, CG),
:mod:`.drag` (the Di Felice drag, Eqs. 10-14), :mod:`.coupling` and :mod:`.coupling_kernels`
(porosity, reaction, drag on the particles), :mod:`.io` (the state as netCDF variables, for
exact restarts), :mod:`.benchmark` (Poiseuille verification and timing).
"""

from attrition.gas.diagnostics import (
    continuity_residual,
    momentum_budget,
    superficial_velocity,
    wall_shear_force,
)
from attrition.gas.grid import PipeGrid, make_grid
from attrition.gas.poisson import GasModel, make_gas_model
from attrition.gas.solver import gas_step, init_gas, stability_limits
from attrition.gas.state import (
    GasError,
    GasParameters,
    GasStabilityError,
    GasState,
    GasStepInfo,
    PorosityError,
    PressureSolveError,
    StabilityLimits,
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
