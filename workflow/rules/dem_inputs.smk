# Named input functions of the DEM stage (kept apart from its rules, as the linter asks).


def dem_targets(wildcards):
    """Results of the DEM stage (Eqs. 4-9): the engine's throughput and accuracy."""
    return [rules.dem_benchmark.output.nc]


def dem_developed_states(wildcards):
    """The developed state of each particle count of dem.benchmark.particles."""
    return expand(
        rules.dem_benchmark_develop.output.npz,
        n=config["dem"]["benchmark"]["particles"],
    )
