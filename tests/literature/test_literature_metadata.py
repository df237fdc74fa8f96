"""The eleven metadata records of Figs. 1-2 and the checks that guard them."""

from __future__ import annotations

import copy
from pathlib import Path

import numpy as np
import pytest
import yaml

from attrition.io.config import load_config
from attrition.literature.digitise import KIND_DIGITISED, KIND_REPORTED, series_dataset
from attrition.literature.records import MetadataError, load_record, load_records, points_path
from attrition.model import attrited_fraction

ROOT = Path(__file__).resolve().parents[2]
LITERATURE = ROOT / "data" / "literature"

# The D of each series as printed in the captions of Figs. 1-2 of Lim & Wang (2005), in 1/s.
PAPER = {
    "nacl_shear_41kpa": ("1a", 6.82e-5, 12),
    "molecular_sieve_shear_41kpa": ("1a", 2.36e-5, 1),
    "silica_shear_25kpa": ("1b", 6.39e-5, 8),
    "silica_shear_50kpa": ("1b", 1.77e-4, 8),
    "silica_shear_100kpa": ("1b", 9.20e-4, 8),
    "silica_shear_200kpa": ("1b", 3.67e-3, 8),
    "soda_glass_fluidized_1p1umf": ("2a", 7.16e-7, 2),
    "soda_glass_fluidized_1p2umf": ("2a", 1.28e-6, 2),
    "soda_glass_fluidized_1p3umf": ("2a", 3.46e-6, 2),
    "lime_cfb_2ms": ("2b", 2.33e-6, 3),
    "lime_cfb_4ms": ("2b", 1.11e-5, 3),
}


def test_eleven_records_match_the_paper_and_the_config():
    config = load_config(ROOT / "config" / "config.yaml")["literature"]
    assert config["series"] == list(PAPER)
    assert sorted(p.stem for p in LITERATURE.glob("*.yaml")) == sorted(PAPER)
    for record in load_records(LITERATURE, list(PAPER)):
        figure, D, reference = PAPER[record.id]
        assert record.figure == figure
        assert record.reported_D == D
        assert record.data["source"]["reference_number"] == reference
        assert "this project" in record.data["window"]["chosen_by"]
        assert record.data["window"]["reason"]
        assert "Assumed by this project" in record.data["axes"]["origin"]


def test_every_record_either_has_points_or_draws_the_reported_curve():
    for record in load_records(LITERATURE, list(PAPER)):
        series = series_dataset(record, n_points=20)
        if points_path(record) is None:
            assert series.attrs["kind"] == KIND_REPORTED
            assert series.attrs["description"].startswith("NOT MEASURED")
            np.testing.assert_allclose(
                series["attrited_fraction"], attrited_fraction(series["time"], record.reported_D)
            )
            start, stop = record.window_seconds
            assert series["time"].values[[0, -1]].tolist() == [start, stop]
        else:
            assert series.attrs["kind"] == KIND_DIGITISED


def test_no_synthetic_points_in_data():
    """Nothing made up lives in data/: any CSV there is named by, or belongs to, a record."""
    for csv in LITERATURE.glob("*.csv"):
        record = load_record(csv.with_suffix(".yaml"))
        assert points_path(record) == csv


@pytest.mark.parametrize(
    ("change", "field", "words"),
    [
        (lambda d: d.pop("material"), "material", "is missing"),
        (lambda d: d["lim_wang_2005"].update(reported_D=-1.0), "lim_wang_2005.reported_D", "-1.0"),
        (lambda d: d["lim_wang_2005"].update(figure="3"), "lim_wang_2005.figure", "'3'"),
        (lambda d: d["axes"].update(time_units="fortnight"), "axes.time_units", "'fortnight'"),
        (lambda d: d["condition"].update(units="psi"), "condition.units", "'psi'"),
        (lambda d: d["window"].update(stop=0), "window.stop", "0"),
        (lambda d: d.update(colour="red"), "colour", "= 'red': unknown key"),
        (lambda d: d.update(points="absent.csv"), "points", "no such file"),
        (lambda d: d.update(id="other"), "id", "file name stem"),
        (
            lambda d: d.update(digitisation={"format": "pixels"}),
            "digitisation.calibration",
            "two calibration points",
        ),
    ],
)
def test_bad_record_names_file_field_and_value(record_data, write_record, change, field, words):
    data = copy.deepcopy(record_data)
    change(data)
    path = write_record(data, name="silica_shear_25kpa")
    with pytest.raises(MetadataError) as caught:
        load_record(path)
    message = str(caught.value)
    assert str(path) in message
    assert f"field '{field}'" in message
    assert words in message


def test_window_must_end_after_it_starts(record_data, write_record):
    record_data["window"].update(start=10, stop=5)
    with pytest.raises(MetadataError, match=r"window\.stop' = 5: must exceed window\.start"):
        load_record(write_record(record_data))


def test_log_calibration_needs_positive_values(record_data, write_record):
    record_data["digitisation"] = {
        "format": "pixels",
        "calibration": {
            "time": {"scale": "log", "points": [[0, 0], [100, 10]]},
            "fraction": {"scale": "linear", "points": [[0, 0], [100, 0.5]]},
        },
    }
    with pytest.raises(MetadataError, match="log axis needs positive"):
        load_record(write_record(record_data))


def test_not_yaml_and_missing_file(tmp_path):
    bad = tmp_path / "broken.yaml"
    bad.write_text("id: [unclosed\n")
    with pytest.raises(MetadataError, match="not valid YAML"):
        load_record(bad)
    with pytest.raises(FileNotFoundError, match="no such metadata record"):
        load_record(tmp_path / "absent.yaml")


def test_csv_beside_the_record_is_picked_up(record_data, write_record):
    path = write_record(record_data)
    assert points_path(load_record(path)) is None
    csv = path.with_suffix(".csv")
    csv.write_text("time,attrited_fraction\n0,0\n30,0.05\n60,0.07\n")
    record = load_record(path)
    assert points_path(record) == csv
    series = series_dataset(record, n_points=20)
    assert series.attrs["kind"] == KIND_DIGITISED
    assert series.attrs["points_file"] == csv.name
    np.testing.assert_allclose(series["attrited_fraction"], [0, 0.05, 0.07])


def test_named_points_in_pixels_with_units(record_data, write_record, tmp_path):
    (tmp_path / "digitised.csv").write_text("x_pixel,y_pixel\n100,400\n300,225\n")
    record_data["points"] = "digitised.csv"
    record_data["axes"].update(time_units="min", fraction_units="%")
    record_data["digitisation"] = {
        "format": "pixels",
        "calibration": {
            "time": {"scale": "linear", "points": [[100, 0], [500, 10]]},
            "fraction": {"scale": "linear", "points": [[400, 0], [50, 50]]},
        },
    }
    series = series_dataset(load_record(write_record(record_data)), n_points=20)
    np.testing.assert_allclose(series["time"], [0.0, 300.0])
    np.testing.assert_allclose(series["attrited_fraction"], [0.0, 0.25], atol=1e-15)


def test_records_round_trip_through_yaml(record_data):
    assert yaml.safe_load(yaml.safe_dump(record_data)) == record_data


def test_record_names_the_webplotdigitizer_dataset(record_data, write_record, tmp_path):
    (tmp_path / "wpd.csv").write_text("Blue,,Red,\nX,Y,X,Y\n0,0.1,0,0.3\n30,0.2,,\n")
    record_data["points"] = "wpd.csv"
    record_data["digitisation"] = {"format": "values", "dataset": "Red"}
    series = series_dataset(load_record(write_record(record_data)), n_points=20)
    np.testing.assert_allclose(series["attrited_fraction"], [0.3])
    record_data["digitisation"]["dataset"] = "Green"
    with pytest.raises(ValueError, match=r"wpd\.csv, line 1: no dataset 'Green'.*'Blue', 'Red'"):
        series_dataset(load_record(write_record(record_data)), n_points=20)


def test_an_unknown_top_level_key_of_a_record_is_named_not_the_record(tmp_path, record_data):
    """Case 16: the unknown key was reported as field '(top level)' = <the whole record>."""
    data = {**record_data, "colour": "red " * 500}
    path = tmp_path / "silica_shear_25kpa.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(MetadataError) as caught:
        load_record(path)
    message = str(caught.value)
    assert message.startswith(f"{path}: field 'colour' = 'red red")
    assert message.endswith("...: unknown key") and len(message) < len(str(path)) + 120
