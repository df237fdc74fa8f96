"""The paper's pneumatic-conveying scene and its 5 s development run (Lim & Wang 2005).

1000 spheres of 2.8 mm in a vertical pipe 1.0 m long and 0.04 m across, carried by air, periodic
along the pipe (a particle leaving the top re-enters at the bottom with the same velocity and
radial position), run until the flow is fully developed. The developed state starts every bend
experiment (:mod:`attrition.bend`).

:func:`coupled_scene` builds the coupled scene from the ``dem.scene`` and ``gas`` settings
(:class:`attrition.io.settings.DemSceneSettings`, :class:`attrition.io.settings.GasSettings`);
:func:`develop` runs it with the ``conveying.development`` settings
(:class:`attrition.io.settings.DevelopmentSettings`), recording flow diagnostics, checkpointing as
it goes (a killed run resumes from its last checkpoint, if that checkpoint was made with the same
settings) and returning a Dataset that holds the diagnostics, the radial profiles at the end and
the whole final state (:mod:`attrition.conveying.checkpoint`).

**Developed flow**, the criterion used: over the last two windows of ``developed_window`` s each,
the mean solids velocity and the mean pressure gradient each change by less than
``developed_tolerance`` (relative). The result records both changes and the verdict.
"""

from __future__ import annotations

import dataclasses
import math
import time as _time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from attrition.conveying import cfd_dem
from attrition.conveying.checkpoint import (
    checkpoint_identity,
    coupled_state_dataset,
    coupled_state_from_dataset,
    resumable_checkpoint,
)
from attrition.dem import engine
from attrition.dem.scene import (
    PAPER_LAW,
    ContactLaw,
    Scene,
    accepted_time_step,
    insert_particles,
    time_step_limit,
)
from attrition.dem.spheres import sphere_mass, sphere_volume
from attrition.gas import GasParameters, coupling, make_gas_model, make_grid, superficial_velocity
from attrition.io.netcdf import config_digest, variable, write_dataset
from attrition.io.progress import Progress, reporter
from attrition.io.settings import (
    DemSceneSettings,
    DevelopmentSettings,
    GasSettings,
    as_config,
)

__all__ = [
    "DEVELOPMENT_EQUATIONS",
    "coupled_scene",
    "develop",
    "developed_verdict",
    "flow_diagnostics",
    "initial_state",
    "particle_scene",
    "radial_profiles",
    "run_identity",
    "run_time_step",
]

DEVELOPMENT_EQUATIONS = (
    "Eqs. 4-5 (Newton's laws for each particle)",
    "Eqs. 6-9 (linear spring-dashpot contacts, Coulomb sliding)",
    "Eqs. 10-14 (Di Felice drag; Eq. 14 with the gas viscosity mu_f for the misprinted u_c)",
    "Eqs. 15-16 (volume-averaged gas continuity and momentum)",
)

_DIAGNOSTICS = {
    "gas_superficial_velocity": ("m s-1", "superficial gas velocity <eps u_z>"),
    "gas_velocity": ("m s-1", "mean interstitial gas velocity, superficial / mean porosity"),
    "solids_velocity": ("m s-1", "mass-weighted mean particle velocity along the pipe"),
    "slip_velocity": ("m s-1", "mean of gas velocity at the particle minus particle velocity, z"),
    "pressure_gradient": ("Pa m-1", "mean pressure gradient -dP/dz driving the gas"),
    "solids_volume_fraction": ("1", "particle volume over pipe volume"),
    "granular_temperature": ("m2 s-2", "granular temperature <|v - <v>|^2>/3"),
    "kinetic_energy": ("J", "translational kinetic energy of the particles"),
    "wall_contacts": ("1", "particle-wall contacts"),
    "pair_contacts": ("1", "particle-particle contacts"),
}


def particle_scene(
    scene: DemSceneSettings,
    *,
    restitution: float,
    time_step: float | None = None,
    bend: bool = False,
    law: ContactLaw = PAPER_LAW,
) -> Scene:
    """The DEM scene of the pipe: periodic (development) or with a top wall and no wrap (bend).

    ``restitution`` (both contacts) and ``time_step`` (s, default the configured one) override
    the ``dem.scene`` settings; ``law`` is the contact law (default the paper's).
    """
    overrides: dict[str, Any] = {
        "length": scene.pipe_length,
        "restitution_pp": restitution,
        "restitution_pw": restitution,
        **law.scene_fields(),
    }
    if time_step is not None:
        overrides["time_step"] = time_step
    if bend:
        overrides.update(periodic=False, top_wall=True, bottom_wall=False)
    return Scene.from_settings(scene, **overrides)


def run_time_step(
    scene: DemSceneSettings, restitution: float, *, law: ContactLaw = PAPER_LAW
) -> float:
    """The DEM time step (s) of the pipe's runs at ``restitution``: the configured
    ``dem.scene.time_step`` where the guard accepts it (:func:`attrition.dem.scene.
    time_step_limit`, for the configured particles), else the largest step of the form
    ``10 dt / k`` below the guard's limit (:func:`attrition.dem.scene.accepted_time_step`): for
    the study's particles, 1e-5 s for e >= 0.14 and 1e-4/13 s = 7.69e-6 s at e = 0.06, whose
    restitution would be 1.15 % off at 1e-5 s. The development and the bends of one restitution
    all use it (the bend takes the developed state's step). ``law`` is the contact law."""
    particles = particle_scene(scene, restitution=restitution, law=law)
    radius = 0.5 * scene.diameter
    mass = float(sphere_mass(radius, scene.density))
    limit = time_step_limit(particles, mass, radius_min=radius)[1]
    return accepted_time_step(float(scene.time_step), limit)


def coupled_scene(
    scene: DemSceneSettings,
    gas: GasSettings,
    *,
    restitution: float,
    time_step: float | None = None,
    bend: bool = False,
    law: ContactLaw = PAPER_LAW,
) -> cfd_dem.CoupledScene:
    """The paper's pipe (``dem.scene`` settings, contact ``law``) with its gas (``gas``
    settings); the coupling interval keeps the gas step fixed when ``time_step`` differs from
    the configured one."""
    particles = particle_scene(
        scene, restitution=restitution, time_step=time_step, bend=bend, law=law
    )
    base_dt = float(scene.time_step)
    interval = int(gas.coupling.interval)
    if time_step is not None:
        interval = max(1, round(interval * base_dt / time_step))
    grid = make_grid(
        0.5 * particles.pipe_diameter,
        particles.length,
        int(gas.grid.cells_across),
        int(gas.grid.axial_cells),
    )
    model = make_gas_model(grid, GasParameters.from_settings(gas))
    return cfd_dem.CoupledScene(particles, model, interval)


def initial_state(
    scene_settings: DemSceneSettings, scene: cfd_dem.CoupledScene, *, seed: int
) -> cfd_dem.CoupledState:
    """Particles inserted at random without overlap (seeded), the gas flowing through them:
    ``n_particles`` spheres of the ``diameter`` and ``density`` of ``scene_settings``."""
    particles = insert_particles(
        scene.particles,
        n_particles=int(scene_settings.n_particles),
        diameter=float(scene_settings.diameter),
        density=float(scene_settings.density),
        seed=int(seed),
        velocity_mean=tuple(scene_settings.velocity_mean),
        velocity_spread=tuple(scene_settings.velocity_spread),
        impacts=True,
    )
    return cfd_dem.start(scene, particles)


def flow_diagnostics(scene: cfd_dem.CoupledScene, state: cfd_dem.CoupledState) -> dict[str, float]:
    """The whole-pipe quantities of :data:`_DIAGNOSTICS` at this instant (SI units)."""
    particles = state.particles
    base = engine.diagnostics(particles, scene.particles)
    volume = float(np.sum(sphere_volume(particles.radius)))
    out = {
        "solids_velocity": base["solids_velocity_z"],
        "solids_volume_fraction": volume / scene.particles.volume(),
        "granular_temperature": base["granular_temperature"],
        "kinetic_energy": base["kinetic_energy"],
        "wall_contacts": float(base["wall_contacts"]),
        "pair_contacts": float(base["pair_contacts"]),
    }
    if state.gas is None:
        nan = float("nan")
        out.update(
            gas_superficial_velocity=nan, gas_velocity=nan, slip_velocity=nan, pressure_gradient=nan
        )
        return out
    grid = scene.gas.grid
    u_s = superficial_velocity(grid, state.gas)
    u_at_particles, _ = coupling.gas_at_particles(grid, state.gas, particles.position)
    mean_porosity = float(state.gas.porosity[grid.cell_fluid].mean())
    out.update(
        gas_superficial_velocity=u_s,
        gas_velocity=u_s / mean_porosity,
        slip_velocity=float(np.mean(u_at_particles[:, 2] - particles.velocity[:, 2])),
        pressure_gradient=float(state.gas.pressure_gradient),
    )
    return out


def radial_profiles(
    scene: cfd_dem.CoupledScene, state: cfd_dem.CoupledState, n_bins: int
) -> xr.Dataset:
    """Solids volume fraction, solids and gas axial velocity against the radius, in equal-area
    annuli (the gas from cell centres, the solids from particle centres)."""
    radius = scene.particles.half_width()
    edges = radius * np.sqrt(np.linspace(0.0, 1.0, n_bins + 1))
    centres = 0.5 * (edges[1:] + edges[:-1])
    particles = state.particles
    r_p = np.hypot(particles.position[:, 0], particles.position[:, 1])
    which = np.clip(np.searchsorted(edges, r_p, side="right") - 1, 0, n_bins - 1)
    annulus = math.pi * np.diff(edges**2) * scene.particles.length
    volume = np.bincount(which, sphere_volume(particles.radius), n_bins)
    count = np.bincount(which, minlength=n_bins)
    solids_v = np.bincount(which, particles.velocity[:, 2], n_bins)
    with np.errstate(invalid="ignore", divide="ignore"):
        solids_v = np.where(count > 0, solids_v / np.maximum(count, 1), np.nan)
    gas_v = np.full(n_bins, np.nan)
    if state.gas is not None:
        grid = scene.gas.grid
        centre_u = 0.5 * (state.gas.u_z + np.roll(state.gas.u_z, -1, axis=2)).mean(axis=2)
        xx, yy = np.meshgrid(grid.x, grid.y, indexing="ij")
        r_cell = np.hypot(xx, yy)[grid.cell_fluid]
        cell_bin = np.clip(np.searchsorted(edges, r_cell, side="right") - 1, 0, n_bins - 1)
        sums = np.bincount(cell_bin, centre_u[grid.cell_fluid], n_bins)
        cells = np.bincount(cell_bin, minlength=n_bins)
        gas_v = np.where(cells > 0, sums / np.maximum(cells, 1), np.nan)
    return xr.Dataset(
        {
            "profile_solids_volume_fraction": variable(
                "radius", volume / annulus, "1", "solids volume fraction in the annulus"
            ),
            "profile_solids_velocity": variable(
                "radius", solids_v, "m s-1", "mean particle axial velocity in the annulus"
            ),
            "profile_gas_velocity": variable(
                "radius", gas_v, "m s-1", "mean gas axial velocity in the annulus"
            ),
        },
        coords={"radius": variable("radius", centres, "m", "radius of the annulus centre")},
    )


def _diagnostics_dataset(times: list[float], rows: list[dict[str, float]]) -> xr.Dataset:
    data = {
        name: variable("time", np.array([row[name] for row in rows]), units, long_name)
        for name, (units, long_name) in _DIAGNOSTICS.items()
    }
    time = variable("time", np.array(times), "s", "simulated time", axis="T")
    return xr.Dataset(data, coords={"time": time})


def developed_verdict(diagnostics: xr.Dataset, settings: DevelopmentSettings) -> dict[str, Any]:
    """The developed-flow criterion (module docstring) on a diagnostics time series."""
    t = diagnostics.time.values
    end = t[-1]
    late = t > end - settings.developed_window
    early = (t > end - 2 * settings.developed_window) & ~late
    verdict: dict[str, Any] = {"developed_window": settings.developed_window}
    changes = []
    for name in ("solids_velocity", "pressure_gradient"):
        values = diagnostics[name].values
        if not (early.any() and late.any()) or not np.isfinite(values).all():
            change = float("nan")
        else:
            a, b = values[early].mean(), values[late].mean()
            change = float(abs(b - a) / max(abs(b), 1e-300))
        verdict[f"developed_change_{name}"] = change
        changes.append(change)
    finite = [c for c in changes if np.isfinite(c)]
    ok = bool(finite) and all(c < settings.developed_tolerance for c in finite)
    verdict["developed"] = "true" if ok else "false"
    verdict["developed_criterion"] = (
        f"mean solids velocity and pressure gradient over the last two {settings.developed_window}"
        f" s windows differ by less than {settings.developed_tolerance:.0%}"
    )
    return verdict


def run_identity(
    scene: DemSceneSettings,
    gas: GasSettings,
    settings: DevelopmentSettings,
    *,
    restitution: float,
    seed: int,
    time_step: float,
    law: ContactLaw = PAPER_LAW,
) -> dict[str, Any]:
    """What decides whether a checkpoint may continue a run: every setting that changes its
    steps (the duration aside, so that a longer run continues a shorter one; the gas
    benchmark's settings aside), as plain config data (:func:`attrition.io.settings.as_config`)."""
    development = as_config(settings)
    development.pop("duration")
    dem: dict[str, Any] = {"scene": as_config(scene)}
    if law != PAPER_LAW:
        dem["contact"] = as_config(law.contact)
        dem["material"] = as_config(law.material)
    return {
        "restitution": restitution,
        "seed": seed,
        "time_step": time_step,
        "development": development,
        "dem": dem,
        "gas": as_config(dataclasses.replace(gas, benchmark=None)),
    }


def develop(
    scene: DemSceneSettings,
    gas: GasSettings,
    settings: DevelopmentSettings,
    *,
    restitution: float,
    seed: int,
    time_step: float | None = None,
    checkpoint: str | Path | None = None,
    progress: Callable[[str], None] | bool | None = None,
    progress_seconds: float = 10.0,
    law: ContactLaw = PAPER_LAW,
) -> xr.Dataset:
    """Run the periodic conveying scene for ``settings.duration`` s; return the developed state.
    ``law`` is the contact law (default the paper's linear springs).

    ``scene`` and ``gas`` describe the pipe, its particles and its gas (:func:`coupled_scene`),
    ``restitution`` both contacts' coefficient, ``seed`` the insertion's, ``time_step`` (s) the
    DEM step (default :func:`run_time_step`: the configured one, unless the restitution needs
    a shorter one). With ``checkpoint``, the run writes its state and
    diagnostics there every ``checkpoint_interval`` s and, if that file already holds a run of the
    same :func:`run_identity`, seed and package version that ends no later than this one,
    continues from it (the result is bit for bit the uninterrupted run's); any other checkpoint is
    set aside as ``<checkpoint>.stale`` (:func:`attrition.conveying.checkpoint.
    resumable_checkpoint`). ``progress``: where progress lines go (:func:`attrition.io.progress.
    reporter`; stderr by default), at most every ``progress_seconds`` s.
    """
    say = reporter(progress)
    if time_step is None:
        time_step = run_time_step(scene, restitution, law=law)
    coupled = coupled_scene(scene, gas, restitution=restitution, time_step=time_step, law=law)
    dt = coupled.particles.time_step
    unit = coupled.interval
    steps_per_record = max(unit, unit * round(settings.record_interval / (dt * unit)))
    n_records = round(settings.duration / (steps_per_record * dt))
    per_checkpoint = max(1, round(settings.checkpoint_interval / (steps_per_record * dt)))
    identity = run_identity(
        scene, gas, settings, restitution=restitution, seed=seed, time_step=dt, law=law
    )
    digest = config_digest(identity)

    times: list[float] = []
    rows: list[dict[str, float]] = []
    state = None
    marks = checkpoint_identity(digest, seed)
    saved = None
    if checkpoint is not None:
        end = n_records * steps_per_record * dt
        saved = resumable_checkpoint(
            checkpoint, marks, records=n_records + 1, end_time=end, say=say
        )
    if saved is not None:
        state = coupled_state_from_dataset(saved)
        times = [float(t) for t in saved.time.values]
        rows = [{name: float(saved[name].values[i]) for name in _DIAGNOSTICS} for i in
                range(len(times))]  # fmt: skip
        say(f"develop: resuming from {checkpoint} at t = {state.particles.time:.4g} s")
    if state is None:
        state = initial_state(scene, coupled, seed=seed)
        times, rows = [0.0], [flow_diagnostics(coupled, state)]

    start = _time.perf_counter()
    line = Progress(
        f"develop e = {restitution}",
        start=state.particles.time,
        end=settings.duration,
        say=say,
        every=progress_seconds,
    )
    for record in range(len(times) - 1, n_records):
        state = cfd_dem.advance(state, coupled, n_steps=steps_per_record)
        times.append(state.particles.time)
        rows.append(flow_diagnostics(coupled, state))
        line.update(state.particles.time, solids=f"{rows[-1]['solids_velocity']:.3f} m/s")
        if checkpoint is not None and (record + 1) % per_checkpoint == 0:
            partial = _assemble(coupled, state, times, rows, settings)
            write_dataset(
                partial.assign_attrs(marks),
                checkpoint,
                title="checkpoint of a development run (incomplete)",
                config=identity,
            )

    result = _assemble(coupled, state, times, rows, settings)
    result.attrs.update(
        restitution=restitution,
        seed=seed,
        superficial_velocity=gas.superficial_velocity,
        time_step=dt,
        gas_time_step=coupled.gas_time_step,
        coupling_interval=coupled.interval,
        wall_seconds=_time.perf_counter() - start,
        run_identity_sha256=digest,
    )
    if law != PAPER_LAW:
        result.attrs["contact_law"] = law.label
    return result


def _assemble(scene, state, times, rows, settings: DevelopmentSettings) -> xr.Dataset:
    diagnostics = _diagnostics_dataset(times, rows)
    ds = xr.merge(
        [
            diagnostics,
            radial_profiles(scene, state, settings.radial_bins),
            coupled_state_dataset(state, scene.gas.grid if scene.gas else None),
        ]
    )
    ds.attrs.update(developed_verdict(diagnostics, settings))
    return ds
