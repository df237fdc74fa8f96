"""Copies of the project for the workflow tests: the shipped configuration shrunk by TINY (so
every stage added to the config runs in the tests too, at a size CI can afford), and Snakemake
run on a copy as a user runs it."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import yaml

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
            "timed_steps": 50,
            "timed_particle_steps": 5000,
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
    # a 2 x 2 sweep, one seed; (20 m/s, 0.3, seed 1) is the study's run
    "sweep": {"velocities": [20.0, 25.0], "restitutions": [0.3, 0.6], "seeds": [1]},
}


def merged(base: dict, override: dict) -> dict:
    out = dict(base)
    for key, value in override.items():
        out[key] = merged(base[key], value) if isinstance(value, dict) else value
    return out


def snakemake(
    workdir: Path, *arguments: str, path: str = "", timeout: float | None = None
) -> subprocess.CompletedProcess:
    """`snakemake --cores 2 *arguments` in ``workdir``, as a user runs it (``path`` before the
    virtual environment's bin on PATH); killed after ``timeout`` s (subprocess.TimeoutExpired)."""
    executable = Path(sys.executable).with_name("snakemake")
    env = {"PATH": f"{path}{executable.parent}:/usr/bin:/bin", "HOME": str(workdir)}
    if "PYTHONPATH" in os.environ:  # the checkout under test, for the workflow's own imports
        env["PYTHONPATH"] = os.environ["PYTHONPATH"]
    return subprocess.run(
        [str(executable), "--cores", "2", *arguments],
        cwd=workdir,
        capture_output=True,
        text=True,
        env=env,
        timeout=timeout,
    )


def copy_project(workdir: Path, config: dict) -> Path:
    for folder in ("workflow", "profiles", "config", "data"):
        if (ROOT / folder).exists():
            shutil.copytree(ROOT / folder, workdir / folder)
    shutil.copy(ROOT / "Snakefile", workdir / "Snakefile")
    (workdir / "config" / "config.yaml").write_text(yaml.safe_dump(config))
    return workdir


def shipped_config() -> dict:
    return yaml.safe_load((ROOT / "config" / "config.yaml").read_text())


def jobs(result: subprocess.CompletedProcess) -> dict[str, int]:
    """Jobs per rule of a `snakemake --dry-run` (without the target rule `all`)."""
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    text = result.stdout + result.stderr
    if "Nothing to be done" in text:
        return {}
    table = text[text.index("Job stats") :].split("\n\n")[0]
    counts = {}
    for line in table.splitlines()[3:]:
        rule, _, count = line.rpartition(" ")
        if rule.strip() not in ("all", "total", ""):
            counts[rule.strip()] = int(count)
    return counts
