"""The Snakemake workflow, on copies of the project.

Two copies:

* ``rules``: the shipped configuration with a stand-in ``attrition`` on PATH that records its
  command line and writes its ``--out`` file. It runs the whole DAG in seconds, so it checks what
  the rules do: the command line each verb receives (parsed by the real ``attrition`` parser), the
  ``--settings`` each passes (exactly its part of the config), and that a changed key reruns
  exactly the rules that pass it, and what follows them.
* ``project``: the real pipeline end to end, the shipped config.yaml shrunk by TINY (so every
  stage added to the config runs here too, at a size CI can afford).
"""

import base64
import copy
import importlib
import io
import json
import shutil
import subprocess
import sys
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pytest
import yaml
from workflow_copies import copy_project, jobs, merged, shipped_config, snakemake

from attrition import cli
from attrition.cli.common import section_from_args, settings_from_args
from attrition.io.netcdf import read_dataset
from attrition.io.settings import BendFitSettings, FigureSettings

# --- the rules, with a stand-in attrition ------------------------------------------------------

STAND_IN = """#!{python}
# Stand-in for `attrition` in the rule tests: records the command line, writes the --out file.
import json, sys
from pathlib import Path

arguments = sys.argv[1:]
with open("calls.jsonl", "a") as calls:
    calls.write(json.dumps(arguments) + "\\n")
out = Path(arguments[arguments.index("--out") + 1])
out.parent.mkdir(parents=True, exist_ok=True)
out.write_text("stand-in\\n")
"""

# Small enough to stay quick, large enough for every kind of bend (seed ensemble, _halfdt, _walls),
# and a sweep that meets the study at one point (U = 20 m/s, e = 0.3, seed 1).
RULES_CONFIG = {
    "conveying": {"restitutions": [0.3, 0.4], "seeds": [1, 2]},
    "sweep": {"velocities": [20.0, 25.0], "restitutions": [0.3, 0.6], "seeds": [1]},
    # the study's springs (its own bends), one stiffer, Hertz, the whole run at the stiffer;
    # a stiff sweep that meets that whole run at U = 20 m/s
    "realism": {
        "restitutions": [0.3],
        "seeds": [1],
        "stiffnesses": [1.0e3, 1.0e5],
        "developed_stiffnesses": [1.0e5],
        "sweep": {
            "stiffness": 1.0e5,
            "velocities": [20.0, 25.0],
            "restitutions": [0.3],
            "seeds": [1],
        },
    },
}

# What each verb receives as --settings: the config at these dotted paths, less these.
SETTINGS = {
    "series-benchmark": (["model.series_benchmark"], []),
    "pde-verification": (["model.pde_verification"], []),
    "model-limits": (["model.model_limits"], []),
    "digitise": (["literature.reported_points"], []),
    "fit": (["literature.fit"], []),
    "plot-literature": (["literature.figures"], []),
    "gas-benchmark": (["gas"], []),
    "dem-benchmark": (["dem"], ["dem.crosscheck", "dem.pile"]),
    "develop": (["dem.scene", "gas", "conveying.development"], ["gas.benchmark"]),
    "coupled-benchmark": (["dem.scene", "gas", "conveying.benchmark"], ["gas.benchmark"]),
    "bend": (
        ["dem.scene", "gas", "bend"],
        [
            "gas.benchmark",
            "bend.fit",
            "bend.figures",
            "bend.comparison_impacts",
            "bend.comparison_seeds",
        ],
    ),
    "fit-bend": (["bend.fit"], []),
    "plot-bend": (["bend.figures"], []),
    "animate": (["bend.figures"], []),
    "sweep-summary": (
        ["dem.scene", "conveying.development", "bend"],
        ["bend.figures", "bend.comparison_impacts", "bend.comparison_seeds"],
    ),
    "plot-sweep": (["sweep.figures"], []),
    "stability-atlas": ([], []),  # the solver's SECTIONS (below)
    "plot-stability": (["stability.figures"], []),
    "crosscheck-liggghts": (["dem.scene", "dem.contact", "dem.crosscheck"], []),
    "pile-benchmark": (["dem.scene", "dem.pile"], []),
    "realism-summary": (
        ["dem.scene", "conveying.development", "bend"],
        ["bend.figures", "bend.comparison_impacts", "bend.comparison_seeds"],
    ),
    "plot-realism": (["realism.figures"], []),
}
VERBS_WITHOUT_SETTINGS = {"plot-model", "sweep-laws", "report-table", "plot-crosscheck"}


def expected_settings(config: dict, paths: list[str], without: list[str]) -> dict:
    chosen: dict = {}
    for path in paths:
        *parents, last = path.split(".")
        node, source = chosen, config
        for key in parents:
            node, source = node.setdefault(key, {}), source[key]
        node[last] = source[last]
    for path in without:
        *parents, last = path.split(".")
        node = chosen
        for key in parents:
            node = node[key]
        node = {k: v for k, v in node.items() if k != last}
        parent = chosen
        for key in parents[:-1]:
            parent = parent[key]
        parent[parents[-1]] = node
    return chosen


@pytest.fixture(scope="module")
def rules_project(tmp_path_factory):
    workdir = copy_project(tmp_path_factory.mktemp("rules"), merged(shipped_config(), RULES_CONFIG))
    bin_dir = workdir / "bin"
    bin_dir.mkdir()
    stand_in = bin_dir / "attrition"
    stand_in.write_text(STAND_IN.replace("{python}", sys.executable))
    stand_in.chmod(0o755)
    for target in (
        "all",
        "sweep",
        "stability",
        "crosscheck",
        "pile_benchmark",
        "realism",
        "sweep_stiff",
    ):
        result = snakemake(workdir, target, path=f"{bin_dir}:")
        assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    return workdir


@pytest.fixture(scope="module")
def calls(rules_project) -> dict[str, list[list[str]]]:
    """Every command line the rules issued, per verb."""
    by_verb: dict[str, list[list[str]]] = {}
    for line in (rules_project / "calls.jsonl").read_text().splitlines():
        arguments = json.loads(line)
        by_verb.setdefault(arguments[0], []).append(arguments)
    return by_verb


def test_the_rules_call_every_verb(calls):
    assert set(calls) == set(SETTINGS) | VERBS_WITHOUT_SETTINGS
    # the study's 4 developments and the sweep's 3 that are not the study's (U 20, e 0.3, seed 1
    # is both: run once)
    study = [c for c in calls["develop"] if "/realism/" not in c[c.index("--out") + 1]]
    developed = sorted(Path(c[c.index("--out") + 1]).name for c in study)
    assert len(developed) == 7 and len(set(developed)) == 7
    assert "developed_U20_e0.3_s1.nc" in developed and "developed_U25_e0.6_s1.nc" in developed
    study = [c for c in calls["bend"] if "/realism/" not in c[c.index("--out") + 1]]
    variants = sorted(c[c.index("--variant") + 1] for c in study)
    assert variants == ["", "", "", "", "", "", "", "_halfdt", "_halfdt", "_walls", "_walls"]


def _outs(calls, verb, folder):
    return sorted(
        Path(c[c.index("--out") + 1]).name for c in calls[verb] if folder in c[c.index("--out") + 1]
    )


def test_the_realism_rules_bend_each_contact_choice_once(calls):
    """The stiffer springs and Hertz bend the study's state, the whole run at 1e5 N/m develops
    its own; the study's springs are the study's own bend; the stiff sweep shares the whole run
    at U = 20 m/s."""
    assert _outs(calls, "bend", "/realism/") == [
        "bend_hertz_U20_e0.3_s1.nc",
        "bend_kn100000_U20_e0.3_s1.nc",
        "bend_kn100000_own_U20_e0.3_s1.nc",
        "bend_kn100000_own_U25_e0.3_s1.nc",
    ]
    assert _outs(calls, "develop", "/realism/") == [
        "developed_kn100000_U20_e0.3_s1.nc",
        "developed_kn100000_U25_e0.3_s1.nc",
    ]
    (summary,) = calls["realism-summary"]
    bends = summary[summary.index("--bends") + 1 : summary.index("--developed")]
    contacts = summary[summary.index("--contacts") + 1 : summary.index("--settings")]
    assert contacts == ["kn1000", "kn100000", "hertz", "kn100000_own"]
    assert bends[0] == "results/bend/bend_U20_e0.3_s1.nc"


def test_the_realism_rules_set_the_contact_of_each_run(calls):
    config = merged(shipped_config(), RULES_CONFIG)
    ratio = (
        config["dem"]["scene"]["stiffness_tangential"] / config["dem"]["scene"]["stiffness_normal"]
    )
    for verb in ("develop", "bend"):
        for arguments in calls[verb]:
            out = arguments[arguments.index("--out") + 1]
            if "/realism/" not in out:
                continue
            given = json.loads(arguments[arguments.index("--settings") + 1])
            assert given["dem"]["materials"] == config["dem"]["materials"]
            if "_hertz_" in out:
                assert given["dem"]["contact"]["law"] == "hertz"
                assert given["dem"]["scene"] == config["dem"]["scene"]
            else:
                assert given["dem"]["contact"]["law"] == "linear"
                assert given["dem"]["scene"]["stiffness_normal"] == 1.0e5
                assert given["dem"]["scene"]["stiffness_tangential"] == pytest.approx(1.0e5 * ratio)
            if verb == "bend":
                step = float(arguments[arguments.index("--time-step") + 1])
                assert step < config["dem"]["scene"]["time_step"]
                assert arguments[arguments.index("--variant") + 1] == ""


@pytest.mark.parametrize(("out", "runs"), [("results/sweep/", 4), ("results/realism/sweep/", 2)])
def test_the_sweep_summary_pairs_each_bend_with_its_developed_state(calls, out, runs):
    (arguments,) = [c for c in calls["sweep-summary"] if c[c.index("--out") + 1].startswith(out)]
    bends = arguments[arguments.index("--bends") + 1 : arguments.index("--developed")]
    developed = arguments[arguments.index("--developed") + 1 : arguments.index("--settings")]
    assert len(bends) == len(developed) == runs
    for bend, start in zip(bends, developed, strict=True):
        name = Path(bend).name.removeprefix("bend_").replace("_own", "")
        assert name == Path(start).name.removeprefix("developed_")


@pytest.mark.parametrize("verb", sorted(SETTINGS))
def test_each_verb_gets_exactly_its_part_of_the_config(calls, verb):
    config = merged(shipped_config(), RULES_CONFIG)
    paths, without = SETTINGS[verb]
    expected = expected_settings(config, paths, without)
    for arguments in calls[verb]:
        if "--out" in arguments and "/realism/" in arguments[arguments.index("--out") + 1]:
            if verb in ("develop", "bend"):
                continue  # their contact: test_the_realism_rules_set_the_contact_of_each_run
        given = json.loads(arguments[arguments.index("--settings") + 1])
        if verb == "crosscheck-liggghts" and "hertz" in arguments[arguments.index("--out") + 1]:
            hertz = copy.deepcopy(expected_settings(config, [*paths, "dem.materials"], without))
            hertz["dem"]["contact"]["law"] = "hertz"
            assert given == hertz
            continue
        if verb == "stability-atlas":  # each atlas reads the sections its module names
            atlas = importlib.import_module(f"attrition.stability.{arguments[1]}")
            expected = expected_settings(config, list(atlas.SECTIONS), [])
        if verb in ("develop", "bend"):  # the gas velocity is the file's {U}
            out = Path(arguments[arguments.index("--out") + 1]).name
            U = float(out.split("_U")[1].split("_")[0])
            assert given["gas"]["superficial_velocity"] == U
            study_U = config["gas"]["superficial_velocity"]
            given["gas"]["superficial_velocity"] = study_U
            if U > study_U:  # gas steps shortened in proportion, the study's Courant number
                interval = config["gas"]["coupling"]["interval"]
                assert given["gas"]["coupling"]["interval"] == int(interval * study_U / U)
                given["gas"]["coupling"]["interval"] = interval
                if verb == "bend":
                    step = config["bend"]["gas_time_step"]
                    assert given["bend"]["gas_time_step"] == pytest.approx(step * study_U / U)
                    given["bend"]["gas_time_step"] = step
        if verb == "bend" and arguments[arguments.index("--variant") + 1] == "_walls":
            assert given["bend"].pop("impacts") == config["bend"]["comparison_impacts"]
            given["bend"]["impacts"] = config["bend"]["impacts"]
        assert given == expected


# Verbs that depend on one section only, and read just that one (section_from_args).
ONE_SECTION = {
    "fit-bend": ("bend.fit", BendFitSettings),
    "plot-bend": ("bend.figures", FigureSettings),
    "animate": ("bend.figures", FigureSettings),
    "plot-stability": ("stability.figures", FigureSettings),
    "plot-sweep": ("sweep.figures", FigureSettings),
    "plot-realism": ("realism.figures", FigureSettings),
}


@pytest.mark.parametrize("verb", sorted(set(SETTINGS) | VERBS_WITHOUT_SETTINGS))
def test_each_command_line_is_one_the_attrition_cli_accepts(calls, verb):
    """The contract between the rules and the verbs: every call parses, and its settings become
    the typed settings (fails for a verb whose options do not yet follow the contract)."""
    parser = cli.build_parser()
    for arguments in calls[verb]:
        try:
            args = parser.parse_args(arguments)
        except SystemExit:
            pytest.fail(f"attrition does not accept: {' '.join(arguments)[:300]}")
        if verb in ONE_SECTION:
            section_from_args(args, *ONE_SECTION[verb])
        elif verb in SETTINGS:
            settings_from_args(args)


def test_the_checkpoint_is_a_hidden_file_beside_the_developed_state(calls):
    for arguments in calls["develop"]:
        out = Path(arguments[arguments.index("--out") + 1])
        checkpoint = Path(arguments[arguments.index("--checkpoint") + 1])
        assert checkpoint == out.with_name(f".{out.stem}.checkpoint.nc")


def test_every_simulation_and_timing_rule_writes_a_benchmark_file(rules_project):
    benchmarks = rules_project / "results" / "benchmarks" / "rules"
    for name in (
        "series_benchmark.tsv",
        "pde_verification.tsv",
        "gas_benchmark.tsv",
        "dem_benchmark.tsv",
        "dem_benchmark_develop/n1000.tsv",
        "coupled_benchmark.tsv",
        "literature_fit.tsv",
        "fit_bend.tsv",
        "develop/U20_e0.3_s1.tsv",
        "develop/U25_e0.6_s1.tsv",
        "bend/U20_e0.4_s1_walls.tsv",
        "sweep_summary.tsv",
    ):
        assert (benchmarks / name).is_file(), name


def test_second_run_of_the_rules_does_nothing(rules_project):
    assert jobs(snakemake(rules_project, "--dry-run", "all", "sweep")) == {}


def test_the_study_does_not_run_the_sweep(rules_project):
    result = dry_run_with(rules_project, {"sweep.figures.dpi": 100})
    assert jobs(result) == {}
    swept = dry_run_with(rules_project, {"sweep.figures.dpi": 100}, "sweep")
    assert jobs(swept) == {"sweep_figure": 2, "sweep": 1}


def test_a_new_sweep_velocity_runs_its_points_only(rules_project):
    result = dry_run_with(rules_project, {"sweep.velocities": [20.0, 25.0, 30.0]}, "sweep")
    assert jobs(result) == {
        "develop": 2, "bend": 2, "sweep_summary": 1, "sweep_laws": 1, "sweep_figure": 2,
        "sweep_table": 1, "sweep": 1,
    }  # fmt: skip


BEND_FIGURES = {"bend_fig3", "bend_size_distribution", "bend_gwyn_comparison_all"}
BEND_FILMS = {"bend_animation"}  # from the bend files, not the fits
BEND_FIGURE_JOBS = dict.fromkeys(BEND_FIGURES, 1)
BEND_AND_AFTER = {"bend", "fit_bend", "bend_table", *BEND_FIGURES, *BEND_FILMS}
LITERATURE_FIGURES = {"literature_fig1", "literature_fig2", "literature_gwyn_comparison"}
# (the bend's Gwyn figure also draws the literature fits)


@pytest.mark.parametrize(
    ("key", "value", "rerun"),
    [
        ("model.model_limits.tau_max", 50.0, {"model_limits", "plot_model"}),
        ("model.series_benchmark.repeats", 2, {"series_benchmark", "plot_model"}),
        (
            "literature.reported_points",
            30,
            {
                "literature_digitise",
                "literature_fit",
                "literature_table",
                *LITERATURE_FIGURES,
                "bend_gwyn_comparison_all",
            },
        ),
        (
            "literature.fit.confidence",
            0.9,
            {"literature_fit", "literature_table", *LITERATURE_FIGURES, "bend_gwyn_comparison_all"},
        ),
        ("literature.figures.dpi", 100, LITERATURE_FIGURES),
        ("gas.benchmark.coupled.steps", 10, {"gas_benchmark"}),
        (
            "gas.viscosity",
            1.8e-5,
            {"gas_benchmark", "develop", "coupled_benchmark", *BEND_AND_AFTER},
        ),
        ("dem.benchmark.steps", 100, {"dem_benchmark", "dem_benchmark_develop"}),
        (
            "dem.scene.friction",
            0.4,
            {
                "dem_benchmark",
                "dem_benchmark_develop",
                "develop",
                "coupled_benchmark",
                *BEND_AND_AFTER,
            },
        ),
        # the paper's law: the study's runs do not pass the Hertz settings, so they do not rerun
        ("dem.contact.hertz.modulus_reduction", 10.0, {"dem_benchmark", "dem_benchmark_develop"}),
        # another law: the study's runs pass it (contact_paths)
        (
            "dem.contact.law",
            "hertz",
            {"dem_benchmark", "dem_benchmark_develop", "develop", *BEND_AND_AFTER},
        ),
        ("conveying.development.duration", 4.0, {"develop", *BEND_AND_AFTER}),
        ("conveying.benchmark.cost_duration", 0.1, {"coupled_benchmark"}),
        ("bend.duration", 0.4, BEND_AND_AFTER),
        ("bend.impacts", "top_wall", BEND_AND_AFTER),
        ("bend.fit.confidence", 0.9, {"fit_bend", "bend_table", *BEND_FIGURES}),
        ("bend.fit.sieve_size", 0.7, {"fit_bend", "bend_table", *BEND_FIGURES}),
        ("bend.figures.dpi", 100, {*BEND_FIGURES, *BEND_FILMS}),
        ("bend.snapshot_interval", 0.002, BEND_AND_AFTER),
    ],
)
def test_changing_a_key_reruns_exactly_the_rules_that_pass_it(rules_project, key, value, rerun):
    assert set(jobs(dry_run_with(rules_project, {key: value}))) == rerun


def dry_run_with(workdir, changes: dict, *targets: str):
    """A dry run (of ``targets``; default the study) of the rules project with the shipped config
    (and RULES_CONFIG) changed at these dotted keys; values given as a callable get the config
    and return the value."""
    config = merged(shipped_config(), RULES_CONFIG)
    for key, value in changes.items():
        *parents, last = key.split(".")
        node = config
        for name in parents:
            node = node[name]
        node[last] = value(config) if callable(value) else value
    changed = workdir / "changed.yaml"
    changed.write_text(yaml.safe_dump(config))
    return snakemake(workdir, *targets, "--dry-run", "--configfile", str(changed))


def test_more_comparison_bends_add_bends_and_rerun_none_of_the_others(rules_project):
    result = dry_run_with(rules_project, {"bend.comparison_seeds": "all_seeds"})
    assert jobs(result) == {"bend": 2, "fit_bend": 1, "bend_table": 1, **BEND_FIGURE_JOBS}


def test_other_comparison_impacts_bend_new_files_and_keep_the_ensemble(rules_project):
    result = dry_run_with(rules_project, {"bend.comparison_impacts": "top_wall"})
    assert jobs(result) == {"bend": 2, "fit_bend": 1, "bend_table": 1, **BEND_FIGURE_JOBS}
    assert "bend_U20_e0.3_s1_topwall.nc" in result.stdout


def test_comparison_impacts_equal_to_the_ensemble_s_are_refused(rules_project):
    same = {"bend.comparison_impacts": lambda config: config["bend"]["impacts"]}
    result = dry_run_with(rules_project, same)
    assert result.returncode != 0
    assert "bend.comparison_impacts" in result.stdout + result.stderr


# --- the real pipeline, end to end, at a tiny size ---------------------------------------------


def test_model_stage_builds_its_targets(project):
    for target in (
        "results/model/series_benchmark.nc",
        "results/model/pde_verification.nc",
        "results/figures/series_benchmark.png",
        "results/figures/pde_verification.png",
        "results/figures/model_limits.png",
    ):
        assert (project / target).is_file(), target
    bench = read_dataset(project / "results/model/series_benchmark.nc")
    assert float(bench.max_relative_error.sel(evaluator="exact")) < 1e-14
    assert bench.attrs["config_sha256"]


def test_conveying_stage_builds_a_developed_state(project):
    developed = read_dataset(project / "results/conveying/developed_U20_e0.3_s1.nc")
    assert developed.attrs["developed"] in ("true", "false")
    assert developed.state_position.shape == (100, 3)
    assert float(developed.time[-1]) == pytest.approx(0.02)
    assert not list((project / "results/conveying").glob(".*checkpoint*"))  # removed when done
    assert (project / "results/benchmarks/coupled.nc").is_file()


def test_bend_stage_builds_its_fits_and_figures(project):
    assert read_dataset(project / "results/bend/bend_U20_e0.3_s1.nc").attrs["variant"] == ""
    assert (project / "results/fits/bend.nc").is_file()
    assert (project / "results/figures/fig3.png").is_file()
    assert (project / "results/figures/bend_size_distribution.png").is_file()
    fits = read_dataset(project / "results/fits/bend.nc")
    assert fits.attrs["headline_D"].startswith("D_rise")
    assert list(fits.reading.values) == ["fines", "mean_size", "sieve"]


def test_sweep_stage_builds_its_summary_laws_and_figures(project):
    summary = read_dataset(project / "results/sweep/summary.nc")
    assert dict(summary.sizes) == {"velocity": 2, "restitution": 2, "seed": 1, "reading": 3}
    assert list(summary.velocity.values) == [20.0, 25.0]
    assert int(summary.has_run.sum()) == 4
    # every point kept, whether it attrites or not, with its flags and its flow quantities
    assert np.isfinite(summary.developed_granular_temperature).all()
    assert np.isfinite(summary.developed_solids_velocity).all()
    assert set(np.unique(summary.attrites.values)) <= {0, 1}
    D = summary.D_rise.values
    assert np.all(np.isnan(D) | (D > 0))
    assert np.all(np.isnan(D[summary.attrites.values == 0]))
    laws = read_dataset(project / "results/sweep/laws.nc")
    assert set(laws.law.values) == {"power", "threshold", "activation"}
    for figure in ("temperature", "velocity"):
        assert (project / f"results/figures/sweep_{figure}.png").is_file()


def test_second_run_does_nothing(project):
    assert jobs(snakemake(project, "--dry-run", "all", "sweep")) == {}


# --- the study report, of the tiny pipeline ----------------------------------------------------

REPORT_TABLES = ("literature", "bend", "sweep")

# The report's menu sorts its categories by name: numbered in the study's order, the study's
# figures first; the landing text (workflow/report/workflow.rst) shows these four.
STUDY_CATEGORY = "1 study figures"
FILMS_CATEGORY = "2 bend films"
STUDY_FIGURES = (
    "fig1.png",
    "fig2.png",
    "fig3.png",
    "gwyn_comparison.png",
    "gwyn_comparison_all.png",
)
LANDING_FIGURES = ("fig1.png", "fig2.png", "fig3.png", "gwyn_comparison_all.png")


@pytest.fixture(scope="module")
def study_report(project, tmp_path_factory) -> Path:
    """`snakemake --report` of the study and the sweep, built once."""
    report = tmp_path_factory.mktemp("report") / "report.html"
    result = snakemake(project, "--report", str(report), "all", "sweep")
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    return report


def report_variable(text: str, name: str):
    """The JSON of `var <name> = ...;` in the report page's own script of that name
    (``categories``, ``results``, ``workflow_desc``)."""
    script = text.index(f'<script id="{name.replace("_", "-")}">')
    start = text.index(f"var {name} = ", script) + len(f"var {name} = ")
    value, _ = json.JSONDecoder().raw_decode(text, start)
    return value


def test_the_report_holds_every_figure_film_and_D_table(project, study_report):
    text = study_report.read_text()
    figures = sorted(p.name for p in (project / "results/figures").glob("*.png"))
    assert len(figures) == 11, figures  # 3 model, 3 literature, 3 bend, 2 sweep
    for name in figures:
        assert f'"results/figures/{name}"' in text, name
    # a film per restitution of the study (the tiny config's one; the shipped config's three)
    films = sorted(p.name for p in (project / "results/figures").glob("*.gif"))
    config = yaml.safe_load((project / "config/config.yaml").read_text())
    assert len(films) == len(config["conveying"]["restitutions"]) >= 1, films
    results = report_variable(text, "results")
    for name in films:
        entry = results[f"results/figures/{name}"]
        assert entry["mime_type"] == "image/gif" and entry["data_uri"].startswith("data:image/gif")
        assert "Film of the bend at e = " in entry["caption"], entry["caption"]
    for stage in REPORT_TABLES:
        table = project / f"results/tables/{stage}_D.html"
        assert table.is_file(), table
        assert f'"results/tables/{stage}_D.html"' in text, stage
    assert "D_rise mean (s-1)" in (project / "results/tables/bend_D.html").read_text()
    # the captions, rendered per figure of a rule with a wildcard
    captions = ("Series benchmark", "Limits of Eq. 3", "D against gas velocity", "D of the bend")
    for caption in captions:
        assert caption in text, caption


def test_the_report_lists_the_study_figures_first_then_the_films(project, study_report):
    categories = report_variable(study_report.read_text(), "categories")
    names = sorted(categories)  # as the report's menu orders them
    assert names[:2] == [STUDY_CATEGORY, FILMS_CATEGORY], names
    assert all(name[0].isdigit() for name in names), names  # numbered, so the order is the study's
    (study,) = categories[STUDY_CATEGORY].values()  # one subcategory: the list opens at once
    assert [Path(p).name for p in study] == list(STUDY_FIGURES)
    (films,) = categories[FILMS_CATEGORY].values()
    assert films == [
        f"results/figures/{p.name}" for p in sorted((project / "results/figures").glob("*.gif"))
    ]


def chromium() -> str | None:
    return shutil.which("chromium") or shutil.which("chromium-browser")


def open_in_chromium(report: Path, tmp_path: Path, *options: str) -> subprocess.CompletedProcess:
    """The report opened by headless Chromium at 1280 x 900, its scripts run to the end."""
    browser = chromium()
    if browser is None:
        pytest.skip("chromium is not installed (scripts/install_test_tools.sh installs it as root)")
    return subprocess.run(
        [browser, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
         "--window-size=1280,900", "--virtual-time-budget=20000", *options, report.as_uri()],
        capture_output=True, timeout=180, check=True, text=True,
        env={"HOME": str(tmp_path), "PATH": "/usr/bin:/bin"},
    )  # fmt: skip


def screenshot(report: Path, tmp_path: Path) -> np.ndarray:
    """The first screen of the opened report, grey levels."""
    from PIL import Image

    png = tmp_path / f"{report.stem}.png"
    open_in_chromium(report, tmp_path, f"--screenshot={png}")
    with Image.open(png) as image:
        assert image.size == (1280, 900)
        return np.asarray(image.convert("L"), dtype=float)


def test_the_opened_report_is_not_blank(study_report, tmp_path):
    pixels = screenshot(study_report, tmp_path)
    assert pixels.std() > 10.0  # text, a menu, a graph: not one flat colour
    _, counts = np.unique(pixels, return_counts=True)
    assert counts.max() < 0.9 * pixels.size


class _Images(HTMLParser):
    """The <img> elements of a page (not the text of its scripts)."""

    def __init__(self):
        super().__init__()
        self.images: list[dict[str, str]] = []

    def handle_starttag(self, tag, attrs):
        if tag == "img":
            self.images.append(dict(attrs))


def test_the_report_opens_on_the_study_figures(project, study_report, tmp_path):
    # the page as Chromium built it: the landing text's figures, each the figure file itself
    page = _Images()
    page.feed(open_in_chromium(study_report, tmp_path, "--dump-dom").stdout)
    shown = [
        base64.b64decode(image["src"].split(",", 1)[1])
        for image in page.images
        if image.get("src", "").startswith("data:image/png;base64,")
    ]
    expected = [(project / "results/figures" / name).read_bytes() for name in LANDING_FIGURES]
    assert shown == expected, [len(b) for b in shown]
    # and on the first screen: where the same report with those figures black (of the same size,
    # so nothing moves) is black, the report is white (the figures' ground), over at least a
    # twentieth of the screen (the four cover a twelfth at 1280 x 900; the translucent menu's
    # shade follows the page behind it, so only black against white counts)
    from PIL import Image

    blacked = study_report.read_text()
    for name in LANDING_FIGURES:
        path = project / "results/figures" / name
        with Image.open(path) as figure:
            black = io.BytesIO()
            Image.new("RGB", figure.size, "black").save(black, format="PNG")
        encoded = base64.b64encode(path.read_bytes()).decode()
        assert encoded in blacked, name
        blacked = blacked.replace(encoded, base64.b64encode(black.getvalue()).decode())
    black_report = tmp_path / "blacked.html"
    black_report.write_text(blacked)
    first_screen = screenshot(study_report, tmp_path)
    figures = (screenshot(black_report, tmp_path) < 16) & (first_screen > 200)
    assert figures.mean() > 1 / 20, figures.mean()


def test_invalid_config_is_refused_before_anything_runs(rules_project, tmp_path):
    config = yaml.safe_load((rules_project / "config" / "config.yaml").read_text())
    config["model"]["pde_verification"]["lambda_ftcs"] = 0.9
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(config))
    result = snakemake(rules_project, "--dry-run", "--configfile", str(bad))
    assert result.returncode != 0
    assert "lambda_ftcs" in result.stdout + result.stderr
