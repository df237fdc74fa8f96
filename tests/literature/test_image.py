"""digitise-image: markers found in figures rendered (here, in a tmp dir) from known points.

Each figure is drawn with matplotlib (Agg) from points on Eq. 3 at a known D, with grid lines, a
second series in another colour, a legend outside the plot area and two pairs of markers that
overlap or touch; saved as PNG and as JPEG at quality 75. The calibration is read from the axes'
own transform, as a user would read it off two ticks per axis. Every point must be found within
0.3 % of each axis span (of its decades on a log axis) and the D fitted to the digitised points
must lie within 1 % of the D fitted to the true ones.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from attrition.cli import main
from attrition.fitting.fit import fit_curve
from attrition.literature.digitise import KIND_DIGITISED, read_points, series_dataset
from attrition.literature.image import ImageError, ImageSpec, digitise_image, write_points
from attrition.literature.records import MetadataError, load_record
from attrition.model import attrited_fraction

D_TRUE = 3e-3  # 1/s
COLOUR = "#1f77b4"
TOLERANCE = 120  # RGB distance: white, the grey grid, black and the orange series lie > 190 away
POSITION_TOLERANCE = 3e-3  # of each axis span
D_TOLERANCE = 1e-2


def true_points(log: bool) -> tuple[np.ndarray, np.ndarray]:
    """Times (s) and W' on Eq. 3, with one overlapping and one touching pair of markers."""
    if log:
        t = np.geomspace(1.0, 300.0, 14)
        t = np.sort(np.r_[t, t[5] * 1.06, t[9] * 1.08])
    else:
        t = np.linspace(10.0, 300.0, 14)
        t = np.sort(np.r_[t, t[3] + 5.0, t[8] + 7.0])
    return t, np.asarray(attrited_fraction(t, D_TRUE))


def render(path, t, y, *, log, marker, size, quality=None):
    """Draw the figure and return (crop box, calibration, axis limits) as a user reads them."""
    figure = Figure(figsize=(8, 6), dpi=100)
    FigureCanvasAgg(figure)
    ax = figure.add_axes((0.1, 0.1, 0.65, 0.8))
    ax.grid(True, color="0.8")
    ax.plot(1.3 * t, 0.6 * y, ls="none", marker="s", ms=6, color="#ff7f0e", label="other")
    ax.plot(t, y, ls="none", marker=marker, ms=size, color=COLOUR, label="this series")
    if log:
        ax.set_xscale("log")
        ax.set_yscale("log")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("W'")
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0))  # outside the crop box
    figure.canvas.draw()
    height = figure.bbox.height
    box = ax.get_window_extent()
    crop = [
        int(np.floor(box.x0)) - 3,
        int(np.floor(height - box.y1)) - 3,
        int(np.ceil(box.x1)) + 3,
        int(np.ceil(height - box.y0)) + 3,
    ]
    xlim, ylim = ax.get_xlim(), ax.get_ylim()
    # Agg snaps markers to whole pixels: a marker at display x lands on the pixels whose indices
    # centre on x (not x - 1/2), so display coordinates are the pixel coordinates here.
    time_points = [[float(ax.transData.transform((v, ylim[0]))[0]), v] for v in xlim]
    fraction_points = [[float(height - ax.transData.transform((xlim[0], v))[1]), v] for v in ylim]
    scale = "log" if log else "linear"
    calibration = {
        "time": {"scale": scale, "points": time_points},
        "fraction": {"scale": scale, "points": fraction_points},
    }
    options = {"pil_kwargs": {"quality": quality}} if quality else {}
    figure.savefig(path, dpi=100, **options)
    return crop, calibration, (xlim, ylim)


def image_record(record_data, write_record, tmp_path, *, log=False, marker="o", size=8, fmt="png"):
    """A record (axes in s and fraction) with its rendered figure beside it; and the truth."""
    t, y = true_points(log)
    picture = tmp_path / f"figure.{fmt}"
    crop, calibration, limits = render(
        picture, t, y, log=log, marker=marker, size=size, quality=75 if fmt == "jpg" else None
    )
    image = {
        "file": picture.name,
        "crop": crop,
        "calibration": calibration,
        "markers": {"colour": COLOUR, "tolerance": TOLERANCE},
    }
    record_data["image"] = json.loads(json.dumps(image, default=float))  # plain numbers for YAML
    return write_record(record_data), t, y, limits


def span_errors(found, truth, limit, log):
    if log:
        return np.abs(np.log10(found) - np.log10(truth)) / np.ptp(np.log10(limit))
    return np.abs(found - truth) / np.ptp(limit)


CASES = [
    (log, fmt, marker, size)
    for log in (False, True)
    for fmt in ("png", "jpg")
    for marker, size in (("o", 8), ("s", 6), ("^", 10), ("D", 7), ("o", 5))
]


@pytest.mark.parametrize(("log", "fmt", "marker", "size"), CASES)
def test_round_trip_finds_every_point_and_D(
    record_data, write_record, tmp_path, log, fmt, marker, size
):
    path, t, y, (xlim, ylim) = image_record(
        record_data, write_record, tmp_path, log=log, marker=marker, size=size, fmt=fmt
    )
    found = digitise_image(ImageSpec.from_record(load_record(path)))
    assert found.time.size == t.size
    assert np.count_nonzero(found.counts > 1) == 2  # the overlapping and the touching pair
    assert span_errors(found.time, t, xlim, log).max() < POSITION_TOLERANCE
    assert span_errors(found.fraction, y, ylim, log).max() < POSITION_TOLERANCE
    d_true = fit_curve(t, y, model="diffusion").values["D"]
    d_found = fit_curve(found.time, found.fraction, model="diffusion").values["D"]
    assert d_found == pytest.approx(d_true, rel=D_TOLERANCE)


def test_marker_size_given_in_the_record(record_data, write_record, tmp_path):
    path, t, _, _ = image_record(record_data, write_record, tmp_path, size=8)
    data = load_record(path).data
    data["image"]["markers"]["size"] = 12  # 8 pt at 100 dpi, about 11-12 pixels wide
    found = digitise_image(ImageSpec.from_mapping(data["image"], path))
    assert found.time.size == t.size


def test_points_csv_reads_back_through_digitise_and_the_cli(record_data, write_record, tmp_path):
    path, t, _, _ = image_record(record_data, write_record, tmp_path)
    record = load_record(path)
    found = digitise_image(ImageSpec.from_record(record))
    csv = write_points(found, tmp_path / "out" / "points.csv", note="a note\nover two lines")
    points = read_points(csv)
    np.testing.assert_allclose(points.time, found.time, rtol=1e-8)
    with pytest.raises(ValueError, match="run `attrition digitise-image`"):
        series_dataset(record, n_points=20)
    series = series_dataset(record, n_points=20, points=csv)
    assert series.attrs["kind"] == KIND_DIGITISED
    assert series.sizes["point"] == t.size

    cli_csv, diagnostic = tmp_path / "cli.csv", tmp_path / "figures" / "found.png"
    assert (
        main(["digitise-image", str(path), "--out", str(cli_csv), "--diagnostic", str(diagnostic)])
        == 0
    )
    np.testing.assert_allclose(read_points(cli_csv).fraction, found.fraction, rtol=1e-8)
    assert diagnostic.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    nc = tmp_path / "series.nc"
    args = ["digitise", str(path), "--points", str(cli_csv), "--reported-points", "20"]
    assert main([*args, "--out", str(nc)]) == 0
    assert nc.is_file()


def spec_of(path, change):
    data = load_record(path).data
    change(data["image"])
    return ImageSpec.from_mapping(data["image"], path)


def test_unknown_colour_names_file_and_field(record_data, write_record, tmp_path):
    path, *_ = image_record(record_data, write_record, tmp_path)
    with pytest.raises(ImageError) as caught:
        spec_of(path, lambda image: image["markers"].update(colour="blurple"))
    assert f"{path}: field 'image.markers.colour' = 'blurple': not a colour" in str(caught.value)


def test_empty_mask_names_file_field_and_nearest_colour(record_data, write_record, tmp_path):
    path, *_ = image_record(record_data, write_record, tmp_path)
    spec = spec_of(path, lambda image: image["markers"].update(colour="#00ff00", tolerance=20))
    with pytest.raises(ImageError) as caught:
        digitise_image(spec)
    message = str(caught.value)
    assert f"{path}: field 'image.markers.colour' = '#00ff00'" in message
    assert "figure.png" in message and "tolerance 20" in message and "the nearest is #" in message


def test_crop_box_outside_the_image(record_data, write_record, tmp_path):
    path, *_ = image_record(record_data, write_record, tmp_path)
    spec = spec_of(path, lambda image: image.update(crop=[10, 10, 900, 500]))
    with pytest.raises(
        ImageError,
        match=r"field 'image\.crop' = \[10, 10, 900, 500\]: lies "
        r"outside the image figure\.png \(800 x 600 pixels",
    ):
        digitise_image(spec)
    with pytest.raises(ImageError, match=r"'image\.crop'.*x_min, y_min, x_max, y_max"):
        spec_of(path, lambda image: image.update(crop=[300, 10, 200, 500]))


def test_calibration_that_does_not_invert(record_data, write_record, tmp_path):
    path, *_ = image_record(record_data, write_record, tmp_path)

    def same_pixel(image):
        image["calibration"]["time"]["points"] = [[100, 0], [100, 300]]

    with pytest.raises(ImageError, match=r"field 'image\.calibration\.time'.*does not invert"):
        spec_of(path, same_pixel)
    data = load_record(path).data
    same_pixel(data["image"])
    with pytest.raises(MetadataError, match=r"'image\.calibration\.time\.points'.*does not invert"):
        load_record(write_record(data))
    data["image"]["calibration"]["time"]["points"] = [[100, 5], [200, 5]]
    with pytest.raises(MetadataError, match=r"same value: does not invert"):
        load_record(write_record(data))


def test_record_checks_of_the_image_section(record_data, write_record, tmp_path):
    path, *_ = image_record(record_data, write_record, tmp_path)
    data = load_record(path).data
    data["image"]["file"] = "absent.png"
    with pytest.raises(MetadataError, match=r"field 'image\.file' = 'absent\.png': no such image"):
        load_record(write_record(data))
    data["image"]["file"] = "figure.gif"
    with pytest.raises(MetadataError, match=r"image\.file"):
        load_record(write_record(data))
    data["image"]["file"] = "figure.png"
    (tmp_path / "hand.csv").write_text("time,attrited_fraction\n0,0\n")
    data["points"] = "hand.csv"
    with pytest.raises(MetadataError, match="either points or an image, not both"):
        load_record(write_record(data))
