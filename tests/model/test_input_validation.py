"""Bad input to the model functions raises ValueError naming the argument."""

import numpy as np
import pytest

from attrition import model


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: model.attrited_fraction(-1.0, 1.0), "t"),
        (lambda: model.attrited_fraction(np.nan, 1.0), "t"),
        (lambda: model.attrited_fraction(1.0, -1e-3), "D"),
        (lambda: model.attrited_fraction(1.0, np.nan), "D"),
        (lambda: model.attrited_fraction(1.0, np.inf), "D"),
        (lambda: model.attrited_fraction("soon", 1.0), "t"),
        (lambda: model.attrition_rate(-1.0, 1.0), "t"),
        (lambda: model.d_attrited_fraction_d_D(1.0, -2.0), "D"),
        (lambda: model.weight_fraction(1.5, 1.0, 1.0), "x"),
        (lambda: model.weight_fraction(-0.1, 1.0, 1.0), "x"),
        (lambda: model.attrited_fraction_of_tau(-1.0), "tau"),
        (lambda: model.gwyn(1.0, 1.0, 0.0), "m"),
        (lambda: model.gwyn(1.0, -1.0, 0.5), "K"),
        (lambda: model.first_order(1.0, -1.0), "k"),
        (lambda: model.naive_series(1.0, 1.0, 0), "n_terms"),
        (lambda: model.naive_series(1.0, 1.0, 2.5), "n_terms"),
    ],
)
def test_bad_values_name_the_argument(call, name):
    with pytest.raises(ValueError, match=rf"^{name}\b"):
        call()


def test_shapes_that_do_not_broadcast_name_both_arguments():
    with pytest.raises(ValueError, match=r"t \(3,\), D \(2,\)"):
        model.attrited_fraction(np.ones(3), np.ones(2))


def test_scalars_in_scalars_out_arrays_keep_shape():
    assert isinstance(model.attrited_fraction(1.0, 1.0), float)
    grid = model.attrited_fraction(np.ones((2, 3)), np.array([1.0, 2.0, 3.0]))
    assert grid.shape == (2, 3)
