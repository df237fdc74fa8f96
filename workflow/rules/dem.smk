# The DEM stage (Eqs. 4-9): throughput, split and cost against accuracy of the engine on the
# paper's pipe (no gas).


include: "dem_inputs.smk"


rule dem_benchmark:
    output:
        "results/benchmarks/dem_throughput.nc",
    log:
        "results/logs/dem/dem_benchmark.log",
    conda:
        "../envs/attrition.yaml"
    threads: 2
    params:
        dem=config["dem"],  # reruns when the dem section changes, not on any config edit
        config_file="config/config.yaml",
        particles=" ".join(str(n) for n in config["dem"]["benchmark"]["particles"]),
        threads=" ".join(str(n) for n in config["dem"]["benchmark"]["threads"]),
        steps=config["dem"]["benchmark"]["steps"],
    shell:
        "attrition dem-benchmark --config {params.config_file} --out {output} "
        "--particles {params.particles} --threads {params.threads} "
        "--steps {params.steps} > {log} 2>&1"
