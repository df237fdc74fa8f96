"""The pixels of one series' markers in a figure image: the colour mask of
:mod:`attrition.literature.image`, made whole where lines cross the markers, filled where the
markers are hollow, and with a line of the markers' own colour taken out.

:func:`marker_mask` builds it in four steps, each kept for the diagnostic figure:

1. **Colour**: pixels within ``tolerance`` (RGB distance) of the colour. Where the colour is
   chromatic (its chroma, max - min channel, at least :data:`CHROMATIC`), a pixel must also keep
   :data:`CHROMA_SHARE` of that chroma: the anti-aliased edge of a black or grey line is grey,
   and can lie within the tolerance of a mid-tone colour (mid grey is 110 from #1f77b4), but it
   has no chroma. So a black or grey line never joins a coloured marker; grey markers crossed
   by a grey or black line cannot be told apart this way.
2. **Bridged** (a line or curve of another colour drawn over the markers): the gaps it cuts in
   a marker are closed by a morphological closing of the mask (a disk of radius
   :data:`BRIDGE_RADIUS` pixels: gaps up to about twice that), restricted to *ink*, pixels
   farther than :data:`INK` from the background (the commonest colour in the crop box): the
   white gap between two markers that nearly touch stays open, the line's pixels inside a marker
   are taken as the marker; bridged pixels that form a spur out of the marker (under 3 pixels
   wide: the line just outside its edge) are dropped again.
3. **Filled**: holes inside a blob (hollow markers, and a line crossing a hollow marker) are
   filled (``scipy.ndimage.binary_fill_holes``), so that a hollow marker has the area of a
   filled one and filled and hollow markers mix.
4. **Line of the markers' own colour**: it joins the markers into one blob of thin strands.
   The markers' half-width ``R`` is the median over the blobs of the largest distance to the
   blob's edge (``scipy.ndimage.distance_transform_edt``; half the ``size`` when the record
   gives it); a morphological opening with a disk of radius ``rho = floor(R / 2)`` keeps the
   markers (wider than ``2 rho + 1``) and removes strands thinner than that. The opening is
   used only where what it removes holds a strand at least one marker width long that runs
   from a marker: a line. Triangle tips and the corners of small markers, which the opening
   also trims, are left alone otherwise, and so are the blobs the line does not reach (a hollow
   marker whose ring did not close, which the opening would remove whole). It cannot tell
   markers from a line at least about ``R`` wide (half the markers' width), nor markers of
   under about 5 pixels from any line.

Every function is pure (arrays in, arrays out).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Final

import numpy as np
from numpy.typing import NDArray
from scipy import ndimage

__all__ = [
    "BRIDGE_RADIUS",
    "CHROMATIC",
    "CHROMA_SHARE",
    "INK",
    "MarkerMask",
    "disk",
    "marker_mask",
]

CHROMATIC: Final = 40.0
"""Chroma (max - min of the 0-255 channels) above which a colour is chromatic."""

CHROMA_SHARE: Final = 0.2
"""Share of a chromatic colour's chroma a pixel must keep to count as that colour."""

BRIDGE_RADIUS: Final = 2
"""Radius (pixels) of the closing that bridges a marker cut by a line of another colour."""

INK: Final = 60.0
"""RGB distance from the background beyond which a pixel is ink (line, text, marker)."""


@dataclass(frozen=True)
class MarkerMask:
    """Image-sized boolean arrays (False outside the crop box): ``colour`` (step 1),
    ``bridged`` (pixels of another ink taken as marker, step 2), ``filled`` (holes filled,
    step 3), ``line`` (taken for a line of the markers' colour and left out, step 4) and
    ``markers``, the final mask; ``radius`` the markers' half-width R (pixels) and
    ``opening`` the radius rho used (0 where no line was taken out)."""

    colour: NDArray[np.bool_]
    bridged: NDArray[np.bool_]
    filled: NDArray[np.bool_]
    line: NDArray[np.bool_]
    markers: NDArray[np.bool_]
    radius: float
    opening: int


def disk(radius: int) -> NDArray[np.bool_]:
    """A digital disk of ``radius`` pixels: the structuring element of the closing and opening."""
    r = int(radius)
    y, x = np.mgrid[-r : r + 1, -r : r + 1]
    return x * x + y * y <= r * r + r  # the r + r rounds the disk's edge outward


def _chroma(pixels: NDArray[np.float64]) -> NDArray[np.float64]:
    return pixels.max(axis=-1) - pixels.min(axis=-1)


def marker_mask(
    rgb: NDArray[np.uint8],
    crop: tuple[int, int, int, int],
    colour: tuple[float, float, float],
    tolerance: float,
    size: float | None = None,
) -> MarkerMask:
    """The marker pixels of ``colour`` in ``crop`` of ``rgb`` (module docstring)."""
    x0, y0, x1, y1 = crop
    window = rgb[y0:y1, x0:x1].astype(float)
    target = np.asarray(colour, dtype=float)
    near = np.sqrt(((window - target) ** 2).sum(axis=-1)) <= tolerance
    target_chroma = float(target.max() - target.min())
    if target_chroma >= CHROMATIC:
        near &= _chroma(window) >= CHROMA_SHARE * target_chroma
    values, counts = np.unique(window.reshape(-1, 3), axis=0, return_counts=True)
    background = values[int(np.argmax(counts))]
    ink = np.sqrt(((window - background) ** 2).sum(axis=-1)) > INK
    closed = ndimage.binary_closing(near, structure=disk(BRIDGE_RADIUS), border_value=0)
    bridged = closed & ink & ~near
    whole = near | bridged
    filled = ndimage.binary_fill_holes(whole)
    # a bridge is a marker's own gap: where it sticks out of the marker (the crossing line's
    # pixels just outside its edge), a thin spur, it goes
    stray = bridged & ~ndimage.binary_opening(filled, structure=disk(1), border_value=0)
    bridged &= ~stray
    whole &= ~stray
    filled = ndimage.binary_fill_holes(whole)
    markers, line, radius, rho = _without_line(filled, size)

    def full(part: NDArray[np.bool_]) -> NDArray[np.bool_]:
        out = np.zeros(rgb.shape[:2], dtype=bool)
        out[y0:y1, x0:x1] = part
        return out

    return MarkerMask(
        colour=full(near),
        bridged=full(bridged),
        filled=full(filled & ~whole),
        line=full(line),
        markers=full(markers),
        radius=radius,
        opening=rho,
    )


def _without_line(
    mask: NDArray[np.bool_], size: float | None
) -> tuple[NDArray[np.bool_], NDArray[np.bool_], float, int]:
    """(markers, line, R, rho): ``mask`` less a line of its own colour, where it holds one."""
    nothing = np.zeros_like(mask)
    labels, n = ndimage.label(mask, structure=np.ones((3, 3), dtype=int))
    if n == 0:
        return mask, nothing, math.nan, 0
    depth = ndimage.distance_transform_edt(mask)
    deepest = ndimage.maximum(depth, labels, index=np.arange(1, n + 1))
    radius = 0.5 * float(size) if size is not None else float(np.median(deepest))
    rho = math.floor(radius / 2.0)
    if rho < 1:
        return mask, nothing, radius, 0
    opened = ndimage.binary_opening(mask, structure=disk(rho), border_value=0)
    kept = ndimage.binary_dilation(opened, structure=disk(rho + 1))
    removed = mask & ~kept
    strands, m = ndimage.label(removed, structure=np.ones((3, 3), dtype=int))
    if m == 0:
        return mask, nothing, radius, 0
    touching = np.unique(strands[removed & ndimage.binary_dilation(kept)])
    lines = [
        label
        for label, box in enumerate(ndimage.find_objects(strands), start=1)
        if label in touching
        and max(box[0].stop - box[0].start, box[1].stop - box[1].start) >= 2.0 * radius
    ]
    if not lines:
        return mask, nothing, radius, 0
    # blobs the line does not reach (a hollow marker whose ring did not close) stay whole
    line = np.isin(strands, lines)
    with_line = np.unique(labels[line])
    untouched = mask & ~np.isin(labels, with_line)
    markers = opened | untouched
    return markers, mask & ~markers, radius, rho
