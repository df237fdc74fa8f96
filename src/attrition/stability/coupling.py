"""Stability atlas of the coupling interval (Lim & Wang 2005, Eqs. 4, 10-16): DEM steps per
gas step, the drag held in between (``gas.coupling.hold = drag``).

Two sweeps of the project's own coupled step (:func:`attrition.conveying.cfd_dem.advance`,
the study's ``gas`` and ``dem.scene`` settings):

**Coupled run.** A reduced scene (``n_particles`` of the ``dem.scene`` spheres, inserted at its
seed, the study's pipe, grid and gas) run for ``steps`` DEM steps at each interval (1 to 500):
the flow diagnostics of :func:`attrition.conveying.development.flow_diagnostics` (solids and
slip velocity, mean pressure gradient, granular temperature), averaged over the samples taken
every ``sample`` DEM steps, against those of interval 1. Each interval runs guarded first (the
gas step's CFL check, ``gas.cfl``); where the guard refuses it is rerun with the check off
(``check_stability=False``) to see what the refused run would have done. A short run of a
reduced scene, not the developed 5 s one: the interval's error is that of the time
discretisation, which shows from the first steps (the run starts at the insertion, so its
diagnostics change fast, which makes it the harder test), and 1000 particles at interval 1 for
seconds would take hours.

**Held drag.** The explicit hold of the drag: over one interval of ``N`` DEM steps a particle
feels the drag evaluated at the start, ``F_k = F(w_{k-1})``, F the Di Felice drag (Eq. 10) of
the slip w. The DEM integrator (velocity Verlet, :mod:`attrition.dem.kernels`) opens each
chunk with the half kick of the previous chunk's acceleration, so over chunk k+1 the velocity
changes by ``dt/2 a_k + (N - 1/2) dt a_{k+1}``; linearised about the equilibrium slip w* (the
terminal velocity, F(w*) = m g) with ``tau_lin = m / F'(w*)`` and ``c = dt / tau_lin``,

    d_{k+1} = (1 - (N - 1/2) c) d_k - (c / 2) d_{k-1},

stable while both roots of ``z^2 - (1 - (N - 1/2) c) z + c / 2`` lie inside the unit circle:
by Jury's test, exactly while ``(N - 1) dt < 2 tau_lin``. So the bound is
``N* = 1 + 2 tau_lin / dt``, with ``tau_lin = m / (beta + w* dbeta/dw)``, smaller than the
drag response time ``tau = m / beta(w*)`` (the Stokes ``tau_p = rho_p d^2 / (18 mu_f)`` times
Di Felice's correction) because the drag grows faster than the slip. It is measured on one
particle in the study's uniform gas (frozen: the hold is the particle side's; the flow-rate
controller holds the mean gas velocity anyway), released at ``w* - d_0``: the amplification per
interval ``|d_{k+1} / d_k|`` over ``cycles`` intervals, against the dominant root above.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import xarray as xr

from attrition.conveying import cfd_dem, development
from attrition.dem import engine
from attrition.dem.scene import insert_particles
from attrition.dem.spheres import sphere_volume
from attrition.gas import GasError, coupling, init_gas
from attrition.gas.drag import drag_per_slip, terminal_velocity
from attrition.gas.state import GasStabilityError
from attrition.io.netcdf import variable
from attrition.io.settings import DemSceneSettings, GasSettings

__all__ = [
    "ACCURACY",
    "DIAGNOSTICS",
    "SECTIONS",
    "CouplingAtlasRanges",
    "atlas_from_settings",
    "coupled_sweep",
    "coupling_atlas",
    "held_drag_amplification",
    "held_drag_root",
    "linear_response_time",
]

SECTIONS = ("gas", "dem.scene")

ACCURACY = 0.01
"""Relative error of a diagnostic against interval 1 that counts as wrong."""

DIAGNOSTICS = {
    "solids_velocity": ("m s-1", "mean particle velocity along the pipe"),
    "slip_velocity": ("m s-1", "mean slip velocity, gas at the particle minus particle, z"),
    "pressure_gradient": ("Pa m-1", "mean pressure gradient -dP/dz"),
    "granular_temperature": ("m2 s-2", "granular temperature"),
}
"""The flow diagnostics compared (names of :func:`attrition.conveying.development.
flow_diagnostics`)."""


@dataclass(frozen=True)
class CouplingAtlasRanges:
    """What the coupling atlas sweeps: the coupled run's intervals, particles, DEM steps and
    sampling (steps), and the held-drag sweep's intervals and cycles."""

    intervals: tuple[int, ...]
    n_particles: int
    steps: int
    sample: int
    held_intervals: tuple[int, ...]
    cycles: int
    bisections: int = 6
    perturbation: float = 1.0e-4

    @classmethod
    def of_scale(cls, scale: str) -> CouplingAtlasRanges:
        if scale == "full":
            held = np.unique(np.round(np.geomspace(1.0, 2.0e5, 22)).astype(int))
            return cls(
                intervals=(1, 2, 5, 10, 20, 40, 50, 60, 75, 100, 150, 200, 250, 300, 500),
                n_particles=300,
                steps=6000,
                sample=3000,
                held_intervals=tuple(int(n) for n in held),
                cycles=6,
            )
        if scale == "reduced":
            return cls(
                intervals=(1, 10, 50, 100, 200),
                n_particles=60,
                steps=400,
                sample=200,
                held_intervals=(20000, 60000, 100000),
                cycles=4,
                bisections=2,
            )
        raise ValueError(f"scale must be 'full' or 'reduced', got {scale!r}")


# ------------------------------------------------------------------------------ coupled run


@dataclass(frozen=True)
class CoupledRun:
    """One interval of :func:`coupled_sweep`: the mean diagnostics (NaN where it failed),
    whether the guard refused it, and the error that stopped the unguarded run ('' if none)."""

    diagnostics: dict[str, float]
    refused: bool
    failure: str


def _interval_scene(scene: DemSceneSettings, gas: GasSettings, interval: int, n: int):
    small = dataclasses.replace(scene, n_particles=n)
    held = dataclasses.replace(gas, coupling=dataclasses.replace(gas.coupling, interval=interval))
    coupled = development.coupled_scene(small, held, restitution=float(scene.restitution_pp))
    return small, coupled


def _run(small, coupled, *, steps: int, sample: int, check_stability: bool) -> dict[str, float]:
    state = development.initial_state(small, coupled, seed=int(small.seed))
    rows = []
    for _ in range(steps // sample):
        state = cfd_dem.advance(state, coupled, n_steps=sample, check_stability=check_stability)
        rows.append(development.flow_diagnostics(coupled, state))
    means = {name: float(np.mean([row[name] for row in rows])) for name in DIAGNOSTICS}
    if not all(math.isfinite(v) for v in means.values()):
        raise FloatingPointError("the diagnostics are not finite")
    return means


def coupled_run(
    scene: DemSceneSettings,
    gas: GasSettings,
    interval: int,
    *,
    n_particles: int,
    steps: int,
    sample: int,
) -> CoupledRun:
    """The reduced coupled run at ``interval``: guarded, and unguarded where the guard refuses.
    ``steps`` and ``sample`` must be multiples of ``interval``."""
    small, coupled = _interval_scene(scene, gas, interval, n_particles)
    try:
        return CoupledRun(
            _run(small, coupled, steps=steps, sample=sample, check_stability=True), False, ""
        )
    except GasStabilityError:
        refused = True
    try:
        means = _run(small, coupled, steps=steps, sample=sample, check_stability=False)
        return CoupledRun(means, refused, "")
    except (GasError, engine.SimulationError, FloatingPointError, ValueError) as error:
        return CoupledRun(dict.fromkeys(DIAGNOSTICS, math.nan), refused, type(error).__name__)


def coupled_sweep(
    scene: DemSceneSettings, gas: GasSettings, ranges: CouplingAtlasRanges
) -> list[CoupledRun]:
    """:func:`coupled_run` at every interval of ``ranges``."""
    return [
        coupled_run(
            scene, gas, n, n_particles=ranges.n_particles, steps=ranges.steps, sample=ranges.sample
        )
        for n in ranges.intervals
    ]


# -------------------------------------------------------------------------------- held drag


@dataclass(frozen=True)
class ResponseTimes:
    """Of one particle at its terminal slip w* (m/s) in eps = 1: the Stokes tau_p, the drag
    response time m / beta(w*) and the linear one m / F'(w*) (s)."""

    slip: float
    stokes: float
    drag: float
    linear: float


def linear_response_time(scene: DemSceneSettings, gas: GasSettings) -> ResponseTimes:
    """The response times of a ``dem.scene`` sphere in the ``gas`` (eps = 1; F' by a central
    difference of the Di Felice drag ``beta(w) w``)."""
    d, rho_p = float(scene.diameter), float(scene.density)
    rho_f, mu = float(gas.fluid_density), float(gas.viscosity)
    mass = rho_p * float(sphere_volume(0.5 * d))
    w = terminal_velocity(d, rho_p, rho_f, mu, float(gas.gravity))
    h = 1.0e-6 * w

    def force(speed: float) -> float:
        return float(drag_per_slip(speed, 0.5 * d, 1.0, rho_f, mu)) * speed

    slope = (force(w + h) - force(w - h)) / (2.0 * h)
    beta = float(drag_per_slip(w, 0.5 * d, 1.0, rho_f, mu))
    return ResponseTimes(w, rho_p * d * d / (18.0 * mu), mass / beta, mass / slope)


def held_drag_root(interval: int, dt: float, tau_linear: float) -> float:
    """|z| of the dominant root of ``z^2 - (1 - (N - 1/2) c) z + c / 2`` (c = dt / tau_lin):
    the amplification per interval of the held drag (module docstring)."""
    c = dt / tau_linear
    roots = np.roots([1.0, -(1.0 - (interval - 0.5) * c), 0.5 * c])
    return float(np.max(np.abs(roots)))


def held_drag_bound(dt: float, tau_linear: float) -> float:
    """The interval N* = 1 + 2 tau_lin / dt above which the held drag is unstable."""
    return 1.0 + 2.0 * tau_linear / dt


def held_drag_amplification(
    scene: DemSceneSettings,
    gas: GasSettings,
    interval: int,
    *,
    cycles: int,
    perturbation: float = 1.0e-4,
) -> float:
    """Measured amplification per interval of a slip perturbation (``perturbation`` w*) of one
    particle in the study's uniform gas, the drag held ``interval`` DEM steps (geometric mean
    over the cycles after the first two)."""
    coupled = development.coupled_scene(scene, gas, restitution=float(scene.restitution_pp))
    gas_state = init_gas(coupled.gas)
    particles = insert_particles(
        coupled.particles,
        n_particles=1,
        diameter=float(scene.diameter),
        density=float(scene.density),
        seed=int(scene.seed),
    )
    particles.position[0] = (0.0, 0.0, 0.5 * coupled.particles.length)
    u, _ = coupling.gas_at_particles(coupled.gas.grid, gas_state, particles.position)
    slip = terminal_velocity(
        float(scene.diameter),
        float(scene.density),
        float(gas.fluid_density),
        float(gas.viscosity),
        float(gas.gravity),
    )
    settled = u[0, 2] - slip
    particles.velocity[0] = (0.0, 0.0, settled + perturbation * slip)
    drag = cfd_dem.fresh_drag(coupled, gas_state, particles)
    offsets = [perturbation * slip]
    for _ in range(cycles):
        engine.advance(particles, coupled.particles, n_steps=int(interval), external_force=drag)
        drag = cfd_dem.fresh_drag(coupled, gas_state, particles)
        offsets.append(float(particles.velocity[0, 2] - settled))
    ratios = np.abs(np.array(offsets[3:]) / np.array(offsets[2:-1]))
    return float(np.exp(np.mean(np.log(ratios))))


def measured_bound(
    intervals: np.ndarray,
    amplification: np.ndarray,
    measure: Callable[[int], float],
    bisections: int,
) -> tuple[int, int]:
    """The bracket ``(stable, unstable)`` of intervals around the first measured
    amplification >= 1, narrowed by ``bisections`` more measurements (``measure(N)``, the
    amplification at N); ``(-1, -1)`` when the sweep never reaches 1."""
    above = np.flatnonzero(amplification >= 1.0)
    if above.size == 0:
        return -1, -1
    k = int(above[0])
    low, high = (int(intervals[k - 1]), int(intervals[k])) if k else (0, int(intervals[0]))
    for _ in range(bisections):
        if high - low <= 1:
            break
        middle = (low + high) // 2
        if measure(middle) >= 1.0:
            high = middle
        else:
            low = middle
    return low, high


# ---------------------------------------------------------------------------------- the atlas


def _guard_interval(intervals: np.ndarray, refused: np.ndarray) -> float:
    """The smallest interval the guard refuses (NaN: none)."""
    return float(intervals[refused].min()) if refused.any() else float("nan")


def coupling_atlas(
    scene: DemSceneSettings, gas: GasSettings, ranges: CouplingAtlasRanges
) -> xr.Dataset:
    """Both sweeps of the module docstring over ``ranges`` (see
    :meth:`CouplingAtlasRanges.of_scale`)."""
    runs = coupled_sweep(scene, gas, ranges)
    intervals = np.array(ranges.intervals)
    refused = np.array([r.refused for r in runs])
    failed = np.array([bool(r.failure) for r in runs])
    data: dict[str, xr.Variable] = {}
    errors = []
    for name, (units, long_name) in DIAGNOSTICS.items():
        values = np.array([r.diagnostics[name] for r in runs])
        error = np.abs(values - values[0]) / abs(values[0])
        errors.append(error)
        data[name] = variable("interval", values, units, long_name)
        data[f"{name}_error"] = variable(
            "interval", error, "1", f"relative error against interval 1: {long_name}"
        )
    worst = np.max(np.array(errors), axis=0)
    wrong = failed | ~(worst <= ACCURACY)
    times = linear_response_time(scene, gas)
    dt = float(scene.time_step)
    held = np.array(ranges.held_intervals)

    def measure(n: int) -> float:
        return held_drag_amplification(
            scene, gas, n, cycles=ranges.cycles, perturbation=ranges.perturbation
        )

    measured = np.array([measure(int(n)) for n in held])
    stable, unstable = measured_bound(held, measured, measure, ranges.bisections)
    theory = np.array([held_drag_root(int(n), dt, times.linear) for n in held])
    data.update(
        worst_error=variable("interval", worst, "1", "largest relative error of the diagnostics"),
        guard_refuses=variable(
            "interval",
            refused.astype(np.int8),
            "1",
            "1 where the gas step's CFL check refuses the run",
        ),
        failed=variable(
            "interval",
            failed.astype(np.int8),
            "1",
            "1 where the unguarded run stopped (error or not finite)",
        ),
        failure_interval=variable(
            (),
            _guard_interval(intervals, wrong),
            "1",
            f"smallest interval that fails or is more than {ACCURACY:.0%} wrong",
        ),
        unstable_interval=variable(
            (), _guard_interval(intervals, failed), "1", "smallest interval whose run stopped"
        ),
        guard_interval=variable(
            (), _guard_interval(intervals, refused), "1", "smallest interval the CFL check refuses"
        ),
        held_amplification=variable(
            "held_interval", measured, "1", "measured amplification of the slip per interval"
        ),
        held_amplification_theory=variable(
            "held_interval", theory, "1", "dominant root of the held-drag recursion"
        ),
        held_bound_stable=variable(
            (), stable, "1", "largest interval measured stable below the bound"
        ),
        held_bound_unstable=variable(
            (), unstable, "1", "smallest interval measured unstable (amplification >= 1)"
        ),
        held_bound_theory=variable(
            (), held_drag_bound(dt, times.linear), "1", "N* = 1 + 2 tau_lin / dt"
        ),
        terminal_slip=variable((), times.slip, "m s-1", "terminal slip w*, eps = 1"),
        tau_stokes=variable((), times.stokes, "s", "Stokes response time rho_p d^2 / (18 mu_f)"),
        tau_drag=variable((), times.drag, "s", "drag response time m / beta(w*)"),
        tau_linear=variable((), times.linear, "s", "linear response time m / F'(w*)"),
        dem_time_step=variable((), dt, "s", "DEM time step"),
        configured_interval=variable((), int(gas.coupling.interval), "1", "gas.coupling.interval"),
    )
    ds = xr.Dataset(
        data,
        coords={
            "interval": variable("interval", intervals, "1", "DEM steps per gas step"),
            "held_interval": variable(
                "held_interval", held, "1", "DEM steps per drag evaluation (held-drag sweep)"
            ),
        },
    )
    ds.attrs.update(
        title="Stability atlas: the coupling interval (held drag)",
        equations=[
            "Eq. 4: m dv/dt = f_f + m g (f_f held over the interval)",
            "Eq. 10: f_f = beta(w) w, beta of Di Felice (1994)",
            "held drag: d_{k+1} = (1 - (N - 1/2) c) d_k - (c/2) d_{k-1}, c = dt / tau_lin",
            "bound: (N - 1) dt < 2 tau_lin, tau_lin = m / (beta + w dbeta/dw)",
        ],
        accuracy=ACCURACY,
        n_particles=ranges.n_particles,
        steps=ranges.steps,
        sample_steps=ranges.sample,
        cycles=ranges.cycles,
    )
    return ds


def atlas_from_settings(section: Callable[[str, type], object], *, scale: str) -> xr.Dataset:
    """The coupling atlas from the ``gas`` and ``dem.scene`` settings."""
    gas = section("gas", GasSettings)
    scene = section("dem.scene", DemSceneSettings)
    return coupling_atlas(scene, gas, CouplingAtlasRanges.of_scale(scale))
