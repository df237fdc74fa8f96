"""`attrition inspect`: one screen per result file, with the headline numbers of its kind."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from attrition import cli
from attrition.io.inspect import LINES, NOT_DATA, REPORTED_CURVE, kind, shorten, summary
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
    assert "  throughput [s-1]: threads=1: 1500000; threads=2: 2750000" in out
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


# --- headline first, one screen, --all ----------------------------------------------------------


def literature_fits(kinds=None, n_datasets: int = 2) -> xr.Dataset:
    """A literature fits file (dataset x model x parameter); ``kinds``: each series' kind."""
    ids = ["gwyn_1969", "paper_fig2", *(f"soda_glass_fluidized_{i}umf" for i in range(3, 99))]
    ids = ids[:n_datasets]
    D = np.linspace(2e-3, 4e-3, n_datasets)
    value = np.stack([D, np.full(n_datasets, np.nan)], axis=-1)[:, None, :]
    coords = {
        "dataset": text_variable("dataset", ids, "series id"),
        "model": text_variable("model", ["diffusion"], "fitted model"),
        "parameter": text_variable("parameter", ["D", "w_inf"], "model parameter"),
    }
    if kinds is not None:
        long_name = "digitised points, or the paper's reported curve (not measured)"
        coords["kind"] = text_variable("dataset", np.array(kinds, dtype=object), long_name)
    ratio = np.linspace(1.0, 0.9, n_datasets)
    return xr.Dataset(
        {
            "value": variable(("dataset", "model", "parameter"), value, "1", "best-fit value"),
            "stderr": variable(("dataset", "model", "parameter"), value / 10, "1", "stderr"),
            "D_fitted_over_reported": variable("dataset", ratio, "1", "fitted / reported"),
        },
        coords=coords,
    )


def with_many_variables(ds: xr.Dataset, dim: str, n: int) -> xr.Dataset:
    """``ds`` with ``n`` more variables along ``dim`` (a dimension it has)."""
    extra = {
        f"extra_{i:02d}": variable(dim, np.arange(ds.sizes[dim]) + i, "1", f"extra variable {i}")
        for i in range(n)
    }
    return ds.assign(extra)


def dem_throughput() -> xr.Dataset:
    """A DEM throughput file as the pipeline's benchmark writes it (its names and units)."""
    from attrition.dem import benchmark

    results = {
        n: {
            "developed": {name: 1.0 + n / 1e3 for name in benchmark._PER_N},
            "windows": {
                t: {name: 3.25e7 * t + n + 0.25 for name in benchmark._PER_N_THREADS}
                for t in (1, 2)
            },
        }
        for n in (1000, 10000, 100000)
    }
    return benchmark.throughput_dataset(results)


def conveying_like() -> xr.Dataset:
    """A developed-state-like result: many dimensions and variables, no 0-d headline."""
    dims = [f"gas_axis_{i}" for i in range(14)]
    data = {
        f"field_{i:02d}": variable(
            dims[i % 14], np.zeros(3 + i % 14 % 5), "m s-1", f"field {i} " * 8
        )
        for i in range(50)
    }
    return xr.Dataset(data)


EQUATIONS = [f"Eq. {k} (a long description of equation {k}, with its terms)" for k in range(1, 9)]

SCREEN_FILES = {
    "bend fits": lambda: with_many_variables(bend_fits(), "run", 90),
    "literature fits": lambda: with_many_variables(
        literature_fits(["reported_curve"] * 11, n_datasets=11), "dataset", 40
    ),
    "sweep summary": lambda: with_many_variables(sweep_summary(), "velocity", 60),
    "benchmark": dem_throughput,
    "result": conveying_like,
}


def lines_of(capsys, *argv) -> tuple[int, list[str]]:
    code = cli.main(["inspect", *map(str, argv)])
    return code, capsys.readouterr().out.splitlines()


@pytest.mark.parametrize("what", list(SCREEN_FILES))
def test_the_headline_comes_first_and_the_summary_fits_one_screen(tmp_path, capsys, what):
    ds = SCREEN_FILES[what]()
    path = written(tmp_path, "big.nc", ds, equations=EQUATIONS)
    code, lines = lines_of(capsys, path)
    assert code == 0
    assert len(lines) <= LINES
    assert lines[:4] == [f"file: {path}", f"title: test {path.name}", f"kind: {what}",
                         f"headline ({what}):"]  # fmt: skip
    at = {key: lines.index(key) for key in ("provenance:", "  complete: true")}
    assert 4 < at["provenance:"] < at["  complete: true"]
    assert lines[at["provenance:"] - 1].startswith("  ")  # the headline just before it
    variables = [str(n) for n in (*ds.coords, *ds.data_vars)]
    header = next(i for i, line in enumerate(lines) if line.startswith("variables ("))
    listed = [line for line in lines[header + 1 :] if "(" in line and "..." not in line[:6]]
    more = lines[-1]
    assert (
        more == f"  ... {len(variables) - len(listed)} more variables not listed (--all shows them)"
    )
    assert f"; {len(listed)} listed):" in lines[header]
    assert (
        len(listed) >= 5
        and [line.split("(")[0].strip() for line in listed] == variables[: len(listed)]
    )
    assert "  equations: Eq. 1 (a long" in "\n".join(
        lines
    ) and "more; --all shows them)" in more + ("\n".join(lines))

    code, every = lines_of(capsys, path, "--all")
    assert code == 0 and len(every) > LINES
    assert not any("--all shows them" in line for line in every)
    shown = {line.split("(")[0].strip() for line in every if line.startswith("  ")}
    assert set(variables) <= shown
    assert all(f"Eq. {k} (a long description" in "\n".join(every) for k in range(1, 9))
    assert all(len(line) <= 100 for line in every[1:])


def test_the_pipeline_s_bend_fits_file_fits_one_screen_with_its_headline_first(tmp_path, capsys):
    ds = with_many_variables(bend_fits(), "run", 100)
    code, lines = lines_of(capsys, written(tmp_path, "bend.nc", ds, equations=EQUATIONS))
    assert code == 0 and len(lines) <= LINES
    assert lines[4:7] == [
        "  D_rise per restitution (seed mean +- seed std; / paper's D):",
        "    e = 0.3: D_rise = 0.0025 +- 0.0001 s-1; / paper = 1.5; seeds 3",
        "    e = 0.6: D_rise = 0.00125 +- 0.0002 s-1; / paper = 0.75; seeds 3",
    ]
    assert lines[7] == "provenance:"


def test_a_headline_too_long_for_the_screen_is_capped_too(tmp_path, capsys):
    ds = literature_fits(["digitised"] * 60, n_datasets=60)
    code, lines = lines_of(capsys, written(tmp_path, "many.nc", ds))
    assert code == 0 and len(lines) <= LINES
    capped = [line for line in lines if "more headline rows (--all shows them)" in line]
    assert len(capped) == 1
    shown = sum(line.startswith("    soda_glass") for line in lines)
    assert capped[0] == f"  ... {58 - shown} more headline rows (--all shows them)"
    listed = lines[lines.index(next(x for x in lines if x.startswith("variables ("))) + 1 :]
    assert len([x for x in listed if "(" in x and not x.startswith("  ...")]) >= 5
    code, every = lines_of(capsys, tmp_path / "many.nc", "--all")
    assert sum(line.startswith("    soda_glass") for line in every) == 58


# --- reported curves ------------------------------------------------------------------------


def test_a_fit_of_a_reported_curve_says_it_is_not_data(tmp_path, capsys):
    ds = literature_fits(["digitised", "reported_curve", "user_data"], n_datasets=3)
    path = written(tmp_path, "literature.nc", ds)
    code, out, _ = inspect(capsys, path)
    assert code == 0
    rows = {line.split(":")[0].strip(): line for line in out.splitlines() if ": D = " in line}
    assert rows["gwyn_1969"] == "    gwyn_1969: D = 0.002 +- 0.0002 s-1; / reported = 1"
    assert rows["paper_fig2"] == (
        "    paper_fig2: D = 0.003 +- 0.0003 s-1; / reported = 0.95; reported curve, not data"
    )
    assert NOT_DATA not in rows["soda_glass_fluidized_3umf"]  # user data: measured
    headline_part = out.split("provenance:")[0]
    assert headline_part.count(NOT_DATA) == 2  # the row, and the note that says what it means
    assert f"    {NOT_DATA}: a re-fit of the paper's own Eq. 3 curve" in headline_part


def test_measured_fits_and_unmarked_files_say_nothing_of_reported_curves(tmp_path, capsys):
    for name, kinds in [("measured.nc", ["digitised", "user_data"]), ("unmarked.nc", None)]:
        code, out, _ = inspect(capsys, written(tmp_path, name, literature_fits(kinds)))
        assert code == 0 and "reported curve" not in out.split("provenance:")[0]


def test_the_reported_curve_marker_is_the_literature_package_s():
    from attrition.literature.digitise import KIND_REPORTED

    assert KIND_REPORTED == REPORTED_CURVE


@pytest.mark.parametrize(
    ("series_kind", "marked"), [("reported_curve", True), ("digitised", False)]
)
def test_a_literature_series_file_says_its_kind(tmp_path, capsys, series_kind, marked):
    ds = xr.Dataset(
        {"attrited_fraction": variable("point", [0.0, 0.1], "1", "W'")},
        attrs={"series_id": "silica_shear_25kpa", "kind": series_kind},
    )
    code, out, _ = inspect(capsys, written(tmp_path, "series.nc", ds))
    assert code == 0
    row = f"  series silica_shear_25kpa: kind {series_kind}"
    assert (row + f"; {NOT_DATA}" if marked else row) in out.splitlines()
    assert (NOT_DATA in out) is marked


# --- benchmarks: rates, timings, errors -----------------------------------------------------


def test_the_dem_throughput_headline_gives_the_particle_steps_per_second(tmp_path, capsys):
    ds = dem_throughput()
    assert ds.loop_rate.attrs["units"] == "1/s"
    path = written(tmp_path, "dem_throughput.nc", ds)
    code, out, _ = inspect(capsys, path)
    assert code == 0 and "kind: benchmark" in out
    head = out.split("provenance:")[0]
    assert "  loop_rate [1/s], threads = 1 | 2: n_particles=1000: 3.25e+07 | 6.5e+07;" in head
    for n in (1000, 10000, 100000):
        rates = " | ".join(f"{3.25e7 * t + n + 0.25:.4g}" for t in (1, 2))
        assert f"n_particles={n}: {rates}" in head
    assert "  development_rate [1/s]: n_particles=1000: 2;" in head
    assert "  thread_speedup, threads = 1 | 2:" in head
    assert "  cost_per_particle_step [s], threads = 1 | 2:" in head
    assert head.index("loop_rate") < head.index("cost_per_particle_step")  # rates first
    assert kind(ds[["loop_rate"]]) == "benchmark"


@pytest.mark.parametrize(
    ("timings", "expected"),
    [
        (  # the gas benchmark
            {"seconds_per_step": ("cells", [1e-3, 2e-3]), "gas_seconds_per_step": ((), 0.0025)},
            [
                "seconds_per_step [s]: cells=0: 0.001; cells=1: 0.002",
                "gas_seconds_per_step = 0.0025 s",
            ],
        ),
        (  # the series evaluators
            {"seconds_per_element": ("cells", [5e-8, 1.75e-7])},
            ["seconds_per_element [s]: cells=0: 5e-08; cells=1: 1.75e-07"],
        ),
        ({"run_time": ("cells", [0.5, 1.5])}, ["run_time [s]: cells=0: 0.5; cells=1: 1.5"]),
    ],
)
def test_a_benchmark_s_timings_are_in_its_headline(tmp_path, capsys, timings, expected):
    data = {name: variable(dims, values, "s", "time") for name, (dims, values) in timings.items()}
    data["max_error"] = variable("cells", [0.25, 0.125], "1", "error")
    code, out, _ = inspect(capsys, written(tmp_path, "bench.nc", xr.Dataset(data)))
    head = out.split("provenance:")[0]
    assert code == 0 and "kind: benchmark" in head
    assert all(f"  {line}" in head.splitlines() for line in expected)
    assert "  max_error: cells=0: 0.25; cells=1: 0.125" in head


# --- numbers are never cut ------------------------------------------------------------------

LONG = (
    "the seed mean over 12345 runs of the 0.95 confidence bound of Eq. 3's D_rise at "
    "restitution 0.875, from the window up to rise_fraction 0.9 " * 2
).strip()


def long_and_many() -> xr.Dataset:
    """Long names holding numbers, and many values with long labels."""
    e = np.array([0.123456, 0.654321, 0.987654])
    return xr.Dataset(
        {
            "D_rise_mean": variable("restitution", [2.5e-3, 1.25e-3, 7.5e-4], "s-1", LONG),
            "D_rise_seed_std": variable("restitution", [1e-4, 2e-4, 3e-4], "s-1", LONG),
            "D_rise_mean_over_paper": variable("restitution", [1.5, 0.75, 123456.5], "1", LONG),
            "seeds": variable("restitution", [3, 3, 3], "1", LONG),
            "D_of_a_very_long_variable_name_that_is_longer_than_some_widths": variable(
                "run", np.ones(6), "s-1", LONG
            ),
        },
        coords={"restitution": variable("restitution", e, "1", LONG)},
        attrs={"headline_D": "D_rise: Eq. 3 over the rise"},
    )


def many_values() -> xr.Dataset:
    threads = [1, 2, 4, 8]
    n = [1000, 10000]
    rate = np.array([[4.12345e7, 5.5955e6, 7.5e7, 1.25e8], [3.632e7, 3.0221e7, 6.4e7, 1.5e8]])
    return xr.Dataset(
        {
            "loop_rate": variable(("n_particles", "threads"), rate, "1/s", LONG),
            "throughput": variable("threads", rate[0] * 1.5, "1/s", LONG),
            "cost_per_particle_step": variable(("n_particles", "threads"), 1 / rate, "s", LONG),
            "profile_l2_error": variable("threads", [1.5e-6, 2.5e-5, 3.5e-4, 4.5e-3], "1", LONG),
        },
        coords={
            "n_particles": variable("n_particles", n, "1", LONG),
            "threads": variable("threads", threads, "1", LONG),
        },
    )


def numbers_of(ds: xr.Dataset) -> set[str]:
    from attrition.io.inspect import _number

    shown = set()
    for var in (*ds.coords.values(), *ds.data_vars.values()):
        if var.size <= 8:
            shown |= {_number(v) for v in np.ravel(var.values)}
    return shown


def tokens(text: str) -> set[str]:
    return set(re.split(r"[\s;:,|=()\[\]]+", text))


@pytest.mark.parametrize("every", [[], ["--all"]])
@pytest.mark.parametrize("width", [20, 30, 45, 60, 100, 250])
@pytest.mark.parametrize("make", [long_and_many, many_values])
def test_no_number_is_ever_cut(tmp_path, capsys, make, width, every):
    ds = make()
    path = written(tmp_path, "numbers.nc", ds, equations=EQUATIONS)
    code = cli.main(["inspect", str(path), "--width", str(width), *every])
    out = capsys.readouterr().out
    assert code == 0
    head = out.split("provenance:")[0]
    if "--all shows" in head:  # at a small width, one screen holds only a part of it
        assert not every
        shown = {t for t in tokens(head) if re.fullmatch(r"-?\d+\.\d*(e[+-]\d+)?|\d+e[+-]\d+", t)}
        assert shown <= numbers_of(ds)
    else:
        assert numbers_of(ds) - {"1", "3"} <= tokens(head)  # each headline value whole
    for line in out.splitlines()[1:]:
        assert not re.search(r"\d\.\.\.$", line), line  # a cut never ends in a digit
        if len(line) > width:  # only what holds no descriptive text to lose runs past
            assert re.fullmatch(
                r"\s*\S+;?|headline \(.*\):|  (git commit|config sha256|created|source): .*"
                r"|  \S+\([^)]*\)( \[[^]]*\])?",
                line,
            ), line
    for line in out.splitlines():
        if re.match(r"  \w+\([^)]*\) ", line):  # a variable's line, with its long_name
            text = line.split(") ", 1)[1]
            if text.startswith("["):  # its units
                text = text.split("] ", 1)[1] if "] " in text else ""
            kept = text.removesuffix("...").rstrip()
            assert LONG.startswith(kept), line
            if len(kept) < len(LONG) and not text.endswith(" ..."):  # cut inside a word
                start = LONG.rfind(" ", 0, len(kept)) + 1
                word = LONG[start:].split(" ")[0]
                assert not any(c.isdigit() for c in word), line


@pytest.mark.parametrize(
    ("text", "room", "shortened"),
    [
        ("the 0.95 confidence bound", 100, "the 0.95 confidence bound"),
        ("the 0.95 confidence bound", 15, "the 0.95 con..."),
        ("the 0.95 confidence", 11, "the ..."),  # "0.95..." would read as cut
        ("the 0.95 confidence bound", 10, "the ..."),  # not "the 0.9..."
        ("the 0.95 confidence bound", 12, "the 0.95 ..."),  # whole, then a space
        ("Eq. 3's D", 7, "Eq. ..."),
        ("x1000 D", 6, "..."),
        ("x1000", 2, ""),
        ("abcdefghij", 6, "abc..."),
    ],
)
def test_descriptive_text_is_shortened_between_numbers(text, room, shortened):
    assert shorten(text, room) == shortened
    assert len(shortened) <= room


def test_the_width_has_a_floor(capsys):
    with pytest.raises(SystemExit):
        cli.main(["inspect", "x.nc", "--width", "10"])
    assert "at least 20" in capsys.readouterr().err


# --- directories and several paths ----------------------------------------------------------


def test_a_directory_is_said_to_be_one_and_its_result_files_listed(tmp_path, capsys):
    folder = tmp_path / "fits"
    written(folder, "literature.nc", literature_fits())
    written(folder, "bend.nc", bend_fits())
    written(folder / "bend", "run_1.nc", bend_fits())
    (folder / "notes.txt").write_text("not a result\n")
    (folder / ".bend.nc.abc.tmp.nc").write_bytes(b"left by a killed write")
    (tmp_path / "empty").mkdir()
    code, out, err = inspect(capsys, folder)
    assert code == 0 and not err
    assert out.splitlines() == [
        f"directory: {folder}",
        "  a directory, not a result file: inspect its files by name",
        f"  its .nc result files (2; attrition inspect {folder}/*.nc):",
        "    bend.nc",
        "    literature.nc",
        "  its subfolders with .nc files (1):",
        "    bend/ (1 .nc files)",
    ]
    code, out, _ = inspect(capsys, tmp_path / "empty")
    assert code == 0 and "  no .nc result files in it" in out and "a directory" in out


def test_the_verb_s_help_says_what_a_directory_gives(capsys):
    with pytest.raises(SystemExit):
        cli.main(["inspect", "--help"])
    out = " ".join(capsys.readouterr().out.split())
    assert "A directory is not inspected: its .nc files are listed." in out
    assert "--all" in out and "exit status 2 if any failed" in out


def test_every_path_is_reported_and_any_failure_sets_the_exit_status(tmp_path, capsys):
    good = written(tmp_path, "bend.nc", bend_fits())
    other = written(tmp_path, "summary.nc", sweep_summary())
    missing = tmp_path / "missing.nc"
    foreign = tmp_path / "foreign.nc"
    foreign.write_bytes(b"not a netCDF file\n")
    code = cli.main(["inspect", str(missing), str(good), str(foreign), str(tmp_path), str(other)])
    captured = capsys.readouterr()
    assert code == 2
    errors = captured.err.splitlines()
    assert errors == [
        f"attrition inspect: error: {missing}: no such result file",
        f"attrition inspect: error: {foreign}: not a netCDF result file"
        + errors[1].split("not a netCDF result file")[1],
    ]
    out = captured.out
    assert out.index(f"file: {good}") < out.index(f"directory: {tmp_path}")
    assert out.index(f"directory: {tmp_path}") < out.index(f"file: {other}")
    assert "\n\nfile: " in out and "kind: sweep summary" in out and "kind: bend fits" in out
    assert cli.main(["inspect", str(good), str(other)]) == 0


def test_an_unreadable_file_or_one_that_cannot_be_summarised_is_named(
    tmp_path, capsys, monkeypatch
):
    from attrition.cli import inspect as verb

    locked = written(tmp_path, "locked.nc", bend_fits())
    odd = written(tmp_path, "odd.nc", sweep_summary())
    good = written(tmp_path, "good.nc", bend_fits())
    access = verb.os.access
    monkeypatch.setattr(verb.os, "access", lambda p, mode: Path(p) != locked and access(p, mode))
    real = verb.summary

    def failing(ds, *, name, **kwargs):
        if name == str(odd):
            raise KeyError("has_run")
        return real(ds, name=name, **kwargs)

    monkeypatch.setattr(verb, "summary", failing)
    code = cli.main(["inspect", str(locked), str(odd), str(good)])
    captured = capsys.readouterr()
    assert code == 2
    assert captured.err.splitlines() == [
        f"attrition inspect: error: {locked}: cannot be read (permission denied)",
        f"attrition inspect: error: {odd}: cannot be summarised (KeyError: 'has_run')",
    ]
    assert captured.out.startswith(f"file: {good}\n")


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
