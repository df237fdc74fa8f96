"""Numba kernel of the gas momentum equation (Eq. 16 of Lim & Wang 2005) on the staggered grid.

One kernel serves the three velocity components. Eq. 16 is advanced in its conservative
(flux) form: for each node of one component ``q`` of u, over its control volume (the cell-sized
box centred on the node),

    (eps' q* - eps q) / dt = -div(eps u q) + div(nu eps grad q) + eps' b - F_q / rho_f

with ``eps`` and ``eps'`` the node's porosity at the start and the end of the step, ``b``
gravity plus, for ``u_z``, the mean pressure gradient over rho_f (the periodic pressure is the
projection's, see :mod:`attrition.gas.solver`). The kernel returns ``(q* - q) / dt``.

Advection: the volume flux ``eps u`` through each face of the control volume is the mean of
the two grid-face fluxes it overlaps (:mod:`attrition.gas.solver` builds them), so that these
fluxes sum, over the control volume, to the mean of the continuity balances (Eq. 15) of the
two cells it spans; the face value of ``q`` is the upwind node's (first order; a non-fluid
node holds 0). Every interior face flux leaves one node and enters the next, and no volume
flux crosses the wall of a ``u_z`` volume, so advection leaves the axial gas momentum ``sum eps
u_z V`` unchanged to rounding (the advective form ``-(u . grad) q`` used before did not; see
:mod:`attrition.gas.solver`). Viscous term: second-order centred, with the Shortley-Weller
unequal arms (``theta * h``) toward the circular wall, where q = 0; the arms' coefficients
(``2 / (h_- + h_+) / h_+-``) are taken once per column, so that a node costs two divisions.

It also returns the explicit stability rates of the forward-Euler step at each node: the
volume outflow over ``eps h_d`` summed over the faces (advection, the CFL rate; ``sum_d |u_d|
/ h_d`` in a uniform flow) and the diagonal of the viscous operator over ``eps``. Together they
keep the coefficient of ``q`` in ``eps' q*`` non-negative when ``dt * (sum) <= 1``.
"""

from __future__ import annotations

import numba
import numpy as np

__all__ = ["momentum_rate"]


@numba.njit(cache=True)
def momentum_rate(
    q: np.ndarray,
    gx: np.ndarray,
    gy: np.ndarray,
    gz: np.ndarray,
    eps: np.ndarray,
    eps_new: np.ndarray,
    fluid: np.ndarray,
    theta: np.ndarray,
    h: float,
    hz: float,
    dt: float,
    nu: float,
    body: float,
    force: np.ndarray,
    rho: float,
    out: np.ndarray,
    rates: np.ndarray,
) -> None:
    """(q* - q) / dt of one component into ``out`` (0 at non-fluid nodes); rates into ``rates``.

    ``q, eps, eps_new, force, out``: arrays of the component's node shape ``(mx, my, nz)``
    (m/s, 1, 1, N/m^3, m/s^2): the velocity and porosity at the start of the step, the porosity
    at its end. ``gx[mx + 1, my, nz]``, ``gy[mx, my + 1, nz]``, ``gz[mx, my, nz]``: the volume
    fluxes ``eps u`` (m/s) through the low x, y and z faces of each node's control volume (the
    high face of node ``i`` is the low face of node ``i + 1``; z is periodic). ``fluid[mx, my]``
    the node mask; ``theta[mx, my, 4]`` arm fractions toward -x, +x, -y, +y; ``h, hz`` cell
    sizes (m), ``dt`` the step (s; it only scales the porosity change), ``nu`` kinematic
    viscosity (m^2/s), ``body`` (m/s^2), ``rho`` gas density (kg/m^3). ``rates`` receives the
    largest CFL rate, viscous rate and their sum over nodes (1/s).
    """
    mx, my, nz = q.shape
    inv_h = 1.0 / h
    inv_hz = 1.0 / hz
    inv_dt = 1.0 / dt
    inv_hz2 = inv_hz * inv_hz
    inv_rho = 1.0 / rho
    adv_max = 0.0
    visc_max = 0.0
    both_max = 0.0
    for i in range(mx):
        for j in range(my):
            if not fluid[i, j]:
                for k in range(nz):
                    out[i, j, k] = 0.0
                continue
            wxm = not fluid[i - 1, j]
            wxp = not fluid[i + 1, j]
            wym = not fluid[i, j - 1]
            wyp = not fluid[i, j + 1]
            hxm = theta[i, j, 0] * h if wxm else h
            hxp = theta[i, j, 1] * h if wxp else h
            hym = theta[i, j, 2] * h if wym else h
            hyp = theta[i, j, 3] * h if wyp else h
            cx = 2.0 / (hxm + hxp)
            cy = 2.0 / (hym + hyp)
            cxm, cxp = cx / hxm, cx / hxp  # the arms' coefficients, once per column
            cym, cyp = cy / hym, cy / hyp
            for k in range(nz):
                km = k - 1 if k > 0 else nz - 1
                kp = k + 1 if k < nz - 1 else 0
                qp = q[i, j, k]
                e = eps[i, j, k]
                # viscous term, Shortley-Weller arms toward the wall (q = 0 there)
                if wxm:
                    qxm, exm = 0.0, e
                else:
                    qxm, exm = q[i - 1, j, k], 0.5 * (e + eps[i - 1, j, k])
                if wxp:
                    qxp, exp_ = 0.0, e
                else:
                    qxp, exp_ = q[i + 1, j, k], 0.5 * (e + eps[i + 1, j, k])
                if wym:
                    qym, eym = 0.0, e
                else:
                    qym, eym = q[i, j - 1, k], 0.5 * (e + eps[i, j - 1, k])
                if wyp:
                    qyp, eyp = 0.0, e
                else:
                    qyp, eyp = q[i, j + 1, k], 0.5 * (e + eps[i, j + 1, k])
                ezm = 0.5 * (e + eps[i, j, km])
                ezp = 0.5 * (e + eps[i, j, kp])
                lap = (
                    cxp * exp_ * (qxp - qp)
                    - cxm * exm * (qp - qxm)
                    + cyp * eyp * (qyp - qp)
                    - cym * eym * (qp - qym)
                    + (ezp * (q[i, j, kp] - qp) - ezm * (qp - q[i, j, km])) * inv_hz2
                )
                diag = cxp * exp_ + cxm * exm + cyp * eyp + cym * eym + (ezp + ezm) * inv_hz2
                # advection, conservative: upwind face values of q times the face fluxes
                fxl = gx[i, j, k]
                fxh = gx[i + 1, j, k]
                fyl = gy[i, j, k]
                fyh = gy[i, j + 1, k]
                fzl = gz[i, j, k]
                fzh = gz[i, j, kp]
                div = (
                    (fxh * (qp if fxh > 0.0 else q[i + 1, j, k]))
                    - (fxl * (q[i - 1, j, k] if fxl > 0.0 else qp))
                    + (fyh * (qp if fyh > 0.0 else q[i, j + 1, k]))
                    - (fyl * (q[i, j - 1, k] if fyl > 0.0 else qp))
                ) * inv_h + (
                    (fzh * (qp if fzh > 0.0 else q[i, j, kp]))
                    - (fzl * (q[i, j, km] if fzl > 0.0 else qp))
                ) * inv_hz
                e_new = eps_new[i, j, k]
                out[i, j, k] = (
                    (e - e_new) * qp * inv_dt - div + nu * lap - force[i, j, k] * inv_rho
                ) / e_new + body  # Eq. 16 in flux form, over rho_f eps'
                outflow = (max(fxh, 0.0) - min(fxl, 0.0) + max(fyh, 0.0) - min(fyl, 0.0)) * inv_h
                outflow += (max(fzh, 0.0) - min(fzl, 0.0)) * inv_hz
                inv_e = 1.0 / e
                adv = outflow * inv_e
                visc = nu * diag * inv_e
                adv_max = max(adv_max, adv)
                visc_max = max(visc_max, visc)
                both_max = max(both_max, adv + visc)
    rates[0] = adv_max
    rates[1] = visc_max
    rates[2] = both_max
