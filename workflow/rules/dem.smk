# The DEM stage (Eqs. 4-9): throughput, split and cost against accuracy of the engine on the
# paper's pipe (no gas). Each particle count is inserted once and its flow developed
# (dem.benchmark.steps, on 2 threads from 5,000 particles); then 1 and 2 threads
# (dem.benchmark.threads) are timed in turn over the same window from that same developed
# state. The workflow profile gives the rule both cores, so that no other job runs beside the
# timings or the threaded development.


include: "dem_inputs.smk"


rule dem_benchmark:
    output:
        nc="results/benchmarks/dem_throughput.nc",
    log:
        "results/logs/dem/dem_benchmark.log",
    benchmark:
        "results/benchmarks/rules/dem_benchmark.tsv"
    conda:
        "../envs/attrition.yaml"
    params:
        settings=config_settings("dem"),
    shell:
        "attrition dem-benchmark --settings '{params.settings}' --out {output.nc} > {log} 2>&1"
