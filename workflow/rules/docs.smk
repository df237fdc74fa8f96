# The documentation site (docs/, Sphinx with MyST-NB): `snakemake --cores 2 docs` builds the
# study's figures it shows, then the site into results/docs/html/, every tutorial executed and
# every warning an error. Needs the `docs` extra (pip install -e '.[docs]').


include: "docs_inputs.smk"


rule docs:
    input:
        model_targets,
        literature_targets,
        gas_targets,
        dem_targets,
        conveying_targets,
        bend_targets,
        sources=docs_sources,
    output:
        html="results/docs/html/index.html",
    log:
        "results/logs/docs/docs.log",
    benchmark:
        "results/benchmarks/rules/docs/docs.tsv"
    conda:
        "../envs/docs.yaml"
    params:
        scene=docs_scene,
    shell:
        "rm -rf docs/_generated results/docs/html && ATTRITION_RESULTS=results "
        "ATTRITION_SCENE='{params.scene}' sphinx-build -W --keep-going -b html docs results/docs/html > {log} 2>&1"
