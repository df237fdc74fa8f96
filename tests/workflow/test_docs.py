"""The documentation site, built by `snakemake docs` from the tiny pipeline's results: no warning
(Sphinx runs with -W), the tutorials executed, every verb, configuration key, result file and
module in the generated reference, the README's commands the docs' own, and the pages rendered
in a headless Chromium with their figures."""

from __future__ import annotations

import pkgutil
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
import yaml
from docutils.nodes import make_id
from workflow_copies import ROOT, snakemake

import attrition
from attrition.cli import VERB_MODULES

TUTORIALS = (
    "fit-your-data",
    "fit-psd",
    "open-results",
    "own-scene",
    "sweep-slurm",
    "bend-paraview",
)


@pytest.fixture(scope="module")
def site(project) -> Path:
    """`snakemake --cores 2 docs` in the tiny project (after `all sweep`), built once."""
    result = snakemake(project, "docs")
    log = project / "results/logs/docs/docs.log"
    assert result.returncode == 0, (log.read_text() if log.exists() else "")[-5000:] + (
        result.stderr[-3000:]
    )
    return project / "results/docs/html"


def page_text(path: Path) -> str:
    return path.read_text(encoding="utf-8")


def test_the_site_builds_without_a_warning(site, project):
    log = page_text(project / "results/logs/docs/docs.log")
    # Sphinx's own warnings (a kernel's log lines, "[IPKernelApp] WARNING | ...", are not)
    warnings = re.findall(r"^(?:\S*: )?(?:WARNING|ERROR): .*$", log, re.M)
    assert not warnings, warnings[:20]
    for part in ("tutorials", "howto", "reference", "explanation"):
        assert (site / part / "index.html").is_file(), part


def test_every_tutorial_was_executed_and_ends_with_a_figure(site):
    for name in TUTORIALS:
        text = page_text(site / "tutorials" / f"{name}.html")
        assert "cell_output" in text, f"{name}: no executed output"
        last = text.rfind("<img")
        assert last > 0, f"{name}: no figure"
        # the figure is the last output: no further code cell after it
        assert 'class="cell_input' not in text[last:], f"{name}: code after the last figure"


def test_every_verb_is_in_the_command_line_reference(site):
    text = page_text(site / "reference" / "cli.html")
    for verb in VERB_MODULES:
        assert f'id="{make_id(verb)}"' in text or f">{verb}<" in text, verb


def config_keys(config: dict, prefix: str = "") -> list[str]:
    """The shipped config's keys that hold values, read from the config (not the schema)."""
    keys = []
    for key, value in config.items():
        dotted = f"{prefix}{key}"
        if isinstance(value, dict) and value:
            keys += config_keys(value, dotted + ".")
        else:
            keys.append(dotted)
    return keys


def test_every_config_key_is_in_the_configuration_reference(site):
    text = page_text(site / "reference" / "config.html")
    shipped = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    keys = config_keys(shipped)
    assert len(keys) > 100
    missing = [key for key in keys if f'id="{make_id("config-" + key)}"' not in text]
    assert not missing, missing


def test_every_result_file_kind_is_in_the_results_reference(site, project):
    text = page_text(site / "reference" / "results.html")
    results = project / "results"
    for path in sorted(results.rglob("*.nc")):
        relative = str(path.relative_to(results))
        if relative.startswith("docs/"):
            continue
        pattern = re.sub(r"(?<=[A-Za-z])\d+(?:\.\d+)?", "&lt;n&gt;", relative)
        assert f"results/{pattern}" in text, relative


def test_every_module_is_in_the_api_reference(site):
    text = "".join(page_text(p) for p in (site / "reference" / "api").glob("*.html"))
    modules = [
        m.name
        for m in pkgutil.walk_packages(attrition.__path__, "attrition.")
        if not m.name.rsplit(".", 1)[-1].startswith("_") and not m.name.startswith("attrition.cli")
    ]
    missing = [m for m in modules if f'id="module-{m}"' not in text]
    assert not missing, missing


def bash_lines(markdown: str, after: str) -> list[str]:
    """The lines of the first ```bash block after the text ``after``."""
    start = markdown.index("```bash", markdown.index(after)) + len("```bash")
    block = markdown[start : markdown.index("```", start)]
    return [line for line in block.strip().splitlines() if line.strip()]


def test_the_readme_gives_the_commands_of_the_docs():
    readme = (ROOT / "README.md").read_text()
    home = (ROOT / "docs" / "index.md").read_text()
    for after in ("Main job", "Tests"):
        assert bash_lines(readme, after) == bash_lines(home, after), after
    assert len(readme.splitlines()) <= 200
    for part in ("tutorials", "howto", "reference", "explanation"):
        assert f"(docs/{part}/index.md)" in readme, part


def chromium() -> str:
    browser = shutil.which("chromium") or shutil.which("chromium-browser")
    if browser is None:
        pytest.skip("chromium is not installed (scripts/install_test_tools.sh installs it as root)")
    return browser


def screenshot(page: Path, png: Path, *, images: bool, height: int) -> np.ndarray:
    """The page as Chromium renders it, 1280 pixels wide and ``height`` tall, grey levels."""
    from PIL import Image

    options = [] if images else ["--blink-settings=imagesEnabled=false"]
    subprocess.run(
        [chromium(), "--headless", "--no-sandbox", "--disable-gpu", f"--screenshot={png}",
         f"--window-size=1280,{height}", "--hide-scrollbars", *options, page.as_uri()],
        capture_output=True, timeout=180, check=True,
        env={"HOME": str(png.parent), "PATH": "/usr/bin:/bin"},
    )  # fmt: skip
    with Image.open(png) as image:
        assert image.size == (1280, height)
        return np.asarray(image.convert("L"), dtype=float)


@pytest.mark.parametrize(
    ("page", "height"), [("index.html", 2400), ("tutorials/fit-your-data.html", 12000)]
)
def test_the_page_is_rendered_with_its_figure(site, tmp_path, page, height):
    shown = screenshot(site / page, tmp_path / "with.png", images=True, height=height)
    assert shown.std() > 10.0  # text, a menu, a figure: not one flat colour
    _, counts = np.unique(shown, return_counts=True)
    assert counts.max() < 0.95 * shown.size
    # the same page with images turned off: the figure is what differs, and it is large
    blank = screenshot(site / page, tmp_path / "without.png", images=False, height=height)
    changed = int((np.abs(shown - blank) > 20).sum())
    assert changed > 100_000, f"{page}: its figure did not render ({changed} pixels differ)"
