# Named input functions of the bend stage (functions only; rules in bend.smk). One bend per
# developed state of the conveying stage (conveying_runs in conveying_inputs.smk), and, with
# conveying.half_time_step, the first seed's developed state bent again at half the DEM step;
# with bend.comparison_seeds, bent again counting bend.comparison_impacts (first seed or all).

from attrition.bend.variants import COMPARISON_VARIANTS
from attrition.conveying.development import run_time_step
from attrition.io.settings import DemSceneSettings, section


def bend_file(U, e, seed, variant=""):
    return expand(rules.bend.output.nc, U=U, e=e, seed=seed, variant=variant)[0]


def bend_files(wildcards):
    """Every bend run of the study: results/bend/bend_U{U}_e{e}_s{seed}{variant}.nc (variant '',
    '_halfdt', or that of bend.comparison_impacts for the bends of bend.comparison_seeds).
    """
    files = [bend_file(U, e, seed) for U, e, seed in conveying_runs()]
    U = study_velocity()
    restitutions = config["conveying"]["restitutions"]
    seeds = config["conveying"]["seeds"]
    if config["conveying"]["half_time_step"]:
        files += [bend_file(U, e, seeds[0], "_halfdt") for e in restitutions]
    which = config["bend"]["comparison_seeds"]
    if which != "none":
        compared = config["bend"]["comparison_impacts"]
        if compared == config["bend"]["impacts"]:
            raise ValueError(
                f"config bend.comparison_impacts = {compared!r} equals bend.impacts: the "
                "comparison bends would repeat the ensemble (choose other impacts, or "
                "comparison_seeds: none)"
            )
        variant = COMPARISON_VARIANTS[compared]
        files += [
            bend_file(U, e, seed, variant)
            for e in restitutions
            for seed in (seeds if which == "all_seeds" else seeds[:1])
        ]
    return files


def bend_time_step(wildcards):
    """The bend's DEM time step: its developed run's (run_time_step: the configured one, or
    shorter where the restitution needs it), or half of it for the _halfdt variant."""
    scene = section(config, "dem.scene", DemSceneSettings, source="config")
    step = run_time_step(scene, float(wildcards.e), law=study_law())
    return step / 2 if wildcards.variant == "_halfdt" else step


def bend_variant_settings(wildcards):
    """What the wildcards change in the bend settings: {U} the gas velocity, and a comparison
    variant counts bend.comparison_impacts."""
    changes = velocity_settings(wildcards, bend=True)
    for impacts, variant in COMPARISON_VARIANTS.items():
        if wildcards.variant == variant:
            changes["bend.impacts"] = impacts
    return changes


def bend_film_input(wildcards):
    """The bend a film shows: the first seed's at {U} and {e}."""
    return bend_file(wildcards.U, wildcards.e, config["conveying"]["seeds"][0])


def bend_films(wildcards):
    """A film of the first seed's bend at each restitution of the study:
    results/figures/bend_U{U}_e{e}.gif."""
    U = study_velocity()
    return [
        expand(rules.bend_animation.output.gif, U=U, e=e)[0]
        for e in config["conveying"]["restitutions"]
    ]


def bend_targets(wildcards):
    """Results of the bend stage: every bend run, the fits of D, the three figures, the films
    and the D table."""
    return [
        *bend_files(wildcards),
        *bend_films(wildcards),
        rules.fit_bend.output.nc,
        rules.bend_fig3.output.png,
        rules.bend_size_distribution.output.png,
        rules.bend_gwyn_comparison_all.output.png,
        rules.bend_table.output.html,
    ]
