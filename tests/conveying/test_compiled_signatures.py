"""The Numba specialisations the pipeline's simulation verbs compile, counted in a fresh process:
a change that forks a hot kernel's signature (a literal argument, a new None-combination, a
dtype) is seen here, since every fork is compiled again by every fresh clone (CI, a newcomer's
first run).

The counts are those of a development and a bend of the paper's scene, then a second
development at another restitution and seed (which must compile nothing new), then the Hertz
law's development and bend (issue 22). Where a change needs another specialisation on purpose,
update ``EXPECTED`` with the reason."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from conveying_scenes import small_config

SCRIPT = Path(__file__).parents[1] / "numba_signatures.py"

# The kernels called from Python: a call registers its signature whether it was compiled or
# loaded from the on-disk cache, so their counts do not depend on the cache. (A kernel called
# only from other kernels, _pair_pass say, is compiled into its caller; its own count shows only
# the specialisations compiled in this process: one per run_chunk signature, at most.)
HOT = (
    "attrition.dem.kernels.run_chunk",
    "attrition.dem.kernels.contact_diagnostics",
    "attrition.dem.neighbours.build_neighbour_list",
    "attrition.gas.coupling_kernels.deposit_pass",
    "attrition.gas.coupling_kernels.drag_pass",
    "attrition.gas.pressure_kernels.project_step",
)
# run_chunk: the development (no impact buffers) and the bend (wall and pair impacts logged); the
# second development, at another restitution and seed, reuses the first's
_ONE_EACH = {name: 1 for name in HOT[1:]}
EXPECTED = {law: {HOT[0]: 2, **_ONE_EACH} for law in ("linear", "hertz")}


def settings(**changes) -> str:
    config = small_config(duration=0.01)
    config["bend"].update(duration=0.004, record_interval=0.002, chunk_interval=1e-3)
    for key, value in changes.items():
        section, _, field = key.rpartition(".")
        target = config
        for part in section.split("."):
            target = target[part]
        target[field] = value
    return json.dumps(config)


def verbs(folder: Path, law: str = "linear") -> list[list[str]]:
    plain = settings(**{"dem.contact.law": law})
    develop = [
        ["develop", "--settings", plain, "--restitution", e, "--seed", seed, "--out",
         str(folder / f"developed_{e}.nc")]
        for e, seed in (("0.3", "1"), ("0.6", "2"))
    ]  # fmt: skip
    bend = ["bend", "--developed", str(folder / "developed_0.3.nc"), "--settings", plain,
            "--out", str(folder / "bend.nc")]  # fmt: skip
    return [develop[0], bend, develop[1]]


def signatures(argvs: list[list[str]]) -> dict[str, int]:
    result = subprocess.run(
        [sys.executable, str(SCRIPT), json.dumps(argvs)], capture_output=True, text=True
    )
    assert result.returncode == 0, result.stderr[-3000:]
    report = json.loads(result.stdout.splitlines()[-1])
    return {name: report[name]["signatures"] for name in report}


@pytest.mark.parametrize("law", ["linear", "hertz"])
def test_the_simulation_verbs_compile_one_specialisation_per_scene_kind(tmp_path, law):
    counts = signatures(verbs(tmp_path, law))
    hot = {name: counts.get(name, 0) for name in HOT}
    assert hot == EXPECTED[law], hot
