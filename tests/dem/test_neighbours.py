"""The Verlet list holds exactly the pairs within cutoff (minimum image), found in O(N)."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from attrition.dem.neighbours import build_neighbour_list


def _brute(pos, radius, skin, period):
    pairs = set()
    for i in range(len(pos)):
        for j in range(i + 1, len(pos)):
            d = pos[i] - pos[j]
            finite = np.isfinite(period)
            d[finite] -= period[finite] * np.round(d[finite] / period[finite])
            if np.dot(d, d) < (radius[i] + radius[j] + skin) ** 2:
                pairs.add((i, j))
    return pairs


@settings(deadline=None, max_examples=25)
@given(seed=st.integers(0, 10_000), periodic=st.booleans(), n=st.integers(2, 150))
def test_list_matches_brute_force(seed, periodic, n):
    rng = np.random.default_rng(seed)
    lo = np.array([-0.01, -0.01, 0.0])
    hi = np.array([0.01, 0.01, 0.05])
    pos = rng.uniform(lo, hi, size=(n, 3))
    radius = rng.uniform(0.5e-3, 1.5e-3, size=n)
    period = np.array([np.inf, np.inf, 0.05 if periodic else np.inf])
    if periodic:
        period[:2] = 0.02
    skin = 1e-3
    offsets, index = build_neighbour_list(pos, radius, skin, lo, hi, period, 4)
    listed = {(i, int(j)) for i in range(n) for j in index[offsets[i] : offsets[i + 1]]}
    assert listed == _brute(pos, radius, skin, period)
