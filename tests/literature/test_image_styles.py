"""digitise-image on the figure styles of the attrition literature, rendered here (synthetic:
points on Eq. 3 at a known D): markers with the fitted curve drawn through them in black,
hollow markers, filled and hollow mixed, a hollow marker crossed by a black curve, and a fit line
in the markers' own colour. Every marker must be found once, within 0.3 % of each axis span,
and the D fitted to the digitised points within 1 % of the D of the true ones."""

from __future__ import annotations

import json

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from attrition.cli import main
from attrition.fitting.fit import fit_curve
from attrition.literature.image import ImageSpec, digitise_image
from attrition.literature.records import load_record
from attrition.model import attrited_fraction

D_TRUE = 3e-3  # 1/s
COLOUR = "#1f77b4"
TOLERANCE = 120
POSITION_TOLERANCE = 3e-3  # of each axis span
D_TOLERANCE = 1e-2
DPI = 100
MEW = 1.5  # points, the hollow markers' edge
STROKE_OFFSET = {"o": 0.0, "s": -0.5, "D": -0.5}  # pixels, in x and in y (rows): where Agg
# draws a hollow marker's centre relative to a filled one of the same shape. Measured here: the
# found-minus-true offsets of the hollow squares and diamonds are those of the filled ones less
# 0.5 px on both axes (circles: equal), with or without snapping. The truth of a marker is where
# it is drawn; left uncorrected, this offset alone moves D by 1.4 % on these points.
STYLES = ("black-line", "hollow", "mixed", "hollow-black-line", "same-colour-line")


def draw(ax, t, y, style, marker, size):
    """The series in ``style``; the curve is Eq. 3 at D_TRUE over the axis."""
    dense = np.linspace(0.0, 320.0, 400)
    curve = attrited_fraction(dense, D_TRUE)
    filled = {"ls": "none", "marker": marker, "ms": size, "color": COLOUR}
    hollow = {**filled, "mfc": "none", "mec": COLOUR, "mew": MEW}
    if style in ("black-line", "same-colour-line"):
        ax.plot(t, y, **filled)
        ax.plot(dense, curve, color="k" if style == "black-line" else COLOUR, lw=1.5)
    elif style == "hollow":
        ax.plot(t, y, **hollow)
    elif style == "mixed":
        ax.plot(t[::2], y[::2], **filled)
        ax.plot(t[1::2], y[1::2], **hollow)
    else:  # a hollow marker crossed by a black curve drawn over it
        ax.plot(t, y, **hollow)
        ax.plot(dense, curve, color="k", lw=1.0)


def styled_record(record_data, write_record, tmp_path, style, marker, size, fmt):
    t = np.linspace(10.0, 300.0, 14)
    y = np.asarray(attrited_fraction(t, D_TRUE))
    figure = Figure(figsize=(8, 6), dpi=DPI)
    FigureCanvasAgg(figure)
    ax = figure.add_axes((0.1, 0.1, 0.65, 0.8))
    ax.grid(True, color="0.8")
    draw(ax, t, y, style, marker, size)
    ax.set(xlim=(0.0, 320.0), ylim=(0.0, 0.55), xlabel="t (s)", ylabel="W'")
    figure.canvas.draw()
    height = figure.bbox.height
    box = ax.get_window_extent()
    crop = [int(np.floor(box.x0)) - 3, int(np.floor(height - box.y1)) - 3,
            int(np.ceil(box.x1)) + 3, int(np.ceil(height - box.y0)) + 3]  # fmt: skip
    xlim, ylim = ax.get_xlim(), ax.get_ylim()
    calibration = {
        "time": {"scale": "linear",
                 "points": [[float(ax.transData.transform((v, 0))[0]), v] for v in xlim]},
        "fraction": {"scale": "linear",
                     "points": [[float(height - ax.transData.transform((0, v))[1]), v]
                                for v in ylim]},
    }  # fmt: skip
    picture = tmp_path / f"figure.{fmt}"
    figure.savefig(picture, dpi=DPI, **({"pil_kwargs": {"quality": 75}} if fmt == "jpg" else {}))
    image = {"file": picture.name, "crop": crop, "calibration": calibration,
             "markers": {"colour": COLOUR, "tolerance": TOLERANCE}}  # fmt: skip
    record_data["image"] = json.loads(json.dumps(image, default=float))
    return write_record(record_data), t, y, (xlim, ylim)


def drawn(spec, t, y, style, marker):
    """Where the markers are drawn: hollow ones STROKE_OFFSET pixels off the filled ones."""
    hollow = np.zeros(t.size, dtype=bool)
    if "hollow" in style:
        hollow[:] = True
    elif style == "mixed":
        hollow[1::2] = True
    axes = (spec.time, spec.fraction)
    pixels = [
        a.p1 + (v - a.v1) / (a.v2 - a.v1) * (a.p2 - a.p1) for a, v in zip(axes, (t, y), strict=True)
    ]
    shifted = [p + STROKE_OFFSET[marker] * hollow for p in pixels]
    return tuple(np.asarray(a.to_value(p)) for a, p in zip(axes, shifted, strict=True))


CASES = [
    (style, marker, size, fmt)
    for style in STYLES
    for marker, size in (("o", 8), ("s", 7), ("D", 8))
    for fmt in ("png", "jpg")
]


@pytest.mark.parametrize(("style", "marker", "size", "fmt"), CASES)
def test_every_marker_is_found_once(record_data, write_record, tmp_path, style, marker, size,
                                    fmt):  # fmt: skip
    path, t, y, (xlim, ylim) = styled_record(
        record_data, write_record, tmp_path, style, marker, size, fmt
    )
    spec = ImageSpec.from_record(load_record(path))
    found = digitise_image(spec)
    t, y = drawn(spec, t, y, style, marker)
    assert found.time.size == t.size
    assert (found.counts[found.counts > 0] == 1).all()  # none merged, none split
    assert np.abs(found.time - t).max() / np.ptp(xlim) < POSITION_TOLERANCE
    assert np.abs(found.fraction - y).max() / np.ptp(ylim) < POSITION_TOLERANCE
    d_true = fit_curve(t, y, model="diffusion").values["D"]
    d_found = fit_curve(found.time, found.fraction, model="diffusion").values["D"]
    assert d_found == pytest.approx(d_true, rel=D_TOLERANCE)
    parts = found.parts
    if style == "same-colour-line":
        assert parts.opening > 0 and parts.line.sum() > 100
    else:
        assert parts.opening == 0 and not parts.line.any()
    if "black-line" in style:
        assert parts.bridged.sum() > 0
    if "hollow" in style or style == "mixed":
        assert parts.filled.sum() > 0


def test_the_diagnostic_figure_shows_what_was_taken_for_the_line(record_data, write_record,
                                                                  tmp_path):  # fmt: skip
    path, *_ = styled_record(record_data, write_record, tmp_path, "same-colour-line", "o", 8,
                             "png")  # fmt: skip
    out, diagnostic = tmp_path / "points.csv", tmp_path / "found.png"
    assert main(["digitise-image", str(path), "--out", str(out), "--diagnostic",
                 str(diagnostic)]) == 0  # fmt: skip
    assert diagnostic.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    from attrition.literature.image import diagnostic_figure

    spec = ImageSpec.from_record(load_record(path))
    title = diagnostic_figure(digitise_image(spec), spec)._suptitle.get_text()
    assert "taken for a line of the markers' colour and left out" in title
    assert "14 markers" in title
