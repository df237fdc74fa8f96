"""Fixtures every stage's tests share."""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from matplotlib.image import imread

from numba_signatures import compiled_signatures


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


def _shared_fixtures(item) -> set[str]:
    """The suite's own fixtures of module or session scope that ``item`` uses (keys
    ``scope:where:name``; pytest's and plugins' own, such as ``tmp_path_factory``, left out)."""
    shared = set()
    for name, definitions in item._fixtureinfo.name2fixturedefs.items():
        definition = definitions[-1]
        if definition.scope in ("module", "package", "session") and definition.baseid:
            shared.add(f"{definition.scope}:{definition.baseid}:{name}")
    return shared


def pytest_collection_modifyitems(config, items):
    """Group the tests for pytest-xdist's ``--dist loadgroup`` (the suite's default, two
    workers): tests that share one of the suite's module- or session-scoped fixtures run in
    one worker, so that the fixture is built once there and torn down after all of them (the
    one-node SLURM of ``tests/workflow/test_slurm.py`` must not be stopped by one worker while
    the other uses it). The group holding the tiny project (``project``, the pipeline run once,
    the docs built from it) runs first, since it is the suite's longest chain, then the other
    groups from the largest (xdist hands them out in this order, so no long group is left to
    the end). Without xdist the marks do nothing and only the order changes."""
    parent = list(range(len(items)))

    def root(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    owner: dict[str, int] = {}
    for i, item in enumerate(items):
        for key in _shared_fixtures(item):
            parent[root(i)] = root(owner.setdefault(key, i))
    names: dict[int, str] = {}
    for i, item in enumerate(items):
        names.setdefault(root(i), item.nodeid)
    first = {root(i) for i, item in enumerate(items) if "project" in item.fixturenames}
    for i, item in enumerate(items):
        group = "tiny-project" if root(i) in first else names[root(i)]
        item.add_marker(pytest.mark.xdist_group(group))
    size = Counter(root(i) for i in range(len(items)))
    order = {
        id(item): (root(i) not in first, -size[root(i)], names[root(i)], i)
        for i, item in enumerate(items)
    }
    items.sort(key=lambda item: order[id(item)])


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
