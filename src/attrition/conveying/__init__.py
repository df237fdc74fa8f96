"""The conveying stage: the paper's periodic pneumatic-conveying scene, coupled CFD-DEM
(Eqs. 4-16 of Lim & Wang 2005), run until developed.

:mod:`.cfd_dem` (the coupled step: DEM particles and the gas of :mod:`attrition.gas`),
:mod:`.development` (the scene from the settings and the development run), :mod:`.checkpoint`
(the coupled state as netCDF variables, for exact restarts), :mod:`.benchmark` (cost and error).
"""
