"""The one sphere-mass formula keeps the simulation's bits; the benchmark verb reads its settings
from --settings JSON or --config, with hand-use overrides."""

import json
import math
from pathlib import Path

import numba
import numpy as np
import pytest

from attrition.cli import build_parser
from attrition.cli.common import settings_from_args
from attrition.dem.benchmark import benchmark_scene
from attrition.dem.spheres import sphere_inertia, sphere_mass
from attrition.io.config import load_config

ROOT = Path(__file__).resolve().parents[2]


def test_sphere_mass_is_bitwise_the_simulation_form():
    radius = np.random.default_rng(0).uniform(1e-4, 3e-3, 1000)
    density = 1234.5
    expected = density * 4.0 / 3.0 * math.pi * radius**3
    np.testing.assert_array_equal(sphere_mass(radius, density), expected)
    assert sphere_mass(1.4e-3, 1000.0) == 1000.0 * 4.0 / 3.0 * math.pi * 1.4e-3**3
    mass = sphere_mass(radius, density)
    np.testing.assert_array_equal(sphere_inertia(mass, radius), 0.4 * mass * radius**2)


def test_sphere_mass_is_callable_from_compiled_code():
    @numba.njit
    def masses(radius, density):
        return sphere_mass(radius, density)

    radius = np.array([1e-3, 2e-3])
    np.testing.assert_allclose(masses(radius, 1000.0), sphere_mass(radius, 1000.0), rtol=1e-15)


def _args(*argv):
    return build_parser().parse_args(["dem-benchmark", "--out", "x.nc", *argv])


def test_dem_benchmark_takes_settings_json_with_overrides():
    dem = load_config(ROOT / "config" / "config.yaml")["dem"]
    args = _args("--settings", json.dumps({"dem": dem}), "--particles", "300", "--steps", "7")
    settings = settings_from_args(args).dem
    assert settings.benchmark.steps == dem["benchmark"]["steps"]
    assert args.particles == [300] and args.steps == 7 and args.threads is None
    scene, insertion = benchmark_scene(settings.scene, 300)
    assert insertion["n_particles"] == 300
    assert scene.length == pytest.approx(
        dem["scene"]["pipe_length"] * 300 / dem["scene"]["n_particles"]
    )


def test_dem_benchmark_reads_a_config_file():
    args = _args("--config", str(ROOT / "config" / "config.yaml"))
    assert args.particles is None and args.steps is None
    assert settings_from_args(args).dem.benchmark.particles
