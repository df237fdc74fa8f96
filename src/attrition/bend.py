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
* **Impacts** (Eqs. 19-20, :mod:`attrition.breakage`). Every particle-wall contact is logged by the
  engine at its first step with its normal approach speed; which contacts count is
  ``BendSettings.impacts``: ``"walls"`` (every particle-wall impact: the imposed top wall and the
  pipe's cylinder, the default) or ``"top_wall"`` (the imposed wall only). Particle-particle
  impacts are not logged by the engine, so ``"walls_and_particles"`` is refused (not supported).
  Nothing happens below ``chipping_speed`` (4 m/s), one chip of the Eq. 19 size leaves the particle
  up to ``fragmentation_speed`` (13 m/s), above it the particle fragments into pieces of the Eq. 20
  size (:class:`attrition.fragments.FinesTally`).
* **Fragments** are fines: tallied and removed from the flow (``fragments = "fines"``). A chipped
  particle shrinks in place (:func:`attrition.dem.engine.set_radius`, mass conserved with its
  chip), a fragmented one is removed (:func:`attrition.dem.engine.remove_particles`, the held
  drag sliced with it). Inserting the pieces as DEM particles (``"particles"``) is not
  implemented and is refused.
* **Chunks.** The run advances ``chunk_interval`` s at a time (a whole number of gas steps) and
  applies the impacts of each chunk at its end: an impact changes the particle from the next
  chunk on, and the drag held on a chipped particle is renewed at the next gas step.

The result records W'(t) (:data:`attrition.fragments.ATTRITED_FRACTION_DEFINITION`), the number of
pieces and of chipping and fragmentation events, histograms of the impact speeds per wall, the
impact rate above the chipping speed, and the granular temperature of the particles within
``near_wall_distance`` of the wall, on a time grid starting at the imposition of the wall (t = 0).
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

from attrition import breakage, cfd_dem, conveying
from attrition.checkpoint import coupled_state_from_dataset
from attrition.dem import engine
from attrition.dem.scene import rebuild_neighbours
from attrition.fragments import ATTRITED_FRACTION_DEFINITION, FinesTally, attrited_fraction_series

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

IMPACT_CHOICES: Final = ("walls", "top_wall", "walls_and_particles")
FRAGMENT_MODES: Final = ("fines", "particles")
WALL_NAMES: Final = ("pipe", "bottom", "top")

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

    def __post_init__(self) -> None:
        if self.impacts not in IMPACT_CHOICES:
            raise ValueError(f"impacts must be one of {IMPACT_CHOICES}, got {self.impacts!r}")
        if self.impacts == "walls_and_particles":
            raise ValueError(
                "impacts = 'walls_and_particles' is not supported: the DEM engine logs "
                "particle-wall impacts only (attrition.dem.engine.ImpactLog), so particle-particle "
                "impacts cannot be counted; use 'walls' or 'top_wall'"
            )
        if self.fragments not in FRAGMENT_MODES:
            raise ValueError(f"fragments must be one of {FRAGMENT_MODES}, got {self.fragments!r}")
        if self.fragments == "particles":
            raise ValueError(
                "fragments = 'particles' (pieces inserted as DEM particles) is not implemented; "
                "use 'fines' (pieces tallied and removed from the flow)"
            )
        for name in (
            "duration",
            "record_interval",
            "chunk_interval",
            "near_wall_distance",
            "speed_max",
            "overlap_limit",
            "gas_time_step",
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
        )

    def ghadiri(self) -> breakage.GhadiriParameters:
        return breakage.GhadiriParameters(
            chipping_speed=self.chipping_speed,
            fragmentation_speed=self.fragmentation_speed,
            coefficient=self.coefficient,
        )

    def walls(self) -> tuple[int, ...]:
        """Engine wall codes whose impacts count (0 pipe, 2 top)."""
        return (0, 1, 2) if self.impacts == "walls" else (2,)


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
    progress: Callable[[str], None] | None = None,
    progress_seconds: float = 10.0,
) -> xr.Dataset:
    """Impose the wall on a developed state (a file of :func:`attrition.conveying.develop`) and
    run the bend for ``settings.duration`` s; return the result Dataset (module docstring).

    The restitution coefficient is the developed run's (its attribute ``restitution``), and so
    is the DEM time step unless ``time_step`` (s) is given: the bend of the same developed state
    at another step measures the numerical error of the bend alone. The rest of the scene comes
    from ``config``.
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
            "variant": time_step_variant(time_step, float(config["dem"]["scene"]["time_step"])),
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
    unit = scene.interval if scene.gas is not None else 1
    chunk = unit * max(1, round(settings.chunk_interval / (unit * dt)))
    per_record = max(1, round(settings.record_interval / (chunk * dt)))
    n_records = max(1, round(settings.duration / (per_record * chunk * dt)))
    length = dem_scene.length

    moved = impose_wall(state, scene)
    t0 = float(state.particles.time)
    # the tally numbers particles 0..N-1 in order of identity; ``ids`` maps current index -> that
    identity = _identities(state.particles, None)
    order = np.argsort(identity, kind="stable")
    tally = FinesTally(2.0 * state.particles.radius[order], density, settings.ghadiri())
    sorted_identity = identity[order]
    own = np.arange(state.particles.n_particles)

    def tally_index() -> np.ndarray:
        return np.searchsorted(sorted_identity, _identities(state.particles, own))

    walls = settings.walls()
    edges = np.linspace(0.0, settings.speed_max, settings.speed_bins + 1)
    histogram = np.zeros((3, settings.speed_bins + 1), np.int64)  # last bin: above speed_max
    speed_max_seen = np.zeros(3)
    speed_sum = np.zeros(3)
    above = np.zeros(3, np.int64)
    left_inlet = 0
    left_inlet_mass = 0.0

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
    log = engine.ImpactLog()
    start = _time.perf_counter()
    last = start
    for r in range(n_records):
        for _ in range(per_record):
            state = cfd_dem.advance(state, scene, n_steps=chunk, impacts=log)
            got = log.arrays()
            log.clear()
            for w in range(3):
                speeds = got["speed"][got["wall"] == w]
                if speeds.size:
                    histogram[w] += np.bincount(
                        np.minimum(
                            np.searchsorted(edges, speeds, side="right") - 1, settings.speed_bins
                        ),
                        minlength=settings.speed_bins + 1,
                    )
                    speed_max_seen[w] = max(speed_max_seen[w], float(speeds.max()))
                    speed_sum[w] += float(speeds.sum())
                    above[w] += int(np.count_nonzero(speeds >= settings.chipping_speed))
            counted = np.isin(got["wall"], walls)
            hot = counted & (got["speed"] >= settings.chipping_speed)
            record_hot[0] += int(np.count_nonzero(hot))
            record_hot[1] += int(np.count_nonzero(counted))
            keep = None
            if hot.any():
                ids = tally_index()
                current = got["particle"][hot]
                destroyed = tally.apply(got["time"][hot] - t0, ids[current], got["speed"][hot])
                hit = np.unique(current)
                alive = tally.alive[ids[hit]]
                if alive.any():
                    engine.set_radius(
                        state.particles,
                        dem_scene,
                        hit[alive],
                        0.5 * tally.diameter[ids[hit[alive]]],
                        density,
                    )
                if destroyed.size:
                    keep = tally.alive[ids]
            below = state.particles.position[:, 2] < -2.0 * state.particles.radius
            if below.any():
                keep = (~below) if keep is None else (keep & ~below)
                left_inlet += int(np.count_nonzero(below))
                left_inlet_mass += float(state.particles.mass[below].sum())
            if keep is not None and not keep.all():
                particles = engine.remove_particles(state.particles, keep)
                state = cfd_dem.CoupledState(particles, state.gas, state.drag[keep], state.gas_info)
                own = own[keep]
                if particles.n_particles == 0:
                    break
        record(float(state.particles.time))
        now = _time.perf_counter()
        if now - last > progress_seconds:
            w_now = tally.fines_mass / tally.initial_mass
            say(
                f"bend: t = {rows['time'][-1]:.3f} of {settings.duration} s, W' = {w_now:.4g}, "
                f"{state.particles.n_particles} particles, "
                f"{(n_records - r - 1) * (now - start) / (r + 1):.0f} s left"
            )
            last = now
        if state.particles.n_particles == 0:
            break
    wall_seconds = _time.perf_counter() - start

    times = np.array(rows["time"])
    pieces = _pieces(tally)
    w = attrited_fraction_series(
        pieces["piece_time"].values, pieces["piece_mass"].values, tally.initial_mass, times
    )
    remaining = float(state.particles.mass.sum()) + left_inlet_mass
    dem_balance = abs(remaining + tally.fines_mass - tally.initial_mass) / tally.initial_mass
    ds = _dataset(rows, w, tally, pieces, times, edges, histogram)
    logged = histogram.sum(axis=1)
    ds["impacts_logged"] = ("wall", logged, {"units": "1", "long_name": "impacts logged"})
    ds["mean_impact_speed"] = (
        "wall",
        np.where(logged > 0, speed_sum / np.maximum(logged, 1), np.nan),
        {"units": "m s-1", "long_name": "mean normal impact speed"},
    )
    ds["largest_impact_speed"] = (
        "wall",
        np.where(logged > 0, speed_max_seen, np.nan),
        {"units": "m s-1", "long_name": "largest normal impact speed"},
    )
    ds["impacts_above_chipping_speed"] = (
        "wall",
        above,
        {"units": "1", "long_name": "impacts at or above the chipping speed (counted or not)"},
    )
    ds.attrs.update(
        attrited_fraction_definition=ATTRITED_FRACTION_DEFINITION,
        impacts_counted=settings.impacts,
        impacts_counted_walls=", ".join(WALL_NAMES[w] for w in walls),
        fragments_mode=settings.fragments,
        fragments_treatment="chips and fragments are fines: tallied and removed from the flow",
        gas_at_the_wall="the gas stays periodic: the wall stops particles only",
        chipping_speed=settings.chipping_speed,
        fragmentation_speed=settings.fragmentation_speed,
        ghadiri_coefficient=settings.coefficient,
        time_step=dt,
        coupling_interval=scene.interval,
        chunk_steps=chunk,
        chunk_seconds=chunk * dt,
        particles_moved_from_seam=moved,
        particles_left_through_inlet=left_inlet,
        mass_left_through_inlet=left_inlet_mass,
        initial_particles=int(tally.diameter.size),
        initial_mass=tally.initial_mass,
        impacts_applied=tally.impacts,
        tally_mass_balance_error=tally.mass_balance_error(),
        dem_mass_balance_error=dem_balance,
        wall_seconds=wall_seconds,
        paper_D=paper_D(float((attrs or {}).get("restitution", math.nan))),
        **(attrs or {}),
    )
    return ds


def _identities(particles, own: np.ndarray | None) -> np.ndarray:
    """Each current particle's identity: the engine's ``ids`` where the state carries them
    (they follow any reordering), else this run's own record (``own``, or 0..N-1 at the start)."""
    ids = getattr(particles, "ids", None)
    if ids is not None:
        return np.asarray(ids)
    return np.arange(particles.n_particles) if own is None else own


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


def _dataset(rows, w, tally, pieces, times, edges, histogram) -> xr.Dataset:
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
        impact_speed_histogram=(
            ("wall", "speed_bin"),
            histogram,
            {"units": "1", "long_name": "logged impacts per normal-speed bin (last: above max)"},
        ),
    )
    centres = np.concatenate([0.5 * (edges[1:] + edges[:-1]), [np.inf]])
    coords = {
        "time": ("time", times, time_attrs),
        "wall": ("wall", list(WALL_NAMES), {"long_name": "wall struck"}),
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
    return xr.merge([xr.Dataset(data, coords=coords), pieces])


def _first_rows(tally: FinesTally, order: np.ndarray) -> np.ndarray:
    """True for the first piece row of each impact (rows of one impact share time and parent)."""
    t = np.asarray(tally.time, dtype=float)[order]
    parent = np.asarray(tally.parent, dtype=np.int64)[order]
    first = np.ones(t.size, dtype=bool)
    if t.size > 1:
        first[1:] = (t[1:] != t[:-1]) | (parent[1:] != parent[:-1])
    return first


# --------------------------------------------------------------------------------------------
# D per restitution coefficient: fits of every bend run, seed spread, half time step


_RUN_SCALARS: Final = {
    "final_attrited_fraction": ("1", "W' at the end of the run"),
    "pieces": ("1", "chips and fragments formed"),
    "chipping": ("1", "chipping events"),
    "fragmentation": ("1", "fragmentation events"),
    "top_wall_impacts": ("1", "impacts on the imposed wall"),
    "top_wall_impacts_above_chipping": ("1", "impacts on the imposed wall at >= chipping speed"),
    "top_wall_mean_impact_speed": ("m s-1", "mean normal impact speed on the imposed wall"),
    "top_wall_largest_impact_speed": ("m s-1", "largest normal impact speed on the imposed wall"),
    "pipe_largest_impact_speed": ("m s-1", "largest normal impact speed on the pipe wall"),
    "mean_near_wall_granular_temperature": (
        "m2 s-2",
        "time mean of the near-wall granular temperature",
    ),
    "bend_wall_seconds": ("s", "wall-clock time of the bend run"),
    "time_step": ("s", "DEM time step"),
}


def _run_scalars(run: xr.Dataset) -> dict[str, float]:
    top = run.sel(wall="top")
    pipe = run.sel(wall="pipe")
    return {
        "final_attrited_fraction": float(run.attrited_fraction[-1]),
        "pieces": float(run.pieces_formed[-1]),
        "chipping": float(run.chipping_events[-1]),
        "fragmentation": float(run.fragmentation_events[-1]),
        "top_wall_impacts": float(top.impacts_logged),
        "top_wall_impacts_above_chipping": float(top.impacts_above_chipping_speed),
        "top_wall_mean_impact_speed": float(top.mean_impact_speed),
        "top_wall_largest_impact_speed": float(top.largest_impact_speed),
        "pipe_largest_impact_speed": float(pipe.largest_impact_speed),
        "mean_near_wall_granular_temperature": float(
            np.nanmean(run.near_wall_granular_temperature.values)
        ),
        "bend_wall_seconds": float(run.attrs.get("wall_seconds", math.nan)),
        "time_step": float(run.attrs.get("time_step", math.nan)),
    }


def fit_bend_runs(
    runs: list[xr.Dataset],
    *,
    models: tuple[str, ...] = ("diffusion", "gwyn"),
    confidence: float = 0.95,
    profile_threshold: float = 0.25,
) -> xr.Dataset:
    """Fit Eq. 3 (and the other ``models``) to W'(t) of every bend run; D per restitution.

    Each run is a result of :func:`run_bend` (attributes ``restitution``, ``seed``, and
    ``variant``: ``""`` or ``"_halfdt"``). Per restitution: the mean and standard deviation of D
    over the seeds of the normal time step (failed fits left out and counted), the D of the first
    seed at half the time step and its relative change, the paper's D and the ratio mean / paper.
    A failed fit is stored as NaN with its message, never as a number.
    """
    from attrition import fitting

    if not runs:
        raise ValueError("no bend runs to fit")
    if "diffusion" not in models:
        raise ValueError("models must include 'diffusion' (Eq. 3, the D compared with the paper)")
    n_run = len(runs)
    n_time = max(r.sizes["time"] for r in runs)
    par_names = [p for m in models for p in fitting.MODEL_PARAMETERS[m]]
    e = np.array([float(r.attrs["restitution"]) for r in runs])
    seed = np.array([int(r.attrs["seed"]) for r in runs], dtype=np.int64)
    variant = np.array([str(r.attrs.get("variant", "")) for r in runs], dtype=object)
    time = np.full((n_run, n_time), np.nan)
    observed = np.full((n_run, n_time), np.nan)
    best = np.full((n_run, len(models), n_time), np.nan)
    value, stderr, low, high = (np.full((n_run, len(par_names)), np.nan) for _ in range(4))
    converged = np.zeros((n_run, len(models)), np.int8)
    message = np.full((n_run, len(models)), "", dtype=object)
    redchi = np.full((n_run, len(models)), np.nan)
    scalars = {k: np.full(n_run, np.nan) for k in _RUN_SCALARS}
    for i, run in enumerate(runs):
        t = run.time.values
        y = run.attrited_fraction.values
        n = t.size
        time[i, :n], observed[i, :n] = t, y
        for k, v in _run_scalars(run).items():
            scalars[k][i] = v
        for j, model in enumerate(models):
            fit = fitting.fit_curve(
                t,
                y,
                model=model,
                confidence=confidence,
                profile_threshold=profile_threshold,
                source=f"bend e = {e[i]}, seed {seed[i]}{variant[i]}",
            )
            converged[i, j] = int(fit.converged)
            message[i, j] = fit.message + ("; " + "; ".join(fit.warnings) if fit.warnings else "")
            redchi[i, j] = fit.redchi
            best[i, j, :n] = fit.best_fit
            for name in fitting.MODEL_PARAMETERS[model]:
                k = par_names.index(name)
                value[i, k] = fit.values[name]
                stderr[i, k] = fit.stderr[name]
                low[i, k] = fit.ci_lower[name]
                high[i, k] = fit.ci_upper[name]

    restitutions = np.unique(e)
    d_index = par_names.index("D")
    D = value[:, d_index]
    summary = {k: np.full(restitutions.size, np.nan) for k in _SUMMARY}
    for k, r in enumerate(restitutions):
        normal = (e == r) & (variant == "")
        ok = normal & np.isfinite(D)
        summary["D_mean"][k] = np.mean(D[ok]) if ok.any() else math.nan
        summary["D_seed_std"][k] = np.std(D[ok], ddof=1) if ok.sum() > 1 else math.nan
        summary["seeds"][k] = normal.sum()
        summary["seeds_fitted"][k] = ok.sum()
        summary["final_attrited_fraction_mean"][k] = np.mean(
            scalars["final_attrited_fraction"][normal]
        )
        summary["paper_D"][k] = paper_D(r)
        summary["D_mean_over_paper"][k] = summary["D_mean"][k] / summary["paper_D"][k]
        half = np.flatnonzero((e == r) & (variant == "_halfdt"))
        if half.size and normal.any():
            first = np.flatnonzero(normal & (seed == seed[half[0]]))
            summary["D_halfdt"][k] = D[half[0]]
            if first.size:
                summary["D_first_seed"][k] = D[first[0]]
                summary["D_halfdt_relative_change"][k] = D[half[0]] / D[first[0]] - 1.0
    mixed = "see parameter_units"
    data = {
        "value": (("run", "parameter"), value, {"units": mixed, "long_name": "best-fit value"}),
        "stderr": (("run", "parameter"), stderr, {"units": mixed, "long_name": "standard error"}),
        "ci_lower": (
            ("run", "parameter"),
            low,
            {"units": mixed, "long_name": f"lower {100 * confidence:g} % bound"},
        ),
        "ci_upper": (
            ("run", "parameter"),
            high,
            {"units": mixed, "long_name": f"upper {100 * confidence:g} % bound"},
        ),
        "converged": (
            ("run", "model"),
            converged,
            {"units": "1", "long_name": "fit converged (1) or not (0)", "flag_values": [0, 1]},
        ),
        "message": (("run", "model"), message, {"long_name": "optimiser message and warnings"}),
        "redchi": (("run", "model"), redchi, {"units": "1", "long_name": "reduced chi-square"}),
        "time": (("run", "point"), time, {"units": "s", "long_name": "time since the wall"}),
        "observed": (
            ("run", "point"),
            observed,
            {
                "units": "1",
                "long_name": "attrited weight fraction W' of the run",
                "definition": ATTRITED_FRACTION_DEFINITION,
            },
        ),
        "best_fit": (
            ("run", "model", "point"),
            best,
            {"units": "1", "long_name": "best-fit W'"},
        ),
    }
    for k, (units, long_name) in _RUN_SCALARS.items():
        data[k] = ("run", scalars[k], {"units": units, "long_name": long_name})
    for k, (units, long_name) in _SUMMARY.items():
        data[k] = ("restitution", summary[k], {"units": units, "long_name": long_name})
    coords = {
        "run_restitution": ("run", e, {"units": "1", "long_name": "coefficient of restitution"}),
        "run_seed": ("run", seed, {"units": "1", "long_name": "seed of the development run"}),
        "run_variant": (
            "run",
            variant,
            {"long_name": "'' at the configured time step, '_halfdt' at half of it"},
        ),
        "restitution": (
            "restitution",
            restitutions,
            {"units": "1", "long_name": "coefficient of restitution"},
        ),
        "model": ("model", list(models), {"long_name": "fitted model"}),
        "parameter": ("parameter", par_names, {"long_name": "model parameter"}),
        "parameter_units": (
            "parameter",
            [fitting.PARAMETER_UNITS[p] for p in par_names],
            {"long_name": "units of each parameter (times in s)"},
        ),
    }
    return xr.Dataset(
        data,
        coords=coords,
        attrs={
            "confidence_level": confidence,
            "attrited_fraction_definition": ATTRITED_FRACTION_DEFINITION,
            "impacts_counted": str(runs[0].attrs.get("impacts_counted", "")),
            "fragments_mode": str(runs[0].attrs.get("fragments_mode", "")),
            "paper_D_source": "Fig. 3 caption of Lim & Wang (2005)",
            "seed_spread": "D_seed_std: sample standard deviation of D over the seeds",
        },
    )


_SUMMARY: Final = {
    "D_mean": ("s-1", "mean over the seeds of the fitted D of Eq. 3"),
    "D_seed_std": ("s-1", "standard deviation of D over the seeds (initial conditions)"),
    "seeds": ("1", "seeds run at the configured time step"),
    "seeds_fitted": ("1", "seeds whose Eq. 3 fit converged"),
    "final_attrited_fraction_mean": ("1", "mean over the seeds of W' at the end"),
    "paper_D": ("s-1", "D reported by Lim & Wang (2005), Fig. 3"),
    "D_mean_over_paper": ("1", "D_mean divided by the paper's D"),
    "D_halfdt": ("s-1", "D of the first seed at half the DEM time step"),
    "D_first_seed": ("s-1", "D of the same seed at the configured time step"),
    "D_halfdt_relative_change": ("1", "D_halfdt / D_first_seed - 1 (numerical error of D)"),
}
