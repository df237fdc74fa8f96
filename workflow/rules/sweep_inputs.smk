# Named input functions of the sweep (functions only; rules in sweep.smk). One development and
# one bend per superficial gas velocity x restitution coefficient x seed of the sweep section:
# the same rules and files as the study's (conveying.smk, bend.smk), so the points where the
# sweep meets the study (U = gas.superficial_velocity, its restitutions and seeds) are run once.


def sweep_runs():
    """(U, restitution, seed) of every sweep point, U as its {U} wildcard."""
    section = config["sweep"]
    return [
        (velocity_label(U), e, seed)
        for U in section["velocities"]
        for e in section["restitutions"]
        for seed in section["seeds"]
    ]


def sweep_bend_files(wildcards):
    """The bend run of every sweep point (the seed-ensemble variant '')."""
    return [bend_file(U, e, seed) for U, e, seed in sweep_runs()]


def sweep_developed_files(wildcards):
    """The developed state each sweep bend started from, in the order of sweep_bend_files."""
    return [developed_file(U, e, seed) for U, e, seed in sweep_runs()]


SWEEP_FIGURES = ["temperature", "velocity"]


def sweep_targets(wildcards):
    """The sweep's summary, its analysis, its figures and its D table."""
    return [
        rules.sweep_summary.output.nc,
        rules.sweep_laws.output.nc,
        *expand(rules.sweep_figure.output.png, figure=SWEEP_FIGURES),
        rules.sweep_table.output.html,
    ]
