# The attrition study: `snakemake --cores 2` (from the project root) builds every result, figure
# and benchmark; `snakemake --cores 2 sweep` the sweep of what sets D (workflow/rules/sweep.smk),
# `snakemake --cores 2 stability` the stability atlas (workflow/rules/stability.smk),
# `snakemake --cores 2 crosscheck` this DEM engine against LIGGGHTS
# (workflow/rules/crosscheck.smk), `snakemake --cores 2 pile_benchmark` both on the bend's pile
# (workflow/rules/pile.smk), `snakemake --cores 2 realism` and `sweep_stiff` whether D
# survives a physical contact (workflow/rules/realism.smk), `snakemake --cores 2 docs` the
# documentation site (workflow/rules/docs.smk).
# Threads and resources come from the workflow profile profiles/default/ (beside this file;
# Snakemake reads it by itself); the study itself is config/config.yaml.
from snakemake.utils import min_version

min_version("8.0")


configfile: "config/config.yaml"


# `snakemake --report results/report.html` (add `all sweep` for the sweep): every figure, film and
# D table marked report() in the rules, with its caption from workflow/report/, in categories
# numbered in the study's order (the report sorts them by name: "1 study figures" first). It opens
# on workflow/report/workflow.rst, which shows Figs. 1-3 and the Gwyn comparison (report.smk).
report: "workflow/report/workflow.rst"


include: "workflow/rules/report.smk"
include: "workflow/rules/common.smk"
include: "workflow/rules/model.smk"
include: "workflow/rules/literature.smk"
include: "workflow/rules/gas.smk"
include: "workflow/rules/dem.smk"
include: "workflow/rules/conveying.smk"
include: "workflow/rules/bend.smk"
include: "workflow/rules/sweep.smk"
include: "workflow/rules/stability.smk"
include: "workflow/rules/crosscheck.smk"
include: "workflow/rules/pile.smk"
include: "workflow/rules/realism.smk"
include: "workflow/rules/docs.smk"


rule all:
    default_target: True
    input:
        model_targets,
        literature_targets,
        gas_targets,
        dem_targets,
        conveying_targets,
        bend_targets,
