# Shared by all stages: config validation, the wildcards' forms, and the one way a rule passes
# configuration to a verb (config_settings).
import copy
import dataclasses
import json

from snakemake.utils import validate

from attrition.bend.variants import VARIANTS
from attrition.sweep.preflight import check_study

validate(config, schema="../../config/schema.yaml")
# what the config alone says no job can run (solid fraction, time-step guard, CFL, held drag),
# refused now, naming the key, before any job deletes its output
check_study(config)

# The model stage's studies: one rule each (model.smk), named as the study, and one figure each.
MODEL_STUDIES = ["series_benchmark", "pde_verification", "model_limits"]


wildcard_constraints:
    U=r"[0-9.]+",
    e=r"[0-9.]+",
    seed=r"[0-9]+",
    n=r"[0-9]+",
    variant="|".join(VARIANTS),
    series="[a-z0-9_]+",
    study="|".join(MODEL_STUDIES),
    law="|_hertz",
    contact=r"kn[0-9]+|hertz",
    start="|_own",


def _config_at(mapping, path):
    """The value at a dotted path ("dem.scene") of a nested mapping."""
    node = mapping
    for key in path.split("."):
        node = node[key]
    return node


def _set_at(mapping, path, value):
    *parents, last = path.split(".")
    node = mapping
    for key in parents:
        node = node.setdefault(key, {})
    node[last] = value


def study_law():
    """The study's contact law (dem.contact and dem.materials, typed): the paper's where the
    config gives the paper's choices and the linear law."""
    from attrition.dem.scene import ContactLaw
    from attrition.io.settings import DemSettings, section

    return ContactLaw.from_settings(
        section(config, "dem", DemSettings, source="config")
    )


def contact_paths():
    """The config paths of the study's contact law that its runs pass: none for the paper's
    law (so that the paper's runs pass what they always have), else dem.contact and
    dem.materials."""
    from attrition.dem.scene import PAPER_LAW

    law = study_law()
    if dataclasses.replace(law.contact, hertz=None) == PAPER_LAW.contact:
        return []
    return ["dem.contact", "dem.materials"]


def config_settings(*paths, without=(), overrides=None):
    """The input function of a rule's `params.settings`: the parts of the config at the dotted
    `paths` (nesting kept: "dem.scene" gives {"dem": {"scene": ...}}), less the dotted paths in
    `without`, with `overrides(wildcards)` ({dotted path: value}) set, as JSON with sorted keys.

    Every rule passes its configuration this one way, `--settings '{params.settings}'`, and
    Snakemake reruns a job when its params change: so a rule reruns exactly when one of the keys
    it passes changes, and never for an edit elsewhere in the config.
    """

    def settings(wildcards):
        chosen = {}
        for path in paths:
            _set_at(chosen, path, copy.deepcopy(_config_at(config, path)))
        for path in without:
            parent, _, last = path.rpartition(".")
            (_config_at(chosen, parent) if parent else chosen).pop(last)
        for path, value in (overrides(wildcards) if overrides else {}).items():
            _set_at(chosen, path, value)
        return json.dumps(chosen, sort_keys=True)

    return settings
