"""Self-describing netCDF results: CF-style attributes, provenance, atomic writes.

Every result of the pipeline goes through :func:`write_dataset` and comes back through
:func:`read_dataset`. A written file carries, as global attributes:

``Conventions``, ``title``, ``source`` (package and version), ``git_commit`` (with ``-dirty`` if the
working tree had changes; ``unknown`` outside a git checkout), ``config`` (the parameters that made
the file, as JSON), ``config_sha256`` (their digest), ``equations`` (paper equations used),
``history`` (creation time, UTC) and ``complete = "true"``.

The file is first written to a temporary name in the same folder, then renamed over the target,
so a killed job never leaves a half-written file under the final name; a write that fails removes
its temporary file, and the next write of the same output removes those a killed job left. A file
that cannot be read (truncated, not netCDF) is refused in one line naming it
(:class:`ProvenanceError`, an :class:`attrition.io.errors.InputError`).
"""

from __future__ import annotations

import dataclasses
import datetime as _dt
import glob
import hashlib
import json
import os
import subprocess
import tempfile
from collections.abc import Iterable, Mapping, Sequence
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr
from numpy.typing import ArrayLike

from attrition.io.errors import InputError

__all__ = [
    "ProvenanceError",
    "config_digest",
    "config_json",
    "git_commit",
    "package_version",
    "parameters",
    "provenance_attributes",
    "read_dataset",
    "remove_dataset",
    "temporary_files",
    "text_variable",
    "variable",
    "write_dataset",
]

CONVENTIONS = "CF-1.10"


class ProvenanceError(InputError):
    """A dataset lacks the attributes that make it self-describing, or cannot be read."""


def package_version() -> str:
    try:
        return metadata.version("attrition")
    except metadata.PackageNotFoundError:  # running from a source tree that was not installed
        return "0+unknown"


def git_commit(directory: str | os.PathLike[str] | None = None) -> str:
    """The commit of the checkout that holds this package (or ``directory``), or ``unknown``."""
    where = Path(directory) if directory is not None else Path(__file__).resolve().parent
    try:
        commit = subprocess.run(
            ["git", "rev-parse", "HEAD"], cwd=where, capture_output=True, text=True, check=True
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no"],
            cwd=where,
            capture_output=True,
            text=True,
            check=True,
        ).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return commit + ("-dirty" if dirty else "")


def variable(
    dims: str | Sequence[str],
    values: ArrayLike,
    units: str,
    long_name: str,
    **attrs: Any,
) -> xr.Variable:
    """One described variable: ``dims`` (a name or names), ``values``, CF ``units`` and
    ``long_name``, and any further attributes (``description``, ``standard_name``...).

    Every numeric variable of a result is built with this, so none leaves undescribed.
    """
    names = (dims,) if isinstance(dims, str) else tuple(dims)
    return xr.Variable(names, values, {"units": units, "long_name": long_name, **attrs})


def text_variable(
    dims: str | Sequence[str], values: ArrayLike, long_name: str, **attrs: Any
) -> xr.Variable:
    """One described variable of text (labels, messages): ``dims``, ``values`` and a
    ``long_name`` (text has no units), and any further attributes."""
    names = (dims,) if isinstance(dims, str) else tuple(dims)
    return xr.Variable(names, values, {"long_name": long_name, **attrs})


def _jsonable(value: Any) -> Any:
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        from attrition.io.settings import as_config

        return _jsonable(as_config(value))
    if isinstance(value, Mapping):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_jsonable(v) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, Path):
        return str(value)
    return value


def config_json(config: Mapping[str, Any] | None) -> str:
    """Canonical JSON of a parameter mapping: sorted keys, so equal configs give equal text."""
    return json.dumps(_jsonable(config or {}), sort_keys=True, separators=(",", ":"))


def config_digest(config: Mapping[str, Any] | None) -> str:
    """SHA-256 of :func:`config_json`."""
    return hashlib.sha256(config_json(config).encode()).hexdigest()


def provenance_attributes(
    *,
    title: str,
    config: Mapping[str, Any] | None = None,
    equations: Iterable[str] = (),
) -> dict[str, str]:
    """The global attributes that :func:`write_dataset` adds to every file."""
    now = _dt.datetime.now(_dt.UTC).replace(microsecond=0).isoformat()
    return {
        "Conventions": CONVENTIONS,
        "title": title,
        "institution": "attrition study pipeline (reproduction of Lim & Wang 2005)",
        "source": f"attrition {package_version()}",
        "references": (
            "Lim, E. W. C.; Wang, C.-H. Granular Attrition as a Diffusion Phenomenon. "
            "AIChE Annual Meeting, Cincinnati, 2005."
        ),
        "git_commit": git_commit(),
        "config": config_json(config),
        "config_sha256": config_digest(config),
        "equations": "; ".join(equations),
        "history": f"{now} created by attrition {package_version()}",
        "complete": "true",
    }


def _check_variables_described(ds: xr.Dataset, path: Path) -> None:
    missing = [
        str(name)
        for name, var in {**ds.data_vars, **ds.coords}.items()
        if var.dtype.kind in "fiu" and not ({"units", "long_name"} <= set(var.attrs))
    ]
    if missing:
        raise ProvenanceError(
            f"{path}: numeric variables without both 'units' and 'long_name': {', '.join(missing)}"
        )


def write_dataset(
    ds: xr.Dataset,
    path: str | os.PathLike[str],
    *,
    title: str,
    config: Mapping[str, Any] | None = None,
    equations: Iterable[str] = (),
) -> Path:
    """Write ``ds`` to ``path`` atomically, with provenance attributes added.

    Every numeric variable and coordinate must carry ``units`` and ``long_name`` (CF-style);
    a dataset that does not is refused, so that no result leaves without saying what it holds.
    Returns the path written.
    """
    target = Path(path)
    _check_variables_described(ds, target)
    target.parent.mkdir(parents=True, exist_ok=True)
    out = ds.copy()
    out.attrs = {
        **ds.attrs,
        **provenance_attributes(title=title, config=config, equations=equations),
    }
    for left in temporary_files(target):  # of a write killed before it could remove them
        left.unlink(missing_ok=True)
    try:
        handle, temporary = tempfile.mkstemp(
            prefix=f".{target.name}.", suffix=_TEMPORARY_SUFFIX, dir=target.parent
        )
    except OSError as exc:
        raise _naming(exc, target) from None
    os.close(handle)
    try:
        out.to_netcdf(temporary, engine="netcdf4")
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(temporary, 0o666 & ~umask)  # mkstemp makes 0600; results are for everyone
        os.replace(temporary, target)
    except OSError as exc:
        Path(temporary).unlink(missing_ok=True)
        raise _naming(exc, target) from None
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise
    return target


_TEMPORARY_SUFFIX = ".tmp.nc"


def _naming(exc: OSError, target: Path) -> OSError:
    """``exc`` naming the output ``target`` rather than its temporary file."""
    return type(exc)(exc.errno, exc.strerror or str(exc), str(target))


def temporary_files(path: str | os.PathLike[str]) -> list[Path]:
    """The temporary files of :func:`write_dataset` for the output ``path`` now in its folder
    (left by a write that was killed)."""
    target = Path(path)
    if not target.parent.is_dir():
        return []
    return sorted(target.parent.glob(f".{glob.escape(target.name)}.*{_TEMPORARY_SUFFIX}"))


def read_dataset(path: str | os.PathLike[str]) -> xr.Dataset:
    """Load a file written by :func:`write_dataset` into memory, checking that it is complete."""
    source = Path(path)
    if not source.is_file():
        raise FileNotFoundError(f"{source}: no such result file")
    try:
        with xr.open_dataset(source, engine="netcdf4") as ds:
            loaded = ds.load()
    except Exception as exc:  # netCDF4 and HDF5 raise OSError, AttributeError... on corrupt files
        reason = (getattr(exc, "strerror", None) or str(exc) or type(exc).__name__).splitlines()[0]
        raise ProvenanceError(
            f"{source}: cannot be read as a netCDF result (truncated, damaged or not netCDF: "
            f"{type(exc).__name__}: {reason})"
        ) from None
    if loaded.attrs.get("complete") != "true":
        raise ProvenanceError(f"{source}: not marked complete; it was not written by attrition")
    return loaded


def parameters(ds: xr.Dataset) -> dict[str, Any]:
    """The parameters recorded in a dataset's ``config`` attribute."""
    return json.loads(ds.attrs.get("config", "{}"))


def remove_dataset(path: str | os.PathLike[str]) -> None:
    """Remove the file ``path`` (if there) and any temporary file of a write of it
    (:func:`temporary_files`): a checkpoint once the run it continues is written."""
    for name in (Path(path), *temporary_files(path)):
        name.unlink(missing_ok=True)
