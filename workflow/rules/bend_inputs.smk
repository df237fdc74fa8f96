# Named input functions of the bend stage (functions only; rules in bend.smk). One bend per
# developed state of the conveying stage (conveying_runs in conveying_inputs.smk), and, with
# conveying.half_time_step, the first seed's developed state bent again at half the DEM step;
# with bend.pair_comparison, bent again counting particle-particle impacts too (first seed or all).


def _bend_file(e, seed, variant=""):
    return expand(rules.bend.output.nc, e=e, seed=seed, variant=variant)[0]


def bend_files(wildcards):
    """Every bend run: results/bend/bend_e{e}_s{seed}{variant}.nc (variant '', '_halfdt', or
    '_pairs': with particle-particle impacts counted too, per bend.pair_comparison)."""
    files = [_bend_file(e, seed) for e, seed in conveying_runs()]
    restitutions = config["conveying"]["restitutions"]
    seeds = config["conveying"]["seeds"]
    if config["conveying"]["half_time_step"]:
        files += [_bend_file(e, seeds[0], "_halfdt") for e in restitutions]
    pairs = config["bend"]["pair_comparison"]
    if pairs != "none":
        files += [
            _bend_file(e, seed, "_pairs")
            for e in restitutions
            for seed in (seeds if pairs == "all_seeds" else seeds[:1])
        ]
    return files


def bend_time_step(wildcards):
    """The bend's DEM time step: the configured one, or half of it for the _halfdt variant."""
    step = float(config["dem"]["scene"]["time_step"])
    return step / 2 if wildcards.variant == "_halfdt" else step


def bend_variant_settings(wildcards):
    """What a variant changes in the bend settings: _pairs counts particle-particle impacts."""
    if wildcards.variant == "_pairs":
        return {"bend.impacts": "walls_and_particles"}
    return {}


def bend_targets(wildcards):
    """Results of the bend stage: every bend run, the fits of D and the two figures."""
    return [
        *bend_files(wildcards),
        rules.fit_bend.output.nc,
        rules.bend_fig3.output.png,
        rules.bend_gwyn_comparison_all.output.png,
    ]
