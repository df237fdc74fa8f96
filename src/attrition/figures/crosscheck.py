"""The figure of ``attrition crosscheck-liggghts``: this engine against LIGGGHTS over time.

A function of the cross-check Dataset (:func:`attrition.dem.crosscheck.crosscheck`) that
returns a :class:`matplotlib.figure.Figure` (no pyplot state).
"""

from __future__ import annotations

import xarray as xr
from matplotlib.figure import Figure

__all__ = ["crosscheck_figure"]

_STYLE = {
    "liggghts": {"color": "k", "lw": 2.6, "label": "LIGGGHTS 3.8"},
    "liggghts_choices": {"color": "C3", "lw": 1.4, "ls": (0, (4, 3)),
                         "label": "this engine, LIGGGHTS's choices"},
    "study": {"color": "C0", "lw": 1.4, "label": "this engine, the study's law (paper)"},
}  # fmt: skip


def _style(case: str, n: int = 0) -> dict:
    """The line style of ``case``; the ``n``-th single-choice case gets colour C(n + 4)."""
    single = {"lw": 0.9, "color": f"C{(n + 4) % 10}", "label": f"this engine, study + {case}"}
    return _STYLE.get(case, single)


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
    main = ["study", "liggghts", "liggghts_choices"]
    single = [c for c in cases if c not in main]
    for n, (ax, values, ylabel, title) in enumerate(panels):
        # the single choices on the velocity panel only; LIGGGHTS's choices dashed over LIGGGHTS
        for m, case in enumerate((single if n == 0 else []) + main):
            k = cases.index(case)
            mean = values[k].mean(axis=0)
            ax.plot(t, mean, **_style(case, m))
            if case in ("liggghts", "liggghts_choices") and values.shape[1] > 1:
                sd = values[k].std(axis=0, ddof=1)
                ax.fill_between(t, mean - sd, mean + sd, color=_style(case)["color"], alpha=0.15)
        ax.set(xlabel="time (s)", ylabel=ylabel, title=title)
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=7, loc="upper right")
    diff = ds.axial_velocity_difference.values
    k_choice = cases.index("liggghts_choices")
    k_study = cases.index("study")
    fig.suptitle(
        f"Pipe scene without gas, same initial state, {ds.sizes['replica']} replicas a case. "
        f"Mean axial velocity at {t[-1]:.3g} s: LIGGGHTS {float(ds.final_axial_velocity[lig]):.4f}"
        f" m/s;\nthis engine {float(ds.final_axial_velocity[k_choice]):.4f} with LIGGGHTS's "
        f"choices ({100 * diff[k_choice]:+.4f} %), "
        f"{float(ds.final_axial_velocity[k_study]):.4f} with the study's law "
        f"({100 * diff[k_study]:+.4f} %)",
        fontsize=10,
    )
    return fig
