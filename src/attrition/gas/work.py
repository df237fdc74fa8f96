"""Work arrays of the gas step (Eqs. 15-16 of Lim & Wang 2005), allocated once per model.

The step's two compiled calls (the predictor, :func:`attrition.gas.step_kernels.predict`, and
the projection with the flow-rate controller, :func:`attrition.gas.pressure_kernels.project_step`)
write their intermediate fields here instead of allocating them every step: 40 arrays of about
the grid's size (1.4 MB on the paper's 8 x 8 x 50 grid). Only the new state's fields (the
velocities, the pressure, the porosity) are new arrays each step. A model's work arrays serve
one step at a time: two threads must not step with one :class:`attrition.gas.GasModel`.

Shapes (``nx, ny, nz`` the cell array's, ``n2`` the fluid cells of the cross-section, ``nfx``
and ``nfy`` the fluid x-face and y-face columns); all float64, C order, entries in the units named.
"""

from __future__ import annotations

import numpy as np

__all__ = ["StepWork"]


class StepWork:
    """The work arrays of one gas step on a grid of cell shape ``(nx, ny, nz)``.

    Predictor: ``faces`` and ``new_faces`` (the x-, y- and z-face porosities of the step's
    start and end, 1, ``(nx + 1, ny, nz)``, ``(nx, ny + 1, nz)``, ``(nx, ny, nz)``; their outer
    ring of x- and y-faces stays 1), ``face_fluxes`` (``eps u`` on the grid faces, m/s, the
    velocity shapes), ``fluxes`` (the advecting volume fluxes of the three components' control
    volumes, m/s, shapes of :func:`attrition.gas.step_kernels.advecting_fluxes_into`; their
    outer entries stay 0), ``forces`` (F at the velocity nodes, N/m^3) and ``rates[2, 3]``
    (1/s; row 1 the step's largest CFL, viscous and combined rates).

    Projection: ``weights`` (``wx[nfx, nz]``, ``wy[nfy, nz]``, ``wz[n2, nz]``, the face weights
    ``eps_f A_f / h_d``, m), ``cell`` (``div``: the outflow ``div(eps u)`` and ``change``: the
    porosity change term, m^3/s, cell shape), ``no_change`` (shape ``(0, 0, 0)``: no porosity
    change), ``solve`` (the right-hand side and the six vectors of conjugate gradients,
    ``[n2, nz]``), ``phi`` and ``psi`` (the two solves' potentials, m^2/s, ``[n2, nz]``) and
    ``velocity`` (the controller's projected uniform axial flow, the velocity shapes).
    """

    def __init__(self, shape: tuple[int, int, int], n2: int, nfx: int, nfy: int) -> None:
        nx, ny, nz = shape
        xshape, yshape = (nx + 1, ny, nz), (nx, ny + 1, nz)
        self.faces = (np.ones(xshape), np.ones(yshape), np.ones(shape))
        self.new_faces = (np.ones(xshape), np.ones(yshape), np.ones(shape))
        self.face_fluxes = (np.zeros(xshape), np.zeros(yshape), np.zeros(shape))
        self.fluxes = (
            (np.zeros((nx + 2, ny, nz)), np.zeros((nx + 1, ny + 1, nz)), np.zeros(xshape)),
            (np.zeros((nx + 1, ny + 1, nz)), np.zeros((nx, ny + 2, nz)), np.zeros(yshape)),
            (np.zeros(xshape), np.zeros(yshape), np.zeros(shape)),
        )
        self.forces = (np.zeros(xshape), np.zeros(yshape), np.zeros(shape))
        self.rates = np.zeros((2, 3))
        self.weights = (np.zeros((nfx, nz)), np.zeros((nfy, nz)), np.zeros((n2, nz)))
        self.cell = (np.zeros(shape), np.zeros(shape))
        self.no_change = np.zeros((0, 0, 0))
        self.solve = tuple(np.zeros((n2, nz)) for _ in range(7))
        self.phi = np.zeros((n2, nz))
        self.psi = np.zeros((n2, nz))
        self.velocity = (np.zeros(xshape), np.zeros(yshape), np.zeros(shape))
