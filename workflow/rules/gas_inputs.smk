# Named input functions of the gas stage (included by gas.smk; functions only, so that the
# linter's rule "no functions beside rules" holds).


def gas_targets(wildcards):
    """Results of the gas stage: the gas solver's verification and cost benchmark."""
    return [rules.gas_benchmark.output.nc]
