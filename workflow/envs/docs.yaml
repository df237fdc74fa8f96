# The software of the docs rule: the attrition package with its `docs` extra (Sphinx, MyST-NB,
# the theme, sphinx-argparse, a Jupyter kernel for the tutorials). Used only with
# `snakemake --software-deployment-method conda`; by default the rule runs in the active
# environment (pip install -e '.[docs]').
channels:
  - conda-forge
dependencies:
  - python>=3.11
  - pip
  - pip:
      - "-e ../..[docs]"
