"""The result Dataset of a bend run: W'(t), pieces, impact histograms, final sizes and speeds.

:func:`bend_dataset` assembles it from a finished :class:`attrition.bend.state.BendRun`: the
recorded series on the time grid since the wall was imposed, W'(t)
(:data:`attrition.bend.fragments.ATTRITED_FRACTION_DEFINITION`), the pieces formed and the
chipping (Eq. 19) and fragmentation (Eq. 20) events so far, the impact-speed histograms per
target, each piece of the tally, each particle's size and speed at the end, the snapshots of
every particle in the flow (:func:`snapshot_dataset`), and the run's settings, counters and mass
balances as attributes.
"""

from __future__ import annotations

from typing import Any, Final

import numpy as np
import xarray as xr

from attrition.bend import breakage
from attrition.bend.fragments import (
    ATTRITED_FRACTION_DEFINITION,
    FinesTally,
    attrited_fraction_series,
)
from attrition.bend.state import (
    CHIPPED,
    INTACT,
    PIECE,
    SERIES,
    TARGET_NAMES,
    BendRun,
    ImpactRecord,
)
from attrition.io.netcdf import text_variable, variable

__all__ = ["PAIR_IMPACT_SPEED", "SNAPSHOT_VARIABLES", "bend_dataset", "snapshot_dataset"]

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


def bend_dataset(
    run: BendRun,
    *,
    moved: int,
    wall_seconds: float,
    paper_D: float,
    attrs: dict[str, Any] | None = None,
) -> xr.Dataset:
    """The result of a finished ``run``: ``moved`` particles were moved from the seam when the
    wall was imposed, the run took ``wall_seconds`` (s), the paper's D at its restitution is
    ``paper_D`` (1/s); ``attrs`` are added as they are."""
    settings, tally, state = run.settings, run.tally, run.state
    times = np.array(run.rows["time"])
    pieces_ds = _pieces(tally)
    w = attrited_fraction_series(
        pieces_ds["piece_time"].values, pieces_ds["piece_mass"].values, tally.initial_mass, times
    )
    # mass now in the flow (originals and inserted pieces), left through the inlet, and fines
    # (pieces not inserted) against the initial mass
    fines_removed = tally.fines_mass - run.inserted_mass
    remaining = float(state.particles.mass.sum()) + run.left_inlet_mass + fines_removed
    dem_balance = abs(remaining - tally.initial_mass) / tally.initial_mass
    ds = _series(run.rows, w, tally, pieces_ds, times, run.impacts)
    final = state.particles
    ds = ds.assign_coords(particle=variable("particle", final.ids, "1", "particle id at the end"))
    ds["final_diameter"] = variable(
        "particle", 2.0 * final.radius, "m", "diameter of each particle in the flow at the end"
    )
    ds["initial_diameter"] = variable(
        "initial_particle",
        tally.initial_diameter,
        "m",
        "diameter of each particle when the wall was imposed (index = piece_parent)",
    )
    ds["final_speed"] = variable(
        "particle",
        np.linalg.norm(final.velocity, axis=1),
        "m s-1",
        "speed of each particle in the flow at the end",
    )
    ds = xr.merge([ds, snapshot_dataset(run.snapshots)], combine_attrs="override")
    ds.attrs.update(
        snapshot_interval=settings.snapshot_interval,
        attrited_fraction_definition=ATTRITED_FRACTION_DEFINITION,
        impacts_counted=settings.impacts,
        impacts_counted_targets=", ".join(TARGET_NAMES[c] for c in run.targets),
        pair_impact_speed=PAIR_IMPACT_SPEED,
        fragments_mode=settings.fragments,
        fragments_treatment=_FRAGMENT_TREATMENT[settings.fragments].format(
            d=settings.pieces.min_diameter, g=settings.pieces.growth_time
        ),
        gas_at_the_wall="the gas stays periodic: the wall stops particles only",
        chipping_speed=settings.ghadiri.chipping_speed,
        fragmentation_speed=settings.ghadiri.fragmentation_speed,
        ghadiri_coefficient=settings.ghadiri.coefficient,
        time_step=run.time_steps[0],
        time_steps=np.array(run.time_steps),
        smallest_time_step=min(run.time_steps),
        largest_overlap=float(run.largest_overlap[0]),
        coupling_interval=run.scene.interval,
        chunk_steps=run.chunk,
        chunk_seconds=run.chunk_seconds,
        particles_moved_from_seam=moved,
        particles_left_through_inlet=run.left_inlet,
        mass_left_through_inlet=run.left_inlet_mass,
        initial_particles=int(tally.diameter.size),
        initial_mass=tally.initial_mass,
        impacts_applied=tally.impacts,
        impacts_on_pieces_ignored=run.impacts.ignored_on_pieces,
        pieces_inserted=run.inserted,
        pieces_inserted_mass=run.inserted_mass,
        final_particles=state.particles.n_particles,
        tally_mass_balance_error=tally.mass_balance_error(),
        dem_mass_balance_error=dem_balance,
        wall_seconds=wall_seconds,
        paper_D=paper_D,
        **(attrs or {}),
    )
    return ds


def _impact_variables(impacts: ImpactRecord) -> dict[str, xr.Variable]:
    logged = impacts.histogram.sum(axis=1)
    return {
        "impact_speed_histogram": variable(
            ("target", "speed_bin"),
            impacts.histogram,
            "1",
            "logged impacts per normal-speed bin (last: above max)",
        ),
        "impacts_logged": variable("target", logged, "1", "impacts logged"),
        "mean_impact_speed": variable(
            "target",
            np.where(logged > 0, impacts.speed_sum / np.maximum(logged, 1), np.nan),
            "m s-1",
            "mean normal impact speed",
        ),
        "largest_impact_speed": variable(
            "target",
            np.where(logged > 0, impacts.speed_max, np.nan),
            "m s-1",
            "largest normal impact speed",
        ),
        "impacts_above_chipping_speed": variable(
            "target", impacts.above, "1", "impacts at or above the chipping speed (counted or not)"
        ),
    }


def _pieces(tally: FinesTally) -> xr.Dataset:
    def piece(values, dtype, units, long_name, **attrs):
        return variable("piece", np.asarray(values, dtype=dtype), units, long_name, **attrs)

    return xr.Dataset(
        {
            "piece_time": piece(tally.time, float, "s", "time the piece formed, since the wall"),
            "piece_parent": piece(tally.parent, np.int64, "1", "index of the mother particle"),
            "piece_diameter": piece(tally.piece_diameter, float, "m", "diameter of each piece"),
            "piece_count": piece(tally.count, np.int64, "1", "pieces of this diameter"),
            "piece_mass": piece(tally.mass, float, "kg", "mass of all pieces of this row"),
            "piece_impact_speed": piece(
                tally.impact_speed, float, "m s-1", "normal speed of the impact that made it"
            ),
            "piece_mode": piece(
                tally.mode,
                np.int8,
                "1",
                "breakage mode: 1 chipping (Eq. 19), 2 fragmentation (Eq. 20)",
                flag_values=[1, 2],
                flag_meanings="chipping fragmentation",
            ),
        }
    )


def _series(rows, w, tally, pieces_ds, times, impacts: ImpactRecord) -> xr.Dataset:
    data = {
        name: variable("time", np.asarray(rows[name], dtype=float), units, long_name)
        for name, (units, long_name) in SERIES.items()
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
        attrited_fraction=variable(
            "time",
            w,
            "1",
            "attrited weight fraction W'",
            definition=ATTRITED_FRACTION_DEFINITION,
        ),
        pieces_formed=variable("time", cumulative(counts), "1", "pieces formed"),
        chipping_events=variable(
            "time", cumulative(modes == breakage.CHIP), "1", "chipping events so far"
        ),
        fragmentation_events=variable(
            "time",
            # a fragmentation makes one or two rows (whole pieces, remainder): count the first
            cumulative((modes == breakage.FRAGMENT) & _first_rows(tally, order)),
            "1",
            "fragmentation events so far",
        ),
        **_impact_variables(impacts),
    )
    edges = impacts.edges
    centres = np.concatenate([0.5 * (edges[1:] + edges[:-1]), [np.inf]])
    time_units, time_name = SERIES["time"]
    coords = {
        "time": variable("time", times, time_units, time_name, axis="T"),
        "target": text_variable("target", list(TARGET_NAMES), "what the particle struck"),
        "speed_bin": variable(
            "speed_bin",
            centres,
            "m s-1",
            "centre of the normal impact speed bin (inf: above)",
        ),
        "speed_lower": variable(
            "speed_bin",
            np.concatenate([edges[:-1], [edges[-1]]]),
            "m s-1",
            "lower edge of the speed bin",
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


SNAPSHOT_VARIABLES: Final = (
    "snapshot_id",
    "snapshot_position",
    "snapshot_velocity",
    "snapshot_diameter",
    "snapshot_attrited",
)
"""The variables of the snapshots, along (``snapshot_time``, ``snapshot_slot``[, ``xyz``])."""

_COMPRESSED: Final = {"zlib": True, "complevel": 4}


def snapshot_dataset(snapshots: list[dict]) -> xr.Dataset:
    """The ``snapshots`` of :func:`attrition.bend.state.record_snapshot` along
    (``snapshot_time``, ``snapshot_slot``): the particle count changes, so each snapshot fills
    its first slots and the rest are padded (NaN; id and flag -1). Stored compressed."""
    times = np.array([s["time"] for s in snapshots], dtype=float)
    slots = max((s["ids"].size for s in snapshots), default=0)
    n = times.size
    ids = np.full((n, slots), -1, np.int64)
    flag = np.full((n, slots), -1, np.int8)
    diameter = np.full((n, slots), np.nan)
    position = np.full((n, slots, 3), np.nan)
    velocity = np.full((n, slots, 3), np.nan)
    for k, snap in enumerate(snapshots):
        m = snap["ids"].size
        ids[k, :m] = snap["ids"]
        flag[k, :m] = snap["attrited"]
        diameter[k, :m] = snap["diameter"]
        position[k, :m] = snap["position"]
        velocity[k, :m] = snap["velocity"]
    dims = ("snapshot_time", "snapshot_slot")
    variables = {
        "snapshot_id": variable(dims, ids, "1", "particle id (-1: empty slot)"),
        "snapshot_position": variable((*dims, "xyz"), position, "m", "particle centre"),
        "snapshot_velocity": variable((*dims, "xyz"), velocity, "m s-1", "particle velocity"),
        "snapshot_diameter": variable(dims, diameter, "m", "particle diameter"),
        "snapshot_attrited": variable(
            dims,
            flag,
            "1",
            "whether the particle has lost mass: intact original, chipped original, or a "
            "chip or fragment in the flow (-1: empty slot)",
            flag_values=[INTACT, CHIPPED, PIECE],
            flag_meanings="intact chipped piece",
        ),
    }
    for var in variables.values():
        var.encoding.update(_COMPRESSED)
    coords = {
        "snapshot_time": variable(
            "snapshot_time", times, "s", "time of the snapshot since the wall was imposed"
        )
    }
    return xr.Dataset(variables, coords=coords)
