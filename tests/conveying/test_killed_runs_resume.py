"""Issue 24: a development and a bend SIGKILLed at several points (during the steps, during a
checkpoint write, during the final write), then run again, end with files identical to an
unkilled run's (every variable bit for bit, every attribute but provenance and timings) and no
stray file (no checkpoint, temporary or .stale file left).

The small scene of the conveying tests (0.2 m pipe, 100 particles, with gas): a development of
0.03 s recorded and checkpointed every 0.01 s (three checkpoint writes, then the final write),
a bend of 0.01 s.
"""

import json
import signal
import subprocess
import sys
from pathlib import Path

import pytest
from conveying_scenes import small_config

from attrition.io.compare import compare_datasets
from attrition.io.netcdf import read_dataset

KILLED = Path(__file__).with_name("killed_run.py")


def config():
    settings = small_config(duration=0.03)
    settings["bend"].update(duration=0.01, record_interval=0.005, chunk_interval=1e-3)
    return json.dumps(settings)


def develop_argv(folder: Path) -> list[str]:
    return ["develop", "--settings", config(), "--restitution", "0.3", "--seed", "1",
            "--checkpoint", str(folder / ".developed.checkpoint.nc"),
            "--out", str(folder / "developed.nc")]  # fmt: skip


def bend_argv(folder: Path, developed: Path) -> list[str]:
    return ["bend", "--developed", str(developed), "--settings", config(),
            "--out", str(folder / "bend.nc")]  # fmt: skip


def run(argv, *, killed_at=None):
    """The verb in a fresh process, SIGKILLed at ``killed_at`` = (where, n), if given."""
    prefix = [str(KILLED), *map(str, killed_at)] if killed_at else ["-m", "attrition"]
    return subprocess.run([sys.executable, *prefix, *argv], capture_output=True, text=True)


def assert_same(a: Path, b: Path):
    differing = [item for item in compare_datasets(read_dataset(a), read_dataset(b)) if not item.ok]
    assert differing == []


@pytest.fixture(scope="module")
def unkilled(tmp_path_factory):
    folder = tmp_path_factory.mktemp("unkilled")
    assert run(develop_argv(folder)).returncode == 0
    assert run(bend_argv(folder, folder / "developed.nc")).returncode == 0
    return folder


@pytest.mark.parametrize(
    ("killed_at", "resumes"),
    [(("advance", 1), False), (("advance", 3), True), (("write", 1), False),
     (("write", 2), True), (("write", 4), True)],
    ids=["steps-before-any-checkpoint", "steps-after-two-checkpoints", "first-checkpoint-write",
         "second-checkpoint-write", "final-write"],
)  # fmt: skip
def test_a_killed_development_resumes_to_the_same_file(unkilled, tmp_path, killed_at, resumes):
    """Writes 1-3 are the checkpoints at 0.01, 0.02 and 0.03 s, write 4 the final file."""
    killed = run(develop_argv(tmp_path), killed_at=killed_at)
    assert killed.returncode == -signal.SIGKILL, killed.stderr[-2000:]
    assert not (tmp_path / "developed.nc").exists()
    again = run(develop_argv(tmp_path))
    assert again.returncode == 0, again.stderr[-2000:]
    assert ("resuming" in again.stderr) == resumes
    assert_same(tmp_path / "developed.nc", unkilled / "developed.nc")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["developed.nc"]


@pytest.mark.parametrize("killed_at", [("chunk", 4), ("write", 1)], ids=["steps", "final-write"])
def test_a_killed_bend_reruns_to_the_same_file(unkilled, tmp_path, killed_at):
    killed = run(bend_argv(tmp_path, unkilled / "developed.nc"), killed_at=killed_at)
    assert killed.returncode == -signal.SIGKILL, killed.stderr[-2000:]
    again = run(bend_argv(tmp_path, unkilled / "developed.nc"))
    assert again.returncode == 0, again.stderr[-2000:]
    assert_same(tmp_path / "bend.nc", unkilled / "bend.nc")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bend.nc"]
