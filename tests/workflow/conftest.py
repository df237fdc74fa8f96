"""Fixtures of the workflow tests."""

import pytest
from workflow_copies import TINY, copy_project, merged, shipped_config, snakemake


@pytest.fixture(scope="session")
def project(tmp_path_factory):
    """The real pipeline, `all` and `sweep`, end to end at the TINY size (run once)."""
    workdir = copy_project(tmp_path_factory.mktemp("project"), merged(shipped_config(), TINY))
    result = snakemake(workdir, "all", "sweep")
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    return workdir
