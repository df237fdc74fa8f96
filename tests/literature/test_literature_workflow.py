"""The literature rules: a digitised CSV dropped into data/ reruns only what depends on it."""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from attrition.model import attrited_fraction

ROOT = Path(__file__).resolve().parents[2]
BIN = Path(sys.executable).parent
NO_CLUSTER = ROOT / "tests" / "no_cluster"  # an scontrol that fails at once (see the script)
TARGETS = [
    "results/fits/literature.nc",
    "results/figures/fig1.png",
    "results/figures/fig2.png",
    "results/figures/gwyn_comparison.png",
]


def dry_run(workdir: Path) -> dict[str, int]:
    """Jobs per rule that `snakemake -n` would run for the literature targets."""
    env = {**os.environ, "PATH": os.pathsep.join((str(NO_CLUSTER), str(BIN), os.environ["PATH"]))}
    result = subprocess.run(
        [str(BIN / "snakemake"), "-n", "--cores", "1", *TARGETS],
        cwd=workdir,
        capture_output=True,
        text=True,
        env=env,
    )
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    text = result.stdout + result.stderr
    if "Nothing to be done" in text:
        return {}
    table = text[text.index("Job stats") :]
    return {
        rule: int(count)
        for rule, count in re.findall(r"^(\w+)\s+(\d+)$", table, flags=re.MULTILINE)
        if rule != "total"
    }


@pytest.fixture
def workflow_copy(tmp_path):
    """The workflow, config and literature records in a scratch folder, all results up to date."""
    for name in ("workflow", "profiles", "config"):
        shutil.copytree(ROOT / name, tmp_path / name)
    shutil.copy(ROOT / "Snakefile", tmp_path / "Snakefile")
    shutil.copytree(
        ROOT / "data" / "literature",
        tmp_path / "data" / "literature",
        ignore=shutil.ignore_patterns("*.csv"),
    )
    series = yaml.safe_load((tmp_path / "config" / "config.yaml").read_text())["literature"][
        "series"
    ]
    stamp = 1_000_000_000
    for group in (
        [f"results/literature/{s}.nc" for s in series],
        ["results/fits/literature.nc"],
        TARGETS[1:],
    ):
        stamp += 100
        for name in group:
            path = tmp_path / name
            path.parent.mkdir(parents=True, exist_ok=True)
            path.touch()
            os.utime(path, (stamp, stamp))
    for record in (tmp_path / "data" / "literature").iterdir():
        os.utime(record, (stamp - 1000, stamp - 1000))
    return tmp_path


def test_new_csv_reruns_its_series_the_fit_and_the_figures_only(workflow_copy):
    assert dry_run(workflow_copy) == {}
    csv = workflow_copy / "data" / "literature" / "silica_shear_50kpa.csv"
    csv.write_text("time,attrited_fraction\n0,0\n60,0.05\n120,0.08\n")
    assert dry_run(workflow_copy) == {
        "literature_digitise": 1,
        "literature_fit": 1,
        "literature_fig1": 1,
        "literature_fig2": 1,
        "literature_gwyn_comparison": 1,
    }


def test_record_naming_an_image_digitises_it_first(workflow_copy):
    """A record with `image:` makes its points CSV and diagnostic from the image
    (literature_digitise_image), and that CSV, not a hand-made one, feeds literature_digitise."""
    folder = workflow_copy / "data" / "literature"
    (folder / "silica_shear_50kpa.png").write_bytes(b"\x89PNG\r\n\x1a\n")  # not read by -n
    record = yaml.safe_load((folder / "silica_shear_50kpa.yaml").read_text())
    record["image"] = {
        "file": "silica_shear_50kpa.png",
        "crop": [80, 60, 700, 540],
        "calibration": {
            "time": {"scale": "linear", "points": [[80, 0], [700, 300]]},
            "fraction": {"scale": "linear", "points": [[540, 0], [60, 0.5]]},
        },
        "markers": {"colour": "#1f77b4", "tolerance": 100},
    }
    (folder / "silica_shear_50kpa.yaml").write_text(yaml.safe_dump(record, sort_keys=False))
    assert dry_run(workflow_copy) == {
        "literature_digitise_image": 1,
        "literature_digitise": 1,
        "literature_fit": 1,
        "literature_fig1": 1,
        "literature_fig2": 1,
        "literature_gwyn_comparison": 1,
    }


def test_a_dropped_figure_is_digitised_fitted_and_drawn_as_data(tmp_path):
    """The issue's user: a source figure and its calibration dropped into data/literature/ (here
    a figure rendered for the test from points on Eq. 3 at a known D, never shipped), and the
    real `snakemake` digitises it, fits it and draws it as data."""
    from test_image import COLOUR, D_TRUE, TOLERANCE, render, true_points

    from attrition.io.netcdf import read_dataset

    for name in ("workflow", "profiles", "config"):
        shutil.copytree(ROOT / name, tmp_path / name)
    shutil.copy(ROOT / "Snakefile", tmp_path / "Snakefile")
    folder = tmp_path / "data" / "literature"
    shutil.copytree(ROOT / "data" / "literature", folder, ignore=shutil.ignore_patterns("*.csv"))
    t, _ = true_points(log=False)
    crop, calibration, _ = render(
        folder / "silica_shear_50kpa.png", t, np.asarray(attrited_fraction(t, D_TRUE)),
        log=False, marker="o", size=8,
    )  # fmt: skip
    record = yaml.safe_load((folder / "silica_shear_50kpa.yaml").read_text())
    record["image"] = json.loads(json.dumps({
        "file": "silica_shear_50kpa.png", "crop": crop, "calibration": calibration,
        "markers": {"colour": COLOUR, "tolerance": TOLERANCE},
    }, default=float))  # fmt: skip
    (folder / "silica_shear_50kpa.yaml").write_text(yaml.safe_dump(record, sort_keys=False))
    env = {**os.environ, "PATH": os.pathsep.join((str(NO_CLUSTER), str(BIN), os.environ["PATH"]))}
    result = subprocess.run(
        [str(BIN / "snakemake"), "--cores", "2", *TARGETS],
        cwd=tmp_path, capture_output=True, text=True, env=env,
    )  # fmt: skip
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    series = read_dataset(tmp_path / "results/literature/silica_shear_50kpa.nc")
    assert series.attrs["kind"] == "digitised"
    fits = read_dataset(tmp_path / "results/fits/literature.nc").sel(dataset="silica_shear_50kpa")
    assert str(fits.kind.values) == "digitised"
    assert int(fits.n_points) == t.size  # every marker found, none invented
    D = float(fits.value.sel(model="diffusion", parameter="D"))
    assert abs(D / D_TRUE - 1) < 0.01
    assert (tmp_path / "results/figures/digitised_silica_shear_50kpa.png").is_file()
    assert (tmp_path / "results/figures/fig1.png").is_file()
