"""W' of Eq. 3 against a 40-digit mpmath reference, and the naive sum's failure where it matters."""

import numpy as np
import pytest

from attrition import model
from attrition.model.reference import forms_disagreement, reference_attrited_fraction

TAU = np.logspace(-14, 4, 721)


@pytest.fixture(scope="module")
def reference():
    return reference_attrited_fraction(TAU)


def test_exact_evaluator_within_1e_14_everywhere(reference):
    relative = np.abs(model.attrited_fraction(TAU, 1.0) - reference) / reference
    assert relative.max() <= 1e-14, f"worst at D t = {TAU[relative.argmax()]:.3e}"


def test_scaling_through_D_and_t(reference):
    """The same D t reached with a large D and a small t gives the same W'."""
    relative = np.abs(model.attrited_fraction(TAU / 1e5, 1e5) - reference) / reference
    assert relative.max() <= 1e-14


def test_naive_1000_terms_off_by_more_than_1e_3_where_exact_holds(reference):
    small = TAU < 1e-6
    naive = model.naive_series(TAU[small], 1.0, 1000)
    assert (np.abs(naive - reference[small]) / reference[small]).min() > 1e-3


def test_naive_100_terms_about_18_percent_low_at_1e_4():
    ratio = model.naive_series(1e-4, 1.0, 100) / model.attrited_fraction(1e-4, 1.0)
    assert ratio == pytest.approx(0.82, abs=0.01)


@pytest.mark.parametrize("tau", [1e-3, 1e-2, 0.1, 0.3])
def test_image_form_agrees_with_papers_fourier_series(tau):
    """The two forms are independent derivations: at 40 digits they must agree."""
    assert forms_disagreement(tau) < 1e-35


def test_both_branches_meet_at_the_switch():
    below = np.nextafter(model.TAU_SWITCH, 0)
    values = model.attrited_fraction_of_tau(np.array([below, model.TAU_SWITCH]))
    assert values[1] - values[0] == pytest.approx(0, abs=4e-16)


@pytest.mark.parametrize("tau", [1e-14, 1e-9, 1e-5, 1e-3])
def test_short_time_limit_is_exact_for_small_tau(tau):
    assert model.short_time_limit(tau, 1.0) == pytest.approx(
        model.attrited_fraction(tau, 1.0), rel=1e-14
    )


def test_plateau_is_one_half_not_one():
    assert model.attrited_fraction(1e3, 1.0) == model.PLATEAU == 0.5
    assert model.attrited_fraction(np.inf, 1.0) == 0.5
