"""`attrition inspect`: one screen per result file, with the headline numbers of its kind."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from attrition import cli
from attrition.io.inspect import kind, summary
from attrition.io.netcdf import text_variable, variable, write_dataset


def inspect(capsys, path) -> tuple[int, str, str]:
    code = cli.main(["inspect", str(path)])
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def written(tmp_path, name: str, ds: xr.Dataset, **kwargs) -> object:
    path = tmp_path / name
    write_dataset(ds, path, title=f"test {name}", config={"key": 1}, **kwargs)
    return path


def check_provenance(out: str, path) -> None:
    assert out.splitlines()[:2] == [f"file: {path}", f"title: test {path.name}"]
    assert "  source: attrition " in out
    assert "  git commit: " in out
    assert "  config sha256: " in out and "unknown" not in out.split("config sha256: ")[1][:64]
    created = out.split("  created: ")[1].split("\n")[0]
    assert created[:2] == "20" and "T" in created  # ISO time, from history
    assert "  complete: true" in out
    assert all(len(line) <= 100 for line in out.splitlines()[1:])


def bend_fits() -> xr.Dataset:
    e = np.array([0.3, 0.6])
    return xr.Dataset(
        {
            "D_rise_mean": variable("restitution", [2.5e-3, 1.25e-3], "s-1", "mean of D_rise"),
            "D_rise_seed_std": variable("restitution", [1e-4, 2e-4], "s-1", "std of D_rise"),
            "D_rise_mean_over_paper": variable("restitution", [1.5, 0.75], "1", "mean / paper"),
            "seeds": variable("restitution", [3, 3], "1", "seeds run"),
            "D": variable("run", np.ones(6), "s-1", "D of the whole run " + "x" * 120),
        },
        coords={"restitution": variable("restitution", e, "1", "coefficient of restitution")},
        attrs={"headline_D": "D_rise: Eq. 3 over the rise"},
    )


def test_bend_fits_give_the_headline_D_per_restitution(tmp_path, capsys):
    path = written(tmp_path, "bend.nc", bend_fits(), equations=["Eq. 3"])
    code, out, _ = inspect(capsys, path)
    assert code == 0
    check_provenance(out, path)
    assert "  equations: Eq. 3" in out
    assert "kind: bend fits" in out
    assert "dimensions: restitution=2, run=6" in out
    assert "  D_rise_mean(restitution) [s-1] mean of D_rise" in out
    assert "  D(run) [s-1] D of the whole run xxx" in out  # cut to 100 with "..."
    assert "  e = 0.3: D_rise = 0.0025 +- 0.0001 s-1; / paper = 1.5; seeds 3" in out
    assert "  e = 0.6: D_rise = 0.00125 +- 0.0002 s-1; / paper = 0.75; seeds 3" in out


def test_literature_fits_give_D_per_dataset(tmp_path, capsys):
    value = np.array([[[2e-3, np.nan]], [[4e-3, np.nan]]])  # dataset x model x parameter
    ds = xr.Dataset(
        {
            "value": variable(("dataset", "model", "parameter"), value, "1", "best-fit value"),
            "stderr": variable(("dataset", "model", "parameter"), value / 10, "1", "stderr"),
            "D_fitted_over_reported": variable("dataset", [1.0, 0.9], "1", "fitted / reported"),
        },
        coords={
            "dataset": text_variable("dataset", ["gwyn_1969", "paper_fig2"], "series id"),
            "model": text_variable("model", ["diffusion"], "fitted model"),
            "parameter": text_variable("parameter", ["D", "w_inf"], "model parameter"),
        },
    )
    path = written(tmp_path, "literature.nc", ds)
    code, out, _ = inspect(capsys, path)
    assert code == 0
    check_provenance(out, path)
    assert "  equations: (none)" in out
    assert "  D_fitted_over_reported(dataset) [1] fitted / reported" in out
    assert "  dataset(dataset) series id" in out  # text: no units
    assert "  gwyn_1969: D = 0.002 +- 0.0002 s-1; / reported = 1" in out
    assert "  paper_fig2: D = 0.004 +- 0.0004 s-1; / reported = 0.9" in out


def sweep_summary() -> xr.Dataset:
    dims = ("velocity", "restitution", "seed")
    has_run = np.array([1, 1, 1, 0], np.int8).reshape(2, 2, 1)
    attrites = np.array([1, 0, 1, 0], np.int8).reshape(2, 2, 1)

    def flag(values, meaning):
        return variable(dims, values, "1", meaning, flag_values=[0, 1], flag_meanings="no yes")

    D = np.array([1e-3, np.nan, 2e-3, np.nan]).reshape(2, 2, 1)
    return xr.Dataset(
        {
            "has_run": flag(has_run, "a run exists"),
            "attrites": flag(attrites, "W' above zero"),
            "D_rise": variable(dims, D, "s-1", "D_rise"),
        },
        coords={
            "velocity": variable("velocity", [20.0, 25.0], "m s-1", "superficial gas velocity U"),
            "restitution": variable("restitution", [0.3, 0.6], "1", "restitution"),
            "seed": variable("seed", [1], "1", "seed"),
        },
        attrs={"headline_D": "D_rise: the rise"},
    )


def test_sweep_summary_counts_its_runs_and_flags(tmp_path, capsys):
    path = written(tmp_path, "summary.nc", sweep_summary())
    code, out, _ = inspect(capsys, path)
    assert code == 0
    check_provenance(out, path)
    assert "kind: sweep summary" in out
    assert "  velocity(velocity) [m s-1] superficial gas velocity U" in out
    assert "  runs: 3 of 4 grid points" in out
    assert "  flags (runs with 1): attrites 2" in out
    assert "  D_rise finite at 2 runs" in out


def test_sweep_laws_give_best_velocity_scatter_and_explained_variance(tmp_path, capsys):
    ds = xr.Dataset(
        {
            "seed_scatter_log10": variable((), 0.125, "1", "pooled std of log10 D"),
            "best_velocity": variable("estimate", [22.5, 30.0], "m s-1", "best U"),
            "variance_explained": variable("candidate", [0.8, 0.25], "1", "R^2"),
        },
        coords={
            "estimate": text_variable("estimate", ["D_rise", "D_rise_fines"], "the D"),
            "candidate": text_variable("candidate", ["granular_temperature", "velocity"], "x"),
        },
    )
    path = written(tmp_path, "laws.nc", ds)
    code, out, _ = inspect(capsys, path)
    assert code == 0
    check_provenance(out, path)
    assert "  seed_scatter_log10() [1] pooled std of log10 D" in out
    assert "  seed scatter of log10 D: 0.125" in out
    assert "  best velocity (D_rise): 22.5 m s-1" in out
    assert "  best velocity (D_rise_fines): 30 m s-1" in out
    assert "    granular_temperature: 0.8" in out
    assert "    velocity: 0.25" in out


def test_a_benchmark_gives_its_timings_and_errors(tmp_path, capsys):
    ds = xr.Dataset(
        {
            "throughput": variable("threads", [1.5e6, 2.75e6], "s-1", "particle-steps per second"),
            "cost_gas": variable((), 0.004, "s", "seconds per gas step"),
            "profile_l2_error": variable("cells", np.linspace(1, 0.01, 20), "1", "L2 error"),
            "other": variable((), 7.0, "1", "not a headline"),
        },
        coords={"threads": variable("threads", [1, 2], "1", "threads")},
    )
    path = written(tmp_path, "dem_benchmark.nc", ds)
    code, out, _ = inspect(capsys, path)
    assert code == 0
    check_provenance(out, path)
    assert "kind: benchmark" in out
    assert "  throughput s-1: threads=1: 1500000; threads=2: 2750000" in out
    assert "  cost_gas = 0.004 s" in out
    assert "  profile_l2_error: 20 values, 0.01 .. 1" in out
    assert "other =" not in out


def test_any_other_file_gives_its_0d_variables(tmp_path, capsys):
    ds = xr.Dataset(
        {
            "final_fraction": variable((), 0.375, "1", "W' at the end"),
            "curve": variable("time", np.zeros(4), "1", "W'"),
        },
        coords={"time": variable("time", np.arange(4.0), "s", "time")},
    )
    path = written(tmp_path, "model.nc", ds)
    code, out, _ = inspect(capsys, path)
    assert code == 0
    check_provenance(out, path)
    assert "kind: result" in out
    assert "  time(time) [s] time" in out
    assert "  final_fraction = 0.375" in out
    assert "curve =" not in out


def test_the_kind_follows_the_variables():
    assert kind(bend_fits()) == "bend fits"
    assert kind(sweep_summary()) == "sweep summary"
    assert kind(xr.Dataset()) == "result"
    assert "(no 0-d variables)" in summary(xr.Dataset(), width=40)


@pytest.mark.parametrize("content", [None, b"not a netCDF file\n"])
def test_a_missing_or_foreign_file_is_an_error_that_names_it(tmp_path, capsys, content):
    path = tmp_path / "broken.nc"
    if content is not None:
        path.write_bytes(content)
    code, out, err = inspect(capsys, path)
    assert code == 2 and not out
    assert str(path) in err
    assert ("no such result file" if content is None else "not a netCDF result file") in err


# --- the D tables of the report (`attrition report-table`) -------------------------------------


BEND_COLUMNS = [
    "restitution",
    "D_rise mean (s-1)",
    "D_rise seed std (s-1)",
    "D_rise / paper",
    "seeds",
]


@pytest.mark.parametrize(
    ("make", "expected"),
    [
        (bend_fits, BEND_COLUMNS),
        (sweep_summary, ["velocity", "restitution", "seed", "has_run", "attrites", "D_rise (s-1)"]),
    ],
)
def test_the_report_table_of_a_fits_or_sweep_file(tmp_path, make, expected):
    import pandas as pd

    path = written(tmp_path, "in.nc", make())
    for suffix in (".csv", ".html"):
        out = tmp_path / f"table{suffix}"
        assert cli.main(["report-table", str(path), "--out", str(out), "--title", "T"]) == 0
    table = pd.read_csv(tmp_path / "table.csv")
    assert list(table.columns) == expected
    assert len(table) == (2 if make is bend_fits else 4)
    page = (tmp_path / "table.html").read_text()
    assert "<h3>T</h3>" in page and f"<code>{path}</code>" in page and "<table" in page


def test_a_file_without_a_D_table_is_refused(tmp_path, capsys):
    path = written(tmp_path, "model.nc", xr.Dataset({"x": variable((), 1.0, "1", "x")}))
    assert cli.main(["report-table", str(path), "--out", str(tmp_path / "t.html")]) == 2
    assert "no D table" in capsys.readouterr().err
