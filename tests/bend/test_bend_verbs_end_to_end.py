"""A short, small bend through the verbs the rules call: develop -> bend -> fit-bend -> plot-bend,
on the conveying tests' small scene (0.2 m pipe, 100 particles, with gas)."""

import json

import numpy as np
import pytest
from bend_scenes import small_config

from attrition.cli import main
from attrition.figures.bend import figure_3
from attrition.io.netcdf import read_dataset

DPI = 40


@pytest.fixture(scope="module")
def outputs(tmp_path_factory):
    where = tmp_path_factory.mktemp("bend")
    config = small_config()
    settings = json.dumps(config)
    developed = where / "developed_e0.3_s1.nc"
    assert main(["develop", "--settings", settings, "--restitution", "0.3", "--seed", "1",
                 "--out", str(developed)]) == 0  # fmt: skip
    bent = where / "bend_e0.3_s1.nc"
    assert main(["bend", "--developed", str(developed), "--settings", settings,
                 "--out", str(bent)]) == 0  # fmt: skip
    walls = where / "bend_e0.3_s1_walls.nc"
    config["bend"]["impacts"] = config["bend"]["comparison_impacts"]
    assert main(["bend", "--developed", str(developed), "--settings", json.dumps(config),
                 "--variant", "_walls", "--out", str(walls)]) == 0  # fmt: skip
    fits = where / "bend_fits.nc"
    fit = {"bend": {"fit": {**config["bend"]["fit"], "models": ["diffusion", "gwyn"]}}}
    assert main(["fit-bend", str(bent), str(walls), "--settings", json.dumps(fit),
                 "--out", str(fits)]) == 0  # fmt: skip
    figure = where / "fig3.png"
    dpi = json.dumps({"bend": {"figures": {"dpi": DPI}}})
    assert main(["plot-bend", "fig3", str(fits), "--settings", dpi, "--out", str(figure)]) == 0
    return read_dataset(bent), read_dataset(fits), figure, read_dataset(walls)


def test_bend_file_says_what_it_holds(outputs):
    run, _, _, _ = outputs
    assert run.attrs["impacts_counted"] == "walls_and_particles"  # the paper's, by default
    assert run.attrs["fragments_mode"] == "fines"
    assert "initial mass" in run.attrs["attrited_fraction_definition"]
    assert run.time.values[0] == 0.0
    assert run.time.values[-1] == pytest.approx(0.03, rel=1e-6)
    w = run.attrited_fraction.values
    assert np.all(np.diff(w) >= 0) and np.all(w <= 1)
    assert run.attrs["dem_mass_balance_error"] <= 1e-12
    assert int(run.sel(target="top").impacts_logged) > 0  # the particles did reach the wall
    assert {"near_wall_granular_temperature", "impact_speed_histogram", "pieces_formed"} <= set(
        run.data_vars
    )


def test_fits_hold_D_or_say_they_failed(outputs, drawn_png):
    _, fits, figure, _ = outputs
    D = float(fits.value.sel(parameter="D").values[0])
    ok = int(fits.converged.sel(model="diffusion").values[0])
    assert (ok == 1 and np.isfinite(D) and D > 0) or (ok == 0 and np.isnan(D))
    assert float(fits.paper_D.sel(restitution=0.3)) == 1.22e-2
    width, height = figure_3(fits).get_size_inches()
    drawn_png(figure, width_in=width, height_in=height, dpi=DPI)  # the dpi of the settings


def test_wall_comparison_counts_no_particle_impacts_and_the_fits_keep_it_apart(outputs):
    run, fits, _, walls = outputs
    assert walls.attrs["impacts_counted"] == "walls"
    assert walls.attrs["variant"] == "_walls"
    assert int(run.sel(target="particle").impacts_logged) > 0
    assert int(walls.sel(target="particle").impacts_logged) == 0  # not logged when not counted
    w = walls.attrited_fraction.values
    assert np.all(np.diff(w) >= 0) and np.all(w <= 1)
    assert list(fits.run_variant.values) == ["", "_walls"]
    assert fits.attrs["impacts_counted"] == "walls_and_particles"
    assert fits.attrs["comparison_impacts"] == "walls"
    row = fits.sel(restitution=0.3)
    assert int(row.seeds) == 1 and int(row.comparison_seeds) == 1
    for name, D in (("D", fits.value.sel(parameter="D").values[1]), ("D_rise", fits.D_rise[1])):
        D, summary = float(D), float(row[f"{name}_comparison"])
        assert summary == D or (np.isnan(D) and np.isnan(summary))
