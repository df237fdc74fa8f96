"""The `attrition` command line, as the Snakemake rules and a user call it."""

import subprocess
import sys

import pytest

from attrition import cli, model
from attrition.io.netcdf import parameters, read_dataset


def test_evaluate_prints_exact_values(capsys):
    assert cli.main(["evaluate", "0", "2.5", "--D", "0.01"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert float(lines[2].split()[1]) == model.attrited_fraction(2.5, 0.01)


def test_series_benchmark_writes_a_described_file(tmp_path):
    out = tmp_path / "bench.nc"
    arguments = ["series-benchmark", "--out", str(out), "--tau-min", "1e-8", "--tau-max", "10"]
    arguments += ["--n-error-points", "20", "--timing-array-size", "2000", "--naive-terms", "10"]
    arguments += ["--repeats", "1", "--max-timing-seconds", "1"]
    assert cli.main(arguments) == 0
    ds = read_dataset(out)
    assert list(ds.evaluator.values) == ["exact", "naive_10"]
    assert float(ds.max_relative_error.sel(evaluator="exact")) < 1e-14
    assert parameters(ds)["naive_terms"] == [10]


def test_plot_writes_a_png(tmp_path):
    data, figure = tmp_path / "limits.nc", tmp_path / "limits.png"
    assert (
        cli.main(["model-limits", "--out", str(data), "--tau-min", "1e-6", "--tau-max", "10"]) == 0
    )
    assert cli.main(["plot-model", "model-limits", str(data), "--out", str(figure)]) == 0
    assert figure.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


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
