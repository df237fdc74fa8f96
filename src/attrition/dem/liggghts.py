"""The same DEM scene in LIGGGHTS 3.8 (Debian's ``liggghts``): input deck, data file, run, output.

LIGGGHTS is an established DEM code (a LAMMPS derivative). This module writes this engine's
scene and state as a LIGGGHTS data file and input deck, runs it, and reads its dumps back as
:class:`LiggghtsFrame` arrays, so that both engines can be run from the very same initial state
and compared (:mod:`attrition.dem.crosscheck`). The deck uses:

* ``pair_style gran model hooke/stiffness tangential history absolute_damping on``: the linear
  spring-dashpot of Eqs. 6-9 with k_n and k_t given directly (``kn``, ``kt``; plain ``hooke``
  would derive them from a Young's modulus) and the dashpots as absolute coefficients
  (``gamman_abs``, ``gammat_abs``, kg/s): this engine's ``eta = 2 beta sqrt(m* k_n)`` for the
  pair (``m* = m/2``) and the wall (``m* = m``), and ``eta_t = tangential_damping_ratio eta_n``;
  so the scene must be monodisperse (one coefficient per type pair).
* or, for the Hertz-Mindlin law (:mod:`attrition.dem.hertz`), ``model hertz tangential history``
  with the material's Young's modulus and Poisson's ratio (particles and wall alike) and the
  restitution coefficients, from which LIGGGHTS derives the same Tsuji dashpots as this engine;
  its wall contacts take the particle's radius and mass as R* and m*, as here.
* the pipe as the primitive wall ``fix wall/gran ... primitive type 2 zcylinder R 0 0`` with the
  same contact model (one tangential history per particle, as here), z periodic; or, for a pipe
  closed by end walls (``Scene.bottom_wall``, ``Scene.top_wall``: the bend's imposed wall), z
  fixed and each end wall a ``primitive type 2 zplane`` wall of its own (its own tangential
  history per particle, as here). The box then reaches two radii beyond the ends: LIGGGHTS stops
  ("Lost atoms") where a particle leaves through an open end, which this engine lets it do.
* ``fix nve/sphere`` (velocity Verlet), ``fix gravity``, the same time step and skin.

What LIGGGHTS's law does differently from the paper's (read in its source,
``normal_model_hooke_stiffness.h``, ``tangential_model_history.h``, ``surface_model_default.h``)
is :data:`LIGGGHTS_CONTACT`, the choices of :mod:`attrition.dem.contact` that reproduce it.
"""

from __future__ import annotations

import math
import re
import shutil
import subprocess
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from attrition.dem.contact import damping_coefficient, restitution_damping_factor
from attrition.dem.scene import Scene
from attrition.dem.state import ParticleState
from attrition.io.settings import DemContactSettings

__all__ = [
    "LIGGGHTS_CONTACT",
    "LiggghtsFrame",
    "LiggghtsRun",
    "data_file",
    "executable",
    "input_deck",
    "read_dump",
    "run",
    "sphere_density",
]

LIGGGHTS_CONTACT = DemContactSettings(
    coulomb_normal="total",
    sliding_force="spring",
    lever_arm="less_half_overlap",
    force_velocity="half_step",
    contact_onset="step",
)
"""The choices of :mod:`attrition.dem.contact` that are LIGGGHTS 3.8's hooke/stiffness law with
tangential history and ``fix nve/sphere``: Coulomb's bound ``xmu * fabs(Fn)`` on the total normal
force; the spring force alone compared with it, the dashpot dropped while sliding; the contact
radius ``r - delta/2`` as the lever arm; forces from the half-step velocity; a contact on when
the overlap at the step is positive."""

WALL_TYPE = 2
"""LIGGGHTS atom type of the pipe wall (the particles are type 1)."""

_DUMP_COLUMNS = ("id", "x", "y", "z", "vx", "vy", "vz", "omegax", "omegay", "omegaz")


@dataclass(frozen=True)
class LiggghtsFrame:
    """One dumped state (SI units), rows in the order of the data file's atoms."""

    step: int
    position: np.ndarray  #: m, (N, 3)
    velocity: np.ndarray  #: m/s, (N, 3)
    angular_velocity: np.ndarray  #: rad/s, (N, 3)


@dataclass(frozen=True)
class LiggghtsRun:
    """A finished LIGGGHTS run: its frames, the loop time it reports and the process's time."""

    frames: tuple[LiggghtsFrame, ...]
    loop_seconds: float  #: s, LIGGGHTS's "Loop time" (the time steps alone)
    wall_seconds: float  #: s, the whole process (start-up, reading, dumps)
    log: str


def executable() -> str | None:
    """The ``liggghts`` program on PATH, or None (``scripts/install_liggghts.sh`` installs it)."""
    return shutil.which("liggghts")


def sphere_density(state: ParticleState) -> float:
    """The one density (kg/m^3) of the state's spheres; refuses a polydisperse state."""
    r = state.radius
    if not (np.all(r == r[0]) and np.all(state.mass == state.mass[0])):
        raise ValueError(
            "LIGGGHTS takes one damping coefficient per type pair: the state must be "
            "monodisperse (one radius and one mass)"
        )
    return float(state.mass[0] / (4.0 / 3.0 * math.pi * r[0] ** 3))


def _check_scene(scene: Scene) -> None:
    if scene.geometry != "pipe":
        raise ValueError("the LIGGGHTS deck is written for the pipe only (periodic or walled)")
    if scene.cohesion != 0.0:
        raise ValueError("LIGGGHTS's hooke/stiffness law has no Coulomb cohesion term c")
    if not scene.has_friction:
        raise ValueError("the LIGGGHTS deck is written for a frictional scene")


def data_file(scene: Scene, state: ParticleState) -> str:
    """The LIGGGHTS data file (``atom_style granular``) of ``state``: box, atoms (id, type,
    diameter, density, position) and velocities (translational and angular). The box is the
    period along z, or (a pipe with end walls) reaches two radii beyond its ends."""
    _check_scene(scene)
    density = sphere_density(state)
    half = scene.half_width()
    # the box reaches a little beyond the pipe: an atom outside a fixed boundary is lost
    margin = 2.0 * float(state.radius.max())
    z_lo, z_hi = (0.0, scene.length) if scene.periodic else (-margin, scene.length + margin)
    lines = [
        "LIGGGHTS data file written by attrition.dem.liggghts",
        "",
        f"{state.n_particles} atoms",
        f"{WALL_TYPE} atom types",
        "",
        f"{-half - margin:.17g} {half + margin:.17g} xlo xhi",
        f"{-half - margin:.17g} {half + margin:.17g} ylo yhi",
        f"{z_lo:.17g} {z_hi:.17g} zlo zhi",
        "",
        "Atoms",
        "",
    ]
    for i in range(state.n_particles):
        x, y, z = state.position[i]
        d = 2.0 * state.radius[i]
        lines.append(f"{i + 1} 1 {d:.17g} {density:.17g} {x:.17g} {y:.17g} {z:.17g}")
    lines += ["", "Velocities", ""]
    for i in range(state.n_particles):
        v = state.velocity[i]
        w = state.angular_velocity[i]
        values = " ".join(f"{c:.17g}" for c in (*v, *w))
        lines.append(f"{i + 1} {values}")
    return "\n".join(lines) + "\n"


def _pair_matrix(name: str, pair: float, wall: float) -> str:
    """``fix property/global`` of a per-type-pair value: particle-particle ``pair``, anything
    with the wall ``wall``."""
    values = f"{pair:.17g} {wall:.17g} {wall:.17g} {wall:.17g}"
    return f"fix {name} all property/global {name} peratomtypepair {WALL_TYPE} {values}"


def _contact_model(scene: Scene, mass: float) -> tuple[str, str, list[str]]:
    """The deck's contact model, its options and its ``fix property/global`` lines.

    The linear law: ``hooke/stiffness`` with k_n, k_t and the absolute dashpots of this engine
    (``eta = 2 beta sqrt(m* k_n)``, ``m* = m/2`` for the pair and ``m`` at the wall). The Hertz
    law (:mod:`attrition.dem.hertz`): ``hertz`` with the material's Young's modulus (as lowered
    by its reduction) and Poisson's ratio for both the particles and the wall, and the
    restitution coefficients themselves, from which LIGGGHTS derives the same dashpots."""
    # the model's settings follow the wall's definition in fix wall/gran
    if scene.material is not None:
        young = scene.material.young_modulus
        nu = scene.material.poisson_ratio
        return (
            "model hertz tangential history",
            "tangential_damping on",
            [
                f"fix m1 all property/global youngsModulus peratomtype {young:.17g} {young:.17g}",
                f"fix m2 all property/global poissonsRatio peratomtype {nu:.17g} {nu:.17g}",
                _pair_matrix("coefficientRestitution", scene.restitution_pp, scene.restitution_pw),
            ],
        )
    kn = scene.stiffness_normal
    eta_pp = damping_coefficient(restitution_damping_factor(scene.restitution_pp), 0.5 * mass, kn)
    eta_pw = damping_coefficient(restitution_damping_factor(scene.restitution_pw), mass, kn)
    ratio = scene.tangential_damping_ratio
    return (
        "model hooke/stiffness tangential history",
        "tangential_damping on absolute_damping on",
        [
            _pair_matrix("kn", kn, kn),
            _pair_matrix("kt", scene.stiffness_tangential, scene.stiffness_tangential),
            _pair_matrix("gamman_abs", eta_pp, eta_pw),
            _pair_matrix("gammat_abs", ratio * eta_pp, ratio * eta_pw),
        ],
    )


def _end_walls(scene: Scene, model: str, options: str) -> list[str]:
    """The deck's flat end walls: ``primitive type 2 zplane`` at z = 0 (``bottom_wall``) and
    z = length (``top_wall``), with the pipe's contact model."""
    walls = [("bottom", 0.0, scene.bottom_wall), ("top", scene.length, scene.top_wall)]
    return [
        f"fix {name} all wall/gran {model} primitive type {WALL_TYPE} zplane {z:.17g} {options}"
        for name, z, present in walls
        if present
    ]


def input_deck(
    scene: Scene,
    state: ParticleState,
    *,
    steps: int,
    dump_every: int,
    data_path: str,
    dump_path: str,
) -> str:
    """The LIGGGHTS input deck of ``scene`` from ``state`` (written to ``data_path``): ``steps``
    time steps, the state dumped to ``dump_path`` every ``dump_every`` steps (and at step 0)."""
    _check_scene(scene)
    sphere_density(state)
    g = np.asarray(scene.gravity, dtype=np.float64)
    g_norm = float(np.linalg.norm(g))
    direction = g / g_norm if g_norm > 0 else np.array([0.0, 0.0, -1.0])
    model, options, properties = _contact_model(scene, float(state.mass[0]))
    fmt = " ".join(["%d"] + ["%.17g"] * (len(_DUMP_COLUMNS) - 1))
    return "\n".join(
        [
            "# written by attrition.dem.liggghts: the pipe scene of this engine",
            "units si",
            "atom_style granular",
            "atom_modify map array",
            f"boundary f f {'p' if scene.periodic else 'f'}",
            "newton off",
            "communicate single vel yes",
            "processors 1 1 1",
            f"read_data {data_path}",
            f"neighbor {scene.skin:.17g} bin",
            "neigh_modify delay 0",
            *properties,
            _pair_matrix("coefficientFriction", scene.friction, scene.friction),
            f"pair_style gran {model} {options}",
            "pair_coeff * *",
            f"timestep {scene.time_step:.17g}",
            f"fix gravity all gravity {g_norm:.17g} vector "
            + " ".join(f"{c:.17g}" for c in direction),
            f"fix pipe all wall/gran {model} primitive type {WALL_TYPE} zcylinder "
            f"{scene.half_width():.17g} 0.0 0.0 {options}",
            *_end_walls(scene, model, options),
            "fix integrate all nve/sphere",
            f"dump state all custom {dump_every} {dump_path} {' '.join(_DUMP_COLUMNS)}",
            "dump_modify state sort id",
            f'dump_modify state format "{fmt}"',
            "thermo 1000",
            f"run {steps}",
            "",
        ]
    )


def read_dump(path: str | Path) -> tuple[LiggghtsFrame, ...]:
    """The frames of a ``dump custom`` file written by :func:`input_deck`'s deck (sorted by id)."""
    text = Path(path).read_text().split("\n")
    frames = []
    k = 0
    while k < len(text):
        if text[k].startswith("ITEM: TIMESTEP"):
            step = int(text[k + 1])
            n = int(text[k + 3])
            header = text[k + 8].split()[2:]
            if tuple(header) != _DUMP_COLUMNS:
                raise ValueError(f"{path}: unexpected dump columns {header}")
            rows = np.loadtxt(text[k + 9 : k + 9 + n], ndmin=2)
            rows = rows[np.argsort(rows[:, 0], kind="stable")]
            frames.append(
                LiggghtsFrame(
                    step=step,
                    position=np.ascontiguousarray(rows[:, 1:4]),
                    velocity=np.ascontiguousarray(rows[:, 4:7]),
                    angular_velocity=np.ascontiguousarray(rows[:, 7:10]),
                )
            )
            k += 9 + n
        else:
            k += 1
    return tuple(frames)


_LOOP_TIME = re.compile(r"Loop time of ([0-9.eE+-]+) on")


def run(
    scene: Scene,
    state: ParticleState,
    *,
    steps: int,
    dump_every: int,
    workdir: str | Path,
    program: str | None = None,
    timeout: float = 600.0,
) -> LiggghtsRun:
    """Run ``scene`` from ``state`` in LIGGGHTS for ``steps`` steps in ``workdir`` (its deck, data
    file, dump and log are left there); the frames every ``dump_every`` steps, from step 0.

    Raises FileNotFoundError without a ``liggghts`` program and RuntimeError when it fails."""
    program = program or executable()
    if program is None:
        raise FileNotFoundError(
            "liggghts is not on PATH: install it with scripts/install_liggghts.sh (as root; "
            "Debian's liggghts package)"
        )
    work = Path(workdir)
    work.mkdir(parents=True, exist_ok=True)
    (work / "scene.data").write_text(data_file(scene, state))
    deck = input_deck(
        scene, state, steps=steps, dump_every=dump_every, data_path="scene.data",
        dump_path="state.dump",
    )  # fmt: skip
    (work / "in.scene").write_text(deck)
    (work / "state.dump").unlink(missing_ok=True)
    t0 = time.perf_counter()
    done = subprocess.run(
        [program, "-in", "in.scene", "-log", "log.liggghts", "-echo", "none", "-nocite"],
        cwd=work, capture_output=True, text=True, timeout=timeout, check=False,
    )  # fmt: skip
    wall = time.perf_counter() - t0
    log = (work / "log.liggghts").read_text() if (work / "log.liggghts").exists() else ""
    found = _LOOP_TIME.search(log)
    if done.returncode != 0 or found is None:
        tail = "\n".join((done.stdout + done.stderr + log).splitlines()[-15:])
        raise RuntimeError(f"liggghts failed (exit {done.returncode}) in {work}:\n{tail}")
    return LiggghtsRun(read_dump(work / "state.dump"), float(found.group(1)), wall, log)
