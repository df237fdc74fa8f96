"""A bend without attrition (every impact below the chipping speed) cannot give a D: its Eq. 3 fit
is stored as failed, with NaN and the optimiser's message, never as a number."""

import numpy as np
from bend_scenes import DENSITY, settings, shot

from attrition.bend import fits as bend_fits
from attrition.bend.run import run_bend_state


def test_no_attrition_gives_a_failed_fit_not_a_number():
    state, scene = shot([3.0, 2.0])
    run = run_bend_state(
        state, scene, settings(), density=DENSITY,
        attrs={"restitution": 0.06, "seed": 1, "variant": ""},
    )  # fmt: skip
    assert float(run.attrited_fraction.max()) == 0.0
    fits = bend_fits.fit_bend_runs([run], models=("diffusion", "gwyn"))
    assert int(fits.converged.sel(model="diffusion").values[0]) == 0
    assert np.isnan(fits.value.sel(parameter="D").values[0])
    assert "did not converge" in str(fits.message.sel(model="diffusion").values[0])
    row = fits.sel(restitution=0.06)
    assert np.isnan(float(row.D_mean)) and int(row.seeds_fitted) == 0 and int(row.seeds) == 1
    for name in ("D_rise", "D_short_time"):  # the window-free estimates fail too, and say why
        assert np.isnan(fits[name].values[0]) and np.isnan(float(row[f"{name}_mean"]))
        assert "never rises" in str(fits[f"{name}_message"].values[0])
    assert float(row.paper_D) == 8.74e-3
