"""`attrition export-vtk`: a bend's snapshots (or a developed state) as VTK files for ParaView,
read back with meshio, the library that wrote them."""

import meshio
import numpy as np
import pytest
from bend_scenes import dem_scene, shot, snapshot_bend

from attrition import cli
from attrition.conveying.checkpoint import coupled_state_dataset
from attrition.io.netcdf import read_dataset, write_dataset
from attrition.io.vtk import (
    export_vtk,
    pipe_surface,
    read_pvd,
    record_interval,
    snapshots,
    written_time,
)


@pytest.fixture(scope="module")
def bend_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("bend") / "bend.nc"
    snapshot_bend(path)
    return path


def _developed_file(path, config=None):
    state, scene = shot([3.0, 1.0, 2.0], seed=2)
    ds = coupled_state_dataset(state, None)
    config = {"dem": {"scene": dem_scene(scene)}, **(config or {})}
    write_dataset(ds, path, title="a developed state", config=config)
    return path


def _pvd_timesteps(path):
    """The timestep attributes of a .pvd as written (the text, not the float read back)."""
    import xml.etree.ElementTree as ET

    return [d.get("timestep") for d in ET.parse(path).getroot().iter("DataSet")]


def test_every_snapshot_reads_back_as_in_the_netcdf(bend_file, tmp_path):
    assert cli.main(["export-vtk", str(bend_file), "--out", str(tmp_path)]) == 0
    bend = read_dataset(bend_file)
    entries = read_pvd(tmp_path / "bend.pvd")
    # on the grid of a millionth of the 1 ms records
    np.testing.assert_allclose([t for t, _ in entries], bend.snapshot_time.values, atol=1e-9)
    for k, (_, path) in enumerate(entries):
        mesh = meshio.read(path)
        used = bend.snapshot_id.values[k] >= 0
        np.testing.assert_allclose(
            mesh.points, bend.snapshot_position.values[k][used], rtol=0, atol=1e-12
        )
        data = mesh.point_data
        np.testing.assert_array_equal(data["id"], bend.snapshot_id.values[k][used])
        np.testing.assert_array_equal(data["attrited"], bend.snapshot_attrited.values[k][used])
        np.testing.assert_allclose(data["diameter"], bend.snapshot_diameter.values[k][used])
        velocity = bend.snapshot_velocity.values[k][used]
        np.testing.assert_allclose(data["velocity"], velocity, atol=1e-12)
        np.testing.assert_allclose(data["speed"], np.linalg.norm(velocity, axis=1))
        assert mesh.cells[0].type == "vertex" and len(mesh.cells[0].data) == used.sum()
    pipe = meshio.read(tmp_path / "bend_pipe.vtu")
    radius = np.hypot(pipe.points[:, 0], pipe.points[:, 1])
    np.testing.assert_allclose(radius, 0.02)
    assert pipe.points[:, 2].min() == 0.0 and pipe.points[:, 2].max() == pytest.approx(0.05)
    assert pipe.cells[0].type == "quad"


def test_a_developed_file_gives_its_final_state_as_one_snapshot(tmp_path):
    path = _developed_file(tmp_path / "developed.nc")
    developed = read_dataset(path)
    written = export_vtk(developed, tmp_path / "vtk", stem="developed")
    assert [p.name for p in written] == [
        "developed_0000.vtu",
        "developed_pipe.vtu",
        "developed.pvd",
    ]
    ((time, file),) = read_pvd(written[-1])
    assert time == float(developed.state_time)
    mesh = meshio.read(file)
    np.testing.assert_allclose(mesh.points, developed.state_position.values, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(mesh.point_data["id"], developed.state_ids.values)
    np.testing.assert_allclose(mesh.point_data["diameter"], 2 * developed.state_radius.values)
    assert "attrited" not in mesh.point_data


def test_a_file_without_particles_is_refused_clearly(bend_file, tmp_path, capsys):
    fits = read_dataset(bend_file)[["attrited_fraction"]]
    path = write_dataset(fits, tmp_path / "series.nc", title="W' only")
    with pytest.raises(ValueError, match="holds no particle state"):
        snapshots(read_dataset(path))
    assert cli.main(["export-vtk", str(path), "--out", str(tmp_path / "vtk")]) == 2
    assert "holds no particle state" in capsys.readouterr().err
    assert not (tmp_path / "vtk").exists()


def test_the_pipe_surface_closes_around_its_circumference():
    points, quads = pipe_surface(0.04, 1.0, segments=8, rings=2)
    assert points.shape == (24, 3) and quads.shape == (16, 4)
    assert quads.max() == 23 and set(np.unique(quads)) == set(range(24))


def test_snapshot_times_with_float_noise_are_written_clean(bend_file, tmp_path):
    bend = read_dataset(bend_file)
    assert record_interval(bend) == 1e-3  # bend.record_interval of the file's config
    times = bend.snapshot_time.values
    np.testing.assert_allclose(times, [0.0, 0.002, 0.004, 0.006], atol=1e-12)
    # the noise of summed time steps, and a last snapshot between records (a run's end)
    noisy = np.array([0.0, 0.0020000000000105516, 0.0039999999999894, 0.0053000000000105516])
    assert [repr(t) for t in noisy[1:]] != ["0.002", "0.004", "0.0053"]
    written = export_vtk(bend.assign_coords(snapshot_time=noisy), tmp_path, stem="noisy")
    assert _pvd_timesteps(written[-1]) == ["0.0", "0.002", "0.004", "0.0053"]
    assert [t for t, _ in read_pvd(written[-1])] == [0.0, 0.002, 0.004, 0.0053]


def test_a_developed_state_time_is_written_on_its_record_interval(tmp_path):
    config = {"conveying": {"development": {"record_interval": 0.01}}}
    developed = read_dataset(_developed_file(tmp_path / "developed.nc", config))
    assert record_interval(developed) == 0.01
    noisy = developed.assign(state_time=3.2700000000000417)
    written = export_vtk(noisy, tmp_path / "vtk", stem="developed")
    assert _pvd_timesteps(written[-1]) == ["3.27"]


def test_written_times_are_the_shortest_decimal_on_the_grid():
    assert repr(written_time(0.0050000000000105516, 1e-3)) == "0.005"
    assert repr(written_time(0.0050000000000105516, 5e-3)) == "0.005"
    assert repr(written_time(0.30000000000000004, 0.1)) == "0.3"
    # six digits below the interval are kept: a time between records stays where it is
    assert written_time(0.0123456789, 1e-3) == 0.012345679
    assert written_time(0.0, 1e-3) == 0.0
    # without an interval, ten significant digits
    assert repr(written_time(0.0050000000000105516, None)) == "0.005"
    assert written_time(1.23456789012345, None) == 1.234567890


def test_the_message_counts_snapshots_in_the_singular_and_plural(bend_file, tmp_path, capsys):
    assert cli.main(["export-vtk", str(bend_file), "--out", str(tmp_path / "bend")]) == 0
    err = capsys.readouterr().err
    assert "export-vtk: 4 snapshots, the pipe and " in err
    developed = _developed_file(tmp_path / "developed.nc")
    assert cli.main(["export-vtk", str(developed), "--out", str(tmp_path / "developed")]) == 0
    err = capsys.readouterr().err
    assert "export-vtk: 1 snapshot, the pipe and " in err
    assert "1 snapshots" not in err
