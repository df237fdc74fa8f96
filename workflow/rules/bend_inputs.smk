# Named input functions of the bend stage (functions only; rules in bend.smk). The runs are those
# of the conveying stage (conveying_runs in conveying_inputs.smk): one bend per developed state.
import json


def bend_files(wildcards):
    """Every bend run: results/dem/bend_e{e}_s{seed}{variant}.nc, one per developed state."""
    return [
        f"results/dem/bend_e{e}_s{seed}{variant}.nc"
        for e, seed, variant in conveying_runs()
    ]


def bend_settings(wildcards):
    """What a bend run depends on beyond its developed state, as JSON for `attrition bend`: the
    scene and gas it continues, and the bend section less its fit and figure keys (so that
    changing a bend parameter reruns the bends and what follows, never the development).
    """
    section = {k: v for k, v in config["bend"].items() if k not in ("fit", "figures")}
    return json.dumps(
        {
            "dem": {"scene": config["dem"]["scene"]},
            "gas": config["gas"],
            "bend": section,
        },
        sort_keys=True,
    )


def bend_targets(wildcards):
    """Results of the bend stage: every bend run, the fits of D and the two figures."""
    return [
        *bend_files(wildcards),
        "results/fits/dem.nc",
        "results/figures/fig3.png",
        "results/figures/gwyn_comparison_all.png",
    ]
