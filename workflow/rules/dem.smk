# The DEM stage (Eqs. 4-9): throughput, split and cost against accuracy of the engine on the
# paper's pipe (no gas).


include: "dem_inputs.smk"


rule dem_benchmark:
    input:
        config="config/config.yaml",
    output:
        "results/benchmarks/dem_throughput.nc",
    log:
        "results/logs/dem/dem_benchmark.log",
    conda:
        "../envs/attrition.yaml"
    params:
        particles=" ".join(str(n) for n in config["dem"]["benchmark"]["particles"]),
        threads=" ".join(str(n) for n in config["dem"]["benchmark"]["threads"]),
        steps=config["dem"]["benchmark"]["steps"],
    shell:
        "attrition dem-benchmark --config {input.config} --out {output} "
        "--particles {params.particles} --threads {params.threads} "
        "--steps {params.steps} > {log} 2>&1"
