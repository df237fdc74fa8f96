# Named input functions of the bend stage (functions only; rules in bend.smk). One bend per
# developed state of the conveying stage (conveying_runs in conveying_inputs.smk), and, with
# conveying.half_time_step, the first seed's developed state bent again at half the DEM step;
# with bend.pair_comparison, bent again counting particle-particle impacts too (first seed or all).
import json


def bend_files(wildcards):
    """Every bend run: results/dem/bend_e{e}_s{seed}{variant}.nc (variant '', '_halfdt', or
    '_pairs': with particle-particle impacts counted too, per bend.pair_comparison)."""
    files = [f"results/dem/bend_e{e}_s{seed}.nc" for e, seed in conveying_runs()]
    if config["conveying"]["half_time_step"]:
        first = config["conveying"]["seeds"][0]
        files += [
            f"results/dem/bend_e{e}_s{first}_halfdt.nc"
            for e in config["conveying"]["restitutions"]
        ]
    pairs = config["bend"]["pair_comparison"]
    if pairs != "none":
        seeds = config["conveying"]["seeds"]
        files += [
            f"results/dem/bend_e{e}_s{seed}_pairs.nc"
            for e in config["conveying"]["restitutions"]
            for seed in (seeds if pairs == "all_seeds" else seeds[:1])
        ]
    return files


def bend_developed(wildcards):
    """The developed state a bend starts from (the same one for both time steps)."""
    return f"results/dem/developed_e{wildcards.e}_s{wildcards.seed}.nc"


def bend_time_step(wildcards):
    """The bend's DEM time step: the configured one, or half of it for the _halfdt variant."""
    step = float(config["dem"]["scene"]["time_step"])
    return step / 2 if wildcards.variant == "_halfdt" else step


def bend_settings(wildcards):
    """What a bend run depends on beyond its developed state, as JSON for `attrition bend`: the
    scene and gas it continues, and the bend section less its fit and figure keys (so that
    changing a bend parameter reruns the bends and what follows, never the development).
    """
    section = {
        k: v
        for k, v in config["bend"].items()
        if k not in ("fit", "figures", "pair_comparison")
    }
    if wildcards.variant == "_pairs":
        section["impacts"] = "walls_and_particles"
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
