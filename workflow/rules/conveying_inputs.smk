# Named input functions of the conveying stage (functions only; rules in conveying.smk).
import json


def conveying_runs():
    """(restitution, seed) of every development run the config asks for."""
    section = config["conveying"]
    return [(e, seed) for e in section["restitutions"] for seed in section["seeds"]]


def conveying_targets(wildcards):
    """Every developed state results/dem/developed_e{e}_s{seed}.nc, and the coupled benchmark."""
    return [
        f"results/dem/developed_e{e}_s{seed}.nc" for e, seed in conveying_runs()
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
