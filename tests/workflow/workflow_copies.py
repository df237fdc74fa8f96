"""Copies of the project for the workflow tests: the shipped configuration shrunk by TINY (so
every stage added to the config runs in the tests too, at a size CI can afford), and Snakemake
run on a copy as a user runs it."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[2]

TINY = yaml.safe_load((ROOT / "config" / "tiny.yaml").read_text())
"""The shipped configuration's overlay to the tiny study (``config/tiny.yaml``, which a user
can also run: ``snakemake --cores 2 --configfile config/tiny.yaml``)."""


def merged(base: dict, override: dict) -> dict:
    out = dict(base)
    for key, value in override.items():
        out[key] = merged(base[key], value) if isinstance(value, dict) else value
    return out


NO_CLUSTER = ROOT / "tests" / "no_cluster"
"""A folder whose ``scontrol`` fails at once (see the script): first on the PATH of Snakemake runs
that use no cluster, which SLURM's installed tools would otherwise delay by about 9 s each."""


def snakemake(
    workdir: Path,
    *arguments: str,
    path: str = "",
    timeout: float | None = None,
    cluster: bool = False,
) -> subprocess.CompletedProcess:
    """`snakemake --cores 2 *arguments` in ``workdir``, as a user runs it (``path`` before the
    virtual environment's bin on PATH, and :data:`NO_CLUSTER` before both unless ``cluster``);
    killed after ``timeout`` s (subprocess.TimeoutExpired)."""
    executable = Path(sys.executable).with_name("snakemake")
    search = f"{path}{executable.parent}:/usr/bin:/bin"
    env = {"PATH": search if cluster else f"{NO_CLUSTER}:{search}", "HOME": str(workdir)}
    if "PYTHONPATH" in os.environ:  # the checkout under test, for the workflow's own imports
        env["PYTHONPATH"] = os.environ["PYTHONPATH"]
    return subprocess.run(
        [str(executable), "--cores", "2", *arguments],
        cwd=workdir,
        capture_output=True,
        text=True,
        env=env,
        timeout=timeout,
    )


BUILT = shutil.ignore_patterns("_generated", "_build", "__pycache__", ".ipynb_checkpoints")
"""What a copy of the project leaves out: what the docs build and Python made in it."""


def copy_project(workdir: Path, config: dict) -> Path:
    for folder in ("workflow", "profiles", "config", "data", "docs"):
        if (ROOT / folder).exists():
            shutil.copytree(ROOT / folder, workdir / folder, ignore=BUILT)
    shutil.copy(ROOT / "Snakefile", workdir / "Snakefile")
    (workdir / "config" / "config.yaml").write_text(yaml.safe_dump(config))
    return workdir


def shipped_config() -> dict:
    return yaml.safe_load((ROOT / "config" / "config.yaml").read_text())


def jobs(result: subprocess.CompletedProcess) -> dict[str, int]:
    """Jobs per rule of a `snakemake --dry-run` (without the target rule `all`)."""
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    text = result.stdout + result.stderr
    if "Nothing to be done" in text:
        return {}
    table = text[text.index("Job stats") :].split("\n\n")[0]
    counts = {}
    for line in table.splitlines()[3:]:
        rule, _, count = line.rpartition(" ")
        if rule.strip() not in ("all", "total", ""):
            counts[rule.strip()] = int(count)
    return counts
