"""Markers of one series found in a figure image -> the ``values`` points CSV of :mod:`digitise`.

A series' record may name, instead of a hand-digitised CSV, the image of its source figure::

    image:
      file: <id>.png                  # or .jpg, in the record's folder
      crop: [x_min, y_min, x_max, y_max]   # the plot area in pixels (max excluded)
      calibration:                    # two [pixel, value] pairs per axis, values in axes units
        time: {scale: linear, points: [[112, 0], [860, 240]]}
        fraction: {scale: log, points: [[610, 0.001], [95, 0.1]]}
      markers:
        colour: "#1f77b4"             # the series' marker colour (hex, or a matplotlib name)
        tolerance: 60                 # largest RGB distance (0-255 per channel) that still counts
        size: 9                       # optional: marker width in pixels

Pixels are counted as an image viewer shows them: column ``x`` from the left and row ``y`` from
the top, pixel ``(0, 0)`` at the top left, its centre at ``(0, 0)``. :func:`digitise_image`

1. reads the image (``matplotlib.image.imread``; PNG natively, JPEG through Pillow, which
   matplotlib depends on) and composites any transparency over white;
2. keeps the pixels within ``tolerance`` of ``colour`` inside the crop box (the mask; a chromatic
   colour's pixels must keep some of its chroma, so that a black or grey line's anti-aliased
   edge does not count), closes the gaps a line of another colour cuts through a marker, fills
   hollow markers, and takes out a line of the markers' own colour where there is one
   (:mod:`attrition.literature.marker_mask`), then labels the 8-connected blobs
   (``scipy.ndimage.label``);
3. estimates the area of one marker, ``A1``: the median area of the blobs as wide as ``size``
   (within 25 %) when it is given, else the median area of all blobs (most markers of a curve
   stand apart); blobs under ``A1 / 4`` are specks (anti-aliasing, JPEG ringing) and dropped;
4. counts ``k = round(area / A1)`` markers in each blob (at least one; a blob of one marker's
   area but more than 1.5 marker widths long counts as two: overlapping markers);
5. places a lone marker at the centre of its bounding box (for every matplotlib marker, the
   point it marks; the area centroid of a triangle is not; where a line of another colour
   crosses it, the box leaves out rows and columns of under :data:`FRINGE` of its widest, the
   fringe the line leaves at its edge), and ``k`` merged markers equally
   spaced along the blob's principal axis, the first and last as far inside its ends as one
   lone marker reaches from its centre along that axis (the median over the lone markers), and
   across the axis where the same reach puts them;
6. maps the positions to data through the calibration (as the ``pixels`` form does) and sorts
   them by time.

:func:`write_points` writes them as a ``time,attrited_fraction`` CSV in the record's ``axes``
units, which :func:`attrition.literature.digitise.read_points` then checks like any other;
:func:`diagnostic_figure` draws what was found over the image. A bad record or image raises
:class:`ImageError` naming the record, the field and the value.

Handled (tests render each style, PNG and JPEG): markers with a curve of another colour drawn
through them (the fitted curve in black), hollow markers, filled and hollow mixed, and a fitted
line in the markers' own colour (told apart by width: a line under about half the markers'
width). Not handled: a line of the markers' colour as wide as half a marker or more, markers
under about 5 pixels, grey or black markers crossed by a grey or black line (no chroma to tell
them apart), and markers of several series in one colour: crop, or choose the colour, to avoid
them.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Final

import numpy as np
from matplotlib.figure import Figure
from numpy.typing import NDArray
from scipy import ndimage

from attrition.literature.digitise import AxisCalibration
from attrition.literature.marker_mask import MarkerMask, marker_mask
from attrition.literature.records import Record

__all__ = [
    "Found",
    "ImageError",
    "ImageSpec",
    "diagnostic_figure",
    "digitise_image",
    "find_markers",
    "read_image",
    "write_points",
]

SPECK: Final = 0.25
"""Blobs under this fraction of one marker's area are specks, not markers."""

ELONGATED: Final = 1.5
"""A one-marker-area blob longer than this many marker widths counts as two markers."""

FRINGE: Final = 0.3
"""Rows or columns of a crossed marker with under this share of its widest are fringe."""


class ImageError(ValueError):
    """An image record or its image cannot give the markers of a series."""


def _fail(where: Path | str, field: str, value: Any, why: str) -> ImageError:
    return ImageError(f"{where}: field '{field}' = {value!r}: {why}")


@dataclass(frozen=True)
class ImageSpec:
    """The ``image`` section of a record, checked; ``colour`` in 0-255 RGB."""

    record: Path
    path: Path
    crop: tuple[int, int, int, int]
    time: AxisCalibration
    fraction: AxisCalibration
    colour: tuple[float, float, float]
    colour_text: str
    tolerance: float
    size: float | None

    @classmethod
    def from_record(cls, record: Record) -> ImageSpec:
        spec = record.data.get("image")
        if not spec:
            raise _fail(record.path, "image", spec, "this record names no image")
        return cls.from_mapping(spec, record.path)

    @classmethod
    def from_mapping(cls, spec: Mapping[str, Any], record: Path) -> ImageSpec:
        from matplotlib.colors import to_rgb

        markers = spec["markers"]
        colour_text = str(markers["colour"])
        try:
            rgb = tuple(255.0 * c for c in to_rgb(colour_text))
        except ValueError:
            raise _fail(
                record,
                "image.markers.colour",
                colour_text,
                "not a colour (give RGB hex '#rrggbb' or a matplotlib colour name)",
            ) from None
        tolerance = float(markers["tolerance"])
        if not (math.isfinite(tolerance) and tolerance >= 0):
            raise _fail(record, "image.markers.tolerance", tolerance, "must be >= 0")
        size = markers.get("size")
        if size is not None and not (math.isfinite(size) and size > 0):
            raise _fail(record, "image.markers.size", size, "must be > 0 pixels")
        crop = tuple(int(c) for c in spec["crop"])
        if len(crop) != 4 or not (crop[0] < crop[2] and crop[1] < crop[3]):
            raise _fail(
                record, "image.crop", list(spec["crop"]), "give [x_min, y_min, x_max, y_max]"
            )
        axes = {}
        for axis in ("time", "fraction"):
            field = f"image.calibration.{axis}"
            try:
                axes[axis] = AxisCalibration.from_mapping(spec["calibration"][axis])
            except (KeyError, TypeError, ValueError) as exc:
                value = spec.get("calibration", {}).get(axis)
                raise _fail(record, field, value, f"does not invert: {exc}") from None
        return cls(
            record=record,
            path=record.parent / str(spec["file"]),
            crop=crop,  # type: ignore[arg-type]
            time=axes["time"],
            fraction=axes["fraction"],
            colour=rgb,  # type: ignore[arg-type]
            colour_text=colour_text,
            tolerance=tolerance,
            size=None if size is None else float(size),
        )


@dataclass(frozen=True)
class Found:
    """The markers found in one image: pixel positions and data (in the record's axes units).

    ``blob`` is the blob each marker came from, ``counts`` the markers of each blob (index =
    blob), ``single_area`` the area of one marker (pixels); ``specks`` blobs were dropped;
    ``mask`` the marker pixels and ``parts`` how they were found (:class:`MarkerMask`).
    """

    x: NDArray[np.float64]
    y: NDArray[np.float64]
    time: NDArray[np.float64]
    fraction: NDArray[np.float64]
    blob: NDArray[np.int64]
    counts: NDArray[np.int64]
    single_area: float
    specks: int
    mask: NDArray[np.bool_]
    image: NDArray[np.uint8]
    parts: MarkerMask


def read_image(path: str | Path, *, record: Path | str = "<record>") -> NDArray[np.uint8]:
    """The image as an (rows, columns, 3) uint8 RGB array, transparency composited over white."""
    from matplotlib.image import imread

    source = Path(path)
    if not source.is_file():
        raise _fail(record, "image.file", source.name, f"no such image {source}")
    try:
        raw = np.asarray(imread(source))
    except (OSError, ValueError, SyntaxError) as exc:
        raise _fail(record, "image.file", source.name, f"cannot read the image: {exc}") from None
    pixels = raw.astype(float)
    if raw.dtype.kind == "f":
        pixels = pixels * 255.0
    elif raw.dtype.itemsize > 1:
        pixels = pixels * (255.0 / np.iinfo(raw.dtype).max)
    if pixels.ndim == 2:
        pixels = np.repeat(pixels[:, :, None], 3, axis=2)
    if pixels.shape[2] == 4:
        alpha = pixels[:, :, 3:] / 255.0
        pixels = pixels[:, :, :3] * alpha + 255.0 * (1.0 - alpha)
    return np.clip(np.rint(pixels[:, :, :3]), 0, 255).astype(np.uint8)


def _extent(coords: NDArray[np.float64], direction: NDArray[np.float64]) -> float:
    projection = coords @ direction
    return float(projection.max() - projection.min())


def _extent_box(
    coords: NDArray[np.float64], bridged: NDArray[np.bool_]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(low, high) corners of a lone marker's box. Where a line of another colour crosses it
    (some of its pixels were bridged), the rows and columns holding under :data:`FRINGE` of its
    widest row or column are left out: the fringe the line leaves at its edge (a JPEG's ringing
    beside a black line), which would move the box's centre. (The tips of a crossed diamond
    go too, both alike: measured, D moves by up to 0.67 % on the test figures.)"""
    cols, rows = coords[:, 0].astype(int), coords[:, 1].astype(int)
    if not bridged[rows, cols].any():
        return coords.min(axis=0), coords.max(axis=0)
    low, high = np.empty(2), np.empty(2)
    for axis, index in enumerate((cols, rows)):
        values, counts = np.unique(index, return_counts=True)
        kept = values[counts >= FRINGE * counts.max()]
        low[axis], high[axis] = kept.min(), kept.max()
    return low, high


def find_markers(
    rgb: NDArray[np.uint8],
    crop: tuple[int, int, int, int],
    colour: tuple[float, float, float],
    tolerance: float,
    size: float | None = None,
) -> tuple[
    NDArray[np.float64],
    NDArray[np.float64],
    NDArray[np.int64],
    NDArray[np.int64],
    float,
    int,
    MarkerMask,
]:
    """(x, y, blob, counts, single_area, specks, parts) of the markers of ``colour`` in ``crop``.

    Positions are in image pixels; ``parts`` is the :class:`MarkerMask` (image-sized masks,
    False outside the crop box: the colour, what was bridged, filled and taken for a line).
    No blob gives empty arrays and ``single_area`` nan.
    """
    parts = marker_mask(rgb, crop, colour, tolerance, size)
    mask = parts.markers
    labels, n = ndimage.label(mask, structure=np.ones((3, 3), dtype=int))
    empty = np.zeros(0)
    if n == 0:
        return empty, empty, empty.astype(np.int64), empty.astype(np.int64), math.nan, 0, parts
    slices = ndimage.find_objects(labels)
    blobs = []
    for label, box in enumerate(slices, start=1):
        rows, cols = np.nonzero(labels[box] == label)
        coords = np.column_stack([cols + box[1].start, rows + box[0].start]).astype(float)
        blobs.append(coords)
    areas = np.array([len(b) for b in blobs], dtype=float)
    widths = np.array([max(np.ptp(b[:, 0]), np.ptp(b[:, 1])) + 1 for b in blobs])
    single_area = float(np.median(areas))
    if size is not None:
        like = np.abs(widths - size) <= 0.25 * size
        if like.any():
            single_area = float(np.median(areas[like]))
    else:
        kept = areas >= SPECK * single_area
        single_area = float(np.median(areas[kept]))
    markers = areas >= SPECK * single_area
    specks = int(np.count_nonzero(~markers))
    counts = np.where(markers, np.maximum(1, np.rint(areas / single_area)), 0).astype(np.int64)
    singles = [
        b - 0.5 * (b.min(axis=0) + b.max(axis=0))  # relative to its anchor, the bbox centre
        for b, c in zip(blobs, counts, strict=True)
        if c == 1
    ]

    def reach(direction: NDArray[np.float64]) -> tuple[float, float]:
        """How far one marker reaches from its anchor along ``direction`` (back, forward)."""
        if singles:
            projections = [b @ direction for b in singles]
            return float(np.median([p.min() for p in projections])), float(
                np.median([p.max() for p in projections])
            )
        radius = max(0.0, math.sqrt(single_area / math.pi) - 0.5)
        return -radius, radius

    xs: list[float] = []
    ys: list[float] = []
    owner: list[int] = []
    for index, (coords, k) in enumerate(zip(blobs, counts, strict=True)):
        if k == 0:
            continue
        centre = coords.mean(axis=0)
        u = v = np.zeros(2)
        if len(coords) > 2:
            _, vectors = np.linalg.eigh(np.cov((coords - centre).T))
            u, v = vectors[:, 1], vectors[:, 0]
            back, forward = reach(u)
            if k == 1 and singles and _extent(coords, u) > ELONGATED * (forward - back):
                k = 2
                counts[index] = 2
        if k == 1:
            lo, hi = _extent_box(coords, parts.bridged)
            xs.append(0.5 * (lo[0] + hi[0]))
            ys.append(0.5 * (lo[1] + hi[1]))
            owner.append(index)
            continue
        along, across = (coords - centre) @ u, (coords - centre) @ v
        back, forward = reach(u)
        side_back, side_forward = reach(v)
        first, last = along.min() - back, along.max() - forward
        if last < first:
            first = last = 0.5 * (first + last)
        middle = 0.5 * (across.min() - side_back + across.max() - side_forward)
        for position in np.linspace(first, last, int(k)):
            point = centre + position * u + middle * v
            xs.append(float(point[0]))
            ys.append(float(point[1]))
            owner.append(index)
    return (
        np.array(xs),
        np.array(ys),
        np.array(owner, dtype=np.int64),
        counts,
        single_area,
        specks,
        parts,
    )


def digitise_image(spec: ImageSpec) -> Found:
    """Find the series' markers in its image and map them to data (sorted by time)."""
    rgb = read_image(spec.path, record=spec.record)
    rows, columns = rgb.shape[:2]
    x0, y0, x1, y1 = spec.crop
    if not (0 <= x0 < x1 <= columns and 0 <= y0 < y1 <= rows):
        raise _fail(
            spec.record,
            "image.crop",
            list(spec.crop),
            f"lies outside the image {spec.path.name} ({columns} x {rows} pixels: x in "
            f"[0, {columns}], y in [0, {rows}])",
        )
    x, y, blob, counts, single_area, specks, parts = find_markers(
        rgb, spec.crop, spec.colour, spec.tolerance, spec.size
    )
    if x.size == 0:
        window = rgb[y0:y1, x0:x1].reshape(-1, 3).astype(float)
        distance = np.sqrt(((window - np.asarray(spec.colour)) ** 2).sum(axis=-1))
        nearest = window[int(np.argmin(distance))].astype(int)
        raise _fail(
            spec.record,
            "image.markers.colour",
            spec.colour_text,
            f"no pixel of {spec.path.name} within the crop box lies within tolerance "
            f"{spec.tolerance:g} of it (the nearest is #{nearest[0]:02x}{nearest[1]:02x}"
            f"{nearest[2]:02x}, at distance {float(distance.min()):.1f})",
        )
    time = np.asarray(spec.time.to_value(x), dtype=float)
    fraction = np.asarray(spec.fraction.to_value(y), dtype=float)
    order = np.argsort(time, kind="stable")
    return Found(
        x=x[order],
        y=y[order],
        time=time[order],
        fraction=fraction[order],
        blob=blob[order],
        counts=counts,
        single_area=single_area,
        specks=specks,
        mask=parts.markers,
        image=rgb,
        parts=parts,
    )


def write_points(found: Found, path: str | Path, *, note: str = "") -> Path:
    """The ``values`` CSV ``time,attrited_fraction`` (axes units) of the markers found."""
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    lines = [f"# {line}" for line in note.splitlines() if line.strip()]
    lines.append("time,attrited_fraction")
    lines += [f"{t:.9g},{f:.9g}" for t, f in zip(found.time, found.fraction, strict=True)]
    out.write_text("\n".join(lines) + "\n")
    return out


def diagnostic_figure(found: Found, spec: ImageSpec, *, title: str = "") -> Figure:
    """The image, its crop box, the marker mask (magenta), the pixels of a crossing line taken
    as marker (cyan), those filled inside hollow markers (orange), those taken for a line of the
    markers' own colour and left out (green), and a cross on every marker found; merged blobs
    are labelled with the number of markers counted in them."""
    from matplotlib.patches import Rectangle

    rows, columns = found.image.shape[:2]
    scale = min(1.0, 1600.0 / max(rows, columns))
    figure = Figure(figsize=(max(4.0, columns * scale / 100.0), max(3.0, rows * scale / 100.0)))
    ax = figure.add_axes((0.0, 0.0, 1.0, 0.94))
    ax.imshow(found.image, interpolation="nearest")
    tint = np.zeros((rows, columns, 4))
    tint[found.mask] = (1.0, 0.0, 1.0, 0.35)
    tint[found.parts.bridged] = (0.0, 0.8, 1.0, 0.6)  # another colour's line, taken as marker
    tint[found.parts.filled] = (1.0, 0.6, 0.0, 0.5)  # inside hollow markers
    tint[found.parts.line] = (0.0, 0.9, 0.0, 0.7)  # the markers' colour, taken for a line
    ax.imshow(tint, interpolation="nearest")
    x0, y0, x1, y1 = spec.crop
    ax.add_patch(
        Rectangle((x0 - 0.5, y0 - 0.5), x1 - x0, y1 - y0, fill=False, ec="red", lw=1.0, ls="--")
    )
    ax.plot(found.x, found.y, ls="none", marker="+", ms=8, mew=1.2, color="red")
    for index, k in enumerate(found.counts):
        if k > 1:
            members = found.blob == index
            ax.annotate(
                f"{k}",
                (float(found.x[members].mean()), float(found.y[members].min())),
                xytext=(0, 8),
                textcoords="offset points",
                ha="center",
                color="red",
                fontsize=8,
            )
    ax.set_axis_off()
    merged = int(np.count_nonzero(found.counts > 1))
    figure.suptitle(
        (f"{title}: " if title else "")
        + f"{found.x.size} markers of {spec.colour_text} (tolerance {spec.tolerance:g}) in "
        f"{int(np.count_nonzero(found.counts))} blobs, {merged} merged, {found.specks} specks "
        f"dropped; one marker = {found.single_area:.0f} px\nmagenta: markers; cyan: "
        f"{int(found.parts.bridged.sum())} px of a crossing line taken as marker; orange: "
        f"{int(found.parts.filled.sum())} px filled inside hollow markers; green: "
        f"{int(found.parts.line.sum())} px taken for a line of the markers' colour and left out"
        + (f" (opening radius {found.parts.opening} px)" if found.parts.opening else ""),
        fontsize=9,
    )
    return figure
