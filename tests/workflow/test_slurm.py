"""The tiny sweep through a real SLURM (Snakemake's SLURM executor, profiles/slurm/): every job
an sbatch job, and the same numbers as the local run.

The cluster is Debian's slurm-wlm on this machine, one node, started and stopped by
scripts/slurm_one_node.sh (as root; CI installs it with scripts/install_test_tools.sh). Where
that cannot be done the test skips and says why.
"""

import importlib.util
import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest
from workflow_copies import ROOT, TINY, copy_project, merged, shipped_config, snakemake

from attrition.io.compare import compare_trees

SCRIPT = ROOT / "scripts" / "slurm_one_node.sh"
LIMIT_S = 600  # the whole tiny sweep through SLURM; a stuck Snakemake is killed after it


def _cluster_missing() -> str | None:
    """Why the one-node SLURM cannot run here, or None."""
    if os.geteuid() != 0:
        return "needs root to start the one-node SLURM (scripts/slurm_one_node.sh)"
    for tool in ("slurmctld", "slurmd", "munged", "sbatch", "squeue"):
        if shutil.which(tool) is None:
            return f"{tool} not installed (scripts/slurm_one_node.sh install)"
    if importlib.util.find_spec("snakemake_executor_plugin_slurm") is None:
        return "snakemake-executor-plugin-slurm not installed (pip install -e '.[test]')"
    return None


@pytest.fixture(scope="module")
def cluster():
    """A running one-node SLURM, stopped afterwards."""
    missing = _cluster_missing()
    if missing:
        pytest.skip(missing)
    started = subprocess.run(["bash", str(SCRIPT), "start"], capture_output=True, text=True)
    if started.returncode != 0:
        pytest.skip(f"the one-node SLURM did not start: {started.stderr.strip()[-500:]}")
    yield
    subprocess.run(["bash", str(SCRIPT), "stop"], capture_output=True, text=True)


@pytest.fixture(scope="module")
def slurm_project(cluster, tmp_path_factory):
    workdir = copy_project(tmp_path_factory.mktemp("slurm"), merged(shipped_config(), TINY))
    try:
        result = snakemake(
            workdir,
            "--profile",
            "profiles/slurm",
            # no accounting on the one-node cluster: squeue for the status, no account to guess
            "--slurm-status-command",
            "squeue",
            "--slurm-no-account",
            # jobs of seconds: the first status check after 5 s, not the executor's 40 s
            "--slurm-init-seconds-before-status-checks",
            "5",
            "sweep",
            timeout=LIMIT_S,
            cluster=True,
        )
    except subprocess.TimeoutExpired:
        subprocess.run(["scancel", "--user", "root"], capture_output=True)
        pytest.fail(f"the tiny sweep through SLURM did not finish in {LIMIT_S} s")
    if result.returncode != 0:
        subprocess.run(["scancel", "--user", "root"], capture_output=True)
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    return workdir, result.stdout + result.stderr


def test_every_job_of_the_sweep_ran_as_a_slurm_job(slurm_project):
    workdir, log = slurm_project
    submitted = re.findall(r"submitted with SLURM jobid (\d+)", log)
    rules_run = re.findall(r"^rule (\w+):", log, flags=re.MULTILINE)
    # every rule with a shell command is a SLURM job; only the target rule `sweep` is not
    assert len(submitted) == len(rules_run) > 0, (submitted, rules_run)
    assert set(rules_run) >= {"develop", "bend", "sweep_summary", "sweep_laws", "sweep_figure"}
    # each job id has its SLURM log, and SLURM itself knows the job as completed
    logs = {p.stem: p for p in (workdir / ".snakemake" / "slurm_logs").rglob("*.log")}
    assert set(submitted) <= set(logs), set(submitted) - set(logs)
    states = subprocess.run(
        ["squeue", "--states=all", "--noheader", "--format=%i %T", "--jobs", ",".join(submitted)],
        capture_output=True,
        text=True,
    ).stdout.split("\n")
    seen = dict(line.split() for line in states if line.strip())
    assert all(seen.get(job) == "COMPLETED" for job in submitted), seen


def test_the_sweep_through_slurm_equals_the_local_run(slurm_project, project):
    workdir, _ = slurm_project
    # bit for bit (timings and provenance left out); the local run built more (the study)
    report = compare_trees(workdir / "results", project / "results", figures=False)
    compared = {Path(f.path).parts[0] for f in report.files}
    assert compared >= {"conveying", "bend", "sweep"}, compared
    assert not report.only_in_a, report.only_in_a
    assert all(f.ok for f in report.files), [
        (f.path, f.error, [i for i in f.items if not i.ok][:3]) for f in report.files if not f.ok
    ]
