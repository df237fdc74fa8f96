# Named input functions of the conveying stage (functions only; rules in conveying.smk).
from pathlib import Path

from attrition.io.settings import BendSettings, GasSettings, section
from attrition.sweep.preflight import velocity_changes


def velocity_label(U):
    """The {U} wildcard of a superficial gas velocity (m/s): 20.0 -> '20', 17.5 -> '17.5'."""
    return f"{float(U):g}"


def study_velocity():
    """The {U} of the study's runs: gas.superficial_velocity."""
    return velocity_label(config["gas"]["superficial_velocity"])


def velocity_settings(wildcards, bend=False):
    """What the {U} wildcard sets in a rule's settings (attrition.sweep.preflight.
    velocity_changes: the superficial gas velocity and, above the study's, gas steps shortened
    in proportion, so that no run's gas Courant number exceeds the study's)."""
    gas = section(config, "gas", GasSettings, source="config")
    bend_settings = (
        section(config, "bend", BendSettings, source="config") if bend else None
    )
    return velocity_changes(gas, float(wildcards.U), bend=bend_settings)


def conveying_runs():
    """(U, restitution, seed) of every development run of the study (U its gas velocity)."""
    section = config["conveying"]
    U = study_velocity()
    return [(U, e, seed) for e in section["restitutions"] for seed in section["seeds"]]


def developed_file(U, e, seed):
    return expand(rules.develop.output.nc, U=U, e=e, seed=seed)[0]


def developed_files(wildcards):
    """Every developed state of the study, results/conveying/developed_U{U}_e{e}_s{seed}.nc."""
    return [developed_file(U, e, seed) for U, e, seed in conveying_runs()]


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
