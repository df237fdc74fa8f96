"""The figure of ``attrition fit-psd``: measured size distributions against Eq. 1 at the fitted D.

A function of the fit-psd Dataset (:func:`attrition.fitting.psd.psd_dataset`) that returns a
:class:`matplotlib.figure.Figure` (no pyplot state).
"""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from attrition.model import initial_profile

__all__ = ["psd_figure"]

_DENSE = 400  # points of each fitted line


def psd_figure(fit: xr.Dataset) -> Figure:
    """(a) The measured cumulative distributions W(d, t) (markers), one colour per time, and
    Eq. 1 solved from the t = 0 distribution at the fitted D (lines); (b) the residuals,
    measured - fitted, per time. The size axis is logarithmic when the sizes span more than
    a decade."""
    fig = Figure(figsize=(12, 4.8), layout="constrained")
    ax, rx = fig.subplots(1, 2)
    x, d0 = fit.x.values, float(fit.d0)
    measured = fit.measured_W.values
    start = np.isfinite(measured[0])
    logarithmic = x.min() > 0 and x.max() / x.min() > 10
    dense = np.geomspace(x.min(), 1.0, _DENSE) if logarithmic else np.linspace(0, 1, _DENSE)
    dense = np.union1d(dense, x)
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
        ax.plot(x[keep] * d0, measured[k, keep], ls="none", marker="o", ms=3.5,
                color=colours[k], label=label)  # fmt: skip
        if lines is not None:
            ax.plot(dense * d0, lines[k], color=colours[k], lw=1.1)
        if k > 0:
            residual = fit.residual.values[k]
            rx.plot(x[keep] * d0, residual[keep], marker="o", ms=3, lw=0.6, color=colours[k],
                    label=f"t = {when:.4g} s: rms {float(fit.rms_residual[k]):.2g}")  # fmt: skip
    level = f"{100 * float(fit.attrs.get('confidence_level', 0.95)):g} %"
    title = (
        f"D = {D:.4g} ± {float(fit.D_stderr):.2g} 1/s, {level} interval "
        f"[{float(fit.D_ci_lower):.4g}, {float(fit.D_ci_upper):.4g}] ({fit.attrs.get('weighting')})"
        if np.isfinite(D)
        else f"fit failed: {fit.attrs.get('message')}"
    )
    ax.set(
        xscale="log" if logarithmic else "linear",
        ylim=(-0.02, 1.05),
        xlabel="particle size d (m)",
        ylabel="W: mass fraction of size <= d",
        title=f"(a) measured (markers), Eq. 1 from t = 0 (lines)\n{title}",
    )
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
    return fig
