"""The impact log of a DEM run: one entry per contact at its first step (the input of the
bend's Eqs. 17-20: which particle struck what, when, how fast along the normal).

The kernels write into fixed buffers (:class:`~attrition.dem.kernels.WallImpacts`,
:class:`~attrition.dem.kernels.PairImpacts`); :meth:`ImpactLog.drain` moves their entries into
the log between compiled calls.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from attrition.dem.kernels import PairImpacts, WallImpacts

__all__ = ["PARTICLE", "ImpactLog"]

#: ``ImpactLog.wall`` code of a particle-particle impact.
PARTICLE = 3


@dataclass
class ImpactLog:
    """Record of impacts: one entry per contact, at its first step.

    ``speed`` is the normal approach speed (m/s) at first contact; ``wall`` is 0 for the pipe's
    cylinder, 1 for the bottom wall, 2 for the top wall and 3 (:data:`PARTICLE`) for another
    particle, whose index is ``partner`` (-1 for a wall). Particle-particle contacts are logged
    only with ``pairs = True`` (once per pair, ``particle`` < ``partner``), which
    needs a scene with friction (its contact flags say when a pair contact is new). Passing a log
    to :func:`attrition.dem.engine.advance` compiles the recording in; without one the kernels
    do no such work.
    """

    capacity: int = 1 << 16
    pairs: bool = False
    time: list[np.ndarray] = field(default_factory=list)
    particle: list[np.ndarray] = field(default_factory=list)
    wall: list[np.ndarray] = field(default_factory=list)
    speed: list[np.ndarray] = field(default_factory=list)
    partner: list[np.ndarray] = field(default_factory=list)

    def buffers(
        self, n_particles: int, n_listed: int = 0
    ) -> tuple[WallImpacts, PairImpacts | None]:
        """Empty kernel buffers: for wall impacts, and for pair impacts (None unless logged)."""
        size = max(self.capacity, 3 * n_particles + 1024)
        walls = WallImpacts(
            np.empty(size), np.empty(size, np.int64), np.empty(size, np.int8), np.empty(size),
            np.zeros(1, np.int64),
        )  # fmt: skip
        if not self.pairs:
            return walls, None
        size = max(self.capacity, 2 * (n_listed + n_particles) + 1024)
        pairs = PairImpacts(
            np.empty(size), np.empty(size, np.int64), np.empty(size, np.int64), np.empty(size),
            np.zeros(1, np.int64),
        )  # fmt: skip
        return walls, pairs

    def _append(self, time, particle, wall, speed, partner) -> None:
        self.time.append(time)
        self.particle.append(particle)
        self.wall.append(wall)
        self.speed.append(speed)
        self.partner.append(partner)

    def drain(self, buffers: tuple[WallImpacts, PairImpacts | None]) -> None:
        """Move the buffers' entries into the log and empty the buffers."""
        walls, pairs = buffers
        c = int(walls.count[0])
        self._append(
            walls.time[:c].copy(), walls.particle[:c].copy(), walls.wall[:c].copy(),
            walls.speed[:c].copy(), np.full(c, -1, np.int64),
        )  # fmt: skip
        walls.count[0] = 0
        if pairs is None:
            return
        c = int(pairs.count[0])
        if c > pairs.time.size:
            raise RuntimeError(
                f"pair impact buffer overflow ({c} > {pairs.time.size}): raise capacity"
            )
        self._append(
            pairs.time[:c].copy(), pairs.particle[:c].copy(), np.full(c, PARTICLE, np.int8),
            pairs.speed[:c].copy(), pairs.partner[:c].copy(),
        )  # fmt: skip
        pairs.count[0] = 0

    def arrays(self) -> dict[str, np.ndarray]:
        """The entries so far, ordered by time (stable: walls before pairs within a step)."""
        cat = np.concatenate
        got = {
            "time": cat(self.time) if self.time else np.zeros(0),
            "particle": cat(self.particle) if self.particle else np.zeros(0, np.int64),
            "wall": cat(self.wall) if self.wall else np.zeros(0, np.int8),
            "speed": cat(self.speed) if self.speed else np.zeros(0),
            "partner": cat(self.partner) if self.partner else np.zeros(0, np.int64),
        }
        order = np.argsort(got["time"], kind="stable")
        return {k: v[order] for k, v in got.items()}

    def clear(self) -> None:
        for entries in (self.time, self.particle, self.wall, self.speed, self.partner):
            entries.clear()
