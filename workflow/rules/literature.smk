# The literature stage (Figs. 1-2 of Lim & Wang 2005): one file per series (its digitised points,
# or the paper's reported curve while it has none), one fit of them all, three figures.


include: "literature_inputs.smk"


rule literature_digitise:
    input:
        unpack(literature_series_input),
    output:
        "results/literature/{series}.nc",
    log:
        "results/logs/literature/digitise_{series}.log",
    wildcard_constraints:
        series="[a-z0-9_]+",
    conda:
        "../envs/attrition.yaml"
    params:
        points=config["literature"]["reported_points"],
    shell:
        "attrition digitise {input.metadata} --out {output} "
        "--reported-points {params.points} > {log} 2>&1"


rule literature_fit:
    input:
        series=literature_series_files,
    output:
        "results/fits/literature.nc",
    log:
        "results/logs/literature/fit.log",
    conda:
        "../envs/attrition.yaml"
    params:
        models=" ".join(config["literature"]["fit"]["models"]),
        fit=config["literature"]["fit"],
    shell:
        "attrition fit {input.series} --model {params.models} "
        "--confidence {params.fit[confidence]} "
        "--profile-threshold {params.fit[profile_threshold]} --out {output} > {log} 2>&1"


rule literature_fig1:
    input:
        "results/fits/literature.nc",
    output:
        "results/figures/fig1.png",
    log:
        "results/logs/literature/fig1.log",
    conda:
        "../envs/attrition.yaml"
    params:
        dpi=config["literature"]["figures"]["dpi"],
    shell:
        "attrition plot-literature fig1 {input} --out {output} --dpi {params.dpi} > {log} 2>&1"


rule literature_fig2:
    input:
        "results/fits/literature.nc",
    output:
        "results/figures/fig2.png",
    log:
        "results/logs/literature/fig2.log",
    conda:
        "../envs/attrition.yaml"
    params:
        dpi=config["literature"]["figures"]["dpi"],
    shell:
        "attrition plot-literature fig2 {input} --out {output} --dpi {params.dpi} > {log} 2>&1"


rule literature_gwyn_comparison:
    input:
        "results/fits/literature.nc",
    output:
        "results/figures/gwyn_comparison.png",
    log:
        "results/logs/literature/gwyn_comparison.log",
    conda:
        "../envs/attrition.yaml"
    params:
        dpi=config["literature"]["figures"]["dpi"],
    shell:
        "attrition plot-literature gwyn-comparison {input} --out {output} "
        "--dpi {params.dpi} > {log} 2>&1"
