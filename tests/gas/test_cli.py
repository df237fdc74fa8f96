"""``attrition gas-benchmark`` writes a self-describing file with the study and the step cost, from
the ``gas`` settings (with ``gas.benchmark``) as the rule passes them."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import yaml

from attrition.cli import main
from attrition.io.netcdf import parameters, read_dataset

ROOT = Path(__file__).resolve().parents[2]


def test_gas_benchmark_verb_writes_its_dataset(tmp_path):
    gas = copy.deepcopy(yaml.safe_load((ROOT / "config" / "config.yaml").read_text())["gas"])
    gas["grid"]["axial_cells"] = 10
    gas["benchmark"]["poiseuille"]["cells_across"] = [6, 8]
    gas["benchmark"]["coupled"].update(particles=40, pipe_length=0.1, steps=3)
    out = tmp_path / "gas.nc"
    assert main(["gas-benchmark", "--settings", json.dumps({"gas": gas}), "--out", str(out)]) == 0
    ds = read_dataset(out)
    assert list(ds.cells_across.values) == [6, 8]
    assert abs(float(ds.pressure_gradient_error.sel(cells_across=8))) < 0.02
    assert float(ds.gas_seconds_per_step) > 0.0
    assert 7.0 < float(ds.terminal_velocity) < 7.5
    assert "order_pressure_gradient" in ds.attrs
    assert "Eq. 16" in ds.attrs["equations"]
    assert parameters(ds)["gas"]["benchmark"]["coupled"]["steps"] == 3


def test_gas_benchmark_verb_needs_the_benchmark_settings(tmp_path, capsys):
    gas = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())["gas"]
    del gas["benchmark"]
    argv = ["gas-benchmark", "--settings", json.dumps({"gas": gas}), "--out", str(tmp_path / "g")]
    assert main(argv) == 2
    assert "gas.benchmark" in capsys.readouterr().err
