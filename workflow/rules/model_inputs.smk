# Named input functions of the model stage (functions only; rules in model.smk).


def model_targets(wildcards):
    """Results of the model stage (Eqs. 1-3): benchmark, PDE verification, figures."""
    return [
        rules.series_benchmark.output.nc,
        rules.pde_verification.output.nc,
        *expand(rules.plot_model.output.png, study=MODEL_STUDIES),
    ]


def model_study_file(wildcards):
    """The result a model figure draws: the output of the rule named after the study."""
    return getattr(rules, wildcards.study).output.nc


def model_figure_name(wildcards):
    """The `attrition plot-model` figure for a model study: series_benchmark -> series-benchmark."""
    return wildcards.study.replace("_", "-")
