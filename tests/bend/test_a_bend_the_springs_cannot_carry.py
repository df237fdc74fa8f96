"""A bend whose impacts overlap beyond the bend's overlap_limit (springs too soft for the speed)
stops, keeps what it recorded, and says why: kept and marked, never a crash of the sweep."""

import numpy as np
from bend_scenes import DENSITY, settings, shot

from attrition.bend.run import run_bend_state


def test_an_impact_too_fast_for_the_springs_stops_the_run_and_marks_it():
    state, scene = shot([200.0])  # overlaps 1.5 radii on the wall: past overlap_limit = 0.9
    ds = run_bend_state(state, scene, settings(), density=DENSITY)
    assert ds.attrs["completed"] == "false"
    assert "overlap" in ds.attrs["stopped"] and "stopped at t = 0 s" in ds.attrs["stopped"]
    assert float(ds.time[-1]) < settings().duration
    assert ds.sizes["time"] >= 1  # the record before the stop is kept


def test_a_bend_that_runs_its_duration_is_marked_complete():
    state, scene = shot([3.0])
    ds = run_bend_state(state, scene, settings(), density=DENSITY)
    assert ds.attrs["completed"] == "true" and ds.attrs["stopped"] == ""
    assert float(ds.time[-1]) == settings().duration


def test_the_fits_of_a_run_stopped_at_once_are_failed_with_the_reason():
    from attrition.bend.fits import fit_bend_runs

    state, scene = shot([200.0])
    ds = run_bend_state(state, scene, settings(), density=DENSITY)
    ds.attrs.update(restitution=0.3, seed=1, variant="")
    fits = fit_bend_runs([ds], models=("diffusion", "gwyn"))
    assert np.isnan(fits.value.sel(parameter="D")).all()
    assert "too few" in str(fits.message.sel(model="diffusion").values[0])
    assert np.isnan(fits.D_rise).all()
