"""The bend's pile as a benchmark scene (issue 27, item 2): this engine against LIGGGHTS 3.8.

In the bend (:mod:`attrition.bend.run`) the particles pile up against the wall imposed at the
top of the pipe, and the pile, not the dilute flow of :mod:`attrition.dem.benchmark`, is where
a bend step spends its time (the pair pass about 73 % of it). This module builds that pile
without gas, so that both engines run the same physics, and times the same steps of it in
both:

* **The pile** (:func:`build_pile`). The paper's pipe of ``dem.scene`` (1000 spheres of 2.8 mm,
  the pipe 0.04 m across and 1.0 m long), not periodic, closed at z = L by a flat wall (the
  bend's imposed wall; the bottom stays open, as the bend's inlet), with a body force of
  ``dem.pile.body_force`` along +z in place of gravity, standing in for the gas drag that packs
  the bend's pile. The particles are inserted at rest (random, no overlap) in the
  ``insertion_length`` of pipe below the wall, so that they reach it within a few thousand
  steps, and driven into it for ``settle_time``. The pile is built here rather than taken from
  a bend run: a bend's state needs a developed coupled run (minutes of CFD-DEM) and carries
  gas, fragments and pieces that LIGGGHTS cannot run; this one is built in a few seconds from
  the configuration alone. 50 g (490.5 m/s^2) packs it to about 5.3 contacts per particle
  (5.0 with other particles, 0.3 with the walls), settled within 0.05 s (measured; 1 g gives
  4.6, 10 g 4.9).
* **The same state in both engines** (:func:`pile_start`). LIGGGHTS's data file carries no
  contact history, so the state both engines start from is the settled pile at rest (its
  residual speeds, below 1e-5 m/s, set to zero) without tangential springs (pair and wall
  histories cleared): both rebuild them from zero, and the pile, which loses the friction that
  held part of it, shifts a little. At rest and without tangential springs a contact's force
  is its normal spring alone, so the start's accelerations are those of the springs and the
  body force (:func:`_spring_acceleration`): the forces LIGGGHTS's set-up computes, so that
  both engines' first kicks are the same and their runs agree to round-off at first, and to
  the tolerances of ``tests/dem/test_pile.py`` over a few hundred steps.
* **The contact law**: this engine with LIGGGHTS's choices
  (:data:`attrition.dem.liggghts.LIGGGHTS_CONTACT`) and ``dem.scene``'s linear springs, LIGGGHTS
  with ``hooke/stiffness``; the same time step, skin and walls.
* **Timing** (:func:`pile_benchmark`). ``repeats`` windows of ``timed_steps`` steps per engine,
  each from a copy of the same start, the engines in turn (this engine, LIGGGHTS, this engine,
  ...) so that a change in the machine's load falls on both. This engine: the serial kernels
  (one thread), compiled beforehand, the seconds of :func:`attrition.dem.engine.advance`.
  LIGGGHTS: its "Loop time" (the time steps alone; start-up, reading the data file and the
  step-0 dump excluded, its final dump of 1000 particles included), as
  ``/work/shared/yardstick/run.sh`` and :mod:`attrition.dem.crosscheck` read it. Rates are
  particle-steps per second (particles times steps over seconds), the median of the repeats.
  The split of this engine's step on the pile (:func:`attrition.dem.benchmark.split`) says how
  much of it the pair pass takes, LIGGGHTS's log (its "Pair time") how much of its loop its
  pair style takes.
"""

from __future__ import annotations

import dataclasses
import math
import re
import statistics
import time
from collections.abc import Callable
from pathlib import Path

import numba
import numpy as np
import xarray as xr

from attrition.dem import liggghts
from attrition.dem.benchmark import split
from attrition.dem.crosscheck import frame_state
from attrition.dem.engine import advance, diagnostics
from attrition.dem.scene import Scene, insert_particles, new_state
from attrition.dem.state import ParticleState
from attrition.io.checks import positive
from attrition.io.netcdf import text_variable, variable
from attrition.io.settings import DemPileSettings, DemSceneSettings

__all__ = [
    "ENGINES",
    "EQUATIONS",
    "build_pile",
    "contacts_per_particle",
    "engine_window",
    "liggghts_window",
    "pile_benchmark",
    "pile_scene",
    "pile_start",
]

EQUATIONS = (
    "Eqs. 4-5 (translation and rotation of each particle)",
    "Eqs. 6-9 (linear spring-dashpot contacts with Coulomb sliding), with LIGGGHTS's contact "
    "choices (attrition.dem.liggghts.LIGGGHTS_CONTACT)",
)

ENGINES = ("this_engine", "liggghts")
"""The engines timed, in the order of the result's ``engine`` coordinate."""


def pile_scene(settings: DemSceneSettings, pile: DemPileSettings) -> Scene:
    """The pile's scene: the pipe of ``settings`` (``dem.scene``), not periodic, closed by a top
    wall at z = ``pipe_length``, open at the bottom, the body force ``pile.body_force`` (m/s^2)
    along +z as its gravity, LIGGGHTS's contact choices."""
    positive("body_force", pile.body_force, units="m s-2")
    return Scene.from_settings(
        settings, geometry="pipe", length=settings.pipe_length, periodic=False, top_wall=True,
        gravity=(0.0, 0.0, float(pile.body_force)), contact=liggghts.LIGGGHTS_CONTACT,
    )  # fmt: skip


def contacts_per_particle(state: ParticleState, scene: Scene) -> dict[str, float]:
    """The contacts of a state, per particle: ``contacts`` (pair contacts, each counted for both
    particles, plus wall contacts), ``pair_contacts`` (the coordination number, 2 x touching
    pairs / N) and ``wall_contacts`` (particle-wall contacts / N); and the mean axial velocity
    ``mean_axial_velocity`` (m/s, mass-weighted). Counted from positions
    (:func:`attrition.dem.engine.diagnostics`), the same way for either engine's state."""
    d = diagnostics(state, scene)
    n = state.n_particles
    pair = 2.0 * d["pair_contacts"] / n
    wall = d["wall_contacts"] / n
    return {
        "contacts": pair + wall,
        "pair_contacts": pair,
        "wall_contacts": wall,
        "mean_axial_velocity": d["solids_velocity_z"],
    }


def _spring_acceleration(state: ParticleState, scene: Scene) -> np.ndarray:
    """Acceleration (m/s^2, (N, 3)) of each particle under gravity (the scene's body force) and
    the normal springs ``k_n delta`` of its contacts alone (pairs of the Verlet list and walls):
    the whole force on a state at rest without tangential springs, where every dashpot and
    tangential force is zero. Linear springs and a non-periodic pipe only (the pile's scene)."""
    if scene.is_hertz or scene.periodic or scene.geometry != "pipe":
        raise ValueError("the spring acceleration is written for the pile's linear, walled pipe")
    kn = scene.stiffness_normal
    pos, r = state.position, state.radius
    force = np.zeros_like(pos)
    nl = state.neighbours
    i = np.repeat(np.arange(state.n_particles), np.diff(nl.offsets))
    j = nl.index
    gap = pos[i] - pos[j]
    distance = np.sqrt(np.einsum("ij,ij->i", gap, gap))
    delta = r[i] + r[j] - distance
    touching = delta > 0.0
    f = (kn * delta[touching] / distance[touching])[:, None] * gap[touching]
    np.add.at(force, i[touching], f)
    np.add.at(force, j[touching], -f)
    rho = np.hypot(pos[:, 0], pos[:, 1])
    delta = rho + r - scene.half_width()
    on = delta > 0.0
    force[on, :2] -= (kn * delta[on] / rho[on])[:, None] * pos[on, :2]
    if scene.top_wall:
        delta = pos[:, 2] + r - scene.length
        force[:, 2] -= kn * np.maximum(delta, 0.0)
    if scene.bottom_wall:
        delta = r - pos[:, 2]
        force[:, 2] += kn * np.maximum(delta, 0.0)
    return force / state.mass[:, None] + np.asarray(scene.gravity, dtype=np.float64)


def pile_start(state: ParticleState, scene: Scene) -> ParticleState:
    """A copy of ``state`` at rest and without tangential springs, as LIGGGHTS reads it from its
    data file: velocities and angular velocities zero, pair and wall histories and contact
    flags cleared (every contact starts afresh in both engines), and the accelerations those of
    the normal springs and gravity alone (:func:`_spring_acceleration`), the forces LIGGGHTS's
    set-up computes for it, so that both engines' first kicks are the same."""
    start = state.copy()
    nl = start.neighbours
    for array in (
        start.velocity, start.angular_velocity, start.angular_acceleration,
        start.angular_acceleration_prev, nl.pair_history, nl.pair_touch, start.wall_history,
        start.wall_touch,
    ):  # fmt: skip
        if array is not None:
            array[...] = 0
    start.acceleration[:] = _spring_acceleration(start, scene)
    start.acceleration_prev[:] = start.acceleration
    return start


def build_pile(
    settings: DemSceneSettings, pile: DemPileSettings
) -> tuple[Scene, ParticleState, dict[str, float]]:
    """The pile's scene (:func:`pile_scene`), the pile (module docstring) as :func:`pile_start`
    leaves it, and the build's figures: ``build_seconds`` (s, insertion, compilation or cache
    load and settling) and ``settle_steps``.

    Raises ValueError where the particles do not fit in ``insertion_length``, and
    :class:`attrition.dem.engine.SimulationError` where they arrive so fast that an overlap
    passes ``dem.scene.overlap_limit`` (a body force too strong for the springs)."""
    start = time.perf_counter()
    positive("insertion_length", pile.insertion_length, units="m")
    positive("settle_time", pile.settle_time, units="s")
    if pile.insertion_length > settings.pipe_length:
        raise ValueError(
            f"insertion_length = {pile.insertion_length!r} m is longer than the pipe "
            f"({settings.pipe_length!r} m)"
        )
    scene = pile_scene(settings, pile)
    top = dataclasses.replace(scene, length=pile.insertion_length)
    inserted = insert_particles(
        top, n_particles=settings.n_particles, diameter=settings.diameter,
        density=settings.density, seed=settings.seed,
    )  # fmt: skip
    position = inserted.position.copy()
    position[:, 2] += settings.pipe_length - pile.insertion_length
    state = new_state(scene, position, np.zeros_like(position), inserted.radius, settings.density)
    steps = max(1, round(pile.settle_time / scene.time_step))
    advance(state, scene, n_steps=steps)
    figures = {"build_seconds": time.perf_counter() - start, "settle_steps": float(steps)}
    return scene, pile_start(state, scene), figures


def engine_window(scene: Scene, start: ParticleState, *, steps: int) -> tuple[float, ParticleState]:
    """Seconds of ``steps`` steps of this engine's serial kernels (one thread) from a copy of
    ``start`` (compiled beforehand on another copy), and the state at the end."""
    numba.set_num_threads(1)
    advance(start.copy(), scene, n_steps=2)
    state = start.copy()
    t0 = time.perf_counter()
    advance(state, scene, n_steps=steps)
    return time.perf_counter() - t0, state


def liggghts_window(
    scene: Scene, start: ParticleState, *, steps: int, workdir: str | Path,
    program: str | None = None,
) -> tuple[liggghts.LiggghtsRun, ParticleState]:  # fmt: skip
    """LIGGGHTS's run of ``steps`` steps from ``start`` in ``workdir``
    (:func:`attrition.dem.liggghts.run`; its "Loop time" is ``loop_seconds``) and its state at
    the end, as a state of this engine (:func:`attrition.dem.crosscheck.frame_state`)."""
    result = liggghts.run(
        scene, start, steps=steps, dump_every=steps, workdir=workdir, program=program
    )
    density = liggghts.sphere_density(start)
    return result, frame_state(scene, result.frames[-1], start.radius, density)


_PAIR_TIME = re.compile(r"^Pair\s+time \(%\) = \S+ \(([0-9.eE+-]+)\)", re.MULTILINE)


def _pair_fraction(log: str) -> float:
    """The fraction of LIGGGHTS's loop time in its pair style (its log's "Pair time (%)"), or
    NaN where the log has none."""
    found = _PAIR_TIME.search(log)
    return float(found.group(1)) / 100.0 if found else math.nan


def _version(log: str) -> str:
    """The first line of a LIGGGHTS log (its version), or ''."""
    lines = log.strip().splitlines()
    return lines[0].strip() if lines else ""


def pile_benchmark(
    settings: DemSceneSettings,
    pile: DemPileSettings,
    *,
    workdir: str | Path,
    program: str | None = None,
    progress: Callable[[str], None] | None = None,
) -> xr.Dataset:
    """Build the pile and time ``pile.repeats`` windows of ``pile.timed_steps`` steps of it in
    each engine, in turn, from the same start (module docstring); the Dataset of the rates,
    their medians and ratio, the contacts per particle and mean axial velocity of the start and
    of each engine's end, and the split of this engine's step on the pile.

    Raises FileNotFoundError without a ``liggghts`` program."""
    program = program or liggghts.executable()
    if program is None:
        raise FileNotFoundError(
            "liggghts is not on PATH: the pile benchmark times LIGGGHTS beside this engine; "
            "install it with scripts/install_liggghts.sh (as root; Debian's liggghts package)"
        )
    if pile.timed_steps < 1 or pile.repeats < 1:
        raise ValueError(
            f"timed_steps and repeats must be >= 1, got {pile.timed_steps!r}, {pile.repeats!r}"
        )
    say = progress or (lambda line: None)
    scene, start, built = build_pile(settings, pile)
    n = start.n_particles
    steps = pile.timed_steps
    at_start = contacts_per_particle(start, scene)
    say(
        f"pile of {n} particles built in {built['build_seconds']:.1f} s: "
        f"{at_start['contacts']:.3f} contacts per particle ({at_start['pair_contacts']:.3f} "
        f"with particles, {at_start['wall_contacts']:.3f} with walls)"
    )
    seconds: dict[str, list[float]] = {name: [] for name in ENGINES}
    pair_fractions = []
    ends: dict[str, ParticleState] = {}
    log = ""
    for r in range(pile.repeats):
        seconds["this_engine"].append((t := engine_window(scene, start, steps=steps))[0])
        ends["this_engine"] = t[1]
        run, ends["liggghts"] = liggghts_window(
            scene, start, steps=steps, workdir=Path(workdir) / f"repeat{r}", program=program
        )
        seconds["liggghts"].append(run.loop_seconds)
        pair_fractions.append(_pair_fraction(run.log))
        log = log or run.log
        say(
            f"repeat {r}: this engine {n * steps / seconds['this_engine'][-1]:.3g}, LIGGGHTS "
            f"{n * steps / run.loop_seconds:.3g} particle-steps/s"
        )
    parts = split(scene, start, steps=steps)
    at_end = {name: contacts_per_particle(ends[name], scene) for name in ENGINES}
    ds = _dataset(seconds, at_start, at_end, parts, n=n, steps=steps)
    ds["liggghts_pair_fraction"] = variable(
        (), statistics.median(pair_fractions), "1",
        "fraction of LIGGGHTS's loop time in its pair style (its log's Pair time), median",
    )  # fmt: skip
    ds.attrs.update(
        liggghts_version=_version(log),
        time_step=scene.time_step,
        body_force=float(pile.body_force),
        insertion_length=float(pile.insertion_length),
        settle_time=float(pile.settle_time),
        settle_steps=int(built["settle_steps"]),
        timed_steps=steps,
        repeats=pile.repeats,
        contact_law=(
            "linear springs of dem.scene with LIGGGHTS's contact choices "
            "(attrition.dem.liggghts.LIGGGHTS_CONTACT); LIGGGHTS: pair_style gran model "
            "hooke/stiffness tangential history, absolute damping"
        ),
        timing=(
            "each engine times `repeats` windows of `timed_steps` steps from the same pile, the "
            "engines in turn; this engine: serial kernels (one thread), seconds of advance() "
            "after compilation; LIGGGHTS: its Loop time (one process); rates are particle-steps "
            "per second, median over the repeats"
        ),
    )
    say(
        f"median: this engine {float(ds.median_loop_rate[0]):.3g}, LIGGGHTS "
        f"{float(ds.median_loop_rate[1]):.3g} particle-steps/s, ratio "
        f"{float(ds.rate_ratio):.3f}; contacts per particle at the end "
        f"{at_end['this_engine']['contacts']:.3f} and {at_end['liggghts']['contacts']:.3f}; "
        f"pair pass {float(ds.split_pairs_fraction):.0%} of this engine's step, "
        f"{float(ds.liggghts_pair_fraction):.0%} of LIGGGHTS's"
    )
    return ds


_CONTACTS = {
    "contacts": ("1", "contacts per particle (2 x touching pairs + wall contacts) / N"),
    "pair_contacts": ("1", "coordination number, 2 x touching pairs / N"),
    "wall_contacts": ("1", "particle-wall contacts per particle"),
    "mean_axial_velocity": ("m s-1", "mean axial (z) velocity, mass-weighted"),
}
_SPLIT = ("neighbours", "pairs", "walls", "integration", "other")


def _dataset(
    seconds: dict[str, list[float]],
    at_start: dict[str, float],
    at_end: dict[str, dict[str, float]],
    parts: dict[str, float],
    *,
    n: int,
    steps: int,
) -> xr.Dataset:
    loop = np.array([seconds[name] for name in ENGINES])
    rate = n * steps / loop
    median = np.array([statistics.median(row) for row in rate])
    data = {
        "loop_seconds": variable(
            ("engine", "repeat"), loop, "s",
            "seconds of the timed window (this engine: advance(), one thread; LIGGGHTS: its "
            "Loop time)",
        ),
        "loop_rate": variable(
            ("engine", "repeat"), rate, "1/s", "particle-steps per second of the timed window"
        ),
        "median_loop_rate": variable(
            "engine", median, "1/s", "particle-steps per second, median over the repeats"
        ),
        "rate_ratio": variable(
            (), median[0] / median[1], "1",
            "this engine's median particle-steps per second over LIGGGHTS's",
        ),
    }  # fmt: skip
    for name, (units, long_name) in _CONTACTS.items():
        data[f"start_{name}"] = variable((), at_start[name], units, f"{long_name}, the start")
        data[f"end_{name}"] = variable(
            "engine",
            [at_end[e][name] for e in ENGINES],
            units,
            f"{long_name}, end of each engine's timed window",
        )
    step = sum(parts.values())
    for name in _SPLIT:
        data[f"split_{name}"] = variable(
            (), parts[name], "s",
            f"seconds per step in {name} (this engine's serial kernels on the pile, cycle "
            "counters compiled in)",
        )  # fmt: skip
    data["split_pairs_fraction"] = variable(
        (), parts["pairs"] / step, "1", "fraction of this engine's step in the pair pass"
    )
    coords = {
        "engine": text_variable("engine", list(ENGINES), "DEM engine timed"),
        "repeat": variable("repeat", np.arange(loop.shape[1]), "1", "timed window"),
    }
    ds = xr.Dataset(data, coords=coords)
    ds.attrs["n_particles"] = n
    return ds
