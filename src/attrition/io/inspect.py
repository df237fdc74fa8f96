"""A one-screen summary of a result file: what it is, its headline numbers, how it was made.

:func:`summary` turns a Dataset (as :func:`attrition.io.netcdf.write_dataset` wrote it) into text,
in this order:

* its title and its kind (:func:`kind`);
* its headline numbers, chosen by that kind (:func:`headline`): the D per restitution of the
  bend fits (the estimate the ``headline_D`` attribute names, its seed mean +- seed standard
  deviation and its ratio to the paper's), the D per dataset of the literature fits (with its
  standard error and D_fitted_over_reported, and "reported curve, not data" on each series whose
  ``kind`` is the paper's reported curve rather than measured points), the counts of runs and
  flags of the sweep summary, the best velocity, seed scatter and explained variances of the
  sweep laws, the rates (particle-steps per second, speed-ups), timings and errors of a
  benchmark, and for any other file its 0-d variables (and, for a literature series file, what
  kind of series it is);
* its provenance: package (``source``), git commit, config digest, creation time (the start of
  ``history``), equations and the ``complete`` flag;
* its dimensions, and its variables (coordinates first), each on one line with its dimensions,
  units and ``long_name``.

By default the summary fits one screen, :data:`LINES` lines: the variable listing (and, where
even that is not enough, the headline; the equations keep to one line) is capped, with a line
saying how many were left out and that ``full=True`` (the verb's ``--all``) shows them;
``full=True`` shows every variable, every headline row and every equation. (At a very small
width the wrapped title and dimensions alone can take more than the screen.)

Lines are kept within ``width`` without cutting a value: the title, a headline row or a list
that is too long is broken between its entries (or, failing that, between words) onto indented
continuation lines, and only descriptive text (a variable's ``long_name``, the list of
equations) is ever shortened, never inside a word that holds a digit. A value wider than the
width by itself (a git commit at a width of 30) runs past it rather than being cut.

Pure: no file is read here (the verb ``attrition inspect`` reads it, :mod:`attrition.cli.inspect`).
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Sequence
from typing import Final

import numpy as np
import xarray as xr

__all__ = [
    "KINDS",
    "LINES",
    "NOT_DATA",
    "REPORTED_CURVE",
    "WIDTH",
    "Row",
    "headline",
    "headline_name",
    "headline_rows",
    "kind",
    "shorten",
    "summary",
]

WIDTH: Final = 100
"""Default line width of the summary."""

LINES: Final = 40
"""Most lines of a summary (``file:`` line included) unless it is asked for in full."""

KINDS: Final = (
    "bend fits", "literature fits", "sweep summary", "sweep laws", "benchmark", "result",
)  # fmt: skip
"""What :func:`kind` can say a file is (``result``: none of the others)."""

REPORTED_CURVE: Final = "reported_curve"
"""The ``kind`` of a literature series that is the paper's reported curve (Eq. 3 at its reported
D) rather than measured points: :data:`attrition.literature.digitise.KIND_REPORTED` (not imported,
to keep the verb light; a test keeps the two equal)."""

NOT_DATA: Final = "reported curve, not data"
"""What the headline says of each fit (or series) of a reported curve."""

_BENCHMARK = re.compile(r"throughput|^cost_|error|^loop_rate$")  # which files are benchmarks
_RATES = re.compile(r"throughput|_rate$|speedup")  # the headline of a benchmark, in this order
_TIMINGS = re.compile(r"^cost_|seconds_per|run_time")
_ERRORS = re.compile(r"error")
_MAX_VALUES = 8  # a headline variable with more values is shown as its range
_MIN_LISTED = 5  # variables listed however long the headline
_ELLIPSIS = "..."

Row = tuple[str, ...]
"""A headline row: its entries, joined by "; " and broken only between them (or their words);
the leading spaces of the first entry indent it."""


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


# --- text that keeps its numbers whole ------------------------------------------------------


def shorten(text: str, room: int) -> str:
    """Descriptive ``text`` in at most ``room`` characters, ending in "..." where shortened.

    A word is cut only if it holds no digit (``"Eq. 3's"``, ``"0.95"`` and ``"x1000"`` are
    dropped whole rather than cut); a cut between words leaves a space before the "..." (where
    there is no room for it, a last word holding a digit is dropped too), so a number that ends
    the kept text reads as whole. Empty if not even "..." fits.
    """
    if len(text) <= room:
        return text
    if room < len(_ELLIPSIS):
        return ""
    cut = room - len(_ELLIPSIS)
    if text[cut] != " " and (cut == 0 or text[cut - 1] != " "):  # inside a word
        start = text.rfind(" ", 0, cut) + 1
        stop = text.find(" ", cut)
        word = text[start : len(text) if stop < 0 else stop]
        if not any(c.isdigit() for c in word):
            return text[:cut] + _ELLIPSIS
        cut = start
    kept = text[:cut].rstrip()
    if not kept:
        return _ELLIPSIS
    if len(kept) + 1 + len(_ELLIPSIS) <= room:
        return f"{kept} {_ELLIPSIS}"
    if not any(c.isdigit() for c in kept.rsplit(" ", 1)[-1]):
        return kept + _ELLIPSIS  # no number to be read as cut
    return shorten(text, room - 1)  # no room for the space: drop that word too


def _pack(pieces: Sequence[str], width: int, *, lead: str = "", indent: str = "    ") -> list[str]:
    """``pieces`` joined by spaces on lines of at most ``width`` (the first starting with
    ``lead``, the others with ``indent``), broken between pieces, and between the words of a
    piece only where it does not fit a line by itself: nothing is ever cut."""
    lines: list[str] = []
    line, empty = lead, True
    for piece in pieces:
        if len(line) + (0 if empty else 1) + len(piece) <= width:
            line, empty = (line + piece if empty else f"{line} {piece}"), False
            continue
        if len(indent) + len(piece) <= width and (not empty or line.strip()):
            lines.append(line.rstrip())  # on the next line (after the lead, if need be)
            line, empty = indent + piece, False
            continue
        for word in piece.split():  # too long for a line by itself: word by word
            if empty:
                line, empty = line + word, False
            elif len(line) + 1 + len(word) <= width:
                line += " " + word
            else:
                lines.append(line)
                line = indent + word
    lines.append(line)
    return lines


def _entries(parts: Sequence[str], separator: str) -> list[str]:
    """``parts`` as pieces for :func:`_pack`: each but the last ends in ``separator``."""
    return [f"{p}{separator}" for p in parts[:-1]] + list(parts[-1:])


def _render(row: Row, width: int, lead: str) -> list[str]:
    first = row[0]
    text = first.lstrip(" ")
    own = lead + first[: len(first) - len(text)]
    return _pack(_entries((text, *row[1:]), ";"), width, lead=own, indent=own + "    ")


# --- the headline of each kind --------------------------------------------------------------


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


def _units(var: xr.DataArray) -> str:
    """The units of ``var`` (none for text, nor for ``1``)."""
    units = str(var.attrs.get("units", ""))
    return "" if units in ("", "1") else units


def _bend(ds: xr.Dataset) -> list[Row]:
    name = headline_name(ds)
    std = f"{name}_seed_std"
    ratio = f"{name}_mean_over_paper"
    rows: list[Row] = [(f"{name} per restitution (seed mean +- seed std; / paper's D):",)]
    for k, e in enumerate(ds.restitution.values):
        row = ds.isel(restitution=k)
        text = f"  e = {_number(e)}: {name} = {_number(row[f'{name}_mean'])}"
        if std in ds:
            text += f" +- {_number(row[std])}"
        text += f" {ds[f'{name}_mean'].attrs.get('units', '')}".rstrip()
        parts = [text]
        if ratio in ds:
            parts.append(f"/ paper = {_number(row[ratio])}")
        if "seeds" in ds:
            parts.append(f"seeds {_number(row.seeds)}")
        rows.append(tuple(parts))
    return rows


def _reported_curves(ds: xr.Dataset) -> list[bool]:
    """Which series of a literature fits file are the paper's reported curve, from their
    ``kind`` (False for all where the file does not say)."""
    n = ds.sizes["dataset"]
    if "kind" not in ds.variables or ds["kind"].dims != ("dataset",):
        return [False] * n
    return [str(k) == REPORTED_CURVE for k in ds["kind"].values]


def _literature(ds: xr.Dataset) -> list[Row]:
    rows: list[Row] = [("D per dataset (diffusion fit, Eq. 3; +- standard error; / reported D):",)]
    reported = _reported_curves(ds)
    if any(reported):
        rows.append(
            (f"  {NOT_DATA}: a re-fit of the paper's own Eq. 3 curve at its reported D",
             "no measured points, so the fit gives that D back",)
        )  # fmt: skip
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
        parts = [text, f"/ reported = {_number(ds.D_fitted_over_reported.values[i])}"]
        if reported[i]:
            parts.append(NOT_DATA)
        rows.append(tuple(parts))
    return rows


def _sweep_summary(ds: xr.Dataset) -> list[Row]:
    points = int(np.prod([ds.sizes[d] for d in ds.has_run.dims]))
    rows: list[Row] = [(f"runs: {int(ds.has_run.sum())} of {points} grid points",)]
    flags = [
        str(n)
        for n, v in ds.data_vars.items()
        if v.attrs.get("flag_meanings") == "no yes" and n != "has_run"
    ]
    if flags:
        counts = ", ".join(f"{n} {int(ds[n].where(ds.has_run == 1).sum())}" for n in flags)
        rows.append((f"flags (runs with 1): {counts}",))
    name = headline_name(ds)
    if name in ds:
        finite = np.isfinite(ds[name].values)
        rows.append((f"{name} finite at {int(finite.sum())} runs",))
    return rows


def _per_entry(ds: xr.Dataset, name: str) -> list[tuple[str, object]]:
    """(label, value) of each element of a 1-d (or 0-d) variable, labelled by its coordinate."""
    var = ds[name]
    if var.ndim == 0:
        return [("", var.values)]
    dim = var.dims[0]
    labels = ds[dim].values if dim in ds.coords else range(var.sizes[dim])
    return [(_number(label), value) for label, value in zip(labels, var.values, strict=True)]


def _sweep_laws(ds: xr.Dataset) -> list[Row]:
    rows: list[Row] = []
    if "seed_scatter_log10" in ds:
        rows.append((f"seed scatter of log10 D: {_number(ds.seed_scatter_log10)}",))
    for label, value in _per_entry(ds, "best_velocity"):
        rows.append((f"best velocity ({label}): {_number(value)} m s-1",))
    rows.append(("variance of log10 D explained (R^2) per candidate:",))
    for label, value in _per_entry(ds, "variance_explained"):
        rows.append((f"  {label}: {_number(value)}",))
    return rows


def _values(ds: xr.Dataset, name: str) -> Row:
    """The values of variable ``name``, labelled by their coordinates (its range if many)."""
    var = ds[name]
    units = _units(var)
    tail = f" [{units}]" if units else ""
    values = np.asarray(var.values)
    if var.ndim == 0:
        return (f"{name} = {_number(values)} {units}".rstrip(),)
    if values.size <= _MAX_VALUES and var.ndim == 2 and var.dims[1] in ds.coords:
        rows, columns = var.dims  # one entry per row, the columns in the order the label gives
        order = " | ".join(_number(c) for c in ds[columns].values)
        parts = [
            f"{_label(ds, rows, i)}: " + " | ".join(_number(v) for v in values[i])
            for i in range(values.shape[0])
        ]
        parts[0] = f"{name}{tail}, {columns} = {order}: {parts[0]}"
        return tuple(parts)
    if values.size <= _MAX_VALUES:
        parts = []
        for index in np.ndindex(values.shape):
            label = ",".join(_label(ds, d, i) for d, i in zip(var.dims, index, strict=True))
            parts.append(f"{label}: {_number(values[index])}")
        parts[0] = f"{name}{tail}: {parts[0]}"
        return tuple(parts)
    numeric = values.dtype.kind in "fiu"
    finite = values[np.isfinite(values)] if numeric else values
    if not numeric or not finite.size:
        return (f"{name}{tail}: {values.size} values",)
    low, high = _number(finite.min()), _number(finite.max())
    return (f"{name}{tail}: {values.size} values, {low} .. {high}",)


def _benchmark(ds: xr.Dataset) -> list[Row]:
    names = [str(n) for n in ds.data_vars]
    chosen = [n for group in (_RATES, _TIMINGS, _ERRORS) for n in names if group.search(n)]
    return [_values(ds, n) for n in dict.fromkeys(chosen)]


def _scalars(ds: xr.Dataset) -> list[Row]:
    rows: list[Row] = []
    series = ds.attrs.get("kind")
    if series is not None and "series_id" in ds.attrs:  # a literature series file
        text = f"series {ds.attrs['series_id']}: kind {series}"
        rows.append((text, NOT_DATA) if str(series) == REPORTED_CURVE else (text,))
    rows += [_values(ds, str(n)) for n, v in ds.data_vars.items() if v.ndim == 0]
    return rows or [("(no 0-d variables)",)]


_HEADLINES: dict[str, Callable[[xr.Dataset], list[Row]]] = {
    "bend fits": _bend,
    "literature fits": _literature,
    "sweep summary": _sweep_summary,
    "sweep laws": _sweep_laws,
    "benchmark": _benchmark,
    "result": _scalars,
}


def headline_rows(ds: xr.Dataset) -> list[Row]:
    """The headline of the file, by its :func:`kind`, as rows of entries (see :data:`Row`)."""
    return _HEADLINES[kind(ds)](ds)


def headline(ds: xr.Dataset) -> list[str]:
    """The headline numbers of the file, by its :func:`kind`: one string per row, unbroken."""
    return ["; ".join(row) for row in headline_rows(ds)]


# --- the summary ----------------------------------------------------------------------------


def _variable_line(name: str, var: xr.DataArray, width: int) -> str:
    """``name(dims) [units] long_name`` within ``width``, shortening only the long_name."""
    dims = f"({', '.join(map(str, var.dims))})" if var.dims else "()"
    units = var.attrs.get("units")
    head = f"  {name}{dims}" + (f" [{units}]" if units is not None else "")
    long_name = " ".join(str(var.attrs.get("long_name", "")).split())
    text = shorten(long_name, width - len(head) - 1)
    return f"{head} {text}" if text else head


def _equations(text: str, width: int, full: bool) -> list[str]:
    """The equations line: whole (wrapped) if ``full``, else the equations that fit one line."""
    lead = "  equations: "
    if not text:
        return [f"{lead}(none)"]
    parts = [p.strip() for p in text.split("; ") if p.strip()]
    if full:
        return _pack(_entries(parts, ";"), width, lead=lead, indent=" " * len(lead))
    for k in range(len(parts), 0, -1):
        left = len(parts) - k
        shown = "; ".join(parts[:k]) + (f"; ... ({left} more; --all shows them)" if left else "")
        if len(lead) + len(shown) <= width:
            return [lead + shown]
    lines = [lead + (shorten(parts[0], width - len(lead)) or _ELLIPSIS)]
    if len(parts) > 1:
        more = f"({len(parts) - 1} more; --all shows them)".split()
        lines += _pack(more, width, lead=" " * len(lead), indent=" " * len(lead))
    return lines


def _more(left: int, what: str, width: int) -> list[str]:
    """The line(s) saying ``left`` ``what`` were left out, and that ``--all`` shows them."""
    return _pack(f"... {left} more {what} (--all shows them)".split(), width, lead="  ")


def _capped(rows: list[list[str]], room: int, what: str, width: int) -> tuple[list[str], int]:
    """Whole ``rows`` (each a list of lines) within ``room`` lines, the last saying how many
    rows were left out (``what``); and how many were."""
    if sum(map(len, rows)) <= room:
        return [line for row in rows for line in row], 0
    reserve = len(_more(len(rows), what, width))  # the longest such message
    kept: list[str] = []
    for k, row in enumerate(rows):
        if len(kept) + len(row) > room - reserve:
            left = len(rows) - k
            return [*kept, *_more(left, what, width)], left
        kept += row
    return kept, 0  # pragma: no cover (the rows did not fit, so one was left out)


def summary(ds: xr.Dataset, *, name: str = "", width: int = WIDTH, full: bool = False) -> str:
    """The summary of ``ds`` (``name``: the file it came from; its ``file:`` line is whole)
    within ``width`` columns (values are never cut, see the module docstring) and, unless
    ``full``, :data:`LINES` lines."""
    attrs = ds.attrs
    history = str(attrs.get("history", ""))
    created = history.split()[0] if history.strip() else "unknown"
    what = kind(ds)
    title = " ".join(str(attrs.get("title", "(no title)")).split())
    top = [f"file: {name}"] if name else []
    top += _pack(title.split(), width, lead="title: ", indent="  ")
    top += [f"kind: {what}", f"headline ({what}):"]
    rows = [_render(row, width, "  ") for row in headline_rows(ds)]
    provenance = [
        "provenance:",
        f"  source: {attrs.get('source', 'unknown')}",
        f"  git commit: {attrs.get('git_commit', 'unknown')}",
        f"  config sha256: {attrs.get('config_sha256', 'unknown')}",
        f"  created: {created}",
        *_equations(" ".join(str(attrs.get("equations", "")).split()), width, full),
        f"  complete: {attrs.get('complete', 'false')}",
    ]
    sizes = [f"{d}={n}" for d, n in ds.sizes.items()] or ["(none)"]
    dimensions = _pack(_entries(sizes, ","), width, lead="dimensions: ", indent="  ")
    variables = {**ds.coords, **ds.data_vars}
    listing = [[_variable_line(str(key), var, width)] for key, var in variables.items()]
    counts = f"{len(ds.coords)} coordinates, {len(ds.data_vars)} data"
    header = _pack(f"variables ({counts}):".split(), width, indent="  ")
    if full:
        body = [line for row in rows for line in row]
        listed = [line[0] for line in listing]
    else:
        worst = _pack(f"variables ({counts}; {len(listing)} listed):".split(), width, indent="  ")
        room = LINES - len(top) - len(provenance) - len(dimensions) - len(worst)
        least = min(len(listing), _MIN_LISTED)  # listed however long the headline
        if least < len(listing):
            least += len(_more(len(listing), "variables not listed", width))
        body, _ = _capped(rows, room - least, "headline rows", width)
        listed, left = _capped(listing, room - len(body), "variables not listed", width)
        if left:
            text = f"variables ({counts}; {len(listing) - left} listed):"
            header = _pack(text.split(), width, indent="  ")
    return "\n".join([*top, *body, *provenance, *dimensions, *header, *listed])
