"""Labels of the bend runs (which impacts attrite, the file variant of each kind of run) and
the paper's D they are compared with: a module of its own, so that the fits and figures read
them without importing the simulation."""

from __future__ import annotations

import math
from typing import Final

__all__ = ["COMPARISON_VARIANTS", "IMPACT_CHOICES", "PAPER_D", "VARIANTS", "paper_D"]

#: Attrition diffusivities of Fig. 3 of Lim & Wang (2005), 1/s, by coefficient of restitution.
PAPER_D: Final = {0.06: 8.74e-3, 0.3: 1.22e-2, 0.4: 0.128}

#: ``bend.impacts``: particle-wall and particle-particle impacts, every wall, the imposed wall
IMPACT_CHOICES: Final = ("walls", "top_wall", "walls_and_particles")
#: the file variant of the comparison bends, which count ``bend.comparison_impacts``
COMPARISON_VARIANTS: Final = {
    "walls": "_walls",
    "top_wall": "_topwall",
    "walls_and_particles": "_pairs",
}
#: labels of bend runs: the seed ensemble (''), the first seed at half the DEM time step, and
#: the comparison bends (:data:`COMPARISON_VARIANTS`)
VARIANTS: Final = ("", "_halfdt", *COMPARISON_VARIANTS.values())


def paper_D(restitution: float) -> float:
    """The paper's D (1/s) at this restitution coefficient, NaN if the paper has none."""
    for e, D in PAPER_D.items():
        if math.isclose(e, restitution, rel_tol=1e-9):
            return D
    return math.nan
