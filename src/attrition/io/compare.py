"""Compare two ``results/`` trees file by file and variable by variable.

The check behind "the redesign gives the same numbers": every netCDF file of tree A is matched
with the file of tree B at the same relative path (after the ``renames`` of an old layout onto a
new one), and every data variable, coordinate and global attribute of the pair is compared.

What is left out, and why:

* provenance global attributes (:data:`PROVENANCE_ATTRIBUTES`): they say when, from which commit
  and with which parameters a file was made, not what it holds;
* timings (:data:`TIMING_NAMES`, :data:`TIMING_LONG_NAMES`): wall-clock measurements differ on
  every run. A variable or global attribute is a timing if its name matches one of the name
  globs, or (variables) its ``long_name`` matches one of the regular expressions. The rule is
  explicit and printed with every report, and callers extend it (``ignore``,
  ``ignore_long_names``).

Numbers are compared as stored (no CF decoding, so no fill or scale hides a bit): two arrays
are equal when ``|a - b| <= atol + rtol * |b|`` everywhere (``rtol = atol = 0``: bit for bit, NaN
equal to NaN in the same place). PNG figures are compared by size and pixels, for the report
only: a figure's bytes also depend on the plotting library, not only on the numbers drawn.
"""

from __future__ import annotations

import fnmatch
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

__all__ = [
    "PROVENANCE_ATTRIBUTES",
    "TIMING_LONG_NAMES",
    "TIMING_NAMES",
    "FileReport",
    "Item",
    "Rules",
    "TreeReport",
    "compare_datasets",
    "compare_pngs",
    "compare_trees",
    "format_report",
    "parse_rename",
]

PROVENANCE_ATTRIBUTES: tuple[str, ...] = (
    "config",
    "config_sha256",
    "developed_config_sha256",
    "run_identity_sha256",
    "git_commit",
    "history",
    "source",
)
"""Global attributes that record how a file was made (commit, time, parameters, their digests)."""

TIMING_NAMES: tuple[str, ...] = ("wall_seconds", "*_wall_seconds")
"""Name globs of timings (the ``wall_seconds`` global attribute of the simulation runs)."""

TIMING_LONG_NAMES: tuple[str, ...] = (
    r"wall[- ]clock",
    r"wall (time|seconds)",
    r"per (CPU )?second",
    r"seconds (per|of)",
    r"run time",
    r"\btimed\b",
)
"""Regular expressions (case-insensitive) on ``long_name`` that mark a variable as a timing:
wall time, throughput (per second), seconds per step, and sizes chosen from a timing (timed)."""


@dataclass(frozen=True)
class Rules:
    """What a comparison leaves out, and how close is equal."""

    ignore: tuple[str, ...] = ()
    ignore_long_names: tuple[str, ...] = ()
    rtol: float = 0.0
    atol: float = 0.0

    @property
    def names(self) -> tuple[str, ...]:
        return (*PROVENANCE_ATTRIBUTES, *TIMING_NAMES, *self.ignore)

    @property
    def long_names(self) -> tuple[str, ...]:
        return (*TIMING_LONG_NAMES, *self.ignore_long_names)

    def ignores(self, name: str, long_name: str = "") -> bool:
        if any(fnmatch.fnmatchcase(name, pattern) for pattern in self.names):
            return True
        return any(re.search(p, long_name, flags=re.IGNORECASE) for p in self.long_names)

    def describe(self) -> str:
        return (
            f"ignored names (globs): {', '.join(self.names)}\n"
            f"ignored long_names (regex): {', '.join(self.long_names)}\n"
            f"equal when |a - b| <= {self.atol:g} + {self.rtol:g} |b|"
        )


@dataclass(frozen=True)
class Item:
    """One compared variable or attribute (a global attribute's name starts with ``:``).

    ``status`` is ``identical``, ``close`` (within the tolerances), ``differs``, ``shape``,
    ``dtype``, ``only in A``, ``only in B`` or ``ignored``; ``detail`` says by how much."""

    name: str
    status: str
    detail: str = ""

    @property
    def ok(self) -> bool:
        return self.status in ("identical", "close", "ignored")


@dataclass
class FileReport:
    path: str
    items: list[Item] = field(default_factory=list)
    error: str = ""

    @property
    def ok(self) -> bool:
        return not self.error and all(item.ok for item in self.items)


@dataclass
class TreeReport:
    files: list[FileReport] = field(default_factory=list)
    figures: list[Item] = field(default_factory=list)
    only_in_a: list[str] = field(default_factory=list)
    only_in_b: list[str] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        """True when every compared file holds the same numbers and no file is missing.

        Figures are for the report only: they do not change this."""
        return not self.only_in_a and not self.only_in_b and all(f.ok for f in self.files)


def parse_rename(text: str) -> tuple[re.Pattern[str], str]:
    """``OLD=NEW``: a regular expression on tree A's relative paths (matched whole) and its
    replacement (``\\1`` for groups), e.g. ``dem/bend_(.*)=bend/bend_\\1``."""
    old, sep, new = text.partition("=")
    if not sep or not old:
        raise ValueError(f"--rename {text!r}: expected OLD=NEW")
    return re.compile(old), new


def _renamed(path: str, renames: Sequence[tuple[re.Pattern[str], str]]) -> str:
    for pattern, replacement in renames:
        if pattern.fullmatch(path):
            return pattern.sub(replacement, path, count=1)
    return path


def _difference(a: np.ndarray, b: np.ndarray, rules: Rules) -> tuple[str, str]:
    if a.dtype.kind not in "fiuc" or b.dtype.kind not in "fiuc":
        same = a.shape == b.shape and bool(np.all(a == b))
        return ("identical", "") if same else ("differs", "non-numeric values differ")
    kind = complex if "c" in (a.dtype.kind, b.dtype.kind) else np.float64
    x, y = a.astype(kind), b.astype(kind)
    both_nan = np.isnan(x) & np.isnan(y)
    same_inf = np.isinf(x) & (x == y)
    if np.array_equal(a, b, equal_nan=a.dtype.kind in "fc"):
        return "identical", ""
    with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
        gap = np.where(both_nan | same_inf, 0.0, np.abs(x - y))
        gap = np.where(np.isnan(gap), np.inf, gap)
        scale = np.abs(y)
        relative = np.where(gap == 0.0, 0.0, gap / np.where(scale > 0, scale, np.nan))
        relative = np.where(np.isnan(relative), np.inf, relative)
    count = int(np.count_nonzero(gap))
    detail = (
        f"max abs diff {float(gap.max()):.3g}, max rel diff {float(relative.max()):.3g} "
        f"({count} of {gap.size} elements differ)"
    )
    within = bool(np.all(gap <= rules.atol + rules.rtol * scale))
    return ("close" if within else "differs"), detail


def _compare_variable(name: str, a: xr.Variable, b: xr.Variable, rules: Rules) -> Item:
    if a.dims != b.dims or a.shape != b.shape:
        return Item(name, "shape", f"{a.sizes} vs {b.sizes}")
    if a.dtype != b.dtype and not (a.dtype.kind in "OUS" and b.dtype.kind in "OUS"):
        return Item(name, "dtype", f"{a.dtype} vs {b.dtype}")
    status, detail = _difference(np.asarray(a.values), np.asarray(b.values), rules)
    changed = sorted(
        k for k in set(a.attrs) | set(b.attrs) if not _same(a.attrs.get(k), b.attrs.get(k))
    )
    if changed and status in ("identical", "close"):
        return Item(name, "differs", f"attributes differ: {', '.join(changed)}")
    if changed:
        detail += f"; attributes differ: {', '.join(changed)}"
    return Item(name, status, detail)


def _same(a: Any, b: Any) -> bool:
    try:
        return bool(np.array_equal(np.asarray(a), np.asarray(b), equal_nan=True))
    except TypeError:  # strings and objects: no NaN to match
        return bool(np.array_equal(np.asarray(a), np.asarray(b)))


def compare_datasets(a: xr.Dataset, b: xr.Dataset, rules: Rules = Rules()) -> list[Item]:
    """Every variable (data and coordinate) and global attribute of ``a`` against ``b``."""
    items = []
    variables_a = {str(k): v.variable for k, v in {**a.coords, **a.data_vars}.items()}
    variables_b = {str(k): v.variable for k, v in {**b.coords, **b.data_vars}.items()}
    for name in sorted(set(variables_a) | set(variables_b)):
        va, vb = variables_a.get(name), variables_b.get(name)
        long_name = str((va if va is not None else vb).attrs.get("long_name", ""))
        if rules.ignores(name, long_name):
            items.append(Item(name, "ignored", long_name))
        elif va is None or vb is None:
            items.append(Item(name, "only in B" if va is None else "only in A"))
        else:
            items.append(_compare_variable(name, va, vb, rules))
    for key in sorted(set(a.attrs) | set(b.attrs)):
        name = f":{key}"
        if rules.ignores(key):
            continue
        if key not in a.attrs or key not in b.attrs:
            items.append(Item(name, "only in B" if key not in a.attrs else "only in A"))
        elif _same(a.attrs[key], b.attrs[key]):
            items.append(Item(name, "identical"))
        else:
            items.append(Item(name, "differs", f"{a.attrs[key]!r} vs {b.attrs[key]!r}"))
    return items


def _open(path: Path) -> xr.Dataset:
    with xr.open_dataset(path, engine="netcdf4", decode_cf=False) as ds:
        return ds.load()


def compare_pngs(a: Path, b: Path) -> str:
    """'identical bytes', 'same pixels', or how the two images differ (size, pixels)."""
    from PIL import Image

    if a.read_bytes() == b.read_bytes():
        return "identical bytes"
    with Image.open(a) as image_a, Image.open(b) as image_b:
        if image_a.size != image_b.size:
            return f"size {image_a.size} vs {image_b.size}"
        pa = np.asarray(image_a.convert("RGBA"))
        pb = np.asarray(image_b.convert("RGBA"))
    differ = int(np.count_nonzero(np.any(pa != pb, axis=-1)))
    return (
        "same pixels" if differ == 0 else f"{differ} of {pa.shape[0] * pa.shape[1]} pixels differ"
    )


def _files(root: Path, suffix: str) -> list[str]:
    return sorted(
        str(p.relative_to(root))
        for p in root.rglob(f"*{suffix}")
        if p.is_file() and not any(part.startswith(".") for part in p.relative_to(root).parts)
    )


def compare_trees(
    a: Path,
    b: Path,
    *,
    rules: Rules = Rules(),
    renames: Iterable[tuple[re.Pattern[str], str]] = (),
    figures: bool = True,
) -> TreeReport:
    """Every netCDF (and PNG) file of tree ``a`` against tree ``b``.

    ``renames`` map ``a``'s relative paths onto ``b``'s (the first whole match applies), so that a
    results tree of the old layout compares with one of the new. Hidden files (checkpoints,
    temporary files) are left out.
    """
    renames = list(renames)
    report = TreeReport()
    for suffix in (".nc", ".png") if figures else (".nc",):
        in_a = {_renamed(p, renames): p for p in _files(a, suffix)}
        in_b = set(_files(b, suffix))
        report.only_in_a += [in_a[k] for k in sorted(set(in_a) - in_b)]
        report.only_in_b += sorted(in_b - set(in_a))
        for key in sorted(set(in_a) & in_b):
            label = key if in_a[key] == key else f"{in_a[key]} -> {key}"
            if suffix == ".png":
                status = compare_pngs(a / in_a[key], b / key)
                same = status in ("identical bytes", "same pixels")
                report.figures.append(Item(label, "identical" if same else "differs", status))
                continue
            file_report = FileReport(label)
            try:
                file_report.items = compare_datasets(_open(a / in_a[key]), _open(b / key), rules)
            except (OSError, ValueError) as exc:
                file_report.error = f"cannot read: {exc}"
            report.files.append(file_report)
    return report


def format_report(report: TreeReport, rules: Rules, *, verbose: bool = False) -> str:
    """The report as text: the rules, each file with its differing (or, verbose, every) item."""
    lines = [rules.describe(), ""]
    for file_report in report.files:
        verdict = "identical" if file_report.ok else "DIFFERS"
        lines.append(f"{file_report.path}: {verdict}")
        if file_report.error:
            lines.append(f"    {file_report.error}")
        for item in file_report.items:
            if verbose or not item.ok:
                lines.append(
                    f"    {item.name}: {item.status}" + (f" ({item.detail})" * bool(item.detail))
                )
    for path in report.only_in_a:
        lines.append(f"{path}: only in A")
    for path in report.only_in_b:
        lines.append(f"{path}: only in B")
    if report.figures:
        lines.append("figures (report only):")
        lines += [f"    {f.name}: {f.detail}" for f in report.figures]
    same = sum(f.ok for f in report.files)
    lines.append(
        f"{same} of {len(report.files)} netCDF files identical"
        + (f" within rtol {rules.rtol:g}, atol {rules.atol:g}" if rules.rtol or rules.atol else "")
        + f"; {len(report.only_in_a)} only in A, {len(report.only_in_b)} only in B"
    )
    return "\n".join(lines)
