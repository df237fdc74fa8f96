"""The gas of Eqs. 15-16 (Lim & Wang 2005): its parameters, its state and the step's errors.

:class:`GasParameters` (rho_f, mu_f, the superficial velocity U_s held by the flow-rate
controller, gravity, the numerical settings), :class:`GasState` (the staggered velocity field,
the periodic pressure, the porosity eps and the mean pressure gradient of Eqs. 15-16, with shapes
and units), :class:`GasStepInfo` and :class:`StabilityLimits` (diagnostics of a step), and the
errors a step raises, each carrying the last good state. The step itself:
:mod:`attrition.gas.solver`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from attrition.io.checks import positive
from attrition.io.settings import GasSettings

__all__ = [
    "GasError",
    "GasParameters",
    "GasStabilityError",
    "GasState",
    "GasStepInfo",
    "PorosityError",
    "PressureSolveError",
    "StabilityLimits",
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
        positive("fluid_density", self.fluid_density)
        positive("viscosity", self.viscosity)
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
    def from_settings(cls, gas: GasSettings) -> GasParameters:
        """From the ``gas`` settings (:class:`attrition.io.settings.GasSettings`; gravity along
        -z)."""
        return cls(
            fluid_density=float(gas.fluid_density),
            viscosity=float(gas.viscosity),
            superficial_velocity=float(gas.superficial_velocity),
            gravity=(0.0, 0.0, -float(gas.gravity)),
            cfl=float(gas.cfl),
            pressure_rtol=float(gas.pressure_rtol),
            pressure_maxiter=int(gas.pressure_maxiter),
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
