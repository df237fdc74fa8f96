"""``attrition develop`` and ``attrition coupled-benchmark`` take exactly the sections the rules
pass (``--settings`` JSON) and write self-describing files; ``develop`` removes its checkpoint
once the result is written."""

import json

import pytest

from attrition.cli import main
from attrition.io.netcdf import parameters, read_dataset


def _sections(config, part):
    gas = {k: v for k, v in config["gas"].items() if k != "benchmark"}
    return json.dumps(
        {
            "dem": {"scene": config["dem"]["scene"]},
            "gas": gas,
            "conveying": {part: config["conveying"][part]},
        }
    )


def test_develop_verb_writes_its_result_and_deletes_the_checkpoint(config, tmp_path):
    config["conveying"]["development"].update(duration=0.02, checkpoint_interval=0.01)
    out, checkpoint = tmp_path / "developed.nc", tmp_path / ".developed.checkpoint.nc"
    argv = ["develop", "--settings", _sections(config, "development"), "--restitution", "0.3",
            "--seed", "4", "--checkpoint", str(checkpoint), "--out", str(out)]  # fmt: skip
    assert main(argv) == 0
    assert not checkpoint.exists()
    ds = read_dataset(out)
    assert float(ds.time[-1]) == pytest.approx(0.02) and ds.attrs["restitution"] == 0.3
    recorded = parameters(ds)
    assert recorded["dem"]["scene"]["n_particles"] == 100 and "benchmark" not in recorded["gas"]


def test_develop_verb_refuses_settings_without_its_sections(config, tmp_path, capsys):
    settings = json.dumps({"dem": {"scene": config["dem"]["scene"]}})
    argv = ["develop", "--settings", settings, "--restitution", "0.3", "--seed", "1",
            "--out", str(tmp_path / "x.nc")]  # fmt: skip
    assert main(argv) == 2
    assert "gas" in capsys.readouterr().err


def test_coupled_benchmark_verb(config, tmp_path):
    config["conveying"]["benchmark"].update(
        cost_duration=0.001, error_duration=0.001, threads=[1], grids=[[8, 10], [6, 10]],
        intervals=[50, 25],
    )  # fmt: skip
    out = tmp_path / "coupled.nc"
    assert main(["coupled-benchmark", "--settings", _sections(config, "benchmark"),
                 "--out", str(out)]) == 0  # fmt: skip
    ds = read_dataset(out)
    assert list(ds.cells_across.values) == [8, 6, 8]
    assert list(ds.coupling_interval.values) == [50, 50, 25]
    assert float(ds.slip_velocity_error[0]) == 0.0
    assert float(ds.cost_total[0]) > 0.0
