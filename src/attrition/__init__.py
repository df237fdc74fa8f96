"""attrition: granular attrition as diffusion in particle-size space (Lim & Wang 2005), reproduced.

Modules
-------
model     Eqs. 1-3: the exact attrited fraction W'(t), W(x, t), limits, Gwyn and first-order models.
pde       a finite-difference solver of Eq. 1 (Crank-Nicolson, FTCS) to verify Eqs. 2-3.
netcdf    self-describing, atomically written netCDF results with provenance.
config    the study configuration, validated against config/schema.yaml.
"""

from attrition.netcdf import package_version

__version__ = package_version()
