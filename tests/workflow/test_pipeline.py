"""The Snakemake workflow end to end, on a copy of the project with a tiny configuration.

The copy holds the Snakefile, workflow/, config/ and data/; the shipped config.yaml is loaded and
shrunk by TINY (so every stage added to the config runs here too, at a size CI can afford).
"""

import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from attrition.io.netcdf import read_dataset

ROOT = Path(__file__).resolve().parents[2]

TINY = {
    "model": {
        "series_benchmark": {
            "n_error_points": 30,
            "timing_array_size": 5000,
            "naive_terms": [10, 100],
            "repeats": 1,
            "max_timing_seconds": 0.05,
        },
        "pde_verification": {"space_points": [21, 41, 81]},
    },
    "gas": {
        "grid": {"axial_cells": 10},
        "benchmark": {
            "poiseuille": {"cells_across": [6, 8, 10], "steady_tolerance": 1.0e-6},
            "coupled": {"pipe_length": 0.2, "particles": 100, "steps": 5},
        },
    },
    "dem": {
        "scene": {"n_particles": 100, "pipe_length": 0.2},
        "benchmark": {
            "particles": [100],
            "threads": [1],
            "steps": 200,
            "parallel_steps": 50,
            "split_steps": 50,
            "accuracy": {
                "restitutions": [0.3],
                "dt_fractions": [0.05, 0.02],
                "box_particles": 60,
                "box_contact_times": 20,
            },
        },
    },
    "conveying": {
        "restitutions": [0.3],
        "seeds": [1],
        "half_time_step": False,
        "development": {"duration": 0.02, "checkpoint_interval": 0.01},
        "benchmark": {
            "cost_duration": 0.005,
            "threads": [1],
            "error_duration": 0.005,
            "grids": [[8, 10], [6, 5]],
            "intervals": [25, 50],
        },
    },
    "bend": {"duration": 0.01, "record_interval": 0.002},
}


def merged(base: dict, override: dict) -> dict:
    out = dict(base)
    for key, value in override.items():
        out[key] = merged(base[key], value) if isinstance(value, dict) else value
    return out


def snakemake(workdir: Path, *arguments: str) -> subprocess.CompletedProcess:
    executable = Path(sys.executable).with_name("snakemake")
    return subprocess.run(
        [str(executable), "--cores", "2", *arguments],
        cwd=workdir,
        capture_output=True,
        text=True,
        env={"PATH": f"{executable.parent}:/usr/bin:/bin", "HOME": str(workdir)},
    )


@pytest.fixture(scope="module")
def project(tmp_path_factory):
    workdir = tmp_path_factory.mktemp("project")
    shutil.copy(ROOT / "Snakefile", workdir)
    for folder in ("workflow", "config", "data"):
        if (ROOT / folder).exists():
            shutil.copytree(ROOT / folder, workdir / folder)
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    (workdir / "config" / "config.yaml").write_text(yaml.safe_dump(merged(config, TINY)))
    result = snakemake(workdir)
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    return workdir


def test_model_stage_builds_its_targets(project):
    for target in (
        "results/model/series_benchmark.nc",
        "results/model/pde_verification.nc",
        "results/figures/series_benchmark.png",
        "results/figures/pde_verification.png",
        "results/figures/model_limits.png",
    ):
        assert (project / target).is_file(), target
    bench = read_dataset(project / "results/model/series_benchmark.nc")
    assert float(bench.max_relative_error.sel(evaluator="exact")) < 1e-14
    assert bench.attrs["config_sha256"]


def test_conveying_stage_builds_a_developed_state(project):
    developed = read_dataset(project / "results/dem/developed_e0.3_s1.nc")
    assert developed.attrs["developed"] in ("true", "false")
    assert developed.state_position.shape == (100, 3)
    assert float(developed.time[-1]) == pytest.approx(0.02)
    assert not list((project / "results/dem").glob(".*checkpoint*"))  # removed once complete
    assert (project / "results/benchmarks/coupled.nc").is_file()


def test_second_run_does_nothing(project):
    result = snakemake(project, "--dry-run")
    assert result.returncode == 0
    assert "Nothing to be done" in result.stdout + result.stderr


def test_changing_a_parameter_reruns_only_what_depends_on_it(project):
    config_path = project / "config" / "config.yaml"
    config = yaml.safe_load(config_path.read_text())
    config["model"]["model_limits"]["tau_max"] = 50.0
    config_path.write_text(yaml.safe_dump(config))
    result = snakemake(project, "--dry-run", "--quiet", "rules")
    summary = result.stdout + result.stderr
    assert "model_limits" in summary
    assert "series_benchmark" not in summary
    assert "pde_verification" not in summary


def test_invalid_config_is_refused_before_anything_runs(project, tmp_path):
    config = yaml.safe_load((project / "config" / "config.yaml").read_text())
    config["model"]["pde_verification"]["lambda_ftcs"] = 0.9
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(config))
    result = snakemake(project, "--dry-run", "--configfile", str(bad))
    assert result.returncode != 0
    assert "lambda_ftcs" in result.stdout + result.stderr
