"""Wide exports (a size column, one column per time) in every form and class convention read to
the same long-form points; the reader survives what real exports hold (a preamble, comments,
empty trailing columns, repeated time headers, empty classes) and refuses what it cannot read.
The distributions are synthetic (Eq. 1 from a feed in the top class, sampled here)."""

from __future__ import annotations

import numpy as np
import pytest

from attrition.literature.psd import SizeDistributionError
from attrition.literature.psd_wide import read_wide_distributions
from attrition.model import initial_profile

RATIO = 10 ** (1 / 8)  # eight classes a decade
UPPER = 40.0 * RATIO ** np.arange(20)  # um, the classes that hold mass
LOWER = UPPER / RATIO
PAD = 3  # empty classes added at each end
TIMES = np.array([0.0, 30.0, 120.0])
D = 3e-4


def truth() -> np.ndarray:
    """(k, 20) W at the upper edges: Eq. 1 in d / d0 from a feed in the top class (d0 =
    UPPER[-1]), the profile the reader's classes give."""
    x = UPPER / UPPER[-1]
    return initial_profile.weight_fraction(x, TIMES, D, x, np.where(x < 1, 0.0, 1.0))


def write(path, form, classes, *, times=TIMES, replicates=1, preamble=True, noise=0.0, seed=0):
    W = truth()
    masses = np.diff(np.hstack([np.zeros((W.shape[0], 1)), W]), axis=1)
    upper = UPPER[0] * RATIO ** np.arange(-PAD, 20 + PAD)
    size = {"upper": upper, "lower": upper / RATIO, "centre": upper / np.sqrt(RATIO)}[classes]
    full = np.hstack([np.zeros((W.shape[0], PAD)), masses, np.zeros((W.shape[0], PAD))])
    rng = np.random.default_rng(seed)
    columns, header = [], []
    for k, t in enumerate(times):
        for _ in range(replicates):
            m = full[k] * (1 + noise * rng.standard_normal(full[k].shape)) if k else full[k]
            m = m / m.sum()
            value = {
                "Q3": 100 * np.cumsum(m),
                "class": 100 * m,
                "q3": m / (upper - upper / RATIO),
                "q3lg": m / np.log10(RATIO),
            }[form]
            columns.append(value)
            header.append(f"{t:g} s")
    lines = ["Instrument: synthetic export", "Operator: nobody"] if preamble else []
    lines += ["# a comment", "Size (um)," + ",".join(header) + ",,"]
    for i, s in enumerate(size):
        lines.append(f"{float(s)!r}," + ",".join(f"{float(c[i])!r}" for c in columns) + ",,")
    path.write_text("\n".join(lines) + "\n")
    return path


@pytest.mark.parametrize("classes", ["upper", "lower", "centre"])
@pytest.mark.parametrize("form", ["Q3", "class", "q3", "q3lg"])
def test_every_form_and_class_convention_reads_to_the_same_points(tmp_path, form, classes):
    path = write(tmp_path / "synthetic.csv", form, classes)
    given = None if form in ("Q3", "class") else form  # auto tells Q3 and class apart
    data = read_wide_distributions(path, form=given or "auto", classes=classes)
    np.testing.assert_allclose(data.size, UPPER * 1e-6, rtol=1e-12)
    np.testing.assert_allclose(data.fraction, truth(), atol=1e-12)
    np.testing.assert_allclose(data.time, TIMES)
    assert data.d0 == pytest.approx(UPPER[-1] * 1e-6)
    assert f"form {form}" in data.notes and f"class {classes} edges" in data.notes
    assert f"{PAD} empty classes dropped at the fine end and {PAD} at the coarse end" in data.notes
    assert "2 preamble line(s) skipped" in data.notes
    assert data.sigma is None


def test_densities_need_their_form_named(tmp_path):
    path = write(tmp_path / "d.csv", "q3", "upper")
    with pytest.raises(SizeDistributionError, match="give --form q3"):
        read_wide_distributions(path)


def test_replicates_average_and_weight_the_fit_and_start_at_first(tmp_path):
    later = TIMES + 10.0
    path = write(tmp_path / "r.csv", "Q3", "upper", times=later, replicates=3, noise=0.02)
    with pytest.raises(SizeDistributionError, match=r"the first time is 10\.0 s, not 0"):
        read_wide_distributions(path)
    data = read_wide_distributions(path, start_at_first=True)
    np.testing.assert_allclose(data.time, TIMES)
    assert data.sigma is not None and (data.sigma[1:] > 0).all()
    assert np.abs(data.fraction - truth()).max() < 0.05
    assert "replicate spread used as weights (3+ at every time)" in data.notes
    two = write(tmp_path / "two.csv", "Q3", "upper", replicates=2, noise=0.02)
    assert read_wide_distributions(two).sigma is None
    assert "too few" in read_wide_distributions(two).notes


def test_a_falling_cumulative_and_a_bad_cell_are_refused_with_the_line(tmp_path):
    path = write(tmp_path / "f.csv", "Q3", "upper", preamble=False)
    lines = path.read_text().splitlines()
    row = 2 + PAD + 15  # a class with mass after t = 0 (line numbers from 1)
    cells = lines[row - 1].split(",")
    previous = lines[row - 2].split(",")
    cells[3] = repr(0.5 * float(previous[3]))  # the 120 s column
    lines[row - 1] = ",".join(cells)
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(SizeDistributionError) as error:
        read_wide_distributions(path)
    message = str(error.value)
    assert f"{path}, line {row}:" in message and "cannot fall with size" in message
    assert cells[3] in message and previous[3] in message
    cells[3] = "n/a"
    lines[row - 1] = ",".join(cells)
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(SizeDistributionError, match=rf"line {row}: column 4 .* is not a number"):
        read_wide_distributions(path)


def test_a_sieve_table_coarsest_first_reads_the_same(tmp_path):
    path = write(tmp_path / "sieve.csv", "class", "upper", preamble=False)
    lines = path.read_text().splitlines()
    header_at = next(i for i, line in enumerate(lines) if line.startswith("Size"))
    path.write_text("\n".join([*lines[: header_at + 1], *lines[:header_at:-1]]) + "\n")
    data = read_wide_distributions(path)
    np.testing.assert_allclose(data.size, UPPER * 1e-6, rtol=1e-12)
    np.testing.assert_allclose(data.fraction, truth(), atol=1e-12)
