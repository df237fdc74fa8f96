"""The bend experiment (Fig. 3 of Lim & Wang 2005): a wall imposed on each developed conveying
state, Ghadiri's attrition at the impacts (Eqs. 17-20), W'(t) and its fitted D.

:mod:`.breakage` (Eqs. 17-20 over arrays of impacts), :mod:`.fragments` (the fines tally and
W'(t)), :mod:`.pieces` (pieces inserted as DEM particles), :mod:`.state` (the run state and its
step functions), :mod:`.run` (the scene and the driver loop), :mod:`.output` (the result file),
:mod:`.fits` (D per restitution coefficient from every run), :mod:`.variants` (the labels of
the runs: impacts, file variants).
"""
