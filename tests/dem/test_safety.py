"""Refusals before a run and stops during one, always with a clear message."""

import numpy as np
import pytest
from dem_helpers import RHO, D, frictional_pipe, total_energy

from attrition.dem import Scene, SimulationError, advance, insert_particles, load_checkpoint, run
from attrition.dem.scene import new_state, time_step_limit


def test_time_step_above_the_limit_is_refused():
    scene = frictional_pipe(time_step=1e-4)
    state = insert_particles(scene, n_particles=5, diameter=D, density=RHO, seed=1)
    t_c, limit = time_step_limit(scene, float(state.mass.min()))
    with pytest.raises(ValueError, match=r"time_step = 0\.0001 s exceeds the limit") as info:
        advance(state, scene, n_steps=1)
    assert f"{limit:.4g}" in str(info.value) and f"{t_c:.4g}" in str(info.value)


def test_time_step_just_below_the_limit_runs():
    probe = frictional_pipe(gravity=(0.0, 0.0, 0.0))
    state = insert_particles(
        probe, n_particles=5, diameter=D, density=RHO, seed=1, velocity_spread=(1.0, 1.0, 1.0)
    )
    _, limit = time_step_limit(probe, float(state.mass.min()))
    scene = frictional_pipe(gravity=(0.0, 0.0, 0.0), time_step=0.99 * limit)
    before = total_energy(state, scene)
    start = state.position.copy()
    advance(state, scene, n_steps=300)
    assert state.step == 300 and state.time == pytest.approx(300 * scene.time_step)
    assert np.isfinite(state.position).all() and np.isfinite(state.velocity).all()
    assert np.isfinite(state.angular_velocity).all()
    assert not np.array_equal(state.position, start)  # the particles moved
    # no work is done on them: dissipative contacts can only lose energy
    assert total_energy(state, scene) <= before * 1.01


def test_excessive_overlap_stops_the_run_and_saves_the_state(tmp_path):
    soft = frictional_pipe(stiffness_normal=20.0, stiffness_tangential=6.0, time_step=1e-5,
                           gravity=(0.0, 0.0, 0.0))  # fmt: skip
    r = 0.5 * D
    pos = np.array([[0.0, 0.0, 0.05 - r - 1e-5], [0.0, 0.0, 0.05 + r + 1e-5]])
    vel = np.array([[0.0, 0.0, 2.0], [0.0, 0.0, -2.0]])
    state = new_state(soft, pos, vel, np.full(2, r), RHO)
    path = tmp_path / "failed.npz"
    with pytest.raises(SimulationError, match=r"exceeds overlap_limit = 0\.1") as info:
        advance(state, soft, n_steps=2000, failure_checkpoint=path)
    assert info.value.checkpoint == path and path.is_file()
    saved = load_checkpoint(path)
    gap = saved.position[1, 2] - saved.position[0, 2] - 2 * r
    assert -gap > 0.1 * r


def test_runaway_energy_stops_the_run(tmp_path):
    scene = frictional_pipe(gravity=(0.0, 0.0, 0.0))
    state = insert_particles(scene, n_particles=10, diameter=D, density=RHO, seed=2,
                             velocity_spread=(0.1, 0.1, 0.1))  # fmt: skip
    push = np.zeros((10, 3))
    push[:, 2] = 1.0  # 1 N on 1e-5 kg: 1e5 m/s^2
    with pytest.raises(SimulationError, match="runaway energy"):
        run(state, scene, n_steps=2000, record_every=100, external_force=push,
            failure_checkpoint=tmp_path / "s.npz")  # fmt: skip
    assert (tmp_path / "s.npz").is_file()


def test_non_finite_state_stops_the_run():
    scene = frictional_pipe()
    state = insert_particles(scene, n_particles=4, diameter=D, density=RHO, seed=2)
    state.velocity[1, 0] = np.nan
    with pytest.raises(SimulationError, match="non-finite"):
        advance(state, scene, n_steps=2)


def test_insertion_that_cannot_fit_is_refused():
    scene = frictional_pipe()
    with pytest.raises(ValueError, match="solid fraction"):
        insert_particles(scene, n_particles=20000, diameter=D, density=RHO, seed=0)
    with pytest.raises(ValueError, match="does not fit"):
        insert_particles(scene, n_particles=1, diameter=0.03, density=RHO, seed=0)


@pytest.mark.parametrize(
    ("field", "value"),
    [("restitution_pp", 0.0), ("restitution_pw", 1.2), ("time_step", -1.0),
     ("stiffness_normal", 0.0), ("friction", -0.1), ("geometry", "sphere")],
)  # fmt: skip
def test_bad_scene_parameters_are_refused_by_name(field, value):
    with pytest.raises(ValueError, match=field):
        Scene(**{field: value})


def test_periodic_pipe_with_end_walls_is_refused():
    with pytest.raises(ValueError, match="periodic"):
        Scene(periodic=True, top_wall=True)


def test_bad_external_force_shape_is_refused():
    scene = frictional_pipe()
    state = insert_particles(scene, n_particles=4, diameter=D, density=RHO, seed=2)
    with pytest.raises(ValueError, match="external_force"):
        advance(state, scene, n_steps=1, external_force=np.zeros((3, 3)))


def test_shipped_benchmark_scene_is_valid_and_its_time_step_allowed():
    from pathlib import Path

    from attrition.dem.benchmark import benchmark_scene
    from attrition.io.config import load_config
    from attrition.io.settings import DemSceneSettings, section

    root = Path(__file__).resolve().parents[2]
    config = load_config(root / "config" / "config.yaml")
    settings = section(config, "dem.scene", DemSceneSettings)
    scene, insertion = benchmark_scene(settings, 200)
    assert scene.length == pytest.approx(0.2 * settings.pipe_length)
    assert insertion["n_particles"] == 200 and insertion["diameter"] == settings.diameter
    assert Scene.from_settings(settings, length=scene.length) == scene
    mass = RHO * np.pi / 6 * settings.diameter**3
    t_c, limit = time_step_limit(scene, mass)
    assert scene.time_step <= limit
    assert t_c / scene.time_step > 20  # the contact is resolved by > 20 steps


def test_scene_from_settings_takes_the_scene_fields_and_overrides():
    import dataclasses

    from attrition.io.config import default_config_path, load_config
    from attrition.io.settings import DemSceneSettings, section

    shipped = section(load_config(default_config_path()), "dem.scene", DemSceneSettings)
    settings = dataclasses.replace(
        shipped, friction=0.2, gravity=(0.0, 0.0, -1.0), seed=3, time_step=2e-6
    )
    scene = Scene.from_settings(settings, periodic=False, top_wall=True)
    assert scene.friction == 0.2 and scene.gravity == (0.0, 0.0, -1.0)
    assert scene.time_step == 2e-6 and scene.top_wall and not scene.periodic
    with pytest.raises(ValueError, match="friction"):
        Scene.from_settings(dataclasses.replace(shipped, friction=-1.0))
