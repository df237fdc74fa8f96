"""attrition: granular attrition as diffusion in particle-size space (Lim & Wang 2005), reproduced.

One subpackage per stage of the study; each paper equation lives in one file:

=============  ==========================================================================
Eq. 1          ``model/pde.py`` (finite differences, verifying Eqs. 2-3)
Eqs. 2-3, 21   ``model/diffusion.py`` (W(x, t), W'(t) exact; the Eq. 21 argument replaced),
               summed in ``model/kernels.py``; 40-digit values in ``model/reference.py``
Eqs. 4-5       ``dem/kernels.py`` (Newton's laws, velocity Verlet)
Eqs. 6-9       ``dem/contact.py`` (spring-dashpot contacts, Coulomb friction; their inline
               Numba forms in ``dem/kernels.py``)
Eqs. 10-14     ``gas/drag.py`` (Di Felice drag, Eq. 14 with mu_f for the paper's u_c)
Eqs. 15-16     ``gas/solver.py`` (Eq. 16's predictor) and ``gas/poisson.py`` (Eq. 15's
               projection); eps and F from the particles in ``gas/coupling.py``
Eqs. 17-20     ``bend/breakage.py`` (Ghadiri chipping and fragmentation)
=============  ==========================================================================

Stages: :mod:`.model` (Eqs. 1-3), :mod:`.fitting` (lmfit fits of Eq. 3, Gwyn, first order, and
the one fits -> Dataset builder), :mod:`.literature` (the series of Figs. 1-2), :mod:`.dem`
(the DEM engine), :mod:`.gas` (gas, drag, coupling), :mod:`.conveying` (coupled CFD-DEM
development runs), :mod:`.bend` (the bend experiment of Fig. 3), :mod:`.figures`, :mod:`.cli`
(the ``attrition`` command); :mod:`.io` holds what every stage shares: typed settings parsed
once (``io/settings.py``), self-describing netCDF (``io/netcdf.py``), input checks, progress
lines and the results comparison (``io/compare.py``).
"""

from attrition.io.netcdf import package_version

__version__ = package_version()
