# The conveying stage (Eqs. 4-16): the periodic CFD-DEM development run per restitution
# coefficient and seed; its final state starts every bend experiment.


include: "conveying_inputs.smk"


rule develop:
    output:
        "results/dem/developed_e{e}_s{seed}.nc",
    log:
        "results/logs/dem/develop_e{e}_s{seed}.log",
    wildcard_constraints:
        e=r"[0-9.]+",
        seed=r"[0-9]+",
    conda:
        "../envs/attrition.yaml"
    params:
        settings=develop_settings,
    shell:
        "OMP_NUM_THREADS=1 attrition develop --settings '{params.settings}' "
        "--restitution {wildcards.e} --seed {wildcards.seed} "
        "--checkpoint results/dem/.developed_e{wildcards.e}_s{wildcards.seed}.checkpoint.nc "
        "--out {output} > {log} 2>&1"


rule coupled_benchmark:
    output:
        "results/benchmarks/coupled.nc",
    log:
        "results/logs/dem/coupled_benchmark.log",
    conda:
        "../envs/attrition.yaml"
    threads: 2
    params:
        settings=coupled_benchmark_settings,
    shell:
        "OMP_NUM_THREADS=1 attrition coupled-benchmark --settings '{params.settings}' "
        "--out {output} > {log} 2>&1"
