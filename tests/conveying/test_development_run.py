"""The development run: reproducible, resumable bit for bit, and free of gas work without gas."""

import dataclasses

import numpy as np
import pytest

from attrition.conveying import cfd_dem, development
from attrition.conveying.checkpoint import coupled_state_from_dataset
from attrition.dem import engine
from attrition.io.netcdf import read_dataset, write_dataset


def quiet(line):
    pass


def develop(settings, **kwargs):
    """A development run of the small scene (``kwargs``: restitution, seed, ...)."""
    run = settings.conveying.development
    if "duration" in kwargs:
        run = dataclasses.replace(run, duration=kwargs.pop("duration"))
    return development.develop(settings.dem.scene, settings.gas, run, **kwargs)


def scene_of(settings, **kwargs):
    return development.coupled_scene(settings.dem.scene, settings.gas, **kwargs)


def data_only(ds):
    return ds.drop_attrs()


def test_same_seed_same_contents(settings):
    runs = [develop(settings, restitution=0.3, seed=7, progress=quiet) for _ in range(2)]
    assert data_only(runs[0]).identical(data_only(runs[1]))
    other = develop(settings, restitution=0.3, seed=8, progress=quiet)
    assert not np.array_equal(other.state_position.values, runs[0].state_position.values)


def test_resumed_run_equals_the_uninterrupted_one(settings, tmp_path):
    full = develop(settings, restitution=0.3, seed=3, progress=quiet)
    checkpoint = tmp_path / "run.checkpoint.nc"
    develop(settings, restitution=0.3, seed=3, duration=0.02, checkpoint=checkpoint, progress=quiet)
    assert checkpoint.is_file()
    lines = []
    resumed = develop(
        settings, restitution=0.3, seed=3, checkpoint=checkpoint, progress=lines.append
    )
    assert any("resuming" in line for line in lines)
    for name in ("state_position", "state_velocity", "state_angular_velocity", "gas_u_z"):
        np.testing.assert_array_equal(resumed[name].values, full[name].values, err_msg=name)
    np.testing.assert_array_equal(resumed.solids_velocity.values, full.solids_velocity.values)


def test_checkpoint_of_other_parameters_is_not_resumed(settings, tmp_path):
    checkpoint = tmp_path / "run.checkpoint.nc"
    develop(settings, restitution=0.3, seed=3, checkpoint=checkpoint, progress=quiet)
    lines = []
    develop(settings, restitution=0.4, seed=3, checkpoint=checkpoint, progress=lines.append)
    assert not any("resuming" in line for line in lines)


def test_run_identity_leaves_out_the_duration_and_the_gas_benchmark(settings):
    """A longer run continues a shorter one, and the identity is the same whether the gas
    settings came with their benchmark part (--config) or without (--settings of the rule)."""
    scene, gas, run = settings.dem.scene, settings.gas, settings.conveying.development
    assert gas.benchmark is not None

    def identity(gas, run, **kwargs):
        return development.run_identity(
            scene, gas, run, **{"restitution": 0.3, "seed": 1, "time_step": 1e-5, **kwargs}
        )

    reference = identity(gas, run)
    assert identity(dataclasses.replace(gas, benchmark=None), run) == reference
    assert identity(gas, dataclasses.replace(run, duration=99.0)) == reference
    assert identity(gas, dataclasses.replace(run, radial_bins=3)) != reference
    assert identity(gas, run, seed=2) != reference
    assert identity(dataclasses.replace(gas, viscosity=2e-5), run) != reference


def test_written_state_continues_exactly(settings, tmp_path):
    """The file holds everything needed: a run continued from it equals one that never stopped."""
    scene = scene_of(settings, restitution=0.3)
    state = development.initial_state(settings.dem.scene, scene, seed=11)
    state = cfd_dem.advance(state, scene, n_steps=2 * scene.interval)
    ds = development._assemble(scene, state, [0.0], [development.flow_diagnostics(scene, state)],
                               settings.conveying.development)  # fmt: skip
    path = write_dataset(ds, tmp_path / "state.nc", title="test")
    restored = coupled_state_from_dataset(read_dataset(path))
    a = cfd_dem.advance(state, scene, n_steps=3 * scene.interval)
    b = cfd_dem.advance(restored, scene, n_steps=3 * scene.interval)
    np.testing.assert_array_equal(a.particles.position, b.particles.position)
    np.testing.assert_array_equal(a.gas.u_z, b.gas.u_z)
    np.testing.assert_array_equal(a.drag, b.drag)


def test_without_gas_no_gas_work_is_done(settings, monkeypatch):
    scene = scene_of(settings, restitution=0.3)
    particles_only = cfd_dem.CoupledScene(scene.particles, None, scene.interval)
    state = development.initial_state(settings.dem.scene, particles_only, seed=2)
    assert state.gas is None
    reference = state.particles.copy()

    def forbidden(*args, **kwargs):
        raise AssertionError("gas work in a scene without gas")

    monkeypatch.setattr(cfd_dem, "gas_step", forbidden)
    for name in ("cell_fields", "porosity_field", "particle_drag"):
        monkeypatch.setattr(cfd_dem.coupling, name, forbidden)
    cfd_dem.advance(state, particles_only, n_steps=37)
    engine.advance(reference, scene.particles, n_steps=37)
    np.testing.assert_array_equal(state.particles.position, reference.position)


def test_steps_must_fill_whole_gas_intervals(settings):
    scene = scene_of(settings, restitution=0.3)
    state = development.initial_state(settings.dem.scene, scene, seed=2)
    with pytest.raises(ValueError, match="multiple of the coupling interval"):
        cfd_dem.advance(state, scene, n_steps=scene.interval + 1)


def test_half_time_step_keeps_the_gas_step(settings):
    base = scene_of(settings, restitution=0.3)
    half = scene_of(settings, restitution=0.3, time_step=settings.dem.scene.time_step / 2)
    assert half.interval == 2 * base.interval
    assert half.gas_time_step == pytest.approx(base.gas_time_step)


def test_checkpoint_past_the_end_is_set_aside_not_resumed(settings, tmp_path):
    """Issue 24, case 1: a checkpoint of a longer run (duration 0.04 s) is not resumed by a
    shorter one (0.02 s): the result holds the shorter run's records only, bit for bit."""
    checkpoint = tmp_path / "run.checkpoint.nc"
    develop(settings, restitution=0.3, seed=3, checkpoint=checkpoint, progress=quiet)  # 0.04 s
    assert checkpoint.is_file()
    lines = []
    short = develop(
        settings, restitution=0.3, seed=3, duration=0.02, checkpoint=checkpoint,
        progress=lines.append,
    )  # fmt: skip
    fresh = develop(settings, restitution=0.3, seed=3, duration=0.02, progress=quiet)
    assert not any("resuming" in line for line in lines)
    assert any("past this run's end" in line and "set aside" in line for line in lines)
    assert (tmp_path / "run.checkpoint.nc.stale").is_file()
    assert short.sizes["time"] == fresh.sizes["time"] == 3
    assert data_only(short).identical(data_only(fresh))


@pytest.mark.parametrize("damage", ["truncated", "other_version", "other_seed"])
def test_unreadable_or_foreign_checkpoint_is_set_aside(settings, tmp_path, damage):
    """Issue 24, case 3: a truncated checkpoint, or one of another package version or seed, is
    renamed .stale with a one-line message naming it, and the run starts afresh."""
    checkpoint = tmp_path / "run.checkpoint.nc"
    develop(settings, restitution=0.3, seed=3, duration=0.02, checkpoint=checkpoint, progress=quiet)
    if damage == "truncated":
        data = checkpoint.read_bytes()
        checkpoint.write_bytes(data[: len(data) // 2])
    else:
        saved = read_dataset(checkpoint)
        key, value = {
            "other_version": ("checkpoint_package_version", "0.0.0"),
            "other_seed": ("checkpoint_seed", 4),
        }[damage]
        write_dataset(saved.assign_attrs({key: value}), checkpoint, title="t")
    lines = []
    ran = develop(settings, restitution=0.3, seed=3, checkpoint=checkpoint, progress=lines.append)
    fresh = develop(settings, restitution=0.3, seed=3, progress=quiet)
    aside = [line for line in lines if "set aside" in line]
    assert len(aside) == 1 and str(checkpoint) in aside[0] and "\n" not in aside[0]
    assert (tmp_path / "run.checkpoint.nc.stale").is_file()
    assert not any("resuming" in line for line in lines)
    assert data_only(ran).identical(data_only(fresh))
