# The bend stage (Eqs. 17-20, Fig. 3 of Lim & Wang 2005): a wall imposed on each developed state,
# Ghadiri's attrition at the impacts, W'(t) fitted with Eq. 3, D per restitution coefficient.


include: "bend_inputs.smk"


# A bend depends on the scene and gas it continues and on the bend section less its fit and
# figure keys (and comparison_impacts and comparison_seeds, which only choose which bends run): changing a bend
# parameter reruns the bends and what follows, never the development.
rule bend:
    input:
        developed=rules.develop.output.nc,
    output:
        nc="results/bend/bend_U{U}_e{e}_s{seed}{variant}.nc",
    log:
        "results/logs/bend/bend_U{U}_e{e}_s{seed}{variant}.log",
    benchmark:
        "results/benchmarks/rules/bend/U{U}_e{e}_s{seed}{variant}.tsv"
    conda:
        "../envs/attrition.yaml"
    params:
        settings=config_settings(
            "dem.scene",
            *contact_paths(),
            "gas",
            "bend",
            without=[
                "gas.benchmark",
                "bend.fit",
                "bend.figures",
                "bend.comparison_impacts",
                "bend.comparison_seeds",
            ],
            overrides=bend_variant_settings,
        ),
        time_step=bend_time_step,
    shell:
        "attrition bend --developed {input.developed} --settings '{params.settings}' "
        "--time-step {params.time_step} --variant '{wildcards.variant}' --out {output.nc} "
        "> {log} 2>&1"


rule fit_bend:
    input:
        runs=bend_files,
    output:
        nc="results/fits/bend.nc",
    log:
        "results/logs/bend/fit_bend.log",
    benchmark:
        "results/benchmarks/rules/fit_bend.tsv"
    conda:
        "../envs/attrition.yaml"
    params:
        settings=config_settings("bend.fit"),
    shell:
        "attrition fit-bend {input.runs} --settings '{params.settings}' --out {output.nc} "
        "> {log} 2>&1"


rule bend_fig3:
    input:
        fits=rules.fit_bend.output.nc,
    output:
        png=report(
            "results/figures/fig3.png",
            caption="../report/bend_fig3.rst",
            category="1 study figures",
        ),
    log:
        "results/logs/bend/fig3.log",
    conda:
        "../envs/attrition.yaml"
    params:
        settings=config_settings("bend.figures"),
    shell:
        "attrition plot-bend fig3 {input.fits} --settings '{params.settings}' "
        "--out {output.png} > {log} 2>&1"


rule bend_size_distribution:
    input:
        fits=rules.fit_bend.output.nc,
    output:
        png=report(
            "results/figures/bend_size_distribution.png",
            caption="../report/bend_size_distribution.rst",
            category="5 bend",
            subcategory="figures",
        ),
    log:
        "results/logs/bend/size_distribution.log",
    conda:
        "../envs/attrition.yaml"
    params:
        settings=config_settings("bend.figures"),
    shell:
        "attrition plot-bend size-distribution {input.fits} --settings '{params.settings}' "
        "--out {output.png} > {log} 2>&1"


rule bend_gwyn_comparison_all:
    input:
        fits=rules.fit_bend.output.nc,
        literature=rules.literature_fit.output.nc,
    output:
        png=report(
            "results/figures/gwyn_comparison_all.png",
            caption="../report/bend_gwyn_comparison_all.rst",
            category="1 study figures",
        ),
    log:
        "results/logs/bend/gwyn_comparison_all.log",
    conda:
        "../envs/attrition.yaml"
    params:
        settings=config_settings("bend.figures"),
    shell:
        "attrition plot-bend gwyn-comparison-all {input.fits} --literature {input.literature} "
        "--settings '{params.settings}' --out {output.png} > {log} 2>&1"


# A film of the first seed's bend at each restitution: the particles below the wall coloured by
# speed, W'(t) beside them (attrition animate).
rule bend_animation:
    input:
        bend=bend_film_input,
    output:
        gif=report(
            "results/figures/bend_U{U}_e{e}.gif",
            caption="../report/bend_animation.rst",
            category="2 bend films",
        ),
    log:
        "results/logs/bend/animation_U{U}_e{e}.log",
    conda:
        "../envs/attrition.yaml"
    params:
        settings=config_settings("bend.figures"),
    shell:
        "attrition animate {input.bend} --settings '{params.settings}' --out {output.gif} "
        "> {log} 2>&1"


rule bend_table:
    input:
        nc=rules.fit_bend.output.nc,
    output:
        html=report(
            "results/tables/bend_D.html",
            caption="../report/bend_table.rst",
            category="5 bend",
            subcategory="tables",
        ),
    log:
        "results/logs/bend/table.log",
    conda:
        "../envs/attrition.yaml"
    shell:
        "attrition report-table {input.nc} --title 'D of the bend per restitution' --out {output.html} > {log} 2>&1"
