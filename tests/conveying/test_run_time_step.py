"""The DEM step of a run at each restitution: the configured one where the guard accepts it,
else the largest whole fraction of ten configured steps that it accepts, with the development's
gas step unchanged."""

import math

import pytest

from attrition.conveying.development import coupled_scene, particle_scene, run_time_step
from attrition.dem import TimeStepError, check_time_step
from attrition.dem.spheres import sphere_mass
from attrition.io.config import default_config_path, load_config
from attrition.io.settings import DemSceneSettings, GasSettings, section

CONFIG = load_config(default_config_path())
SCENE = section(CONFIG, "dem.scene", DemSceneSettings)
GAS = section(CONFIG, "gas", GasSettings)
MASS = float(sphere_mass(0.5 * SCENE.diameter, SCENE.density))


@pytest.mark.parametrize("e", [0.3, 0.4, 0.6, 0.9])
def test_the_configured_step_where_the_guard_accepts_it(e):
    assert run_time_step(SCENE, e) == SCENE.time_step  # bit for bit: those runs are unchanged


def test_the_paper_lowest_restitution_takes_a_thirteenth_of_ten_steps():
    """e = 0.06: 1e-5 s would put the pair restitution 1.15 % off (the stability atlas)."""
    with pytest.raises(TimeStepError):
        check_time_step(particle_scene(SCENE, restitution=0.06), MASS)
    step = run_time_step(SCENE, 0.06)
    assert step == pytest.approx(10 * SCENE.time_step / 13, rel=1e-15)
    check_time_step(particle_scene(SCENE, restitution=0.06, time_step=step), MASS)
    with pytest.raises(TimeStepError):
        check_time_step(
            particle_scene(SCENE, restitution=0.06, time_step=10 * SCENE.time_step / 12), MASS
        )


@pytest.mark.parametrize("e", [0.06, 0.1, 0.3])
def test_the_development_keeps_its_gas_step(e):
    configured = GAS.coupling.interval * SCENE.time_step
    scene = coupled_scene(SCENE, GAS, restitution=e, time_step=run_time_step(SCENE, e))
    assert math.isclose(scene.gas_time_step, configured, rel_tol=1e-12)
