# The gas stage (Eqs. 15-16 and the drag of Eqs. 10-14): Poiseuille verification of the gas
# solver and the cost of a coupled gas step on the paper's grid.


include: "gas_inputs.smk"


rule gas_benchmark:
    output:
        nc="results/benchmarks/gas_poiseuille.nc",
    log:
        "results/logs/gas/gas_benchmark.log",
    benchmark:
        "results/benchmarks/rules/gas_benchmark.tsv"
    conda:
        "../envs/attrition.yaml"
    params:
        settings=config_settings("gas"),
    shell:
        "attrition gas-benchmark --settings '{params.settings}' --out {output.nc} > {log} 2>&1"
