"""Numba kernels of the gas step's explicit part: Eqs. 15-16 of Lim & Wang (2005).

Face porosities, the advecting volume fluxes ``eps u`` of the predictor's control volumes, the
particle force at the velocity nodes, the predictor of Eq. 16 (three calls of
:func:`attrition.gas.kernels.momentum_rate`), the divergence ``div(eps u)`` of Eq. 15, the
gradient correction of the projection and the flow rate ``sum eps u_z`` of the controller
(:mod:`attrition.gas.solver` holds the method). Each loop does, element by element, the
arithmetic of the NumPy expressions it replaced, in the same order, so the face porosities,
fluxes, node forces, the divergence and the gradient correction give the same bits as before;
what changed arithmetic in the step: the momentum kernel (reciprocals of the wall arms taken
once per column), the pressure solve of :mod:`attrition.gas.pressure_kernels` (same CG
iterates, other rounding) and the sums of the flow rate (sequential, not pairwise).

The predictor is one compiled call (:func:`predict`) that writes its intermediate fields into
the model's work arrays (:class:`attrition.gas.work.StepWork`, issue 27); the kernels that
:func:`predict` and the projection call write into arrays they are given, and the loops over z
take the periodic end apart or run over column views, so that they vectorise, with each
element's arithmetic unchanged.

Array shapes: cells ``(nx, ny, nz)``, ``u_x`` nodes ``(nx + 1, ny, nz)``, ``u_y`` nodes
``(nx, ny + 1, nz)``, ``u_z`` nodes as the cells; z periodic.
"""

from __future__ import annotations

import numba
import numpy as np

from attrition.gas.kernels import momentum_rate

__all__ = [
    "advecting_fluxes_into",
    "all_finite",
    "checked_porosity",
    "continuity_max",
    "divergence_into",
    "face_porosity",
    "face_porosity_into",
    "flow_sum",
    "predict",
    "subtract_gradient",
]


@numba.njit(cache=True)
def face_porosity(eps: np.ndarray):
    """Porosities (1) of the x-, y- and z-faces: means of the two cells (1 on the outer ring
    of x- and y-faces)."""
    nx, ny, nz = eps.shape
    ex = np.ones((nx + 1, ny, nz))
    ey = np.ones((nx, ny + 1, nz))
    ez = np.empty((nx, ny, nz))
    face_porosity_into(eps, ex, ey, ez)
    return ex, ey, ez


@numba.njit(cache=True)
def face_porosity_into(eps: np.ndarray, ex: np.ndarray, ey: np.ndarray, ez: np.ndarray) -> None:
    """:func:`face_porosity` into ``ex``, ``ey``, ``ez`` (their outer ring of x- and y-faces,
    1, left as it is)."""
    _pair_means(eps, ex, ey)
    _roll_mean(eps, ez)


@numba.njit(cache=True)
def _roll_mean(f: np.ndarray, out: np.ndarray) -> None:
    """``out = 0.5 * (f + np.roll(f, 1, axis=2))``: the mean with the node one back along the
    periodic z."""
    mx, my, nz = f.shape
    for i in range(mx):
        for j in range(my):
            fc, oc = f[i, j], out[i, j]
            oc[0] = 0.5 * (fc[0] + fc[nz - 1])
            for k in range(1, nz):
                oc[k] = 0.5 * (fc[k] + fc[k - 1])


@numba.njit(cache=True)
def _pair_means(f: np.ndarray, xout: np.ndarray, yout: np.ndarray) -> None:
    """``xout[1:-1] = 0.5 * (f[:-1] + f[1:])`` and ``yout[:, 1:-1] = 0.5 * (f[:, :-1] +
    f[:, 1:])`` (the rest of ``xout``, ``yout`` left as it is)."""
    mx, my, nz = f.shape
    for i in range(1, mx):
        for j in range(my):
            fa, fb, oc = f[i - 1, j], f[i, j], xout[i, j]
            for k in range(nz):
                oc[k] = 0.5 * (fa[k] + fb[k])
    for i in range(mx):
        for j in range(1, my):
            fa, fb, oc = f[i, j - 1], f[i, j], yout[i, j]
            for k in range(nz):
                oc[k] = 0.5 * (fa[k] + fb[k])


@numba.njit(cache=True)
def _product_into(a: np.ndarray, b: np.ndarray, out: np.ndarray) -> None:
    """``out = a * b`` over three arrays of one shape ``(mx, my, mz)``, element by element."""
    af, bf, of = a.ravel(), b.ravel(), out.ravel()
    for n in range(of.size):
        of[n] = af[n] * bf[n]


@numba.njit(cache=True, inline="always")
def _maximum(a: float, b: float) -> float:
    """``np.maximum(a, b)`` of two floats: the larger, a NaN if either is (the first one)."""
    return a if a >= b or a != a else b


@numba.njit(cache=True)
def _euler(q: np.ndarray, rate: np.ndarray, dt: float) -> None:
    """``rate = q + dt * rate`` (in place) over two arrays of one shape ``(mx, my, mz)``."""
    mx, my, mz = q.shape
    for i in range(mx):
        for j in range(my):
            for k in range(mz):
                rate[i, j, k] = q[i, j, k] + dt * rate[i, j, k]


@numba.njit(cache=True)
def advecting_fluxes_into(ux, uy, uz, ex, ey, ez, face_fluxes, fluxes) -> None:
    """Volume fluxes ``eps u`` (m/s) through the low x, y, z faces of each component's
    control volumes: each the mean of the two grid-face fluxes it overlaps (0 outside).

    ``fluxes`` receives ``((xx, xy, xz), (yx, yy, yz), (zx, zy, zz))``: those of the u_x nodes
    (their volume spans cells i - 1 and i), shapes ``(nx + 2, ny, nz)``, ``(nx + 1, ny + 1,
    nz)``, ``(nx + 1, ny, nz)``; of the u_y nodes (cells j - 1 and j), ``(nx + 1, ny + 1,
    nz)``, ``(nx, ny + 2, nz)``, ``(nx, ny + 1, nz)``; of the u_z nodes (cells k - 1 and k,
    periodic), the node shapes. Only their inner entries are written: the rest must hold 0.
    ``face_fluxes`` ``(fx, fy, fz)``, the velocity shapes: receives ``eps u`` on the grid
    faces."""
    fx, fy, fz = face_fluxes
    _product_into(ex, ux, fx)
    _product_into(ey, uy, fy)
    _product_into(ez, uz, fz)
    (xx, xy, xz), (yx, yy, yz), (zx, zy, zz) = fluxes
    _pair_means(fx, xx, yx)
    _pair_means(fy, xy, yy)
    _pair_means(fz, xz, yz)
    _roll_mean(fx, zx)
    _roll_mean(fy, zy)
    _roll_mean(fz, zz)


@numba.njit(cache=True)
def _node_forces_into(source: np.ndarray, fx: np.ndarray, fy: np.ndarray, fz: np.ndarray):
    """The particle force F (N/m^3) at the u_x, u_y, u_z nodes: means of the two cells (the
    x- and y-nodes of the outer ring, never written, must hold 0)."""
    nx, ny, nz, _ = source.shape
    for i in range(nx):
        for j in range(ny):
            sc, oz = source[i, j], fz[i, j]
            oz[0] = 0.5 * (sc[0, 2] + sc[nz - 1, 2])
            for k in range(1, nz):
                oz[k] = 0.5 * (sc[k, 2] + sc[k - 1, 2])
            if i > 0:
                sa, ox = source[i - 1, j], fx[i, j]
                for k in range(nz):
                    ox[k] = 0.5 * (sa[k, 0] + sc[k, 0])
            if j > 0:
                sa, oy = source[i, j - 1], fy[i, j]
                for k in range(nz):
                    oy[k] = 0.5 * (sa[k, 1] + sc[k, 1])


@numba.njit(cache=True)
def predict(
    ux, uy, uz, eps, eps_new, force, has_force, xfluid, yfluid, cfluid,
    theta_x, theta_y, theta_z, h, hz, dt, nu, gravity, body_z, rho,
    faces, new_faces, face_fluxes, fluxes, forces, rates,
):  # fmt: skip
    """Eq. 16's forward-Euler predictor: ``(u*_x, u*_y, u*_z)``, new arrays.

    ``eps``/``eps_new`` the cell porosity at the start/end of the step, ``force`` F (N/m^3,
    ``[nx, ny, nz, 3]``, used when ``has_force``), masks and wall arms of the grid, ``gravity``
    (m/s^2, 3), ``body_z`` the extra axial body force G / rho_f (m/s^2). The rest are work
    arrays of :class:`attrition.gas.work.StepWork`, written here: ``faces``, ``new_faces`` the
    face porosities of ``eps`` and ``eps_new`` (:func:`face_porosity`), ``face_fluxes`` and
    ``fluxes`` of :func:`advecting_fluxes_into`, ``forces`` F at the nodes, ``rates[2, 3]``:
    row 1 receives the largest CFL, viscous and combined rates (1/s) over the three
    components (row 0 is scratch).
    """
    ex, ey, ez = faces
    nex, ney, nez = new_faces
    face_porosity_into(eps, ex, ey, ez)
    face_porosity_into(eps_new, nex, ney, nez)
    advecting_fluxes_into(ux, uy, uz, ex, ey, ez, face_fluxes, fluxes)
    fx, fy, fz = forces
    if has_force:
        _node_forces_into(force, fx, fy, fz)
    else:
        for f in forces:
            f[:] = 0.0
    component, worst = rates[0], rates[1]
    for c in range(3):
        worst[c] = 0.0
    out = (np.empty(ux.shape), np.empty(uy.shape), np.empty(uz.shape))
    fa, fb, fc = fluxes[0]
    momentum_rate(ux, fa, fb, fc, ex, nex, xfluid, theta_x, h, hz, dt, nu, gravity[0], fx,
                  rho, out[0], component)  # fmt: skip
    for c in range(3):
        worst[c] = _maximum(worst[c], component[c])
    fa, fb, fc = fluxes[1]
    momentum_rate(uy, fa, fb, fc, ey, ney, yfluid, theta_y, h, hz, dt, nu, gravity[1], fy,
                  rho, out[1], component)  # fmt: skip
    for c in range(3):
        worst[c] = _maximum(worst[c], component[c])
    fa, fb, fc = fluxes[2]
    momentum_rate(uz, fa, fb, fc, ez, nez, cfluid, theta_z, h, hz, dt, nu,
                  gravity[2] + body_z, fz, rho, out[2], component)  # fmt: skip
    for c in range(3):
        worst[c] = _maximum(worst[c], component[c])
    _euler(ux, out[0], dt)
    _euler(uy, out[1], dt)
    _euler(uz, out[2], dt)
    return out[0], out[1], out[2]


@numba.njit(cache=True)
def divergence_into(ux, uy, uz, ex, ey, ez, h, hz, out) -> None:
    """``out`` = the net outflow of eps u from each cell (m^3/s), shape (nx, ny, nz).

    Column by column, the last cell (its high z-face the first one, periodic) apart from the
    plain loop before it, which vectorises."""
    nx, ny, nz = uz.shape
    for i in range(nx):
        for j in range(ny):
            exl, exh, uxl, uxh = ex[i, j], ex[i + 1, j], ux[i, j], ux[i + 1, j]
            eyl, eyh, uyl, uyh = ey[i, j], ey[i, j + 1], uy[i, j], uy[i, j + 1]
            ezc, uzc, oc = ez[i, j], uz[i, j], out[i, j]
            for k in range(nz - 1):
                oc[k] = (
                    (exh[k] * uxh[k] - exl[k] * uxl[k]) * h * hz
                    + (eyh[k] * uyh[k] - eyl[k] * uyl[k]) * h * hz
                    + (ezc[k + 1] * uzc[k + 1] - ezc[k] * uzc[k]) * h * h
                )
            k = nz - 1
            oc[k] = (
                (exh[k] * uxh[k] - exl[k] * uxl[k]) * h * hz
                + (eyh[k] * uyh[k] - eyl[k] * uyl[k]) * h * hz
                + (ezc[0] * uzc[0] - ezc[k] * uzc[k]) * h * h
            )


@numba.njit(cache=True)
def subtract_gradient(ux, uy, uz, phi, cells, xpairs, ypairs, h, hz) -> None:
    """``u -= grad phi`` on the fluid faces (in place).

    ``phi[n2, nz]`` over the fluid cells (m^2/s), ``cells[n2, 2]`` their (i, j); ``xpairs``,
    ``ypairs`` ``[n, 2]``: the cells (low, high) of each fluid x- and y-face column."""
    nz = phi.shape[1]
    for f in range(xpairs.shape[0]):
        a, b = xpairs[f, 0], xpairs[f, 1]
        i, j = cells[b, 0], cells[b, 1]
        for k in range(nz):
            ux[i, j, k] -= (phi[b, k] - phi[a, k]) / h
    for f in range(ypairs.shape[0]):
        a, b = ypairs[f, 0], ypairs[f, 1]
        i, j = cells[b, 0], cells[b, 1]
        for k in range(nz):
            uy[i, j, k] -= (phi[b, k] - phi[a, k]) / h
    for c in range(cells.shape[0]):
        i, j = cells[c, 0], cells[c, 1]
        for k in range(nz):
            uz[i, j, k] -= (phi[c, k] - phi[c, k - 1 if k > 0 else nz - 1]) / hz


@numba.njit(cache=True)
def flow_sum(eps: np.ndarray, uz: np.ndarray) -> float:
    """``sum ez u_z`` over all z-faces (m/s), ``ez`` the mean porosity of the two cells."""
    nx, ny, nz = uz.shape
    total = 0.0
    for i in range(nx):
        for j in range(ny):
            for k in range(nz):
                ezk = 0.5 * (eps[i, j, k] + eps[i, j, k - 1 if k > 0 else nz - 1])
                total += ezk * uz[i, j, k]
    return total


@numba.njit(cache=True)
def continuity_max(ux, uy, uz, eps, previous, has_previous, weight, dt, cfluid, h, hz):
    """``max |div(eps u) + (eps - previous) weight / dt|`` over the fluid cells (m^3/s); the
    porosity change only when ``has_previous``."""
    ex, ey, ez = face_porosity(eps)
    div = np.empty(uz.shape)
    divergence_into(ux, uy, uz, ex, ey, ez, h, hz, div)
    nx, ny, nz = uz.shape
    worst = 0.0
    for i in range(nx):
        for j in range(ny):
            if not cfluid[i, j]:
                continue
            for k in range(nz):
                d = div[i, j, k]
                if has_previous:
                    d = d + (eps[i, j, k] - previous[i, j, k]) * weight / dt
                worst = max(worst, abs(d))
    return worst


@numba.njit(cache=True)
def checked_porosity(eps: np.ndarray, cfluid: np.ndarray):
    """``(copy of eps with 1 in the solid cells, number of fluid cells outside (0, 1] or not
    finite, flat index of the first of them or -1)``. (``0 < e <= 1`` fails for a NaN and
    both infinities; the count's loop has no branch, so it vectorises.)"""
    out = np.empty_like(eps)
    nx, ny, nz = eps.shape
    bad = 0
    for i in range(nx):
        for j in range(ny):
            ec, oc = eps[i, j], out[i, j]
            if not cfluid[i, j]:
                for k in range(nz):
                    oc[k] = 1.0
                continue
            for k in range(nz):
                e = ec[k]
                oc[k] = e
                bad += not ((e > 0.0) & (e <= 1.0))
    first = -1
    if bad:
        for n in range(out.size):
            i, j, k = n // (ny * nz), n // nz % ny, n % nz
            e = eps[i, j, k]
            if cfluid[i, j] and not (e > 0.0 and e <= 1.0):
                first = n
                break
    return out, bad, first


@numba.njit(cache=True)
def all_finite(a: np.ndarray) -> bool:
    """Whether every element of ``a`` is finite (``|x| <= DBL_MAX`` fails for a NaN and both
    infinities; the count's loop has no branch, so it vectorises)."""
    f = a.ravel()
    bad = 0
    for n in range(f.size):
        bad += not (abs(f[n]) <= 1.7976931348623157e308)
    return bad == 0
