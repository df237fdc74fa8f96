# The model stage (Eqs. 1-3): exact evaluator benchmark, PDE verification, limits figure.


include: "model_inputs.smk"


rule series_benchmark:
    output:
        nc="results/model/series_benchmark.nc",
    log:
        "results/logs/model/series_benchmark.log",
    benchmark:
        "results/benchmarks/rules/series_benchmark.tsv"
    conda:
        "../envs/attrition.yaml"
    params:
        settings=config_settings("model.series_benchmark"),
    shell:
        "attrition series-benchmark --settings '{params.settings}' --out {output.nc} "
        "> {log} 2>&1"


rule pde_verification:
    output:
        nc="results/model/pde_verification.nc",
    log:
        "results/logs/model/pde_verification.log",
    benchmark:
        "results/benchmarks/rules/pde_verification.tsv"
    conda:
        "../envs/attrition.yaml"
    params:
        settings=config_settings("model.pde_verification"),
    shell:
        "attrition pde-verification --settings '{params.settings}' --out {output.nc} "
        "> {log} 2>&1"


rule model_limits:
    output:
        nc="results/model/model_limits.nc",
    log:
        "results/logs/model/model_limits.log",
    conda:
        "../envs/attrition.yaml"
    params:
        settings=config_settings("model.model_limits"),
    shell:
        "attrition model-limits --settings '{params.settings}' --out {output.nc} > {log} 2>&1"


rule plot_model:
    input:
        nc=model_study_file,
    output:
        png=report(
            "results/figures/{study}.png",
            caption="../report/model.rst",
            category="3 model",
            subcategory="figures",
        ),
    log:
        "results/logs/model/plot_{study}.log",
    conda:
        "../envs/attrition.yaml"
    params:
        figure=model_figure_name,
    shell:
        "attrition plot-model {params.figure} {input.nc} --out {output.png} > {log} 2>&1"
