# The stability atlas: where each solver actually fails against where its guard refuses, one
# results/stability/<solver>.nc and one figure per solver of attrition.stability.ATLASES.
# `snakemake --cores 2 stability` builds it; `snakemake --cores 2` (the study) does not.


include: "stability_inputs.smk"


rule stability_atlas:
    output:
        nc="results/stability/{solver}.nc",
    log:
        "results/logs/stability/{solver}.log",
    benchmark:
        "results/benchmarks/rules/stability_atlas/{solver}.tsv"
    wildcard_constraints:
        solver="|".join(ATLASES),
    conda:
        "../envs/attrition.yaml"
    params:
        settings=stability_settings,
        scale=config["stability"]["scale"],
    shell:
        "attrition stability-atlas {wildcards.solver} --scale {params.scale} "
        "--settings '{params.settings}' --out {output.nc} > {log} 2>&1"


rule stability_figure:
    input:
        nc=rules.stability_atlas.output.nc,
    output:
        png=report(
            "results/figures/stability_{solver}.png",
            caption="../report/stability.rst",
            category="7 stability",
        ),
    log:
        "results/logs/stability/figure_{solver}.log",
    wildcard_constraints:
        solver="|".join(ATLASES),
    conda:
        "../envs/attrition.yaml"
    params:
        settings=config_settings("stability.figures"),
    shell:
        "attrition plot-stability {wildcards.solver} {input.nc} "
        "--settings '{params.settings}' --out {output.png} > {log} 2>&1"


rule stability:
    input:
        expand("results/stability/{solver}.nc", solver=ATLASES),
        expand("results/figures/stability_{solver}.png", solver=ATLASES),
