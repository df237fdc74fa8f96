"""Small bend scenes for the tests: one or a few particles shot at the top wall, no gas."""

import copy
import dataclasses
import math
from pathlib import Path

import numpy as np
import yaml

from attrition.conveying import cfd_dem
from attrition.dem.scene import Scene, new_state
from attrition.io.settings import BendSettings, DemSceneSettings, section

ROOT = Path(__file__).resolve().parents[2]
DIAMETER = 2.8e-3
DENSITY = 1000.0


#: settings of ``bend`` held in its sub-sections, by the name the tests give them
_NESTED = {
    "min_piece_diameter": ("pieces", "min_diameter"),
    "growth_time": ("pieces", "growth_time"),
    "chipping_speed": ("ghadiri", "chipping_speed"),
    "fragmentation_speed": ("ghadiri", "fragmentation_speed"),
    "speed_max": ("histogram", "speed_max"),
    "bins": ("histogram", "bins"),
}


def settings(**overrides) -> BendSettings:
    """The shipped ``bend`` settings, 4 ms long in 1 ms records and chunks, with ``overrides``
    (top-level fields, or the nested ones of :data:`_NESTED` by their short name)."""
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    bend = config["bend"]
    bend.update(duration=0.004, record_interval=1e-3, chunk_interval=1e-3)
    for name, value in overrides.items():
        if name in _NESTED:
            part, key = _NESTED[name]
            bend[part][key] = value
        else:
            bend[name] = value
    return section(config, "bend", BendSettings, source="test")


def wall_scene(length: float = 0.05) -> Scene:
    """A short pipe with the bend's top wall, stiff enough that a 14 m/s head-on impact overlaps
    a fraction of a radius (v sqrt(m/k) = 0.15 r), no gravity."""
    return Scene(
        length=length,
        pipe_diameter=0.04,
        periodic=False,
        top_wall=True,
        stiffness_normal=1.0e5,
        stiffness_tangential=1.0e5 * 2 / 7,
        restitution_pp=0.3,
        restitution_pw=0.3,
        time_step=1.0e-6,
        gravity=(0.0, 0.0, 0.0),
        overlap_limit=0.9,
    )


def shot(speeds, *, length: float = 0.05, seed: int = 0):
    """Particles moving straight up at ``speeds`` (m/s), the first a millimetre below the wall,
    the others spread across the pipe below it; returns (coupled state, coupled scene)."""
    scene = wall_scene(length)
    speeds = np.atleast_1d(np.asarray(speeds, dtype=float))
    n = speeds.size
    rng = np.random.default_rng(seed)
    r = 0.5 * DIAMETER
    # one per 4 mm square cell of the cross-section, so no two touch
    axis = np.arange(-0.014, 0.0141, 0.004)
    cells = [(x, y) for x in axis for y in axis if math.hypot(x, y) < 0.017]
    picks = rng.choice(len(cells), size=n, replace=False)
    pos = np.array([[*cells[k], length - r - 1e-3] for k in picks])
    pos[1:, 2] -= rng.uniform(0.0, 0.02, size=n - 1)
    vel = np.zeros((n, 3))
    vel[:, 2] = speeds
    state = new_state(scene, pos, vel, np.full(n, r), DENSITY, impacts=True)
    return cfd_dem.CoupledState(state, None, np.zeros((n, 3))), cfd_dem.CoupledScene(scene, None)


def small_config():
    """The shipped config with a 0.2 m pipe of 100 particles and a short bend (as the conveying
    tests' small scene)."""
    config = copy.deepcopy(yaml.safe_load((ROOT / "config" / "config.yaml").read_text()))
    config["dem"]["scene"].update(n_particles=100, pipe_length=0.2)
    config["gas"]["grid"]["axial_cells"] = 10
    config["conveying"]["development"].update(
        {"duration": 0.04, "record_interval": 0.01, "checkpoint_interval": 0.01}
    )
    config["bend"].update(duration=0.03, record_interval=0.005, chunk_interval=1e-3)
    return config


def head_on_pair(relative_speed: float, *, length: float = 0.05):
    """Two particles on the pipe's axis, 1 mm apart mid-pipe, closing at ``relative_speed``
    (m/s) along z, far from every wall; returns (coupled state, coupled scene)."""
    scene = wall_scene(length)
    r = 0.5 * DIAMETER
    z = 0.5 * length
    pos = np.array([[0.0, 0.0, z - r - 5e-4], [0.0, 0.0, z + r + 5e-4]])
    vel = np.array([[0.0, 0.0, 0.5 * relative_speed], [0.0, 0.0, -0.5 * relative_speed]])
    state = new_state(scene, pos, vel, np.full(2, r), DENSITY, impacts=True)
    return cfd_dem.CoupledState(state, None, np.zeros((2, 3))), cfd_dem.CoupledScene(scene, None)


def dem_scene(scene: cfd_dem.CoupledScene) -> DemSceneSettings:
    """The shipped ``dem.scene`` settings with the pipe of ``scene``, as a result file's config
    records them."""
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    shipped = section(config, "dem.scene", DemSceneSettings, source="test")
    return dataclasses.replace(
        shipped, pipe_diameter=scene.particles.pipe_diameter, pipe_length=scene.particles.length
    )


def snapshot_bend(path, *, fragments: str = "fines", **overrides):
    """A 6 ms bend of four particles shot at the wall (5, 14, 8 and 2 m/s: two chip, one
    fragments, one does not break) with a snapshot every 2 ms, written to ``path`` as `attrition
    bend` writes it (its config holds the pipe's size); returns the Dataset read back."""
    from attrition.bend.run import run_bend_state
    from attrition.io.netcdf import read_dataset, write_dataset

    state, scene = shot([5.0, 14.0, 8.0, 2.0], seed=1)
    bend = settings(duration=0.006, snapshot_interval=0.002, fragments=fragments, **overrides)
    ds = run_bend_state(state, scene, bend, density=DENSITY)
    write_dataset(ds, path, title="a small bend", config={"dem": dem_scene(scene), "bend": bend})
    return read_dataset(path)
