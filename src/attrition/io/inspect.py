"""A one-screen summary of a result file: what it is, how it was made, what it holds.

:func:`summary` turns a Dataset (as :func:`attrition.io.netcdf.write_dataset` wrote it) into text:

* its title, and its provenance: package (``source``), git commit, config digest, creation time
  (the start of ``history``), equations and the ``complete`` flag;
* its dimensions, and every variable (coordinates first) on one line with its dimensions, units
  and ``long_name``, cut to ``width`` characters;
* its headline numbers, chosen by what the file holds (:func:`kind`): the D per restitution of
  the bend fits (the estimate the ``headline_D`` attribute names, its seed mean +- seed standard
  deviation and its ratio to the paper's), the D per dataset of the literature fits (with its
  standard error and D_fitted_over_reported), the counts of runs and flags of the sweep summary,
  the best velocity, seed scatter and explained variances of the sweep laws, the timings and
  errors of a benchmark, and for any other file its 0-d variables.

Pure: no file is read here (the verb ``attrition inspect`` reads it, :mod:`attrition.cli.inspect`).
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable

import numpy as np
import xarray as xr

__all__ = ["KINDS", "headline", "headline_name", "kind", "summary"]

WIDTH = 100
"""Default line width of the summary."""

KINDS = ("bend fits", "literature fits", "sweep summary", "sweep laws", "benchmark", "result")
"""What :func:`kind` can say a file is (``result``: none of the others)."""

_BENCHMARK = re.compile(r"throughput|^cost_|error")
_MAX_VALUES = 8  # a benchmark variable with more values is shown as its range


def _is_benchmark_variable(name: str) -> bool:
    return bool(_BENCHMARK.search(name))


def headline_name(ds: xr.Dataset) -> str:
    """The D the ``headline_D`` attribute names (``D_rise: ...`` gives ``D_rise``)."""
    return str(ds.attrs.get("headline_D", "D")).split(":")[0].strip()


def kind(ds: xr.Dataset) -> str:
    """Which of :data:`KINDS` the file is, from the variables it holds."""
    if "has_run" in ds and "velocity" in ds.dims:
        return "sweep summary"
    if "variance_explained" in ds and "best_velocity" in ds:
        return "sweep laws"
    if "restitution" in ds.dims and f"{headline_name(ds)}_mean" in ds:
        return "bend fits"
    if "D_fitted_over_reported" in ds and "dataset" in ds.dims:
        return "literature fits"
    if any(_is_benchmark_variable(str(name)) for name in ds.data_vars):
        return "benchmark"
    return "result"


def _number(value: object) -> str:
    try:
        x = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        return str(value)
    if math.isnan(x):
        return "NaN"
    if float(x).is_integer() and abs(x) < 1e9:
        return str(int(x))
    return f"{x:.4g}"


def _label(ds: xr.Dataset, dim: str, i: int) -> str:
    if dim in ds.coords:
        return f"{dim}={_number(ds[dim].values[i])}"
    return f"{dim}={i}"


def _bend(ds: xr.Dataset) -> list[str]:
    name = headline_name(ds)
    std = f"{name}_seed_std"
    ratio = f"{name}_mean_over_paper"
    lines = [f"{name} per restitution (seed mean +- seed std; / paper's D):"]
    for k, e in enumerate(ds.restitution.values):
        row = ds.isel(restitution=k)
        text = f"  e = {_number(e)}: {name} = {_number(row[f'{name}_mean'])}"
        if std in ds:
            text += f" +- {_number(row[std])}"
        text += f" {ds[f'{name}_mean'].attrs.get('units', '')}".rstrip()
        if ratio in ds:
            text += f"; / paper = {_number(row[ratio])}"
        if "seeds" in ds:
            text += f"; seeds {_number(row.seeds)}"
        lines.append(text)
    return lines


def _literature(ds: xr.Dataset) -> list[str]:
    lines = ["D per dataset (diffusion fit, Eq. 3; +- standard error; / reported D):"]
    pick = {}
    if "model" in ds.dims and "diffusion" in ds.model.values:
        pick["model"] = "diffusion"
    if "parameter" in ds.dims and "D" in ds.parameter.values:
        pick["parameter"] = "D"
    value = ds["value"].sel(pick) if "value" in ds else None
    stderr = ds["stderr"].sel(pick) if "stderr" in ds else None
    for i, dataset in enumerate(ds.dataset.values):
        text = f"  {dataset}:"
        if value is not None and value.ndim == 1:
            text += f" D = {_number(value.values[i])}"
            if stderr is not None and stderr.ndim == 1:
                text += f" +- {_number(stderr.values[i])}"
            text += " s-1"
        text += f"; / reported = {_number(ds.D_fitted_over_reported.values[i])}"
        lines.append(text)
    return lines


def _sweep_summary(ds: xr.Dataset) -> list[str]:
    points = int(np.prod([ds.sizes[d] for d in ds.has_run.dims]))
    lines = [f"runs: {int(ds.has_run.sum())} of {points} grid points"]
    flags = [
        str(n)
        for n, v in ds.data_vars.items()
        if v.attrs.get("flag_meanings") == "no yes" and n != "has_run"
    ]
    if flags:
        counts = ", ".join(f"{n} {int(ds[n].where(ds.has_run == 1).sum())}" for n in flags)
        lines.append(f"flags (runs with 1): {counts}")
    name = headline_name(ds)
    if name in ds:
        finite = np.isfinite(ds[name].values)
        lines.append(f"{name} finite at {int(finite.sum())} runs")
    return lines


def _per_entry(ds: xr.Dataset, name: str) -> list[tuple[str, object]]:
    """(label, value) of each element of a 1-d (or 0-d) variable, labelled by its coordinate."""
    var = ds[name]
    if var.ndim == 0:
        return [("", var.values)]
    dim = var.dims[0]
    labels = ds[dim].values if dim in ds.coords else range(var.sizes[dim])
    return [(_number(label), value) for label, value in zip(labels, var.values, strict=True)]


def _sweep_laws(ds: xr.Dataset) -> list[str]:
    lines = []
    if "seed_scatter_log10" in ds:
        lines.append(f"seed scatter of log10 D: {_number(ds.seed_scatter_log10)}")
    for label, value in _per_entry(ds, "best_velocity"):
        lines.append(f"best velocity ({label}): {_number(value)} m s-1")
    lines.append("variance of log10 D explained (R^2) per candidate:")
    for label, value in _per_entry(ds, "variance_explained"):
        lines.append(f"  {label}: {_number(value)}")
    return lines


def _values(ds: xr.Dataset, name: str) -> str:
    var = ds[name]
    units = str(var.attrs.get("units", ""))
    tail = f" {units}" if units and units != "1" else ""
    values = np.asarray(var.values)
    if var.ndim == 0:
        return f"{name} = {_number(values)}{tail}"
    if values.size <= _MAX_VALUES:
        parts = []
        for index in np.ndindex(values.shape):
            label = ",".join(_label(ds, d, i) for d, i in zip(var.dims, index, strict=True))
            parts.append(f"{label}: {_number(values[index])}")
        return f"{name}{tail}: " + "; ".join(parts)
    numeric = values.dtype.kind in "fiu"
    finite = values[np.isfinite(values)] if numeric else values
    if not numeric or not finite.size:
        return f"{name}{tail}: {values.size} values"
    return f"{name}{tail}: {values.size} values, {_number(finite.min())} .. {_number(finite.max())}"


def _benchmark(ds: xr.Dataset) -> list[str]:
    return [_values(ds, str(n)) for n in ds.data_vars if _is_benchmark_variable(str(n))]


def _scalars(ds: xr.Dataset) -> list[str]:
    lines = [_values(ds, str(n)) for n, v in ds.data_vars.items() if v.ndim == 0]
    return lines or ["(no 0-d variables)"]


_HEADLINES: dict[str, Callable[[xr.Dataset], list[str]]] = {
    "bend fits": _bend,
    "literature fits": _literature,
    "sweep summary": _sweep_summary,
    "sweep laws": _sweep_laws,
    "benchmark": _benchmark,
    "result": _scalars,
}


def headline(ds: xr.Dataset) -> list[str]:
    """The headline numbers of the file, by its :func:`kind`."""
    return _HEADLINES[kind(ds)](ds)


def _cut(line: str, width: int) -> str:
    return line if len(line) <= width else line[: max(width - 3, 0)] + "..."


def _variable_line(name: str, var: xr.DataArray) -> str:
    dims = f"({', '.join(map(str, var.dims))})" if var.dims else "()"
    units = var.attrs.get("units")
    text = f"  {name}{dims}"
    if units is not None:
        text += f" [{units}]"
    long_name = var.attrs.get("long_name")
    if long_name:
        text += f" {long_name}"
    return text


def summary(ds: xr.Dataset, *, name: str = "", width: int = WIDTH) -> str:
    """The summary of ``ds`` (``name``: the file it came from) as lines of at most ``width``."""
    attrs = ds.attrs
    history = str(attrs.get("history", ""))
    created = history.split()[0] if history.strip() else "unknown"
    equations = str(attrs.get("equations", "")) or "(none)"
    what = kind(ds)
    lines = [
        f"title: {attrs.get('title', '(no title)')}",
        f"kind: {what}",
        "provenance:",
        f"  source: {attrs.get('source', 'unknown')}",
        f"  git commit: {attrs.get('git_commit', 'unknown')}",
        f"  config sha256: {attrs.get('config_sha256', 'unknown')}",
        f"  created: {created}",
        f"  equations: {equations}",
        f"  complete: {attrs.get('complete', 'false')}",
    ]
    sizes = ", ".join(f"{d}={n}" for d, n in ds.sizes.items()) or "(none)"
    lines.append(f"dimensions: {sizes}")
    lines.append(f"variables ({len(ds.coords)} coordinates, {len(ds.data_vars)} data):")
    for key, var in {**ds.coords, **ds.data_vars}.items():
        lines.append(_variable_line(str(key), var))
    lines.append(f"headline ({what}):")
    lines += [f"  {line}" for line in headline(ds)]
    header = [f"file: {name}"] if name else []  # whole, however long
    return "\n".join([*header, *(_cut(line, width) for line in lines)])
