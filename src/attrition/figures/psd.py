"""The figure of ``attrition fit-psd``: measured size distributions against Eq. 1 at the fitted D.

A function of the fit-psd Dataset (:func:`attrition.fitting.psd.psd_dataset`) that returns a
:class:`matplotlib.figure.Figure` (no pyplot state).
"""

from __future__ import annotations

import textwrap

import numpy as np
import xarray as xr
from matplotlib.figure import Figure
from matplotlib.ticker import NullFormatter

from attrition.model import initial_profile

__all__ = ["psd_figure"]

_DENSE = 400  # points of each fitted line


def psd_figure(fit: xr.Dataset) -> Figure:
    """(a) The measured cumulative distributions W(d, t) (markers), one colour per time, and
    Eq. 1 solved from the t = 0 distribution at the fitted D (lines); (b) the residuals,
    measured - fitted, per time (solid), and those of the population balance (dashed, also in
    (a)) where it was fitted. The size axis is logarithmic when the sizes span more than a
    decade; the verdicts and the AIC comparison head the figure (and "SYNTHETIC DATA" where
    the input says it is synthetic)."""
    fig = Figure(figsize=(12, 4.8), layout="constrained")
    ax, rx = fig.subplots(1, 2)
    x, d0 = fit.x.values, float(fit.d0)
    size = fit["size"].values
    measured = fit.measured_W.values
    start = np.isfinite(measured[0])
    logarithmic = size.min() > 0 and size.max() / size.min() > 10
    in_log = fit.attrs.get("model_scale") == "log"
    if in_log:  # x = ln(d / d_min) / ln(d0 / d_min): even in x is even in log d
        d_min = float(fit.d_min)
        dense = np.union1d(np.linspace(x.min(), 1.0, _DENSE), x)
        dense_size = d_min * (d0 / d_min) ** dense
    else:
        low = x.min()
        dense = np.geomspace(low, 1.0, _DENSE) if logarithmic else np.linspace(0, 1, _DENSE)
        dense = np.union1d(dense, x)
        dense_size = dense * d0
    pbm = fit["pbm_fitted_W"].values if "pbm_fitted_W" in fit else None
    D = float(fit.D)
    lines = (
        initial_profile.weight_fraction(dense, fit.time.values, D, x[start], measured[0, start])
        if np.isfinite(D)
        else None
    )
    colours = [f"C{k % 10}" for k in range(fit.sizes["time"])]
    for k, when in enumerate(fit.time.values):
        keep = np.isfinite(measured[k])
        label = f"t = {when:.4g} s" + (f" (D t = {D * when:.3g})" if np.isfinite(D) else "")
        ax.plot(size[keep], measured[k, keep], ls="none", marker="o", ms=3.5,
                color=colours[k], label=label)  # fmt: skip
        if lines is not None:
            ax.plot(dense_size, lines[k], color=colours[k], lw=1.1)
        if pbm is not None and k > 0 and np.isfinite(pbm[k]).all():
            ax.plot(size, pbm[k], color=colours[k], lw=1.0, ls="--")
        if k > 0:
            residual = fit.residual.values[k]
            rx.plot(size[keep], residual[keep], marker="o", ms=3, lw=0.6, color=colours[k],
                    label=f"t = {when:.4g} s: rms {float(fit.rms_residual[k]):.2g}")  # fmt: skip
            if pbm is not None:
                rx.plot(size[keep], fit.pbm_residual.values[k][keep], ls="--", lw=0.8,
                        color=colours[k])  # fmt: skip
    level = f"{100 * float(fit.attrs.get('confidence_level', 0.95)):g} %"
    title = (
        f"D = {D:.4g} ± {float(fit.D_stderr):.2g} 1/s, {level} interval "
        f"[{float(fit.D_ci_lower):.4g}, {float(fit.D_ci_upper):.4g}] ({fit.attrs.get('weighting')})"
        if np.isfinite(D)
        else f"fit failed: {fit.attrs.get('message')}"
    )
    if np.isfinite(D) and not int(fit.attrs.get("D_determined", 1)):
        title = textwrap.fill(str(fit.attrs.get("message")), 90)
    name = fit.attrs.get("eq1_name", "Eq. 1")
    lines_text = f"{name} from t = 0 (lines)" + (
        ", population balance (dashed)" if pbm is not None else ""
    )
    verdicts = [fit.attrs.get("eq1_verdict", ""), fit.attrs.get("pbm_verdict", ""),
                fit.attrs.get("comparison", "")]  # fmt: skip
    if "synthetic" in str(fit.attrs.get("source_file", "")) + str(fit.attrs.get("reading", "")):
        verdicts.insert(0, "SYNTHETIC DATA")
    ax.set(
        xscale="log" if logarithmic else "linear",
        ylim=(-0.02, 1.05),
        xlabel="particle size d (m)",
        ylabel="W: mass fraction of size <= d",
        title=f"(a) measured (markers), {lines_text}\n{title}",
    )
    text = "\n".join(textwrap.fill(v, 150) for v in verdicts if v)
    if text:
        fig.suptitle(text, fontsize=7.5, ha="left", x=0.01)
    ax.legend(fontsize=7.5, loc="upper left")
    rx.axhline(0.0, color="k", lw=0.6)
    rx.set(
        xscale="log" if logarithmic else "linear",
        xlabel="particle size d (m)",
        ylabel="measured - fitted W",
        title="(b) residuals",
    )
    if rx.get_legend_handles_labels()[0]:
        rx.legend(fontsize=7.5)
    for panel in (ax, rx):
        panel.title.set_fontsize(9)
        if logarithmic:  # under two decades the minor labels run into each other
            panel.xaxis.set_minor_formatter(NullFormatter())
    return fig
