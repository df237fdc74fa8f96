"""Where inserted pieces start (attrition.pieces): inside the mother's sphere without overlaps,
beside a shrunken mother where there is room, growing linearly, at a time step that keeps t_c/dt."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from attrition.bend import pieces
from attrition.dem.contact import contact_time, restitution_damping_factor


@settings(max_examples=40, deadline=None)
@given(st.integers(min_value=2, max_value=200), st.floats(min_value=1e-4, max_value=1e-2))
def test_fragments_fit_inside_the_mother_and_touch_no_one(count, radius):
    centre = np.array([0.1, -0.2, 0.3])
    centres, start = pieces.fragment_layout(centre, radius, count)
    assert centres.shape == (count, 3)
    assert start > 0
    reach = np.linalg.norm(centres - centre, axis=1) + start
    assert reach.max() <= radius * (1 + 1e-12)
    gaps = np.linalg.norm(centres[:, None] - centres[None], axis=2) + np.eye(count) * 1e9
    assert gaps.min() >= 2 * start


def test_one_fragment_is_the_mother_herself():
    centres, start = pieces.fragment_layout(np.zeros(3), 1e-3, 1)
    assert centres.tolist() == [[0.0, 0.0, 0.0]] and start == 1e-3


def test_chip_goes_to_the_free_side_of_the_mother():
    mother = np.zeros(3)
    # a neighbour right below the mother blocks the "away" side
    others = np.array([[0.0, 0.0, -2.2e-3]])
    radii = np.array([1e-3])

    def room(points):
        return pieces.free_room(points, others, radii, pipe_radius=1.0, top=1.0)

    centre, start = pieces.chip_position(mother, 1e-3, 3e-4, np.array([0.0, 0.0, -1.0]), room)
    assert start == pytest.approx(3e-4)  # full size: a free direction was found
    assert np.linalg.norm(centre - mother) == pytest.approx(1.3e-3)
    assert room(centre[None, :])[0] >= start
    # with the away side free, it goes there
    centre, _ = pieces.chip_position(mother, 1e-3, 3e-4, np.array([0.0, 0.0, 1.0]), room)
    assert centre == pytest.approx([0.0, 0.0, 1.3e-3])


def test_free_room_sees_walls_and_leaves_out_the_excluded_particle():
    positions = np.array([[0.0, 0.0, 0.0], [0.01, 0.0, 0.0]])
    radii = np.array([1e-3, 1e-3])
    point = np.array([[0.0, 0.0, 2e-3]])
    assert pieces.free_room(point, positions, radii, pipe_radius=1.0, top=1.0)[0] == pytest.approx(
        1e-3
    )
    away = pieces.free_room(point, positions, radii, pipe_radius=1.0, top=1.0, exclude=0)[0]
    assert away == pytest.approx(math.hypot(0.01, 2e-3) - 1e-3)
    assert pieces.free_room(point, positions, radii, pipe_radius=1.0, top=2.5e-3)[0] == (
        pytest.approx(5e-4)
    )


def test_growth_is_linear_then_stops():
    start, final = np.array([1.0, 2.0]), np.array([3.0, 2.0])
    assert pieces.grown_radius(start, final, np.array([0.5, 0.5]), 1.0).tolist() == [2.0, 2.0]
    assert pieces.grown_radius(start, final, np.array([5.0, 5.0]), 1.0).tolist() == [3.0, 2.0]
    # grown means exactly the final size (0.1 + (0.3 - 0.1) is 0.30000000000000004)
    assert pieces.grown_radius(np.array([0.1]), np.array([0.3]), np.array([1.0]), 1.0)[0] == 0.3


def test_time_step_keeps_the_ratio_of_contact_time_to_step():
    k, e = 1000.0, 0.3
    beta = restitution_damping_factor(e)

    def t_c(m):
        return contact_time(k, m, 2 * beta * math.sqrt(m * k))

    m0, m1, dt0 = 1.15e-5, 1.6e-7, 1e-5
    dt1 = pieces.time_step_for_mass(dt0, m0, m1, None)
    assert t_c(m1) / dt1 == pytest.approx(t_c(m0) / dt0, rel=1e-12)
    assert pieces.time_step_for_mass(dt0, m0, 2 * m0, None) == dt0  # never longer
    with_gas = pieces.time_step_for_mass(dt0, m0, m1, 2e-4)
    assert with_gas <= dt1 and (2e-4 / with_gas) == pytest.approx(round(2e-4 / with_gas))
