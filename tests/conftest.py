"""Fixtures every stage's tests share."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from matplotlib.image import imread


def _check_drawn(path: Path, *, width_in: float, height_in: float, dpi: float) -> np.ndarray:
    """Assert that ``path`` is a PNG of ``width_in`` x ``height_in`` inches at ``dpi``, with
    something drawn on it (many colours, a fair share of non-white pixels); return the image."""
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", f"{path} is not a PNG"
    image = imread(path)
    assert image.shape[:2] == (round(height_in * dpi), round(width_in * dpi)), image.shape
    rgb = image[..., :3].reshape(-1, 3)
    assert len(np.unique(rgb, axis=0)) > 10, "one flat colour: nothing drawn"
    ink = np.mean(np.any(rgb < 0.9, axis=1))
    assert ink > 0.01, f"only {ink:.2%} of the pixels are not white"
    return image


@pytest.fixture
def drawn_png() -> Callable[..., np.ndarray]:
    """The check that a figure file was drawn: size in pixels and ink (see :func:`_check_drawn`)."""
    return _check_drawn
