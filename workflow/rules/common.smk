# Shared by all stages: config validation and the named input functions.
from snakemake.utils import validate

validate(config, schema="../../config/schema.yaml")


def model_targets(wildcards):
    """Results of the model stage (Eqs. 1-3): benchmark, PDE verification, figures."""
    return [
        "results/model/series_benchmark.nc",
        "results/figures/series_benchmark.png",
        "results/model/pde_verification.nc",
        "results/figures/pde_verification.png",
        "results/figures/model_limits.png",
    ]


def model_figure_name(wildcards):
    """The `attrition plot-model` figure for a model study: series_benchmark -> series-benchmark."""
    return wildcards.study.replace("_", "-")
