# The sweep (what sets D): every superficial gas velocity x restitution coefficient x seed of
# config sweep, developed and bent by the study's own rules, summed up in results/sweep/.
# `snakemake --cores 2 sweep` builds it; `snakemake --cores 2` (the study) does not.


include: "sweep_inputs.smk"


rule sweep_summary:
    input:
        bends=sweep_bend_files,
        developed=sweep_developed_files,
    output:
        nc="results/sweep/summary.nc",
    log:
        "results/logs/sweep/summary.log",
    benchmark:
        "results/benchmarks/rules/sweep_summary.tsv"
    conda:
        "../envs/attrition.yaml"
    params:
        settings=config_settings(
            "dem.scene",
            "conveying.development",
            "bend",
            without=[
                "bend.figures",
                "bend.comparison_impacts",
                "bend.comparison_seeds",
            ],
        ),
    shell:
        "attrition sweep-summary --bends {input.bends} --developed {input.developed} "
        "--settings '{params.settings}' --out {output.nc} > {log} 2>&1"


rule sweep_laws:
    input:
        summary=rules.sweep_summary.output.nc,
    output:
        nc="results/sweep/laws.nc",
    log:
        "results/logs/sweep/laws.log",
    conda:
        "../envs/attrition.yaml"
    shell:
        "attrition sweep-laws {input.summary} --out {output.nc} > {log} 2>&1"


rule sweep_figure:
    input:
        summary=rules.sweep_summary.output.nc,
        laws=rules.sweep_laws.output.nc,
    output:
        png=report(
            "results/figures/sweep_{figure}.png",
            caption="../report/sweep.rst",
            category="6 sweep",
            subcategory="figures",
        ),
    log:
        "results/logs/sweep/figure_{figure}.log",
    wildcard_constraints:
        figure="|".join(SWEEP_FIGURES),
    conda:
        "../envs/attrition.yaml"
    params:
        settings=config_settings("sweep.figures"),
    shell:
        "attrition plot-sweep {wildcards.figure} {input.summary} --laws {input.laws} "
        "--settings '{params.settings}' --out {output.png} > {log} 2>&1"


rule sweep_table:
    input:
        nc=rules.sweep_summary.output.nc,
    output:
        html=report(
            "results/tables/sweep_D.html",
            caption="../report/sweep_table.rst",
            category="6 sweep",
            subcategory="tables",
        ),
    log:
        "results/logs/sweep/table.log",
    conda:
        "../envs/attrition.yaml"
    shell:
        "attrition report-table {input.nc} --title 'D of the sweep' --out {output.html} > {log} 2>&1"


rule sweep:
    input:
        sweep_targets,
