"""The fits file (dataset x model x parameter), the figures drawn from it and the CLI verbs."""

from __future__ import annotations

import json
import math
from pathlib import Path

import matplotlib
import numpy as np
import pytest

from attrition import cli, fitting
from attrition.figures import literature as figures
from attrition.io.netcdf import read_dataset, write_dataset
from attrition.literature.digitise import (
    read_points,
    reported_curve_dataset,
    series_dataset,
    user_dataset,
)
from attrition.literature.records import load_record
from attrition.model import attrited_fraction

matplotlib.use("Agg")

ROOT = Path(__file__).resolve().parents[2]
LITERATURE = ROOT / "data" / "literature"
IDS = ("silica_shear_25kpa", "silica_shear_200kpa", "nacl_shear_41kpa")


@pytest.fixture(scope="module")
def reported_series():
    return [reported_curve_dataset(load_record(LITERATURE / f"{i}.yaml"), 30) for i in IDS]


@pytest.fixture
def digitised_series(record_data, write_record):
    """The 25 kPa silica series with 'digitised' points (made here, noisy Eq. 3 at D = 2e-4)."""
    path = write_record(record_data)
    t = np.linspace(0.0, 300.0, 12)
    w = attrited_fraction(t, 2e-4) + np.random.default_rng(0).normal(0, 0.002, t.size)
    w = np.clip(w, 0.0, 1.0)
    rows = "\n".join(f"{a:.17g},{b:.17g}" for a, b in zip(t, w, strict=True))
    path.with_suffix(".csv").write_text("time,attrited_fraction\n" + rows + "\n")
    return series_dataset(load_record(path), n_points=30)


def fit_all(series, **options):
    return fitting.fits_dataset(series, [fitting.fit_series(s, **options) for s in series])


def test_fits_dataset_layout_and_round_trip(reported_series, tmp_path):
    fits = fit_all(reported_series)
    assert dict(fits.sizes) == {"dataset": 3, "model": 3, "parameter": 5, "point": 30}
    assert list(fits.dataset.values) == list(IDS)
    assert set(fits.kind.values) == {"reported_curve"}
    # a reported curve is Eq. 3 at the paper's D: its diffusion fit returns that D
    np.testing.assert_allclose(fits.D_fitted_over_reported, 1.0, rtol=1e-8)
    np.testing.assert_allclose(
        fits.value.sel(model="diffusion", parameter="D"), fits.reported_D, rtol=1e-8
    )
    # parameters of other models are NaN, not zero
    assert np.isnan(fits.value.sel(model="diffusion", parameter=["K", "m", "k", "w_inf"])).all()
    assert (fits.converged == 1).all()
    path = write_dataset(fits, tmp_path / "fits.nc", title="test", config={})
    back = read_dataset(path)
    assert back.ci_method.sel(model="gwyn", parameter="m").values.tolist() == list(
        fits.ci_method.sel(model="gwyn", parameter="m").values
    )
    np.testing.assert_array_equal(back.value.values, fits.value.values)
    assert str(back.citation.values[0]).startswith("Ghadiri")


def test_unconverged_fit_stored_as_nan_with_its_flag(reported_series):
    fits = fit_all(reported_series[:1], max_nfev=1)
    assert (fits.converged == 0).all()
    assert np.isnan(fits.value).all() and np.isnan(fits.aic).all()
    assert all("did not converge" in str(m) for m in fits.message.values.ravel())


def test_mixed_lengths_pad_with_nan(reported_series, digitised_series):
    fits = fit_all([digitised_series, *reported_series[1:]])
    assert fits.n_points.values.tolist() == [12, 30, 30]
    assert np.isnan(fits.observed.values[0, 12:]).all()
    assert fits.kind.values.tolist() == ["digitised", "reported_curve", "reported_curve"]
    D = float(fits.value.sel(dataset=IDS[0], model="diffusion", parameter="D"))
    se = float(fits.stderr.sel(dataset=IDS[0], model="diffusion", parameter="D"))
    assert abs(D - 2e-4) < 3 * se


def _lines(fig):
    return [line for ax in fig.axes for line in ax.get_lines()]


def test_reported_curves_are_labelled_lines_never_markers(reported_series, digitised_series):
    fits = fit_all([digitised_series, *reported_series[1:]])
    fig = figures.figure_1(fits)
    lines = _lines(fig)
    reported = [ln for ln in lines if figures.REPORTED_LABEL in ln.get_label()]
    assert len(reported) == 2  # silica 200 kPa and NaCl
    assert all(ln.get_marker() in ("None", "", None) for ln in reported)
    digitised = [ln for ln in lines if "digitised (silica_shear_25kpa.csv)" in ln.get_label()]
    assert len(digitised) == 1 and digitised[0].get_linestyle() == "None"
    assert any("Eq. 3 fit, D =" in ln.get_label() for ln in lines)
    assert any("paper says 1" in ln.get_label() for ln in lines)
    notes = " ".join(t.get_text() for t in fig.texts)
    assert "2 of 3 series have no digitised points" in notes


def test_figure_2_and_gwyn_comparison_draw(reported_series, tmp_path, drawn_png):
    fits = fit_all(reported_series)
    empty = figures.figure_2(fits)  # no series of Fig. 2 among these
    assert all(
        "no series of Fig. 2" in " ".join(t.get_text() for t in ax.texts) for ax in empty.axes
    )
    fig = figures.gwyn_comparison_figure(fits)
    labels = [ln.get_label() for ln in _lines(fig)]
    assert any("m = 1/2" in label for label in labels)
    assert any("paper says 1" in label for label in labels)
    fig.savefig(tmp_path / "gwyn.png", dpi=50)
    width, height = fig.get_size_inches()
    drawn_png(tmp_path / "gwyn.png", width_in=width, height_in=height, dpi=50)


def test_cli_fit_on_a_users_csv(tmp_path, capsys):
    t = np.linspace(0.0, 5.0, 15)  # hours
    w = 100 * np.asarray(attrited_fraction(t * 3600.0, 1e-5))  # per cent
    csv = tmp_path / "my_attrition.csv"
    rows = "\n".join(f"{a:.17g},{b:.17g}" for a, b in zip(t, w, strict=True))
    csv.write_text("time,attrited_fraction\n" + rows)
    out = tmp_path / "fit.nc"
    code = cli.main(
        [
            "fit",
            str(csv),
            "--model",
            "diffusion",
            "gwyn",
            "--time-units",
            "h",
            "--fraction-units",
            "%",
            "--out",
            str(out),
        ]
    )
    assert code == 0
    table = capsys.readouterr().out
    assert "my_attrition" in table and "D = 1e-05" in table and "user_data" in table
    fits = read_dataset(out)
    assert fits.model.values.tolist() == ["diffusion", "gwyn"]
    D = float(fits.value.sel(model="diffusion", parameter="D").item())
    assert D == pytest.approx(1e-5, rel=1e-8)
    assert math.isnan(float(fits.reported_D[0]))


def test_cli_fit_refuses_too_few_points_and_bad_rows(tmp_path, capsys):
    csv = tmp_path / "two.csv"
    csv.write_text("time,attrited_fraction\n0,0\n10,0.1\n")
    assert cli.main(["fit", str(csv), "--model", "gwyn", "--out", str(tmp_path / "x.nc")]) == 2
    assert "two: 2 point(s) are too few for the gwyn model" in capsys.readouterr().err
    csv.write_text("time,attrited_fraction\n0,0\n10,x\n")
    assert cli.main(["fit", str(csv), "--out", str(tmp_path / "x.nc")]) == 2
    assert f"{csv}, line 3: attrited_fraction = 'x' is not a number" in capsys.readouterr().err


def settings(**literature) -> str:
    """The --settings JSON a rule passes: only the literature keys a verb depends on."""
    return json.dumps({"literature": literature}, sort_keys=True)


def test_cli_digitise_then_fit_then_plot_as_the_rules_call_them(tmp_path, drawn_png):
    series = tmp_path / "silica_shear_25kpa.nc"
    record = LITERATURE / "silica_shear_25kpa.yaml"
    points = settings(reported_points=20)
    assert cli.main(["digitise", str(record), "--settings", points, "--out", str(series)]) == 0
    digitised = read_dataset(series)
    assert digitised.attrs["kind"] == "reported_curve"
    assert digitised.sizes["point"] == 20
    fits = tmp_path / "fits.nc"
    fit = settings(
        fit={"models": ["gwyn"], "confidence": 0.9, "profile_threshold": 0.25, "robust": "none"}
    )
    assert cli.main(["fit", str(series), "--settings", fit, "--out", str(fits)]) == 0
    fitted = read_dataset(fits)
    assert fitted.model.values.tolist() == ["gwyn"]  # the settings decide, not a default
    assert float(fitted.attrs["confidence_level"]) == 0.9
    png = tmp_path / "fig1.png"
    dpi = settings(figures={"dpi": 40})
    assert (
        cli.main(["plot-literature", "fig1", str(fits), "--settings", dpi, "--out", str(png)]) == 0
    )
    width, height = figures.figure_1(fitted).get_size_inches()
    drawn_png(png, width_in=width, height_in=height, dpi=40)  # the dpi of the settings


def test_cli_options_given_by_hand_override_the_settings(tmp_path):
    series = tmp_path / "silica_shear_25kpa.nc"
    record = LITERATURE / "silica_shear_25kpa.yaml"
    points = settings(reported_points=20)
    arguments = ["digitise", str(record), "--settings", points, "--reported-points", "12"]
    assert cli.main([*arguments, "--out", str(series)]) == 0
    assert read_dataset(series).sizes["point"] == 12
    fits = tmp_path / "fits.nc"
    fit = settings(
        fit={"models": ["gwyn"], "confidence": 0.9, "profile_threshold": 0.25, "robust": "none"}
    )
    arguments = ["fit", str(series), "--settings", fit, "--model", "diffusion", "--out", str(fits)]
    assert cli.main(arguments) == 0
    fitted = read_dataset(fits)
    assert fitted.model.values.tolist() == ["diffusion"]
    assert float(fitted.attrs["confidence_level"]) == 0.9  # the rest still from the settings


def test_cli_without_its_section_is_a_clean_error(tmp_path, capsys):
    record = LITERATURE / "silica_shear_25kpa.yaml"
    empty = json.dumps({"literature": {}})
    out = str(tmp_path / "x.nc")
    assert cli.main(["digitise", str(record), "--settings", empty, "--out", out]) == 2
    assert "literature.reported_points" in capsys.readouterr().err


def test_user_dataset_kind(tmp_path):
    csv = tmp_path / "u.csv"
    csv.write_text("time,attrited_fraction\n0,0\n1,0.1\n2,0.2\n")
    ds = user_dataset(read_points(csv), "u")
    assert ds.attrs["kind"] == "user_data" and ds.attrs["series_id"] == "u"


def test_gwyn_comparison_draws_a_users_own_series(reported_series, tmp_path):
    """A user's CSV has no paper marker ("not given" in the fits file): drawn as circles."""
    t = np.linspace(60.0, 3600.0, 12)
    csv = tmp_path / "mine.csv"
    rows = "\n".join(f"{ti},{w:.6f}" for ti, w in zip(t, attrited_fraction(t, 1e-4), strict=True))
    csv.write_text("time,attrited_fraction\n" + rows + "\n")
    mine = user_dataset(read_points(csv), "mine")
    fits = fit_all([*reported_series, mine])
    assert str(fits.paper_marker.sel(dataset="mine").values) == "not given"
    fig = figures.gwyn_comparison_figure(fits)
    markers = {ln.get_marker() for ln in _lines(fig) if ln.get_linestyle() == "None"}
    assert "o" in markers
