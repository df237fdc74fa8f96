# The software every rule runs with: the attrition package (this checkout) and its dependencies.
# Used only with `snakemake --software-deployment-method conda`; by default the rules run in the
# active environment, where the README's set-up command installed the package.
channels:
  - conda-forge
dependencies:
  - python>=3.11
  - numpy
  - scipy
  - numba
  - xarray
  - netcdf4
  - lmfit
  - matplotlib
  - mpmath
  - pyyaml
  - jsonschema
  - meshio
  - pip
  - pip:
      - "-e ../.."
