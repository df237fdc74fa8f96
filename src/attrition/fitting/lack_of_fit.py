"""Does a model describe measured size distributions? The lack-of-fit verdict of every
size-distribution fit (Eq. 1, its log-size variant, the population balance).

Per time (after t = 0):

* the largest residual (measured - fitted W, signed, the one of largest magnitude);
* the Wald-Wolfowitz runs test of the residual signs taken in order of size (of the residuals
  of the class masses where W was summed from them, as their errors are the independent ones;
  of W itself otherwise): a model that
  describes the data leaves signs in random order; one that does not leaves long stretches of
  one sign (too few runs). The p value is exact, P(R <= observed) from the distribution of the
  number of runs R given n+ positive and n- negative signs (Wald & Wolfowitz 1940; zeros are
  left out); where every sign is the same it is 2 / 2^N, the chance that N independent signs
  are all alike. A time with fewer than :data:`MIN_POINTS` residuals is not tested.

Overall: the share of the variance of the change since t = 0 that the model explains,
``1 - sum r^2 / sum (W - W0)^2`` over the fitted points (W0 the initial profile at the same
size): 1 for a perfect fit, 0 for a model no better than "nothing changed".

The verdict: the model describes the data unless the runs test rejects at some time at the
family-wise level :data:`LEVEL` (Bonferroni: each time at LEVEL / number of times tested), the
share explained is below :data:`MIN_EXPLAINED`, or, where the fit is weighted by the
measurement's own uncertainties (replicates), the chi-square test of goodness of fit rejects
at :data:`LEVEL`. Note that the runs test assumes errors
independent from one size to the next: a cumulative undersize summed from noisy class masses
(sieve weights, an instrument's densities) has errors correlated along size, and would fail it
with the right model, hence the class-mass residuals by default
(:attr:`attrition.literature.psd.SizeDistributions.errors_in`). Where the errors are in W itself
(a digitised cumulative curve), the class-mass residuals alternate in sign more than random
ones: the test of too few runs then loses power but keeps its level.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Final

import numpy as np
from numpy.typing import NDArray
from scipy import stats
from scipy.special import comb

from attrition.literature.records import TIME_UNITS

__all__ = ["LEVEL", "MIN_EXPLAINED", "MIN_POINTS", "Verdict", "runs_test", "verdict"]

LEVEL: Final = 0.01
"""Family-wise level of the runs tests over the times of one fit."""

MIN_EXPLAINED: Final = 0.9
"""Least share of the variance of the change since t = 0 a model that describes data explains."""

MIN_POINTS: Final = 6
"""Fewest residuals at one time for its runs test."""


@dataclass(frozen=True)
class Verdict:
    """The lack-of-fit verdict of one fit. Arrays (k,) per time, NaN at t = 0 and untested
    times: ``largest_residual`` (signed, in W), ``largest_at`` (its size, m), ``runs`` (observed),
    ``runs_expected``, ``runs_p``. ``explained`` (dimensionless), ``describes``, ``sentence``."""

    model: str
    describes: bool
    sentence: str
    explained: float
    largest_residual: NDArray[np.float64]
    largest_at: NDArray[np.float64]
    runs: NDArray[np.float64]
    runs_expected: NDArray[np.float64]
    runs_p: NDArray[np.float64]
    level_per_time: float


def runs_test(residual: NDArray[np.float64]) -> tuple[int, float, float]:
    """(runs, expected runs, p value of so few runs or fewer) of the signs of ``residual`` in
    their order (zeros and NaN left out); (0, nan, nan) with no sign."""
    r = np.asarray(residual, dtype=float)
    signs = np.sign(r[np.isfinite(r) & (r != 0)])
    n = signs.size
    if n == 0:
        return 0, math.nan, math.nan
    runs = 1 + int(np.count_nonzero(signs[1:] != signs[:-1]))
    n1 = int(np.count_nonzero(signs > 0))
    n2 = n - n1
    if n1 == 0 or n2 == 0:
        return runs, 1.0, min(1.0, 2.0 * 0.5**n)
    expected = 1.0 + 2.0 * n1 * n2 / n
    total = comb(n, n1, exact=True)
    count = 0
    for r_value in range(2, runs + 1):
        k = r_value // 2
        if r_value % 2 == 0:
            count += 2 * comb(n1 - 1, k - 1, exact=True) * comb(n2 - 1, k - 1, exact=True)
        else:
            count += comb(n1 - 1, k, exact=True) * comb(n2 - 1, k - 1, exact=True)
            count += comb(n1 - 1, k - 1, exact=True) * comb(n2 - 1, k, exact=True)
    return runs, expected, min(1.0, count / total)


def verdict(
    model: str,
    time: NDArray[np.float64],
    size: NDArray[np.float64],
    measured: NDArray[np.float64],
    residual: NDArray[np.float64],
    initial: NDArray[np.float64],
    *,
    time_text: str = "s",
    size_text: tuple[str, float] = ("um", 1e-6),
    class_masses: bool = False,
    chi_square: tuple[float, int] | None = None,
) -> Verdict:
    """The verdict on ``model`` (its name in the sentence) from (k, m) ``measured`` W and its
    ``residual`` (NaN where not fitted, and in the t = 0 row), ``initial`` W0 (m,) at every size
    (``time`` (k,) s, ``size`` (m,) m). ``time_text`` and ``size_text`` (name, metres) are the
    units the sentence states times and sizes in. With ``class_masses`` (W summed from class
    masses, whose errors are the independent ones) the runs test takes the residuals of the
    class masses, the differences of the residuals of W along size. ``chi_square`` (the fit's
    chi-square and its degrees of freedom) where the weights are the measurement's own
    uncertainties (replicates): the chi-square test of goodness of fit joins the verdict."""
    k = time.size
    largest = np.full(k, math.nan)
    largest_at = np.full(k, math.nan)
    runs = np.full(k, math.nan)
    expected = np.full(k, math.nan)
    p = np.full(k, math.nan)
    for i in range(1, k):
        row = residual[i]
        fitted = np.isfinite(row)
        if not fitted.any():
            continue
        j = int(np.nanargmax(np.abs(row)))
        largest[i], largest_at[i] = row[j], size[j]
        signs = np.diff(row[fitted], prepend=0.0) if class_masses else row[fitted]
        if np.count_nonzero(signs != 0) >= MIN_POINTS:
            runs[i], expected[i], p[i] = runs_test(signs)
    fitted = np.isfinite(residual)
    change = (measured - initial[np.newaxis, :])[fitted]
    total = float(np.sum(change * change))
    explained = 1.0 - float(np.nansum(residual**2)) / total if total > 0 else math.nan
    tested = np.isfinite(p)
    per_time = LEVEL / max(1, int(np.count_nonzero(tested)))
    rejected = tested & (p < per_time)
    poor = not explained >= MIN_EXPLAINED
    chi_p = math.nan
    if chi_square is not None and chi_square[1] > 0:
        chi_p = float(stats.chi2.sf(chi_square[0], chi_square[1]))
    misfit = chi_p < LEVEL
    describes = not (rejected.any() or poor or misfit)
    worst = int(np.nanargmax(np.abs(largest))) if np.isfinite(largest).any() else 0
    scale = TIME_UNITS.get(time_text, 1.0)
    size_name, size_scale = size_text
    largest_text = (
        f"the largest residual is {largest[worst]:+.3g} in W (t = {time[worst] / scale:.4g} "
        f"{time_text}, size {largest_at[worst] / size_scale:.4g} {size_name})"
    )
    share = f"it explains {100 * explained:.1f} % of the variance of the change since t = 0"
    if tested.any():
        smallest = int(np.nanargmin(p))
        which = "class-mass residual" if class_masses else "residual"
        runs_text = (
            f"runs test of the {which} signs along size at {int(np.count_nonzero(tested))} "
            f"times, smallest p = {p[smallest]:.2g} (t = {time[smallest] / scale:.4g} "
            f"{time_text}; level {per_time:.2g} per time)"
        )
    else:
        runs_text = f"no time has the {MIN_POINTS} residuals a runs test needs"
    tests_text = runs_text
    if np.isfinite(chi_p) and chi_square is not None:
        chi_text = (
            f"chi-square {chi_square[0]:.4g} on {chi_square[1]} degrees of freedom with the "
            f"replicates' uncertainties (reduced {chi_square[0] / chi_square[1]:.3g}, "
            f"p = {chi_p:.2g})"
        )
        tests_text = f"{chi_text}; {runs_text}"
    if describes:
        sentence = f"{model} describes these data: {tests_text}; {largest_text}; {share}."
    else:
        reasons = []
        if misfit:
            reasons.append(f"its residuals exceed the measurement's uncertainty ({chi_text})")
        if rejected.any():
            reasons.append(
                f"the residuals run in stretches of one sign at {int(np.count_nonzero(rejected))}"
                f" of {int(np.count_nonzero(tested))} times ({runs_text})"
            )
        elif not misfit:
            reasons.append(tests_text)
        if poor:
            reasons.append(share + f", below {100 * MIN_EXPLAINED:g} %")
        else:
            reasons.append(share)
        sentence = f"{model} does not describe these data: {'; '.join(reasons)}; {largest_text}."
    return Verdict(
        model=model,
        describes=describes,
        sentence=sentence,
        explained=explained,
        largest_residual=largest,
        largest_at=largest_at,
        runs=runs,
        runs_expected=expected,
        runs_p=p,
        level_per_time=per_time,
    )
