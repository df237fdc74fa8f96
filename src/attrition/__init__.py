"""attrition: granular attrition as diffusion in particle-size space (Lim & Wang 2005), reproduced.

Modules, by the paper's equations
---------------------------------
model, model_kernels   Eqs. 1-3: the exact attrited fraction W'(t), W(x, t), limits, Gwyn and
                       first-order comparison models (Numba ufuncs behind a checked API).
pde                    a finite-difference solver of Eq. 1 (Crank-Nicolson, FTCS) to verify 2-3.
reference              40-digit mpmath values of Eq. 3.
studies                the model stage's benchmark and verification datasets.
literature, digitise   the eleven literature series of Figs. 1-2: metadata, digitised points.
fitting                lmfit fits of Eq. 3 (D), Gwyn (K, m) and first order to a series.
dem                    the Numba DEM engine, Eqs. 4-9.
drag, gas, coupling    Eqs. 10-16: Di Felice drag, the volume-averaged gas, the coupling.
cfd_dem, conveying     the coupled CFD-DEM and the paper's pneumatic-conveying scene.
checkpoint             a coupled state as netCDF variables (runs continue bit for bit).
breakage, fragments    Eqs. 17-20: Ghadiri chipping and fragmentation, the fines tally.
netcdf, config, cli    self-describing results, the validated configuration, the CLI.
figures                every figure, as a function of result Datasets.
"""

from attrition.io.netcdf import package_version

__version__ = package_version()
