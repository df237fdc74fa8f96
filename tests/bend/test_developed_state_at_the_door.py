"""Issue 24, cases 2, 5 and 6: the bend takes a developed state only of its own scene, and says
in one line (no traceback) when the file is truncated or of another kind."""

import json

import numpy as np
import pytest
import xarray as xr
from bend_scenes import small_config

from attrition.cli import main
from attrition.io.netcdf import variable, write_dataset


@pytest.fixture(scope="module")
def developed(tmp_path_factory):
    where = tmp_path_factory.mktemp("developed")
    path = where / "developed_e0.3_s1.nc"
    config = small_config()
    config["conveying"]["development"]["duration"] = 0.01
    assert main(["develop", "--settings", json.dumps(config), "--restitution", "0.3",
                 "--seed", "1", "--out", str(path)]) == 0  # fmt: skip
    return path


def bend(developed, out, config, capsys):
    capsys.readouterr()
    code = main(["bend", "--developed", str(developed), "--settings", json.dumps(config),
                 "--out", str(out)])  # fmt: skip
    return code, capsys.readouterr().err


def test_a_state_of_another_scene_is_refused_naming_keys_and_values(developed, tmp_path, capsys):
    """Case 2: the bend's settings say 90 particles and another friction; the file's 100."""
    config = small_config()
    config["dem"]["scene"]["n_particles"] = 90
    config["dem"]["scene"]["friction"] = 0.4
    config["gas"]["viscosity"] = 2.0e-5
    code, err = bend(developed, tmp_path / "bend.nc", config, capsys)
    assert code == 2
    assert str(developed) in err
    assert "dem.scene.n_particles = 100 there, 90 in the bend's settings" in err
    assert "dem.scene.friction = 0.3 there, 0.4" in err
    assert "gas.viscosity" in err
    assert "Traceback" not in err
    assert not list(tmp_path.iterdir())


def test_other_springs_are_a_bend_choice_and_carried_over(developed, tmp_path, capsys):
    """The contact springs are not the scene's identity: a bend with stiffer ones runs, the
    developed contacts carried over (attrition.bend.carry_over), and says so."""
    config = small_config()
    config["dem"]["scene"]["stiffness_normal"] = 1.0e4
    config["dem"]["scene"]["stiffness_tangential"] = 1.0e4 * 2.0 / 7.0
    out = tmp_path / "bend.nc"
    code, err = bend(developed, out, config, capsys)
    assert code == 0, err
    ds = xr.open_dataset(out)
    assert ds.attrs["carried_over_from"].startswith("linear k_n = 1000 N/m")


def test_a_truncated_developed_file_is_one_line(developed, tmp_path, capsys):
    """Case 5: a truncated developed file: one line naming it, no traceback."""
    cut = tmp_path / "developed_cut.nc"
    data = developed.read_bytes()
    cut.write_bytes(data[: len(data) // 3])
    code, err = bend(cut, tmp_path / "bend.nc", small_config(), capsys)
    assert code == 2
    assert err.count("\n") == 1
    assert str(cut) in err and "cannot be read" in err and "Traceback" not in err


def test_a_file_of_another_kind_is_refused_by_name(tmp_path, capsys):
    """Case 6: a literature fit file is not a developed state (was KeyError: 'restitution')."""
    fits = tmp_path / "literature.nc"
    ds = xr.Dataset(
        {"D_fitted_over_reported": variable("dataset", np.ones(2), "1", "D ratio")},
        coords={"dataset": ["a", "b"]},
    )
    write_dataset(ds, fits, title="literature fits")
    code, err = bend(fits, tmp_path / "bend.nc", small_config(), capsys)
    assert code == 2
    assert f"{fits} is a literature fits file, not a developed state" in err
