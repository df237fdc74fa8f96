"""``attrition gas-benchmark`` writes a self-describing file with the study and the step cost."""

from __future__ import annotations

from attrition.cli import main
from attrition.io.netcdf import read_dataset


def test_gas_benchmark_verb_writes_its_dataset(tmp_path):
    out = tmp_path / "gas.nc"
    argv = [
        *("gas-benchmark", "--out", str(out), "--cells-across", "6", "8"),
        *("--particles", "40", "--axial-cells", "10", "--pipe-length", "0.1", "--steps", "3"),
    ]
    assert main(argv) == 0
    ds = read_dataset(out)
    assert list(ds.cells_across.values) == [6, 8]
    assert abs(float(ds.pressure_gradient_error.sel(cells_across=8))) < 0.02
    assert float(ds.gas_seconds_per_step) > 0.0
    assert 7.0 < float(ds.terminal_velocity) < 7.5
    assert "order_pressure_gradient" in ds.attrs
    assert "Eq. 16" in ds.attrs["equations"]
