"""The `attrition` command line, as the Snakemake rules and a user call it."""

import json
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from attrition import cli, model
from attrition.io.netcdf import parameters, read_dataset

ROOT = Path(__file__).resolve().parents[2]


def test_evaluate_prints_exact_values(capsys):
    assert cli.main(["evaluate", "0", "2.5", "--D", "0.01"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert float(lines[2].split()[1]) == model.attrited_fraction(2.5, 0.01)


def settings(**model) -> str:
    """The --settings JSON a rule passes: only the model section the verb depends on."""
    return json.dumps({"model": model}, sort_keys=True)


def test_series_benchmark_writes_a_described_file(tmp_path):
    out = tmp_path / "bench.nc"
    bench = {
        "tau_min": 1e-8,
        "tau_max": 10.0,
        "n_error_points": 20,
        "timing_array_size": 2000,
        "naive_terms": [10],
        "repeats": 1,
        "max_timing_seconds": 1.0,
    }
    arguments = ["series-benchmark", "--settings", settings(series_benchmark=bench)]
    assert cli.main([*arguments, "--out", str(out)]) == 0
    ds = read_dataset(out)
    assert list(ds.evaluator.values) == ["exact", "naive_10"]
    assert float(ds.max_relative_error.sel(evaluator="exact")) < 1e-14
    assert parameters(ds) == {"model": {"series_benchmark": bench}}


def test_plot_writes_a_png(tmp_path, drawn_png):
    data, figure = tmp_path / "limits.nc", tmp_path / "limits.png"
    limits = settings(model_limits={"tau_min": 1e-6, "tau_max": 10.0})
    assert cli.main(["model-limits", "--settings", limits, "--out", str(data)]) == 0
    assert float(read_dataset(data).tau[-1]) == pytest.approx(10.0)
    assert cli.main(["plot-model", "model-limits", str(data), "--out", str(figure)]) == 0
    from attrition.figures.model import model_limits_figure

    width, height = model_limits_figure(read_dataset(data)).get_size_inches()
    drawn_png(figure, width_in=width, height_in=height, dpi=150)


def test_a_verb_reads_the_config_file_when_given_no_settings(tmp_path):
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    config["model"]["model_limits"]["tau_max"] = 3.0
    path = tmp_path / "config.yaml"
    path.write_text(yaml.safe_dump(config))
    out = tmp_path / "limits.nc"
    assert cli.main(["model-limits", "--config", str(path), "--out", str(out)]) == 0
    assert float(read_dataset(out).tau[-1]) == pytest.approx(3.0)


def test_settings_without_the_section_are_a_clean_error(tmp_path, capsys):
    other = settings(model_limits={"tau_min": 1e-6, "tau_max": 10.0})
    out = str(tmp_path / "x.nc")
    assert cli.main(["pde-verification", "--settings", other, "--out", out]) == 2
    assert "model.pde_verification" in capsys.readouterr().err


def test_bad_input_is_a_clean_error_not_a_traceback():
    result = subprocess.run(
        [sys.executable, "-m", "attrition.cli", "evaluate", "1", "--D", "-1"],
        capture_output=True,
        text=True,
    )
    assert result.returncode == 2
    assert "D must be >= 0" in result.stderr
    assert "Traceback" not in result.stderr


@pytest.mark.parametrize("verb", ["series-benchmark", "pde-verification", "model-limits"])
def test_every_verb_has_help(verb):
    with pytest.raises(SystemExit) as exit_:
        cli.main([verb, "--help"])
    assert exit_.value.code == 0
