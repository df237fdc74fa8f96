# The literature stage (Figs. 1-2 of Lim & Wang 2005): one file per series (its digitised points,
# or the paper's reported curve while it has none), one fit of them all, three figures. A series
# whose record names an image has its points found in it first (digitise-image).


include: "literature_inputs.smk"


rule literature_digitise_image:
    input:
        unpack(literature_image_input),
    output:
        points="results/literature/{series}_points.csv",
        png=report(
            "results/figures/digitised_{series}.png",
            caption="../report/literature_digitised.rst",
            category="4 literature",
            subcategory="figures",
        ),
    log:
        "results/logs/literature/digitise_image_{series}.log",
    conda:
        "../envs/attrition.yaml"
    shell:
        "attrition digitise-image {input.metadata} --out {output.points} "
        "--diagnostic {output.png} > {log} 2>&1"


rule literature_digitise:
    input:
        unpack(literature_series_input),
    output:
        nc="results/literature/{series}.nc",
    log:
        "results/logs/literature/digitise_{series}.log",
    conda:
        "../envs/attrition.yaml"
    params:
        settings=config_settings("literature.reported_points"),
        points=literature_points_option,
    shell:
        "attrition digitise {input.metadata} --settings '{params.settings}' {params.points} "
        "--out {output.nc} > {log} 2>&1"


rule literature_fit:
    input:
        series=literature_series_files,
    output:
        nc="results/fits/literature.nc",
    log:
        "results/logs/literature/fit.log",
    benchmark:
        "results/benchmarks/rules/literature_fit.tsv"
    conda:
        "../envs/attrition.yaml"
    params:
        settings=config_settings("literature.fit"),
    shell:
        "attrition fit {input.series} --settings '{params.settings}' --out {output.nc} "
        "> {log} 2>&1"


rule literature_fig1:
    input:
        fits=rules.literature_fit.output.nc,
    output:
        png=report(
            "results/figures/fig1.png",
            caption="../report/literature_fig1.rst",
            category="1 study figures",
        ),
    log:
        "results/logs/literature/fig1.log",
    conda:
        "../envs/attrition.yaml"
    params:
        settings=config_settings("literature.figures"),
    shell:
        "attrition plot-literature fig1 {input.fits} --settings '{params.settings}' "
        "--out {output.png} > {log} 2>&1"


rule literature_fig2:
    input:
        fits=rules.literature_fit.output.nc,
    output:
        png=report(
            "results/figures/fig2.png",
            caption="../report/literature_fig2.rst",
            category="1 study figures",
        ),
    log:
        "results/logs/literature/fig2.log",
    conda:
        "../envs/attrition.yaml"
    params:
        settings=config_settings("literature.figures"),
    shell:
        "attrition plot-literature fig2 {input.fits} --settings '{params.settings}' "
        "--out {output.png} > {log} 2>&1"


rule literature_gwyn_comparison:
    input:
        fits=rules.literature_fit.output.nc,
    output:
        png=report(
            "results/figures/gwyn_comparison.png",
            caption="../report/literature_gwyn_comparison.rst",
            category="1 study figures",
        ),
    log:
        "results/logs/literature/gwyn_comparison.log",
    conda:
        "../envs/attrition.yaml"
    params:
        settings=config_settings("literature.figures"),
    shell:
        "attrition plot-literature gwyn-comparison {input.fits} --settings '{params.settings}' "
        "--out {output.png} > {log} 2>&1"


rule literature_table:
    input:
        nc=rules.literature_fit.output.nc,
    output:
        html=report(
            "results/tables/literature_D.html",
            caption="../report/literature_table.rst",
            category="4 literature",
            subcategory="tables",
        ),
    log:
        "results/logs/literature/table.log",
    conda:
        "../envs/attrition.yaml"
    shell:
        "attrition report-table {input.nc} --title 'D of the literature series' --out {output.html} > {log} 2>&1"
