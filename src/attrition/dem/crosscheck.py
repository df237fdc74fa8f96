"""This engine against LIGGGHTS 3.8 on the paper's pipe scene without gas (issue 14, item 7).

Both engines start from the very same state (the DEM stage's insertion: 1000 spheres of 2.8 mm
at 10 +- 1 m/s in the 1 m periodic pipe, ``dem.scene``) and run ``dem.crosscheck.duration``
(0.2 s) under gravity alone. Recorded every ``record_interval``: the mean axial velocity, the
kinetic energy (translational and rotational), and the wall and pair contacts, counted the same
way for both (:func:`attrition.dem.engine.diagnostics` on each state; LIGGGHTS's states come
from its dumps).

This engine runs under several contact laws (:mod:`attrition.dem.contact`): the study's
(``dem.contact``, the paper's by default), that law with each one of LIGGGHTS's choices in turn
(which of them matters), and all of LIGGGHTS's choices
(:data:`attrition.dem.liggghts.LIGGGHTS_CONTACT`). The flow is chaotic, so one run says little
about the next: each case runs ``replicas`` times, the first from the exact state, the others
from it with every velocity component perturbed by ``perturbation`` (m/s) times a standard
normal number (the same perturbed states in both engines); the spread of those runs is the
run-to-run spread a difference is judged against.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
import xarray as xr

from attrition.dem import liggghts
from attrition.dem.contact import CONTACT_CHOICES
from attrition.dem.engine import advance, diagnostics
from attrition.dem.scene import Scene, new_state
from attrition.dem.state import ParticleState
from attrition.io.netcdf import text_variable, variable
from attrition.io.settings import DemContactSettings, DemCrosscheckSettings

__all__ = [
    "EQUATIONS",
    "Series",
    "crosscheck",
    "engine_series",
    "frame_state",
    "liggghts_series",
    "perturbed_states",
]

EQUATIONS = (
    "Eqs. 4-5 (translation and rotation of each particle)",
    "Eqs. 6-9 (linear spring-dashpot contacts with Coulomb sliding), or the Hertz-Mindlin law "
    "in their place (attrition.dem.hertz)",
)

_QUANTITIES = {
    # name: (diagnostics key, units, long_name)
    "mean_axial_velocity": ("solids_velocity_z", "m s-1", "mean axial (z) velocity"),
    "kinetic_energy": ("kinetic_energy", "J", "translational kinetic energy"),
    "rotational_energy": ("rotational_energy", "J", "rotational kinetic energy"),
    "wall_contacts": ("wall_contacts", "1", "particles touching the pipe wall"),
    "pair_contacts": ("pair_contacts", "1", "touching particle pairs"),
}


@dataclasses.dataclass(frozen=True)
class Series:
    """The recorded quantities of one run (arrays over the record times) and its run time (s)."""

    values: dict[str, np.ndarray]
    seconds: float


def perturbed_states(
    state: ParticleState, *, replicas: int, perturbation: float, seed: int
) -> list[ParticleState]:
    """``replicas`` copies of ``state``: the first exact, the others with every velocity
    component changed by ``perturbation`` (m/s) times a standard normal number (stream
    ``default_rng([seed, r])`` for replica ``r``)."""
    states = []
    for r in range(replicas):
        s = state.copy()
        if r > 0:
            rng = np.random.default_rng([seed, r])
            s.velocity += perturbation * rng.standard_normal(s.velocity.shape)
        states.append(s)
    return states


def _record(d: dict[str, float], out: dict[str, list[float]]) -> None:
    for name, (key, _, _) in _QUANTITIES.items():
        out[name].append(d[key])


def engine_series(scene: Scene, state: ParticleState, *, steps: int, record_every: int) -> Series:
    """Run a copy of ``state`` in this engine; the quantities at step 0 and every
    ``record_every`` steps up to ``steps``, and the seconds spent in :func:`advance` (compiled
    beforehand on another copy)."""
    advance(state.copy(), scene, n_steps=2)
    s = state.copy()
    out: dict[str, list[float]] = {name: [] for name in _QUANTITIES}
    _record(diagnostics(s, scene), out)
    seconds = 0.0
    for _ in range(steps // record_every):
        t0 = time.perf_counter()
        advance(s, scene, n_steps=record_every)
        seconds += time.perf_counter() - t0
        _record(diagnostics(s, scene), out)
    return Series({k: np.asarray(v) for k, v in out.items()}, seconds)


def frame_state(
    scene: Scene, frame: liggghts.LiggghtsFrame, radius: np.ndarray, density: float
) -> ParticleState:
    """A state of this engine holding one LIGGGHTS frame (positions wrapped into the period
    of a periodic scene: LIGGGHTS wraps them only when it rebuilds its lists), for
    :func:`diagnostics`."""
    position = frame.position.copy()
    if scene.periodic:
        position[:, 2] = np.mod(position[:, 2], scene.length)
    s = new_state(scene, position, frame.velocity.copy(), radius, density)
    s.angular_velocity[:] = frame.angular_velocity
    return s


def liggghts_series(
    scene: Scene,
    state: ParticleState,
    *,
    steps: int,
    record_every: int,
    workdir: str | Path,
    program: str | None = None,
) -> Series:
    """Run ``state`` in LIGGGHTS (:func:`attrition.dem.liggghts.run`); the same quantities as
    :func:`engine_series`, counted by this engine's :func:`diagnostics`, and LIGGGHTS's loop
    time (s)."""
    result = liggghts.run(
        scene, state, steps=steps, dump_every=record_every, workdir=workdir, program=program
    )
    density = liggghts.sphere_density(state)
    out: dict[str, list[float]] = {name: [] for name in _QUANTITIES}
    for frame in result.frames:
        _record(diagnostics(frame_state(scene, frame, state.radius, density), scene), out)
    return Series({k: np.asarray(v) for k, v in out.items()}, result.loop_seconds)


def _cases(study: DemContactSettings) -> dict[str, DemContactSettings]:
    """The contact laws this engine runs: the study's, it with each of LIGGGHTS's choices that
    differ from it, and all of LIGGGHTS's."""
    cases = {"study": study}
    for name in CONTACT_CHOICES:
        value = getattr(liggghts.LIGGGHTS_CONTACT, name)
        if getattr(study, name) != value:
            cases[f"{name}={value}"] = dataclasses.replace(study, **{name: value})
    cases["liggghts_choices"] = _liggghts_choices(study)
    return cases


def _liggghts_choices(study: DemContactSettings) -> DemContactSettings:
    """LIGGGHTS's choices under the study's law (linear or Hertz)."""
    return dataclasses.replace(liggghts.LIGGGHTS_CONTACT, law=study.law, hertz=study.hertz)


def crosscheck(
    scene: Scene,
    state: ParticleState,
    settings: DemCrosscheckSettings,
    *,
    seed: int,
    workdir: str | Path,
    program: str | None = None,
    progress: Callable[[str], None] | None = None,
) -> xr.Dataset:
    """Both engines from ``state`` in ``scene`` (whose ``contact`` is the study's law), each case
    ``settings.replicas`` times; the Dataset of the series and of the comparison at the end."""
    dt = scene.time_step
    record_every = max(round(settings.record_interval / dt), 1)
    steps = round(settings.duration / dt) // record_every * record_every
    states = perturbed_states(
        state, replicas=settings.replicas, perturbation=settings.perturbation, seed=seed
    )
    cases = _cases(scene.contact)
    runs: dict[str, list[Series]] = {}
    for name, contact in cases.items():
        case_scene = dataclasses.replace(scene, contact=contact)
        runs[name] = [
            engine_series(case_scene, s, steps=steps, record_every=record_every) for s in states
        ]
        if progress:
            progress(f"this engine, {name}: {_summary(runs[name])}")
    runs["liggghts"] = [
        liggghts_series(
            scene, s, steps=steps, record_every=record_every,
            workdir=Path(workdir) / f"replica{r}", program=program,
        )
        for r, s in enumerate(states)
    ]  # fmt: skip
    if progress:
        progress(f"LIGGGHTS: {_summary(runs['liggghts'])}")
    times = np.arange(steps // record_every + 1) * record_every * dt
    return _dataset(runs, cases, times, scene, settings)


def _summary(series: list[Series]) -> str:
    v = [s.values["mean_axial_velocity"][-1] for s in series]
    w = [s.values["wall_contacts"][-1] for s in series]
    return (
        f"mean axial velocity at the end {np.mean(v):.4f} +- {np.std(v, ddof=1):.4f} m/s, "
        f"wall contacts {np.mean(w):.1f}, {np.mean([s.seconds for s in series]):.2f} s a run"
    )


def _dataset(
    runs: dict[str, list[Series]],
    cases: dict[str, DemContactSettings],
    times: np.ndarray,
    scene: Scene,
    settings: DemCrosscheckSettings,
) -> xr.Dataset:
    names = list(runs)
    data = {
        name: variable(
            ("case", "replica", "time"),
            np.array([[s.values[name] for s in runs[c]] for c in names], dtype=np.float64),
            units,
            long_name,
        )
        for name, (_, units, long_name) in _QUANTITIES.items()
    }
    v = data["mean_axial_velocity"].values
    wall = data["wall_contacts"].values
    late = times >= 0.5 * times[-1]
    wall_late = wall[:, :, late].mean(axis=2)
    lig = names.index("liggghts")
    ddof = 1 if settings.replicas > 1 else 0
    g_axial = -scene.gravity[2]
    loss = (v[:, :, 0] - v[:, :, -1]) / times[-1] - g_axial
    data.update(
        run_seconds=variable(
            ("case", "replica"),
            np.array([[s.seconds for s in runs[c]] for c in names]),
            "s",
            "run time of the time steps (this engine: advance(); LIGGGHTS: its loop time)",
        ),
        final_axial_velocity=variable(
            "case", v[:, :, -1].mean(axis=1), "m s-1", "final mean axial velocity, replica mean"
        ),
        final_axial_velocity_spread=variable(
            "case",
            v[:, :, -1].std(axis=1, ddof=ddof),
            "m s-1",
            "run-to-run standard deviation of the mean axial velocity at the end",
        ),
        axial_velocity_difference=variable(
            "case",
            v[:, :, -1].mean(axis=1) / v[lig, :, -1].mean() - 1.0,
            "1",
            "relative difference of the final mean axial velocity from LIGGGHTS's",
        ),
        deceleration_beyond_gravity=variable(
            "case",
            loss.mean(axis=1),
            "m s-2",
            "mean axial deceleration beyond gravity over the run (wall friction), replica mean",
        ),
        late_wall_contacts=variable(
            "case",
            wall_late.mean(axis=1),
            "1",
            "wall contacts averaged over the second half of the run, replica mean",
        ),
        late_wall_contacts_spread=variable(
            "case",
            wall_late.std(axis=1, ddof=ddof),
            "1",
            "run-to-run standard deviation of the second half's mean wall contacts",
        ),
        gravity_axial=variable((), g_axial, "m s-2", "gravity along -z (the pipe axis)"),
        final_wall_contacts_spread=variable(
            "case",
            wall[:, :, -1].std(axis=1, ddof=ddof),
            "1",
            "run-to-run standard deviation of the wall contacts at the end",
        ),
    )
    same = names.index("liggghts_choices")
    study = names.index("study")
    data.update(
        axial_velocity_difference_same_choices=variable(
            (),
            data["axial_velocity_difference"].values[same],
            "1",
            "final mean axial velocity, this engine with LIGGGHTS's choices / LIGGGHTS - 1",
        ),
        axial_velocity_difference_study_law=variable(
            (),
            data["axial_velocity_difference"].values[study],
            "1",
            "final mean axial velocity, this engine with the study's law / LIGGGHTS - 1",
        ),
        late_wall_contacts_difference_same_choices=variable(
            (),
            wall_late[same].mean() - wall_late[lig].mean(),
            "1",
            "second-half mean wall contacts, this engine with LIGGGHTS's choices - LIGGGHTS",
        ),
        late_wall_contacts_difference_study_law=variable(
            (),
            wall_late[study].mean() - wall_late[lig].mean(),
            "1",
            "second-half mean wall contacts, this engine with the study's law - LIGGGHTS",
        ),
    )
    laws = [cases[c] if c in cases else cases["liggghts_choices"] for c in names]
    for choice in CONTACT_CHOICES:
        data[f"contact_{choice}"] = text_variable(
            "case", [getattr(law, choice) for law in laws], f"dem.contact.{choice} of the case"
        )
    data["contact_law_of_case"] = text_variable(
        "case", [law.law for law in laws], "dem.contact.law of the case"
    )
    coords = {
        "case": text_variable("case", names, "engine and contact law"),
        "replica": variable("replica", np.arange(settings.replicas), "1", "replica (0: exact)"),
        "time": variable("time", times, "s", "time since the common initial state"),
    }
    ds = xr.Dataset(data, coords=coords)
    model = "hertz" if scene.material is not None else "hooke/stiffness"
    ds.attrs["engines"] = (
        f"case 'liggghts': LIGGGHTS (liggghts program, pair_style gran model {model} "
        "tangential history); every other case: this engine under the case's contact law"
    )
    ds.attrs["contact_law"] = "hertz" if scene.material is not None else "linear"
    ds.attrs["time_step"] = scene.time_step
    if scene.material is not None:
        ds.attrs["material"] = scene.material.name
        ds.attrs["young_modulus"] = scene.material.young_modulus
        ds.attrs["modulus_reduction"] = scene.material.reduction
        ds.attrs["poisson_ratio"] = scene.material.poisson_ratio
    return ds
