"""Sphinx configuration of the attrition documentation site.

Build it with ``snakemake --cores 2 docs`` (after the pipeline's figures exist; the rule builds
them first) or by hand, from the project root, with the ``docs`` extra installed::

    ATTRITION_RESULTS=results sphinx-build -W --keep-going -b html docs results/docs/html

``ATTRITION_RESULTS`` names the results tree whose figures and netCDF files the pages show
(default: ``results/`` of this checkout; a relative path is taken from the project root, since
Sphinx reads this file from ``docs/``). The tutorials are executed at every build.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parent
ROOT = DOCS.parent
sys.path.insert(0, str(DOCS / "_ext"))

RESULTS = (ROOT / os.environ.get("ATTRITION_RESULTS", "results")).resolve()  # relative: to ROOT
os.environ["ATTRITION_RESULTS"] = str(RESULTS)  # the executed tutorials read it too
os.environ["ATTRITION_ROOT"] = str(ROOT)

project = "attrition"
author = "the attrition developers"
copyright = "2026, the attrition developers"
try:
    from attrition import __version__ as release
except ImportError:  # pragma: no cover - the docs need the package installed
    release = "unknown"
version = release

extensions = [
    "myst_nb",
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    "sphinxarg.ext",
    "attrition_docs",
]

exclude_patterns = ["_build", "_generated/README.md", "**.ipynb_checkpoints", "Thumbs.db"]
source_suffix = {".md": "myst-nb", ".rst": "restructuredtext"}

# MyST: $...$ maths, ::: fences, anchors for every heading down to level 3 (links to a section).
myst_enable_extensions = ["dollarmath", "colon_fence", "deflist", "attrs_inline"]
myst_heading_anchors = 3

# The tutorials are run at every build, each in a fresh temporary folder; a failing cell fails
# the build.
nb_execution_mode = "force"
nb_execution_in_temp = True
nb_execution_timeout = 600
nb_execution_raise_on_error = True
nb_merge_streams = True

autodoc_default_options = {"members": True, "show-inheritance": False}
autodoc_member_order = "bysource"
autodoc_typehints = "description"
napoleon_google_docstring = True
napoleon_numpy_docstring = True

html_theme = "pydata_sphinx_theme"
html_title = f"attrition {release}"
html_theme_options = {
    "navbar_align": "left",
    "show_toc_level": 2,
    "navigation_with_keys": False,
    "secondary_sidebar_items": ["page-toc"],
    "footer_start": ["copyright"],
    "footer_end": ["sphinx-version"],
}
html_static_path: list[str] = []
html_show_sourcelink = False

# Every warning is an error in CI (`-W --keep-going`); external links are not checked (the
# machines that build the docs have no network), internal ones and every cross-reference are.
linkcheck_ignore = [r"https?://.*"]
# autodoc documents dataclass fields of the same name in several modules (`time`, `x`): a
# type named in a docstring can then resolve to more than one; the first is linked. MyST asks
# every domain to resolve a link, and sphinx-argparse's cannot (it warns for each link).
suppress_warnings = ["ref.python", "myst.domains"]
