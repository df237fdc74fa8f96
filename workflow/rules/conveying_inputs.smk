# Named input functions of the conveying stage (functions only; rules in conveying.smk).
from pathlib import Path


def conveying_runs():
    """(restitution, seed) of every development run the config asks for."""
    section = config["conveying"]
    return [(e, seed) for e in section["restitutions"] for seed in section["seeds"]]


def developed_files(wildcards):
    """Every developed state results/conveying/developed_e{e}_s{seed}.nc."""
    return [
        expand(rules.develop.output.nc, e=e, seed=seed)[0]
        for e, seed in conveying_runs()
    ]


def conveying_targets(wildcards):
    """Every developed state and the coupled benchmark."""
    return [*developed_files(wildcards), rules.coupled_benchmark.output.nc]


def develop_checkpoint(wildcards, output):
    """The development run's checkpoint: a hidden file beside its output, written every
    conveying.development.checkpoint_interval, that a killed run resumes from and that
    `attrition develop` deletes once the run is complete.

    A parameter, not an output: Snakemake deletes the outputs of a failed job, and this file must
    outlive one; nor is it left behind by a complete run, as an output would have to be.
    """
    out = Path(output.nc)
    return str(out.with_name(f".{out.stem}.checkpoint.nc"))
