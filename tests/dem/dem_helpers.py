"""Small scenes and checks shared by the DEM tests (a uniquely named module, so that it does not
clash with other test folders' helpers on sys.path)."""

import numpy as np

from attrition.dem import Scene, insert_particles

D = 2.8e-3
RHO = 1000.0


def elastic_box(n: int = 60, width: float = 0.014, dt: float = 2.4e-6) -> Scene:
    return Scene(
        geometry="box", length=width, box_width=width, stiffness_normal=1000.0, friction=0.0,
        cohesion=0.0, restitution_pp=1.0, restitution_pw=1.0, time_step=dt,
        gravity=(0.0, 0.0, 0.0), skin=0.25 * D,
    )  # fmt: skip


def frictional_pipe(**overrides) -> Scene:
    values = dict(
        geometry="pipe", length=0.1, pipe_diameter=0.02, periodic=True, friction=0.3,
        restitution_pp=0.3, restitution_pw=0.3, time_step=1e-5, skin=0.5 * D,
    )  # fmt: skip
    values.update(overrides)
    return Scene(**values)


def make_pipe_state():
    scene = frictional_pipe()
    state = insert_particles(
        scene, n_particles=120, diameter=D, density=RHO, seed=7,
        velocity_mean=(0.0, 0.0, 2.0), velocity_spread=(1.0, 1.0, 1.0),
    )  # fmt: skip
    return scene, state


def total_energy(state, scene) -> float:
    from attrition.dem import diagnostics

    d = diagnostics(state, scene)
    return d["kinetic_energy"] + d["rotational_energy"] + d["elastic_energy"]


def assert_states_equal(a, b) -> None:
    for name in ("position", "velocity", "angular_velocity", "acceleration", "radius"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
