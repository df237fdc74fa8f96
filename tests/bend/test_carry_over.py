"""A developed state carried over to other springs (attrition.bend.carry_over): each wall and
pair contact moves to the overlap that stores its elastic energy under the new law, along its
normal, with its tangential spring's energy kept, and nothing else changes."""

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from attrition.bend.carry_over import carry_over, same_springs
from attrition.dem.hertz import HertzMaterial, elastic_energy
from attrition.dem.scene import Scene, new_state
from attrition.io.settings import DemContactSettings, HertzSettings

R = 1.4e-3
R_PIPE = 0.02
SOFT = (1000.0, 2000.0 / 7.0, None)
MATERIAL = HertzMaterial("polystyrene", 3.0e7, 0.33, 100.0, 30.0)


def _scene(k_n=1000.0, material=None) -> Scene:
    law = {}
    if material is not None:
        law = {"contact": DemContactSettings(law="hertz", hertz=HertzSettings("p")),
               "material": material}  # fmt: skip
    return Scene(
        geometry="pipe", length=0.1, pipe_diameter=2 * R_PIPE, periodic=True,
        stiffness_normal=k_n, stiffness_tangential=2.0 / 7.0 * k_n, friction=0.3, **law,
    )  # fmt: skip


def _state(wall_overlap: float, pair_overlap: float):
    """A particle on the pipe wall (overlap ``wall_overlap``, m), a touching pair near the axis
    across the periodic seam (``pair_overlap``, m), and a free particle."""
    scene = _scene()
    gap = 2 * R - pair_overlap
    position = np.array(
        [
            [(R_PIPE - R + wall_overlap) * 0.6, (R_PIPE - R + wall_overlap) * 0.8, 0.05],
            [0.0, 0.0, 0.5 * gap - 1e-9],
            [0.0, 0.0, 0.1 - 0.5 * gap - 1e-9],
            [0.005, 0.0, 0.03],
        ]
    )
    velocity = np.array([[0.1, 0.2, 3.0], [0.0, 0.0, 1.0], [0.0, 0.1, 2.0], [0.0, 0.0, 5.0]])
    state = new_state(scene, position, velocity, np.full(4, R), 1000.0)
    state.wall_history[0, 0] = [1e-5, -2e-5, 3e-5]
    state.neighbours.pair_history[:] = 2e-5
    return state


def _overlaps(state):
    rho = math.hypot(*state.position[0, :2])
    dz = state.position[1, 2] - state.position[2, 2]
    dz -= 0.1 * round(dz / 0.1)
    return rho + R - R_PIPE, 2 * R - abs(dz)


@given(
    wall=st.floats(1e-7, 0.05 * R),
    pair=st.floats(1e-7, 0.05 * R),
    k_n=st.sampled_from([1e4, 1e5, 1e6]),
)
@settings(max_examples=30, deadline=None)
def test_linear_to_stiffer_linear_keeps_each_contacts_energy(wall, pair, k_n):
    state = _state(wall, pair)
    before = state.copy()
    moved = carry_over(state, SOFT, _scene(k_n))
    wall_new, pair_new = _overlaps(state)
    assert wall_new == pytest.approx(wall * math.sqrt(1000.0 / k_n), rel=1e-6)
    assert pair_new == pytest.approx(pair * math.sqrt(1000.0 / k_n), rel=1e-6, abs=1e-13)
    assert (moved.wall_contacts, moved.pair_contacts) == (1, 1)
    assert moved.largest_before == pytest.approx(max(wall, pair) / R, rel=1e-6)
    assert np.array_equal(state.velocity, before.velocity)
    assert np.array_equal(state.position[3], before.position[3])
    # the wall particle moved along its radius, the pair along their normal (z)
    (x1, y1), (x0, y0) = state.position[0, :2], before.position[0, :2]
    assert x1 * y0 - y1 * x0 == pytest.approx(0.0, abs=1e-18)
    assert np.array_equal(state.position[1:3, :2], before.position[1:3, :2])
    # the tangential springs keep their energy: k_t xi^2 scales as 1
    scale = math.sqrt(1000.0 / k_n)
    assert np.allclose(state.wall_history[0, 0], before.wall_history[0, 0] * scale, rtol=1e-12)


def test_linear_to_hertz_keeps_each_contacts_energy():
    wall, pair = 0.02 * R, 0.03 * R
    state = _state(wall, pair)
    carry_over(state, SOFT, _scene(material=MATERIAL))
    wall_new, pair_new = _overlaps(state)
    e_star = MATERIAL.effective_modulus
    assert elastic_energy(wall_new, R, e_star) == pytest.approx(0.5 * 1000.0 * wall**2, rel=1e-6)
    assert elastic_energy(pair_new, R / 2, e_star) == pytest.approx(
        0.5 * 1000.0 * pair**2, rel=1e-5
    )


def test_the_same_springs_are_recognised():
    assert same_springs(_scene(), SOFT)
    assert not same_springs(_scene(1e5), SOFT)
    assert not same_springs(_scene(material=MATERIAL), SOFT)
    assert same_springs(_scene(material=MATERIAL), (1000.0, 2000.0 / 7.0, MATERIAL))
    other = dataclasses.replace(MATERIAL, young_modulus=3.0e8)
    assert not same_springs(_scene(material=MATERIAL), (1000.0, 2000.0 / 7.0, other))
