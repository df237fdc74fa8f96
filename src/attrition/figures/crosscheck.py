"""The figure of ``attrition crosscheck-liggghts``: this engine against LIGGGHTS over time.

A function of the cross-check Dataset (:func:`attrition.dem.crosscheck.crosscheck`) that
returns a :class:`matplotlib.figure.Figure` (no pyplot state).
"""

from __future__ import annotations

import xarray as xr
from matplotlib.figure import Figure

__all__ = ["crosscheck_figure"]

_STYLE = {
    "liggghts": {"color": "k", "lw": 2.2, "label": "LIGGGHTS 3.8"},
    "liggghts_choices": {"color": "C3", "lw": 1.4, "ls": "--",
                         "label": "this engine, LIGGGHTS's choices"},
    "study": {"color": "C0", "lw": 1.4, "label": "this engine, the study's law (paper)"},
}  # fmt: skip


def _style(case: str) -> dict:
    return _STYLE.get(case, {"lw": 0.8, "alpha": 0.8, "label": f"this engine, study + {case}"})


def crosscheck_figure(ds: xr.Dataset) -> Figure:
    """(a) Mean axial velocity less the free-fall line, (b) kinetic energy, (c) wall contacts,
    (d) pair contacts, against time: the replica mean of each case, with the band of +- one
    run-to-run standard deviation for LIGGGHTS and for this engine under LIGGGHTS's choices."""
    fig = Figure(figsize=(12, 8), layout="constrained")
    axes = fig.subplots(2, 2)
    t = ds.time.values
    cases = [str(c) for c in ds.case.values]
    lig = cases.index("liggghts")
    v0 = ds.mean_axial_velocity.values[lig, :, 0].mean()
    g = float(ds.gravity_axial)
    panels = [
        (axes[0, 0], ds.mean_axial_velocity.values - (v0 - g * t),
         "mean axial velocity - (v0 - g t) (m/s)", "(a) loss beyond gravity"),
        (axes[0, 1], ds.kinetic_energy.values, "translational kinetic energy (J)",
         "(b) kinetic energy"),
        (axes[1, 0], ds.wall_contacts.values, "particles on the pipe wall", "(c) wall contacts"),
        (axes[1, 1], ds.pair_contacts.values, "touching pairs", "(d) pair contacts"),
    ]  # fmt: skip
    order = [c for c in cases if c not in ("liggghts", "liggghts_choices", "study")]
    order += ["study", "liggghts_choices", "liggghts"]
    for ax, values, ylabel, title in panels:
        for case in order:
            k = cases.index(case)
            mean = values[k].mean(axis=0)
            ax.plot(t, mean, **_style(case))
            if case in ("liggghts", "liggghts_choices") and values.shape[1] > 1:
                sd = values[k].std(axis=0, ddof=1)
                ax.fill_between(t, mean - sd, mean + sd, color=_style(case)["color"], alpha=0.15)
        ax.set(xlabel="time (s)", ylabel=ylabel, title=title)
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=7, loc="lower left")
    diff = ds.axial_velocity_difference.values
    k_choice = cases.index("liggghts_choices")
    k_study = cases.index("study")
    fig.suptitle(
        f"Pipe scene without gas, {ds.sizes['replica']} replicas: mean axial velocity at "
        f"{t[-1]:.3g} s, LIGGGHTS {float(ds.final_axial_velocity[lig]):.4f} m/s; this engine "
        f"{float(ds.final_axial_velocity[k_choice]):.4f} with LIGGGHTS's choices "
        f"({100 * diff[k_choice]:+.2f} %), {float(ds.final_axial_velocity[k_study]):.4f} with "
        f"the paper's law ({100 * diff[k_study]:+.2f} %)",
        fontsize=10,
    )
    return fig
