"""Head-on impacts return the requested coefficient of restitution (Eq. 8's dashpot derived from
it) within 0.5 %, and last the analytic contact time, at dt = t_c / 50."""

import pytest

from attrition.dem.verification import head_on_impact

RESTITUTIONS = [0.06, 0.3, 0.4, 0.9]


@pytest.mark.parametrize("wall", [True, False], ids=["particle-wall", "particle-particle"])
@pytest.mark.parametrize("e", RESTITUTIONS)
@pytest.mark.parametrize("phase", [0.0, 0.37, 0.81])
def test_head_on_restitution_and_contact_time(e, wall, phase):
    result = head_on_impact(e, wall=wall, dt_fraction=1.0 / 50.0, phase=phase)
    assert result.restitution == pytest.approx(e, rel=5e-3)
    assert result.duration == pytest.approx(result.contact_time, abs=0.25 * result.time_step)


def test_restitution_is_independent_of_impact_speed():
    slow = head_on_impact(0.3, wall=True, speed=0.01)
    fast = head_on_impact(0.3, wall=True, speed=1.0)
    assert slow.restitution == pytest.approx(fast.restitution, rel=1e-3)
