"""Sphinx directives that generate the site's reference from the project itself, never by hand.

``result-figure``
    a figure of the pipeline's results tree (``$ATTRITION_RESULTS``), copied into the build. A
    figure the build needs and the tree lacks is an error; one of an optional target
    (``:target: realism``) is shown as a note saying which command builds it.
``config-reference``
    every key of ``config/schema.yaml``: type, units, shipped value, bounds, description, and
    which rules rerun when it changes (read from the rules' ``config_settings(...)`` calls).
``results-reference``
    every kind of netCDF file in the results tree: its dimensions and variables with units and
    long names, read from the files.
"""

from __future__ import annotations

import ast
import os
import re
import shutil
from collections import defaultdict
from pathlib import Path
from typing import Any, ClassVar

import yaml
from docutils import nodes
from docutils.parsers.rst import Directive, directives
from docutils.statemachine import StringList
from sphinx.util import logging
from sphinx.util.nodes import nested_parse_with_titles

LOG = logging.getLogger(__name__)
ROOT = Path(__file__).resolve().parents[2]


def results_root() -> Path:
    """The results tree the pages show (``$ATTRITION_RESULTS``, set by ``conf.py``)."""
    return Path(os.environ.get("ATTRITION_RESULTS", ROOT / "results"))


RST_SPECIAL = re.compile(r"[\\*`|_]")


def escaped(text: str) -> str:
    """Plain text (a schema description, a long name) made safe as reStructuredText: one line,
    its emphasis, literal, substitution and reference marks escaped."""
    return RST_SPECIAL.sub(lambda m: "\\" + m.group(0), " ".join(str(text).split()))


def cli_parser():
    """``attrition``'s parser of every verb (:func:`attrition.cli.build_parser`), its help texts
    made safe as reStructuredText for sphinx-argparse: they are written for a terminal, where
    ``*`` or ``bend_`` mean themselves. A pair of backquotes (a command) is kept."""
    import argparse

    from attrition.cli import build_parser

    def safe(text):
        if not isinstance(text, str):
            return text
        return re.sub(r"[\\*|_]", lambda m: "\\" + m.group(0), text)

    def walk(parser):
        parser.description = safe(parser.description)
        parser.epilog = safe(parser.epilog)
        for action in parser._actions:
            action.help = safe(action.help)
            if isinstance(action, argparse._SubParsersAction):
                for choice in action._choices_actions:
                    choice.help = safe(choice.help)
                for child in action.choices.values():
                    walk(child)

    parser = build_parser()
    walk(parser)
    return parser


class GeneratedDirective(Directive):
    """A directive that writes reStructuredText and parses it in place."""

    def parse_lines(self, lines: list[str]) -> list[nodes.Node]:
        holder = nodes.section()
        holder.document = self.state.document
        nested_parse_with_titles(self.state, StringList(lines, source="<generated>"), holder)
        return holder.children


class ResultFigure(Directive):
    """``result-figure figures/fig3.png``: a figure of the results tree; the directive's content
    is its caption, in the page's own markup."""

    required_arguments = 1
    has_content = True
    option_spec: ClassVar = {
        "target": directives.unchanged,
        "width": directives.unchanged,
        "alt": str,
    }

    def run(self) -> list[nodes.Node]:
        relative = self.arguments[0]
        source = results_root() / relative
        target = self.options.get("target")
        env = self.state.document.settings.env
        if not source.is_file():
            if target:
                text = (
                    f"results/{relative} is not built in this build of the docs: "
                    f"snakemake --cores 2 {target} makes it."
                )
                return [nodes.note("", nodes.paragraph(text=text))]
            LOG.warning(
                "result-figure: %s is missing; build the figures first (snakemake --cores 2 docs)",
                source,
                location=(env.docname, self.lineno),
            )
            return []
        copied = Path(env.srcdir) / "_generated" / "results" / relative
        copied.parent.mkdir(parents=True, exist_ok=True)
        if not copied.exists() or copied.stat().st_mtime < source.stat().st_mtime:
            shutil.copy2(source, copied)
        image = nodes.image(
            uri=f"/_generated/results/{relative}",
            alt=self.options.get("alt", relative),
            width=self.options.get("width", "100%"),
        )
        figure = nodes.figure("", image)
        parsed = nodes.container()
        self.state.nested_parse(self.content, self.content_offset, parsed)
        caption = nodes.caption()
        for paragraph in parsed.findall(nodes.paragraph):
            caption += paragraph.children
            caption += nodes.Text(" ")
        scene = os.environ.get("ATTRITION_SCENE")
        built = f"Built by the pipeline as results/{relative}"
        caption += nodes.emphasis(text=f"{built} (this build: {scene})." if scene else built + ".")
        figure += caption
        return [figure]


# -- configuration reference ---------------------------------------------------------------


def schema_leaves(node: dict, path: tuple[str, ...] = ()):
    """Every key of the schema that holds a value (not a section), depth first, with its node."""
    if node.get("type") == "object" and "properties" in node:
        for key, child in node["properties"].items():
            yield from schema_leaves(child, (*path, key))
    else:
        yield ".".join(path), node


def shipped_value(config: dict, dotted: str) -> Any:
    node: Any = config
    for key in dotted.split("."):
        if not isinstance(node, dict) or key not in node:
            return None
        node = node[key]
    return node


def bounds_text(node: dict) -> str:
    """The schema's bounds of a key, in words."""
    parts = []
    for keyword, sign in (
        ("minimum", ">="),
        ("exclusiveMinimum", ">"),
        ("maximum", "<="),
        ("exclusiveMaximum", "<"),
    ):
        if keyword in node:
            parts.append(f"{sign} {node[keyword]}")
    if "enum" in node:
        parts.append("one of " + ", ".join(f"``{v}``" for v in node["enum"]))
    if "pattern" in node:
        parts.append(f"matches ``{node['pattern']}``")
    for keyword, words in (("minItems", "at least {} items"), ("maxItems", "at most {} items")):
        if keyword in node:
            parts.append(words.format(node[keyword]))
    items = node.get("items")
    if isinstance(items, dict):
        inner = bounds_text(items)
        if inner:
            parts.append(f"each item {inner}")
    return "; ".join(parts)


def type_text(node: dict) -> str:
    kind = node.get("type", "")
    if isinstance(kind, list):
        kind = " or ".join(kind)
    items = node.get("items")
    if kind == "array" and isinstance(items, dict) and "type" in items:
        kind = f"array of {items['type']}"
    return kind or "value"


RULE_HEADER = re.compile(r"^(?:rule|checkpoint)\s+(\w+)\s*:", re.M)
TOP_LEVEL = re.compile(r"^\S", re.M)
CONFIG_READ = re.compile(r"config((?:\[\s*['\"]\w+['\"]\s*\])+)")


def call_at(text: str, start: int) -> str:
    """The call expression that starts at ``start`` (``name(...)``), parentheses balanced."""
    depth = 0
    for index in range(text.index("(", start), len(text)):
        depth += {"(": 1, ")": -1}.get(text[index], 0)
        if depth == 0:
            return text[start : index + 1]
    raise ValueError(f"unbalanced call at {start}")


def starred_sections(function_text: str) -> list[str]:
    """The sections a settings function passes through ``config_settings(*module.SECTIONS)``:
    the stability atlas's rule passes each solver module's own list."""
    if "attrition.stability" not in function_text:
        return []
    import importlib

    from attrition.stability import ATLASES

    sections: list[str] = []
    for solver in ATLASES:
        for section in importlib.import_module(f"attrition.stability.{solver}").SECTIONS:
            if section not in sections:
                sections.append(section)
    return sections


def settings_paths(call: str, function_text: str = "") -> tuple[list[str], list[str]]:
    """The dotted paths a ``config_settings(...)`` call passes, and those it leaves out."""
    expression = ast.parse(call, mode="eval").body
    paths = [a.value for a in expression.args if isinstance(a, ast.Constant)]
    if any(isinstance(a, ast.Starred) for a in expression.args):
        paths += starred_sections(function_text)
    without: list[str] = []
    for keyword in expression.keywords:
        if keyword.arg == "without" and isinstance(keyword.value, ast.List | ast.Tuple):
            without = [e.value for e in keyword.value.elts if isinstance(e, ast.Constant)]
    return paths, without


def rules_settings(rules_dir: Path) -> dict[str, tuple[list[str], list[str]]]:
    """Each rule's configuration, from the rules' own text: {rule: (paths, without)}."""
    texts = {path: path.read_text() for path in sorted(rules_dir.glob("*.smk"))}
    functions: dict[str, str] = {}
    for text in texts.values():
        for match in re.finditer(r"^def (\w+)\(", text, re.M):
            end = TOP_LEVEL.search(text, match.end())
            functions[match.group(1)] = text[match.start() : end.start() if end else len(text)]
    settings: dict[str, tuple[list[str], list[str]]] = {}
    for text in texts.values():
        for match in RULE_HEADER.finditer(text):
            end = TOP_LEVEL.search(text, match.end())
            body = text[match.end() : end.start() if end else len(text)]
            found = re.search(r"settings=(\w+)", body)
            if not found:
                continue
            if found.group(1) == "config_settings":
                settings[match.group(1)] = settings_paths(call_at(body, found.start(1)))
            elif found.group(1) in functions:
                function = functions[found.group(1)]
                start = function.find("config_settings(")
                if start >= 0:
                    settings[match.group(1)] = settings_paths(call_at(function, start), function)
    return settings


def passes(paths: list[str], without: list[str], key: str) -> bool:
    """Whether a rule that passes ``paths`` less ``without`` passes the key ``key``."""

    def within(key: str, path: str) -> bool:
        return key == path or key.startswith(path + ".")

    return any(within(key, p) for p in paths) and not any(within(key, w) for w in without)


def job_deciding_reads(rules_dir: Path) -> dict[str, list[str]]:
    """The keys that the rules' input functions read to decide which jobs exist, and where."""
    reads: dict[str, list[str]] = defaultdict(list)
    for path in sorted([*rules_dir.glob("*.smk"), ROOT / "Snakefile"]):
        for match in CONFIG_READ.finditer(path.read_text()):
            dotted = ".".join(re.findall(r"['\"](\w+)['\"]", match.group(1)))
            where = str(path.relative_to(ROOT))
            if where not in reads[dotted]:
                reads[dotted].append(where)
    return reads


class ConfigReference(GeneratedDirective):
    """Every configuration key, one entry each, grouped by the config's top-level sections."""

    def run(self) -> list[nodes.Node]:
        schema = yaml.safe_load((ROOT / "config" / "schema.yaml").read_text())
        config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
        rules = rules_settings(ROOT / "workflow" / "rules")
        reads = job_deciding_reads(ROOT / "workflow" / "rules")
        lines: list[str] = []
        section = None
        for dotted, node in schema_leaves(schema):
            top = dotted.split(".")[0]
            if top != section:
                section = top
                description = schema["properties"][top].get("description", "")
                lines += ["", f".. _config-{top}:", "", f"``{top}``", "-" * (len(top) + 4), ""]
                lines += [escaped(description), ""]
            value = shipped_value(config, dotted)
            shown = (
                "not set (optional)"
                if value is None
                else f"``{yaml.safe_dump(value, default_flow_style=True, width=1000).strip()}``"
            )
            facts = [f"**{type_text(node)}**"]
            if node.get("units"):
                facts.append(f"units ``{node['units']}``")
            facts.append(f"shipped value {shown}")
            bounds = bounds_text(node)
            if bounds:
                facts.append(f"bounds: {bounds}")
            rerun = sorted(r for r, (p, w) in rules.items() if passes(p, w, dotted))
            lines += [f".. _config-{dotted}:", "", f"``{dotted}``"]
            lines += ["   " + "; ".join(facts) + ".", ""]
            lines += ["   " + escaped(node.get("description", "(no description)")), ""]
            if rerun:
                names = ", ".join(f"``{r}``" for r in rerun)
                lines += [f"   *Reruns when changed:* {names}, and every rule downstream.", ""]
            deciders = [
                w
                for key, where in reads.items()
                if passes([key], [], dotted) or passes([dotted], [], key)
                for w in where
            ]
            if deciders:
                files = ", ".join(f"``{w}``" for w in dict.fromkeys(deciders))
                lines += [f"   *Decides which jobs exist:* read by {files}.", ""]
            if not rerun and not deciders:
                lines += ["   *Reruns when changed:* no rule passes it.", ""]
        return self.parse_lines(lines)


# -- results reference ---------------------------------------------------------------------

WILDCARD_PARTS = re.compile(r"(?<=[A-Za-z])(\d+(?:\.\d+)?)")


def file_pattern(relative: str) -> str:
    """A results file's name with its wildcard values generalised: ``bend_U20_e0.3_s1.nc`` ->
    ``bend_U<n>_e<n>_s<n>.nc``."""
    stem, suffix = relative.rsplit(".", 1)
    return WILDCARD_PARTS.sub("<n>", stem) + "." + suffix


class ResultsReference(GeneratedDirective):
    """Every kind of netCDF file in the results tree and the variables it holds."""

    def run(self) -> list[nodes.Node]:
        import xarray as xr

        root = results_root()
        files = sorted(p for p in root.rglob("*.nc") if "docs" not in p.relative_to(root).parts)
        if not files:
            LOG.warning("results-reference: no netCDF files under %s", root)
            return []
        kinds: dict[str, Path] = {}
        counts: dict[str, int] = defaultdict(int)
        for path in files:
            pattern = file_pattern(str(path.relative_to(root)))
            kinds.setdefault(pattern, path)
            counts[pattern] += 1
        lines: list[str] = []
        folder = None
        for pattern, path in kinds.items():
            top = pattern.split("/")[0] if "/" in pattern else "(top level)"
            if top != folder:
                folder = top
                lines += ["", f"``results/{top}/``", "-" * (len(top) + 14), ""]
            with xr.open_dataset(path, decode_times=False) as ds:
                title = ds.attrs.get("title", "")
                dims = ", ".join(f"``{d}`` = {n}" for d, n in ds.sizes.items()) or "none"
                shown = "1 file" if counts[pattern] == 1 else f"{counts[pattern]} files"
                lines += [f"``results/{pattern}``", ""]
                lines += [f"   {escaped(title)} ({shown} in this build; dimensions {dims}).", ""]
                lines += [
                    "   .. list-table::",
                    "      :header-rows: 1",
                    "      :widths: 25 20 15 40",
                    "",
                ]
                lines += [
                    "      * - variable",
                    "        - dimensions",
                    "        - units",
                    "        - long name",
                ]
                for name, variable in {**ds.coords, **ds.data_vars}.items():
                    long_name = escaped(variable.attrs.get("long_name", ""))
                    units = variable.attrs.get("units", "")
                    dims_of = ", ".join(variable.dims) or "scalar"
                    lines += [
                        f"      * - ``{name}``",
                        f"        - {dims_of}",
                        f"        - ``{units}``" if units else "        -",
                        f"        - {long_name}" if long_name else "        -",
                    ]
                lines.append("")
        return self.parse_lines(lines)


class ApiPackage(GeneratedDirective):
    """``api-package attrition.model``: the package's docstring and every module under it."""

    required_arguments = 1

    def run(self) -> list[nodes.Node]:
        import importlib
        import pkgutil

        package = importlib.import_module(self.arguments[0])
        lines = [f".. automodule:: {package.__name__}", "   :no-members:", ""]
        for module in pkgutil.walk_packages(package.__path__, package.__name__ + "."):
            if module.name.rsplit(".", 1)[-1].startswith("_"):
                continue
            lines += [module.name, "-" * len(module.name), "", f".. automodule:: {module.name}", ""]
        return self.parse_lines(lines)


LITERAL = re.compile(r"(``.+?``)")


def plain_bars(app, what, name, obj, options, lines: list[str]) -> None:
    """Docstrings write maths in plain text (``|ln e|``, ``|u| h / 2``), never reStructuredText
    substitutions: every ``|`` outside a literal is escaped so autodoc shows it as written."""
    for index, line in enumerate(lines):
        parts = LITERAL.split(line)
        lines[index] = "".join(
            part if part.startswith("``") else part.replace("|", "\\|") for part in parts
        )


def setup(app) -> dict[str, Any]:
    app.add_directive("result-figure", ResultFigure)
    app.add_directive("config-reference", ConfigReference)
    app.add_directive("results-reference", ResultsReference)
    app.add_directive("api-package", ApiPackage)
    app.connect("autodoc-process-docstring", plain_bars)
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True}
