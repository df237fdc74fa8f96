"""The development run: reproducible, resumable bit for bit, and free of gas work without gas."""

import numpy as np
import pytest

from attrition.conveying import cfd_dem
from attrition.conveying import development as conveying
from attrition.conveying.checkpoint import coupled_state_from_dataset
from attrition.dem import engine
from attrition.io.netcdf import read_dataset, write_dataset


def settings(config):
    return conveying.DevelopmentSettings.from_config(config["conveying"]["development"])


def quiet(line):
    pass


def data_only(ds):
    return ds.drop_attrs()


def test_same_seed_same_contents(config):
    runs = [
        conveying.develop(
            config, restitution=0.3, seed=7, settings=settings(config), progress=quiet
        )
        for _ in range(2)
    ]
    assert data_only(runs[0]).identical(data_only(runs[1]))
    other = conveying.develop(
        config, restitution=0.3, seed=8, settings=settings(config), progress=quiet
    )
    assert not np.array_equal(other.state_position.values, runs[0].state_position.values)


def test_resumed_run_equals_the_uninterrupted_one(config, tmp_path):
    full = conveying.develop(
        config, restitution=0.3, seed=3, settings=settings(config), progress=quiet
    )
    checkpoint = tmp_path / "run.checkpoint.nc"
    half = settings(config).__class__(**{**settings(config).__dict__, "duration": 0.02})
    conveying.develop(
        config, restitution=0.3, seed=3, settings=half, checkpoint=checkpoint, progress=quiet
    )
    assert checkpoint.is_file()
    lines = []
    resumed = conveying.develop(
        config,
        restitution=0.3,
        seed=3,
        settings=settings(config),
        checkpoint=checkpoint,
        progress=lines.append,
    )
    assert any("resuming" in line for line in lines)
    for name in ("state_position", "state_velocity", "state_angular_velocity", "gas_u_z"):
        np.testing.assert_array_equal(resumed[name].values, full[name].values, err_msg=name)
    np.testing.assert_array_equal(resumed.solids_velocity.values, full.solids_velocity.values)


def test_checkpoint_of_other_parameters_is_not_resumed(config, tmp_path):
    checkpoint = tmp_path / "run.checkpoint.nc"
    conveying.develop(
        config,
        restitution=0.3,
        seed=3,
        settings=settings(config),
        checkpoint=checkpoint,
        progress=quiet,
    )
    lines = []
    conveying.develop(
        config,
        restitution=0.4,
        seed=3,
        settings=settings(config),
        checkpoint=checkpoint,
        progress=lines.append,
    )
    assert not any("resuming" in line for line in lines)


def test_written_state_continues_exactly(config, tmp_path):
    """The file holds everything needed: a run continued from it equals one that never stopped."""
    scene = conveying.coupled_scene(config, restitution=0.3)
    state = conveying.initial_state(config, scene, seed=11)
    state = cfd_dem.advance(state, scene, n_steps=2 * scene.interval)
    ds = conveying._assemble(scene, state, [0.0], [conveying.flow_diagnostics(scene, state)],
                             settings(config))  # fmt: skip
    path = write_dataset(ds, tmp_path / "state.nc", title="test")
    restored = coupled_state_from_dataset(read_dataset(path))
    a = cfd_dem.advance(state, scene, n_steps=3 * scene.interval)
    b = cfd_dem.advance(restored, scene, n_steps=3 * scene.interval)
    np.testing.assert_array_equal(a.particles.position, b.particles.position)
    np.testing.assert_array_equal(a.gas.u_z, b.gas.u_z)
    np.testing.assert_array_equal(a.drag, b.drag)


def test_without_gas_no_gas_work_is_done(config, monkeypatch):
    scene = conveying.coupled_scene(config, restitution=0.3)
    particles_only = cfd_dem.CoupledScene(scene.particles, None, scene.interval)
    state = conveying.initial_state(config, particles_only, seed=2)
    assert state.gas is None
    reference = state.particles.copy()

    def forbidden(*args, **kwargs):
        raise AssertionError("gas work in a scene without gas")

    monkeypatch.setattr(cfd_dem, "gas_step", forbidden)
    monkeypatch.setattr(cfd_dem.coupling, "porosity_field", forbidden)
    cfd_dem.advance(state, particles_only, n_steps=37)
    engine.advance(reference, scene.particles, n_steps=37)
    np.testing.assert_array_equal(state.particles.position, reference.position)


def test_steps_must_fill_whole_gas_intervals(config):
    scene = conveying.coupled_scene(config, restitution=0.3)
    state = conveying.initial_state(config, scene, seed=2)
    with pytest.raises(ValueError, match="multiple of the coupling interval"):
        cfd_dem.advance(state, scene, n_steps=scene.interval + 1)


def test_half_time_step_keeps_the_gas_step(config):
    base = conveying.coupled_scene(config, restitution=0.3)
    half = conveying.coupled_scene(
        config, restitution=0.3, time_step=config["dem"]["scene"]["time_step"] / 2
    )
    assert half.interval == 2 * base.interval
    assert half.gas_time_step == pytest.approx(base.gas_time_step)
