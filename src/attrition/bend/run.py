"""The bend experiment of Lim & Wang (2005): attrition at a wall imposed on developed flow.

After 5 s of periodic conveying (:mod:`attrition.conveying`) "a sharp bend in the system was then
simulated by the imposition of a wall at the upper end of the vertical pipe". Here:

* **The wall.** The particle scene becomes non-periodic with a solid wall at z = L (the axial
  wrap stops there, so the periodic images vanish and the neighbour list is rebuilt). Particles
  that straddled the seam at the moment of imposition (z > L - r) are moved to z - L, their
  periodic image just below the inlet, so no particle starts inside the wall and every contact
  across the old seam keeps its geometry. The inlet (z = 0) stays open: a particle that falls
  more than one diameter below it has left the bend section and is taken out (counted, its mass
  kept as intact). **The gas stays periodic**: the wall stops particles only, not the gas (the
  paper's "imposition of a wall" for particles), so the gas keeps driving the particles into it.
* **Impacts** (Eqs. 19-20, :mod:`attrition.breakage`). The engine logs every contact at its first
  step with its normal approach speed (:class:`attrition.dem.engine.ImpactLog`); which contacts
  count is ``BendSettings.impacts``: ``"walls"`` (every particle-wall impact: the imposed top wall
  and the pipe's cylinder, the default, as in the paper's "collision and attrition at the wall"),
  ``"top_wall"`` (the imposed wall only) or ``"walls_and_particles"`` (particle-particle impacts
  too: each strikes both particles at their relative normal approach speed,
  :data:`PAIR_IMPACT_SPEED`). Nothing happens below ``chipping_speed`` (4 m/s), one chip of the
  Eq. 19 size leaves the particle up to ``fragmentation_speed`` (13 m/s), above it the particle
  fragments into pieces of the Eq. 20 size (:class:`attrition.fragments.FinesTally`).
* **Fragments.** A chipped particle shrinks in place (:func:`attrition.dem.engine.set_radius`,
  mass conserved with its chip), a fragmented one is removed
  (:func:`attrition.dem.engine.remove_particles`, the held drag sliced with it). The pieces are
  either fines, tallied and removed from the flow (``fragments = "fines"``, the default), or
  (``"particles"``) those at least ``min_piece_diameter`` across enter the flow as DEM particles
  of their own size and mass (:mod:`attrition.pieces`: they start small where they overlap
  nothing and grow to their size over ``growth_time``; smaller pieces stay fines). The DEM time
  step then follows the lightest piece (:func:`attrition.pieces.time_step_for_mass`: the ratio
  of contact time to time step of the developed run is kept), and the gas drag is renewed for
  every particle when pieces enter. Pieces collide but do not break again: W' counts mass lost
  by the original particles only.
* **Chunks.** The run advances ``chunk_interval`` s at a time (a whole number of gas steps) and
  applies the impacts of each chunk at its end: an impact changes the particle from the next
  chunk on, and the drag held on a chipped particle is renewed at the next gas step.

The result records W'(t) (:data:`attrition.fragments.ATTRITED_FRACTION_DEFINITION`), the number of
pieces and of chipping and fragmentation events, histograms of the impact speeds per target
(pipe, bottom and top walls, particles), the impact rate above the chipping speed, and the
granular temperature of the particles within ``near_wall_distance`` of the wall, on a time grid
starting at the imposition of the wall (t = 0), and each particle's size and speed at the end.
"""

from __future__ import annotations

import dataclasses
import math
import sys
import time as _time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Final

import numpy as np
import xarray as xr

from attrition.bend import breakage, pieces
from attrition.bend.fragments import (
    ATTRITED_FRACTION_DEFINITION,
    FinesTally,
    attrited_fraction_series,
)
from attrition.conveying import cfd_dem
from attrition.conveying import development as conveying
from attrition.conveying.checkpoint import coupled_state_from_dataset
from attrition.dem import engine
from attrition.dem.scene import rebuild_neighbours

__all__ = [
    "BEND_EQUATIONS",
    "FRAGMENT_MODES",
    "IMPACT_CHOICES",
    "PAPER_D",
    "BendSettings",
    "bend_scene",
    "impose_wall",
    "near_wall_temperature",
    "run_bend",
]

#: Attrition diffusivities of Fig. 3 of Lim & Wang (2005), 1/s, by coefficient of restitution.
PAPER_D: Final = {0.06: 8.74e-3, 0.3: 1.22e-2, 0.4: 0.128}

#: labels of bend runs: the seed ensemble (''), the first seed at half the DEM time step, and
#: the first seed counting particle-particle impacts too (impacts = walls_and_particles)
VARIANTS: Final = ("", "_halfdt", "_pairs")

IMPACT_CHOICES: Final = ("walls", "top_wall", "walls_and_particles")
FRAGMENT_MODES: Final = ("fines", "particles")
#: what an impact struck, by the code of :class:`attrition.dem.engine.ImpactLog`
TARGET_NAMES: Final = ("pipe", "bottom", "top", "particle")

BEND_EQUATIONS = (
    *conveying.DEVELOPMENT_EQUATIONS,
    "Eq. 19 (chip size, Ghadiri's model as simplified by the paper)",
    "Eq. 20 (fragment size)",
)


def paper_D(restitution: float) -> float:
    """The paper's D (1/s) at this restitution coefficient, NaN if the paper has none."""
    for e, D in PAPER_D.items():
        if math.isclose(e, restitution, rel_tol=1e-9):
            return D
    return math.nan


@dataclass(frozen=True)
class BendSettings:
    """Parameters of a bend run (SI units); ``config/schema.yaml`` describes each."""

    duration: float = 2.0
    record_interval: float = 0.01
    chunk_interval: float = 1.0e-3
    impacts: str = "walls"
    fragments: str = "fines"
    chipping_speed: float = 4.0
    fragmentation_speed: float = 13.0
    coefficient: float = 2.0e-4
    near_wall_distance: float = 0.05
    speed_max: float = 20.0
    speed_bins: int = 40
    overlap_limit: float = 0.9
    gas_time_step: float = 2.0e-4
    min_piece_diameter: float = 5.0e-4
    growth_time: float = 5.0e-3

    def __post_init__(self) -> None:
        if self.impacts not in IMPACT_CHOICES:
            raise ValueError(f"impacts must be one of {IMPACT_CHOICES}, got {self.impacts!r}")
        if self.fragments not in FRAGMENT_MODES:
            raise ValueError(f"fragments must be one of {FRAGMENT_MODES}, got {self.fragments!r}")
        for name in (
            "duration",
            "record_interval",
            "chunk_interval",
            "near_wall_distance",
            "speed_max",
            "overlap_limit",
            "gas_time_step",
            "min_piece_diameter",
            "growth_time",
        ):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
        if int(self.speed_bins) != self.speed_bins or self.speed_bins < 1:
            raise ValueError(f"speed_bins must be an integer >= 1, got {self.speed_bins!r}")
        self.ghadiri()  # validates the thresholds

    @classmethod
    def from_config(cls, section: dict[str, Any]) -> BendSettings:
        """From the ``bend`` section of ``config/config.yaml``."""
        return cls(
            duration=float(section["duration"]),
            record_interval=float(section["record_interval"]),
            chunk_interval=float(section["chunk_interval"]),
            impacts=str(section["impacts"]),
            fragments=str(section["fragments"]),
            chipping_speed=float(section["ghadiri"]["chipping_speed"]),
            fragmentation_speed=float(section["ghadiri"]["fragmentation_speed"]),
            coefficient=float(section["ghadiri"]["coefficient"]),
            near_wall_distance=float(section["near_wall_distance"]),
            speed_max=float(section["histogram"]["speed_max"]),
            speed_bins=int(section["histogram"]["bins"]),
            overlap_limit=float(section["overlap_limit"]),
            gas_time_step=float(section["gas_time_step"]),
            min_piece_diameter=float(section["pieces"]["min_diameter"]),
            growth_time=float(section["pieces"]["growth_time"]),
        )

    def ghadiri(self) -> breakage.GhadiriParameters:
        return breakage.GhadiriParameters(
            chipping_speed=self.chipping_speed,
            fragmentation_speed=self.fragmentation_speed,
            coefficient=self.coefficient,
        )

    def targets(self) -> tuple[int, ...]:
        """Codes of what an impact strikes (:data:`TARGET_NAMES`) whose impacts count."""
        return {"walls": (0, 1, 2), "top_wall": (2,), "walls_and_particles": (0, 1, 2, 3)}[
            self.impacts
        ]


def impose_wall(state: cfd_dem.CoupledState, scene: cfd_dem.CoupledScene) -> int:
    """Turn a periodic state into one of the bend ``scene`` in place; return how many particles
    were moved from the seam to their image below the inlet (module docstring)."""
    particles = state.particles
    length = scene.particles.length
    seam = particles.position[:, 2] > length - particles.radius
    particles.position[seam, 2] -= length
    rebuild_neighbours(scene.particles, particles)
    return int(np.count_nonzero(seam))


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


def time_step_variant(time_step: float, configured: float) -> str:
    """'' at the configured DEM time step, '_halfdt' at half of it, else '_dt<value>'."""
    if math.isclose(time_step, configured, rel_tol=1e-9):
        return ""
    if math.isclose(time_step, 0.5 * configured, rel_tol=1e-9):
        return "_halfdt"
    return f"_dt{time_step:g}"


def bend_scene(
    config: dict[str, Any], *, restitution: float, time_step: float, settings: BendSettings
) -> cfd_dem.CoupledScene:
    """The conveying scene with the top wall and no wrap, and the bend's overlap limit.

    Head-on impacts on the wall overlap far more than the glancing contacts of developed flow:
    a linear spring stops a particle of mass m arriving at v within v sqrt(m/k_n) (times a
    damping factor below 1), 0.76 radii at 10 m/s for the paper's 2.8 mm spheres and
    k_n = 1000 N/m, so the bend runs with its own ``overlap_limit``. The particles pile up at the
    wall and the gas speeds up through the pile, so the gas step is shorter than in development
    (``gas_time_step``, rounded to a whole number of DEM steps) to keep within its CFL limit."""
    scene = conveying.coupled_scene(config, restitution=restitution, time_step=time_step, bend=True)
    particles = dataclasses.replace(scene.particles, overlap_limit=settings.overlap_limit)
    interval = max(1, round(settings.gas_time_step / time_step))
    return cfd_dem.CoupledScene(particles, scene.gas, interval)


def run_bend(
    developed: xr.Dataset,
    config: dict[str, Any],
    settings: BendSettings,
    *,
    time_step: float | None = None,
    variant: str | None = None,
    progress: Callable[[str], None] | None = None,
    progress_seconds: float = 10.0,
) -> xr.Dataset:
    """Impose the wall on a developed state (a file of :func:`attrition.conveying.develop`) and
    run the bend for ``settings.duration`` s; return the result Dataset (module docstring).

    The restitution coefficient is the developed run's (its attribute ``restitution``), and so
    is the DEM time step unless ``time_step`` (s) is given: the bend of the same developed state
    at another step measures the numerical error of the bend alone. ``variant`` labels the run
    for the fits (:data:`VARIANTS`; default from the time step). The rest of the scene comes from
    ``config``.
    """
    say = progress or (lambda line: print(line, file=sys.stderr))
    restitution = float(developed.attrs["restitution"])
    if time_step is None:
        time_step = float(developed.attrs["time_step"])
    scene = bend_scene(config, restitution=restitution, time_step=time_step, settings=settings)
    state = coupled_state_from_dataset(developed)
    return run_bend_state(
        state,
        scene,
        settings,
        density=float(config["dem"]["scene"]["density"]),
        progress=say,
        progress_seconds=progress_seconds,
        attrs={
            "restitution": restitution,
            "seed": int(developed.attrs.get("seed", -1)),
            "variant": time_step_variant(time_step, float(config["dem"]["scene"]["time_step"]))
            if variant is None
            else variant,
            "developed_time": float(state.particles.time),
        },
    )


def run_bend_state(
    state: cfd_dem.CoupledState,
    scene: cfd_dem.CoupledScene,
    settings: BendSettings,
    *,
    density: float,
    progress: Callable[[str], None] | None = None,
    progress_seconds: float = 10.0,
    attrs: dict[str, Any] | None = None,
) -> xr.Dataset:
    """The bend run from a coupled ``state`` on a bend ``scene`` (top wall, no wrap).

    ``state`` is modified (its particles advanced, shrunk and removed). Also used by the tests with
    a scene without gas.
    """
    say = progress or (lambda line: None)
    dem_scene = scene.particles
    if dem_scene.periodic or not dem_scene.top_wall:
        raise ValueError("the bend scene must be non-periodic with a top wall (bend=True)")
    if not np.allclose(state.particles.mass, density * 4 / 3 * np.pi * state.particles.radius**3):
        raise ValueError(f"particle masses are not those of spheres of density {density!r} kg/m^3")
    dt = dem_scene.time_step
    chunk = _whole_intervals(settings.chunk_interval, scene)
    chunk_seconds = chunk * dt
    per_record = max(1, round(settings.record_interval / chunk_seconds))
    n_records = max(1, round(settings.duration / (per_record * chunk_seconds)))
    length = dem_scene.length

    moved = impose_wall(state, scene)
    t0 = float(state.particles.time)
    # the tally numbers the original particles 0..N-1 in order of identity (``ids``)
    order = np.argsort(state.particles.ids, kind="stable")
    sorted_identity = state.particles.ids[order]
    tally = FinesTally(2.0 * state.particles.radius[order], density, settings.ghadiri())
    reference_mass = float(state.particles.mass.min())

    def tally_index() -> tuple[np.ndarray, np.ndarray]:
        """Each current particle's row in the tally, and whether it is an original particle."""
        ids = state.particles.ids
        row = np.minimum(np.searchsorted(sorted_identity, ids), sorted_identity.size - 1)
        return row, sorted_identity[row] == ids

    counted_targets = settings.targets()
    impacts = _ImpactRecord(settings)
    growing = pieces.GrowingPieces(settings.growth_time)
    left_inlet = 0
    left_inlet_mass = 0.0
    inserted_mass = 0.0
    inserted = 0
    smallest_inserted = math.inf
    time_steps = [dt]

    rows: dict[str, list[float]] = {k: [] for k in _SERIES}
    record_hot = [0, 0]  # counted impacts at or above the chipping speed, all counted impacts

    def record(t: float) -> None:
        p = state.particles
        temp, n_near, v_near = near_wall_temperature(
            p.position, p.velocity, p.mass, length, settings.near_wall_distance
        )
        rows["time"].append(t - t0)
        rows["particles"].append(p.n_particles)
        rows["particles_near_wall"].append(n_near)
        rows["near_wall_granular_temperature"].append(temp)
        rows["near_wall_velocity"].append(v_near)
        rows["solids_velocity"].append(
            float(p.mass @ p.velocity[:, 2] / p.mass.sum()) if p.n_particles else math.nan
        )
        rows["impacts_counted"].append(record_hot[1])
        rows["impacts_above_chipping"].append(record_hot[0])
        rows["particle_mass"].append(float(p.mass.sum()))
        record_hot[0] = record_hot[1] = 0

    record(t0)
    log = engine.ImpactLog(pairs=settings.impacts == "walls_and_particles")

    def advance(n_steps: int) -> cfd_dem.CoupledState:
        try:
            return cfd_dem.advance(state, scene, n_steps=n_steps, impacts=log)
        except engine.SimulationError as err:
            if not inserted:
                raise
            hint = pieces.overrun_hint(dem_scene, reference_mass, smallest_inserted, density)
            raise engine.SimulationError(f"{err}; {hint}", err.state, None) from err

    start = _time.perf_counter()
    last = start
    for r in range(n_records):
        for _ in range(per_record):
            if growing.active:
                # pieces grow in GROWTH_STEPS increments (whole gas steps), not once a chunk
                every = _whole_intervals(settings.growth_time / GROWTH_STEPS, scene)
                done = 0
                while done < chunk:
                    n = min(every, chunk - done)
                    state = advance(n)
                    done += n
                    if growing.active:
                        growing.grow(state.particles, dem_scene, float(state.particles.time))
            else:
                state = advance(chunk)
            got = log.arrays()
            log.clear()
            impacts.add(got)
            counted = np.isin(got["wall"], counted_targets)
            hot = counted & (got["speed"] >= settings.chipping_speed)
            record_hot[0] += int(np.count_nonzero(hot))
            record_hot[1] += int(np.count_nonzero(counted))
            keep = None
            new_pieces = None
            if hot.any():
                # a pair impact strikes both particles at their relative approach speed
                struck, other, when, speed, target = _struck(got, hot)
                row, original = tally_index()
                applies = original[struck]
                impacts.ignored_on_pieces += int(np.count_nonzero(~applies))
                struck, other, when, speed, target = (
                    a[applies] for a in (struck, other, when, speed, target)
                )
                before = len(tally.time)
                destroyed = tally.apply(when - t0, row[struck], speed)
                hit = np.unique(struck)
                alive = original[hit] & tally.alive[row[hit]]
                if alive.any():
                    engine.set_radius(
                        state.particles,
                        dem_scene,
                        hit[alive],
                        0.5 * tally.diameter[row[hit[alive]]],
                        density,
                    )
                if settings.fragments == "particles" and len(tally.time) > before:
                    new_pieces = pieces.place_pieces(
                        tally, before, state.particles, struck, other, target, row,
                        settings.min_piece_diameter, dem_scene, density,
                    )  # fmt: skip
                if destroyed.size:
                    keep = ~original | tally.alive[row]
            below = state.particles.position[:, 2] < -2.0 * state.particles.radius
            if below.any():
                keep = (~below) if keep is None else (keep & ~below)
                left_inlet += int(np.count_nonzero(below))
                left_inlet_mass += float(state.particles.mass[below].sum())
            if keep is not None and not keep.all():
                particles = engine.remove_particles(state.particles, keep)
                growing.keep(state.particles.ids[keep])
                state = cfd_dem.CoupledState(particles, state.gas, state.drag[keep], state.gas_info)
            if new_pieces is not None and new_pieces.count:
                particles = engine.add_particles(
                    state.particles,
                    dem_scene,
                    position=new_pieces.position,
                    velocity=new_pieces.velocity,
                    radius=new_pieces.start_radius,
                    mass=new_pieces.mass,
                )
                growing.add(
                    particles.ids[-new_pieces.count :],
                    new_pieces.start_radius,
                    new_pieces.final_radius,
                    float(particles.time),
                )
                inserted += new_pieces.count
                inserted_mass += float(new_pieces.mass.sum())
                smallest = float(new_pieces.mass.min())
                drag = cfd_dem.fresh_drag(scene, state.gas, particles)
                state = cfd_dem.CoupledState(particles, state.gas, drag, state.gas_info)
                if smallest < smallest_inserted:
                    smallest_inserted = smallest
                    scene = _rescaled_scene(scene, reference_mass, smallest, time_steps[0])
                    chunk = _whole_intervals(chunk_seconds, scene)
                    dem_scene = scene.particles
                    if dem_scene.time_step != time_steps[-1]:
                        time_steps.append(dem_scene.time_step)
            if state.particles.n_particles == 0:
                break
        record(float(state.particles.time))
        now = _time.perf_counter()
        if now - last > progress_seconds:
            w_now = tally.fines_mass / tally.initial_mass
            say(
                f"bend: t = {rows['time'][-1]:.3f} of {settings.duration} s, W' = {w_now:.4g}, "
                f"{state.particles.n_particles} particles, dt = {dem_scene.time_step:.3g} s, "
                f"{(n_records - r - 1) * (now - start) / (r + 1):.0f} s left"
            )
            last = now
        if state.particles.n_particles == 0:
            break
    wall_seconds = _time.perf_counter() - start

    times = np.array(rows["time"])
    pieces_ds = _pieces(tally)
    w = attrited_fraction_series(
        pieces_ds["piece_time"].values, pieces_ds["piece_mass"].values, tally.initial_mass, times
    )
    # mass now in the flow (originals and inserted pieces), left through the inlet, and fines
    # (pieces not inserted) against the initial mass
    fines_removed = tally.fines_mass - inserted_mass
    remaining = float(state.particles.mass.sum()) + left_inlet_mass + fines_removed
    dem_balance = abs(remaining - tally.initial_mass) / tally.initial_mass
    ds = _dataset(rows, w, tally, pieces_ds, times, impacts)
    final = state.particles
    ds = ds.assign_coords(
        particle=("particle", final.ids, {"units": "1", "long_name": "particle id at the end"})
    )
    ds["final_diameter"] = (
        "particle",
        2.0 * final.radius,
        {"units": "m", "long_name": "diameter of each particle in the flow at the end"},
    )
    ds["final_speed"] = (
        "particle",
        np.linalg.norm(final.velocity, axis=1),
        {"units": "m s-1", "long_name": "speed of each particle in the flow at the end"},
    )
    ds.attrs.update(
        attrited_fraction_definition=ATTRITED_FRACTION_DEFINITION,
        impacts_counted=settings.impacts,
        impacts_counted_targets=", ".join(TARGET_NAMES[c] for c in counted_targets),
        pair_impact_speed=PAIR_IMPACT_SPEED,
        fragments_mode=settings.fragments,
        fragments_treatment=_FRAGMENT_TREATMENT[settings.fragments].format(
            d=settings.min_piece_diameter, g=settings.growth_time
        ),
        gas_at_the_wall="the gas stays periodic: the wall stops particles only",
        chipping_speed=settings.chipping_speed,
        fragmentation_speed=settings.fragmentation_speed,
        ghadiri_coefficient=settings.coefficient,
        time_step=time_steps[0],
        time_steps=np.array(time_steps),
        smallest_time_step=time_steps[-1],
        coupling_interval=scene.interval,
        chunk_steps=chunk,
        chunk_seconds=chunk_seconds,
        particles_moved_from_seam=moved,
        particles_left_through_inlet=left_inlet,
        mass_left_through_inlet=left_inlet_mass,
        initial_particles=int(tally.diameter.size),
        initial_mass=tally.initial_mass,
        impacts_applied=tally.impacts,
        impacts_on_pieces_ignored=impacts.ignored_on_pieces,
        pieces_inserted=inserted,
        pieces_inserted_mass=inserted_mass,
        final_particles=state.particles.n_particles,
        tally_mass_balance_error=tally.mass_balance_error(),
        dem_mass_balance_error=dem_balance,
        wall_seconds=wall_seconds,
        paper_D=paper_D(float((attrs or {}).get("restitution", math.nan))),
        **(attrs or {}),
    )
    return ds


#: increments in which an inserted piece grows to its size over ``growth_time``
GROWTH_STEPS: Final = 25

PAIR_IMPACT_SPEED: Final = (
    "a particle-particle impact strikes both particles at their relative normal approach speed "
    "(for equal spheres, twice the speed at which each would strike a wall with the same "
    "momentum change)"
)

_FRAGMENT_TREATMENT: Final = {
    "fines": "chips and fragments are fines: tallied and removed from the flow",
    "particles": (
        "chips and fragments of at least {d:g} m enter the flow as DEM particles (start small "
        "where they overlap nothing, grow to their size over {g:g} s, mass final from the start; "
        "they do not break again); smaller ones are fines, tallied and removed"
    ),
}


class _ImpactRecord:
    """Histograms of the logged impact speeds per target (pipe, bottom, top, particle)."""

    def __init__(self, settings: BendSettings):
        self.edges = np.linspace(0.0, settings.speed_max, settings.speed_bins + 1)
        self.bins = settings.speed_bins
        self.chipping_speed = settings.chipping_speed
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

    def variables(self) -> dict[str, tuple]:
        logged = self.histogram.sum(axis=1)
        above = "impacts at or above the chipping speed (counted or not)"
        return {
            "impact_speed_histogram": (
                ("target", "speed_bin"),
                self.histogram,
                {
                    "units": "1",
                    "long_name": "logged impacts per normal-speed bin (last: above max)",
                },
            ),
            "impacts_logged": ("target", logged, {"units": "1", "long_name": "impacts logged"}),
            "mean_impact_speed": (
                "target",
                np.where(logged > 0, self.speed_sum / np.maximum(logged, 1), np.nan),
                {"units": "m s-1", "long_name": "mean normal impact speed"},
            ),
            "largest_impact_speed": (
                "target",
                np.where(logged > 0, self.speed_max, np.nan),
                {"units": "m s-1", "long_name": "largest normal impact speed"},
            ),
            "impacts_above_chipping_speed": (
                "target",
                self.above,
                {"units": "1", "long_name": above},
            ),
        }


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


def _whole_intervals(seconds: float, scene: cfd_dem.CoupledScene) -> int:
    """DEM steps nearest ``seconds`` (s) that make a whole number (at least one) of coupling
    intervals (single steps without gas)."""
    unit = scene.interval if scene.gas is not None else 1
    return unit * max(1, round(seconds / (unit * scene.particles.time_step)))


def _rescaled_scene(
    scene: cfd_dem.CoupledScene, reference_mass: float, smallest_mass: float, time_step: float
) -> cfd_dem.CoupledScene:
    """The bend scene at the DEM time step for the lightest piece (``pieces.time_step_for_mass``,
    from the run's first ``time_step``), the gas step kept."""
    gas_dt = scene.gas_time_step if scene.gas is not None else None
    dt = pieces.time_step_for_mass(time_step, reference_mass, smallest_mass, gas_dt)
    dem_scene = dataclasses.replace(scene.particles, time_step=dt)
    interval = round(gas_dt / dt) if gas_dt is not None else 1
    return cfd_dem.CoupledScene(dem_scene, scene.gas, interval)


_SERIES: Final = {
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


def _pieces(tally: FinesTally) -> xr.Dataset:
    def var(values, dtype, units, long_name):
        return ("piece", np.asarray(values, dtype=dtype), {"units": units, "long_name": long_name})

    return xr.Dataset(
        {
            "piece_time": var(tally.time, float, "s", "time the piece formed, since the wall"),
            "piece_parent": var(tally.parent, np.int64, "1", "index of the mother particle"),
            "piece_diameter": var(tally.piece_diameter, float, "m", "diameter of each piece"),
            "piece_count": var(tally.count, np.int64, "1", "pieces of this diameter"),
            "piece_mass": var(tally.mass, float, "kg", "mass of all pieces of this row"),
            "piece_impact_speed": var(
                tally.impact_speed, float, "m s-1", "normal speed of the impact that made it"
            ),
            "piece_mode": (
                "piece",
                np.asarray(tally.mode, dtype=np.int8),
                {
                    "units": "1",
                    "long_name": "breakage mode: 1 chipping (Eq. 19), 2 fragmentation (Eq. 20)",
                    "flag_values": [1, 2],
                    "flag_meanings": "chipping fragmentation",
                },
            ),
        }
    )


def _dataset(rows, w, tally, pieces_ds, times, impacts: _ImpactRecord) -> xr.Dataset:
    time_attrs = {"units": "s", "long_name": "time since the wall was imposed", "axis": "T"}
    data = {
        name: ("time", np.asarray(rows[name], dtype=float), {"units": u, "long_name": ln})
        for name, (u, ln) in _SERIES.items()
        if name != "time"
    }
    order = np.argsort(np.asarray(tally.time, dtype=float), kind="stable")
    piece_times = np.asarray(tally.time, dtype=float)[order]
    counts = np.asarray(tally.count, dtype=float)[order]
    modes = np.asarray(tally.mode, dtype=int)[order]
    index = np.searchsorted(piece_times, times, side="right")

    def cumulative(values):
        return np.concatenate(([0.0], np.cumsum(values)))[index]

    data.update(
        attrited_fraction=(
            "time",
            w,
            {
                "units": "1",
                "long_name": "attrited weight fraction W'",
                "definition": ATTRITED_FRACTION_DEFINITION,
            },
        ),
        pieces_formed=("time", cumulative(counts), {"units": "1", "long_name": "pieces formed"}),
        chipping_events=(
            "time",
            cumulative(modes == breakage.CHIP),
            {"units": "1", "long_name": "chipping events so far"},
        ),
        fragmentation_events=(
            "time",
            # a fragmentation makes one or two rows (whole pieces, remainder): count the first
            cumulative((modes == breakage.FRAGMENT) & _first_rows(tally, order)),
            {"units": "1", "long_name": "fragmentation events so far"},
        ),
        **impacts.variables(),
    )
    edges = impacts.edges
    centres = np.concatenate([0.5 * (edges[1:] + edges[:-1]), [np.inf]])
    coords = {
        "time": ("time", times, time_attrs),
        "target": ("target", list(TARGET_NAMES), {"long_name": "what the particle struck"}),
        "speed_bin": (
            "speed_bin",
            centres,
            {"units": "m s-1", "long_name": "centre of the normal impact speed bin (inf: above)"},
        ),
        "speed_lower": (
            "speed_bin",
            np.concatenate([edges[:-1], [edges[-1]]]),
            {"units": "m s-1", "long_name": "lower edge of the speed bin"},
        ),
    }
    return xr.merge([xr.Dataset(data, coords=coords), pieces_ds])


def _first_rows(tally: FinesTally, order: np.ndarray) -> np.ndarray:
    """True for the first piece row of each impact (rows of one impact share time and parent)."""
    t = np.asarray(tally.time, dtype=float)[order]
    parent = np.asarray(tally.parent, dtype=np.int64)[order]
    first = np.ones(t.size, dtype=bool)
    if t.size > 1:
        first[1:] = (t[1:] != t[:-1]) | (parent[1:] != parent[:-1])
    return first
