"""A single particle under Eq. 4 (weight and the drag of Eqs. 10-14) reaches the terminal
velocity that solving weight = drag gives: settling in still air, and carried by an upflow."""

from __future__ import annotations

import math

import numpy as np
import pytest

from attrition.gas import GasParameters, init_gas, make_gas_model, make_grid
from attrition.gas.coupling import particle_drag
from attrition.gas.drag import di_felice_drag, terminal_velocity

D, RHO_P, RHO_F, MU, G = 2.8e-3, 1000.0, 1.205, 1.81e-5, 9.81  # the paper's particle, air
MASS = RHO_P * math.pi * D**3 / 6.0


def integrate(force, v0: float, dt: float = 2e-3, t_end: float = 8.0) -> float:
    """Classical RK4 for m dv/dt = force(v) (axial), returns v(t_end)."""
    v = v0
    for _ in range(round(t_end / dt)):
        k1 = force(v) / MASS
        k2 = force(v + 0.5 * dt * k1) / MASS
        k3 = force(v + 0.5 * dt * k2) / MASS
        k4 = force(v + dt * k3) / MASS
        v += dt * (k1 + 2 * k2 + 2 * k3 + k4) / 6.0
    return v


def test_terminal_velocity_balances_weight_and_drag():
    vt = terminal_velocity(D, RHO_P, RHO_F, MU, G)
    f = di_felice_drag(np.array([[0.0, 0.0, vt]]), 0.5 * D, 1.0, RHO_F, MU)[0, 2]
    assert f == pytest.approx(MASS * G, rel=1e-10)
    assert 6.5 < vt < 8.0  # Newton-regime settling of a 2.8 mm, 1000 kg/m^3 sphere in air
    assert terminal_velocity(D, RHO_P, RHO_F, MU, G, porosity=0.8) < vt


def test_particle_settling_in_still_air_reaches_terminal_velocity():
    vt = terminal_velocity(D, RHO_P, RHO_F, MU, G)

    def force(v: float) -> float:
        slip = np.array([[0.0, 0.0, -v]])
        return -MASS * G + di_felice_drag(slip, 0.5 * D, 1.0, RHO_F, MU)[0, 2]

    assert integrate(force, 0.0) == pytest.approx(-vt, rel=0.01)


def test_particle_in_uniform_upflow_reaches_gas_velocity_less_terminal_velocity():
    """The drag comes through the coupling: plug flow of the gas solver, interpolated."""
    u = 20.0
    grid = make_grid(0.02, 0.05, 8, 5)
    model = make_gas_model(grid, GasParameters(RHO_F, MU, u))
    gas = init_gas(model)  # plug flow at U_s everywhere in the fluid cells
    position = np.array([[1.0e-3, -2.0e-3, 0.013]])  # near the axis: all its nodes are fluid
    radius = np.array([0.5 * D])

    def force(v: float) -> float:
        drag, _ = particle_drag(model, gas, position, np.array([[0.0, 0.0, v]]), radius)
        return -MASS * G + drag[0, 2]

    vt = terminal_velocity(D, RHO_P, RHO_F, MU, G)
    u_here = u * grid.area / grid.area_staircase  # plug speed on the staircase section
    assert integrate(force, 0.0, dt=5e-3) == pytest.approx(u_here - vt, rel=0.01)
