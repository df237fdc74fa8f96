# The model stage (Eqs. 1-3): exact evaluator benchmark, PDE verification, limits figure.


rule series_benchmark:
    output:
        "results/model/series_benchmark.nc",
    log:
        "results/logs/series_benchmark.log",
    conda:
        "../envs/attrition.yaml"
    params:
        s=config["model"]["series_benchmark"],
        terms=" ".join(
            str(n) for n in config["model"]["series_benchmark"]["naive_terms"]
        ),
    shell:
        "attrition series-benchmark --out {output} "
        "--tau-min {params.s[tau_min]} --tau-max {params.s[tau_max]} "
        "--n-error-points {params.s[n_error_points]} "
        "--timing-array-size {params.s[timing_array_size]} "
        "--naive-terms {params.terms} --repeats {params.s[repeats]} "
        "--max-timing-seconds {params.s[max_timing_seconds]} > {log} 2>&1"


rule pde_verification:
    output:
        "results/model/pde_verification.nc",
    log:
        "results/logs/pde_verification.log",
    conda:
        "../envs/attrition.yaml"
    params:
        s=config["model"]["pde_verification"],
        points=" ".join(
            str(n) for n in config["model"]["pde_verification"]["space_points"]
        ),
    shell:
        "attrition pde-verification --out {output} "
        "--tau-end {params.s[tau_end]} --space-points {params.points} "
        "--courant-cn {params.s[courant_cn]} --lambda-ftcs {params.s[lambda_ftcs]} "
        "--rannacher-steps {params.s[rannacher_steps]} > {log} 2>&1"


rule model_limits:
    output:
        "results/model/model_limits.nc",
    log:
        "results/logs/model_limits.log",
    conda:
        "../envs/attrition.yaml"
    params:
        s=config["model"]["model_limits"],
    shell:
        "attrition model-limits --out {output} "
        "--tau-min {params.s[tau_min]} --tau-max {params.s[tau_max]} > {log} 2>&1"


rule plot_model:
    input:
        "results/model/{study}.nc",
    output:
        "results/figures/{study}.png",
    log:
        "results/logs/plot_{study}.log",
    wildcard_constraints:
        study="series_benchmark|pde_verification|model_limits",
    conda:
        "../envs/attrition.yaml"
    params:
        figure=model_figure_name,
    shell:
        "attrition plot-model {params.figure} {input} --out {output} > {log} 2>&1"
