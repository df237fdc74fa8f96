"""Synthetic size distributions for the fit-psd tests: a two-mode feed attrited by Eq. 1.

The feed holds 35 % of its mass between 0.2 and 0.3 d0 and 65 % between 0.7 d0 and d0
(piecewise linear cumulative distribution, kinks at 0.2, 0.3 and 0.7). Its later distributions
are the exact solution at ``D_TRUE``, sampled on ``sizes`` (log-spaced, as a laser-diffraction
instrument reports them) with optional multiplicative noise.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from attrition.literature.psd import SizeDistributions
from attrition.model import initial_profile

D_TRUE = 2e-4  # 1/s
D0_UM = 500.0  # d0 in um
FEED_X = np.array([0.2, 0.3, 0.7, 1.0])
FEED_W = np.array([0.0, 0.35, 0.35, 1.0])
TIMES = np.array([0.0, 30.0, 60.0, 120.0, 240.0, 480.0, 960.0, 1920.0])  # s


def sizes(n: int = 80) -> np.ndarray:
    """``n`` log-spaced sizes from 0.01 to 0.9 d0, and d0 itself (dimensionless)."""
    return np.append(np.geomspace(0.01, 0.9, n), 1.0)


def distributions(x: np.ndarray, times: np.ndarray = TIMES, noise: float = 0.0, seed: int = 0):
    """(k, m) W at ``times`` and sizes ``x``: exact, times (1 + noise N(0, 1)) below d0; the
    t = 0 row and the fraction 1 at d0 are exact."""
    w0 = initial_profile.initial_weight_fraction(x, FEED_X, FEED_W)
    exact = initial_profile.weight_fraction(x, times, D_TRUE, x, w0)
    rng = np.random.default_rng(seed)
    noisy = exact * (1.0 + noise * rng.standard_normal(exact.shape))
    noisy[0] = w0
    noisy[:, x >= 1.0] = 1.0
    return noisy


def as_data(x: np.ndarray, fraction: np.ndarray, times: np.ndarray = TIMES) -> SizeDistributions:
    """The arrays as the reader would give them (d0 = D0_UM um)."""
    return SizeDistributions(
        time=times,
        size=x * D0_UM * 1e-6,
        fraction=fraction,
        line=np.zeros(fraction.shape, dtype=np.int64),
        d0=D0_UM * 1e-6,
        source="<synthetic>",
        time_units="s",
        size_units="um",
        fraction_units="1",
    )


def write_csv(path: Path, x: np.ndarray, fraction: np.ndarray, times: np.ndarray = TIMES,
              time_scale: float = 1.0) -> Path:  # fmt: skip
    """The long-form CSV of the distributions (sizes in um, times divided by ``time_scale``)."""
    lines = ["# synthetic two-mode feed attrited by Eq. 1", "time,size,cumulative_undersize"]
    for k, t in enumerate(times):
        for xi, w in zip(x, fraction[k], strict=True):
            lines.append(f"{float(t) / time_scale!r},{float(xi) * D0_UM!r},{float(w)!r}")
    path.write_text("\n".join(lines) + "\n")
    return path
