"""Style gates CI enforces: ruff on the code, the Snakemake linter and snakefmt on the workflow."""

import os
import subprocess
import sys
from pathlib import Path

from workflow_copies import NO_CLUSTER

ROOT = Path(__file__).resolve().parents[2]
BIN = Path(sys.executable).parent


def run(*command: str) -> subprocess.CompletedProcess:
    env = {**os.environ, "PATH": f"{NO_CLUSTER}:{os.environ['PATH']}"}
    return subprocess.run(command, cwd=ROOT, capture_output=True, text=True, env=env)


def test_ruff_clean():
    result = run(str(BIN / "ruff"), "check", "src", "tests", "docs")
    assert result.returncode == 0, result.stdout[-3000:]


def test_snakemake_lint_clean():
    result = run(str(BIN / "snakemake"), "--lint")
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    assert "Congratulations" in result.stdout + result.stderr


def test_snakefmt_clean():
    rules = sorted(str(p) for p in (ROOT / "workflow" / "rules").glob("*.smk"))
    result = run(str(BIN / "snakefmt"), "--check", "Snakefile", *rules)
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
