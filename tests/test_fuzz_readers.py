"""Issue 24: a fuzz test over the readers at the door (hypothesis).

Random CSV bytes and encodings (the size-distribution and digitised-points readers), random and
truncated netCDF files, random YAML records and random configuration values drawn from the schema
and just outside it: every outcome is a clean result or an error of the project's own type
(a class of the ``attrition`` package) whose message names the file or the key, never another
exception.

The suite runs ``ATTRITION_FUZZ_EXAMPLES`` examples per reader (default 100: 500 in all); the
large run is

    ATTRITION_FUZZ_EXAMPLES=2000 .venv/bin/python -m pytest tests/test_fuzz_readers.py -q

(5 readers x 2000 = 10,000 examples).
"""

import codecs
import copy
import os
import tempfile
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from attrition.io.config import default_config_path, default_schema_path, validate_config
from attrition.io.netcdf import read_dataset, variable, write_dataset
from attrition.io.settings import study_settings
from attrition.literature.digitise import read_points
from attrition.literature.psd import read_size_distributions
from attrition.literature.records import load_record

EXAMPLES = int(os.environ.get("ATTRITION_FUZZ_EXAMPLES", "100"))
FUZZ = settings(max_examples=EXAMPLES, deadline=None, suppress_health_check=[HealthCheck.too_slow])
LITERATURE = Path(__file__).resolve().parents[1] / "data" / "literature"
SCHEMA = yaml.safe_load(default_schema_path().read_text())
CONFIG = yaml.safe_load(default_config_path().read_text())


def outcome(call, *named):
    """Call ``call``; an exception must be the package's own and name one of ``named``."""
    try:
        return call()
    except Exception as exc:  # the point: which exceptions come out
        if not type(exc).__module__.startswith("attrition"):
            message = f"not the package's own error: {type(exc).__name__}: {exc}"
            raise AssertionError(message) from exc
        assert any(str(name) in str(exc) for name in named), f"names none of {named}: {exc}"
        return exc


CELL = st.one_of(
    st.sampled_from(["0", "1", "0.5", "60", "100", "200", "400", "1e3", "-1", "nan", "inf", ""]),
    st.text(max_size=6),
    st.floats(allow_nan=True).map(repr),
)
HEADERS = st.sampled_from(
    ["time,size,cumulative_undersize", "time,attrited_fraction", "time,attrited_fraction,sigma",
     "x,y", "time,size", ""]
)  # fmt: skip
ENCODINGS = st.sampled_from(["utf-8", "utf-8-sig", "latin-1", "cp1252", "utf-16", "utf-16-le"])


@st.composite
def csv_files(draw):
    """Bytes of a CSV: random bytes, or a header and rows of likely and unlikely cells, with
    comments and blank lines, in one of several encodings (with or without a BOM)."""
    if draw(st.booleans()):
        return draw(st.binary(max_size=300))
    rows = [draw(HEADERS)]
    for _ in range(draw(st.integers(0, 12))):
        rows.append(",".join(draw(st.lists(CELL, min_size=0, max_size=4))))
        if draw(st.integers(0, 5)) == 0:
            rows.append(draw(st.sampled_from(["", "# note", "# été", '"unclosed'])))
    text = "\n".join(rows) + draw(st.sampled_from(["", "\n", "\r\n"]))
    encoding = draw(ENCODINGS)
    data = text.encode(encoding, errors="replace")
    return (codecs.BOM_UTF8 + data) if draw(st.booleans()) and encoding == "utf-8" else data


FOLDER = tempfile.TemporaryDirectory(prefix="attrition-fuzz-")  # removed at exit
"""Where the examples' files are written, each over the last one of its name."""


def written(data: bytes, name: str) -> Path:
    path = Path(FOLDER.name) / name
    path.write_bytes(data)
    return path


@FUZZ
@given(data=csv_files(), units=st.sampled_from(["s", "min"]))
def test_size_distribution_csvs(data, units):
    path = written(data, "psd.csv")
    outcome(lambda: read_size_distributions(path, time_units=units, size_units="um"), path)


@FUZZ
@given(data=csv_files(), fraction=st.sampled_from(["1", "%"]))
def test_digitised_csvs(data, fraction):
    path = written(data, "points.csv")
    outcome(lambda: read_points(path, fraction_units=fraction), path)


def _good_netcdf() -> bytes:
    ds = xr.Dataset({"w": variable("t", np.linspace(0.0, 1.0, 50), "1", "w")})
    return write_dataset(ds, Path(FOLDER.name) / "good.nc", title="fuzz").read_bytes()


GOOD_NETCDF = _good_netcdf()


@FUZZ
@given(
    cut=st.integers(0, len(GOOD_NETCDF)),
    flips=st.lists(
        st.tuples(st.integers(0, len(GOOD_NETCDF) - 1), st.integers(0, 255)), max_size=4
    ),
    noise=st.binary(max_size=200),
)
def test_netcdf_results(cut, flips, noise):
    """A valid result truncated, with bytes changed, or random bytes."""
    data = bytearray(GOOD_NETCDF[:cut] if cut else noise)
    for where, value in flips:
        if where < len(data):
            data[where] = value
    path = written(bytes(data), "result.nc")
    outcome(lambda: read_dataset(path), path)


RECORD = yaml.safe_load((LITERATURE / "silica_shear_25kpa.yaml").read_text())
VALUES = st.recursive(
    st.one_of(st.none(), st.booleans(), st.integers(), st.floats(), st.text(max_size=8)),
    lambda inner: st.one_of(
        st.lists(inner, max_size=3), st.dictionaries(st.text(max_size=5), inner, max_size=3)
    ),
    max_leaves=6,
)


def _leaves(node, path=()):
    if isinstance(node, dict):
        for key, value in node.items():
            yield from _leaves(value, (*path, key))
    yield path


def _set(node, path, value):
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value


RECORD_PATHS = [p for p in _leaves(RECORD) if p]


@FUZZ
@given(
    changes=st.lists(st.tuples(st.sampled_from(RECORD_PATHS), VALUES), max_size=3),
    removed=st.lists(st.sampled_from(RECORD_PATHS), max_size=1),
    raw=st.one_of(st.none(), st.text(max_size=80), st.binary(max_size=80)),
)
def test_yaml_records(changes, removed, raw):
    """The shipped record with values replaced by random ones, keys removed, or random text."""
    data = copy.deepcopy(RECORD)
    for path, value in changes:
        try:
            _set(data, path, value)
        except (KeyError, TypeError):
            pass  # an earlier change replaced a parent
    for path in removed:
        try:
            _pop(data, path)
        except (KeyError, TypeError, AttributeError):
            pass  # a change replaced a parent by a value that holds no keys
    text = yaml.safe_dump(data).encode() if raw is None else raw
    if isinstance(text, str):
        text = text.encode()
    path = written(text, "silica_shear_25kpa.yaml")
    written(b"time,attrited_fraction\n0,0\n", "silica_shear_25kpa.csv")
    outcome(lambda: load_record(path), path)


def _pop(node, path):
    for key in path[:-1]:
        node = node[key]
    node.pop(path[-1])


def _schema_at(path):
    node = SCHEMA
    for key in path:
        node = node["properties"][key]
    return node


CONFIG_PATHS = [p for p in _leaves(CONFIG) if p and "properties" not in _schema_at(p)]


def near_bounds(rule):
    """Values the schema's rule for one key allows, and just outside it."""
    options = [st.none(), st.text(max_size=4), st.sampled_from(["1e-3", "1.0", True, [], {}])]
    for bound in ("minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum"):
        if bound in rule:
            b = rule[bound]
            options.append(st.sampled_from([b, b - 1, b + 1, b - 1e-9, b + 1e-9, -b, 2 * b]))
    if rule.get("type") == "array":
        options.append(st.lists(st.one_of(st.integers(-3, 3), st.floats(-2, 2)), max_size=4))
    options += [st.integers(-(10**12), 10**12), st.floats(allow_nan=False)]
    return st.one_of(options)


@st.composite
def config_changes(draw):
    path = draw(st.sampled_from(CONFIG_PATHS))
    return path, draw(near_bounds(_schema_at(path)))


@FUZZ
@given(changes=st.lists(config_changes(), min_size=1, max_size=3))
def test_configuration_values(changes):
    """The shipped configuration with values drawn near each key's bounds: the schema and the
    typed settings take it or refuse it, naming a changed key."""
    config = copy.deepcopy(CONFIG)
    for path, value in changes:
        _set(config, path, value)
    keys = [".".join(path) for path, _ in changes]

    def read():
        validate_config(config, source="fuzz.yaml")
        return study_settings(config, source="fuzz.yaml")

    outcome(read, *keys)


@pytest.mark.parametrize("encoding", ["utf-8", "utf-8-sig"])
def test_the_fuzzed_size_distribution_reader_reads_a_good_file(encoding):
    """The fuzz's readers are the real ones: a good file in UTF-8 (BOM or not) is read."""
    text = "time,size,cumulative_undersize\n0,100,0\n0,400,1\n60,100,0.1\n60,400,1\n"
    path = written(text.encode(encoding), "psd.csv")
    assert read_size_distributions(path, time_units="s", size_units="um").time.tolist() == [0, 60]
