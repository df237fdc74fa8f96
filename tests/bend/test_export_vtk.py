"""`attrition export-vtk`: a bend's snapshots (or a developed state) as VTK files for ParaView,
read back with meshio, the library that wrote them."""

import meshio
import numpy as np
import pytest
from bend_scenes import dem_scene, shot, snapshot_bend

from attrition import cli
from attrition.conveying.checkpoint import coupled_state_dataset
from attrition.io.netcdf import read_dataset, write_dataset
from attrition.io.vtk import export_vtk, pipe_surface, read_pvd, snapshots


@pytest.fixture(scope="module")
def bend_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("bend") / "bend.nc"
    snapshot_bend(path)
    return path


def _developed_file(path):
    state, scene = shot([3.0, 1.0, 2.0], seed=2)
    ds = coupled_state_dataset(state, None)
    config = {"dem": {"scene": dem_scene(scene)}}
    write_dataset(ds, path, title="a developed state", config=config)
    return path


def test_every_snapshot_reads_back_as_in_the_netcdf(bend_file, tmp_path):
    assert cli.main(["export-vtk", str(bend_file), "--out", str(tmp_path)]) == 0
    bend = read_dataset(bend_file)
    entries = read_pvd(tmp_path / "bend.pvd")
    np.testing.assert_allclose([t for t, _ in entries], bend.snapshot_time.values, atol=1e-15)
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
