"""Particle snapshots and the pipe as VTK files for ParaView.

:func:`export_vtk` writes the particles of a result file as a VTK time series: one file per
snapshot, ``<stem>_<k>.vtu``, and a ``<stem>.pvd`` collection that lists each with its time, plus
the pipe as a surface, ``<stem>_pipe.vtu`` (quadrilaterals on a cylinder of the pipe's diameter
and length, axis along z from z = 0). A bend file (:mod:`attrition.bend.output`) holds its
snapshots (``snapshot_*``, every ``bend.snapshot_interval`` s); a developed file
(:mod:`attrition.conveying.checkpoint`) holds one, its final state (``state_*``).

Each snapshot is the particle centres as points, each a vertex cell, with point data
``diameter`` (m), ``velocity`` (vector, m/s), ``speed`` (m/s), ``id`` and, for a bend,
``attrited`` (0 intact, 1 chipped, 2 a chip or fragment in the flow). In ParaView: open the
``.pvd``, apply the Glyph filter (sphere glyphs scaled by ``diameter``, scale factor 1) and
colour by ``speed``; open the pipe file beside it with a low opacity.

The files are written with **meshio** (5.3.5): a maintained, pure-Python library (numpy only)
that writes and reads VTK's XML formats, so the tests read the files back with the same library
that wrote them. It has no PolyData (``.vtp``) writer: the points go to VTK XML unstructured
grids (``.vtu``) of vertex cells, which ParaView treats exactly as point clouds. pyevtk writes
the same ``.vtu`` for points but cannot read anything back. meshio writes no ``.pvd`` either;
that small XML collection is written here.

The times written are those of the file on a grid of a millionth of its record interval
(:func:`record_interval`), as the shortest decimal (:func:`written_time`): the float noise of
summed time steps goes (``0.0050000000000105516`` is written ``0.005``), a snapshot on a record
is written at its multiple of the interval, and one between records (a run's end) keeps six
digits below the interval.
"""

from __future__ import annotations

import math
import os
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from decimal import Decimal
from pathlib import Path

import numpy as np
import xarray as xr

from attrition.io.netcdf import parameters
from attrition.io.settings import DemSceneSettings, SettingsError, section

__all__ = [
    "Snapshot",
    "export_vtk",
    "pipe_dimensions",
    "pipe_surface",
    "read_pvd",
    "record_interval",
    "snapshots",
    "written_time",
]

PIPE_SEGMENTS = 64
"""Quadrilaterals around the pipe's circumference."""

TIME_RESOLUTION = Decimal("1e-6")
"""The grid of the times written, as a fraction of the record interval (:func:`written_time`)."""

TIME_DIGITS = 10
"""Significant digits of the times written when the file names no record interval."""


@dataclass(frozen=True)
class Snapshot:
    """Every particle in the flow at ``time`` (s): ids, position (m), velocity (m/s), diameter
    (m), and for a bend the ``attrited`` flag (None for a developed state)."""

    time: float
    ids: np.ndarray
    position: np.ndarray
    velocity: np.ndarray
    diameter: np.ndarray
    attrited: np.ndarray | None = None


def snapshots(ds: xr.Dataset) -> list[Snapshot]:
    """The snapshots a result file holds: a bend's (the empty slots dropped), or a developed
    state's one, at its simulated time. ValueError if it holds no particle state."""
    if "snapshot_position" in ds:
        out = []
        for k in range(ds.sizes["snapshot_time"]):
            ids = np.asarray(ds["snapshot_id"].values[k], dtype=np.int64)
            used = ids >= 0
            out.append(
                Snapshot(
                    time=float(ds["snapshot_time"].values[k]),
                    ids=ids[used],
                    position=np.asarray(ds["snapshot_position"].values[k][used], dtype=float),
                    velocity=np.asarray(ds["snapshot_velocity"].values[k][used], dtype=float),
                    diameter=np.asarray(ds["snapshot_diameter"].values[k][used], dtype=float),
                    attrited=np.asarray(ds["snapshot_attrited"].values[k][used], dtype=np.int8),
                )
            )
        return out
    if "state_position" in ds:
        time = float(ds["state_time"].values) if "state_time" in ds else 0.0
        return [
            Snapshot(
                time=time,
                ids=np.asarray(ds["state_ids"].values, dtype=np.int64),
                position=np.asarray(ds["state_position"].values, dtype=float),
                velocity=np.asarray(ds["state_velocity"].values, dtype=float),
                diameter=2.0 * np.asarray(ds["state_radius"].values, dtype=float),
            )
        ]
    raise ValueError(
        "the file holds no particle state: neither the snapshots of a bend (snapshot_*, from "
        "`attrition bend`) nor the final state of a development (state_*, from "
        "`attrition develop`)"
    )


def record_interval(ds: xr.Dataset) -> float | None:
    """The interval (s) at which the run of ``ds`` recorded, from its ``config`` attribute: a
    bend's ``bend.record_interval`` (its snapshots are whole records; else the ``snapshot_interval``
    attribute), a development's ``conveying.development.record_interval``. None if it names none.
    """
    recorded = parameters(ds)
    candidates = (
        recorded.get("bend", {}).get("record_interval"),
        ds.attrs.get("snapshot_interval"),
        recorded.get("conveying", {}).get("development", {}).get("record_interval"),
    )
    for value in candidates:
        try:
            interval = float(value)
        except (TypeError, ValueError):
            continue
        if math.isfinite(interval) and interval > 0:
            return interval
    return None


def written_time(time: float, interval: float | None) -> float:
    """``time`` (s) as written: on the grid of :data:`TIME_RESOLUTION` times ``interval`` (s),
    as the shortest decimal on it, so that the noise of summed time steps goes and a time on a
    record is its multiple of the interval (``0.0050000000000105516`` at 1 ms records is
    ``0.005``). Without an interval, ``time`` to :data:`TIME_DIGITS` significant digits."""
    time = float(time)
    if not math.isfinite(time):
        return time
    if interval is None or not (math.isfinite(interval) and interval > 0):
        return float(f"{time:.{TIME_DIGITS}g}")
    step = Decimal(repr(float(interval))) * TIME_RESOLUTION
    return float(round(Decimal(repr(time)) / step) * step)


def pipe_dimensions(ds: xr.Dataset) -> tuple[float, float]:
    """The pipe's diameter and length (m) from the ``dem.scene`` settings in the file's
    ``config`` attribute (under ``dem.scene`` in a developed file, ``dem`` in a bend file).
    ValueError if it holds neither."""
    recorded = parameters(ds)
    for path in ("dem.scene", "dem"):
        try:
            scene = section(recorded, path, DemSceneSettings, source="the file's config")
        except SettingsError:
            continue
        return scene.pipe_diameter, scene.pipe_length
    raise ValueError(
        "the file's config attribute holds no dem.scene settings (the pipe's diameter and "
        "length): it was not written by `attrition develop` or `attrition bend`"
    )


def pipe_surface(
    diameter: float, length: float, segments: int = PIPE_SEGMENTS, rings: int = 1
) -> tuple[np.ndarray, np.ndarray]:
    """Points (m) and quadrilaterals (point indices) of the pipe's cylinder: axis along z from
    0 to ``length``, ``segments`` around, ``rings`` along."""
    angle = 2.0 * math.pi * np.arange(segments) / segments
    z = np.linspace(0.0, length, rings + 1)
    r = 0.5 * diameter
    points = np.array([[r * math.cos(a), r * math.sin(a), h] for h in z for a in angle])
    quads = []
    for i in range(rings):
        for j in range(segments):
            a, b = i * segments + j, i * segments + (j + 1) % segments
            quads.append([a, b, b + segments, a + segments])
    return points, np.array(quads, dtype=np.int64)


def _point_data(snap: Snapshot) -> dict[str, np.ndarray]:
    data = {
        "diameter": snap.diameter,
        "velocity": snap.velocity,
        "speed": np.linalg.norm(snap.velocity, axis=1),
        "id": snap.ids,
    }
    if snap.attrited is not None:
        data["attrited"] = snap.attrited.astype(np.int32)
    return data


def export_vtk(ds: xr.Dataset, out: str | os.PathLike[str], stem: str = "particles") -> list[Path]:
    """Write the snapshots of ``ds`` and the pipe into the folder ``out`` (module docstring);
    return the files written: the snapshots in time order, the pipe, the ``.pvd`` last."""
    import meshio  # the VTK writer: this verb only

    shots = snapshots(ds)
    diameter, length = pipe_dimensions(ds)
    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    written = []
    width = max(4, len(str(len(shots) - 1)))
    for k, snap in enumerate(shots):
        path = folder / f"{stem}_{k:0{width}d}.vtu"
        cells = [("vertex", np.arange(snap.ids.size, dtype=np.int64)[:, None])]
        mesh = meshio.Mesh(snap.position.reshape(-1, 3), cells, point_data=_point_data(snap))
        meshio.write(path, mesh, file_format="vtu")
        written.append(path)
    points, quads = pipe_surface(diameter, length)
    pipe = folder / f"{stem}_pipe.vtu"
    meshio.write(pipe, meshio.Mesh(points, [("quad", quads)]), file_format="vtu")
    pvd = folder / f"{stem}.pvd"
    interval = record_interval(ds)
    times = [written_time(s.time, interval) for s in shots]
    _write_pvd(pvd, [(t, p.name) for t, p in zip(times, written, strict=True)])
    return [*written, pipe, pvd]


def _write_pvd(path: Path, entries: list[tuple[float, str]]) -> None:
    root = ET.Element("VTKFile", type="Collection", version="0.1", byte_order="LittleEndian")
    collection = ET.SubElement(root, "Collection")
    for time, name in entries:
        ET.SubElement(
            collection, "DataSet", timestep=repr(float(time)), group="", part="0", file=name
        )
    ET.indent(root)
    ET.ElementTree(root).write(path, encoding="utf-8", xml_declaration=True)


def read_pvd(path: str | os.PathLike[str]) -> list[tuple[float, Path]]:
    """The (time, file) entries of a ``.pvd`` collection, files relative to its folder."""
    source = Path(path)
    root = ET.parse(source).getroot()
    return [(float(d.get("timestep")), source.parent / d.get("file")) for d in root.iter("DataSet")]
