# Named input functions of the literature stage (included by literature.smk; functions only, so
# that the linter's rule "no functions beside rules" holds).
from attrition.literature.records import image_path, load_record, points_path


def _literature_record(series):
    return f"{config['literature']['metadata_dir']}/{series}.yaml"


def _literature_image_points(series):
    return f"results/literature/{series}_points.csv"


def literature_series_input(wildcards):
    """A series' metadata record and, once digitised, its CSV: a new CSV reruns this series.
    A series whose record names an image takes the CSV that digitise-image makes from it.
    """
    record = _literature_record(wildcards.series)
    inputs = {"metadata": record}
    loaded = load_record(record)
    if image_path(loaded) is not None:
        inputs["points"] = _literature_image_points(wildcards.series)
        return inputs
    csv = points_path(loaded)
    if csv is not None:
        inputs["points"] = str(csv)
    return inputs


def literature_points_option(wildcards, input):
    """`--points <csv>` for a series digitised from its image; nothing for the others."""
    record = load_record(_literature_record(wildcards.series))
    if image_path(record) is None:
        return ""
    return f"--points {input.points}"


def literature_image_input(wildcards):
    """The record and the figure image of a series digitised from its image."""
    record = _literature_record(wildcards.series)
    picture = image_path(load_record(record))
    if picture is None:
        raise ValueError(
            f"{record} names no image: its points are not made by digitise-image"
        )
    return {"metadata": record, "image": str(picture)}


def literature_diagnostics():
    """The diagnostic figure of every series digitised from its image (none shipped)."""
    return [
        f"results/figures/digitised_{series}.png"
        for series in config["literature"]["series"]
        if image_path(load_record(_literature_record(series))) is not None
    ]


def literature_series_files(wildcards):
    """Every series file, in the order of config literature.series."""
    return expand(
        rules.literature_digitise.output.nc, series=config["literature"]["series"]
    )


def literature_targets(wildcards):
    """Results of the literature stage: the fits of every series, the three figures and the D
    table."""
    return [
        rules.literature_fit.output.nc,
        rules.literature_fig1.output.png,
        rules.literature_fig2.output.png,
        rules.literature_gwyn_comparison.output.png,
        rules.literature_table.output.html,
        *literature_diagnostics(),
    ]
