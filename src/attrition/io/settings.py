"""Typed settings: every section of ``config/config.yaml`` as a frozen dataclass, parsed once.

The configuration is validated against ``config/schema.yaml`` (:mod:`attrition.io.config`), then
turned into the dataclasses below by :func:`section` (one section) or :func:`study_settings` (the
whole file). Field names are the config keys; ``config/schema.yaml`` describes each one, with its
units. Physics code takes these objects (or parameters built from them), never the raw mapping:
this module is the only place that reads the configuration by key.

A field typed ``X | None`` may be absent: a rule passes only the keys a step depends on (so that
editing a fit option does not rerun a simulation), and the parts it leaves out arrive as ``None``.
Lists become tuples (the settings are frozen and hashable).
"""

from __future__ import annotations

import dataclasses
import types
import typing
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, TypeVar

from attrition.io.errors import InputError, number_as_text_hint, shown

__all__ = [
    "BendFitSettings",
    "BendSettings",
    "ConveyingBenchmarkSettings",
    "ConveyingSettings",
    "CoupledBenchmarkSettings",
    "DemAccuracySettings",
    "DemBenchmarkSettings",
    "DemContactSettings",
    "DemCrosscheckSettings",
    "DemPileSettings",
    "DemSceneSettings",
    "DemSettings",
    "DevelopmentSettings",
    "FigureSettings",
    "FitSettings",
    "GasBenchmarkSettings",
    "GasCouplingSettings",
    "GasGridSettings",
    "GasSettings",
    "GhadiriSettings",
    "HertzSettings",
    "HistogramSettings",
    "LiteratureSettings",
    "MaterialSettings",
    "ModelLimitsSettings",
    "ModelSettings",
    "PdeVerificationSettings",
    "PiecesSettings",
    "PoiseuilleSettings",
    "RealismSettings",
    "SeriesBenchmarkSettings",
    "SettingsError",
    "StiffSweepSettings",
    "StudySettings",
    "as_config",
    "section",
    "study_settings",
]


class SettingsError(InputError):
    """A configuration mapping does not fit the settings it is read into."""


# --- model (Eqs. 1-3) -------------------------------------------------------------------------


@dataclass(frozen=True)
class SeriesBenchmarkSettings:
    tau_min: float
    tau_max: float
    n_error_points: int
    timing_array_size: int
    naive_terms: tuple[int, ...]
    repeats: int
    max_timing_seconds: float


@dataclass(frozen=True)
class PdeVerificationSettings:
    tau_end: float
    space_points: tuple[int, ...]
    courant_cn: float
    lambda_ftcs: float
    rannacher_steps: int


@dataclass(frozen=True)
class ModelLimitsSettings:
    tau_min: float
    tau_max: float


@dataclass(frozen=True)
class ModelSettings:
    series_benchmark: SeriesBenchmarkSettings | None = None
    pde_verification: PdeVerificationSettings | None = None
    model_limits: ModelLimitsSettings | None = None


# --- fits and figures (shared by the literature and bend stages) -------------------------------


@dataclass(frozen=True)
class FitSettings:
    """The least-squares fits (:func:`attrition.fitting.fit_curve`): the models, the confidence
    level, the threshold of the profile interval and ``robust`` (``none``: least squares over
    every point; ``outlier-test``: a point the Bonferroni test names is left out;
    ``bisquare``: Tukey's bisquare M-estimate, far points weighed down or left out)."""

    models: tuple[str, ...]
    confidence: float
    profile_threshold: float
    robust: str


@dataclass(frozen=True)
class BendFitSettings(FitSettings):
    """The bend's fits (those of :class:`FitSettings`), the levels of the window-free
    estimators (fractions of a run's final W' at which their windows end), the sieve of the
    third reading of W' and the times of the size distributions."""

    rise_fraction: float
    short_time_fraction: float
    sieve_size: float
    snapshot_times: tuple[float, ...]


@dataclass(frozen=True)
class FigureSettings:
    dpi: int


@dataclass(frozen=True)
class LiteratureSettings:
    metadata_dir: str | None = None
    series: tuple[str, ...] | None = None
    reported_points: int | None = None
    fit: FitSettings | None = None
    figures: FigureSettings | None = None


# --- gas (Eqs. 10-16) -------------------------------------------------------------------------


@dataclass(frozen=True)
class GasGridSettings:
    cells_across: int
    axial_cells: int


@dataclass(frozen=True)
class GasCouplingSettings:
    interval: int
    hold: str


@dataclass(frozen=True)
class PoiseuilleSettings:
    pipe_diameter: float
    cells_across: tuple[int, ...]
    superficial_velocity: float
    steady_tolerance: float


@dataclass(frozen=True)
class CoupledBenchmarkSettings:
    pipe_length: float
    particles: int
    particle_diameter: float
    particle_density: float
    particle_speed: float
    steps: int


@dataclass(frozen=True)
class GasBenchmarkSettings:
    poiseuille: PoiseuilleSettings
    coupled: CoupledBenchmarkSettings


@dataclass(frozen=True)
class GasSettings:
    fluid_density: float
    viscosity: float
    gravity: float
    superficial_velocity: float
    grid: GasGridSettings
    cfl: float
    pressure_rtol: float
    pressure_maxiter: int
    coupling: GasCouplingSettings
    benchmark: GasBenchmarkSettings | None = None


# --- DEM (Eqs. 4-9) ---------------------------------------------------------------------------


@dataclass(frozen=True)
class DemSceneSettings:
    n_particles: int
    diameter: float
    density: float
    pipe_diameter: float
    pipe_length: float
    stiffness_normal: float
    stiffness_tangential: float
    friction: float
    cohesion: float
    restitution_pp: float
    restitution_pw: float
    tangential_damping_ratio: float
    time_step: float
    gravity: tuple[float, ...]
    skin: float
    overlap_limit: float
    seed: int
    velocity_mean: tuple[float, ...]
    velocity_spread: tuple[float, ...]


@dataclass(frozen=True)
class DemAccuracySettings:
    restitutions: tuple[float, ...]
    dt_fractions: tuple[float, ...]
    box_particles: int
    box_contact_times: int


@dataclass(frozen=True)
class DemBenchmarkSettings:
    particles: tuple[int, ...]
    threads: tuple[int, ...]
    steps: int
    timed_steps: int
    timed_particle_steps: int
    sort_every: int
    accuracy: DemAccuracySettings


@dataclass(frozen=True)
class HertzSettings:
    """The Hertz-Mindlin law's settings (:mod:`attrition.dem.hertz`): the material (a name of
    ``dem.materials``), the factor its Young's modulus is lowered by (the reduced-modulus
    practice of DEM codes; 1: the real modulus) and the largest impact speed the time step
    must resolve (m/s)."""

    material: str
    modulus_reduction: float = 1.0
    design_impact_speed: float = 30.0


@dataclass(frozen=True)
class DemContactSettings:
    """The contact law (:mod:`attrition.dem.contact`): ``law`` ``linear`` (the paper's springs,
    ``dem.scene.stiffness_*``) or ``hertz`` (``hertz``), and its choices; the defaults are the
    paper's."""

    coulomb_normal: str = "elastic"
    sliding_force: str = "spring_and_dashpot"
    lever_arm: str = "radius"
    force_velocity: str = "predicted"
    contact_onset: str = "resolved"
    law: str = "linear"
    hertz: HertzSettings | None = None


@dataclass(frozen=True)
class MaterialSettings:
    """One material of ``dem.materials``: Young's modulus (Pa), Poisson's ratio and the source
    of both values."""

    name: str
    young_modulus: float
    poisson_ratio: float
    source: str


@dataclass(frozen=True)
class DemCrosscheckSettings:
    """The cross-check against LIGGGHTS (:mod:`attrition.dem.crosscheck`)."""

    duration: float
    record_interval: float
    replicas: int
    perturbation: float


@dataclass(frozen=True)
class DemPileSettings:
    """The bend's pile as a benchmark scene (:mod:`attrition.dem.pile`): the body force that
    packs the particles against the top wall (m/s^2, along +z, in place of gravity), the length
    of pipe below the wall they are inserted in (m), how long they settle (s), and the steps and
    repeats of each engine's timed window."""

    body_force: float
    insertion_length: float
    settle_time: float
    timed_steps: int
    repeats: int


@dataclass(frozen=True)
class DemSettings:
    scene: DemSceneSettings
    benchmark: DemBenchmarkSettings | None = None
    contact: DemContactSettings | None = None
    crosscheck: DemCrosscheckSettings | None = None
    materials: tuple[MaterialSettings, ...] | None = None
    pile: DemPileSettings | None = None


# --- conveying (the coupled CFD-DEM development runs) -----------------------------------------


@dataclass(frozen=True)
class DevelopmentSettings:
    duration: float
    record_interval: float
    checkpoint_interval: float
    developed_window: float
    developed_tolerance: float
    radial_bins: int


@dataclass(frozen=True)
class ConveyingBenchmarkSettings:
    seed: int
    cost_duration: float
    threads: tuple[int, ...]
    error_duration: float
    grids: tuple[tuple[int, ...], ...]
    intervals: tuple[int, ...]


@dataclass(frozen=True)
class ConveyingSettings:
    restitutions: tuple[float, ...] | None = None
    seeds: tuple[int, ...] | None = None
    half_time_step: bool | None = None
    development: DevelopmentSettings | None = None
    benchmark: ConveyingBenchmarkSettings | None = None


# --- bend (Eqs. 17-20, Fig. 3) ----------------------------------------------------------------


@dataclass(frozen=True)
class PiecesSettings:
    min_diameter: float
    growth_time: float


@dataclass(frozen=True)
class GhadiriSettings:
    chipping_speed: float
    fragmentation_speed: float
    coefficient: float


@dataclass(frozen=True)
class HistogramSettings:
    speed_max: float
    bins: int


@dataclass(frozen=True)
class BendSettings:
    duration: float
    record_interval: float
    chunk_interval: float
    gas_time_step: float
    overlap_limit: float
    impacts: str
    fragments: str
    pieces: PiecesSettings
    ghadiri: GhadiriSettings
    near_wall_distance: float
    histogram: HistogramSettings
    snapshot_interval: float
    transits: float | None = None
    max_duration: float | None = None
    comparison_impacts: str | None = None
    comparison_seeds: str | None = None
    fit: BendFitSettings | None = None
    figures: FigureSettings | None = None


# --- the sweep (what sets D) -----------------------------------------------------------------


@dataclass(frozen=True)
class SweepSettings:
    """The sweep's grid: superficial gas velocities (m/s), restitution coefficients and seeds;
    every point is developed and bent with the study's other settings."""

    velocities: tuple[float, ...]
    restitutions: tuple[float, ...]
    seeds: tuple[int, ...]
    figures: FigureSettings | None = None


# --- the realism stage (does D survive a physical contact?) -----------------------------------


@dataclass(frozen=True)
class StiffSweepSettings:
    """The sweep past 20 m/s at one linear stiffness ``stiffness`` (N/m)."""

    stiffness: float
    velocities: tuple[float, ...]
    restitutions: tuple[float, ...]
    seeds: tuple[int, ...]


@dataclass(frozen=True)
class RealismSettings:
    """The realism stage: bends of the developed states at ``velocity`` (m/s), ``restitutions``
    and ``seeds`` with each linear stiffness of ``stiffnesses`` (N/m) and, with ``hertz``, the
    Hertz law; the whole run at ``developed_stiffnesses``; and the stiff sweep."""

    velocity: float
    restitutions: tuple[float, ...]
    seeds: tuple[int, ...]
    stiffnesses: tuple[float, ...]
    hertz: bool
    developed_stiffnesses: tuple[float, ...]
    sweep: StiffSweepSettings
    figures: FigureSettings | None = None


# --- the stability atlas ---------------------------------------------------------------------


@dataclass(frozen=True)
class StabilitySettings:
    """The stability atlas: ``scale`` "full" (the README's atlas) or "reduced" (CI's)."""

    scale: str
    figures: FigureSettings | None = None


# --- the whole study --------------------------------------------------------------------------


@dataclass(frozen=True)
class StudySettings:
    """Every section of the configuration; a section a step does not need may be ``None``."""

    model: ModelSettings | None = None
    literature: LiteratureSettings | None = None
    gas: GasSettings | None = None
    dem: DemSettings | None = None
    conveying: ConveyingSettings | None = None
    bend: BendSettings | None = None
    sweep: SweepSettings | None = None
    stability: StabilitySettings | None = None
    realism: RealismSettings | None = None


T = TypeVar("T")

_SCALARS: dict[type, type] = {float: float, int: int, str: str}


def _optional(annotation: Any) -> tuple[Any, bool]:
    """(the type inside ``X | None``, True) or (``annotation``, False)."""
    if isinstance(annotation, types.UnionType) or typing.get_origin(annotation) is typing.Union:
        members = [a for a in typing.get_args(annotation) if a is not type(None)]
        if len(members) == 1 and len(typing.get_args(annotation)) == 2:
            return members[0], True
    return annotation, False


def _convert(value: Any, annotation: Any, where: str, source: str) -> Any:
    def refuse(expected: str) -> SettingsError:
        return SettingsError(f"{source}: field '{where}' = {shown(value)}: expected {expected}")

    if dataclasses.is_dataclass(annotation):
        if not isinstance(value, Mapping):
            raise refuse(f"a mapping of {annotation.__name__} keys")
        return _build(annotation, value, where, source)
    if annotation is bool:
        if not isinstance(value, bool):
            raise refuse("true or false")
        return value
    if annotation in _SCALARS:
        if isinstance(value, bool) or not isinstance(value, (int, float, str)):
            raise refuse(annotation.__name__)
        if annotation is int and not (isinstance(value, int) or float(value).is_integer()):
            raise refuse("an integer")
        if annotation is str and not isinstance(value, str):
            raise refuse("a string")
        if annotation is not str and isinstance(value, str):
            raise refuse(annotation.__name__ + number_as_text_hint(value))
        return _SCALARS[annotation](value)
    if typing.get_origin(annotation) is tuple:
        (item, _ellipsis) = typing.get_args(annotation)
        if isinstance(value, (str, bytes, Mapping)) or not hasattr(value, "__iter__"):
            raise refuse("a list")
        return tuple(_convert(v, item, f"{where}[{i}]", source) for i, v in enumerate(value))
    raise TypeError(f"settings field '{where}': unsupported annotation {annotation!r}")


def _build(cls: type[T], mapping: Mapping[str, Any], where: str, source: str) -> T:
    hints = typing.get_type_hints(cls)
    fields = [f.name for f in dataclasses.fields(cls)]
    unknown = sorted(set(mapping) - set(fields))
    if unknown:
        names = ", ".join(f"'{where}.{k}'" if where else f"'{k}'" for k in unknown)
        raise SettingsError(f"{source}: unknown field(s) {names} for {cls.__name__}")
    values = {}
    defaults = {f.name for f in dataclasses.fields(cls) if f.default is not dataclasses.MISSING}
    for name in fields:
        path = f"{where}.{name}" if where else name
        annotation, optional = _optional(hints[name])
        if name not in mapping and name in defaults:
            continue  # the dataclass's default
        if name not in mapping or (optional and mapping[name] is None):
            if not optional:
                raise SettingsError(f"{source}: field '{path}' is missing")
            values[name] = None
            continue
        values[name] = _convert(mapping[name], annotation, path, source)
    return cls(**values)


def section(config: Mapping[str, Any], path: str, cls: type[T], *, source: str = "<config>") -> T:
    """The part of ``config`` at dotted ``path`` (``"dem.scene"``), as a ``cls`` instance.

    Raises :class:`SettingsError` naming ``source``, the field and the value when a key is
    missing, unknown or of the wrong type.
    """
    node: Any = config
    walked = []
    for key in path.split("."):
        walked.append(key)
        if not isinstance(node, Mapping) or key not in node:
            raise SettingsError(f"{source}: field '{'.'.join(walked)}' is missing")
        node = node[key]
    if not isinstance(node, Mapping):
        raise SettingsError(f"{source}: field '{path}' = {shown(node)}: expected a mapping")
    return _build(cls, node, path, source)


def study_settings(config: Mapping[str, Any], *, source: str = "<config>") -> StudySettings:
    """The whole configuration (or the sections of it present) as :class:`StudySettings`."""
    if not isinstance(config, Mapping):
        raise SettingsError(f"{source}: expected a mapping of config sections, got {shown(config)}")
    return _build(StudySettings, config, "", source)


def as_config(settings: Any) -> Any:
    """Settings back as plain config data (dicts and lists; absent parts left out), for
    provenance attributes and checkpoint identities. ``study_settings(as_config(s)) == s``."""
    if dataclasses.is_dataclass(settings):
        return {
            f.name: as_config(getattr(settings, f.name))
            for f in dataclasses.fields(settings)
            if getattr(settings, f.name) is not None
        }
    if isinstance(settings, tuple):
        return [as_config(v) for v in settings]
    return settings
