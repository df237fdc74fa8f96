# Named input functions of the literature stage (included by literature.smk; functions only, so
# that the linter's rule "no functions beside rules" holds).
from attrition.literature.records import load_record, points_path


def literature_series_input(wildcards):
    """A series' metadata record and, once digitised, its CSV: a new CSV reruns this series."""
    record = f"{config['literature']['metadata_dir']}/{wildcards.series}.yaml"
    inputs = {"metadata": record}
    csv = points_path(load_record(record))
    if csv is not None:
        inputs["points"] = str(csv)
    return inputs


def literature_series_files(wildcards):
    """Every series file, in the order of config literature.series."""
    return expand(
        rules.literature_digitise.output.nc, series=config["literature"]["series"]
    )


def literature_targets(wildcards):
    """Results of the literature stage: the fits of every series and the three figures."""
    return [
        rules.literature_fit.output.nc,
        rules.literature_fig1.output.png,
        rules.literature_fig2.output.png,
        rules.literature_gwyn_comparison.output.png,
    ]
