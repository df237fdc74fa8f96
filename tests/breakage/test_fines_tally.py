"""The fines tally: sequences of impacts, mass conservation, and W'(t) built from it."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from attrition.bend import breakage
from attrition.bend.fragments import FinesTally, attrited_fraction_series

D0, RHO = 2.8e-3, 1000.0


def tally(n=5):
    return FinesTally(np.full(n, D0), RHO, breakage.GhadiriParameters())


def test_chip_then_smaller_chip_from_the_shrunk_mother():
    fines = tally(1)
    fines.apply([0.1], [0], [6.0])
    after_first = fines.diameter[0]
    fines.apply([0.2], [0], [6.0])
    assert fines.count == [1, 1]
    assert fines.piece_diameter[1] < fines.piece_diameter[0]  # Eq. 19 with the smaller d_so
    assert fines.piece_diameter[1] == pytest.approx(
        float(breakage.chip_diameter(RHO, 6.0, after_first)), rel=1e-14
    )
    assert fines.mass_balance_error() < 1e-12


def test_fragmented_particle_takes_no_further_impacts():
    fines = tally(2)
    destroyed = fines.apply([0.1, 0.2, 0.3], [1, 1, 0], [20.0, 20.0, 2.0])
    assert list(destroyed) == [1]
    assert not fines.alive[1]
    assert fines.impacts == 2  # the second impact on particle 1 is ignored
    assert fines.mass_balance_error() < 1e-12


def test_impacts_applied_in_time_order_whatever_the_input_order():
    a, b = tally(1), tally(1)
    a.apply([0.1, 0.2], [0, 0], [12.0, 20.0])
    b.apply([0.2, 0.1], [0, 0], [20.0, 12.0])
    assert a.mass == b.mass
    assert a.mode == b.mode == [breakage.CHIP, breakage.FRAGMENT, breakage.FRAGMENT]


@settings(max_examples=50)
@given(
    st.lists(
        st.tuples(st.floats(0, 1), st.integers(0, 4), st.floats(0, 40)), min_size=0, max_size=40
    )
)
def test_mass_conserved_and_w_prime_monotone_and_bounded(events):
    fines = tally(5)
    if events:
        times, particles, speeds = map(np.array, zip(*events, strict=True))
        fines.apply(times, particles, speeds)
    assert fines.mass_balance_error() < 1e-12
    grid = np.linspace(0, 1, 50)
    w = attrited_fraction_series(fines.time, fines.mass, fines.initial_mass, grid)
    assert np.all(np.diff(w) >= 0)
    assert np.all((w >= 0) & (w <= 1 + 1e-12))


def test_series_counts_pieces_formed_at_or_before_t():
    w = attrited_fraction_series([0.5, 0.2], [1.0, 2.0], 10.0, [0.0, 0.2, 0.4, 0.5, 1.0])
    np.testing.assert_allclose(w, [0.0, 0.2, 0.2, 0.3, 0.3])


def test_bad_input_is_refused():
    with pytest.raises(ValueError, match="index out of range"):
        tally(2).apply([0.1], [2], [5.0])
    with pytest.raises(ValueError, match="same shape"):
        tally(2).apply([0.1, 0.2], [0], [5.0])
    with pytest.raises(ValueError, match="diameter"):
        FinesTally(np.array([D0, -1.0]), RHO, breakage.GhadiriParameters())
