"""`attrition animate`: a GIF of a bend, one frame per snapshot, that shows something moving."""

import itertools

import numpy as np
import pytest
from bend_scenes import snapshot_bend
from PIL import Image

from attrition import cli
from attrition.figures.animation import bend_animation


@pytest.fixture(scope="module")
def bend_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("bend") / "bend.nc"
    snapshot_bend(path)
    return path


def test_the_gif_has_a_frame_per_snapshot_and_they_differ(bend_file, tmp_path):
    gif = tmp_path / "bend_e0.3.gif"
    assert cli.main(["animate", str(bend_file), "--out", str(gif), "--dpi", "30"]) == 0
    with Image.open(gif) as film:
        frames = []
        for k in range(film.n_frames):
            film.seek(k)
            frames.append(np.asarray(film.convert("RGB"), dtype=int))
    assert len(frames) == 4  # the snapshots at 0, 2, 4 and 6 ms
    for frame in frames:
        assert frame.std() > 0  # not blank
    for a, b in itertools.pairwise(frames):
        assert np.abs(a - b).sum() > 0


def test_the_film_needs_a_bend_file(bend_file):
    from attrition.io.netcdf import read_dataset

    with pytest.raises(ValueError, match="holds no particle state"):
        bend_animation(read_dataset(bend_file)[["attrited_fraction"]])
