# The conveying stage (Eqs. 4-16): the periodic CFD-DEM development run per superficial gas
# velocity U, restitution coefficient and seed; its final state starts every bend experiment.
# The study's runs are at U = gas.superficial_velocity; the sweep (sweep.smk) asks for others,
# and the runs where both coincide are the same files.


include: "conveying_inputs.smk"


rule develop:
    output:
        nc="results/conveying/developed_U{U}_e{e}_s{seed}.nc",
    log:
        "results/logs/conveying/develop_U{U}_e{e}_s{seed}.log",
    benchmark:
        "results/benchmarks/rules/develop/U{U}_e{e}_s{seed}.tsv"
    conda:
        "../envs/attrition.yaml"
    params:
        settings=config_settings(
            "dem.scene",
            *contact_paths(),
            "gas",
            "conveying.development",
            without=["gas.benchmark"],
            overrides=velocity_settings,
        ),
        checkpoint=develop_checkpoint,
    shell:
        "OMP_NUM_THREADS=1 attrition develop --settings '{params.settings}' "
        "--restitution {wildcards.e} --seed {wildcards.seed} "
        "--checkpoint {params.checkpoint} --out {output.nc} > {log} 2>&1"


# It times 1 and 2 threads (conveying.benchmark.threads): the workflow profile gives the rule
# both cores, so that no other job runs beside the timings.
rule coupled_benchmark:
    output:
        nc="results/benchmarks/coupled.nc",
    log:
        "results/logs/conveying/coupled_benchmark.log",
    benchmark:
        "results/benchmarks/rules/coupled_benchmark.tsv"
    conda:
        "../envs/attrition.yaml"
    params:
        settings=config_settings(
            "dem.scene", "gas", "conveying.benchmark", without=["gas.benchmark"]
        ),
    shell:
        "OMP_NUM_THREADS=1 attrition coupled-benchmark --settings '{params.settings}' "
        "--out {output.nc} > {log} 2>&1"
