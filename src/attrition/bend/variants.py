"""Labels of the bend runs: which impacts attrite, and the file variant of each kind of run
(a module of its own, so that the fits and figures read them without the simulation)."""

from __future__ import annotations

from typing import Final

__all__ = ["COMPARISON_VARIANTS", "IMPACT_CHOICES", "VARIANTS"]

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
