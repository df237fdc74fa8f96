"""Progress lines of long runs: where the run is, how it goes, and about when it will end.

``label: t = 0.52 of 5 s, solids 9.1 m/s, 49 s left`` on stderr (or to any callable), at most
once every ``every`` seconds of wall time.
"""

from __future__ import annotations

import sys
import time as _time
from collections.abc import Callable

__all__ = ["Progress", "Reporter", "reporter"]

Reporter = Callable[[str], None]


def reporter(progress: Reporter | bool | None) -> Reporter:
    """The function that prints progress: ``progress`` itself, or a line on stderr (``True``
    or ``None``), or nothing (``False``)."""
    if progress is False:
        return lambda line: None
    if progress is None or progress is True:
        return lambda line: print(line, file=sys.stderr, flush=True)
    return progress


class Progress:
    """Reports a run's simulated time, extra quantities and the wall time left.

    ``end`` is the simulated time (s) at which the run stops; the time left is extrapolated from
    the wall time spent on the part done since this object was made (so a resumed run's estimate
    counts only its own part).
    """

    def __init__(
        self, label: str, *, start: float, end: float, say: Reporter, every: float = 10.0
    ) -> None:
        self.label, self.start, self.end, self.say, self.every = label, start, end, say, every
        self._wall_start = self._last = _time.perf_counter()

    def update(self, time: float, **extras: str) -> None:
        """Report at simulated ``time`` (s) if ``every`` seconds have passed since the last line;
        ``extras`` are shown as ``name value`` (already formatted)."""
        now = _time.perf_counter()
        if now - self._last <= self.every:
            return
        self._last = now
        done = (time - self.start) / max(self.end - self.start, 1e-300)
        left = (now - self._wall_start) * (1.0 - done) / done if done > 0 else float("inf")
        parts = [f"t = {time:.4g} of {self.end:.4g} s"]
        parts += [f"{name.replace('_', ' ')} {value}" for name, value in extras.items()]
        self.say(f"{self.label}: {', '.join(parts)}, {left:.0f} s left")
