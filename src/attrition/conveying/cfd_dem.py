"""CFD-DEM: the DEM particles (Eqs. 4-9) two-way coupled with the gas (Eqs. 10-16).

A coupled step is ``interval`` DEM steps with the drag on each particle held (Eq. 4's f_f, an
external force of :func:`attrition.dem.engine.advance`), then one gas step of ``interval * dt``
with the porosity and the particles' reaction F of that instant (Eqs. 15-16), then the Di Felice
drag (Eqs. 10-14) evaluated afresh from the new gas. Holding the drag is the "drag" option of
:class:`attrition.gas.coupling.CouplingParameters`: the particles' drag response time
(m / beta, about 0.5 s for the paper's 2.8 mm spheres in air) is thousands of gas steps.
The exchange is two compiled passes over the particles: eps and F together before the gas step
(:func:`attrition.gas.coupling.cell_fields`), and the drag after it with the cells the first
pass found (the particles do not move in between); the drag cannot join the first pass, since
it needs the new gas.

Threads: ``parallel=True`` runs the DEM's per-particle pass on Numba's threads only from
:data:`PARALLEL_MIN_PARTICLES` particles on (:func:`threaded`); results are the same bit for bit.

A scene without gas (``gas=None``) runs the DEM alone and does no coupling work at all.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from attrition.dem import engine
from attrition.dem.scene import Scene
from attrition.dem.state import ParticleState
from attrition.gas import GasModel, GasState, GasStepInfo, coupling, gas_step, init_gas

__all__ = ["PARALLEL_MIN_PARTICLES", "CoupledScene", "CoupledState", "advance", "start", "threaded"]

PARALLEL_MIN_PARTICLES = 5000
"""Fewest particles for which ``advance(..., parallel=True)`` runs the DEM's per-particle pass
on Numba's threads; with fewer it runs serially (the same result bit for bit either way), so
that asking for threads is never slower. Measured on the 2-core machine (DEM benchmark scene,
2 threads against 1 over the same window of the *developed* flow, a quarter of the particles in
lasting wall contact): 0.84x at 1e3 particles, 1.05x at 1e4, 1.04x at 1e5 (the benchmark that
timed from the insertion, an almost wall-contact-free flow, had reported 1.54-1.76x from 1e4).
The gain is small because ``sort_particles`` puts the near-wall particles first, so the first
thread gets nearly all the wall work (a sort by cell alone gave 1.3x in one trial): a load
balance left for later. On a busy machine threads lose at any size (a worker waits for a
descheduled one: the coupled step of 1,000 particles took 6x longer on 2 threads than on 1 while
other jobs ran)."""


@dataclass(frozen=True)
class CoupledScene:
    """The fixed parameters of a coupled run.

    particles : the DEM scene (geometry, contact law, time step dt in s).
    gas : the gas model (grid and parameters), or None for particles alone.
    interval : DEM steps per gas step (the gas step is ``interval * dt``).
    """

    particles: Scene
    gas: GasModel | None = None
    interval: int = 10

    def __post_init__(self) -> None:
        if int(self.interval) != self.interval or self.interval < 1:
            raise ValueError(f"interval must be an integer >= 1, got {self.interval!r}")
        if self.gas is not None:
            grid = self.gas.grid
            if abs(grid.length - self.particles.length) > 1e-12 * grid.length:
                raise ValueError(
                    f"gas grid length {grid.length!r} m differs from the pipe length "
                    f"{self.particles.length!r} m"
                )

    @property
    def gas_time_step(self) -> float:
        """s."""
        return self.interval * self.particles.time_step


@dataclass
class CoupledState:
    """The state of a coupled run.

    particles : the DEM state (positions, velocities, contact histories, time).
    gas : the gas state, or None without gas.
    drag : (N, 3) N, the drag held on each particle until the next gas step.
    gas_info : diagnostics of the last gas step (None before the first).
    """

    particles: ParticleState
    gas: GasState | None
    drag: np.ndarray
    gas_info: GasStepInfo | None = field(default=None)


def fresh_drag(
    scene: CoupledScene,
    gas: GasState | None,
    particles: ParticleState,
    cells: coupling.ParticleCells | None = None,
    *,
    check_stability: bool = False,
) -> np.ndarray:
    """Drag of the gas on every particle now, N, shape (N, 3); zero without gas (also after
    particles were added or changed between chunks). ``cells``: the particles' cells at their
    present positions (:func:`attrition.gas.coupling.cell_fields`), if known.
    ``check_stability``: refuse a coupling interval over which this drag, held, is unstable
    (:func:`check_held_drag`)."""
    if gas is None or scene.gas is None:
        return np.zeros_like(particles.position)
    drag, beta = coupling.particle_drag(
        scene.gas, gas, particles.position, particles.velocity, particles.radius, cells
    )
    if check_stability:
        check_held_drag(scene, beta, particles.mass)
    return drag


def check_held_drag(scene: CoupledScene, beta: np.ndarray, mass: np.ndarray) -> None:
    """Refuse a coupling interval over which the held drag is unstable.

    The drag held over the ``interval`` DEM steps of velocity Verlet (each chunk opens with the
    previous chunk's half kick) is stable exactly while (interval - 1) dt < 2 tau_lin, with
    tau_lin = m / (beta + w dbeta/dw) the particle's linear drag response time (the stability
    atlas, ``attrition stability-atlas coupling``, measures it to 1 %). For the Di Felice law
    beta <= beta + w dbeta/dw <= 2 beta, so tau_lin >= m / (2 beta), and this refuses
    (interval - 1) dt beta / m >= 1 (beta [N] kg/s, mass [N] kg): a margin of at least 1 on the
    exact bound. For the study's 2.8 mm spheres m / beta is about 0.7 s, some 1000 gas steps;
    it binds for particles below about 10 micrometres.
    """
    if scene.interval == 1 or beta.size == 0:
        return
    rate = float(np.max(beta / mass))
    held = (scene.interval - 1) * scene.particles.time_step
    if held * rate >= 1.0:
        raise ValueError(
            f"coupling interval {scene.interval} holds the drag for {held:.3g} s, at least the "
            f"shortest drag response time m/beta = {1.0 / rate:.3g} s of a particle: the held "
            "drag would be unstable; shorten gas.coupling.interval"
        )


def start(scene: CoupledScene, particles: ParticleState) -> CoupledState:
    """A coupled state from particles: the gas at its superficial velocity through them."""
    if scene.gas is None:
        return CoupledState(particles, None, np.zeros_like(particles.position))
    grid = scene.gas.grid
    porosity = coupling.porosity_field(grid, particles.position, particles.radius)
    gas = init_gas(scene.gas, porosity)
    return CoupledState(particles, gas, fresh_drag(scene, gas, particles, check_stability=True))


def advance(
    state: CoupledState,
    scene: CoupledScene,
    *,
    n_steps: int,
    impacts: engine.ImpactLog | None = None,
    failure_checkpoint=None,
    timers: dict[str, float] | None = None,
    parallel: bool = False,
    check_stability: bool = True,
    largest_overlap: np.ndarray | None = None,
) -> CoupledState:
    """Advance ``n_steps`` DEM steps (a multiple of ``scene.interval`` when there is gas).
    ``largest_overlap`` (float64, shape (1,)) receives the largest overlap met, in radii of the
    smaller particle (:func:`attrition.dem.engine.advance`).

    The particle state is advanced in place; the returned state holds the new gas and drag.
    ``timers`` (benchmarks only) accumulates wall seconds under ``particles``, ``gas`` and
    ``coupling``. ``parallel`` runs the DEM's per-particle pass on Numba's threads where that
    pays (:func:`threaded`). ``check_stability=False`` skips the gas step's CFL/viscous check
    (:func:`attrition.gas.gas_step`) and the held drag's (:func:`check_held_drag`); only for
    the stability atlas.
    """
    clock = _Clock(timers)
    parallel = threaded(state.particles.n_particles, parallel)
    if scene.gas is None:
        engine.advance(
            state.particles,
            scene.particles,
            n_steps=n_steps,
            impacts=impacts,
            failure_checkpoint=failure_checkpoint,
            parallel=parallel,
            largest_overlap=largest_overlap,
        )
        return state
    if n_steps % scene.interval:
        raise ValueError(
            f"n_steps = {n_steps!r} must be a multiple of the coupling interval {scene.interval!r}"
        )
    particles, gas, drag, info = state.particles, state.gas, state.drag, state.gas_info
    grid = scene.gas.grid
    for _ in range(n_steps // scene.interval):
        engine.advance(
            particles,
            scene.particles,
            n_steps=scene.interval,
            external_force=drag,
            impacts=impacts,
            failure_checkpoint=failure_checkpoint,
            parallel=parallel,
            largest_overlap=largest_overlap,
        )
        clock.lap("particles")
        # eps and F of Eq. 16 of this instant in one pass; the particles' cells are kept for
        # the drag below (they do not move during the gas step)
        porosity, source, cells = coupling.cell_fields(
            grid, particles.position, particles.radius, drag
        )
        clock.lap("coupling")
        gas, info = gas_step(
            scene.gas,
            gas,
            scene.gas_time_step,
            porosity=porosity,
            source=source,
            check_stability=check_stability,
        )
        clock.lap("gas")
        drag = fresh_drag(scene, gas, particles, cells, check_stability=check_stability)
        clock.lap("coupling")
    return CoupledState(particles, gas, drag, info)


def threaded(n_particles: int, parallel: bool = True) -> bool:
    """Whether :func:`advance` runs the per-particle pass of ``n_particles`` on threads when
    asked to (``parallel``): from :data:`PARALLEL_MIN_PARTICLES` on."""
    return bool(parallel) and n_particles >= PARALLEL_MIN_PARTICLES


class _Clock:
    """Accumulates wall time per part into a dict; does nothing without one."""

    def __init__(self, timers: dict[str, float] | None):
        self.timers = timers
        self.last = time.perf_counter() if timers is not None else 0.0

    def lap(self, part: str) -> None:
        if self.timers is None:
            return
        now = time.perf_counter()
        self.timers[part] = self.timers.get(part, 0.0) + now - self.last
        self.last = now
