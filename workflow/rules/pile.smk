# The bend's pile as a benchmark scene (issue 27, item 2): the dem.scene particles packed by a
# body force against a wall closing the top of the pipe (no gas), then this engine (one thread)
# and LIGGGHTS timed over the same steps from that same pile (dem.pile).
# `snakemake --cores 2 pile_benchmark` builds it; the study's default target does not. Needs the
# liggghts program (scripts/install_liggghts.sh, as root). The workflow profile gives the rule
# both cores, so that no other job runs beside the timings.


rule dem_pile_benchmark:
    output:
        nc="results/benchmarks/pile.nc",
    log:
        "results/logs/dem/pile_benchmark.log",
    benchmark:
        "results/benchmarks/rules/dem_pile_benchmark.tsv"
    conda:
        "../envs/attrition.yaml"
    params:
        settings=config_settings("dem.scene", "dem.pile"),
    shell:
        "OMP_NUM_THREADS=1 attrition pile-benchmark --settings '{params.settings}' "
        "--out {output.nc} > {log} 2>&1"


rule pile_benchmark:
    input:
        rules.dem_pile_benchmark.output.nc,
