"""The stability atlas: where each solver actually fails, against where its guard refuses.

Every solver of the project has a guard (the DEM refuses a step above t_c min(1/10, 0.07/|ln e|)
and stops on a large overlap, a NaN or runaway energy; the gas solver refuses a step above its CFL
and viscous limits; FTCS refuses D dt/dx^2 above 1/2; ...). The atlas sweeps each solver past its
guard, with the guard switched off by a keyword-only option of the solver's functions (never by the
configuration), and records where the solution first goes wrong: so the README can say, for each
solver, the measured boundary, the guard, the margin between them and the accuracy at the guard.

One module per solver, each with

``SECTIONS``
    the dotted configuration paths the atlas reads (the rule passes exactly these, so that an
    edit elsewhere reruns nothing);
``atlas_from_settings(section, *, scale) -> xarray.Dataset``
    the thin adapter: ``section(path, cls)`` returns the typed settings at a dotted path, and
    the adapter hands them to the module's pure atlas functions; ``scale`` is "full" (the
    README's atlas) or "reduced" (coarse sweeps of the same ranges, for CI and the tests).

and a figure in :mod:`attrition.figures.stability` of the same name. :data:`ATLASES` lists
them; ``attrition stability-atlas <solver>`` runs one, ``snakemake --cores 2 stability`` all.
"""

from __future__ import annotations

from typing import Final

ATLASES: Final = ("dem", "overlap", "gas", "coupling", "pde", "fits")
"""The atlas of each solver: a module of this package and one of
:mod:`attrition.figures.stability`, each with the same name."""

SCALES: Final = ("full", "reduced")
"""How much of each range an atlas sweeps: "full" for the README, "reduced" for CI."""
