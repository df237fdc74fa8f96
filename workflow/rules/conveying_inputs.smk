# Named input functions of the conveying stage (functions only; rules in conveying.smk).
import json


def conveying_runs():
    """(restitution, seed, variant) of every development run the config asks for."""
    section = config["conveying"]
    runs = [(e, seed, "") for e in section["restitutions"] for seed in section["seeds"]]
    if section["half_time_step"]:
        runs += [(e, section["seeds"][0], "_halfdt") for e in section["restitutions"]]
    return runs


def conveying_targets(wildcards):
    """Every developed state: results/dem/developed_e{e}_s{seed}{variant}.nc."""
    return [
        f"results/dem/developed_e{e}_s{seed}{variant}.nc"
        for e, seed, variant in conveying_runs()
    ] + ["results/benchmarks/coupled.nc"]


def develop_settings(wildcards):
    """The config sections a development run depends on, as JSON for `attrition develop`."""
    return json.dumps(
        {
            "dem": {"scene": config["dem"]["scene"]},
            "gas": config["gas"],
            "conveying": {"development": config["conveying"]["development"]},
        },
        sort_keys=True,
    )


def develop_time_step(wildcards):
    """Half the DEM time step for the _halfdt variant, else the configured one."""
    step = float(config["dem"]["scene"]["time_step"])
    return step / 2 if wildcards.variant == "_halfdt" else step


def coupled_benchmark_settings(wildcards):
    """The config sections the coupled benchmark depends on, as JSON."""
    return json.dumps(
        {
            "dem": {"scene": config["dem"]["scene"]},
            "gas": config["gas"],
            "conveying": {"benchmark": config["conveying"]["benchmark"]},
        },
        sort_keys=True,
    )
