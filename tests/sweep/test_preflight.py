"""Issue 24, case 15: the whole study is checked when Snakemake reads the config, from the config
alone (solid fraction, time-step guard, CFL at each sweep velocity, held-drag bound), the key
named, before any job starts (`dem.scene.n_particles: 1000000000` was refused 3 s into the first
development, after Snakemake had deleted that job's output)."""

import copy
import sys
from pathlib import Path

import pytest

from attrition.sweep import preflight
from attrition.sweep.preflight import StudyError, check_study, study_problems, velocity_changes

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "workflow"))
from workflow_copies import copy_project, merged, shipped_config, snakemake


@pytest.fixture
def config():
    return copy.deepcopy(shipped_config())


def test_the_shipped_study_passes(config):
    assert study_problems(config) == []


def test_a_solid_fraction_no_insertion_can_place_is_refused(config):
    config["dem"]["scene"]["n_particles"] = 1_000_000_000
    with pytest.raises(StudyError, match=r"^config: dem\.scene\.n_particles = 1000000000: .*"
                       r"solid fraction 9147 .*cannot exceed 0\.35$"):  # fmt: skip
        check_study(config)


def test_a_gas_step_past_the_cfl_limit_at_a_sweep_velocity_is_refused(config):
    """The study's own velocity passes; at 2000 m/s the coupling interval, scaled down to one
    DEM step of 1e-5 s, is still past the CFL limit (8.2e-6 s): the message names both keys."""
    config["sweep"]["velocities"] = [20.0, 2000.0]
    problems = study_problems(config)
    cfl = [p for p in problems if "gas.cfl" in p]
    assert len(cfl) == 1
    assert cfl[0].startswith("config: gas.coupling.interval = 50 at sweep.velocities[1] = 2000:")


def test_a_step_the_gas_would_carry_a_particle_past_its_radius_in_is_refused(config):
    config["sweep"]["velocities"] = [20.0, 200000.0]
    travel = [p for p in study_problems(config) if "step-travel guard" in p]
    assert len(travel) == 1 and "sweep.velocities[1] = 200000" in travel[0]


def test_a_coupling_interval_past_the_held_drag_bound_is_refused(config, monkeypatch):
    """The shipped particles respond in tau_lin = 0.40 s (N* = 8.1e4 steps of 1e-5 s, far past
    the CFL limit), so a particle of 1 us response time stands in."""
    times = preflight.linear_response_time(
        preflight.study_settings(config).dem.scene, preflight.study_settings(config).gas
    )
    quick = type(times)(times.slip, times.stokes, times.drag, 1.0e-6)
    monkeypatch.setattr(preflight, "linear_response_time", lambda scene, gas: quick)
    held = [p for p in study_problems(config) if "hold the drag" in p]
    assert held and held[0].startswith("config: gas.coupling.interval = 50 at gas.superficial")


def test_velocity_changes_shorten_the_gas_steps_above_the_studys_velocity(config):
    study = preflight.study_settings(config)
    assert velocity_changes(study.gas, 20.0) == {"gas.superficial_velocity": 20.0}
    faster = velocity_changes(study.gas, 30.0, bend=study.bend)
    assert faster["gas.coupling.interval"] == 33
    assert faster["bend.gas_time_step"] == pytest.approx(2.0e-4 * 20 / 30)


def test_snakemake_refuses_the_study_before_any_job(tmp_path):
    bad = merged(shipped_config(), {"dem": {"scene": {"n_particles": 1_000_000_000}}})
    workdir = copy_project(tmp_path, bad)
    (workdir / "results").mkdir()
    good = workdir / "results" / "kept.nc"
    good.write_bytes(b"a good output")
    result = snakemake(workdir, "--dry-run", timeout=300)
    assert result.returncode != 0
    assert "dem.scene.n_particles = 1000000000" in result.stdout + result.stderr
    assert good.read_bytes() == b"a good output"
