"""The D tables of the study report: the fits of the literature and the bend, and the sweep's D.

:func:`d_table` turns a fits or sweep-summary Dataset into a table (a :class:`pandas.DataFrame`,
one row per literature series, per restitution of the bend, or per sweep grid point), and
:func:`write_table` writes it as HTML (for the report, ``snakemake --report``) or CSV, by the
suffix of the file. Which table a file gives follows its kind (:func:`attrition.io.inspect.kind`).
"""

from __future__ import annotations

import html
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr

from attrition.io.inspect import headline_name, kind

__all__ = ["TABLE_KINDS", "d_table", "write_table"]

TABLE_KINDS = ("literature fits", "bend fits", "sweep summary")
"""The kinds of file that have a D table."""


def _diffusion(ds: xr.Dataset, name: str) -> np.ndarray:
    var = ds[name]
    pick = {}
    if "model" in var.dims and "diffusion" in ds.model.values:
        pick["model"] = "diffusion"
    if "parameter" in var.dims and "D" in ds.parameter.values:
        pick["parameter"] = "D"
    return np.asarray(var.sel(pick).values, dtype=float)


def _literature(ds: xr.Dataset) -> pd.DataFrame:
    table = {"dataset": [str(d) for d in ds.dataset.values]}
    if "kind" in ds.coords:
        table["kind"] = [str(k) for k in ds.kind.values]
    table["D (s-1)"] = _diffusion(ds, "value")
    table["stderr (s-1)"] = _diffusion(ds, "stderr")
    if "reported_D" in ds:
        table["reported D (s-1)"] = ds.reported_D.values
    table["D / reported"] = ds.D_fitted_over_reported.values
    if "n_points" in ds:
        table["points"] = ds.n_points.values
    return pd.DataFrame(table)


def _bend(ds: xr.Dataset) -> pd.DataFrame:
    name = headline_name(ds)
    table = {"restitution": ds.restitution.values, f"{name} mean (s-1)": ds[f"{name}_mean"].values}
    for column, var in (
        (f"{name} seed std (s-1)", f"{name}_seed_std"),
        ("paper D (s-1)", "paper_D"),
        (f"{name} / paper", f"{name}_mean_over_paper"),
        ("seeds", "seeds"),
        ("seeds fitted", "seeds_fitted"),
    ):
        if var in ds:
            table[column] = ds[var].values
    return pd.DataFrame(table)


def _sweep(ds: xr.Dataset) -> pd.DataFrame:
    name = headline_name(ds)
    columns = [v for v in ("has_run", "attrites", "conveys", "completed", name) if v in ds]
    frame = ds[columns].to_dataframe().reset_index()
    keep = [c for c in frame.columns if c in (*ds.has_run.dims, *columns)]
    return frame[keep].rename(columns={name: f"{name} (s-1)"})


def d_table(ds: xr.Dataset) -> pd.DataFrame:
    """The D table of a literature fits, bend fits or sweep summary file."""
    what = kind(ds)
    if what == "literature fits":
        return _literature(ds)
    if what == "bend fits":
        return _bend(ds)
    if what == "sweep summary":
        return _sweep(ds)
    raise ValueError(f"no D table for a file of kind {what!r} (only {', '.join(TABLE_KINDS)})")


def write_table(table: pd.DataFrame, path: Path, *, title: str, source: str = "") -> Path:
    """Write ``table`` as ``.html`` (a small page: title, the source file, the table) or
    ``.csv``."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.suffix == ".csv":
        table.to_csv(path, index=False)
        return path
    if path.suffix != ".html":
        raise ValueError(f"{path}: a table is written as .html or .csv")
    body = table.to_html(index=False, float_format=lambda x: f"{x:.4g}", na_rep="NaN", border=0)
    note = f"<p>from <code>{html.escape(source)}</code></p>\n" if source else ""
    path.write_text(
        "<!DOCTYPE html>\n<html><head><meta charset='utf-8'>"
        f"<title>{html.escape(title)}</title>\n"
        "<style>body{font-family:sans-serif} table{border-collapse:collapse}"
        " td,th{padding:2px 8px;border-bottom:1px solid #ccc;text-align:right}</style>"
        f"</head>\n<body><h3>{html.escape(title)}</h3>\n{note}{body}\n</body></html>\n"
    )
    return path
