# Named input functions of the stability atlas (functions only; rules in stability.smk).
import importlib

from attrition.stability import ATLASES


def stability_settings(wildcards):
    """The configuration sections the solver's atlas reads (its module's SECTIONS), as JSON."""
    atlas = importlib.import_module(f"attrition.stability.{wildcards.solver}")
    return config_settings(*atlas.SECTIONS)(wildcards)
