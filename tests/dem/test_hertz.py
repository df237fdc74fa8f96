"""The Hertz-Mindlin law (attrition.dem.hertz): Hertz's contact time, the requested restitution
at the guard's step for walls and pairs, energy conserved by an elastic contact, a wall impact
as a pair impact against an infinitely heavy and large partner, LIGGGHTS's model hertz to
round-off, and its settings refused at the door with the key named."""

import dataclasses
import math

import numpy as np
import pytest
from scipy.integrate import quad, solve_ivp

from attrition.dem import liggghts
from attrition.dem.engine import advance
from attrition.dem.hertz import (
    HERTZ_TIME_FACTOR,
    HertzMaterial,
    elastic_energy,
    hertz_contact_time,
    hertz_damping_factor,
    hertz_forces,
    hertz_material,
    hertz_max_overlap,
    hertz_window,
    rayleigh_time,
)
from attrition.dem.scene import ContactLaw, Scene, TimeStepError, new_state, time_step_limit
from attrition.dem.verification import RADIUS, head_on_impact, sphere_mass
from attrition.io.config import load_config
from attrition.io.settings import (
    DemContactSettings,
    HertzSettings,
    MaterialSettings,
    study_settings,
)

SPEED = 10.0
# polystyrene (dem.materials) at a tenth of its modulus, the time step resolving SPEED
MATERIAL = HertzMaterial("polystyrene", 3.0e8, 0.33, 10.0, SPEED)
RESTITUTIONS = [0.06, 0.3, 0.4, 0.6, 0.9]


def _damped_hertz_restitution(beta: float) -> float:
    """The damped Hertz oscillator m x'' = -K x^{3/2} - 2 beta sqrt(3/2 K m) x^{1/4} x' (the
    engine's dashpot, S_n = 3/2 K sqrt(x)) in units m = K = v0 = 1, solved to 1e-13."""
    c = 2.0 * beta * math.sqrt(1.5)

    def rhs(_t, y):
        x = max(y[0], 0.0)
        return [y[1], -(x**1.5) - c * x**0.25 * y[1]]

    def parted(_t, y):
        return y[0]

    parted.terminal = True
    parted.direction = -1
    sol = solve_ivp(
        rhs, [0.0, 100.0], [0.0, 1.0], events=parted, rtol=1e-13, atol=1e-16, method="DOP853",
        first_step=1e-6,
    )  # fmt: skip
    return -float(sol.y_events[0][0][1])


def test_the_time_factor_is_hertz_integral():
    # t_H = 2 delta_max / v int_0^1 dx / sqrt(1 - x^{5/2}),
    # delta_max = (15 m v^2 / (16 E* sqrt R))^{2/5}
    integral, _ = quad(lambda x: 1.0 / math.sqrt(1.0 - x**2.5), 0.0, 1.0, limit=200)
    assert HERTZ_TIME_FACTOR == pytest.approx(2.0 * integral * (15.0 / 16.0) ** 0.4, rel=1e-9)
    assert HERTZ_TIME_FACTOR == pytest.approx(2.868, abs=5e-4)
    m, r, e_star, v = 1.1e-5, 1.4e-3, 1.7e8, 7.0
    t = hertz_contact_time(m, r, e_star, v)
    assert t == pytest.approx(2.0 * integral * hertz_max_overlap(m, r, e_star, v) / v, rel=1e-9)


@pytest.mark.parametrize("e", [0.06, 0.3, 0.5, 0.9])
def test_liggghts_damping_gives_the_requested_restitution_in_the_continuous_contact(e):
    assert _damped_hertz_restitution(hertz_damping_factor(e)) == pytest.approx(e, rel=1e-9)


@pytest.mark.parametrize("wall", [True, False], ids=["particle-wall", "particle-particle"])
def test_undamped_contact_lasts_hertz_contact_time(wall):
    result = head_on_impact(1.0, wall=wall, material=MATERIAL, speed=SPEED, dt_fraction=1 / 50)
    assert result.duration == pytest.approx(result.contact_time, rel=1e-2)
    assert result.duration == pytest.approx(result.contact_time, rel=1e-3)
    assert result.restitution == pytest.approx(1.0, abs=1e-3)


@pytest.mark.parametrize("wall", [True, False], ids=["particle-wall", "particle-particle"])
@pytest.mark.parametrize("e", RESTITUTIONS)
def test_restitution_within_one_percent_at_the_guards_step(e, wall):
    m = sphere_mass()
    probe = Scene(
        geometry="pipe", length=0.05, periodic=False, bottom_wall=True, restitution_pp=e,
        restitution_pw=e, contact=DemContactSettings(law="hertz", hertz=HertzSettings("p")),
        material=MATERIAL,
    )  # fmt: skip
    # the pair's own limit (the pipe's wall contact, of the full mass, would be longer)
    dt = time_step_limit(probe, m, pairs=True, radius_min=RADIUS)[1]
    for phase in (0.0, 0.37, 0.81):
        result = head_on_impact(
            e, wall=wall, material=MATERIAL, speed=SPEED, phase=phase, time_step=dt
        )
        assert result.restitution == pytest.approx(e, rel=1e-2), phase


def test_the_guard_refuses_a_step_past_its_limit():
    scene = Scene(
        geometry="pipe", length=0.05, periodic=False, bottom_wall=True, restitution_pp=0.3,
        restitution_pw=0.3, contact=DemContactSettings(law="hertz", hertz=HertzSettings("p")),
        material=MATERIAL, time_step=1e-5,
    )  # fmt: skip
    state = new_state(
        scene, np.array([[0.0, 0.0, 0.01]]), np.zeros((1, 3)), np.array([RADIUS]), 1e3
    )
    with pytest.raises(TimeStepError, match="Hertz"):
        advance(state, scene, n_steps=1)
    with pytest.raises(ValueError, match="radius_min"):
        time_step_limit(scene, 1e-5)


def test_a_faster_design_speed_shortens_the_guards_step():
    fast = dataclasses.replace(MATERIAL, design_impact_speed=4 * SPEED)
    scenes = [
        Scene(restitution_pp=0.3, restitution_pw=0.3, material=m,
              contact=DemContactSettings(law="hertz", hertz=HertzSettings("p")))
        for m in (MATERIAL, fast)
    ]  # fmt: skip
    slow_dt, fast_dt = (time_step_limit(s, 1e-5, radius_min=RADIUS)[1] for s in scenes)
    assert fast_dt / slow_dt == pytest.approx(4**-0.2, rel=1e-12)


def test_an_elastic_pair_contact_conserves_energy_within_the_integrators_bound():
    """Frictionless, e = 1, head-on: kinetic plus Hertz elastic energy at every step point
    stays within (pi dt / t_c)^2 / 4 of the start (velocity Verlet's bounded energy error for
    an oscillation of half-period t_c; measured 6.5e-4 at dt = t_c / 50), and the error falls
    as dt^2 (4.1x from t_c / 50 to t_c / 100)."""

    def worst(fraction):
        scene = Scene(
            geometry="box", length=0.03, box_width=0.03, friction=0.0, restitution_pp=1.0,
            restitution_pw=1.0, gravity=(0.0, 0.0, 0.0), skin=RADIUS,
            contact=DemContactSettings(law="hertz", hertz=HertzSettings("p")), material=MATERIAL,
        )  # fmt: skip
        m = sphere_mass()
        t_c = hertz_contact_time(0.5 * m, 0.5 * RADIUS, MATERIAL.effective_modulus, SPEED)
        scene = dataclasses.replace(scene, time_step=fraction * t_c)
        lead = 3.3 * scene.time_step * SPEED
        pos = np.array(
            [[0.015, 0.015, 0.015 - RADIUS - lead / 2], [0.015, 0.015, 0.015 + RADIUS + lead / 2]]
        )
        vel = np.array([[0.0, 0.0, 0.5 * SPEED], [0.0, 0.0, -0.5 * SPEED]])
        state = new_state(scene, pos, vel, np.full(2, RADIUS), 1000.0)
        e0 = 0.25 * m * SPEED**2
        errors = []
        for _ in range(int(1.6 / fraction) + 10):
            advance(state, scene, n_steps=1)
            delta = 2 * RADIUS - (state.position[1, 2] - state.position[0, 2])
            kinetic = 0.5 * m * float((state.velocity**2).sum())
            stored = elastic_energy(delta, 0.5 * RADIUS, MATERIAL.effective_modulus)
            errors.append(abs(kinetic + stored - e0) / e0)
        return max(errors)

    coarse, fine = worst(1 / 50), worst(1 / 100)
    assert coarse < (math.pi / 50) ** 2 / 4
    assert fine < (math.pi / 100) ** 2 / 4
    assert coarse / fine > 3.5


def test_a_wall_is_a_pair_partner_infinitely_heavy_and_large():
    """The kernels' pair force with partner mass and radius M, R -> inf tends to the wall's
    (R* = r, m* = m), and the engine's wall impact lasts what Hertz's law gives for them."""
    m, r, e_star, g_star = sphere_mass(), RADIUS, MATERIAL.effective_modulus, 1.1e8
    beta = hertz_damping_factor(0.3)
    de, w, m32, m14 = hertz_window(2e-5, 1.5, 1e-6)
    wall = hertz_forces(de, w, m32, m14, 1.5, r, m, e_star, g_star, beta)
    for big in (1e6, 1e12):
        pair = hertz_forces(
            de, w, m32, m14, 1.5, r * (big * r) / (r + big * r), m * (big * m) / (m + big * m),
            e_star, g_star, beta,
        )  # fmt: skip
        assert np.allclose(pair, wall, rtol=2.0 / big, atol=0.0)
    impact = head_on_impact(1.0, wall=True, material=MATERIAL, speed=SPEED, dt_fraction=1 / 50)
    assert impact.contact_time == hertz_contact_time(m, r, e_star, SPEED)
    assert impact.duration == pytest.approx(impact.contact_time, rel=1e-3)


def test_the_window_means_are_exact_for_a_line():
    """Partly in contact, the means of delta^{3/2}, delta^{1/4} and delta over the window are
    those of the linearised overlap: int_root^{dt/2} (delta + rate t)^p dt / dt
    = s^{p+1} / ((p + 1) rate dt), s the overlap at the window's end."""
    delta, rate, dt = 1e-7, 0.5, 1e-6
    de, w, m32, m14 = hertz_window(delta, rate, dt)
    assert 0.0 < w < 1.0
    s = delta + 0.5 * rate * dt

    def mean(p):
        return s ** (p + 1) / ((p + 1) * rate * dt)

    assert m32 == pytest.approx(mean(1.5), rel=1e-12)
    assert m14 == pytest.approx(mean(0.25), rel=1e-12)
    assert de == pytest.approx(mean(1.0), rel=1e-12)
    assert w == pytest.approx(s / (rate * dt), rel=1e-12)
    assert hertz_window(2e-6, rate, dt) == pytest.approx((2e-6, 1.0, 2e-6**1.5, 2e-6**0.25))


def test_rayleigh_time_of_glass():
    # 2.8 mm soda-lime glass: E 69 GPa, nu 0.23, 2500 kg/m^3: G = 28.0 GPa, pi r sqrt(rho/G)
    # = 1.314 us, over 0.1631 nu + 0.8766 = 0.9141: 1.438 us (by hand)
    assert rayleigh_time(1.4e-3, 2500.0, 6.9e10, 0.23) == pytest.approx(1.438e-6, rel=2e-3)


# --- settings at the door ----------------------------------------------------------------------


def _config(**changes):
    config = load_config("config/config.yaml")
    config["dem"]["contact"]["law"] = "hertz"
    for key, value in changes.items():
        config["dem"]["contact"]["hertz"][key] = value
    return config


def test_the_shipped_materials_make_a_hertz_law():
    law = ContactLaw.from_settings(study_settings(_config()).dem)
    assert law.material.name == "polystyrene"
    assert law.material.young_modulus == pytest.approx(3.0e9 / 100.0)
    assert law.label == "hertz polystyrene E/100"


def test_an_unknown_material_is_refused_naming_the_key():
    with pytest.raises(ValueError, match=r"dem.contact.hertz.material = 'steel'.*polystyrene"):
        ContactLaw.from_settings(study_settings(_config(material="steel")).dem)


@pytest.mark.parametrize("young", [-1.0e9, 0.0, math.nan])
def test_a_modulus_that_is_not_positive_is_refused(young):
    material = MaterialSettings("bad", young, 0.3, "test")
    with pytest.raises(ValueError, match="young_modulus"):
        hertz_material(HertzSettings("bad"), (material,))


@pytest.mark.parametrize("nu", [-1.0, 0.5, 0.7, math.nan])
def test_a_poisson_ratio_outside_its_range_is_refused(nu):
    material = MaterialSettings("bad", 1e9, nu, "test")
    with pytest.raises(ValueError, match=r"poisson_ratio must be in \(-1, 0.5\)"):
        hertz_material(HertzSettings("bad"), (material,))


def test_a_reduction_below_one_is_refused():
    material = MaterialSettings("m", 1e9, 0.3, "test")
    with pytest.raises(ValueError, match="modulus_reduction"):
        hertz_material(HertzSettings("m", modulus_reduction=0.5), (material,))


def test_the_schema_refuses_a_bad_material_naming_it():
    from attrition.io.config import ConfigError, validate_config

    config = _config()
    config["dem"]["materials"][0]["poisson_ratio"] = 0.6
    with pytest.raises(ConfigError, match="poisson_ratio"):
        validate_config(config, source="test")


def test_hertz_without_a_material_is_refused_by_the_scene():
    with pytest.raises(ValueError, match="needs a material"):
        Scene(contact=DemContactSettings(law="hertz", hertz=HertzSettings("p")))


# --- LIGGGHTS's model hertz -------------------------------------------------------------------

needs_liggghts = pytest.mark.skipif(
    liggghts.executable() is None,
    reason="liggghts is not on PATH (scripts/install_liggghts.sh installs Debian's package)",
)


@needs_liggghts
def test_liggghts_model_hertz_gives_the_same_trajectories_to_round_off(tmp_path):
    """A spinning sphere sliding into the pipe wall and an oblique pair collision, with
    LIGGGHTS's contact choices under the Hertz law, in both engines."""
    r_pipe = 0.02
    contact = dataclasses.replace(
        liggghts.LIGGGHTS_CONTACT, law="hertz", hertz=HertzSettings("polystyrene")
    )
    scene = Scene(
        geometry="pipe", length=0.1, pipe_diameter=2 * r_pipe, periodic=True, friction=0.3,
        restitution_pp=0.3, restitution_pw=0.3, time_step=2e-6, skin=2.8e-3, overlap_limit=0.25,
        contact=contact, material=dataclasses.replace(MATERIAL, design_impact_speed=3.0),
    )  # fmt: skip
    position = np.array(
        [[r_pipe - RADIUS - 2e-4, 0.0, 0.05], [-0.004, 0.0, 0.02], [0.0, 0.0, 0.0245]]
    )
    velocity = np.array([[0.6, 0.8, 2.0], [0.5, 0.05, 0.3], [-0.5, 0.1, -0.2]])
    state = new_state(scene, position, velocity, np.full(3, RADIUS), 1000.0)
    state.angular_velocity[:] = [[0.0, 50.0, -30.0], [10.0, 0.0, 5.0], [0.0, -20.0, 0.0]]
    start = state.copy()
    run = liggghts.run(scene, state, steps=3500, dump_every=3500, workdir=tmp_path)
    advance(state, scene, n_steps=3500)
    there = run.frames[-1]
    assert np.all(np.abs(state.velocity - start.velocity).max(axis=1) > 0.05)
    assert np.abs(state.position - there.position).max() < 1e-12
    assert np.abs(state.velocity - there.velocity).max() < 1e-10
    assert np.abs(state.angular_velocity - there.angular_velocity).max() < 1e-7


@needs_liggghts
def test_the_hertz_crosscheck_of_the_pipe_scene_agrees_with_the_same_choices(tmp_path):
    """The verb's computation under the shipped Hertz law (polystyrene at E/100) on the first
    0.01 s of the paper's scene, two replicas, at the step its guard accepts."""
    from attrition.dem.benchmark import benchmark_scene
    from attrition.dem.crosscheck import crosscheck
    from attrition.dem.scene import accepted_time_step, insert_particles
    from attrition.io.settings import DemCrosscheckSettings

    dem = study_settings(_config()).dem
    law = ContactLaw.from_settings(dem)
    scene, insertion = benchmark_scene(dem.scene, 1000, law.contact, law.material)
    state = insert_particles(scene, **insertion)
    limit = time_step_limit(scene, float(state.mass.min()), radius_min=0.5 * dem.scene.diameter)
    scene = dataclasses.replace(scene, time_step=accepted_time_step(scene.time_step, limit[1]))
    check = DemCrosscheckSettings(duration=0.01, record_interval=0.005, replicas=2,
                                  perturbation=1e-6)  # fmt: skip
    ds = crosscheck(scene, state, check, seed=1, workdir=tmp_path)
    assert ds.attrs["contact_law"] == "hertz"
    v = ds.mean_axial_velocity
    assert float(np.abs(v.sel(case="liggghts_choices") - v.sel(case="liggghts")).max()) < 1e-9
    assert np.array_equal(
        ds.wall_contacts.sel(case="liggghts_choices"), ds.wall_contacts.sel(case="liggghts")
    )
    assert str(ds.contact_law_of_case.sel(case="liggghts_choices").values) == "hertz"
