"""Eqs. 10-14 (Di Felice drag) against values worked by hand; the coupled step's loop and the array
functions apply the one scalar law."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from attrition.gas import GasParameters, coupling, drag, init_gas, make_gas_model, make_grid

RHO, MU, RADIUS = 1.2, 1.8e-5, 1.0e-3  # kg/m^3, Pa s, m

# Hand-worked values, to 7 digits:
#   Re = 0.1: 4.8/sqrt(0.1) = 15.178933, c_d0 = 15.808933^2 = 249.9224;
#             (1.5 - (-1))^2 / 2 = 3.125, exp(-3.125) = 0.0439369, chi = 3.7 - 0.0285590
#   Re = 10:  4.8/sqrt(10) = 1.5178933, c_d0 = 2.1478933^2 = 4.613446;
#             (1.5 - 1)^2 / 2 = 0.125, exp(-0.125) = 0.8824969, chi = 3.7 - 0.5736230
#   Re = 1e3: 4.8/31.622777 = 0.1517893, c_d0 = 0.7817893^2 = 0.6111946;
#             (1.5 - 3)^2 / 2 = 1.125, exp(-1.125) = 0.3246525, chi = 3.7 - 0.2110241
#   Re = 1e4: 4.8/100 = 0.048, c_d0 = 0.678^2 = 0.459684;
#             (1.5 - 4)^2 / 2 = 3.125, chi as at Re = 0.1
HAND = {
    0.1: (249.9224, 3.671441),
    10.0: (4.613446, 3.126377),
    1.0e3: (0.6111946, 3.488976),
    1.0e4: (0.459684, 3.671441),
}


@pytest.mark.parametrize("re", sorted(HAND))
def test_drag_coefficient_and_exponent_match_hand_values(re):
    cd, chi = HAND[re]
    assert float(drag.drag_coefficient(re)) == pytest.approx(cd, rel=1e-6)
    assert float(drag.voidage_exponent(re)) == pytest.approx(chi, rel=1e-6)


@pytest.mark.parametrize("re", sorted(HAND))
@pytest.mark.parametrize("porosity", [0.4, 0.55, 0.7, 0.85, 1.0])
def test_di_felice_drag_matches_hand_formula(re, porosity):
    cd, chi = HAND[re]
    speed = re * MU / (2.0 * RHO * RADIUS)  # Eq. 14 solved for |u - v|
    assert float(drag.particle_reynolds(speed, RADIUS, RHO, MU)) == pytest.approx(re, rel=1e-12)
    expected = 0.5 * cd * RHO * math.pi * RADIUS**2 * speed * speed * porosity ** (-chi)
    direction = np.array([0.6, 0.0, -0.8])  # unit vector
    force = drag.di_felice_drag(speed * direction, RADIUS, porosity, RHO, MU)
    np.testing.assert_allclose(force, expected * direction, rtol=2e-6, atol=0.0)
    single = drag.single_particle_drag(speed * direction, RADIUS, RHO, MU)
    np.testing.assert_allclose(single, expected * porosity**chi * direction, rtol=2e-6)


def test_zero_slip_gives_zero_drag_and_the_stokes_like_limit():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        force = drag.di_felice_drag(np.zeros((3, 3)), RADIUS, 0.5, RHO, MU)
        beta0 = float(drag.drag_per_slip(0.0, RADIUS, 1.0, RHO, MU))
        chi0 = float(drag.voidage_exponent(0.0))
    assert np.all(force == 0.0)
    # Eq. 11 at vanishing Re_p: (4.8^2 / 4) pi mu R = 0.96 of Stokes' 6 pi mu R
    assert beta0 == pytest.approx(4.8**2 / 4.0 * math.pi * MU * RADIUS, rel=1e-12)
    assert beta0 / (6.0 * math.pi * MU * RADIUS) == pytest.approx(drag.STOKES_LIMIT_FACTOR)
    assert chi0 == 3.7
    tiny = 1e-12
    assert float(drag.drag_per_slip(tiny, RADIUS, 1.0, RHO, MU)) == pytest.approx(beta0, rel=1e-5)


def test_the_particle_loop_and_the_array_functions_apply_the_one_scalar_law():
    rng = np.random.default_rng(3)
    n = 200
    grid = make_grid(0.02, 0.2, 8, 10)
    model = make_gas_model(grid, GasParameters(RHO, MU, 3.0))
    state = init_gas(model, rng.uniform(0.35, 1.0, grid.shape))
    for name in ("u_x", "u_y", "u_z"):
        setattr(state, name, rng.normal(0.0, 5.0, getattr(state, name).shape))
    r = np.sqrt(rng.uniform(0.0, 0.019**2, n))
    angle = rng.uniform(0.0, 2.0 * np.pi, n)
    pos = np.column_stack([r * np.cos(angle), r * np.sin(angle), rng.uniform(0.0, 0.2, n)])
    gas, eps = coupling.gas_at_particles(grid, state, pos)
    vel = rng.normal(0.0, 5.0, (n, 3))
    vel[:5] = gas[:5]  # zero slip included
    radius = rng.uniform(0.5e-3, 2e-3, n)
    out, beta = coupling.particle_drag(model, state, pos, vel, radius)  # the coupled step's loop
    slip = gas - vel
    speed = np.sqrt(slip[:, 0] * slip[:, 0] + slip[:, 1] * slip[:, 1] + slip[:, 2] * slip[:, 2])
    scalar = [
        drag.di_felice_beta(w, r, e, RHO, MU) for w, r, e in zip(speed, radius, eps, strict=True)
    ]
    np.testing.assert_array_equal(beta, scalar)  # bit for bit: the same function
    np.testing.assert_array_equal(drag.drag_per_slip(speed, radius, eps, RHO, MU), scalar)
    np.testing.assert_allclose(out, drag.di_felice_drag(slip, radius, eps, RHO, MU), rtol=1e-14)
    re = drag.particle_reynolds(speed, radius, RHO, MU)
    chi = [drag.voidage_exponent_scalar(x) for x in re]
    np.testing.assert_array_equal(drag.voidage_exponent(re), chi)
    cd = [drag.drag_coefficient_scalar(x) for x in re[5:]]
    np.testing.assert_array_equal(drag.drag_coefficient(re[5:]), cd)


def test_array_functions_broadcast_like_numpy():
    beta = drag.drag_per_slip(np.ones((2, 3)), np.array([1e-3, 2e-3, 3e-3]), 0.5, RHO, MU)
    assert beta.shape == (2, 3)
    assert beta[0, 2] == drag.di_felice_beta(1.0, 3e-3, 0.5, RHO, MU)


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: drag.drag_coefficient(0.0), "reynolds"),
        (lambda: drag.voidage_exponent(-1.0), "reynolds"),
        (lambda: drag.di_felice_drag(np.ones((1, 3)), RADIUS, 1.2, RHO, MU), "porosity"),
        (lambda: drag.di_felice_drag(np.ones((1, 3)), RADIUS, 0.0, RHO, MU), "porosity"),
        (lambda: drag.single_particle_drag(np.ones((1, 3)), -1.0, RHO, MU), "radius"),
        (lambda: drag.single_particle_drag(np.ones((1, 2)), RADIUS, RHO, MU), "slip"),
        (lambda: drag.particle_reynolds(1.0, RADIUS, RHO, 0.0), "viscosity"),
        (lambda: drag.terminal_velocity(2.8e-3, 1.0, 1.2, MU, buoyancy=True), "density"),
    ],
)
def test_bad_input_names_the_parameter(call, name):
    with pytest.raises(ValueError, match=name):
        call()
