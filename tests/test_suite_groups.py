"""The suite's xdist groups (``tests/suite_groups.py``): tests that share a module- or
session-scoped fixture of the suite are in one group, so one worker builds it and tears it down
after all of them; the tiny project's group is collected first. Checked on this run's whole
collection (before ``-k`` narrows it)."""

from __future__ import annotations

import pytest

from suite_groups import COLLECTED


def users(collected, fixture: str) -> list[tuple[str, str, tuple[str, ...]]]:
    return [test for test in collected if fixture in test[2]]


@pytest.mark.parametrize("fixture", ["project", "cluster", "slurm_project", "rules_project"])
def test_the_tests_sharing_a_costly_fixture_are_in_one_group(request, fixture):
    sharing = users(request.config.stash[COLLECTED], fixture)
    if len(sharing) < 2:
        pytest.skip(f"fewer than two tests using {fixture} collected in this run")
    assert len({group for _, group, _ in sharing}) == 1, sharing


def test_the_tiny_project_and_the_slurm_sweep_run_together_and_first(request):
    collected = request.config.stash[COLLECTED]
    if not users(collected, "project"):
        pytest.skip("no test using the tiny project collected in this run")
    assert collected[0][1] == "tiny-project"
    for nodeid, group, _ in users(collected, "cluster"):
        assert group == "tiny-project", nodeid
    first = [group == "tiny-project" for _, group, _ in collected]
    assert first == sorted(first, reverse=True), "the tiny project's tests are not all first"


def test_each_module_fixture_of_the_workflow_tests_is_built_in_one_worker(request):
    collected = request.config.stash[COLLECTED]
    pipeline = [test for test in collected if test[0].startswith("tests/workflow/test_pipeline")]
    if not pipeline:
        pytest.skip("tests/workflow/test_pipeline.py not collected in this run")
    # two groups: the tests of the tiny project and those of the rules project (and their own)
    assert {group for _, group, _ in users(pipeline, "rules_project")} != {"tiny-project"}
