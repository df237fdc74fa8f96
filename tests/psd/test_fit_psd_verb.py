"""``attrition fit-psd`` runs end to end on a CSV: the netCDF (D, measured and fitted W on
time x size, residuals) and the figure."""

import numpy as np
import pytest
from psd_data import D_TRUE, distributions, sizes, write_csv

from attrition import cli
from attrition.io.netcdf import read_dataset


def test_the_verb_writes_the_fit_and_the_figure(tmp_path, capsys):
    x = sizes(20)
    path = write_csv(tmp_path / "psd.csv", x, distributions(x), time_scale=60.0)
    out, figure = tmp_path / "fit.nc", tmp_path / "fit.png"
    code = cli.main(["fit-psd", str(path), "--out", str(out), "--figure", str(figure),
                     "--time-units", "min", "--size-units", "um", "--dpi", "60"])  # fmt: skip
    assert code == 0
    assert "D = " in capsys.readouterr().out
    ds = read_dataset(out)
    assert float(ds.D) == pytest.approx(D_TRUE, rel=1e-6)
    assert float(ds.D_ci_lower) <= float(ds.D) <= float(ds.D_ci_upper)
    assert ds.measured_W.dims == ("time", "size")
    assert ds.sizes == {"time": 8, "size": 21}
    assert np.isnan(ds.rms_residual[0]) and (ds.rms_residual[1:] < 1e-6).all()
    assert ds.attrs["method"].startswith("Eq. 1")
    assert ds.D.attrs["units"] == "s-1"
    assert figure.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_bad_file_stops_the_verb_with_the_line(tmp_path, capsys):
    path = tmp_path / "bad.csv"
    path.write_text("time,size,cumulative_undersize\n0,100,0\n0,200,1\n10,100,2\n10,200,1\n")
    assert cli.main(["fit-psd", str(path), "--out", str(tmp_path / "x.nc")]) == 2
    error = capsys.readouterr().err
    assert "line 4" in error and "2.0" in error
    assert not (tmp_path / "x.nc").exists()


def test_a_wide_export_runs_through_the_verb_with_verdicts_and_comparison(tmp_path, capsys):
    from test_wide_exports import write

    path = write(tmp_path / "synthetic_wide.csv", "q3lg", "centre", replicates=3, noise=0.01)
    out, figure = tmp_path / "wide.nc", tmp_path / "wide.png"
    wide = ["fit-psd", str(path), "--layout", "wide", "--form", "q3lg", "--classes", "centre"]
    code = cli.main([*wide, "--out", str(out), "--figure", str(figure), "--dpi", "60"])
    assert code == 0
    printed = capsys.readouterr().out
    assert "wide layout: form q3lg (--form)" in printed
    assert "sizes read as class centre edges" in printed
    assert "replicate spread used as weights" in printed
    assert "Eq. 1 describes these data: chi-square" in printed  # weighted by the replicates
    assert "AIC prefers Eq. 1 (AIC Eq. 1" in printed
    ds = read_dataset(out)
    assert ds.attrs["eq1_verdict"].startswith("Eq. 1 ")
    assert ds.attrs["pbm_verdict"].startswith("The population balance ")
    assert "weighting" in ds.attrs and ds.attrs["weighting"] == "sigma"
    assert ds.pbm_fitted_W.dims == ("time", "size")
    assert figure.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    code = cli.main([*wide, "--scale", "log", "--out", str(tmp_path / "log.nc"),
                     "--figure", str(tmp_path / "log.png"), "--dpi", "60"])  # fmt: skip
    assert code == 0
    assert "Eq. 1 in log size (not the paper's model)" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("source", "verdict", "preferred"),
    [
        ("eq2_data", "Eq. 1 describes these data: ", "AIC prefers Eq. 1 (AIC"),
        ("pbm_data", "Eq. 1 does not describe these data: ", "AIC prefers the population balance"),
    ],
)
def test_the_verb_says_whether_eq_1_describes_the_data(tmp_path, capsys, source, verdict,
                                                       preferred):  # fmt: skip
    """Synthetic data drawn from Eq. 2 and from the population balance, as a long-form CSV."""
    import test_verdict

    data = getattr(test_verdict, source)()
    path = write_csv(tmp_path / f"synthetic_{source}.csv", data.x, data.fraction, data.time)
    out = tmp_path / "fit.nc"
    assert cli.main(["fit-psd", str(path), "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert verdict in printed and preferred in printed
    ds = read_dataset(out)
    assert ds.attrs["eq1_verdict"].startswith(verdict)
    assert ds.attrs["comparison"].startswith(preferred)
