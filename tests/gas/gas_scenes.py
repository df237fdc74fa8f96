"""Shared small scenes of the gas tests."""

from __future__ import annotations

import numpy as np


def random_particles(rng: np.random.Generator, n: int, radius: float, length: float, r_p: float):
    """``n`` particle centres spread over a pipe of ``radius`` and ``length`` (m), at least one
    particle radius ``r_p`` from the wall."""
    r = np.sqrt(rng.uniform(0.0, (radius - r_p) ** 2, n))
    angle = rng.uniform(0.0, 2.0 * np.pi, n)
    return np.column_stack([r * np.cos(angle), r * np.sin(angle), rng.uniform(0.0, length, n)])
