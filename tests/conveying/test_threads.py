"""Threads at the coupled level: the DEM's per-particle pass runs on them only from
``cfd_dem.PARALLEL_MIN_PARTICLES`` particles on, and threaded equals serial bit for bit."""

import numba
import numpy as np

from attrition.conveying import cfd_dem, development


def _start(settings):
    scene = development.coupled_scene(settings.dem.scene, settings.gas, restitution=0.3)
    return scene, development.initial_state(settings.dem.scene, scene, seed=3)


def test_below_the_threshold_the_particle_pass_is_serial(settings, monkeypatch):
    scene, state = _start(settings)
    assert state.particles.n_particles < cfd_dem.PARALLEL_MIN_PARTICLES
    asked = []
    advance = cfd_dem.engine.advance

    def spy(*args, parallel=False, **kwargs):
        asked.append(parallel)
        return advance(*args, parallel=parallel, **kwargs)

    monkeypatch.setattr(cfd_dem.engine, "advance", spy)
    cfd_dem.advance(state, scene, n_steps=2 * scene.interval, parallel=True)
    assert asked == [False, False]
    monkeypatch.setattr(cfd_dem, "PARALLEL_MIN_PARTICLES", state.particles.n_particles)
    cfd_dem.advance(state, scene, n_steps=scene.interval, parallel=True)
    assert asked[-1] is True


def test_threaded_coupled_run_equals_the_serial_one(settings, monkeypatch):
    monkeypatch.setattr(cfd_dem, "PARALLEL_MIN_PARTICLES", 1)  # threads at any size
    scene, serial = _start(settings)
    _, threaded = _start(settings)
    threads = numba.get_num_threads()
    numba.set_num_threads(min(2, numba.config.NUMBA_NUM_THREADS))
    try:
        serial = cfd_dem.advance(serial, scene, n_steps=3 * scene.interval)
        threaded = cfd_dem.advance(threaded, scene, n_steps=3 * scene.interval, parallel=True)
    finally:
        numba.set_num_threads(threads)
    for a, b in (
        (serial.particles.position, threaded.particles.position),
        (serial.particles.velocity, threaded.particles.velocity),
        (serial.drag, threaded.drag),
        (serial.gas.u_z, threaded.gas.u_z),
        (serial.gas.pressure, threaded.gas.pressure),
    ):
        np.testing.assert_array_equal(a, b)
