"""Fixtures every stage's tests share."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from matplotlib.image import imread

from numba_signatures import compiled_signatures
from suite_groups import group_and_order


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


def pytest_collection_modifyitems(config, items):
    """The suite's xdist groups and order (:func:`suite_groups.group_and_order`)."""
    group_and_order(config, items)


def pytest_sessionfinish(session, exitstatus):
    """With ``ATTRITION_NUMBA_REPORT=file.json``: write :func:`compiled_signatures` there (the
    test process's kernels, one file per xdist worker, ``file.json.gw0`` and so on; subprocesses,
    such as the workflow tests' Snakemake jobs, not)."""
    import json
    import os

    target = os.environ.get("ATTRITION_NUMBA_REPORT")
    if target:
        worker = os.environ.get("PYTEST_XDIST_WORKER")
        report = json.dumps(compiled_signatures(), indent=1, sort_keys=True)
        Path(f"{target}.{worker}" if worker else target).write_text(report)
