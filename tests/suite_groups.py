"""How the suite is split between pytest-xdist's workers (``--dist loadgroup``, two workers, the
suite's default): each test gets an ``xdist_group`` mark and the collection an order. Called by
``tests/conftest.py``; ``tests/test_suite_groups.py`` checks the result on the whole collection
(kept in ``config.stash[COLLECTED]`` before ``-k`` or ``--deselect`` narrow it)."""

from __future__ import annotations

from collections import Counter

import pytest

COLLECTED = pytest.StashKey[list[tuple[str, str, tuple[str, ...]]]]()
"""(node id, group, fixture names) of every collected test, in the order they will run."""


def group_of(item) -> str:
    return item.get_closest_marker("xdist_group").args[0]


def _shared_fixtures(item) -> set[str]:
    """The suite's own fixtures of module or session scope that ``item`` uses (keys
    ``scope:where:name``; pytest's and plugins' own, such as ``tmp_path_factory``, left out)."""
    shared = set()
    for name, definitions in item._fixtureinfo.name2fixturedefs.items():
        definition = definitions[-1]
        if definition.scope in ("module", "package", "session") and definition.baseid:
            shared.add(f"{definition.scope}:{definition.baseid}:{name}")
    return shared


def group_and_order(config, items) -> None:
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
    config.stash[COLLECTED] = [
        (item.nodeid, group_of(item), tuple(item.fixturenames)) for item in items
    ]
