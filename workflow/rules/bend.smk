# The bend stage (Eqs. 17-20, Fig. 3 of Lim & Wang 2005): a wall imposed on each developed state,
# Ghadiri's attrition at the impacts, W'(t) fitted with Eq. 3, D per restitution coefficient.


include: "bend_inputs.smk"


rule bend:
    input:
        bend_developed,
    output:
        "results/dem/bend_e{e}_s{seed}{variant}.nc",
    log:
        "results/logs/dem/bend_e{e}_s{seed}{variant}.log",
    wildcard_constraints:
        e=r"[0-9.]+",
        seed=r"[0-9]+",
        variant="|_halfdt|_pairs",
    conda:
        "../envs/attrition.yaml"
    params:
        settings=bend_settings,
        time_step=bend_time_step,
    shell:
        "attrition bend --developed {input} --settings '{params.settings}' "
        "--time-step {params.time_step} --variant '{wildcards.variant}' --out {output} "
        "> {log} 2>&1"


rule fit_dem:
    input:
        bend_files,
    output:
        "results/fits/dem.nc",
    log:
        "results/logs/dem/fit_dem.log",
    conda:
        "../envs/attrition.yaml"
    params:
        models=" ".join(config["bend"]["fit"]["models"]),
        fit=config["bend"]["fit"],
    shell:
        "attrition fit-dem {input} --model {params.models} "
        "--confidence {params.fit[confidence]} "
        "--profile-threshold {params.fit[profile_threshold]} --out {output} > {log} 2>&1"


rule dem_fig3:
    input:
        "results/fits/dem.nc",
    output:
        "results/figures/fig3.png",
    log:
        "results/logs/dem/fig3.log",
    conda:
        "../envs/attrition.yaml"
    params:
        dpi=config["bend"]["figures"]["dpi"],
    shell:
        "attrition plot-dem fig3 {input} --out {output} --dpi {params.dpi} > {log} 2>&1"


rule dem_gwyn_comparison_all:
    input:
        dem="results/fits/dem.nc",
        literature="results/fits/literature.nc",
    output:
        "results/figures/gwyn_comparison_all.png",
    log:
        "results/logs/dem/gwyn_comparison_all.log",
    conda:
        "../envs/attrition.yaml"
    params:
        dpi=config["bend"]["figures"]["dpi"],
    shell:
        "attrition plot-dem gwyn-comparison-all {input.dem} --literature {input.literature} "
        "--out {output} --dpi {params.dpi} > {log} 2>&1"
