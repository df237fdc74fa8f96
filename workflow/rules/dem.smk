# The DEM stage (Eqs. 4-9): throughput, split and cost against accuracy of the engine on the
# paper's pipe (no gas). Each particle count is inserted once and its flow developed
# (dem.benchmark.steps) by a rule of its own, on one core beside the study; then 1 and 2 threads
# (dem.benchmark.threads) are timed in turn over the same window from that same developed
# state. The workflow profile gives the timing rule both cores, so that no other job runs
# beside the timings.


include: "dem_inputs.smk"


rule dem_benchmark_develop:
    output:
        npz=temp("results/benchmarks/dem_developed/n{n}.npz"),
    log:
        "results/logs/dem/dem_benchmark_develop_n{n}.log",
    benchmark:
        "results/benchmarks/rules/dem_benchmark_develop/n{n}.tsv"
    conda:
        "../envs/attrition.yaml"
    params:
        settings=config_settings("dem", without=["dem.crosscheck", "dem.pile"]),
    shell:
        "attrition dem-benchmark --develop-only --particles {wildcards.n} "
        "--settings '{params.settings}' --out {output.npz} > {log} 2>&1"


rule dem_benchmark:
    input:
        developed=dem_developed_states,
    output:
        nc="results/benchmarks/dem_throughput.nc",
    log:
        "results/logs/dem/dem_benchmark.log",
    benchmark:
        "results/benchmarks/rules/dem_benchmark.tsv"
    conda:
        "../envs/attrition.yaml"
    params:
        settings=config_settings("dem", without=["dem.crosscheck", "dem.pile"]),
    shell:
        "attrition dem-benchmark --developed {input.developed} --settings '{params.settings}' "
        "--out {output.nc} > {log} 2>&1"
