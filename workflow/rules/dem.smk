# The DEM stage (Eqs. 4-9): throughput, split and cost against accuracy of the engine on the
# paper's pipe (no gas). It times 1 and 2 threads (dem.benchmark.threads): the workflow profile
# gives the rule both cores, so that no other job runs beside the timings.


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
