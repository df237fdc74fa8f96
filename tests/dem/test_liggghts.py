"""This engine against LIGGGHTS 3.8 (issue 14, item 7): with LIGGGHTS's contact choices
(:data:`attrition.dem.liggghts.LIGGGHTS_CONTACT`) the two engines give the same trajectories to
round-off through wall impacts and pair collisions; with the paper's law they differ.

The tests that run LIGGGHTS skip, saying why, where the ``liggghts`` program is not on PATH
(``scripts/install_liggghts.sh`` installs Debian's package as root)."""

import dataclasses

import numpy as np
import pytest

from attrition.dem import liggghts
from attrition.dem.benchmark import benchmark_scene
from attrition.dem.contact import CONTACT_CHOICES, PAPER_CONTACT
from attrition.dem.crosscheck import crosscheck
from attrition.dem.engine import advance
from attrition.dem.scene import Scene, insert_particles, new_state
from attrition.io.settings import DemCrosscheckSettings, DemSceneSettings

needs_liggghts = pytest.mark.skipif(
    liggghts.executable() is None,
    reason="liggghts is not on PATH (scripts/install_liggghts.sh installs Debian's package)",
)

R_PIPE = 0.02
R = 1.4e-3


def _scene(contact) -> Scene:
    return Scene(
        geometry="pipe", length=0.1, pipe_diameter=2 * R_PIPE, periodic=True,
        stiffness_normal=1000.0, stiffness_tangential=2000.0 / 7.0, friction=0.3,
        restitution_pp=0.3, restitution_pw=0.3, tangential_damping_ratio=0.5, time_step=1e-5,
        skin=2.8e-3, overlap_limit=0.25, contact=contact,
    )  # fmt: skip


def _impacts(scene: Scene):
    """A spinning sphere sliding into the pipe wall, and two spinning spheres colliding
    obliquely near the axis; both contacts happen within the 700 steps run."""
    position = np.array([[R_PIPE - R - 2e-4, 0.0, 0.05], [-0.004, 0.0, 0.02], [0.0, 0.0, 0.0245]])
    velocity = np.array([[0.6, 0.8, 2.0], [0.5, 0.05, 0.3], [-0.5, 0.1, -0.2]])
    state = new_state(scene, position, velocity, np.full(3, R), 1000.0)
    state.angular_velocity[:] = [[0.0, 50.0, -30.0], [10.0, 0.0, 5.0], [0.0, -20.0, 0.0]]
    return state


def _both(contact, tmp_path):
    scene = _scene(contact)
    state = _impacts(scene)
    start = state.copy()
    run = liggghts.run(scene, state, steps=700, dump_every=700, workdir=tmp_path)
    advance(state, scene, n_steps=700)
    return start, state, run.frames[-1]


@needs_liggghts
def test_same_choices_give_liggghts_trajectories_to_round_off(tmp_path):
    start, here, there = _both(liggghts.LIGGGHTS_CONTACT, tmp_path)
    # every particle touched something: the comparison is through the contacts
    assert np.all(np.abs(here.velocity - start.velocity).max(axis=1) > 0.05)
    assert np.abs(here.position - there.position).max() < 1e-12
    assert np.abs(here.velocity - there.velocity).max() < 1e-10
    assert np.abs(here.angular_velocity - there.angular_velocity).max() < 1e-7


@needs_liggghts
def test_the_papers_law_differs_from_liggghts(tmp_path):
    _, here, there = _both(PAPER_CONTACT, tmp_path)
    # the wall impact slides throughout: LIGGGHTS's bound on |k delta + eta delta'| takes more
    # axial speed than Eq. 9's bound on k delta
    assert here.velocity[0, 2] - there.velocity[0, 2] > 0.05
    assert np.abs(here.angular_velocity - there.angular_velocity).max() > 1.0


@needs_liggghts
def test_each_single_choice_moves_the_trajectory_off_liggghts(tmp_path):
    """No choice is redundant: undoing any one of LIGGGHTS's choices changes the result."""
    base = _both(liggghts.LIGGGHTS_CONTACT, tmp_path)[2]
    scene = _scene(PAPER_CONTACT)
    for name in CONTACT_CHOICES:
        law = dataclasses.replace(liggghts.LIGGGHTS_CONTACT, **{name: getattr(PAPER_CONTACT, name)})
        state = _impacts(dataclasses.replace(scene, contact=law))
        advance(state, dataclasses.replace(scene, contact=law), n_steps=700)
        gap = max(
            np.abs(state.velocity - base.velocity).max(),
            R * np.abs(state.angular_velocity - base.angular_velocity).max(),
        )
        assert gap > 1e-6, name


def test_data_file_holds_the_state_exactly():
    scene = _scene(liggghts.LIGGGHTS_CONTACT)
    state = _impacts(scene)
    lines = liggghts.data_file(scene, state).splitlines()
    atoms = lines.index("Atoms") + 2
    velocities = lines.index("Velocities") + 2
    rows = np.array([[float(x) for x in line.split()] for line in lines[atoms : atoms + 3]])
    vrows = np.array([[float(x) for x in line.split()] for line in lines[velocities:]])
    assert np.array_equal(rows[:, 4:7], state.position)
    assert np.array_equal(rows[:, 2], 2 * state.radius)
    assert np.array_equal(vrows[:, 1:4], state.velocity)
    assert np.array_equal(vrows[:, 4:7], state.angular_velocity)


def test_a_polydisperse_state_is_refused():
    scene = _scene(liggghts.LIGGGHTS_CONTACT)
    state = _impacts(scene)
    state.radius[0] *= 1.1
    with pytest.raises(ValueError, match="monodisperse"):
        liggghts.data_file(scene, state)


@needs_liggghts
def test_crosscheck_of_the_pipe_scene_agrees_with_the_same_choices(tmp_path):
    """The verb's computation on the first 0.01 s of the paper's scene, two replicas."""
    settings = DemSceneSettings(
        n_particles=1000, diameter=2.8e-3, density=1000.0, pipe_diameter=0.04, pipe_length=1.0,
        stiffness_normal=1000.0, stiffness_tangential=2000.0 / 7.0, friction=0.3, cohesion=0.0,
        restitution_pp=0.3, restitution_pw=0.3, tangential_damping_ratio=0.5, time_step=1e-5,
        gravity=(0.0, 0.0, -9.81), skin=2.8e-3, overlap_limit=0.25, seed=20051030,
        velocity_mean=(0.0, 0.0, 10.0), velocity_spread=(1.0, 1.0, 1.0),
    )  # fmt: skip
    scene, insertion = benchmark_scene(settings, 1000)
    state = insert_particles(scene, **insertion)
    check = DemCrosscheckSettings(
        duration=0.01, record_interval=0.005, replicas=2, perturbation=1e-6
    )
    ds = crosscheck(scene, state, check, seed=1, workdir=tmp_path)
    cases = list(ds.case.values)
    assert cases[0] == "study" and cases[-2:] == ["liggghts_choices", "liggghts"]
    v = ds.mean_axial_velocity
    same = float(np.abs(v.sel(case="liggghts_choices") - v.sel(case="liggghts")).max())
    assert same < 1e-9
    assert np.array_equal(
        ds.wall_contacts.sel(case="liggghts_choices"), ds.wall_contacts.sel(case="liggghts")
    )
    assert float(ds.axial_velocity_difference_study_law) > 1e-4


def test_a_walled_pipe_s_deck_has_its_end_walls_and_no_period():
    scene = dataclasses.replace(
        _scene(liggghts.LIGGGHTS_CONTACT), periodic=False, top_wall=True, bottom_wall=False
    )
    state = _impacts(scene)
    deck = liggghts.input_deck(
        scene, state, steps=1, dump_every=1, data_path="d", dump_path="s"
    ).splitlines()
    assert "boundary f f f" in deck
    walls = [line for line in deck if "zplane" in line]
    assert len(walls) == 1 and walls[0].startswith("fix top ")
    assert float(walls[0].split("zplane ")[1].split()[0]) == scene.length
    box = next(line for line in liggghts.data_file(scene, state).splitlines() if "zlo" in line)
    z_lo, z_hi = map(float, box.split()[:2])
    assert z_lo < 0.0 and z_hi > scene.length  # an atom at the wall stays inside the box
