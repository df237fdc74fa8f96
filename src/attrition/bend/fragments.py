"""The fines tally of the bend experiment: impacts in, fragments out, W'(t) from them.

Impacts arrive in time order as (time, particle, normal speed). Each is applied to the particle's
*current* diameter with :func:`attrition.breakage.impact_outcome` (a particle chipped once is
smaller at its next impact); a fragmented particle is gone from the flow and later impacts on it
are ignored. Every chip, fragment and remainder piece is recorded: (time, parent, diameter, mass,
impact speed, mode). By default the pieces are fines, removed from the flow.

The attrited fraction of the bend experiment is defined as

    W'(t) = (mass of all chips and fragments formed up to t) / (initial mass of the particles)

so a chipped mother counts as intact less her chip. This is the definition written into every
result file that uses it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from attrition.bend import breakage

__all__ = ["ATTRITED_FRACTION_DEFINITION", "FinesTally", "attrited_fraction_series"]

ATTRITED_FRACTION_DEFINITION = (
    "W'(t) = cumulative mass of chips and fragments formed by impacts up to t, divided by the "
    "initial mass of all particles; a chipped mother counts as intact less her chip"
)


@dataclass
class FinesTally:
    """Running record of the pieces that impacts have broken off.

    ``diameter`` (m) and ``alive`` are the particles' current state, updated in place by
    :meth:`apply` (``initial_diameter`` keeps the diameters at the start); the lists grow by
    one entry per piece (the piece count is kept, so a fragmentation into 27 equal pieces is one
    row with ``count = 27``).
    """

    diameter: NDArray[np.float64]
    density: float
    parameters: breakage.GhadiriParameters
    alive: NDArray[np.bool_] = field(init=False)
    initial_diameter: NDArray[np.float64] = field(init=False)
    initial_mass: float = field(init=False)
    time: list[float] = field(default_factory=list)
    parent: list[int] = field(default_factory=list)
    piece_diameter: list[float] = field(default_factory=list)
    count: list[int] = field(default_factory=list)
    mass: list[float] = field(default_factory=list)
    impact_speed: list[float] = field(default_factory=list)
    mode: list[int] = field(default_factory=list)
    impacts: int = 0
    impact_speeds: list[float] = field(default_factory=list)

    def __post_init__(self) -> None:
        self.diameter = np.array(self.diameter, dtype=float)
        if self.diameter.ndim != 1 or (self.diameter <= 0).any():
            raise ValueError("diameter must be a 1-D array of positive particle diameters (m)")
        self.alive = np.ones(self.diameter.size, dtype=bool)
        self.initial_diameter = self.diameter.copy()
        self.initial_mass = float(breakage.sphere_mass(self.diameter, self.density).sum())

    def apply(self, time: ArrayLike, particle: ArrayLike, speed: ArrayLike) -> NDArray[np.intp]:
        """Apply impacts (s, index, m/s) in time order; return the particles that fragmented."""
        times = np.asarray(time, dtype=float)
        particles = np.asarray(particle, dtype=np.intp)
        speeds = np.asarray(speed, dtype=float)
        if not (times.shape == particles.shape == speeds.shape):
            raise ValueError("time, particle and speed must have the same shape")
        if particles.size and (particles.min() < 0 or particles.max() >= self.diameter.size):
            raise ValueError(f"particle index out of range 0..{self.diameter.size - 1}")
        destroyed = []
        for k in np.argsort(times, kind="stable"):
            i = int(particles[k])
            if not self.alive[i]:
                continue
            self.impacts += 1
            self.impact_speeds.append(float(speeds[k]))
            outcome = breakage.impact_outcome(
                self.diameter[i], self.density, speeds[k], self.parameters
            )
            if outcome.mode == breakage.NONE:
                continue
            pieces = [(float(outcome.piece_diameter), int(outcome.piece_count))]
            if outcome.remainder_diameter > 0:
                pieces.append((float(outcome.remainder_diameter), 1))
            for size, number in pieces:
                self.time.append(float(times[k]))
                self.parent.append(i)
                self.piece_diameter.append(size)
                self.count.append(number)
                self.mass.append(number * float(breakage.sphere_mass(size, self.density)))
                self.impact_speed.append(float(speeds[k]))
                self.mode.append(int(outcome.mode))
            self.diameter[i] = float(outcome.mother_diameter)
            if outcome.mode == breakage.FRAGMENT:
                self.alive[i] = False
                destroyed.append(i)
        return np.array(destroyed, dtype=np.intp)

    @property
    def fines_mass(self) -> float:
        """Total mass of all pieces so far, kg."""
        return float(np.sum(self.mass))

    def mass_balance_error(self) -> float:
        """|particles + fines - initial| / initial: zero to round-off if mass is conserved."""
        remaining = breakage.sphere_mass(self.diameter[self.alive], self.density).sum()
        return abs(remaining + self.fines_mass - self.initial_mass) / self.initial_mass


def attrited_fraction_series(
    piece_time: ArrayLike, piece_mass: ArrayLike, initial_mass: float, times: ArrayLike
) -> NDArray[np.float64]:
    """W'(t) at ``times`` (s): cumulative piece mass formed at or before t over initial mass."""
    order = np.argsort(np.asarray(piece_time, dtype=float), kind="stable")
    formed = np.asarray(piece_time, dtype=float)[order]
    cumulative = np.concatenate(([0.0], np.cumsum(np.asarray(piece_mass, dtype=float)[order])))
    index = np.searchsorted(formed, np.asarray(times, dtype=float), side="right")
    return cumulative[index] / initial_mass
