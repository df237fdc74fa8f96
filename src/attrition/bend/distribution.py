"""The simulated size distribution of a bend run against Eq. 2, and W' by its three readings.

Eq. 2 of Lim & Wang (2005) is the whole cumulative size distribution ``W(x, t)``: the mass
fraction of particles of size at most ``x = d / d_o`` (``d_o`` the feed size, here the largest
initial diameter). A bend run knows every body's size at every time: the mothers (what chipping
has left of them; a fragmented mother is gone, her mass in her pieces) and the pieces (chips,
fragments, remainders) with the time each formed, so ``W(x, t)`` is rebuilt from a run's file
(its initial diameters and its piece log), mass for mass.

W' then has three readings:

``fines``      the mass of chips and fragments over the initial mass (the bend's own W'(t),
               :data:`attrition.bend.fragments.ATTRITED_FRACTION_DEFINITION`);
``mean_size``  the integral of ``W`` over ``0 <= x <= 1``, Eq. 3's own definition of W', which for
               a distribution on [0, 1] is exactly ``1 -`` the mass-weighted mean of ``x``;
``sieve``      the mass below a sieve size ``x_s`` (what a shear-cell or fluidised-bed experiment
               weighs).

They differ because a chip leaves a mother at x just below 1 (counted by ``fines``, barely by
``mean_size``) and a piece lands at a small but finite x (fully counted by ``fines`` and
``sieve``, only as 1 - x by ``mean_size``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Final

import numpy as np
import xarray as xr
from numpy.typing import ArrayLike, NDArray

from attrition.bend.breakage import FRAGMENT
from attrition.model import weight_fraction

__all__ = [
    "READINGS",
    "Population",
    "cumulative_undersize",
    "eq2_comparison",
    "population",
    "readings",
]

#: the readings of W' (module docstring), in the order of the ``reading`` dimension
READINGS: Final = ("fines", "mean_size", "sieve")


@dataclass(frozen=True)
class Population:
    """Every body of a bend run at one time: sizes ``x = d / d_o`` (1) and masses (kg)."""

    x: NDArray[np.float64]
    mass: NDArray[np.float64]


def population(run: xr.Dataset, time: float) -> Population:
    """The mothers and the pieces of a bend ``run`` (a file of :func:`attrition.bend.run_bend`
    with ``initial_diameter``) at ``time`` (s since the wall), each with its size and mass.

    The initial masses share out the run's ``initial_mass`` as d^3 (one density); a mother's
    size follows her mass, ``x = (d / d_o) (m / m_initial)^(1/3)``; pieces formed after ``time``
    are still part of their mother."""
    diameter = np.asarray(run["initial_diameter"].values, dtype=float)
    d_o = float(diameter.max())
    initial = float(run.attrs["initial_mass"]) * diameter**3 / np.sum(diameter**3)
    formed = np.asarray(run["piece_time"].values, dtype=float) <= time
    parent = np.asarray(run["piece_parent"].values, dtype=np.intp)[formed]
    piece_mass = np.asarray(run["piece_mass"].values, dtype=float)[formed]
    lost = np.bincount(parent, weights=piece_mass, minlength=diameter.size)
    fragmented = np.asarray(run["piece_mode"].values)[formed] == FRAGMENT
    gone = np.bincount(parent[fragmented], minlength=diameter.size) > 0
    left = np.where(gone, 0.0, np.clip(initial - lost, 0.0, None))
    mother_x = diameter / d_o * np.cbrt(left / initial)
    piece_x = np.asarray(run["piece_diameter"].values, dtype=float)[formed] / d_o
    keep = left > 0
    return Population(
        x=np.concatenate((mother_x[keep], piece_x)), mass=np.concatenate((left[keep], piece_mass))
    )


def cumulative_undersize(bodies: Population, x: ArrayLike) -> NDArray[np.float64]:
    """W(x): the mass fraction of bodies of size at most ``x`` (1), at each ``x``."""
    order = np.argsort(bodies.x, kind="stable")
    sizes = bodies.x[order]
    cumulative = np.concatenate(([0.0], np.cumsum(bodies.mass[order])))
    index = np.searchsorted(sizes, np.asarray(x, dtype=float), side="right")
    return cumulative[index] / cumulative[-1]


def readings(
    run: xr.Dataset, times: ArrayLike, *, sieve_size: float
) -> dict[str, NDArray[np.float64]]:
    """W' at ``times`` (s) by each of :data:`READINGS` (module docstring); ``sieve_size`` is x_s
    (a fraction of d_o)."""
    if not 0 < sieve_size <= 1:
        raise ValueError(f"sieve_size must lie in (0, 1] (a fraction of d_o), got {sieve_size!r}")
    initial_mass = float(run.attrs["initial_mass"])
    out = {name: np.empty(np.size(times)) for name in READINGS}
    piece_time = np.asarray(run["piece_time"].values, dtype=float)
    piece_mass = np.asarray(run["piece_mass"].values, dtype=float)
    for k, t in enumerate(np.asarray(times, dtype=float)):
        bodies = population(run, float(t))
        total = float(np.sum(bodies.mass))
        out["fines"][k] = float(np.sum(piece_mass[piece_time <= t])) / initial_mass
        out["mean_size"][k] = 1.0 - float(np.sum(bodies.mass * bodies.x)) / total
        out["sieve"][k] = float(np.sum(bodies.mass[bodies.x < sieve_size])) / total
    return out


def eq2_comparison(
    bodies: Population, time: float, D: float, x: ArrayLike
) -> tuple[NDArray[np.float64], NDArray[np.float64], float]:
    """The simulated W(x) of ``bodies`` at ``x``, Eq. 2's W(x, t; D) there (``time`` in s, D in
    1/s) and the largest |difference| over ``x`` (1): how far the simulated size distribution is
    from Eq. 2 at the run's D. Without a D (NaN) the last two are NaN."""
    grid = np.asarray(x, dtype=float)
    simulated = cumulative_undersize(bodies, grid)
    if not np.isfinite(D):
        return simulated, np.full_like(grid, np.nan), float("nan")
    model = np.asarray(weight_fraction(grid, time, D), dtype=float)
    return simulated, model, float(np.max(np.abs(simulated - model)))
