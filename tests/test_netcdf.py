"""Self-describing, atomically written netCDF results."""

import json

import numpy as np
import pytest
import xarray as xr

from attrition.io import netcdf
from attrition.io.netcdf import ProvenanceError, read_dataset, variable, write_dataset


def described_dataset() -> xr.Dataset:
    return xr.Dataset(
        {"w": ("time", np.linspace(0, 0.4, 5), {"units": "1", "long_name": "attrited fraction"})},
        coords={"time": ("time", np.arange(5.0), {"units": "s", "long_name": "time"})},
    )


def test_round_trip_carries_provenance(tmp_path):
    path = netcdf.write_dataset(
        described_dataset(),
        tmp_path / "out.nc",
        title="test",
        config={"b": 2, "a": [1, 2]},
        equations=["Eq. 3"],
    )
    back = netcdf.read_dataset(path)
    np.testing.assert_array_equal(back.w.values, described_dataset().w.values)
    assert back.w.attrs["units"] == "1"
    for key in ("Conventions", "source", "git_commit", "config_sha256", "history", "equations"):
        assert back.attrs[key], key
    assert json.loads(back.attrs["config"]) == {"a": [1, 2], "b": 2}
    assert back.attrs["config_sha256"] == netcdf.config_digest({"a": [1, 2], "b": 2})
    assert netcdf.parameters(back) == {"a": [1, 2], "b": 2}


def test_digest_ignores_key_order_but_not_values():
    assert netcdf.config_digest({"a": 1, "b": 2}) == netcdf.config_digest({"b": 2, "a": 1})
    assert netcdf.config_digest({"a": 1}) != netcdf.config_digest({"a": 1.5})


def test_variable_without_units_is_refused(tmp_path):
    ds = described_dataset()
    ds["bare"] = ("time", np.zeros(5))
    with pytest.raises(netcdf.ProvenanceError, match="bare"):
        netcdf.write_dataset(ds, tmp_path / "out.nc", title="test")
    assert not (tmp_path / "out.nc").exists()


def test_failed_write_leaves_neither_target_nor_temporary(tmp_path, monkeypatch):
    target = tmp_path / "out.nc"
    netcdf.write_dataset(described_dataset(), target, title="first")

    def killed(self, path, **kwargs):
        with open(path, "wb") as handle:
            handle.write(b"half a file")
        raise KeyboardInterrupt

    monkeypatch.setattr(xr.Dataset, "to_netcdf", killed)
    with pytest.raises(KeyboardInterrupt):
        netcdf.write_dataset(described_dataset(), target, title="second")
    assert netcdf.read_dataset(target).attrs["title"] == "first"  # the old file is intact
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.nc"]


def test_file_not_written_by_attrition_is_refused(tmp_path):
    described_dataset().to_netcdf(tmp_path / "foreign.nc")
    with pytest.raises(netcdf.ProvenanceError, match="not marked complete"):
        netcdf.read_dataset(tmp_path / "foreign.nc")
    with pytest.raises(FileNotFoundError, match=r"missing\.nc"):
        netcdf.read_dataset(tmp_path / "missing.nc")


def _small():
    return xr.Dataset({"x": variable("i", np.arange(3.0), "m", "x")})


def test_a_killed_writes_temporary_file_is_removed_by_the_next_write(tmp_path):
    """Issue 24, case 4: a job killed during its final write left .<name>.XXXX.tmp.nc behind."""
    target = tmp_path / "bend_U20_e0.3_s1.nc"
    left = tmp_path / f".{target.name}.k1ll3d.tmp.nc"
    left.write_bytes(b"half a file")
    other = tmp_path / ".other.nc.abcd.tmp.nc"
    other.write_bytes(b"another output's")
    write_dataset(_small(), target, title="t")
    assert sorted(p.name for p in tmp_path.iterdir()) == [other.name, target.name]


def test_a_failed_write_removes_its_temporary_and_names_the_output(tmp_path, monkeypatch):
    """Issue 24, case 7: an unwritable output (a read-only folder, simulated: the tests may run
    as root) gives a PermissionError naming the output, not the temporary file."""

    def refuse(self, path, **kwargs):
        raise PermissionError(13, "Permission denied", str(path))

    monkeypatch.setattr(xr.Dataset, "to_netcdf", refuse)
    target = tmp_path / "out.nc"
    with pytest.raises(PermissionError) as caught:
        write_dataset(_small(), target, title="t")
    assert caught.value.filename == str(target) and ".tmp" not in str(caught.value)
    assert list(tmp_path.iterdir()) == []


def test_a_truncated_file_is_refused_in_one_line(tmp_path):
    """Issue 24, cases 3 and 5: a truncated result is one ProvenanceError naming the file."""
    target = write_dataset(_small(), tmp_path / "r.nc", title="t")
    target.write_bytes(target.read_bytes()[:200])
    with pytest.raises(ProvenanceError, match=r"r\.nc: cannot be read as a netCDF result") as e:
        read_dataset(target)
    assert "\n" not in str(e.value)
