# The realism stage (does D survive a physical contact?): the study's developed states bent with
# stiffer linear springs and with the Hertz-Mindlin law, the whole run at one stiffness, and the
# sweep past 20 m/s at a stiffness that carries it (config realism). `snakemake --cores 2
# realism` and `snakemake --cores 2 sweep_stiff` build them; the study's default target does not.


include: "realism_inputs.smk"


rule develop_contact:
    output:
        nc="results/realism/developed_{contact}_U{U}_e{e}_s{seed}.nc",
    log:
        "results/logs/realism/develop_{contact}_U{U}_e{e}_s{seed}.log",
    benchmark:
        "results/benchmarks/rules/develop_contact/{contact}_U{U}_e{e}_s{seed}.tsv"
    conda:
        "../envs/attrition.yaml"
    params:
        settings=config_settings(
            "dem.scene",
            "dem.contact",
            "dem.materials",
            "gas",
            "conveying.development",
            without=["gas.benchmark"],
            overrides=contact_settings,
        ),
        checkpoint=develop_checkpoint,
    shell:
        "OMP_NUM_THREADS=1 attrition develop --settings '{params.settings}' "
        "--restitution {wildcards.e} --seed {wildcards.seed} "
        "--checkpoint {params.checkpoint} --out {output.nc} > {log} 2>&1"


rule bend_contact:
    input:
        developed=contact_bend_start,
    output:
        nc="results/realism/bend_{contact}{start}_U{U}_e{e}_s{seed}.nc",
    log:
        "results/logs/realism/bend_{contact}{start}_U{U}_e{e}_s{seed}.log",
    benchmark:
        "results/benchmarks/rules/bend_contact/{contact}{start}_U{U}_e{e}_s{seed}.tsv"
    conda:
        "../envs/attrition.yaml"
    params:
        settings=config_settings(
            "dem.scene",
            "dem.contact",
            "dem.materials",
            "gas",
            "bend",
            without=[
                "gas.benchmark",
                "bend.fit",
                "bend.figures",
                "bend.comparison_impacts",
                "bend.comparison_seeds",
            ],
            overrides=contact_bend_settings,
        ),
        time_step=contact_time_step,
    shell:
        "attrition bend --developed {input.developed} --settings '{params.settings}' "
        "--time-step {params.time_step} --variant '' --out {output.nc} > {log} 2>&1"


rule realism_summary:
    input:
        bends=realism_bends,
        developed=realism_developed,
    output:
        nc="results/realism/contact.nc",
    log:
        "results/logs/realism/summary.log",
    benchmark:
        "results/benchmarks/rules/realism_summary.tsv"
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
        contacts=realism_contacts,
    shell:
        "attrition realism-summary --bends {input.bends} --developed {input.developed} "
        "--contacts {params.contacts} --settings '{params.settings}' --out {output.nc} "
        "> {log} 2>&1"


rule realism_figure:
    input:
        nc=rules.realism_summary.output.nc,
    output:
        png=report(
            "results/figures/realism_contact.png",
            caption="../report/realism.rst",
            category="9 realism",
        ),
    log:
        "results/logs/realism/figure.log",
    conda:
        "../envs/attrition.yaml"
    params:
        settings=config_settings("realism.figures"),
    shell:
        "attrition plot-realism contact {input.nc} --settings '{params.settings}' "
        "--out {output.png} > {log} 2>&1"


rule stiff_sweep_summary:
    input:
        bends=stiff_sweep_bends,
        developed=stiff_sweep_developed,
    output:
        nc="results/realism/sweep/summary.nc",
    log:
        "results/logs/realism/sweep_summary.log",
    benchmark:
        "results/benchmarks/rules/stiff_sweep_summary.tsv"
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


rule stiff_sweep_laws:
    input:
        summary=rules.stiff_sweep_summary.output.nc,
    output:
        nc="results/realism/sweep/laws.nc",
    log:
        "results/logs/realism/sweep_laws.log",
    conda:
        "../envs/attrition.yaml"
    shell:
        "attrition sweep-laws {input.summary} --out {output.nc} > {log} 2>&1"


rule realism:
    input:
        realism_targets,


rule sweep_stiff:
    input:
        sweep_stiff_targets,
