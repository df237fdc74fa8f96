"""Discrete element method (Eqs. 4-9 of Lim & Wang 2005), compiled with Numba.

Modules: :mod:`~attrition.dem.contact` (force laws, damping from restitution, contact time),
:mod:`~attrition.dem.state` (the state and checkpoints), :mod:`~attrition.dem.scene` (geometry,
parameters, insertion), :mod:`~attrition.dem.spheres` (sphere mass and inertia),
:mod:`~attrition.dem.neighbours` (Verlet lists), :mod:`~attrition.dem.kernels` (the compiled
loops), :mod:`~attrition.dem.engine` (stepping, safety, diagnostics, particle changes),
:mod:`~attrition.dem.impacts` (the impact log), :mod:`~attrition.dem.recording` (recorded runs),
:mod:`~attrition.dem.output` (xarray datasets), :mod:`~attrition.dem.ordering` (memory
locality), :mod:`~attrition.dem.verification` (collisions with known answers),
:mod:`~attrition.dem.benchmark`.
"""

from attrition.dem.engine import (
    SimulationError,
    advance,
    diagnostics,
    remove_particles,
    set_radius,
)
from attrition.dem.impacts import ImpactLog
from attrition.dem.ordering import sort_particles
from attrition.dem.recording import run
from attrition.dem.scene import (
    Scene,
    TimeStepError,
    accepted_time_step,
    check_time_step,
    insert_particles,
    new_state,
    rebuild_neighbours,
    time_step_limit,
)
from attrition.dem.state import ParticleState, load_checkpoint, save_checkpoint

__all__ = [
    "ImpactLog",
    "ParticleState",
    "Scene",
    "SimulationError",
    "TimeStepError",
    "accepted_time_step",
    "advance",
    "check_time_step",
    "diagnostics",
    "insert_particles",
    "load_checkpoint",
    "new_state",
    "rebuild_neighbours",
    "remove_particles",
    "run",
    "save_checkpoint",
    "set_radius",
    "sort_particles",
    "time_step_limit",
]
