"""Scenes: the geometry, contact parameters and time step of a DEM run, and particle insertion.

A :class:`Scene` is everything that stays fixed during a run. It decides which specialised
kernel runs (:meth:`Scene.has_friction`, walls, periodic wrap): a frictionless scene carries no
tangential histories and no rotation, a scene without walls no wall loop.

Geometries (z is the pipe axis, gravity usually along -z):

* ``"pipe"``: a vertical cylinder of diameter ``pipe_diameter`` around the z axis, ``z`` in
  ``[0, length)``; ``periodic`` wraps z (a particle leaving the top re-enters at the bottom with
  the same velocity and radial position, as in the paper), or flat end walls close it
  (``bottom_wall`` at ``z = 0``, ``top_wall`` at ``z = length``: the bend of the paper's Fig. 3).
* ``"box"``: a periodic box ``box_width x box_width x length``, no walls.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from attrition.dem import kernels
from attrition.dem.contact import (
    PAPER_CONTACT,
    check_contact_choices,
    contact_time,
    damping_from_restitution,
    restitution_damping_factor,
)
from attrition.dem.hertz import (
    HertzMaterial,
    hertz_contact_time,
    hertz_damping_factor,
    hertz_material,
)
from attrition.dem.neighbours import build_neighbour_list
from attrition.dem.spheres import sphere_inertia, sphere_mass
from attrition.dem.state import NeighbourList, ParticleState
from attrition.io.checks import positive
from attrition.io.settings import DemContactSettings, DemSceneSettings, DemSettings

__all__ = [
    "PAPER_LAW",
    "RESTITUTION_DECAY_LIMIT",
    "STABILITY_FRACTION",
    "STEP_TRAVEL_LIMIT",
    "ContactLaw",
    "Scene",
    "TimeStepError",
    "accepted_time_step",
    "check_step_travel",
    "check_time_step",
    "insert_particles",
    "new_state",
    "rebuild_neighbours",
    "time_step_limit",
]


@dataclass(frozen=True)
class Scene:
    """Fixed parameters of a DEM run (SI units).

    Attributes:
        geometry: ``"pipe"`` or ``"box"``.
        length: m, extent along z.
        pipe_diameter: m (pipe only).
        box_width: m, x and y extent (box only).
        periodic: wrap along z (pipe; a box wraps along every axis).
        bottom_wall, top_wall: flat walls at z = 0 and z = length (pipe, not periodic).
        stiffness_normal: k_n, N/m (Eq. 6; particle-particle and particle-wall).
        stiffness_tangential: k_t, N/m (Eq. 7).
        friction: tan(phi) (Coulomb rule under Eq. 9).
        cohesion: c, N (same rule).
        restitution_pp, restitution_pw: requested coefficients of restitution, particle-particle
            and particle-wall; the normal dashpots (Eq. 8) are derived from them per contact.
        tangential_damping_ratio: eta_t / eta_n (Eq. 9).
        time_step: s.
        gravity: m/s^2, vector.
        skin: m, Verlet skin of the neighbour list.
        overlap_limit: a run stops when an overlap exceeds this fraction of the (smaller) radius.
        max_energy_ratio: a run stops when its kinetic energy exceeds this multiple of the
            reference (initial kinetic energy plus the work gravity can do across the domain).
        contact: the contact law (:mod:`attrition.dem.contact`): ``law`` linear (the springs
            above) or hertz, and its choices; the default is the paper's law.
        material: the Hertz-Mindlin law's material (:mod:`attrition.dem.hertz`), needed with
            ``contact.law = "hertz"`` (then ``stiffness_*`` and ``tangential_damping_ratio``
            are not used), None with the linear law.
    """

    geometry: str = "pipe"
    length: float = 1.0
    pipe_diameter: float = 0.04
    box_width: float = 0.0
    periodic: bool = True
    bottom_wall: bool = False
    top_wall: bool = False
    stiffness_normal: float = 1000.0
    stiffness_tangential: float = 2000.0 / 7.0
    friction: float = 0.3
    cohesion: float = 0.0
    restitution_pp: float = 0.3
    restitution_pw: float = 0.3
    tangential_damping_ratio: float = 0.5
    time_step: float = 1.0e-5
    gravity: tuple[float, float, float] = (0.0, 0.0, -9.81)
    skin: float = 2.8e-3
    overlap_limit: float = 0.1
    max_energy_ratio: float = 100.0
    contact: DemContactSettings = PAPER_CONTACT
    material: HertzMaterial | None = None

    def __post_init__(self) -> None:
        if self.geometry not in ("pipe", "box"):
            raise ValueError(f"geometry must be 'pipe' or 'box', got {self.geometry!r}")
        positive("length", self.length)
        if self.geometry == "pipe":
            positive("pipe_diameter", self.pipe_diameter)
            if self.periodic and (self.bottom_wall or self.top_wall):
                raise ValueError(
                    "a periodic pipe has no end walls: set periodic = False to use "
                    f"bottom_wall = {self.bottom_wall!r} / top_wall = {self.top_wall!r}"
                )
        else:
            positive("box_width", self.box_width)
            if self.bottom_wall or self.top_wall or not self.periodic:
                raise ValueError("a box is periodic along every axis and has no walls")
        positive("stiffness_normal", self.stiffness_normal)
        for name in ("friction", "cohesion", "tangential_damping_ratio"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0):
                raise ValueError(f"{name} must be a finite number >= 0, got {value!r}")
        if self.has_friction:
            positive("stiffness_tangential", self.stiffness_tangential)
        for name in ("restitution_pp", "restitution_pw"):
            value = getattr(self, name)
            if not 0.0 < value <= 1.0:
                raise ValueError(f"{name} must be in (0, 1], got {value!r}")
        positive("time_step", self.time_step)
        positive("skin", self.skin)
        positive("overlap_limit", self.overlap_limit)
        positive("max_energy_ratio", self.max_energy_ratio)
        if len(self.gravity) != 3 or not all(math.isfinite(g) for g in self.gravity):
            raise ValueError(f"gravity must be three finite numbers, got {self.gravity!r}")
        check_contact_choices(self.contact)
        if self.is_hertz and self.material is None:
            raise ValueError(
                "dem.contact.law = 'hertz' needs a material (dem.contact.hertz.material)"
            )
        if not self.is_hertz and self.material is not None:
            raise ValueError("a material is the Hertz law's; dem.contact.law is 'linear'")

    @property
    def is_hertz(self) -> bool:
        """The Hertz-Mindlin law (else the paper's linear springs)."""
        return self.contact.law == "hertz"

    @classmethod
    def from_settings(cls, settings: DemSceneSettings, **overrides: Any) -> Scene:
        """A scene from the typed ``dem.scene`` settings: the fields that are a scene's (the
        others, such as ``n_particles`` or ``pipe_length``, describe the insertion and the
        benchmark), plus ``overrides`` (``length``, walls...)."""
        keys = {f.name for f in dataclasses.fields(cls)}
        values = {
            f.name: getattr(settings, f.name)
            for f in dataclasses.fields(settings)
            if f.name in keys
        }
        values["gravity"] = tuple(float(g) for g in settings.gravity)
        values.update(overrides)
        return cls(**values)

    @property
    def has_friction(self) -> bool:
        """Tangential forces (and so rotation and contact histories) are present."""
        return self.friction > 0.0 or self.cohesion > 0.0

    @property
    def has_walls(self) -> bool:
        return self.geometry == "pipe"

    # --- geometry -----------------------------------------------------------------------------
    def half_width(self) -> float:
        return 0.5 * (self.pipe_diameter if self.geometry == "pipe" else self.box_width)

    def period(self) -> np.ndarray:
        """Period per axis (m), ``inf`` on axes that do not wrap."""
        if self.geometry == "box":
            return np.array([self.box_width, self.box_width, self.length])
        return np.array([np.inf, np.inf, self.length if self.periodic else np.inf])

    def grid_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Finite box of the cell grid (m)."""
        if self.geometry == "box":
            return np.zeros(3), np.array([self.box_width, self.box_width, self.length])
        h = self.half_width()
        return np.array([-h, -h, 0.0]), np.array([h, h, self.length])

    def wrap_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Bounds at which positions wrap (``-inf``/``inf`` on axes that do not)."""
        lo, hi = self.grid_bounds()
        periodic = np.isfinite(self.period())
        return np.where(periodic, lo, -np.inf), np.where(periodic, hi, np.inf)

    def volume(self) -> float:
        if self.geometry == "box":
            return self.box_width**2 * self.length
        return math.pi * self.half_width() ** 2 * self.length

    # --- kernel arguments ---------------------------------------------------------------------
    def params(self) -> np.ndarray:
        p = np.zeros(kernels.N_PARAMS)
        p[kernels.P_KN] = self.stiffness_normal
        p[kernels.P_KT] = self.stiffness_tangential if self.has_friction else 1.0
        p[kernels.P_TAN_PHI] = self.friction
        p[kernels.P_COHESION] = self.cohesion
        p[kernels.P_BETA_PP] = restitution_damping_factor(self.restitution_pp)
        p[kernels.P_BETA_PW] = restitution_damping_factor(self.restitution_pw)
        p[kernels.P_ETA_T_RATIO] = self.tangential_damping_ratio
        p[kernels.P_OVERLAP_LIMIT] = self.overlap_limit
        return p

    def contact_array(self) -> np.ndarray | None:
        """The contact choices as the kernels' flags (``kernels.C_*``), or None for the paper's
        choices (which compiles them out of the kernels), whichever the law."""
        c = self.contact
        if dataclasses.replace(c, law=PAPER_CONTACT.law, hertz=None) == PAPER_CONTACT:
            return None
        flags = np.zeros(kernels.N_CONTACT)
        flags[kernels.C_COULOMB_TOTAL] = c.coulomb_normal == "total"
        flags[kernels.C_SPRING_ONLY] = c.sliding_force == "spring"
        flags[kernels.C_HALF_OVERLAP_LEVER] = c.lever_arm == "less_half_overlap"
        flags[kernels.C_HALF_STEP_VELOCITY] = c.force_velocity == "half_step"
        flags[kernels.C_STEP_ONSET] = c.contact_onset == "step"
        return flags

    def hertz_array(self) -> np.ndarray | None:
        """The Hertz-Mindlin law's moduli and damping factors (``kernels.H_*``), or None for the
        linear springs (which compiles the Hertz code out of the kernels)."""
        if self.material is None:
            return None
        h = np.zeros(kernels.N_HERTZ)
        h[kernels.H_E_PP] = h[kernels.H_E_PW] = self.material.effective_modulus
        h[kernels.H_G_PP] = h[kernels.H_G_PW] = self.material.effective_shear_modulus
        h[kernels.H_BETA_PP] = hertz_damping_factor(self.restitution_pp)
        h[kernels.H_BETA_PW] = hertz_damping_factor(self.restitution_pw)
        return h

    def pipe_array(self) -> np.ndarray | None:
        return np.array([self.half_width()]) if self.geometry == "pipe" else None

    def end_wall_array(self) -> np.ndarray | None:
        if not (self.bottom_wall or self.top_wall):
            return None
        return np.array(
            [0.0 if self.bottom_wall else -np.inf, self.length if self.top_wall else np.inf]
        )


@dataclass(frozen=True)
class ContactLaw:
    """The contact law a pipe run uses, as :class:`Scene` takes it: the choices and law of
    ``dem.contact`` and, for the Hertz law, its material (``dem.materials``, resolved)."""

    contact: DemContactSettings = PAPER_CONTACT
    material: HertzMaterial | None = None

    @classmethod
    def from_settings(cls, dem: DemSettings | None) -> ContactLaw:
        """The law of the ``dem`` settings (``contact``, ``materials``); the paper's where they
        give none."""
        contact = dem.contact if dem is not None and dem.contact is not None else PAPER_CONTACT
        if contact.law == "linear":
            return cls(contact)
        if contact.law != "hertz":
            raise ValueError(f"dem.contact.law must be linear or hertz, got {contact.law!r}")
        return cls(contact, hertz_material(contact.hertz, dem.materials if dem else None))

    def scene_fields(self) -> dict[str, Any]:
        """The :class:`Scene` fields of this law."""
        return {"contact": self.contact, "material": self.material}

    def provenance(self, dem: DemSettings) -> dict[str, Any]:
        """The ``dem`` part of a result's config attribute: the scene, and the contact law and
        materials where the law is not the paper's (so that the paper's runs record what they
        always have); :meth:`from_settings` reads this law back from it."""
        if self == PAPER_LAW:
            return {"scene": dem.scene}
        return {"scene": dem.scene, "contact": dem.contact, "materials": dem.materials}

    @property
    def label(self) -> str:
        """``linear``, or ``hertz <material> E/<reduction>``, for run titles and attributes."""
        if self.material is None:
            return "linear"
        return f"hertz {self.material.name} E/{self.material.reduction:g}"


PAPER_LAW = ContactLaw()
"""The paper's linear springs with the paper's choices."""


class TimeStepError(ValueError):
    """A time step above the guard's limit (:func:`check_time_step`)."""


RESTITUTION_DECAY_LIMIT = 0.07
"""The largest dashpot decay per step, ``gamma dt = |ln e| dt / t_c``, that :func:`check_time_step`
accepts: below it a head-on contact's restitution is within 1 % of the requested one at every
phase of its start within a step (the stability atlas, :mod:`attrition.stability.dem`, measures
the 1 % line at ``|ln e| dt / t_c`` = 0.0717 for e from 0.01 to 0.99; rounded down)."""

STABILITY_FRACTION = 0.1
"""The largest ``dt / t_c`` that :func:`check_time_step` accepts at any restitution (the atlas
measures the first blow-up of a contact at ``dt / t_c`` = 0.112 for e = 0.01, later above)."""


def _contact_kinds(
    scene: Scene, mass_min: float, radius_min: float, pairs: bool
) -> list[tuple[float, float, float]]:
    """(restitution, reduced mass, effective radius) of the contacts a scene can have for its
    lightest (and smallest) particle."""
    kinds = [(scene.restitution_pp, 0.5 * mass_min, 0.5 * radius_min)] if pairs else []
    if scene.has_walls:
        kinds.append((scene.restitution_pw, mass_min, radius_min))
    return kinds


def _contact_duration(scene: Scene, e: float, m_eff: float, r_eff: float) -> float:
    """The contact time (s) the guard resolves: the damped linear spring's, or the undamped
    Hertz contact at the material's design impact speed (shorter than the damped one)."""
    if scene.material is not None:
        e_star = scene.material.effective_modulus
        return hertz_contact_time(m_eff, r_eff, e_star, scene.material.design_impact_speed)
    eta = damping_from_restitution(e, m_eff, scene.stiffness_normal)
    return contact_time(scene.stiffness_normal, m_eff, eta)


def time_step_limit(
    scene: Scene, mass_min: float, *, pairs: bool = True, radius_min: float | None = None
) -> tuple[float, float]:
    """Shortest contact time ``t_c`` (s) for the lightest particle, and the guard's limit (s).

    The limit is the least, over the scene's contacts (particle pairs, of reduced mass
    ``mass_min / 2``, unless ``pairs`` is False, and the pipe's walls, of ``mass_min``), of
    ``t_c min(1/10, 0.07 / |ln e|)`` with that contact's ``t_c`` and ``e``: a tenth of the
    contact time keeps the integration stable, and ``|ln e| dt / t_c <= 0.07``
    (:data:`RESTITUTION_DECAY_LIMIT`) keeps the restitution within 1 %, which binds for
    e below 0.5. For the Hertz law ``t_c`` is the undamped Hertz contact time at
    ``material.design_impact_speed`` (:mod:`attrition.dem.hertz`), which needs the smallest
    particle's radius ``radius_min`` (m; effective radius ``radius_min / 2`` for pairs).
    """
    if scene.material is not None and radius_min is None:
        raise ValueError("the Hertz law's time-step guard needs the smallest radius radius_min")
    t_c = math.inf
    limit = math.inf
    for e, m_eff, r_eff in _contact_kinds(scene, mass_min, radius_min or 0.0, pairs):
        t_c_kind = _contact_duration(scene, e, m_eff, r_eff)
        decay = abs(math.log(e))
        fraction = STABILITY_FRACTION
        if decay > 0.0:
            fraction = min(fraction, RESTITUTION_DECAY_LIMIT / decay)
        t_c = min(t_c, t_c_kind)
        limit = min(limit, fraction * t_c_kind)
    return t_c, limit


def check_time_step(
    scene: Scene, mass_min: float, *, pairs: bool = True, radius_min: float | None = None
) -> None:
    """Refuse a time step above :func:`time_step_limit` (``pairs``: whether particle pairs can
    touch, False for a single particle; ``radius_min``, m, needed by the Hertz law)."""
    t_c, limit = time_step_limit(scene, mass_min, pairs=pairs, radius_min=radius_min)
    if scene.time_step > limit:
        if scene.material is not None:
            law = (
                f"Hertz, E = {scene.material.young_modulus:.4g} Pa at "
                f"{scene.material.design_impact_speed:g} m/s"
            )
        else:
            law = f"k_n = {scene.stiffness_normal:.4g} N/m"
        raise TimeStepError(
            f"time_step = {scene.time_step:.4g} s exceeds the limit {limit:.4g} s: "
            f"t_c min(1/10, {RESTITUTION_DECAY_LIMIT} / |ln e|), the shortest contact time "
            f"t_c = {t_c:.4g} s for the lightest particle (m = {mass_min:.4g} kg, {law}, "
            f"e = {scene.restitution_pp:g} between particles, "
            f"{scene.restitution_pw:g} on walls); above it the restitution of a contact is more "
            "than 1 % off, or the step unstable (see attrition.dem.accepted_time_step)"
        )


STEP_TRAVEL_LIMIT = 1.0
"""The farthest a particle may move in one step, in radii of the scene's smallest particle:
two particles closing at that speed each close 2 radii per step, inside the 2.25 radii per step
at which the overlap atlas (:mod:`attrition.stability.overlap`) sees two 2.8 mm particles pass
through each other within one step, before any overlap guard can see them touch."""


def check_step_travel(scene: Scene, speed_max: float, radius_min: float) -> None:
    """Refuse a step in which the fastest particle (``speed_max``, m/s) would move more than
    :data:`STEP_TRAVEL_LIMIT` radii of the smallest one (``radius_min``, m)."""
    travel = speed_max * scene.time_step / radius_min
    if travel > STEP_TRAVEL_LIMIT:
        raise TimeStepError(
            f"the fastest particle ({speed_max:.4g} m/s) moves {travel:.3g} radii of the "
            f"smallest ({radius_min:.4g} m) per step of {scene.time_step:.4g} s, more than "
            f"{STEP_TRAVEL_LIMIT:g}: two particles could pass through each other within one "
            "step; shorten the time step"
        )


def accepted_time_step(time_step: float, limit: float, *, unit_steps: int = 10) -> float:
    """The largest step of the form ``unit_steps time_step / k`` (k = unit_steps,
    unit_steps + 1, ...) at or below ``limit`` (s): ``time_step`` itself where the limit allows
    it. Every interval that is a whole number of ``unit_steps`` configured steps (the gas
    steps, records and chunks of the study, all multiples of 10 steps of 1e-5 s) is then still
    a whole number of steps."""
    positive("time_step", time_step, units="s")
    positive("limit", limit, units="s")
    if time_step <= limit:
        return time_step
    unit = unit_steps * time_step
    k = max(unit_steps, math.ceil(unit / limit * (1.0 - 1e-12)))
    return unit / k


def new_state(
    scene: Scene,
    position: np.ndarray,
    velocity: np.ndarray,
    radius: np.ndarray,
    density: float,
    *,
    impacts: bool = False,
) -> ParticleState:
    """A state at rest in the contact sense (accelerations = gravity), with its neighbour list."""
    n = position.shape[0]
    radius = np.ascontiguousarray(radius, dtype=np.float64)
    mass = sphere_mass(radius, density)
    acc = np.tile(np.asarray(scene.gravity, dtype=np.float64), (n, 1))
    state = ParticleState(
        position=np.ascontiguousarray(position, dtype=np.float64),
        velocity=np.ascontiguousarray(velocity, dtype=np.float64),
        angular_velocity=np.zeros((n, 3)),
        acceleration=acc,
        acceleration_prev=acc.copy(),
        angular_acceleration=np.zeros((n, 3)),
        angular_acceleration_prev=np.zeros((n, 3)),
        radius=radius,
        mass=mass,
        inertia=sphere_inertia(mass, radius),
        neighbours=empty_neighbour_list(scene, n),
        wall_history=np.zeros((n, 3, 3)) if scene.has_friction else None,
        wall_touch=np.zeros((n, 3), np.uint8) if (scene.has_friction or impacts) else None,
    )
    rebuild_neighbours(scene, state)
    return state


def empty_neighbour_list(scene: Scene, n: int) -> NeighbourList:
    book = np.zeros(kernels.N_NL)
    book[kernels.NL_SKIN] = scene.skin
    return NeighbourList(
        offsets=np.zeros(n + 1, np.int64),
        index=np.zeros(0, np.int64),
        pair_history=np.zeros((0, 3)) if scene.has_friction else None,
        pair_touch=np.zeros(0, np.uint8) if scene.has_friction else None,
        bookkeeping=book,
    )


def rebuild_neighbours(scene: Scene, state: ParticleState) -> None:
    """Build the list now, carrying contact histories over (after particles were changed)."""
    from attrition.dem.neighbours import carry_history

    lo, hi = scene.grid_bounds()
    period = scene.period()
    _check_grid(scene, float(state.radius.max(initial=0.0)))
    nl = state.neighbours
    offsets, index = build_neighbour_list(
        state.position, state.radius, scene.skin, lo, hi, period, nl.index.size + 16
    )
    if nl.pair_history is not None:
        nl.pair_history, nl.pair_touch = carry_history(
            nl.offsets, nl.index, nl.pair_history, nl.pair_touch, offsets, index
        )
    nl.offsets, nl.index = offsets, index
    nl.bookkeeping[kernels.NL_SKIN] = scene.skin
    kernels.reference_velocity(state.velocity, nl.bookkeeping)
    nl.rebuilds += 1


def _check_grid(scene: Scene, radius_max: float) -> None:
    cutoff = 2.0 * radius_max + scene.skin
    for axis, p in zip("xyz", scene.period(), strict=True):
        if math.isfinite(p) and p < 3.0 * cutoff:
            raise ValueError(
                f"periodic {axis} extent {p!r} m is shorter than three neighbour cells "
                f"(3 x (2 r_max + skin) = {3.0 * cutoff!r} m)"
            )


def insert_particles(
    scene: Scene,
    *,
    n_particles: int,
    diameter: float,
    density: float,
    seed: int,
    velocity_mean: tuple[float, float, float] = (0.0, 0.0, 0.0),
    velocity_spread: tuple[float, float, float] = (0.0, 0.0, 0.0),
    impacts: bool = False,
    max_candidates_factor: int = 200,
) -> ParticleState:
    """``n_particles`` spheres at random non-overlapping positions inside the scene.

    Random sequential addition from a ``numpy.random.default_rng(seed)`` stream: the same seed
    gives the same state bit for bit. Velocities are ``velocity_mean + U(-s, s)`` per component.
    Particles are numbered in order of height (z), which keeps neighbours close in memory.
    Raises ValueError when they cannot all be placed.
    """
    if not (isinstance(n_particles, int | np.integer) and n_particles > 0):
        raise ValueError(f"n_particles must be a positive integer, got {n_particles!r}")
    positive("diameter", diameter)
    positive("density", density)
    r = 0.5 * diameter
    rng = np.random.default_rng(seed)
    lo, hi = scene.grid_bounds()
    period = scene.period()
    if scene.geometry == "pipe":
        room = scene.half_width() - r
        z_lo = 0.0 if scene.periodic else r
        z_hi = scene.length if scene.periodic else scene.length - r
        if room <= 0 or z_hi <= z_lo:
            raise ValueError(
                f"diameter = {diameter!r} m does not fit in the pipe "
                f"(pipe_diameter = {scene.pipe_diameter!r} m, length = {scene.length!r} m)"
            )
    phi = n_particles * math.pi / 6.0 * diameter**3 / scene.volume()
    if phi > 0.35:
        raise ValueError(
            f"n_particles = {n_particles} of diameter {diameter!r} m would fill a solid fraction "
            f"{phi:.3f} of the scene; random insertion cannot exceed 0.35"
        )
    kept = np.zeros((0, 3))
    batch = max(4 * n_particles, 1024)
    drawn = 0
    while kept.shape[0] < n_particles:
        if drawn > max_candidates_factor * n_particles:
            raise ValueError(
                f"could place only {kept.shape[0]} of n_particles = {n_particles} spheres of "
                f"diameter {diameter!r} m without overlap (solid fraction {phi:.3f}); "
                "use a larger scene or fewer particles"
            )
        if scene.geometry == "pipe":
            # uniform over the disc of radius ``room`` by rejection from its square
            xy = rng.uniform(-room, room, size=(batch, 2))
            z = rng.uniform(z_lo, z_hi, size=(batch, 1))
            cand = np.hstack([xy, z])
            cand = cand[np.einsum("ij,ij->i", xy, xy) < room * room]
        else:
            cand = rng.uniform(lo, hi, size=(batch, 3))
        drawn += batch
        pool = np.vstack([kept, cand])
        radii = np.full(pool.shape[0], r)
        keep = kernels.accept_without_overlap(pool, radii, lo, hi, period, n_particles)
        kept = pool[keep]
    kept = kept[np.argsort(kept[:, 2], kind="stable")]
    mean = np.asarray(velocity_mean, dtype=np.float64)
    spread = np.asarray(velocity_spread, dtype=np.float64)
    velocity = mean + rng.uniform(-1.0, 1.0, size=(n_particles, 3)) * spread
    return new_state(scene, kept, velocity, np.full(n_particles, r), density, impacts=impacts)
