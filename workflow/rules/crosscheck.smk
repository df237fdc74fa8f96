# This DEM engine against LIGGGHTS 3.8 (issue 14, item 7): the pipe scene of dem.scene without
# gas, from the same initial state, in both engines under several contact laws
# (dem.crosscheck). `snakemake --cores 2 crosscheck` builds it; the study's default target does
# not. Needs the liggghts program (scripts/install_liggghts.sh, as root).


include: "crosscheck_inputs.smk"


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


# The same against LIGGGHTS's model hertz: the Hertz-Mindlin law of dem.contact.hertz (its
# material, modulus reduction and design impact speed), at the largest step its guard accepts.
rule crosscheck_liggghts_hertz:
    output:
        nc="results/crosscheck/liggghts_hertz.nc",
    log:
        "results/logs/crosscheck/liggghts_hertz.log",
    benchmark:
        "results/benchmarks/rules/crosscheck_liggghts_hertz.tsv"
    conda:
        "../envs/attrition.yaml"
    params:
        settings=config_settings(
            "dem.scene",
            "dem.contact",
            "dem.materials",
            "dem.crosscheck",
            overrides=hertz_law,
        ),
    shell:
        "attrition crosscheck-liggghts --settings '{params.settings}' --out {output.nc} "
        "> {log} 2>&1"


rule crosscheck_liggghts_figure:
    input:
        nc="results/crosscheck/liggghts{law}.nc",
    output:
        png=report(
            "results/figures/crosscheck_liggghts{law}.png",
            caption="../report/crosscheck_liggghts.rst",
            category="8 crosscheck",
        ),
    log:
        "results/logs/crosscheck/liggghts{law}_figure.log",
    conda:
        "../envs/attrition.yaml"
    shell:
        "attrition plot-crosscheck liggghts {input.nc} --out {output.png} > {log} 2>&1"


rule crosscheck:
    input:
        rules.crosscheck_liggghts.output.nc,
        rules.crosscheck_liggghts_hertz.output.nc,
        expand(rules.crosscheck_liggghts_figure.output.png, law=["", "_hertz"]),
