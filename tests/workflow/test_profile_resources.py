"""scripts/profile_resources.py: per-rule cluster resources from the benchmark files, and the
workflow profile holding them for every rule that writes one."""

import re
import subprocess
import sys

import yaml
from workflow_copies import ROOT

SCRIPT = ROOT / "scripts" / "profile_resources.py"
HEADER = "s\th:m:s\tmax_rss\tmax_vms\n"


def run(*arguments):
    return subprocess.run(
        [sys.executable, str(SCRIPT), *map(str, arguments)], capture_output=True, text=True
    )


def test_the_largest_job_of_each_rule_sets_its_resources(tmp_path):
    (tmp_path / "develop").mkdir()
    (tmp_path / "develop" / "U20_e0.3_s1.tsv").write_text(HEADER + "61.0\t0:01:01\t243.0\t550\n")
    (tmp_path / "develop" / "U14_e0.3_s1.tsv").write_text(HEADER + "130.0\t0:02:10\t150.0\t550\n")
    (tmp_path / "fit_bend.tsv").write_text(HEADER + "10.5\t0:00:10\t294.0\t620\n")
    result = run(tmp_path, "--runtime-factor", "3", "--memory-factor", "2", "--min-memory", "500")
    assert result.returncode == 0, result.stderr
    chosen = yaml.safe_load(result.stdout)["set-resources"]
    # 130 s x 3 = 6.5 min -> 7; 243 MB x 2 = 486 -> 500 (the floor); 294 x 2 = 588 -> 600
    assert chosen == {
        "develop": {"runtime": 7, "mem_mb": 500},
        "fit_bend": {"runtime": 5, "mem_mb": 600},
    }
    assert "2 job(s), at most 130 s, 243 MB" in result.stdout


def test_a_file_without_its_columns_is_named(tmp_path):
    (tmp_path / "bend.tsv").write_text("seconds\n12\n")
    result = run(tmp_path)
    assert result.returncode == 2
    assert "bend.tsv" in result.stderr and "line 2" in result.stderr


def test_every_rule_with_a_benchmark_file_has_measured_resources():
    profile = yaml.safe_load((ROOT / "profiles" / "default" / "config.yaml").read_text())
    rules_text = "\n".join(p.read_text() for p in (ROOT / "workflow" / "rules").glob("*.smk"))
    benchmarked = set(re.findall(r'"results/benchmarks/rules/(\w+)[/.]', rules_text))
    assert benchmarked, "no benchmark: files found in the rules"
    missing = benchmarked - set(profile["set-resources"])
    assert not missing, f"profiles/default/config.yaml: no set-resources for {sorted(missing)}"
