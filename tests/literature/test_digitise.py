"""The digitise step: pixel calibration (linear, log axes) and the checks at the door."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from attrition.literature.digitise import AxisCalibration, DigitiseError, read_points

LINEAR_TIME = AxisCalibration("linear", 100.0, 0.0, 500.0, 10.0)  # x pixel 100 -> 0, 500 -> 10
LOG_TIME = AxisCalibration("log", 100.0, 1.0, 400.0, 1000.0)  # x pixel 100 -> 1, 400 -> 1000
# image rows grow downwards: y pixel 400 is W' = 0, y pixel 50 is W' = 0.5
LINEAR_FRACTION = AxisCalibration("linear", 400.0, 0.0, 50.0, 0.5)
LOG_FRACTION = AxisCalibration("log", 400.0, 1e-3, 100.0, 1.0)


def test_linear_axis():
    assert LINEAR_TIME.to_value(300.0) == pytest.approx(5.0)
    assert LINEAR_TIME.to_value(100.0) == 0.0
    assert LINEAR_FRACTION.to_value(225.0) == pytest.approx(0.25)
    np.testing.assert_allclose(LINEAR_TIME.to_value(np.array([140.0, 540.0])), [1.0, 11.0])


def test_log_axis():
    assert LOG_TIME.to_value(200.0) == pytest.approx(10.0)
    assert LOG_TIME.to_value(250.0) == pytest.approx(10**1.5)
    assert LOG_TIME.to_value(500.0) == pytest.approx(1e4)  # beyond the calibration points
    assert LOG_FRACTION.to_value(300.0) == pytest.approx(1e-2)


@given(
    scale=st.sampled_from(["linear", "log"]),
    p1=st.floats(-1e3, 1e3),
    gap=st.floats(1.0, 1e3),
    v1=st.floats(1e-3, 1e3),
    ratio=st.floats(1.5, 1e3),
    where=st.floats(-1.0, 2.0),
)
def test_calibration_points_and_interpolation(scale, p1, gap, v1, ratio, where):
    """Each calibration point maps to its value; a pixel a fraction of the way between maps a
    fraction of the way between the values (of the values' logarithms on a log axis)."""
    p2, v2 = p1 + gap, v1 * ratio
    axis = AxisCalibration(scale, p1, v1, p2, v2)
    assert axis.to_value(p1) == pytest.approx(v1, rel=1e-9)
    assert axis.to_value(p2) == pytest.approx(v2, rel=1e-9)
    value = axis.to_value(p1 + where * gap)
    if scale == "linear":
        assert value == pytest.approx(v1 + where * (v2 - v1), rel=1e-9, abs=1e-9 * v2)
    else:
        assert math.log10(value) == pytest.approx(
            math.log10(v1) + where * math.log10(ratio), abs=1e-9
        )


def test_bad_calibration_refused():
    with pytest.raises(ValueError, match="pixels must differ"):
        AxisCalibration("linear", 1.0, 0.0, 1.0, 5.0)
    with pytest.raises(ValueError, match="positive"):
        AxisCalibration("log", 1.0, 0.0, 2.0, 5.0)
    with pytest.raises(ValueError, match="linear' or 'log"):
        AxisCalibration("sqrt", 1.0, 1.0, 2.0, 5.0)


def write(tmp_path, text, name="series.csv"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_values_export_with_units_comments_and_sigma(tmp_path):
    path = write(
        tmp_path,
        "# exported by WebPlotDigitizer\ntime,attrited_fraction,sigma\n\n"
        "0.5,2.0,0.5\n1.0,3.5,0.5\n",
    )
    points = read_points(path, time_units="h", fraction_units="%")
    np.testing.assert_allclose(points.time, [1800.0, 3600.0])
    np.testing.assert_allclose(points.fraction, [0.02, 0.035])
    np.testing.assert_allclose(points.sigma, [0.005, 0.005])
    assert points.lines == (4, 5)


def test_pixel_export_through_linear_and_log_axes(tmp_path):
    path = write(tmp_path, "x_pixel,y_pixel\n140,400\n300,225\n540,50\n")
    linear = read_points(path, calibration={"time": LINEAR_TIME, "fraction": LINEAR_FRACTION})
    np.testing.assert_allclose(linear.time, [1.0, 5.0, 11.0])
    np.testing.assert_allclose(linear.fraction, [0.0, 0.25, 0.5], atol=1e-15)
    path = write(tmp_path, "x_pixel,y_pixel\n200,300\n300,200\n", "log.csv")
    log = read_points(
        path, time_units="min", calibration={"time": LOG_TIME, "fraction": LOG_FRACTION}
    )
    np.testing.assert_allclose(log.time, [600.0, 6000.0])
    np.testing.assert_allclose(log.fraction, [1e-2, 1e-1])
    assert log.sigma is None


BAD_ROWS = [
    # (csv text, line named, words the message must hold)
    ("time,fraction\n0,0.1\n", 1, ["lacks column(s) attrited_fraction"]),
    ("time,attrited_fraction\n0,0.1\n1\n", 3, ["attrited_fraction is missing"]),
    ("time,attrited_fraction\n0,0.1\n1,abc\n", 3, ["'abc' is not a number"]),
    ("time,attrited_fraction\n0,0.1\nten,0.2\n", 3, ["time = 'ten' is not a number"]),
    ("time,attrited_fraction\n0,0.1\n1,nan\n", 3, ["'nan' is not a finite number"]),
    ("time,attrited_fraction\n-1,0.1\n", 2, ["time = -1.0", "negative"]),
    ("time,attrited_fraction\n0,0.1\n1,1.2\n", 3, ["1.2", "outside [0, 1]"]),
    ("time,attrited_fraction\n0,-0.01\n", 2, ["-0.01", "outside [0, 1]"]),
    ("time,attrited_fraction\n0,0.1\n2,0.2\n1,0.3\n", 4, ["time = 1.0", "does not increase"]),
    ("time,attrited_fraction\n0,0.1\n2,0.2\n2,0.3\n", 4, ["time = 2.0", "does not increase"]),
    ("time,attrited_fraction,sigma\n0,0.1,0\n", 2, ["sigma = 0.0 must be > 0"]),
]


@pytest.mark.parametrize(("text", "line", "words"), BAD_ROWS)
def test_bad_rows_rejected_naming_file_line_and_value(tmp_path, text, line, words):
    path = write(tmp_path, "# comment first, so line numbers count it\n" + text)
    with pytest.raises(DigitiseError) as caught:
        read_points(path)
    message = str(caught.value)
    assert f"{path}, line {line + 1}:" in message
    for word in words:
        assert word in message


def test_percent_above_100_rejected(tmp_path):
    path = write(tmp_path, "time,attrited_fraction\n0,10\n1,120\n")
    with pytest.raises(DigitiseError, match=r"line 3: attrited_fraction = 120.0 \(%\)"):
        read_points(path, fraction_units="%")


def test_bad_pixel_row_names_pixel_and_value(tmp_path):
    path = write(tmp_path, "x_pixel,y_pixel\n140,400\n120,300\n")  # x 120 -> t = 0.5 < 1
    with pytest.raises(DigitiseError, match=r"line 3: .*does not increase.*pixel x = 120"):
        read_points(path, calibration={"time": LINEAR_TIME, "fraction": LINEAR_FRACTION})
    path = write(tmp_path, "x_pixel,y_pixel\n50,400\n", "neg.csv")  # x 50 -> t = -1.25
    with pytest.raises(DigitiseError, match=r"neg\.csv, line 2: time = -1.25 s is negative"):
        read_points(path, calibration={"time": LINEAR_TIME, "fraction": LINEAR_FRACTION})
    path = write(tmp_path, "time,attrited_fraction\n0,0.1\n", "values.csv")
    with pytest.raises(DigitiseError, match=r"lacks column.*x_pixel"):
        read_points(path, calibration={"time": LINEAR_TIME, "fraction": LINEAR_FRACTION})


def test_empty_files_and_missing_files(tmp_path):
    with pytest.raises(DigitiseError, match="no header and no points"):
        read_points(write(tmp_path, "# nothing\n\n"))
    with pytest.raises(DigitiseError, match="header only"):
        read_points(write(tmp_path, "time,attrited_fraction\n", "header.csv"))
    with pytest.raises(FileNotFoundError, match="no such digitised CSV"):
        read_points(tmp_path / "absent.csv")
    with pytest.raises(ValueError, match="time units"):
        read_points(write(tmp_path, "time,attrited_fraction\n0,0\n", "u.csv"), time_units="yr")


# The same three points in every layout a digitiser may export (item 2 of issue 15).
HEADED = "time,attrited_fraction\n0.5,0.02\n1.0,0.035\n2.0,0.05\n"
LAYOUTS = {
    "headerless": "0.5,0.02\n1.0,0.035\n2.0,0.05\n",
    "headerless_with_comment": "# from a figure\n0.5, 0.02\n1.0, 0.035\n2.0, 0.05\n",
    "wpd_single": "0.5,0.02\n1.0,0.035\n2.0,0.05\n",
    "wpd_single_xy_header": "x,y\n0.5,0.02\n1.0,0.035\n2.0,0.05\n",
    "wpd_side_by_side": (
        "Series 2,,Series 1,,Series 3,\nX,Y,X,Y,X,Y\n"
        "0.1,0.3,0.5,0.02,7,0.1\n0.2,0.4,1.0,0.035,,\n0.3,0.45,2.0,0.05,,\n0.4,0.46,,,,\n"
    ),
}


@pytest.mark.parametrize("layout", sorted(LAYOUTS))
def test_digitiser_exports_read_to_the_points_of_the_headed_csv(tmp_path, layout):
    expected = read_points(write(tmp_path, HEADED, "headed.csv"), time_units="h")
    dataset = "Series 1" if layout == "wpd_side_by_side" else None
    points = read_points(
        write(tmp_path, LAYOUTS[layout], f"{layout}.csv"), time_units="h", dataset=dataset
    )
    np.testing.assert_array_equal(points.time, expected.time)
    np.testing.assert_array_equal(points.fraction, expected.fraction)
    assert points.sigma is None


def test_headerless_pixels_and_headerless_sigma(tmp_path):
    pixels = read_points(
        write(tmp_path, "140,400\n300,225\n"),
        calibration={"time": LINEAR_TIME, "fraction": LINEAR_FRACTION},
    )
    np.testing.assert_allclose(pixels.time, [1.0, 5.0])
    assert read_points(write(tmp_path, "0,0.1,0.01\n1,0.2,0.02\n", "s.csv")).sigma.tolist() == [
        0.01,
        0.02,
    ]


def test_side_by_side_without_the_named_dataset_names_file_and_datasets(tmp_path):
    path = write(tmp_path, LAYOUTS["wpd_side_by_side"])
    with pytest.raises(DigitiseError) as caught:
        read_points(path, dataset="Series 9")
    message = str(caught.value)
    assert f"{path}, line 1:" in message
    for word in ("'Series 9'", "'Series 1'", "'Series 2'", "'Series 3'"):
        assert word in message
    with pytest.raises(DigitiseError, match=r"3 datasets.*digitisation\.dataset"):
        read_points(path)
    with pytest.raises(DigitiseError, match="not a WebPlotDigitizer export of several"):
        read_points(write(tmp_path, HEADED, "headed.csv"), dataset="Series 1")


def test_side_by_side_row_with_half_a_point_is_refused(tmp_path):
    path = write(tmp_path, "A,,B,\nX,Y,X,Y\n0,0.1,0,0.2\n1,,1,0.3\n")
    with pytest.raises(DigitiseError, match=r"line 4: column attrited_fraction is missing"):
        read_points(path, dataset="A")
    assert read_points(path, dataset="B").fraction.tolist() == [0.2, 0.3]
