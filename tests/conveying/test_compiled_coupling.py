"""The compiled, fused coupling exchange equals the one it replaced (issue: to 1e-12).

On random particle clouds (some at the wall, some across the periodic ends) and random gas
fields, :func:`attrition.gas.coupling.cell_fields` (eps and F in one pass) and
:func:`attrition.gas.coupling.particle_drag` with the cells it returned equal
``coupling_reference`` (the separate kernels of commit fe86b89): the porosity field, the reaction
field and the drag per particle. The arithmetic is the same, so they agree to the bit here; the
issue's bound, 1e-12 relative, is what is asserted.
"""

from __future__ import annotations

import dataclasses

import coupling_reference as reference
import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from attrition.gas import GasParameters, coupling, init_gas, make_gas_model, make_grid

RHO, MU = 1.205, 1.81e-5


def _cloud(rng, n, pipe_radius, length, r_max):
    """``n`` centres in the pipe, a tenth of them on the wall circle less a particle radius,
    three at the periodic ends and on a cell centre; radii up to ``r_max`` (m)."""
    r_p = rng.uniform(0.3 * r_max, r_max, n)
    r = np.sqrt(rng.uniform(0.0, (pipe_radius - r_max) ** 2, n))
    r[: n // 10] = pipe_radius - r_p[: n // 10]
    angle = rng.uniform(0.0, 2.0 * np.pi, n)
    pos = np.column_stack([r * np.cos(angle), r * np.sin(angle), rng.uniform(0.0, length, n)])
    pos[-3:, 2] = [0.0, length * (1 - 1e-12), 0.0][: min(3, n)]
    return pos, r_p


@settings(max_examples=6, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    n=st.integers(1, 1200),
    cells_across=st.integers(4, 12),
    nz=st.integers(3, 24),
)
def test_fused_exchange_equals_the_separate_kernels(seed, n, cells_across, nz):
    rng = np.random.default_rng(seed)
    pipe_radius, length = 0.02, 0.2
    grid = make_grid(pipe_radius, length, cells_across, nz)
    r_max = 0.02 * min(grid.h, grid.hz)  # sparse enough that no cell fills up
    pos, radius = _cloud(rng, n, pipe_radius, length, r_max)
    held = rng.normal(0.0, 1e-4, (n, 3))
    vel = rng.normal(5.0, 3.0, (n, 3))

    eps, source, cells = coupling.cell_fields(grid, pos, radius, held)
    eps_ref = reference.porosity_field(grid, pos, radius)
    source_ref = reference.reaction_source(grid, pos, held)
    np.testing.assert_allclose(eps, eps_ref, rtol=1e-12, atol=0.0)
    np.testing.assert_allclose(source, source_ref, rtol=1e-12, atol=0.0)
    np.testing.assert_allclose(coupling.porosity_field(grid, pos, radius), eps_ref, rtol=1e-12)
    np.testing.assert_allclose(coupling.reaction_source(grid, pos, held), source_ref, rtol=1e-12)

    model = make_gas_model(grid, GasParameters(RHO, MU, 15.0))
    gas = init_gas(model, eps)
    gas = dataclasses.replace(
        gas,
        u_x=rng.normal(0.0, 2.0, gas.u_x.shape),
        u_y=rng.normal(0.0, 2.0, gas.u_y.shape),
        u_z=rng.normal(15.0, 5.0, gas.u_z.shape),
    )
    drag_ref, beta_ref = reference.particle_drag(model, gas, pos, vel, radius)
    for known in (cells, None):  # the cells of the deposit, or computed afresh
        drag, beta = coupling.particle_drag(model, gas, pos, vel, radius, known)
        np.testing.assert_allclose(drag, drag_ref, rtol=1e-12, atol=0.0)
        np.testing.assert_allclose(beta, beta_ref, rtol=1e-12, atol=0.0)
    u, eps_p = coupling.gas_at_particles(grid, gas, pos, cells)
    u_ref, eps_p_ref = reference.gas_at_particles(grid, gas, pos)
    np.testing.assert_allclose(u, u_ref, rtol=1e-12, atol=0.0)
    np.testing.assert_allclose(eps_p, eps_p_ref, rtol=1e-12, atol=0.0)
