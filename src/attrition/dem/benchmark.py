"""Benchmarks of the DEM engine: throughput on the paper's pipe, its split, and cost vs accuracy.

Throughput is counted in particle-steps per second: particles times steps over the seconds of
the stepping loop (after a warm-up call has compiled the kernels), and over the whole process
(import, compilation, set-up and stepping). The split times each part of a step alone, inside
compiled loops so that no Python call overhead is counted: the pair pass, the per-particle pass
without walls (integration) and with them (the difference is the walls), and list builds per
step (a build's time over the steps between builds in the full run).
"""

from __future__ import annotations

import math
import time

import numba
import numpy as np
import xarray as xr

from attrition.dem import kernels
from attrition.dem.contact import contact_time, damping_from_restitution
from attrition.dem.engine import advance, diagnostics
from attrition.dem.neighbours import build_neighbour_list
from attrition.dem.scene import Scene, insert_particles

__all__ = ["accuracy_sweep", "benchmark_scene", "split", "throughput", "throughput_dataset"]


def benchmark_scene(config: dict, n_particles: int) -> tuple[Scene, dict]:
    """The issue's benchmark scene, the pipe lengthened so the solid fraction stays the same."""
    b = config
    length = b["pipe_length"] * n_particles / b["n_particles"]
    scene = Scene(
        geometry="pipe",
        length=length,
        pipe_diameter=b["pipe_diameter"],
        periodic=True,
        stiffness_normal=b["stiffness_normal"],
        stiffness_tangential=b["stiffness_tangential"],
        friction=b["friction"],
        cohesion=b["cohesion"],
        restitution_pp=b["restitution_pp"],
        restitution_pw=b["restitution_pw"],
        tangential_damping_ratio=b["tangential_damping_ratio"],
        time_step=b["time_step"],
        gravity=tuple(b["gravity"]),
        skin=b["skin"],
    )
    insertion = {
        "n_particles": n_particles,
        "diameter": b["diameter"],
        "density": b["density"],
        "seed": b["seed"],
        "velocity_mean": tuple(b["velocity_mean"]),
        "velocity_spread": tuple(b["velocity_spread"]),
    }
    return scene, insertion


@numba.njit(cache=True)
def _loop_pairs(reps, dt, pos, vel, acc, accp, force, rad, mass, om, al, alp, torque, period,
                off, idx, ph, pt, params, busy, info, ratio):  # fmt: skip
    for _ in range(reps):
        kernels._pair_pass(
            dt, pos, vel, acc, accp, force, rad, mass, om, al, alp, torque, period, off, idx,
            ph, ph, pt, params, 3.0 * dt, busy, info, ratio,
        )  # fmt: skip
        force[:] = 0.0
        busy[:] = 0


@numba.njit(cache=True)
def _loop_particles(reps, dt, pos, vel, acc, accp, force, rad, mass, im, om, al, alp, torque,
                    ii, g, lo, hi, period, pipe, wh, wt, params, nl, busy, wall_eta, info,
                    ratio):  # fmt: skip
    for _ in range(reps):
        kernels._particle_pass(
            False, False, dt, 0.0, pos, vel, acc, accp, force, rad, mass, im, om, al, alp,
            torque, ii, g, None, lo, hi, period, pipe, None, wh, wt, None, None, None, None,
            None, params, nl, busy, wall_eta, 1.5 * dt * 12.0, info, ratio,
        )  # fmt: skip


def split(scene: Scene, state, *, steps: int) -> dict[str, float]:
    """Seconds per step of each part, on copies of ``state`` (which is left unchanged)."""
    s = state.copy()
    n = s.n_particles
    dt = scene.time_step
    force = np.zeros((n, 3))
    torque = np.zeros((n, 3))
    busy = np.zeros(n, np.uint8)
    info = np.zeros(kernels.N_INFO, np.int64)
    ratio = np.zeros(1)
    nl = s.neighbours
    period = scene.period()
    params = scene.params()
    pair_args = (
        dt, s.position, s.velocity, s.acceleration, s.acceleration_prev, force, s.radius,
        s.mass, s.angular_velocity, s.angular_acceleration, s.angular_acceleration_prev,
        torque, period, nl.offsets, nl.index, nl.pair_history, nl.pair_touch, params, busy,
        info, ratio,
    )  # fmt: skip
    _loop_pairs(1, *pair_args)
    t0 = time.perf_counter()
    _loop_pairs(steps, *pair_args)
    t_pairs = (time.perf_counter() - t0) / steps

    lo, hi = scene.wrap_bounds()
    timings = {}
    for label, pipe in (("with_walls", scene.pipe_array()), ("no_walls", None)):
        c = state.copy()
        part_args = (
            dt, c.position, c.velocity, c.acceleration, c.acceleration_prev, force, c.radius,
            c.mass, 1.0 / c.mass, c.angular_velocity, c.angular_acceleration,
            c.angular_acceleration_prev, torque, 1.0 / c.inertia,
            np.asarray(scene.gravity, dtype=np.float64), lo, hi, period, pipe,
            c.wall_history, c.wall_touch, params, c.neighbours.bookkeeping, busy,
            2.0 * params[kernels.P_BETA_PW] * np.sqrt(c.mass * params[kernels.P_KN]), info, ratio,
        )  # fmt: skip
        _loop_particles(1, *part_args)
        t0 = time.perf_counter()
        _loop_particles(steps, *part_args)
        timings[label] = (time.perf_counter() - t0) / steps

    glo, ghi = scene.grid_bounds()
    builds = max(steps // 50, 3)
    build_neighbour_list(s.position, s.radius, scene.skin, glo, ghi, period, nl.index.size + 16)
    t0 = time.perf_counter()
    for _ in range(builds):
        build_neighbour_list(s.position, s.radius, scene.skin, glo, ghi, period, nl.index.size + 16)
    t_build = (time.perf_counter() - t0) / builds
    return {
        "pairs": t_pairs,
        "integration": timings["no_walls"],
        "walls": max(timings["with_walls"] - timings["no_walls"], 0.0),
        "build": t_build,
    }


def throughput(
    scene: Scene, insertion: dict, *, steps: int, threads: int, warmup_steps: int = 50
) -> dict[str, float]:
    """Particle-steps per second of one run: stepping loop after warm-up, and whole process."""
    process_start = time.perf_counter()
    numba.set_num_threads(threads)
    state = insert_particles(scene, **insertion)
    advance(state, scene, n_steps=warmup_steps)
    rebuilds_before = state.neighbours.rebuilds
    t0 = time.perf_counter()
    advance(state, scene, n_steps=steps)
    loop = time.perf_counter() - t0
    n = state.n_particles
    d = diagnostics(state, scene)
    parts = split(scene, state, steps=max(steps // 20, 200))
    rebuilds = state.neighbours.rebuilds - rebuilds_before
    return {
        "loop_rate": n * steps / loop,
        "process_rate": n * (steps + warmup_steps) / (time.perf_counter() - process_start),
        "loop_seconds": loop,
        "rebuild_interval": steps / max(rebuilds, 1),
        "pairs_listed_per_particle": state.neighbours.index.size / n,
        "pair_contacts_per_particle": d["pair_contacts"] / n,
        "split_pairs": parts["pairs"],
        "split_integration": parts["integration"],
        "split_walls": parts["walls"],
        "split_neighbours": parts["build"] * rebuilds / steps,
    }


def throughput_dataset(results: dict[tuple[int, int], dict[str, float]]) -> xr.Dataset:
    """Dataset over (n_particles, threads) of :func:`throughput` results."""
    ns = sorted({k[0] for k in results})
    ts = sorted({k[1] for k in results})
    meta = {
        "loop_rate": ("1/s", "particle-steps per second, stepping loop after JIT warm-up"),
        "process_rate": ("1/s", "particle-steps per second, whole process"),
        "loop_seconds": ("s", "seconds of the stepping loop"),
        "rebuild_interval": ("1", "steps between neighbour-list builds"),
        "pairs_listed_per_particle": ("1", "Verlet-list pairs per particle"),
        "pair_contacts_per_particle": ("1", "particle-particle contacts per particle, at the end"),
        "split_pairs": ("s", "seconds per step in the pair pass"),
        "split_integration": ("s", "seconds per step in the per-particle pass without walls"),
        "split_walls": ("s", "seconds per step added by the pipe wall"),
        "split_neighbours": ("s", "seconds per step of neighbour-list builds (amortised)"),
    }
    data = {}
    for name, (units, long_name) in meta.items():
        arr = np.full((len(ns), len(ts)), np.nan)
        for (n, t), r in results.items():
            arr[ns.index(n), ts.index(t)] = r[name]
        data[name] = (("n_particles", "threads"), arr, {"units": units, "long_name": long_name})
    return xr.Dataset(
        data,
        coords={
            "n_particles": ("n_particles", ns, {"units": "1", "long_name": "number of particles"}),
            "threads": ("threads", ts, {"units": "1", "long_name": "Numba threads"}),
        },
    )


def _two_sphere_impact(e: float, dt_fraction: float, wall: bool, k: float = 1000.0):
    """Head-on impact at 1 m/s; returns (measured e, contact duration, analytic t_c, dt)."""
    r = 1.4e-3
    density = 1000.0
    m = density * 4.0 / 3.0 * math.pi * r**3
    m_eff = m if wall else 0.5 * m
    eta = damping_from_restitution(e, m_eff, k)
    t_c = contact_time(k, m_eff, eta)
    dt = t_c * dt_fraction
    common = {
        "stiffness_normal": k, "friction": 0.0, "cohesion": 0.0, "restitution_pp": e,
        "restitution_pw": e, "time_step": dt, "gravity": (0.0, 0.0, 0.0), "skin": r,
    }  # fmt: skip
    from attrition.dem.scene import new_state

    if wall:
        scene = Scene(
            geometry="pipe", length=0.05, pipe_diameter=0.04, periodic=False, bottom_wall=True,
            **common,
        )  # fmt: skip
        pos = np.array([[0.0, 0.0, r + 0.37 * dt]])
        vel = np.array([[0.0, 0.0, -1.0]])
    else:
        scene = Scene(geometry="box", length=0.03, box_width=0.03, **common)
        gap = 0.37 * dt
        pos = np.array([[0.015, 0.015, 0.015 - r - gap / 2], [0.015, 0.015, 0.015 + r + gap / 2]])
        vel = np.array([[0.0, 0.0, 0.5], [0.0, 0.0, -0.5]])
    state = new_state(scene, pos, vel, np.full(len(pos), r), density)
    n_steps = round(3.0 * t_c / dt)
    touching = []
    for _ in range(n_steps):
        advance(state, scene, n_steps=1)
        if wall:
            touching.append(state.position[0, 2] < r)
        else:
            touching.append(state.position[1, 2] - state.position[0, 2] < 2 * r)
    if wall:
        e_measured = state.velocity[0, 2] / 1.0
    else:
        e_measured = (state.velocity[1, 2] - state.velocity[0, 2]) / 1.0
    duration = float(np.count_nonzero(touching)) * dt
    return e_measured, duration, t_c, dt


def accuracy_sweep(restitutions: list[float], fractions: list[float]) -> xr.Dataset:
    """Restitution error against dt / t_c (particle-wall head-on impact)."""
    err = np.zeros((len(restitutions), len(fractions)))
    for a, e in enumerate(restitutions):
        for b, f in enumerate(fractions):
            measured, _, _, _ = _two_sphere_impact(e, f, wall=True)
            err[a, b] = abs(measured - e) / e
    return xr.Dataset(
        {
            "restitution_error": (
                ("restitution", "dt_fraction"),
                err,
                {"units": "1", "long_name": "relative error of the coefficient of restitution"},
            )
        },
        coords={
            "restitution": (
                "restitution",
                restitutions,
                {"units": "1", "long_name": "requested e"},
            ),
            "dt_fraction": ("dt_fraction", fractions, {"units": "1", "long_name": "dt / t_c"}),
        },
    )
