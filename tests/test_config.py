"""The study configuration validates against its schema; bad values are named; every key reaches
the code through the typed settings (attrition.io.settings), and nothing else reads it by key."""

import ast
import copy
import dataclasses
import functools
import re
import typing
from pathlib import Path

import jsonschema
import pytest
import yaml

from attrition.io.config import ConfigError, load_config, validate_config
from attrition.io.settings import StudySettings, as_config, study_settings

ROOT = Path(__file__).resolve().parents[1]


def test_shipped_config_is_valid():
    config = load_config(ROOT / "config" / "config.yaml")
    assert "model" in config


def _schema():
    return yaml.safe_load((ROOT / "config" / "schema.yaml").read_text())


def test_the_schema_is_a_valid_draft_2020_12_schema():
    schema = _schema()
    assert schema["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    jsonschema.Draft202012Validator.check_schema(schema)


def _is_object(node):
    return node.get("type") == "object" or "properties" in node


def _schema_keys(node, where="config"):
    """(dotted path, schema node) of every key the schema describes: the properties of every
    object, those of the items of an array of objects (``path[]``) and of ``$defs``."""
    keys = []
    for name, child in node.get("properties", {}).items():
        keys.append((f"{where}.{name}", child))
        keys += _schema_keys(child, f"{where}.{name}")
    items = node.get("items")
    if isinstance(items, dict) and _is_object(items):
        keys += _schema_keys(items, f"{where}[]")
    for name, child in node.get("$defs", {}).items():
        keys += _schema_keys(child, f"{where}.$defs.{name}")
    return keys


def _leaves(schema):
    """The keys that hold a value: neither an object nor an array of objects."""
    return [
        (where, node)
        for where, node in _schema_keys(schema)
        if not _is_object(node)
        and not (isinstance(node.get("items"), dict) and _is_object(node["items"]))
    ]


def _is_numeric(node):
    """A number or an integer, or an array (of arrays) of them."""
    kind = node.get("type")
    if kind in ("number", "integer"):
        return True
    return kind == "array" and isinstance(node.get("items"), dict) and _is_numeric(node["items"])


def test_every_schema_property_has_a_description():
    missing = [
        where
        for where, node in _schema_keys(_schema())
        if not (isinstance(node.get("description"), str) and node["description"].strip())
    ]
    assert not missing, missing


def test_the_walk_reaches_every_kind_of_leaf():
    """The unit tests below see the leaves inside arrays of objects and nested arrays."""
    leaves = dict(_leaves(_schema()))
    assert "config.dem.materials[].young_modulus" in leaves
    assert "config.conveying.benchmark.grids" in leaves
    assert _is_numeric(leaves["config.conveying.benchmark.grids"])
    assert not _is_numeric(leaves["config.bend.impacts"])  # an enum
    assert len(leaves) > 100


def test_every_numeric_key_states_its_units():
    missing = [
        where
        for where, node in _leaves(_schema())
        if _is_numeric(node) and not (isinstance(node.get("units"), str) and node["units"].strip())
    ]
    assert not missing, "numeric keys without units: " + ", ".join(missing)


def test_only_numeric_keys_state_units():
    """Strings, booleans, enums and sections have no units."""
    schema = _schema()
    numeric = {where for where, node in _leaves(schema) if _is_numeric(node)}
    stray = [where for where, node in _schema_keys(schema) if "units" in node]
    stray = [where for where in stray if where not in numeric]
    assert not stray, stray


# UDUNITS symbols the configuration may use (add one here when a key needs it).
_UNIT_SYMBOLS = {
    "m", "s", "kg", "g", "N", "Pa", "J", "W", "K", "rad", "sr", "mol", "A", "V", "Hz",
    "inch", "min", "h", "d",
}  # fmt: skip
_UNIT_TOKEN = re.compile(r"(?P<symbol>[A-Za-z]+)(?P<exponent>[+-]?[1-9][0-9]*)?")


def _unit_problem(units):
    """Why ``units`` is not a UDUNITS product of powers (``"m s-1"``, ``"s2 kg-1"``, ``"1"``):
    space-separated symbols of :data:`_UNIT_SYMBOLS`, each at most once, each with an optional
    signed integer exponent other than 0; or None where it is one."""
    if not isinstance(units, str):
        return f"{units!r} is not a string"
    if units == "1":
        return None
    tokens = units.split(" ")
    seen = set()
    for token in tokens:
        match = _UNIT_TOKEN.fullmatch(token)
        if not match:
            return f"{token!r} of {units!r} is not a symbol with an integer exponent"
        symbol = match["symbol"]
        if symbol not in _UNIT_SYMBOLS:
            return f"{symbol!r} of {units!r} is not one of the allowed unit symbols"
        if symbol in seen:
            return f"{symbol!r} appears twice in {units!r}"
        seen.add(symbol)
    return None


@pytest.mark.parametrize(
    "units", ["1", "m", "s", "m s-1", "m s-2", "kg m-3", "N m-1", "Pa s", "Pa", "s2 kg-1", "inch-1"]
)
def test_the_unit_grammar_accepts_udunits_products(units):
    assert _unit_problem(units) is None


@pytest.mark.parametrize(
    "units",
    [
        "", " ", "m/s", "meter", "count", "m s^-1", "m*s-1", "m  s", " m", "m s-1 ", "ms-1",
        "m s-0", "m s-1.5", "1 m", "m m", "kg/m^3", "dimensionless", "-", "%", "N/m",
    ],
)  # fmt: skip
def test_the_unit_grammar_refuses_typos(units):
    assert _unit_problem(units) is not None


def test_every_units_string_is_a_udunits_expression():
    problems = [
        f"{where}: {problem}"
        for where, node in _schema_keys(_schema())
        if "units" in node and (problem := _unit_problem(node["units"]))
    ]
    assert not problems, problems


def test_bad_value_names_file_field_and_value(tmp_path):
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    broken = copy.deepcopy(config)
    broken["model"]["pde_verification"]["lambda_ftcs"] = 0.7
    path = tmp_path / "broken.yaml"
    path.write_text(yaml.safe_dump(broken))
    with pytest.raises(ConfigError) as error:
        load_config(path)
    message = str(error.value)
    assert str(path) in message
    assert "model.pde_verification.lambda_ftcs" in message
    assert "0.7" in message


def test_unknown_key_is_refused():
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    config["model"]["typo_key"] = 1
    with pytest.raises(ConfigError, match="typo_key"):
        validate_config(config)


def test_missing_file_is_named(tmp_path):
    with pytest.raises(ConfigError, match=r"nothing\.yaml: file not found"):
        load_config(tmp_path / "nothing.yaml")


# --- every key reaches the code through the settings objects ----------------------------------


def _key_paths(node, where=()):
    """Dotted paths of every key of a nested mapping (lists are values, not further keys)."""
    paths = set()
    if isinstance(node, dict):
        for key, value in node.items():
            paths.add(".".join((*where, key)))
            paths |= _key_paths(value, (*where, key))
    return paths


def _schema_paths(node, where=()):
    paths = set()
    for key, child in node.get("properties", {}).items():
        paths.add(".".join((*where, key)))
        paths |= _schema_paths(child, (*where, key))
    return paths


def _field_paths(cls, where=()):
    """Dotted paths of every field of a settings dataclass, into nested settings dataclasses."""
    paths = set()
    hints = typing.get_type_hints(cls)
    for field in dataclasses.fields(cls):
        paths.add(".".join((*where, field.name)))
        inner = [a for a in typing.get_args(hints[field.name]) if a is not type(None)]
        for candidate in [hints[field.name], *inner]:
            if dataclasses.is_dataclass(candidate):
                paths |= _field_paths(candidate, (*where, field.name))
    return paths


def test_every_config_key_is_a_settings_field_and_every_field_a_described_key():
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    schema = yaml.safe_load((ROOT / "config" / "schema.yaml").read_text())
    fields = _field_paths(StudySettings)
    assert _key_paths(config) - fields == set(), "config keys no settings field reads"
    assert _schema_paths(schema) - fields == set(), "schema properties no settings field reads"
    assert fields - _schema_paths(schema) == set(), "settings fields the schema does not describe"


def test_the_shipped_config_round_trips_through_the_settings():
    config = load_config(ROOT / "config" / "config.yaml")
    settings = study_settings(config, source="config/config.yaml")
    assert as_config(settings) == config
    assert study_settings(as_config(settings)) == settings


# Names that hold raw configuration, as the code has called them; a name bound from one of them
# (`bench = config["dem"]["benchmark"]`, `variant = copy.deepcopy(config)`) holds it too, and so
# does a name that is a config section's key (`gas`, `scene`, `accuracy`...).
_CONFIG_NAMES = {"config", "cfg", "section", "settings", "params", "bench", "b"}
_CONFIG_CALLS = {"load_config", "validate_config", "_config_source"}
_EXEMPT = {ROOT / "src/attrition/io/settings.py", ROOT / "src/attrition/io/config.py"}


def _root(node):
    """The name at the root of ``a["x"].y(...)["z"]``: a Name's id or a called function's name."""
    while True:
        if isinstance(node, ast.Subscript | ast.Attribute):
            node = node.value
        elif isinstance(node, ast.Call):
            if isinstance(node.func, ast.Name):
                return node.func.id, node
            if isinstance(node.func, ast.Attribute) and node.func.attr == "deepcopy":
                node = node.args[0] if node.args else node.func
                continue
            node = node.func
        else:
            return (node.id if isinstance(node, ast.Name) else None), node


def _raw_lookups(tree, keys, sections):
    """(line, name, key) of each string-keyed subscript or .get() of a config key on raw config."""
    found = []
    imported = {  # a module named like a section (`development`) holds no configuration
        (alias.asname or alias.name).split(".")[0]
        for node in ast.walk(tree)
        if isinstance(node, ast.Import | ast.ImportFrom)
        for alias in node.names
    }
    for scope in [tree, *(n for n in ast.walk(tree) if isinstance(n, ast.FunctionDef))]:
        tainted = (set(_CONFIG_NAMES) | sections) - imported
        if isinstance(scope, ast.FunctionDef):
            tainted |= {a.arg for a in scope.args.args + scope.args.kwonlyargs} & (
                _CONFIG_NAMES | sections
            )
        for node in ast.walk(scope):
            if isinstance(node, ast.Assign) and len(node.targets) == 1:
                name, _ = _root(node.value)
                target = node.targets[0]
                if isinstance(target, ast.Name) and (name in tainted or name in _CONFIG_CALLS):
                    tainted.add(target.id)
        for node in ast.walk(scope):
            if isinstance(node, ast.Subscript) and isinstance(node.ctx, ast.Load):
                key, base = node.slice, node.value
            elif (
                isinstance(node, ast.Call)
                and isinstance(node.func, ast.Attribute)
                and node.func.attr == "get"
                and node.args
            ):
                key, base = node.args[0], node.func.value
            else:
                continue
            if not (isinstance(key, ast.Constant) and key.value in keys):
                continue
            name, _ = _root(base)
            if name in tainted or name in _CONFIG_CALLS:
                found.append((node.lineno, name, key.value))
    return sorted(set(found))


def test_no_code_reads_the_config_by_key_outside_the_settings_module():
    """Settings are parsed once (attrition.io.settings); physics and verbs take the dataclasses,
    so a renamed or removed key fails in one place, not deep inside a run."""
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    keys = {path.rsplit(".", 1)[-1] for path in _key_paths(config)}
    sections = {
        path.rsplit(".", 1)[-1]
        for path in _key_paths(config)
        if isinstance(functools.reduce(lambda node, key: node[key], path.split("."), config), dict)
    }
    offenders = []
    for path in sorted((ROOT / "src" / "attrition").rglob("*.py")):
        if path in _EXEMPT:
            continue
        for line, name, key in _raw_lookups(ast.parse(path.read_text()), keys, sections):
            offenders.append(f"{path.relative_to(ROOT)}:{line}: {name}[...{key!r}]")
    assert not offenders, "raw config lookups:\n" + "\n".join(offenders)
