"""Same seed, same result bit for bit; a checkpointed run continues bit for bit."""

import numpy as np
from dem_helpers import RHO, D, assert_states_equal, frictional_pipe

from attrition.dem import ImpactLog, advance, insert_particles, load_checkpoint, save_checkpoint


def _fresh(seed):
    scene = frictional_pipe()
    return scene, insert_particles(
        scene, n_particles=120, diameter=D, density=RHO, seed=seed,
        velocity_mean=(0.0, 0.0, 2.0), velocity_spread=(1.0, 1.0, 1.0),
    )  # fmt: skip


def test_same_seed_same_state_bit_for_bit():
    scene, a = _fresh(5)
    _, b = _fresh(5)
    _, c = _fresh(6)
    assert_states_equal(a, b)
    assert not np.array_equal(a.position, c.position)
    advance(a, scene, n_steps=1500)
    advance(b, scene, n_steps=1500)
    assert_states_equal(a, b)


def test_checkpoint_restart_continues_bit_for_bit(tmp_path):
    scene, straight = _fresh(9)
    advance(straight, scene, n_steps=700)
    path = save_checkpoint(straight, tmp_path / "mid.npz")
    advance(straight, scene, n_steps=900)
    restored = load_checkpoint(path)
    advance(restored, scene, n_steps=900)
    assert_states_equal(straight, restored)
    np.testing.assert_array_equal(straight.wall_history, restored.wall_history)
    np.testing.assert_array_equal(
        straight.neighbours.pair_history, restored.neighbours.pair_history
    )
    assert restored.step == straight.step == 1600


def test_chunked_run_equals_one_call():
    scene, one = _fresh(4)
    _, chunked = _fresh(4)
    advance(one, scene, n_steps=1000)
    for _ in range(10):
        advance(chunked, scene, n_steps=100)
    assert_states_equal(one, chunked)


def test_impact_log_does_not_change_the_physics():
    scene, plain = _fresh(3)
    _, logged = _fresh(3)
    advance(plain, scene, n_steps=800)
    log = ImpactLog()
    advance(logged, scene, n_steps=800, impacts=log)
    assert_states_equal(plain, logged)
    assert log.arrays()["time"].size > 0


def test_parallel_particle_pass_gives_the_serial_result_bit_for_bit():
    scene, serial = _fresh(8)
    _, threaded = _fresh(8)
    advance(serial, scene, n_steps=600)
    advance(threaded, scene, n_steps=600, parallel=True)
    assert_states_equal(serial, threaded)
    np.testing.assert_array_equal(serial.wall_history, threaded.wall_history)
