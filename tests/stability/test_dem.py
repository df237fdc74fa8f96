"""The DEM time-step atlas: the engine's head-on impacts against the linear spring-dashpot's
exact answers, and the atlas's measured boundary against the guard."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from attrition.dem.scene import RESTITUTION_DECAY_LIMIT, STABILITY_FRACTION
from attrition.dem.spheres import sphere_mass
from attrition.figures.stability.dem import plot
from attrition.io.config import default_config_path, load_config
from attrition.io.settings import BendSettings, DemSceneSettings, section
from attrition.stability import dem, impacts

CONFIG = load_config(default_config_path())
SCENE = section(CONFIG, "dem.scene", DemSceneSettings)
BEND = section(CONFIG, "bend", BendSettings)
R = 0.5 * SCENE.diameter
K = SCENE.stiffness_normal


def _impact(kind: str, e: float, dt_ratio: float, speed: float = 10.0, phases=(0.0, 0.5)):
    def column(gap):
        if kind == "wall":
            return impacts.wall_column(R, SCENE.density, speed, gap)
        return impacts.pair_column(R, R, SCENE.density, speed, gap)

    m_eff = column(0.0).m_eff
    t_c = impacts.exact_contact_time(e, m_eff, K)
    out = impacts.run_column(SCENE, column, restitution=e, time_step=dt_ratio * t_c,
                             phases=np.asarray(phases), contact_time=t_c)  # fmt: skip
    return out, m_eff


@pytest.mark.parametrize("kind", ["wall", "pair"])
@pytest.mark.parametrize("e", [0.01, 0.3, 0.99])
def test_small_steps_give_the_exact_restitution_and_overlap(kind, e):
    """At dt = t_c/200 the engine's rebound is e and its largest overlap
    v sqrt(m*/k) f(zeta), both to 1e-3 (exact: module docstring of stability.impacts)."""
    out, m_eff = _impact(kind, e, 0.005)
    assert out.finite and out.separated.all() and not out.passed_through.any()
    assert np.abs(out.restitution / e - 1.0).max() < 1e-3
    exact = 10.0 * math.sqrt(m_eff / K) * impacts.exact_overlap_factor(impacts.damping_ratio(e))
    assert out.largest_overlap * R == pytest.approx(exact, rel=1e-3)


@pytest.mark.parametrize("kind", ["wall", "pair"])
@pytest.mark.parametrize("e", [0.01, 0.06, 0.2, 0.45])
def test_at_the_guards_largest_step_the_restitution_is_within_one_percent(kind, e):
    """The guard's accuracy part, dt <= t_c 0.07 / |ln e| (time_step_limit), at every one of
    8 phases of the contact's start within a step; at t_c/10, which the guard used to accept,
    the same impacts are off by more than 1 %."""
    phases = np.linspace(0.0, 1.0, 8, endpoint=False)
    fraction = min(STABILITY_FRACTION, RESTITUTION_DECAY_LIMIT / abs(math.log(e)))
    out, _ = _impact(kind, e, fraction, phases=phases)
    assert np.abs(out.restitution / e - 1.0).max() < 0.01
    if e < 0.1:
        old, _ = _impact(kind, e, 0.1, phases=phases)
        assert np.abs(old.restitution / e - 1.0).max() > 0.01


@settings(max_examples=40, deadline=None)
@given(zeta=st.floats(0.0, 0.98))
def test_the_overlap_factor_is_the_maximum_of_the_damped_oscillator(zeta):
    """f(zeta) against the largest value of w0 delta(t) / v sampled finely over a contact."""
    w = math.sqrt(1.0 - zeta * zeta)
    t = np.linspace(0.0, math.pi / w, 200_001)
    sampled = np.max(np.exp(-zeta * t) * np.sin(w * t) / w)
    assert impacts.exact_overlap_factor(zeta) == pytest.approx(sampled, rel=1e-8)


@settings(max_examples=30, deadline=None)
@given(e=st.floats(0.005, 0.999))
def test_the_damping_ratio_gives_the_exact_restitution_and_contact_time(e):
    """e = exp(-pi zeta / sqrt(1 - zeta^2)) and t_c = pi / sqrt(k/m* (1 - zeta^2))."""
    zeta = impacts.damping_ratio(e)
    assert math.exp(-math.pi * zeta / math.sqrt(1.0 - zeta**2)) == pytest.approx(e, rel=1e-12)
    m = float(sphere_mass(R, SCENE.density))
    t_c = math.pi / math.sqrt(K / m * (1.0 - zeta**2))
    assert impacts.exact_contact_time(e, m, K) == pytest.approx(t_c, rel=1e-12)


def test_the_restitution_error_is_second_order_at_small_steps():
    """Halving dt from t_c/100 quarters the error (the integrator is second order)."""
    coarse = np.abs(_impact("pair", 0.3, 0.01)[0].restitution / 0.3 - 1).max()
    fine = np.abs(_impact("pair", 0.3, 0.005)[0].restitution / 0.3 - 1).max()
    assert 1.8 < math.log2(coarse / fine) < 2.2


RANGES = dem.DemAtlasRanges(
    dt_ratios=(0.005, 0.1, 0.5), restitutions=(0.01, 0.9), speeds=(10.0,), phases=(0.0, 0.5),
    pipe_dt_ratios=(0.05, 0.2), pipe_restitutions=(0.3,), pipe_particles=20,
    pipe_length=0.03, pipe_duration=1e-3, pipe_record=20,
)  # fmt: skip


@pytest.fixture(scope="module")
def atlas():
    import xarray as xr

    return xr.merge([dem.head_on_atlas(SCENE, BEND, RANGES), dem.pipe_atlas(SCENE, BEND, RANGES)])


def test_the_atlas_describes_every_variable(atlas):
    for name, var in atlas.variables.items():
        assert "long_name" in var.attrs, name
        if var.dtype.kind in "fi":
            assert "units" in var.attrs, name


def test_the_guard_is_the_engines_and_the_small_step_is_exact(atlas):
    """Accepted where dt <= t_c min(1/10, 0.07/|ln e|) of the run's lightest pair (0.015 t_c
    at e = 0.01); at t_c/200 every impact is exact to 1e-3 and stable; the low restitution is
    far off at t_c/2 and there creates energy."""
    accepted = atlas.accepted.sel(contact="particle-particle")
    assert accepted.sel(restitution=0.9).values.tolist() == [1, 1, 0]
    assert accepted.sel(restitution=0.01).values.tolist() == [1, 0, 0]
    guard = atlas.guard_dt_ratio.sel(contact="particle-particle")
    assert guard.values.tolist() == pytest.approx([0.07 / math.log(100.0), 0.1], rel=1e-12)
    small = atlas.sel(dt_ratio=0.005)
    assert float(small.restitution_error.max()) < 1e-3
    assert not small.unstable.any()
    low = atlas.sel(restitution=0.01, dt_ratio=0.5, contact="particle-particle")
    assert float(low.restitution_error.max()) > 1.0 and bool(low.unstable.all())
    assert float(atlas.blow_up_dt_ratio.sel(restitution=0.01, contact="particle-particle")) == 0.5


def test_the_piece_runs_keep_the_study_ratio_of_step_to_contact_time(atlas):
    """The bend's pieces option scales dt with sqrt(m), so a piece pair sees the dt_ratio of a
    whole pair (less the rounding to whole gas steps)."""
    whole = atlas.study_dt_ratio.sel(contact="particle-particle").values
    piece = atlas.study_dt_ratio.sel(contact="piece-particle").values
    assert np.all(piece <= whole) and np.allclose(piece, whole, rtol=0.02)


def test_the_pipe_scene_runs_and_says_what_the_guard_did(atlas):
    assert set(atlas.pipe_guard_outcome.values.ravel()) <= set(dem.GUARD_OUTCOMES)
    assert str(atlas.pipe_guard_outcome.sel(pipe_dt_ratio=0.2).item()) == "refused"
    assert np.isfinite(atlas.pipe_energy_growth.sel(pipe_dt_ratio=0.05)).all()


def test_the_figure_is_drawn(atlas, tmp_path, drawn_png):
    atlas.attrs.update(guard_stability_fraction=0.1, guard_restitution_decay=0.07,
                       accuracy=0.01, pipe_particles=20,
                       pipe_duration_s=1e-3)  # fmt: skip
    path = tmp_path / "dem.png"
    plot(atlas).savefig(path, dpi=40)
    drawn_png(path, width_in=17, height_in=9, dpi=40)
