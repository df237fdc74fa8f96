# The gas stage (Eqs. 15-16 and the drag of Eqs. 10-14): Poiseuille verification of the gas
# solver and the cost of a coupled gas step on the paper's grid.


include: "gas_inputs.smk"


rule gas_benchmark:
    output:
        "results/benchmarks/gas_poiseuille.nc",
    log:
        "results/logs/gas/gas_benchmark.log",
    conda:
        "../envs/attrition.yaml"
    params:
        gas=config["gas"],
        p=config["gas"]["benchmark"]["poiseuille"],
        c=config["gas"]["benchmark"]["coupled"],
        cells=" ".join(
            str(n) for n in config["gas"]["benchmark"]["poiseuille"]["cells_across"]
        ),
    shell:
        "attrition gas-benchmark --out {output} "
        "--fluid-density {params.gas[fluid_density]} --viscosity {params.gas[viscosity]} "
        "--pipe-diameter {params.p[pipe_diameter]} --cells-across {params.cells} "
        "--poiseuille-velocity {params.p[superficial_velocity]} "
        "--steady-tolerance {params.p[steady_tolerance]} "
        "--pipe-length {params.c[pipe_length]} "
        "--grid-cells-across {params.gas[grid][cells_across]} "
        "--axial-cells {params.gas[grid][axial_cells]} "
        "--superficial-velocity {params.gas[superficial_velocity]} "
        "--particles {params.c[particles]} --particle-diameter {params.c[particle_diameter]} "
        "--particle-density {params.c[particle_density]} "
        "--particle-speed {params.c[particle_speed]} --steps {params.c[steps]} > {log} 2>&1"
