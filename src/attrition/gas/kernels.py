"""Numba kernel of the gas momentum equation (Eq. 16 of Lim & Wang 2005) on the staggered grid.

One kernel serves the three velocity components: it evaluates, at every fluid node of one
component ``q`` of u,

    dq/dt = -(u . grad) q + (1 / eps) div(nu eps grad q) + b - F_q / (rho_f eps)

(Eq. 16 divided by ``rho_f eps``, its advective form obtained with Eq. 15; ``b`` is gravity plus,
for ``u_z``, the mean pressure gradient over rho_f; the periodic pressure is the projection's,
see :mod:`attrition.gas.solver`). Advection: first-order upwind. Viscous term: second-order
centred, with the Shortley-Weller unequal arms (``theta * h``) toward the circular wall, where
q = 0. It also returns the explicit stability rates of the forward-Euler step at each node:
``sum_d |a_d| / h_d`` (advection, the CFL rate) and the diagonal of the viscous operator.
"""

from __future__ import annotations

import numba
import numpy as np

__all__ = ["momentum_rate"]


@numba.njit(cache=True)
def momentum_rate(
    q: np.ndarray,
    ax: np.ndarray,
    ay: np.ndarray,
    az: np.ndarray,
    eps: np.ndarray,
    fluid: np.ndarray,
    theta: np.ndarray,
    h: float,
    hz: float,
    nu: float,
    body: float,
    force: np.ndarray,
    rho: float,
    out: np.ndarray,
    rates: np.ndarray,
) -> None:
    """dq/dt of one component into ``out`` (zero at non-fluid nodes); rates into ``rates[3]``.

    ``q, ax, ay, az, eps, force, out``: arrays of the component's node shape ``(mx, my, nz)``
    (m/s, m/s, m/s, m/s, 1, N/m^3, m/s^2); ``fluid[mx, my]`` its node mask; ``theta[mx, my, 4]``
    arm fractions toward -x, +x, -y, +y; ``h, hz`` cell sizes (m), ``nu`` kinematic viscosity
    (m^2/s), ``body`` (m/s^2), ``rho`` gas density (kg/m^3). ``rates`` receives the largest CFL
    rate, viscous rate and their sum over nodes (1/s).
    """
    mx, my, nz = q.shape
    inv_h = 1.0 / h
    inv_hz = 1.0 / hz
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
                    cx * (exp_ * (qxp - qp) / hxp - exm * (qp - qxm) / hxm)
                    + cy * (eyp * (qyp - qp) / hyp - eym * (qp - qym) / hym)
                    + (ezp * (q[i, j, kp] - qp) - ezm * (qp - q[i, j, km])) * inv_hz * inv_hz
                )
                diag = (
                    cx * (exp_ / hxp + exm / hxm)
                    + cy * (eyp / hyp + eym / hym)
                    + (ezp + ezm) * inv_hz * inv_hz
                )
                # advection, first-order upwind (non-fluid neighbours hold 0)
                a = ax[i, j, k]
                b = ay[i, j, k]
                c = az[i, j, k]
                if a > 0.0:
                    dqx = (qp - q[i - 1, j, k]) * inv_h
                else:
                    dqx = (q[i + 1, j, k] - qp) * inv_h
                if b > 0.0:
                    dqy = (qp - q[i, j - 1, k]) * inv_h
                else:
                    dqy = (q[i, j + 1, k] - qp) * inv_h
                if c > 0.0:
                    dqz = (qp - q[i, j, km]) * inv_hz
                else:
                    dqz = (q[i, j, kp] - qp) * inv_hz
                out[i, j, k] = (
                    -(a * dqx + b * dqy + c * dqz)
                    + nu * lap / e
                    + body
                    - force[i, j, k] / (rho * e)
                )  # Eq. 16 / (rho_f eps)
                adv = (abs(a) + abs(b)) * inv_h + abs(c) * inv_hz
                visc = nu * diag / e
                adv_max = max(adv_max, adv)
                visc_max = max(visc_max, visc)
                both_max = max(both_max, adv + visc)
    rates[0] = adv_max
    rates[1] = visc_max
    rates[2] = both_max
