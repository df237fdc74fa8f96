"""A developed state carried over to other springs at the bend's start (the realism stage's
shortcut: a bend with stiff or Hertz contacts of a state developed with the paper's soft ones).

A state developed with soft springs holds contacts at soft-spring overlaps: the developed
states of the study (k_n = 1000 N/m, U = 20 m/s) hold 132-396 particles on the pipe wall
(first seed) and a few touching pairs, the deepest at 0.023-0.050 radii (the realism stage's
``carried_over_largest_overlap_before``, 2026-12-22). Under k_n = 1e6 N/m such an overlap
would store a thousand times its energy and fire the particle off at about 10 m/s. So each
contact is moved to the overlap that stores the same elastic energy under the new springs,
``E_new(delta_new) = E_old(delta_old)`` (linear: ``k delta^2 / 2``; Hertz: ``8/15 E* sqrt(R*)
delta^{5/2}``, :func:`attrition.dem.hertz.elastic_energy`): a particle on the pipe wall moves
along its radius, the two particles of a pair each half the change along their normal (three
passes, each towards the targets set by the first overlaps, for a particle that touches
several). The tangential springs are scaled to keep their energy, ``xi_new = xi sqrt(k_t,old /
k_t,new)``. Velocities are kept, so the kinetic energy is too.
The realism stage judges the shortcut by developing and bending at one stiffness as well.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass

import numpy as np
import xarray as xr

from attrition.dem.hertz import HertzMaterial
from attrition.dem.scene import ContactLaw, Scene
from attrition.dem.state import ParticleState
from attrition.io.settings import DemSettings, section

__all__ = ["CarryOver", "carry_over", "developed_springs", "same_springs"]

PASSES = 3
"""Passes over the pair contacts (each moves every pair towards its target overlap)."""


@dataclass(frozen=True)
class CarryOver:
    """What :func:`carry_over` did: the contacts moved and the deepest overlap (radii of the
    smaller particle) before and after."""

    wall_contacts: int
    pair_contacts: int
    largest_before: float
    largest_after: float


def developed_springs(developed: xr.Dataset) -> tuple[float, float, HertzMaterial | None]:
    """``(k_n, k_t, material)`` the developed state was made with, from its ``config``
    attribute (``material`` None for the linear law)."""
    config = json.loads(developed.attrs["config"])
    dem = section(config, "dem", DemSettings, source="the developed state's config")
    law = ContactLaw.from_settings(dem)
    return float(dem.scene.stiffness_normal), float(dem.scene.stiffness_tangential), law.material


def same_springs(scene: Scene, springs: tuple[float, float, HertzMaterial | None]) -> bool:
    """Whether ``scene``'s contacts are the ``springs`` of :func:`developed_springs`."""
    k_n, k_t, material = springs
    if scene.material is not None or material is not None:
        return scene.material == material
    return scene.stiffness_normal == k_n and scene.stiffness_tangential == k_t


def _energy(delta: np.ndarray, r_eff: np.ndarray, k_n: float, material) -> np.ndarray:
    """Elastic energy (J) of contacts at overlaps ``delta`` (m) under linear springs ``k_n`` or
    the Hertz law of ``material``."""
    if material is None:
        return 0.5 * k_n * delta**2
    return 8.0 / 15.0 * material.effective_modulus * np.sqrt(r_eff) * delta**2.5


def _overlap(energy: np.ndarray, r_eff: np.ndarray, k_n: float, material) -> np.ndarray:
    """The overlap (m) that stores ``energy`` (J): the inverse of :func:`_energy`."""
    if material is None:
        return np.sqrt(2.0 * energy / k_n)
    return (15.0 * energy / (8.0 * material.effective_modulus * np.sqrt(r_eff))) ** 0.4


def _tangential(delta: np.ndarray, r_eff: np.ndarray, k_t: float, material) -> np.ndarray:
    """Tangential stiffness (N/m) at the overlaps: ``k_t``, or Mindlin's ``8 G* sqrt(R* delta)``."""
    if material is None:
        return np.full(delta.shape, k_t)
    return 8.0 * material.effective_shear_modulus * np.sqrt(r_eff * delta)


def _pairs(state: ParticleState) -> tuple[np.ndarray, np.ndarray]:
    """The listed pairs ``(i, j)`` of the state's neighbour list and their list entries."""
    nl = state.neighbours
    rows = np.repeat(np.arange(state.n_particles), np.diff(nl.offsets))
    return np.stack([rows, nl.index]), np.arange(nl.index.size)


def _separation(state: ParticleState, i: np.ndarray, j: np.ndarray, period: float):
    d = state.position[j] - state.position[i]
    if math.isfinite(period):
        d[:, 2] -= period * np.round(d[:, 2] / period)
    return d, np.linalg.norm(d, axis=1)


def carry_over(
    state: ParticleState,
    source: tuple[float, float, HertzMaterial | None],
    target: Scene,
) -> CarryOver:
    """Move ``state``'s pipe-wall and pair contacts, made under the ``source`` springs
    (:func:`developed_springs`), to the overlaps that store the same energy under ``target``'s
    contact law, and scale their tangential springs alike (module docstring); in place. The
    state must be a developed (periodic) one and ``target`` its pipe; the neighbour list is
    left as it is, to be rebuilt as the wall is imposed (:func:`attrition.bend.run.
    impose_wall`)."""
    k_old, kt_old, mat_old = source
    k_new, kt_new, mat_new = target.stiffness_normal, target.stiffness_tangential, target.material
    r = state.radius
    period = target.length  # the state is still periodic: the wall is imposed after
    # the pipe wall
    rho = np.hypot(state.position[:, 0], state.position[:, 1])
    delta = rho + r - target.half_width()
    on_wall = np.flatnonzero(delta > 0.0)
    largest_before = float(np.max(delta[on_wall] / r[on_wall], initial=0.0))
    new = _overlap(_energy(delta[on_wall], r[on_wall], k_old, mat_old), r[on_wall], k_new, mat_new)
    shrink = (rho[on_wall] - (delta[on_wall] - new)) / rho[on_wall]
    state.position[on_wall, :2] *= shrink[:, None]
    if state.wall_history is not None:
        scale = np.sqrt(
            _tangential(delta[on_wall], r[on_wall], kt_old, mat_old)
            / _tangential(new, r[on_wall], kt_new, mat_new)
        )
        state.wall_history[on_wall, 0, :] *= scale[:, None]
    largest_after = float(np.max(new / r[on_wall], initial=0.0))
    # the pairs
    (i, j), entry = _pairs(state)
    _, dist = _separation(state, i, j, period)
    overlap = r[i] + r[j] - dist
    touching = overlap > 0.0
    i, j, entry, overlap = i[touching], j[touching], entry[touching], overlap[touching]
    r_eff = r[i] * r[j] / (r[i] + r[j])
    smaller = np.minimum(r[i], r[j])
    largest_before = max(largest_before, float(np.max(overlap / smaller, initial=0.0)))
    wanted = _overlap(_energy(overlap, r_eff, k_old, mat_old), r_eff, k_new, mat_new)
    for _ in range(PASSES):
        d, dist = _separation(state, i, j, period)
        move = 0.5 * ((r[i] + r[j] - dist) - wanted)
        step = (move / dist)[:, None] * d
        np.add.at(state.position, i, -step)
        np.add.at(state.position, j, step)
    if math.isfinite(period):
        state.position[:, 2] %= period
    pair_history = state.neighbours.pair_history
    if pair_history is not None and entry.size:
        scale = np.sqrt(
            _tangential(overlap, r_eff, kt_old, mat_old)
            / _tangential(wanted, r_eff, kt_new, mat_new)
        )
        pair_history[entry] *= scale[:, None]
    largest_after = max(largest_after, float(np.max(wanted / smaller, initial=0.0)))
    return CarryOver(int(on_wall.size), int(entry.size), largest_before, largest_after)
