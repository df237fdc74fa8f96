"""Periodic wrap along the pipe: a particle leaving the top re-enters at the bottom with the
same velocity and radial position, and contacts across the seam are kept."""

import numpy as np
import pytest
from dem_helpers import RHO, D, frictional_pipe

from attrition.dem import advance, diagnostics
from attrition.dem.scene import new_state
from attrition.dem.verification import head_on_impact


def test_particle_leaving_the_top_reenters_at_the_bottom():
    scene = frictional_pipe(gravity=(0.0, 0.0, 0.0))
    pos = np.array([[0.003, -0.002, scene.length - 1e-4]])
    vel = np.array([[0.0, 0.0, 1.0]])
    state = new_state(scene, pos, vel, np.array([0.5 * D]), RHO)
    advance(state, scene, n_steps=20)  # 2e-4 m at 1 m/s: crosses the seam
    assert 0.0 <= state.position[0, 2] < 2e-4
    np.testing.assert_allclose(state.position[0, 2], 1e-4, rtol=1e-9)
    np.testing.assert_array_equal(state.position[0, :2], pos[0, :2])
    np.testing.assert_array_equal(state.velocity, vel)


@pytest.mark.parametrize("e", [0.3, 0.9])
def test_collision_across_the_seam_is_the_same_as_inside(e):
    inside = head_on_impact(e, wall=False, seam=False)
    across = head_on_impact(e, wall=False, seam=True)
    assert across.restitution == pytest.approx(inside.restitution, rel=1e-9)
    assert across.duration == pytest.approx(inside.duration, rel=1e-6)


def test_frictional_contact_history_survives_the_seam():
    """Two spheres in a sliding, rotating contact straddling z = 0 behave as when straddling
    mid-pipe: the tangential history and torques are carried across the boundary."""
    scene = frictional_pipe(gravity=(0.0, 0.0, 0.0), restitution_pp=0.9)
    r = 0.5 * D
    results = []
    for zc in (0.5 * scene.length, 0.0):
        z = np.array([zc - r - 2e-5, zc + r + 2e-5]) % scene.length
        pos = np.array([[0.0, 0.0, z[0]], [0.0005, 0.0, z[1]]])
        vel = np.array([[0.3, 0.0, 0.5], [-0.3, 0.0, -0.5]])
        state = new_state(scene, pos, vel, np.full(2, r), RHO)
        touched = 0
        for _ in range(60):
            advance(state, scene, n_steps=1)
            touched += diagnostics(state, scene)["pair_contacts"]
        results.append((state.velocity.copy(), state.angular_velocity.copy(), touched))
    (v_mid, w_mid, t_mid), (v_seam, w_seam, t_seam) = results
    assert t_mid > 10 and t_seam == t_mid
    assert np.abs(w_mid).max() > 1.0  # friction spun them up
    np.testing.assert_allclose(v_seam, v_mid, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(w_seam, w_mid, rtol=1e-9, atol=1e-9)
