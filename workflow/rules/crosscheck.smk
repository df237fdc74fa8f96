# This DEM engine against LIGGGHTS 3.8 (issue 14, item 7): the pipe scene of dem.scene without
# gas, from the same initial state, in both engines under several contact laws
# (dem.crosscheck). `snakemake --cores 2 crosscheck` builds it; the study's default target does
# not. Needs the liggghts program (scripts/install_liggghts.sh, as root).


rule crosscheck_liggghts:
    output:
        nc="results/crosscheck/liggghts.nc",
    log:
        "results/logs/crosscheck/liggghts.log",
    benchmark:
        "results/benchmarks/rules/crosscheck_liggghts.tsv"
    conda:
        "../envs/attrition.yaml"
    params:
        settings=config_settings("dem.scene", "dem.contact", "dem.crosscheck"),
    shell:
        "attrition crosscheck-liggghts --settings '{params.settings}' --out {output.nc} "
        "> {log} 2>&1"


rule crosscheck_liggghts_figure:
    input:
        nc=rules.crosscheck_liggghts.output.nc,
    output:
        png=report(
            "results/figures/crosscheck_liggghts.png",
            caption="../report/crosscheck_liggghts.rst",
            category="crosscheck",
        ),
    log:
        "results/logs/crosscheck/liggghts_figure.log",
    conda:
        "../envs/attrition.yaml"
    shell:
        "attrition plot-crosscheck liggghts {input.nc} --out {output.png} > {log} 2>&1"


rule crosscheck:
    input:
        rules.crosscheck_liggghts.output.nc,
        rules.crosscheck_liggghts_figure.output.png,
