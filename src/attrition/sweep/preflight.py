"""The whole study checked from its configuration alone, before any job starts.

Snakemake validates the configuration against its schema when it reads it
(``workflow/rules/common.smk``) and then calls :func:`check_study`, so that a study no job can
run is refused at once, naming the key, instead of a job deleting its good output only to fail
3 s in. What is checked, for every superficial gas velocity U of the study and the sweep
(``gas.superficial_velocity``, ``sweep.velocities``; the gas steps at U as
:func:`velocity_changes` sets them) and every restitution e (``conveying.restitutions``,
``sweep.restitutions``; the DEM step at e, :func:`attrition.conveying.development.
run_time_step`):

* **solid fraction** of the pipe's ``n_particles`` spheres, at most 0.35 (random insertion,
  :func:`attrition.dem.scene.insert_particles`), and the spheres fit in the pipe;
* **time-step guard**: the interstitial gas speed U / (1 - phi) carried over one DEM step stays
  within :data:`attrition.dem.scene.STEP_TRAVEL_LIMIT` radii (the engine's step-travel guard
  for a particle as fast as the gas);
* **CFL**: the gas step (``gas.coupling.interval`` DEM steps) within ``gas.cfl`` times the
  explicit step's limit (:func:`attrition.gas.stability_limits`) for the plug flow at U through
  the uniform porosity 1 - phi;
* **held drag**: the coupling interval below the bound N* = 1 + 2 tau_lin / dt beyond which the
  drag held between gas steps is unstable (:func:`attrition.stability.coupling.held_drag_bound`).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from attrition.conveying.development import coupled_scene, particle_scene, run_time_step
from attrition.dem.scene import STEP_TRAVEL_LIMIT, ContactLaw
from attrition.gas import init_gas
from attrition.gas.solver import stability_limits
from attrition.io.errors import InputError
from attrition.io.settings import BendSettings, DemSceneSettings, GasSettings, study_settings
from attrition.stability.coupling import held_drag_bound, linear_response_time

__all__ = [
    "SOLID_FRACTION_LIMIT",
    "StudyError",
    "check_study",
    "study_problems",
    "velocity_changes",
]

SOLID_FRACTION_LIMIT = 0.35
"""The densest random insertion :func:`attrition.dem.scene.insert_particles` can place."""


class StudyError(InputError):
    """A configuration no job of the study can run (one line per problem, naming the key)."""


def velocity_changes(
    gas: GasSettings, U: float, *, bend: BendSettings | None = None
) -> dict[str, Any]:
    """What a run at the superficial gas velocity ``U`` (m/s) changes in the settings (dotted
    keys), from the study's ``gas`` settings: the velocity and, above the study's
    ``gas.superficial_velocity``, gas steps shortened in proportion (the coupling interval,
    rounded down, and with the ``bend`` settings the bend's ``gas_time_step``), so that no run's
    gas Courant number exceeds the study's. At or below the study's velocity nothing else
    changes: those runs are the study's where they coincide.
    """
    changes: dict[str, Any] = {"gas.superficial_velocity": float(U)}
    ratio = float(gas.superficial_velocity) / float(U)
    if ratio < 1.0:
        changes["gas.coupling.interval"] = max(1, math.floor(gas.coupling.interval * ratio))
        if bend is not None:
            changes["bend.gas_time_step"] = float(bend.gas_time_step) * ratio
    return changes


def _gas_at(gas: GasSettings, U: float) -> GasSettings:
    interval = velocity_changes(gas, U).get("gas.coupling.interval", gas.coupling.interval)
    coupling = dataclasses.replace(gas.coupling, interval=int(interval))
    return dataclasses.replace(gas, superficial_velocity=float(U), coupling=coupling)


def _solid_fraction(scene: DemSceneSettings) -> float:
    pipe = particle_scene(scene, restitution=float(scene.restitution_pp))
    return scene.n_particles * math.pi / 6.0 * scene.diameter**3 / pipe.volume()


def study_problems(config: Mapping[str, Any], *, source: str = "config") -> list[str]:
    """Every problem of the module docstring in the (schema-valid) ``config``, one line each:
    ``<source>: <key> = <value>: <what>``."""
    study = study_settings(config, source=source)
    if study.dem is None or study.gas is None or study.conveying is None:
        return []
    scene, gas = study.dem.scene, dataclasses.replace(study.gas, benchmark=None)
    problems = []
    phi = _solid_fraction(scene)
    if scene.diameter >= scene.pipe_diameter:
        problems.append(
            f"{source}: dem.scene.diameter = {scene.diameter:g}: the spheres do not fit in the "
            f"pipe (dem.scene.pipe_diameter = {scene.pipe_diameter:g} m)"
        )
    if phi > SOLID_FRACTION_LIMIT:
        problems.append(
            f"{source}: dem.scene.n_particles = {scene.n_particles}: {scene.n_particles} spheres "
            f"of {scene.diameter:g} m would fill a solid fraction {phi:.4g} of the pipe "
            f"({scene.pipe_diameter:g} m across, {scene.pipe_length:g} m long); random insertion "
            f"cannot exceed {SOLID_FRACTION_LIMIT}"
        )
        return problems  # the rest assumes a fraction below 1
    velocities = {"gas.superficial_velocity": [float(gas.superficial_velocity)]}
    restitutions = {"conveying.restitutions": list(study.conveying.restitutions or ())}
    if study.sweep is not None:
        velocities["sweep.velocities"] = list(study.sweep.velocities)
        restitutions["sweep.restitutions"] = list(study.sweep.restitutions)
    steps: dict[float, str] = {}
    law = ContactLaw.from_settings(study.dem)
    for key, values in restitutions.items():
        for i, e in enumerate(values):
            try:
                steps.setdefault(run_time_step(scene, e, law=law), f"{key}[{i}] = {e:g}")
            except ValueError as exc:
                problems.append(f"{source}: {key}[{i}] = {e:g}: {exc}")
    radius = 0.5 * scene.diameter
    for key, values in velocities.items():
        for i, U in enumerate(values):
            where = key if key == "gas.superficial_velocity" else f"{key}[{i}]"
            problems += _velocity_problems(scene, gas, U, phi, steps, radius, source, where)
    return problems


def _velocity_problems(scene, gas, U, phi, steps, radius, source, where) -> list[str]:
    """The problems at one velocity, the first of each kind only (over the DEM steps)."""
    found: dict[str, str] = {}
    at_U = _gas_at(gas, U)
    tau = linear_response_time(scene, at_U).linear
    for dt, restitution in sorted(steps.items()):
        travel = U / (1.0 - phi) * dt / radius
        if travel > STEP_TRAVEL_LIMIT:
            found.setdefault(
                "travel",
                f"{source}: {where} = {U:g}: the gas at {U / (1 - phi):.4g} m/s moves "
                f"{travel:.3g} particle radii in one DEM step of {dt:.4g} s (at {restitution}); "
                f"the step-travel guard allows {STEP_TRAVEL_LIMIT:g} (dem.scene.time_step)",
            )
        coupled = coupled_scene(scene, at_U, restitution=float(scene.restitution_pp), time_step=dt)
        bound = held_drag_bound(dt, tau)
        if coupled.interval >= bound:
            found.setdefault(
                "held drag",
                f"{source}: gas.coupling.interval = {gas.coupling.interval} at {where} = {U:g}: "
                f"{coupled.interval} DEM steps of {dt:.4g} s (at {restitution}) hold the drag "
                f"past the bound N* = 1 + 2 tau_lin / dt = {bound:.4g} (tau_lin = {tau:.3g} s)",
            )
        grid = coupled.gas.grid
        porosity = np.where(grid.cell_fluid[:, :, None], 1.0 - phi, 1.0) * np.ones(grid.shape)
        limits = stability_limits(coupled.gas, init_gas(coupled.gas, porosity))
        allowed = gas.cfl * limits.combined
        if coupled.gas_time_step > allowed:
            found.setdefault(
                "cfl",
                f"{source}: gas.coupling.interval = {gas.coupling.interval} at {where} = {U:g}: "
                f"the gas step {coupled.gas_time_step:.4g} s (at {restitution}) exceeds "
                f"gas.cfl x the explicit step's limit, {allowed:.4g} s, for the plug flow at "
                f"{U:g} m/s",
            )
    return list(found.values())


def check_study(config: Mapping[str, Any], *, source: str = "config") -> None:
    """Refuse a study no job can run: :class:`StudyError` with :func:`study_problems`."""
    problems = study_problems(config, source=source)
    if problems:
        raise StudyError("\n".join(problems))
