"""The bend's pile as a benchmark scene (issue 27, item 2): the shipped dem.pile packs the
paper's particles against the top wall to 5-6 contacts each, and this engine and LIGGGHTS run
that same pile alike (to round-off on the first step, to the stated tolerances over 300).

The tests that run LIGGGHTS skip, saying why, where the ``liggghts`` program is not on PATH
(``scripts/install_liggghts.sh`` installs Debian's package as root)."""

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest

from attrition import cli
from attrition.dem import liggghts, pile
from attrition.io.config import load_config
from attrition.io.netcdf import read_dataset, write_dataset
from attrition.io.settings import DemPileSettings, DemSceneSettings, section

ROOT = Path(__file__).resolve().parents[2]
CONFIG = load_config(ROOT / "config" / "config.yaml")
SCENE = section(CONFIG, "dem.scene", DemSceneSettings)
PILE = section(CONFIG, "dem.pile", DemPileSettings)

needs_liggghts = pytest.mark.skipif(
    liggghts.executable() is None,
    reason="liggghts is not on PATH (scripts/install_liggghts.sh installs Debian's package)",
)


@pytest.fixture(scope="module")
def built():
    scene, start, _ = pile.build_pile(SCENE, PILE)
    return scene, start


def test_the_shipped_pile_has_five_to_six_contacts_per_particle(built):
    scene, start = built
    c = pile.contacts_per_particle(start, scene)
    assert start.n_particles == SCENE.n_particles
    assert 5.0 <= c["contacts"] <= 6.0, c
    assert c["pair_contacts"] > 4.5 and c["wall_contacts"] > 0.1, c
    # a pile against the top wall: every particle within 30 diameters of it
    assert scene.top_wall and not scene.periodic and not scene.bottom_wall
    assert scene.length - start.position[:, 2].min() < 30 * SCENE.diameter


def test_the_start_is_at_rest_without_tangential_springs(built):
    _, start = built
    nl = start.neighbours
    assert not np.any(start.velocity) and not np.any(start.angular_velocity)
    assert not np.any(nl.pair_history) and not np.any(nl.pair_touch)
    assert not np.any(start.wall_history) and not np.any(start.wall_touch)
    assert not np.any(start.angular_acceleration)


def test_the_start_s_springs_hold_the_pile_against_the_wall(built):
    """The wall's springs carry the body force of the whole pile (the pairs' forces cancel):
    the pile's mean acceleration is near zero, not the body force (measured: 1.3 % of it; the
    rest was carried by the friction the start has not yet rebuilt)."""
    _, start = built
    mean = (start.mass @ start.acceleration) / start.mass.sum()
    assert abs(mean[2]) < 0.05 * PILE.body_force
    assert np.abs(mean[:2]).max() < 0.05 * PILE.body_force


def test_the_pile_scene_refuses_a_body_force_that_is_not_positive():
    with pytest.raises(ValueError, match="body_force"):
        pile.pile_scene(SCENE, dataclasses.replace(PILE, body_force=0.0))


@needs_liggghts
def test_both_engines_run_the_same_pile(built, tmp_path):
    """To round-off after one step; after 300 steps (the pile shifting as it loses its
    tangential springs) the same contacts to two pairs and the same mean axial velocity to
    1e-5 m/s, the pile having moved by more than 1e-3 m/s (measured: equal contacts, 7e-7 m/s)."""
    scene, start = built
    _, here = pile.engine_window(scene, start, steps=1)
    _, there = pile.liggghts_window(scene, start, steps=1, workdir=tmp_path / "one")
    assert np.abs(here.velocity).max() > 1e-3  # the first step moved the pile
    assert np.abs(here.velocity - there.velocity).max() < 1e-12
    assert np.abs(here.position - there.position).max() < 1e-15
    _, here = pile.engine_window(scene, start, steps=300)
    _, there = pile.liggghts_window(scene, start, steps=300, workdir=tmp_path / "many")
    a, b = (pile.contacts_per_particle(s, scene) for s in (here, there))
    n = start.n_particles
    assert abs(a["pair_contacts"] - b["pair_contacts"]) * n / 2 <= 2
    assert a["wall_contacts"] == b["wall_contacts"]
    assert abs(a["mean_axial_velocity"]) > 1e-3
    assert abs(a["mean_axial_velocity"] - b["mean_axial_velocity"]) < 1e-5


@needs_liggghts
def test_the_benchmark_result_describes_itself(tmp_path):
    short = dataclasses.replace(PILE, timed_steps=50, repeats=3)
    ds = pile.pile_benchmark(SCENE, short, workdir=tmp_path / "work")
    path = write_dataset(ds, tmp_path / "pile.nc", title="pile", equations=pile.EQUATIONS)
    back = read_dataset(path)
    assert list(back.engine.values) == list(pile.ENGINES)
    assert back.sizes["repeat"] == 3
    for name in [*back.data_vars, "repeat"]:
        assert back[name].attrs.get("long_name"), name
        if back[name].dtype.kind in "fiu":
            assert back[name].attrs.get("units"), name
    n_steps = back.attrs["n_particles"] * back.attrs["timed_steps"]
    np.testing.assert_allclose(back.loop_rate, n_steps / back.loop_seconds)
    np.testing.assert_allclose(back.median_loop_rate, np.median(back.loop_rate, axis=1))
    assert float(back.rate_ratio) == pytest.approx(
        float(back.median_loop_rate[0] / back.median_loop_rate[1])
    )
    assert back.attrs["liggghts_version"].startswith("LIGGGHTS")
    assert 0.0 < float(back.split_pairs_fraction) < 1.0
    assert 0.0 < float(back.liggghts_pair_fraction) < 1.0
    assert np.all(back.end_contacts > 5.0)


def test_the_verb_says_plainly_when_liggghts_is_missing(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("PATH", str(tmp_path))
    settings = json.dumps({"dem": {"scene": CONFIG["dem"]["scene"], "pile": CONFIG["dem"]["pile"]}})
    out = tmp_path / "pile.nc"
    code = cli.main(["pile-benchmark", "--settings", settings, "--out", str(out)])
    assert code == 2
    assert "liggghts is not on PATH" in capsys.readouterr().err
    assert not out.exists()
