"""The integrator (velocity Verlet with an Adams-Bashforth velocity predictor for the dashpots,
see attrition.dem.kernels) is second order through a damped collision."""

import itertools
import math

import numpy as np
import pytest

from attrition.dem.verification import damped_contact_error, head_on_impact


@pytest.mark.parametrize("e", [0.3, 0.9])
def test_velocity_error_in_a_collision_falls_as_dt_squared(e):
    steps = [40, 80, 160, 320]
    errors = [damped_contact_error(e, n)[1] for n in steps]
    orders = [math.log2(a / b) for a, b in itertools.pairwise(errors)]
    assert min(orders) >= 2.0 - 0.1, (errors, orders)


def test_restitution_error_falls_at_second_order():
    fractions = [1 / 20, 1 / 40, 1 / 80, 1 / 160]
    errors = np.array(
        [abs(head_on_impact(0.3, wall=True, dt_fraction=f, phase=0.0).restitution - 0.3)
         for f in fractions]
    )  # fmt: skip
    slope = np.polyfit(np.log(fractions), np.log(errors), 1)[0]
    assert slope >= 2.0 - 0.1, errors
