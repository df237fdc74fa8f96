"""Momentum budget of a developed periodic suspension flow (issue: within 2 %).

Over a window of a developed run, the axial forces on gas and particles together balance:

    G V_eps = M |g| + rho_f |g| V_eps - W_gas - F_wall,particles + dP_particles/dt

(W_gas and F_wall,particles are negative: the wall holds both phases back.)

G is the imposed mean pressure gradient, V_eps the gas volume, W_gas the wall shear on the gas
(from the gas solver's wall stress), F_wall,particles the particle-wall contact force, and the
gas momentum is constant because the controller holds the flow rate. The particle-wall force
is not measured by the DEM kernels; it is the particles' momentum change less their weight and
the drag they received, so what this test checks independently is the coupling itself: that the
gas, driven by the reaction the particles deposited (Eq. 16's F), balances the drag the
particles felt (Eq. 10), in a flow in which all three forces are of similar size.

What closes it (measured, seed 5: the pressure force 0.02256 N against 0.02255 N, 0.04 %):
the gas step advances Eq. 16 in conservative flux form, so advection moves axial momentum
between nodes without changing it (the advective upwind form before lost 3.7 mN of the
0.0261 N pressure force, 15-18 %), and W_gas is the viscous term integrated as the step
applies it (its wall fluxes; the slope of the profile at the circle, used before, gives 9 %
less in this under-resolved near-wall layer, a 2.1 % residual here). The periodic pressure's
force -sum(eps dp/dz V), which the budget leaves out, is 1e-5 N.
"""

import numpy as np
import pytest
from conveying_scenes import small_config

from attrition.conveying import cfd_dem, development
from attrition.gas import coupling, momentum_budget
from attrition.io.settings import study_settings


def test_budget_closes_in_developed_flow():
    settings = study_settings(small_config())
    scene = development.coupled_scene(settings.dem.scene, settings.gas, restitution=0.3)
    state = development.initial_state(settings.dem.scene, scene, seed=5)
    grid, dt = scene.gas.grid, scene.gas_time_step
    gravity = abs(scene.particles.gravity[2])
    state = cfd_dem.advance(state, scene, n_steps=scene.interval * round(1.0 / dt))  # develop

    totals = dict.fromkeys(("pressure", "gas_weight", "gas_wall", "drag"), 0.0)
    momentum_start = float(state.particles.mass @ state.particles.velocity[:, 2])
    n_gas_steps = round(0.5 / dt)
    for _ in range(n_gas_steps):
        held = state.drag
        state = cfd_dem.advance(state, scene, n_steps=scene.interval)
        source = coupling.reaction_source(grid, state.particles.position, held)
        budget = momentum_budget(scene.gas, state.gas, source)
        totals["pressure"] += budget["pressure"]
        totals["gas_weight"] += -budget["gravity"]
        totals["gas_wall"] += -budget["wall"]
        totals["drag"] += float(held[:, 2].sum())
    mean = {name: value / n_gas_steps for name, value in totals.items()}
    momentum_rate = (
        float(state.particles.mass @ state.particles.velocity[:, 2]) - momentum_start
    ) / (n_gas_steps * dt)
    weight = float(state.particles.mass.sum()) * gravity
    particle_wall = mean["drag"] - weight - momentum_rate  # friction of the wall on particles

    rhs = weight + mean["gas_weight"] + mean["gas_wall"] + particle_wall + momentum_rate
    assert mean["pressure"] == pytest.approx(rhs, rel=0.02)
    # the test means something only if each force matters
    for term in (weight, mean["gas_wall"], particle_wall):
        assert term > 0.05 * mean["pressure"]
    assert np.isfinite(list(mean.values())).all()
