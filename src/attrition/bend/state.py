"""The bend run as an explicit state and the small steps that advance it (Eqs. 19-20 applied).

:class:`BendRun` holds everything a bend run carries from one chunk to the next: the coupled
state and scene, the fines tally, the impact histograms, the pieces growing to their size, the
recorded rows, the DEM time steps used and the counters. Each step function takes it and changes
it in place, and each can be called alone on a hand-made run:

* :func:`advance_chunk` advances the coupled state one chunk (``chunk`` DEM steps), growing
  inserted pieces on the way;
* :func:`take_impacts` empties the engine's impact log into the histograms;
* :func:`apply_impacts` applies the counted impacts at or above the chipping speed to the tally
  (Eq. 19 chips shrink a particle in place, Eq. 20 fragmentations destroy it) and places the
  pieces that enter the flow;
* :func:`remove_lost` takes out the destroyed particles and those that left through the inlet;
* :func:`insert_pieces` adds the placed pieces as DEM particles (and shortens the time step for
  the lightest);
* :func:`record_row` appends one row of the time series, :func:`record_snapshot` one snapshot
  of every particle.

:func:`bend_chunk` is one chunk of all of these, as :func:`attrition.bend.run.run_bend_state`
drives them. The module docstring of :mod:`attrition.bend.run` says what the bend does.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Final

import numpy as np

from attrition.bend import breakage, pieces
from attrition.bend.fragments import FinesTally
from attrition.conveying import cfd_dem
from attrition.dem import engine
from attrition.dem.scene import Scene, accepted_time_step, time_step_limit
from attrition.io.settings import BendSettings

__all__ = [
    "CHIPPED",
    "GROWTH_STEPS",
    "INTACT",
    "PIECE",
    "SERIES",
    "TARGET_NAMES",
    "BendRun",
    "ImpactRecord",
    "advance_chunk",
    "apply_impacts",
    "bend_chunk",
    "counted_targets",
    "insert_pieces",
    "near_wall_temperature",
    "record_row",
    "record_snapshot",
    "remove_lost",
    "start_run",
    "take_impacts",
    "whole_intervals",
]

#: what an impact struck, by the code of :class:`attrition.dem.engine.ImpactLog`
TARGET_NAMES: Final = ("pipe", "bottom", "top", "particle")

#: increments in which an inserted piece grows to its size over ``growth_time``
GROWTH_STEPS: Final = 25

#: the recorded time series: name -> (units, long_name)
SERIES: Final = {
    "time": ("s", "time since the wall was imposed"),
    "particles": ("1", "particles in the flow"),
    "particles_near_wall": ("1", "particles with their centre within near_wall_distance of it"),
    "near_wall_granular_temperature": (
        "m2 s-2",
        "granular temperature <|v - <v>|^2>/3 of the particles near the wall",
    ),
    "near_wall_velocity": ("m s-1", "mean axial velocity of the particles near the wall"),
    "solids_velocity": ("m s-1", "mass-weighted mean axial particle velocity"),
    "impacts_counted": ("1", "counted impacts since the previous record"),
    "impacts_above_chipping": (
        "1",
        "counted impacts at or above the chipping speed since the previous record",
    ),
    "particle_mass": ("kg", "mass of the particles in the flow"),
}


def counted_targets(impacts: str) -> tuple[int, ...]:
    """Codes of what an impact strikes (:data:`TARGET_NAMES`) whose impacts count, for the
    ``bend.impacts`` choice."""
    return {"walls": (0, 1, 2), "top_wall": (2,), "walls_and_particles": (0, 1, 2, 3)}[impacts]


def ghadiri(settings: BendSettings) -> breakage.GhadiriParameters:
    """The breakage thresholds and coefficient of ``settings.ghadiri``."""
    return breakage.GhadiriParameters(
        chipping_speed=settings.ghadiri.chipping_speed,
        fragmentation_speed=settings.ghadiri.fragmentation_speed,
        coefficient=settings.ghadiri.coefficient,
    )


def near_wall_temperature(
    position: np.ndarray, velocity: np.ndarray, mass: np.ndarray, length: float, distance: float
) -> tuple[float, int, float]:
    """Granular temperature <|v - <v>|^2>/3 (m^2/s^2, mass-weighted) of the particles whose centre
    lies within ``distance`` (m) of the wall at z = ``length``; their number and mean axial
    velocity (m/s). NaN where there are fewer than two."""
    near = position[:, 2] > length - distance
    n = int(np.count_nonzero(near))
    if n < 2:
        return math.nan, n, math.nan if n == 0 else float(velocity[near, 2][0])
    m = mass[near]
    v = velocity[near]
    mean = m @ v / m.sum()
    fluct = v - mean
    return float(m @ np.einsum("ij,ij->i", fluct, fluct) / (3.0 * m.sum())), n, float(mean[2])


def whole_intervals(seconds: float, scene: cfd_dem.CoupledScene) -> int:
    """DEM steps nearest ``seconds`` (s) that make a whole number (at least one) of coupling
    intervals (single steps without gas)."""
    unit = scene.interval if scene.gas is not None else 1
    return unit * max(1, round(seconds / (unit * scene.particles.time_step)))


class ImpactRecord:
    """Histograms of the logged impact speeds (m/s) per target (pipe, bottom, top, particle)."""

    def __init__(self, settings: BendSettings):
        self.edges = np.linspace(0.0, settings.histogram.speed_max, settings.histogram.bins + 1)
        self.bins = settings.histogram.bins
        self.chipping_speed = settings.ghadiri.chipping_speed
        n = len(TARGET_NAMES)
        self.histogram = np.zeros((n, self.bins + 1), np.int64)  # last bin: above speed_max
        self.speed_max = np.zeros(n)
        self.speed_sum = np.zeros(n)
        self.above = np.zeros(n, np.int64)
        self.ignored_on_pieces = 0

    def add(self, got: dict[str, np.ndarray]) -> None:
        for target in range(len(TARGET_NAMES)):
            speeds = got["speed"][got["wall"] == target]
            if not speeds.size:
                continue
            index = np.minimum(np.searchsorted(self.edges, speeds, side="right") - 1, self.bins)
            self.histogram[target] += np.bincount(index, minlength=self.bins + 1)
            self.speed_max[target] = max(self.speed_max[target], float(speeds.max()))
            self.speed_sum[target] += float(speeds.sum())
            self.above[target] += int(np.count_nonzero(speeds >= self.chipping_speed))


@dataclass
class BendRun:
    """The state of a bend run between chunks (SI units).

    ``state``/``scene``: the coupled state and the bend scene (its DEM time step shortens when
    light pieces enter); ``density`` (kg/m^3) of the particles; ``tally``: the fines tally, which
    numbers the original particles 0..N-1 in the order of their ids (``sorted_identity``);
    ``t0``: the time (s) the wall was imposed; ``reference_mass`` (kg): the lightest original
    particle; ``chunk``: DEM steps per chunk, ``chunk_seconds`` its length at the first step;
    ``time_steps``: the DEM time steps used, in order; ``rows``: the recorded series
    (:data:`SERIES`); ``snapshots``: every particle in the flow at the snapshot times
    (:func:`record_snapshot`); the counters since the previous row (``hot``: counted impacts at
    or above the chipping speed, ``counted``: all counted impacts) and since the start.
    """

    state: cfd_dem.CoupledState
    scene: cfd_dem.CoupledScene
    settings: BendSettings
    density: float
    tally: FinesTally
    sorted_identity: np.ndarray
    t0: float
    reference_mass: float
    chunk: int
    chunk_seconds: float
    impacts: ImpactRecord
    growing: pieces.GrowingPieces
    log: engine.ImpactLog
    targets: tuple[int, ...]
    time_steps: list[float]
    rows: dict[str, list[float]] = field(default_factory=lambda: {k: [] for k in SERIES})
    snapshots: list[dict[str, np.ndarray | float]] = field(default_factory=list)
    hot: int = 0
    counted: int = 0
    left_inlet: int = 0
    left_inlet_mass: float = 0.0
    inserted: int = 0
    inserted_mass: float = 0.0
    smallest_inserted: float = math.inf
    largest_overlap: np.ndarray = field(default_factory=lambda: np.zeros(1))

    @property
    def dem_scene(self) -> Scene:
        """The DEM part of the bend scene (at the current time step)."""
        return self.scene.particles

    def tally_index(self) -> tuple[np.ndarray, np.ndarray]:
        """Each current particle's row in the tally, and whether it is an original particle."""
        ids = self.state.particles.ids
        identity = self.sorted_identity
        row = np.minimum(np.searchsorted(identity, ids), identity.size - 1)
        return row, identity[row] == ids


def start_run(
    state: cfd_dem.CoupledState,
    scene: cfd_dem.CoupledScene,
    settings: BendSettings,
    *,
    density: float,
) -> BendRun:
    """A bend run at its start, from a ``state`` already on the bend ``scene`` (wall imposed)."""
    dt = scene.particles.time_step
    chunk = whole_intervals(settings.chunk_interval, scene)
    order = np.argsort(state.particles.ids, kind="stable")
    return BendRun(
        state=state,
        scene=scene,
        settings=settings,
        density=density,
        tally=FinesTally(2.0 * state.particles.radius[order], density, ghadiri(settings)),
        sorted_identity=state.particles.ids[order],
        t0=float(state.particles.time),
        reference_mass=float(state.particles.mass.min()),
        chunk=chunk,
        chunk_seconds=chunk * dt,
        impacts=ImpactRecord(settings),
        growing=pieces.GrowingPieces(settings.pieces.growth_time),
        log=engine.ImpactLog(pairs=settings.impacts == "walls_and_particles"),
        targets=counted_targets(settings.impacts),
        time_steps=[dt],
    )


def record_row(run: BendRun) -> None:
    """Append one row of the series at the current time, and restart the impact counters."""
    p = run.state.particles
    temp, n_near, v_near = near_wall_temperature(
        p.position, p.velocity, p.mass, run.dem_scene.length, run.settings.near_wall_distance
    )
    rows = run.rows
    rows["time"].append(float(p.time) - run.t0)
    rows["particles"].append(p.n_particles)
    rows["particles_near_wall"].append(n_near)
    rows["near_wall_granular_temperature"].append(temp)
    rows["near_wall_velocity"].append(v_near)
    rows["solids_velocity"].append(
        float(p.mass @ p.velocity[:, 2] / p.mass.sum()) if p.n_particles else math.nan
    )
    rows["impacts_counted"].append(run.counted)
    rows["impacts_above_chipping"].append(run.hot)
    rows["particle_mass"].append(float(p.mass.sum()))
    run.hot = run.counted = 0


INTACT, CHIPPED, PIECE = 0, 1, 2
"""Values of a snapshot's ``attrited`` flag: an original particle that has lost no mass, an
original particle that has chipped (it has lost mass and is still in the flow; one that
fragmented is gone), a chip or fragment that entered the flow as a particle."""


def record_snapshot(run: BendRun) -> None:
    """Append a snapshot of every particle in the flow at the current time (s since the wall):
    ids, position (m), velocity (m/s), diameter (m) and the ``attrited`` flag
    (:data:`INTACT`, :data:`CHIPPED`, :data:`PIECE`)."""
    p = run.state.particles
    tally = run.tally
    if p.n_particles:
        row, original = run.tally_index()
        chipped = original & (tally.diameter[row] < tally.initial_diameter[row])
        flag = np.where(original, np.where(chipped, CHIPPED, INTACT), PIECE).astype(np.int8)
    else:
        flag = np.zeros(0, np.int8)
    run.snapshots.append(
        {
            "time": float(p.time) - run.t0,
            "ids": np.array(p.ids, dtype=np.int64),
            "position": np.array(p.position, dtype=float),
            "velocity": np.array(p.velocity, dtype=float),
            "diameter": 2.0 * np.array(p.radius, dtype=float),
            "attrited": flag,
        }
    )


def _advance(run: BendRun, n_steps: int) -> None:
    try:
        run.state = cfd_dem.advance(
            run.state, run.scene, n_steps=n_steps, impacts=run.log,
            largest_overlap=run.largest_overlap,
        )  # fmt: skip
    except engine.SimulationError as err:
        if not run.inserted:
            raise
        hint = pieces.overrun_hint(
            run.dem_scene, run.reference_mass, run.smallest_inserted, run.density
        )
        raise engine.SimulationError(f"{err}; {hint}", err.state, None) from err


def advance_chunk(run: BendRun) -> None:
    """Advance ``run.chunk`` DEM steps; pieces still growing grow in :data:`GROWTH_STEPS`
    increments (whole gas steps), not once a chunk."""
    if not run.growing.active:
        _advance(run, run.chunk)
        return
    every = whole_intervals(run.settings.pieces.growth_time / GROWTH_STEPS, run.scene)
    done = 0
    while done < run.chunk:
        n = min(every, run.chunk - done)
        _advance(run, n)
        done += n
        if run.growing.active:
            run.growing.grow(run.state.particles, run.dem_scene, float(run.state.particles.time))


def take_impacts(run: BendRun) -> dict[str, np.ndarray]:
    """The impacts logged since the last call (the log emptied), added to the histograms."""
    got = run.log.arrays()
    run.log.clear()
    run.impacts.add(got)
    return got


def _struck(got: dict[str, np.ndarray], hot: np.ndarray):
    """The impacts of the ``hot`` log entries, one per particle struck, in time order: particle,
    what it struck (the partner's index, or -1), time, speed and target code. A pair entry gives
    two impacts, one on each particle."""
    pair = hot & (got["wall"] == engine.PARTICLE)
    struck = np.concatenate([got["particle"][hot], got["partner"][pair]])
    other = np.concatenate([got["partner"][hot], got["particle"][pair]])
    when = np.concatenate([got["time"][hot], got["time"][pair]])
    speed = np.concatenate([got["speed"][hot], got["speed"][pair]])
    target = np.concatenate([got["wall"][hot], got["wall"][pair]]).astype(np.int64)
    order = np.argsort(when, kind="stable")
    return struck[order], other[order], when[order], speed[order], target[order]


def apply_impacts(
    run: BendRun, got: dict[str, np.ndarray]
) -> tuple[np.ndarray | None, pieces.NewPieces | None]:
    """Apply the counted impacts of ``got`` at or above the chipping speed (Eqs. 19-20).

    Chipped particles shrink in place (their mass kept with the chip in the tally); returns
    (which particles to keep, or None if none was destroyed; the pieces placed to enter the flow,
    or None). Impacts on inserted pieces are counted as ignored: pieces do not break again.
    """
    settings = run.settings
    counted = np.isin(got["wall"], run.targets)
    hot = counted & (got["speed"] >= settings.ghadiri.chipping_speed)
    run.hot += int(np.count_nonzero(hot))
    run.counted += int(np.count_nonzero(counted))
    if not hot.any():
        return None, None
    tally = run.tally
    # a pair impact strikes both particles at their relative approach speed
    struck, other, when, speed, target = _struck(got, hot)
    row, original = run.tally_index()
    applies = original[struck]
    run.impacts.ignored_on_pieces += int(np.count_nonzero(~applies))
    struck, other, when, speed, target = (a[applies] for a in (struck, other, when, speed, target))
    before = len(tally.time)
    destroyed = tally.apply(when - run.t0, row[struck], speed)
    hit = np.unique(struck)
    alive = original[hit] & tally.alive[row[hit]]
    if alive.any():
        engine.set_radius(
            run.state.particles,
            run.dem_scene,
            hit[alive],
            0.5 * tally.diameter[row[hit[alive]]],
            run.density,
        )
    new_pieces = None
    if settings.fragments == "particles" and len(tally.time) > before:
        new_pieces = pieces.place_pieces(
            tally, before, run.state.particles, struck, other, target, row,
            settings.pieces.min_diameter, run.dem_scene, run.density,
        )  # fmt: skip
    keep = (~original | tally.alive[row]) if destroyed.size else None
    return keep, new_pieces


def remove_lost(run: BendRun, keep: np.ndarray | None) -> None:
    """Take out the particles not in ``keep`` (None: all kept) and those more than one diameter
    below the inlet (counted, their mass kept as intact)."""
    particles = run.state.particles
    below = particles.position[:, 2] < -2.0 * particles.radius
    if below.any():
        keep = (~below) if keep is None else (keep & ~below)
        run.left_inlet += int(np.count_nonzero(below))
        run.left_inlet_mass += float(particles.mass[below].sum())
    if keep is not None and not keep.all():
        state = run.state
        remaining = engine.remove_particles(state.particles, keep)
        run.growing.keep(state.particles.ids[keep])
        run.state = cfd_dem.CoupledState(remaining, state.gas, state.drag[keep], state.gas_info)


def _rescaled_scene(
    scene: cfd_dem.CoupledScene, reference_mass: float, smallest_mass: float, time_step: float
) -> cfd_dem.CoupledScene:
    """The bend scene at the DEM time step for the lightest piece (``pieces.time_step_for_mass``,
    from the run's first ``time_step``), the gas step kept."""
    gas_dt = scene.gas_time_step if scene.gas is not None else None
    return _at_step(
        scene, pieces.time_step_for_mass(time_step, reference_mass, smallest_mass, gas_dt)
    )


def _at_step(scene: cfd_dem.CoupledScene, dt: float) -> cfd_dem.CoupledScene:
    """``scene`` at DEM time step ``dt`` (s, a whole fraction of its gas step), the gas step
    kept."""
    interval = round(scene.gas_time_step / dt) if scene.gas is not None else 1
    return cfd_dem.CoupledScene(
        dataclasses.replace(scene.particles, time_step=dt), scene.gas, interval
    )


def insert_pieces(run: BendRun, new_pieces: pieces.NewPieces | None) -> None:
    """Add the placed pieces (None or none: nothing) as DEM particles at their start size,
    growing; renew the drag; shorten the DEM time step for the lightest piece so far."""
    if new_pieces is None or not new_pieces.count:
        return
    state = run.state
    particles = engine.add_particles(
        state.particles,
        run.dem_scene,
        position=new_pieces.position,
        velocity=new_pieces.velocity,
        radius=new_pieces.start_radius,
        mass=new_pieces.mass,
    )
    run.growing.add(
        particles.ids[-new_pieces.count :],
        new_pieces.start_radius,
        new_pieces.final_radius,
        float(particles.time),
    )
    run.inserted += new_pieces.count
    run.inserted_mass += float(new_pieces.mass.sum())
    smallest = float(new_pieces.mass.min())
    drag = cfd_dem.fresh_drag(run.scene, state.gas, particles)
    run.state = cfd_dem.CoupledState(particles, state.gas, drag, state.gas_info)
    if smallest < run.smallest_inserted:
        run.smallest_inserted = smallest
        run.scene = _rescaled_scene(run.scene, run.reference_mass, smallest, run.time_steps[0])
        run.chunk = whole_intervals(run.chunk_seconds, run.scene)
        if run.dem_scene.time_step != run.time_steps[-1]:
            run.time_steps.append(run.dem_scene.time_step)


def keep_within_guard(run: BendRun) -> None:
    """Shorten the DEM time step, whole gas steps kept, where the lightest particle has become
    too light for it: chipped mothers shrink and pieces enter, and the guard's limit
    (:func:`attrition.dem.scene.time_step_limit`) falls with the mass as sqrt(m). The step is
    then the largest whole fraction of the gas step within the limit; where the step still
    passes, nothing changes: so in every bend of the study and the sweep at e >= 0.3, whose
    mothers keep at least 0.60, 0.52, 0.47 and 0.40 of their mass at e = 0.3, 0.4, 0.6 and 0.9
    where the limit at 1e-5 s allows down to 0.45, 0.28, 0.17 and 0.18."""
    particles = run.state.particles
    n = particles.n_particles
    if n == 0:
        return
    scene = run.dem_scene
    _, limit = time_step_limit(
        scene, float(particles.mass.min()), pairs=n > 1, radius_min=float(particles.radius.min())
    )
    if scene.time_step <= limit:
        return
    if run.scene.gas is not None:
        dt = accepted_time_step(run.scene.gas_time_step, limit, unit_steps=1)
    else:
        dt = accepted_time_step(scene.time_step, limit)
    run.scene = _at_step(run.scene, dt)
    run.chunk = whole_intervals(run.chunk_seconds, run.scene)
    run.time_steps.append(dt)


def bend_chunk(run: BendRun) -> None:
    """One chunk: advance, then apply its impacts, remove the lost particles, insert pieces,
    and shorten the time step if the lightest particle needs it (:func:`keep_within_guard`)."""
    advance_chunk(run)
    keep, new_pieces = apply_impacts(run, take_impacts(run))
    remove_lost(run, keep)
    insert_pieces(run, new_pieces)
    keep_within_guard(run)
