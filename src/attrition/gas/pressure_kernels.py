"""Numba kernels of the pressure projection onto Eq. 15 (Lim & Wang 2005): operator, exact
eps = 1 solver and preconditioned conjugate gradients.

The pressure matrix ``A = B^T W B`` (:mod:`attrition.gas.poisson`) is applied matrix-free over
the fluid cells, held as ``[n2, nz]`` (the ``n2`` fluid cells of the cross-section, C order, by
the ``nz`` cells along z), with the face weights ``w = eps_f A_f / h_d`` of the x- and y-face
columns (``xpairs``, ``ypairs``: the low and high cell of each) and of the z-faces. The
preconditioner is the exact pseudo-inverse of ``A`` at eps = 1, ``K1 = K2 (x) I + (h^2 / hz) I
(x) Lz``: with ``K2 = V diag(mu) V^T`` (a symmetric eigendecomposition, built once),
``K1^+ X = V Z`` where each row of ``Z`` solves the periodic tridiagonal system ``(mu_i + (h^2
/ hz) Lz) z_i = (V^T X)_i`` (Thomas with Sherman-Morrison; the pseudo-inverse for the constant
mode): two small dense products (BLAS) and ``n2`` axial solves. Grids shorter than three cells
use the eigenvectors of ``Lz`` instead, ``K1^+ X = V (inv * (V^T X Q)) Q^T`` with ``inv = 1 /
(mu_i + h^2 / hz lam_j)`` (0 for the constant mode). Measured on the paper's grid (52 x 50
cells): 14-18 us a solve against 19-20 us with the eigenvectors along z as well.
Conjugate gradients do what ``scipy.sparse.linalg.cg`` did before (the same start, the same
stopping rule ``|r| < rtol |b|`` checked before each iteration, the same iteration count), in
one compiled loop without temporaries.
"""

from __future__ import annotations

import numba
import numpy as np

from attrition.gas.step_kernels import all_finite, divergence_into, flow_sum, subtract_gradient

__all__ = [
    "apply_operator",
    "conjugate_gradients",
    "face_weights",
    "project_fields",
    "project_step",
    "spectral_solve",
]


@numba.njit(cache=True)
def _periodic_solves(y, lower, inv_pivot, off, spike, correction, ratio) -> None:
    """Solve ``(mu_i I + c Lz) z_i = y_i`` for every row ``i`` of ``y`` in place (``nz >= 3``).

    Rows ``i >= 1``: the periodic tridiagonal system by Sherman-Morrison around the Thomas
    algorithm: ``lower``, ``inv_pivot`` the elimination factors and reciprocal pivots of the
    tridiagonal matrix with modified corners, ``off`` = ``-c`` its off-diagonal, ``spike`` its
    solution for the corner vector ``u``, ``correction`` = ``1 / (1 + v . spike)`` and
    ``ratio`` the corner entry of ``v``. Row 0, the null mode of the cross-section (``mu_0 =
    0``; ``correction`` 0, ``inv_pivot[0, 0]`` 0): the pseudo-inverse, the zero-mean solution
    of the mean-free system, from the Dirichlet solve with ``z_0 = 0``.
    """
    n2, nz = y.shape
    mean = np.mean(y[0])
    for k in range(nz):
        y[0, k] -= mean
    for k in range(1, nz):  # forward sweeps, the rows side by side
        for i in range(n2):
            y[i, k] -= lower[i, k] * y[i, k - 1]
    for i in range(n2):
        y[i, nz - 1] *= inv_pivot[i, nz - 1]
    for k in range(nz - 2, -1, -1):
        for i in range(n2):
            y[i, k] = (y[i, k] - off * y[i, k + 1]) * inv_pivot[i, k]
    for i in range(1, n2):
        factor = (y[i, 0] + ratio[i] * y[i, nz - 1]) * correction[i]
        for k in range(nz):
            y[i, k] -= factor * spike[i, k]
    mean = np.mean(y[0])
    for k in range(nz):
        y[0, k] -= mean


@numba.njit(cache=True)
def spectral_solve(rhs, spectral, out, work_a, work_b) -> None:
    """``out = K1^+ rhs`` (both ``[n2, nz]``, C order); ``work_a``, ``work_b`` scratch of the
    same shape; ``spectral`` the factors of :class:`attrition.gas.poisson.SpectralPoisson`."""
    (
        vectors,
        vectors_t,
        zbasis,
        zbasis_t,
        inverse,
        lower,
        inv_pivot,
        off,
        spike,
        correction,
        ratio,
    ) = spectral
    np.dot(vectors_t, rhs, work_a)
    n2, nz = rhs.shape
    if lower.shape[1] == nz:  # the axial solves by the periodic Thomas algorithm
        _periodic_solves(work_a, lower, inv_pivot, off, spike, correction, ratio)
        np.dot(vectors, work_a, out)
        return
    np.dot(work_a, zbasis, work_b)  # a short grid: the axial eigenvectors
    for c in range(n2):
        for k in range(nz):
            work_b[c, k] *= inverse[c, k]
    np.dot(work_b, zbasis_t, work_a)
    np.dot(vectors, work_a, out)


@numba.njit(cache=True)
def face_weights(ex, ey, ez, cells, xpairs, ypairs, transverse, axial, wx, wy, wz):
    """Face weights ``eps_f A_f / h_d`` (m) of the fluid faces into ``wx[len(xpairs), nz]``,
    ``wy``, ``wz[n2, nz]``; returns ``uniform``: whether every fluid face has the same
    porosity (then ``A = eps_f K1``). ``transverse`` = ``h hz / h``, ``axial`` = ``h^2 / hz``."""
    nz = ez.shape[2]
    first = ez[cells[0, 0], cells[0, 1], 0]
    uniform = True
    for f in range(xpairs.shape[0]):
        i, j = cells[xpairs[f, 1], 0], cells[xpairs[f, 1], 1]
        for k in range(nz):
            e = ex[i, j, k]
            uniform = uniform & (e == first)
            wx[f, k] = e * transverse
    for f in range(ypairs.shape[0]):
        i, j = cells[ypairs[f, 1], 0], cells[ypairs[f, 1], 1]
        for k in range(nz):
            e = ey[i, j, k]
            uniform = uniform & (e == first)
            wy[f, k] = e * transverse
    for c in range(cells.shape[0]):
        i, j = cells[c, 0], cells[c, 1]
        for k in range(nz):
            e = ez[i, j, k]
            uniform = uniform & (e == first)
            wz[c, k] = e * axial
    return uniform


@numba.njit(cache=True)
def apply_operator(v, wx, wy, wz, xpairs, ypairs, out) -> None:
    """``out = B^T W B v`` (``[n2, nz]``): the flux differences of ``grad v`` times ``w``."""
    n2, nz = v.shape
    for c in range(n2):
        for k in range(nz):
            km = k - 1 if k > 0 else nz - 1
            kp = k + 1 if k < nz - 1 else 0
            out[c, k] = wz[c, k] * (v[c, k] - v[c, km]) - wz[c, kp] * (v[c, kp] - v[c, k])
    for pairs, w in ((xpairs, wx), (ypairs, wy)):
        for f in range(pairs.shape[0]):
            a, b = pairs[f, 0], pairs[f, 1]
            for k in range(nz):
                d = w[f, k] * (v[b, k] - v[a, k])
                out[b, k] += d
                out[a, k] -= d


@numba.njit(cache=True)
def _dot(a, b) -> float:
    """``sum a b`` over two C-contiguous arrays of one shape (BLAS)."""
    return np.dot(a.ravel(), b.ravel())


@numba.njit(cache=True)
def conjugate_gradients(rhs, wx, wy, wz, xpairs, ypairs, spectral, rtol, maxiter, x, work):
    """Solve ``A phi = rhs`` (``[n2, nz]``, rhs of zero sum) into ``x`` by CG preconditioned
    with ``K1^+``, from ``phi = K1^+ rhs``: ``(iterations, converged)``.

    ``spectral``: the factors of :func:`spectral_solve`; ``work``: six arrays of the shape of
    ``rhs`` (scratch). Stops when ``|r| < rtol |rhs|`` (checked before each iteration, as
    ``scipy.sparse.linalg.cg``); not converged after ``maxiter`` iterations.
    """
    r, z, p, q, work_a, work_b = work
    xf, rf, zf, pf, qf = x.ravel(), r.ravel(), z.ravel(), p.ravel(), q.ravel()
    tolerance = rtol * np.sqrt(_dot(rhs, rhs))
    if tolerance == 0.0:  # rhs = 0: phi = 0
        for n in range(xf.size):
            xf[n] = 0.0
        return 0, True
    spectral_solve(rhs, spectral, x, work_a, work_b)
    apply_operator(x, wx, wy, wz, xpairs, ypairs, q)
    bf = rhs.ravel()
    for n in range(rf.size):
        rf[n] = bf[n] - qf[n]
    rho_prev = 1.0
    for iteration in range(maxiter):
        if np.sqrt(_dot(r, r)) < tolerance:
            return iteration, True
        spectral_solve(r, spectral, z, work_a, work_b)
        rho = _dot(r, z)
        if iteration > 0:
            beta = rho / rho_prev
            for n in range(pf.size):
                pf[n] = zf[n] + beta * pf[n]
        else:
            for n in range(pf.size):
                pf[n] = zf[n]
        apply_operator(p, wx, wy, wz, xpairs, ypairs, q)
        step = rho / _dot(p, q)
        for n in range(xf.size):
            xf[n] += step * pf[n]
            rf[n] -= step * qf[n]
        rho_prev = rho
    return maxiter, False


@numba.njit(cache=True)
def project_fields(ux, uy, uz, ex, ey, ez, weights, change, pattern, spectral, h, hz, rtol,
                   maxiter, phi, div, solve):  # fmt: skip
    """Remove from (ux, uy, uz) (in place) the gradient that makes ``div(eps u) = -change``.

    ``ex, ey, ez`` the face porosities and ``weights`` ``(wx, wy, wz, uniform)`` their
    :func:`face_weights`; ``pattern``: ``(cells, xpairs, ypairs)`` of the fluid cells and
    faces; ``change`` cell array (m^3/s), or empty (shape ``(0, 0, 0)``) for none. ``phi``
    ``[n2, nz]`` receives the potential (m^2/s); ``div`` (cell shape) and ``solve`` (seven
    arrays ``[n2, nz]``: the right-hand side and the solver's scratch) are work arrays.
    Returns ``(phi, iterations, converged)``; the velocities are left unchanged when the solve
    did not converge.
    """
    cells, xpairs, ypairs = pattern
    n2, nz = cells.shape[0], uz.shape[2]
    divergence_into(ux, uy, uz, ex, ey, ez, h, hz, div)
    has_change = change.size > 0
    rhs = solve[0]
    for c in range(n2):
        i, j = cells[c, 0], cells[c, 1]
        for k in range(nz):
            rhs[c, k] = -(div[i, j, k] + change[i, j, k]) if has_change else -div[i, j, k]
    mean = np.mean(rhs)  # compatibility: the rows of B^T W B sum to zero
    for c in range(n2):
        for k in range(nz):
            rhs[c, k] -= mean
    wx, wy, wz, uniform = weights
    if uniform:
        spectral_solve(rhs, spectral, phi, solve[5], solve[6])
        scale = wz[0, 0] / (h * h / hz)
        for c in range(n2):
            for k in range(nz):
                phi[c, k] /= scale
        iterations, converged = 0, True
    else:
        iterations, converged = conjugate_gradients(
            rhs, wx, wy, wz, xpairs, ypairs, spectral, rtol, maxiter, phi, solve[1:]
        )
    converged = converged and all_finite(phi.ravel())
    if converged:
        subtract_gradient(ux, uy, uz, phi, cells, xpairs, ypairs, h, hz)
    return phi, iterations, converged


@numba.njit(cache=True)
def project_step(ux, uy, uz, eps_old, eps_new, faces, has_change, pattern, spectral, h, hz,
                 weight, dt, rtol, maxiter, flow_target, weights, cell, no_change, solve, phi,
                 psi, velocity):  # fmt: skip
    """The projection and the flow-rate controller of a gas step, in place on ``u*``.

    Projects ``u*`` onto ``div(eps' u) = -(eps' - eps) weight / dt`` (the porosity change only
    when ``has_change``; ``faces`` the face porosities of ``eps_new``), then adds ``alpha``
    times the projected uniform axial flow ``P(e_z)`` (its own solve unless ``ez`` is uniform
    along every column) so that ``sum ez u_z`` equals ``flow_target``. Returns ``(phi + alpha
    psi, alpha, iterations, status, residual, flow)``: the potential on the cells (m^2/s, 0 in
    solid cells; a new array), status 0, or 1 / 2 when the first / second solve did not
    converge (``iterations`` then those of the failed solve), the new field's continuity
    residual ``max |div(eps' u) + change|`` (m^3/s) and its ``sum ez u_z`` (m/s). The rest are
    the work arrays of :class:`attrition.gas.work.StepWork` of those names.
    """
    cells = pattern[0]
    n2, nz = cells.shape[0], uz.shape[2]
    ex, ey, ez = faces
    div, change = cell
    if has_change:
        cf, new, old = change.ravel(), eps_new.ravel(), eps_old.ravel()
        for n in range(cf.size):
            cf[n] = (new[n] - old[n]) * weight / dt
    else:
        change = no_change
    wx, wy, wz = weights
    uniform = face_weights(ex, ey, ez, cells, pattern[1], pattern[2], h * hz / h, h * h / hz,
                           wx, wy, wz)  # fmt: skip
    all_weights = (wx, wy, wz, uniform)
    phi, iterations, ok = project_fields(
        ux, uy, uz, ex, ey, ez, all_weights, change, pattern, spectral, h, hz, rtol, maxiter,
        phi, div, solve,
    )  # fmt: skip
    potential = np.zeros(uz.shape)
    if not ok:
        return potential, 0.0, iterations, 1, 0.0, 0.0
    vx, vy, vz = velocity
    for v in velocity:
        v[:] = 0.0
    for c in range(n2):
        for k in range(nz):
            vz[cells[c, 0], cells[c, 1], k] = 1.0
    column_uniform = True
    for c in range(ez.shape[0] * ez.shape[1]):
        i, j = c // ez.shape[1], c % ez.shape[1]
        for k in range(nz):
            column_uniform = column_uniform & (ez[i, j, k] == ez[i, j, 0])
    more = 0
    if column_uniform:
        psi[:] = 0.0
    else:
        psi, more, ok = project_fields(vx, vy, vz, ex, ey, ez, all_weights, no_change, pattern,
                                       spectral, h, hz, rtol, maxiter, psi, div, solve)  # fmt: skip
        if not ok:
            return potential, 0.0, more, 2, 0.0, 0.0
    alpha = (flow_target - flow_sum(eps_new, uz)) / flow_sum(eps_new, vz)
    for u, v in ((ux, vx), (uy, vy), (uz, vz)):
        uf, vf = u.ravel(), v.ravel()
        for n in range(uf.size):
            uf[n] += alpha * vf[n]
    for c in range(n2):
        for k in range(nz):
            potential[cells[c, 0], cells[c, 1], k] = phi[c, k] + alpha * psi[c, k]
    divergence_into(ux, uy, uz, ex, ey, ez, h, hz, vz)  # the new state's continuity residual
    residual = 0.0
    for c in range(n2):
        i, j = cells[c, 0], cells[c, 1]
        for k in range(nz):
            d = vz[i, j, k] + change[i, j, k] if has_change else vz[i, j, k]
            residual = max(residual, abs(d))
    return potential, alpha, iterations + more, 0, residual, flow_sum(eps_new, uz)
