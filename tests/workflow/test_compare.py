"""`attrition compare`: two trees hold the same numbers, or the report says what differs."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from attrition import cli
from attrition.io.netcdf import variable, write_dataset


def result(values=(1.0, 2.0, 3.0), *, run_time=0.5, wall_seconds=12.0, commit_note="a"):
    """A small result like the pipeline's: a data variable, a coordinate, a timing, attributes."""
    ds = xr.Dataset(
        {
            "attrited_fraction": variable("time", np.array(values), "1", "attrited fraction W'"),
            "run_time": variable("time", np.full(3, run_time), "s", "wall-clock time of the solve"),
        },
        coords={"time": variable("time", np.array([0.0, 0.1, 0.2]), "s", "simulated time")},
        attrs={"restitution": 0.3, "wall_seconds": wall_seconds},
    )
    return ds, {"note": commit_note}


def tree(root: Path, files: dict[str, tuple[xr.Dataset, dict]]) -> Path:
    for name, (ds, config) in files.items():
        write_dataset(ds, root / name, title="test result", config=config)
    return root


def compare(capsys, *arguments) -> tuple[int, str]:
    code = cli.main(["compare", *map(str, arguments)])
    return code, capsys.readouterr().out


def test_identical_trees_compare_equal(tmp_path, capsys):
    a = tree(tmp_path / "a", {"model/x.nc": result(), "fits/y.nc": result((4.0, 5.0, 6.0))})
    b = tree(tmp_path / "b", {"model/x.nc": result(), "fits/y.nc": result((4.0, 5.0, 6.0))})
    code, out = compare(capsys, a, b)
    assert code == 0
    assert "2 of 2 netCDF files identical" in out


def test_one_changed_bit_fails_and_names_the_variable(tmp_path, capsys):
    changed = np.nextafter(2.0, 3.0)  # one unit in the last place
    a = tree(tmp_path / "a", {"model/x.nc": result()})
    b = tree(tmp_path / "b", {"model/x.nc": result((1.0, changed, 3.0))})
    code, out = compare(capsys, a, b)
    assert code == 1
    assert "model/x.nc: DIFFERS" in out
    line = next(line for line in out.splitlines() if "attrited_fraction" in line)
    assert "differs" in line and "1 of 3 elements differ" in line


def test_a_tolerance_accepts_a_small_difference(tmp_path, capsys):
    a = tree(tmp_path / "a", {"x.nc": result()})
    b = tree(tmp_path / "b", {"x.nc": result((1.0, 2.0 * (1 + 1e-12), 3.0))})
    assert compare(capsys, a, b)[0] == 1
    assert compare(capsys, a, b, "--rtol", "1e-9")[0] == 0


def test_provenance_and_timings_are_left_out(tmp_path, capsys):
    a = tree(tmp_path / "a", {"x.nc": result(run_time=0.5, wall_seconds=12.0, commit_note="a")})
    b = tree(tmp_path / "b", {"x.nc": result(run_time=0.9, wall_seconds=30.0, commit_note="b")})
    code, out = compare(capsys, a, b, "--verbose")
    assert code == 0, out
    assert "run_time: ignored" in out
    assert "ignored names (globs): config, config_sha256" in out  # the rule is printed


def test_a_difference_in_a_result_attribute_counts(tmp_path, capsys):
    ds, config = result()
    a = tree(tmp_path / "a", {"x.nc": (ds, config)})
    b = tree(tmp_path / "b", {"x.nc": (ds.assign_attrs(restitution=0.4), config)})
    code, out = compare(capsys, a, b)
    assert code == 1
    assert ":restitution: differs" in out


def test_ignore_extends_the_rule(tmp_path, capsys):
    a = tree(tmp_path / "a", {"x.nc": result()})
    b = tree(tmp_path / "b", {"x.nc": result((9.0, 9.0, 9.0))})
    assert compare(capsys, a, b, "--ignore", "attrited_*")[0] == 0


def test_shape_mismatch_and_missing_files_are_reported(tmp_path, capsys):
    a = tree(tmp_path / "a", {"x.nc": result(), "only_a.nc": result()})
    short = xr.Dataset({"attrited_fraction": variable("time", np.ones(2), "1", "W'")})
    b = tree(tmp_path / "b", {"x.nc": (short, {}), "only_b.nc": result()})
    code, out = compare(capsys, a, b)
    assert code == 1
    assert "attrited_fraction: shape" in out
    assert "only_a.nc: only in A" in out and "only_b.nc: only in B" in out


def test_renamed_files_are_matched(tmp_path, capsys):
    a = tree(tmp_path / "a", {"dem/bend_e0.3_s1.nc": result(), "fits/dem.nc": result()})
    b = tree(tmp_path / "b", {"bend/bend_e0.3_s1.nc": result(), "fits/bend.nc": result()})
    code, out = compare(capsys, a, b)
    assert code == 1 and "dem/bend_e0.3_s1.nc: only in A" in out
    renames = ["--rename", r"dem/bend_(.*)=bend/bend_\1", "--rename", "fits/dem.nc=fits/bend.nc"]
    code, out = compare(capsys, a, b, *renames)
    assert code == 0, out
    assert "dem/bend_e0.3_s1.nc -> bend/bend_e0.3_s1.nc: identical" in out


def test_figures_are_reported_but_do_not_decide(tmp_path, capsys):
    pytest.importorskip("PIL")
    from PIL import Image

    a = tree(tmp_path / "a", {"x.nc": result()})
    b = tree(tmp_path / "b", {"x.nc": result()})
    for root, colour in ((a, (0, 0, 0)), (b, (255, 0, 0))):
        (root / "figures").mkdir()
        Image.new("RGB", (4, 3), colour).save(root / "figures" / "fig.png")
    code, out = compare(capsys, a, b)
    assert code == 0
    assert "figures/fig.png: 12 of 12 pixels differ" in out


def test_a_missing_tree_is_a_clean_error(tmp_path, capsys):
    assert cli.main(["compare", str(tmp_path / "none"), str(tmp_path)]) == 2
