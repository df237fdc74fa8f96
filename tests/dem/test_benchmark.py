"""The throughput benchmark times the developed flow: each N is developed once, and every thread
count's window starts from that same developed state (a copy), so that rates compare like with
like."""

from pathlib import Path

import numba
import numpy as np
import pytest

from attrition.dem import benchmark
from attrition.dem.scene import insert_particles
from attrition.dem.state import state_arrays
from attrition.io.config import load_config
from attrition.io.settings import DemSceneSettings, section

ROOT = Path(__file__).resolve().parents[2]
THREADS = (1, 2) if numba.config.NUMBA_NUM_THREADS >= 2 else (1,)
N = 200


@pytest.fixture(scope="module")
def shipped_scene():
    settings = section(load_config(ROOT / "config" / "config.yaml"), "dem.scene", DemSceneSettings)
    return benchmark.benchmark_scene(settings, N)


def _assert_same(a, b) -> None:
    x, y = state_arrays(a), state_arrays(b)
    assert x.keys() == y.keys()
    for name in x:
        np.testing.assert_array_equal(x[name], y[name], err_msg=name)


def test_window_length_is_the_steps_or_the_particle_steps_whichever_is_more():
    assert benchmark.window_steps(1000, timed_steps=1000, timed_particle_steps=20_000_000) == 20_000
    assert (
        benchmark.window_steps(100_000, timed_steps=1000, timed_particle_steps=20_000_000) == 1000
    )
    assert benchmark.window_steps(3, timed_steps=1, timed_particle_steps=10) == 4  # rounded up


def test_development_that_switches_thread_counts_gives_the_serial_state(shipped_scene):
    scene, insertion = shipped_scene
    probed = insert_particles(scene, **insertion)
    serial = probed.copy()
    threaded = benchmark._develop_steps(
        probed, scene, steps=185, threads=max(THREADS), sort_every=30, probe_steps=10,
        probe_every=1,
    )  # fmt: skip
    benchmark._step(serial, scene, steps=185, threads=1, sort_every=30)
    _assert_same(probed, serial)
    assert probed.step == 185 and (threaded > 0) == (max(THREADS) > 1)


def test_every_window_starts_from_the_developed_state_and_leaves_it_unchanged(shipped_scene):
    scene, insertion = shipped_scene
    developed, figures = benchmark.develop(
        scene, insertion, steps=300, threads=max(THREADS), sort_every=100
    )
    assert developed.step == 300 and figures["development_rate"] > 0
    if max(THREADS) > 1:  # each chunk's first 50 steps on the other thread count, for a start
        assert 0 < figures["development_threaded_fraction"] < 1
    serial, _ = benchmark.develop(scene, insertion, steps=300, threads=1, sort_every=100)
    _assert_same(developed, serial)  # a partly threaded development is the serial one
    before = developed.copy()
    # what a window from the developed state must end in: 120 more steps, sorted as they go
    expected, _ = benchmark.develop(scene, insertion, steps=420, threads=1, sort_every=100)
    for t in THREADS:
        r, end = benchmark.timed_window(scene, developed, steps=120, threads=t, sort_every=100)
        _assert_same(developed, before)
        _assert_same(end, expected)
        assert end.step == 420 and r["loop_rate"] > 0 and r["rebuild_interval"] >= 1


def test_benchmark_dataset_holds_every_figure_of_the_developed_flow(shipped_scene):
    scene, insertion = shipped_scene
    r = benchmark.throughput(
        scene, insertion, steps=200, threads=THREADS, timed_steps=50,
        timed_particle_steps=80 * N, sort_every=100,
    )  # fmt: skip
    ds = benchmark.throughput_dataset({N: r})
    per_n = ("development_rate", "process_rate", "window_steps", "same_end_state", "split_walls")
    for name in per_n:
        assert ds[name].dims == ("n_particles",) and ds[name].attrs["units"]
    for name in ("loop_rate", "loop_rate_cpu", "thread_speedup", "rebuild_interval"):
        assert ds[name].dims == ("n_particles", "threads") and ds[name].attrs["long_name"]
    d = ds.sel(n_particles=N)
    assert int(d.window_steps) == 80  # 80 N particle-steps: more than the 50 timed_steps
    assert int(d.window_start_step) == 200  # every window from the developed state
    assert float(d.same_end_state) == 1.0  # each thread count stepped the same work
    assert list(ds.threads.values) == list(THREADS)
    assert float(d.thread_speedup.sel(threads=1)) == 1.0
    for name in ("loop_rate", "loop_rate_cpu", "development_rate", "process_rate"):
        assert np.all(np.isfinite(d[name].values)) and np.all(d[name].values > 0)
    parts = [d[f"split_{k}"].values for k in ("neighbours", "pairs", "walls", "integration")]
    assert all(np.all(p >= 0) for p in parts)


def test_a_developed_state_written_and_read_back_times_the_same_window(shipped_scene, tmp_path):
    """The pipeline develops each N in a rule of its own (one core, beside the study) and times
    it in the rule that holds both cores: the state read back is the developed one bit for bit,
    its figures come with it, and a state of another N or step is refused."""
    scene, insertion = shipped_scene
    state, figures = benchmark.develop(scene, insertion, steps=60, threads=1, sort_every=20)
    path = benchmark.save_developed(state, figures, tmp_path / "n200.npz")
    back, back_figures = benchmark.load_developed(path)
    _assert_same(state, back)
    assert back_figures == pytest.approx(figures, rel=0, abs=0)
    options = {"steps": 60, "threads": (1,), "timed_steps": 10, "timed_particle_steps": 10}
    fresh = benchmark.throughput(scene, insertion, sort_every=20, **options)
    reused = benchmark.throughput(
        scene, insertion, sort_every=20, developed=(back, back_figures), **options
    )
    for key in ("window_start_step", "pairs_listed_per_particle", "wall_contacts_per_particle"):
        assert reused["developed"][key] == fresh["developed"][key]
    assert reused["developed"]["development_rate"] == figures["development_rate"]
    with pytest.raises(ValueError, match="not 200 at step 61"):
        benchmark.throughput(scene, insertion, sort_every=20, developed=(back, figures),
                             **{**options, "steps": 61})  # fmt: skip
    with pytest.raises(ValueError, match="not a developed state"):
        np.savez(tmp_path / "bare.npz", **state_arrays(state))
        benchmark.load_developed(tmp_path / "bare.npz")
