"""Figures of the model stage: the series benchmark, the PDE verification, W' and its limits.

Figures are built on :class:`matplotlib.figure.Figure` directly (no pyplot state, no display).
"""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib.figure import Figure
from matplotlib.ticker import NullFormatter

__all__ = ["model_limits_figure", "pde_verification_figure", "series_benchmark_figure"]


def series_benchmark_figure(ds: xr.Dataset) -> Figure:
    """(a) relative error against D t per method; (b) run time against maximum error."""
    fig = Figure(figsize=(11, 4.5), layout="constrained")
    ax_error, ax_cost = fig.subplots(1, 2)
    floor = np.finfo(float).eps / 4  # exact zeros are drawn at the bottom of the axis
    for method in ds.evaluator.values:
        error = ds.relative_error.sel(evaluator=method)
        style = {"lw": 2.2, "color": "k"} if method == "exact" else {"lw": 1.2}
        ax_error.loglog(ds.tau, np.maximum(error, floor), label=str(method), **style)
    ax_error.axhline(np.finfo(float).eps, color="grey", ls=":", lw=1)
    ax_error.text(ds.tau[0], np.finfo(float).eps * 1.8, "machine epsilon", fontsize=8)
    ax_error.set(
        xlabel="dimensionless time D t",
        ylabel="relative error of W'",
        title="(a) truncated Eq. 3 vs exact evaluator",
    )
    ax_error.legend(fontsize=8)

    for method in ds.evaluator.values:
        row = ds.sel(evaluator=method)
        scaled = int(row.timed_elements) < ds.attrs["timing_array_size"]
        ax_cost.loglog(
            float(row.seconds_per_array),
            max(float(row.max_relative_error), floor),
            "o" if method == "exact" else "s",
            color="k" if method == "exact" else "tab:red",
            mfc="none" if scaled else None,
        )
        ax_cost.annotate(
            str(method),
            (float(row.seconds_per_array), float(row.max_relative_error)),
            textcoords="offset points",
            xytext=(6, 4),
            fontsize=8,
        )
    ax_cost.set(
        xlabel=f"run time for {ds.attrs['timing_array_size']:.0e} values [s] (open: scaled slice)",
        ylabel=f"max relative error, D t in [{float(ds.tau[0]):.0e}, {float(ds.tau[-1]):.0e}]",
        title="(b) cost against accuracy",
    )
    return fig


def pde_verification_figure(ds: xr.Dataset) -> Figure:
    """Error of the Eq. 1 solver against Eqs. 2-3 as the grid and step shrink, and its cost."""
    fig = Figure(figsize=(15, 4.5), layout="constrained")
    axes = fig.subplots(1, 3)
    variables = (
        ("max_error", "order_max_error"),
        ("attrited_fraction_error", "order_attrited_fraction"),
    )
    titles = ("(a) max |W - Eq. 2| at t_end", "(b) |W' - Eq. 3| at t_end")
    for ax, (variable, order), title in zip(axes, variables, titles, strict=False):
        for scheme in ds.scheme.values:
            finest = float(ds[order].sel(scheme=scheme)[-1])
            ax.loglog(
                ds.dx, ds[variable].sel(scheme=scheme), "o-", label=f"{scheme} (order {finest:.2f})"
            )
        reference = ds[variable].sel(scheme="crank_nicolson")
        ax.loglog(ds.dx, reference[0] * (ds.dx / ds.dx[0]) ** 2, "k:", label="slope 2")
        ax.set(xlabel="grid spacing dx", ylabel="error", title=title)
        ax.xaxis.set_minor_formatter(NullFormatter())
        ax.legend(fontsize=8)
    for scheme in ds.scheme.values:
        row = ds.sel(scheme=scheme)
        axes[2].loglog(row.run_time, row.max_error, "o-", label=str(scheme))
    axes[2].set(xlabel="run time [s]", ylabel="max |W - Eq. 2|", title="(c) cost against error")
    axes[2].legend(fontsize=8)
    fig.suptitle(
        f"Eq. 1 by finite differences against the exact Eqs. 2-3 at D t = {ds.attrs['tau_end']}: "
        f"CN with D dt = {ds.attrs['courant_cn']} dx, "
        f"FTCS at D dt/dx^2 = {ds.attrs['lambda_ftcs']}",
        fontsize=10,
    )
    return fig


def model_limits_figure(ds: xr.Dataset) -> Figure:
    """W'(D t) on log-log axes with its short-time limit (slope 1/2) and plateau 1/2."""
    fig = Figure(figsize=(7, 5), layout="constrained")
    ax = fig.subplots()
    tau = ds.tau
    ax.loglog(tau, ds.attrited_fraction, "k", lw=2.5, label="W'(D t), Eq. 3 (exact)")
    ax.loglog(
        tau, ds.short_time_limit, "tab:blue", ls="--", label="2 sqrt(D t / pi): Gwyn law, m = 1/2"
    )
    ax.axhline(float(ds.plateau), color="tab:green", ls="--", label="plateau W' = 1/2")
    ax.axhline(1.0, color="tab:red", ls=":", label="paper's stated limit 1 (a slip)")
    ax.loglog(
        tau,
        np.maximum(ds.naive_series_100, 1e-300),
        "tab:orange",
        lw=1,
        label="Eq. 3 truncated at n = 100 (slope 1 at small D t)",
    )
    ax.set(
        xlabel="dimensionless time D t",
        ylabel="attrited fraction W'",
        ylim=(float(ds.attrited_fraction[0]) / 10, 2),
        title="W' grows as sqrt(D t) (infinite initial rate) and tends to 1/2, not 1",
    )
    ax.legend(fontsize=8, loc="lower right")
    return fig
