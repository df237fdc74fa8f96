"""Numba loops of the DEM engine (Eqs. 4-9); no Python runs inside a chunk of steps.

Time integration: velocity Verlet, kick-drift-kick,

    v_{n+1/2} = v_n + dt/2 a_n,   x_{n+1} = x_n + dt v_{n+1/2},
    a_{n+1} = a(x_{n+1}, v*_{n+1}),   v_{n+1} = v_{n+1/2} + dt/2 a_{n+1},

(the same for the angular velocity, Eq. 5) with the velocity-dependent forces (dashpots, Eqs. 8-9,
and the tangential spring increment) evaluated at the second-order Adams-Bashforth prediction of
the step-point velocity ``v*_{n+1} = v_{n+1/2} + dt/2 (2 a_n - a_{n-1})``, and contact onset and
separation resolved inside the step (:func:`attrition.dem.contact.window_overlap`). The scheme is
second order in ``dt``, through contacts with damping included (``tests/dem/
test_integrator_order.py``); for conservative forces, away from the steps where a contact begins
or ends, it is plain velocity Verlet.

Numba's on-disk cache keys each function on its own source file only: after editing
``contact.py`` or ``neighbours.py``, whose functions are compiled into these kernels, delete
``src/attrition/dem/__pycache__`` (a fresh checkout, as in CI, has no cache).

Layout: flat arrays, one per quantity (vectors as ``(N, 3)``). A step is two passes: the pair
pass over the Verlet list, then one fused per-particle pass that adds the wall contacts, the
external force and gravity, finishes the step's kick and, except on a chunk's last step, does the
next step's kick and drift, periodic wrap and neighbour-list bookkeeping. Chunks of many steps run
inside one compiled call (:func:`run_chunk`); the neighbour list is rebuilt inside it.

Specialisation: everything a scene does not have is passed as ``None`` (no rotation arrays for a
frictionless scene, no tangential histories, no pipe, no end walls, no external force, no event
buffer, no timers). Numba compiles one version per combination and removes the ``is None``
branches at compile time, so no switch is tested per particle per step.

Free flight is cheap: a particle with no contact in this step or the two before skips the force
and acceleration bookkeeping (its acceleration is the stored free one), which leaves only the
kick, drift, wrap and list bound; that is most particles in a dilute flow.

Threads: ``_particle_pass_parallel`` is the same per-particle pass under ``numba.prange`` (bit
for bit the serial result); the pair pass and list builds stay serial (the pair pass writes both
particles of a pair).
"""

from __future__ import annotations

import math
import types as pytypes

import numba
import numpy as np
from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic

from attrition.dem.contact import (
    damping_coefficient,
    normal_force,
    tangential_force,
    window_overlap,
)
from attrition.dem.neighbours import build_neighbour_list, carry_history

# params layout
P_KN, P_KT, P_TAN_PHI, P_COHESION, P_BETA_PP, P_BETA_PW, P_ETA_T_RATIO, P_OVERLAP_LIMIT = range(8)
N_PARAMS = 8
# neighbour-list bookkeeping (float64 array)
NL_ACCUM, NL_VREF_X, NL_VREF_Y, NL_VREF_Z, NL_SKIN, NL_DEV = range(6)
N_NL = 6
# info (int64 array) written by run_chunk
I_STATUS, I_STEPS, I_REBUILDS, I_PARTICLE, I_EVENTS = range(5)
N_INFO = 5
STATUS_OK, STATUS_OVERLAP, STATUS_EVENTS_FULL = 0, 1, 2
# timers (uint64 cycle counts) of a timed run
T_PAIRS, T_PARTICLES, T_NEIGHBOURS = range(3)
N_TIMERS = 3
WALL_PIPE, WALL_BOTTOM, WALL_TOP = 0, 1, 2
# compile-time switch of the per-particle pass: True only in its multi-threaded copy, where the
# largest relative speed is reduced through a buffer (Numba's prange cannot reduce it in place)
_PARALLEL = False


@intrinsic
def cycle_counter(typingctx):
    """The CPU's cycle counter (``llvm.readcyclecounter``), for the benchmark's split."""
    sig = types.uint64()

    def codegen(context, builder, signature, args):
        fnty = ir.FunctionType(ir.IntType(64), [])
        fn = cgutils.get_or_insert_function(builder.module, fnty, "llvm.readcyclecounter")
        return builder.call(fn, [])

    return sig, codegen


@numba.njit(cache=True)
def read_cycles():
    return cycle_counter()


@numba.njit(cache=True, inline="always")
def _wrap(x, a, lo, hi, period):
    if x >= hi[a]:
        return x - period[a]
    if x < lo[a]:
        return x + period[a]
    return x


@numba.njit(cache=True, inline="always")
def _image_distance2(a, i, b, j, period):
    """Squared distance (m^2) from ``b[j]`` to ``a[i]``, nearest periodic image (outside the hot
    passes, which unroll it)."""
    d2 = 0.0
    for k in range(3):
        d = a[i, k] - b[j, k]
        if d > 0.5 * period[k]:
            d -= period[k]
        elif d < -0.5 * period[k]:
            d += period[k]
        d2 += d * d
    return d2


@numba.njit(cache=True, inline="always")
def _wall_force(
    delta, nx, ny, nz, vpx, vpy, vpz, opx, opy, opz, r, eta_n, dt, kn, kt, eta_t_ratio,
    tan_phi, cohesion, friction, rotation, hx, hy, hz,
):  # fmt: skip
    """Force and torque of a wall on a particle (scalars in, scalars out; no arrays, so that the
    inlined code carries no reference counting). ``n`` points from the particle to the wall,
    ``op`` is the predicted angular velocity (used if ``rotation``), ``h`` the tangential spring
    (used if ``friction``). Returns ``(fx, fy, fz, tx, ty, tz, hx, hy, hz, w, rate)``; ``w = 0``
    means no contact."""
    rate = vpx * nx + vpy * ny + vpz * nz
    de, w = window_overlap(delta, rate, dt)
    if w == 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, rate
    fn = normal_force(de, w, rate, kn, eta_n)
    fx = -fn * nx
    fy = -fn * ny
    fz = -fn * nz
    tx = 0.0
    ty = 0.0
    tz = 0.0
    if friction:
        # contact-point velocity v + omega x (r n)
        cx = vpx
        cy = vpy
        cz = vpz
        if rotation:
            cx += r * (opy * nz - opz * ny)
            cy += r * (opz * nx - opx * nz)
            cz += r * (opx * ny - opy * nx)
        cn = cx * nx + cy * ny + cz * nz
        vt = (cx - cn * nx, cy - cn * ny, cz - cn * nz)
        hn = hx * nx + hy * ny + hz * nz
        xi = (
            hx - hn * nx + vt[0] * dt * w,
            hy - hn * ny + vt[1] * dt * w,
            hz - hn * nz + vt[2] * dt * w,
        )
        ft, xi_new, _ = tangential_force(
            xi, vt, w, kn * de, kt, eta_t_ratio * eta_n, tan_phi, cohesion
        )
        hx = xi_new[0]
        hy = xi_new[1]
        hz = xi_new[2]
        fx += ft[0]
        fy += ft[1]
        fz += ft[2]
        if rotation:
            tx = r * (ny * ft[2] - nz * ft[1])
            ty = r * (nz * ft[0] - nx * ft[2])
            tz = r * (nx * ft[1] - ny * ft[0])
    return fx, fy, fz, tx, ty, tz, hx, hy, hz, w, rate


@numba.njit(cache=True)
def pair_rows(offsets, m):
    """The row (particle ``i``) of each of the ``m`` entries of a compressed-row list."""
    rows = np.empty(m, np.int64)
    for i in range(offsets.size - 1):
        for k in range(offsets[i], offsets[i + 1]):
            rows[k] = i
    return rows


@numba.njit(cache=True)
def _pair_pass(
    dt, pos, vel, acc, acc_prev, force, radius, mass,
    omega, alpha, alpha_prev, torque,
    period, rows, index, friction, pair_hist, pair_touch, params, margin, busy, info, ratio,
    time, pev_time, pev_i, pev_j, pev_speed, pev_count,
):  # fmt: skip
    """Eqs. 6-9 for every listed pair, accumulated into ``force`` (and ``torque``); marks both
    particles of a touching pair in ``busy`` (bit 0). ``friction`` is None in a frictionless
    scene (then ``pair_hist`` and ``pair_touch`` are not touched).

    ``pev_*`` (None unless pair impacts are logged, which needs ``friction``: the contact flag
    ``pair_touch`` says when a contact is new) receive one entry per new pair contact at its first
    step: time ``time`` (s), the two particles, and the normal approach speed (m/s).

    One flat loop over the list's entries (``rows[k]``, ``index[k]``), in row order: no branch
    on empty rows, which with 10^5 particles the branch predictor could not learn."""
    kn = params[P_KN]
    beta = params[P_BETA_PP]
    limit = params[P_OVERLAP_LIMIT]
    h = 0.5 * dt
    hx_ = 0.5 * period[0]
    hy_ = 0.5 * period[1]
    hz_ = 0.5 * period[2]
    for k in range(index.size):
        i = rows[k]
        xi = pos[i, 0]
        yi = pos[i, 1]
        zi = pos[i, 2]
        ri = radius[i]
        j = index[k]
        dx = pos[j, 0] - xi
        dy = pos[j, 1] - yi
        dz = pos[j, 2] - zi
        if dx > hx_:
            dx -= period[0]
        elif dx < -hx_:
            dx += period[0]
        if dy > hy_:
            dy -= period[1]
        elif dy < -hy_:
            dy += period[1]
        if dz > hz_:
            dz -= period[2]
        elif dz < -hz_:
            dz += period[2]
        r2 = dx * dx + dy * dy + dz * dz
        rj = radius[j]
        reach = ri + rj + margin
        if r2 >= reach * reach:
            if friction is not None:
                if pair_touch[k]:
                    pair_touch[k] = 0
            continue
        dist = math.sqrt(r2)
        nx = dx / dist
        ny = dy / dist
        nz = dz / dist
        delta = ri + rj - dist
        # predicted step-point velocities (AB2)
        vix = vel[i, 0] + h * (2.0 * acc[i, 0] - acc_prev[i, 0])
        viy = vel[i, 1] + h * (2.0 * acc[i, 1] - acc_prev[i, 1])
        viz = vel[i, 2] + h * (2.0 * acc[i, 2] - acc_prev[i, 2])
        vjx = vel[j, 0] + h * (2.0 * acc[j, 0] - acc_prev[j, 0])
        vjy = vel[j, 1] + h * (2.0 * acc[j, 1] - acc_prev[j, 1])
        vjz = vel[j, 2] + h * (2.0 * acc[j, 2] - acc_prev[j, 2])
        rvx = vix - vjx
        rvy = viy - vjy
        rvz = viz - vjz
        rate = rvx * nx + rvy * ny + rvz * nz
        de, w = window_overlap(delta, rate, dt)
        if w == 0.0:
            if friction is not None:
                pair_touch[k] = 0
            continue
        rmin = min(ri, rj)
        if delta > ratio[0] * rmin:
            ratio[0] = delta / rmin
        if delta > limit * rmin:
            info[I_STATUS] = STATUS_OVERLAP
            info[I_PARTICLE] = i
        mi = mass[i]
        mj = mass[j]
        eta_n = damping_coefficient(beta, mi * mj / (mi + mj), kn)
        fn = normal_force(de, w, rate, kn, eta_n)
        fx = -fn * nx
        fy = -fn * ny
        fz = -fn * nz
        if friction is not None:
            if pair_touch[k] == 0:
                pair_touch[k] = 1
                pair_hist[k, 0] = 0.0
                pair_hist[k, 1] = 0.0
                pair_hist[k, 2] = 0.0
                if pev_time is not None:
                    c = pev_count[0]
                    if c < pev_time.size:
                        pev_time[c] = time
                        pev_i[c] = i
                        pev_j[c] = j
                        # a contact first seen already opening (say, across a list rebuild)
                        # is logged with approach speed 0
                        pev_speed[c] = max(rate, 0.0)
                    pev_count[0] = c + 1
            if omega is not None:
                oix = omega[i, 0] + h * (2.0 * alpha[i, 0] - alpha_prev[i, 0])
                oiy = omega[i, 1] + h * (2.0 * alpha[i, 1] - alpha_prev[i, 1])
                oiz = omega[i, 2] + h * (2.0 * alpha[i, 2] - alpha_prev[i, 2])
                ojx = omega[j, 0] + h * (2.0 * alpha[j, 0] - alpha_prev[j, 0])
                ojy = omega[j, 1] + h * (2.0 * alpha[j, 1] - alpha_prev[j, 1])
                ojz = omega[j, 2] + h * (2.0 * alpha[j, 2] - alpha_prev[j, 2])
                # v_c,i - v_c,j = v_i - v_j + (r_i w_i + r_j w_j) x n  (Eq. 9's rotation term)
                wx = ri * oix + rj * ojx
                wy = ri * oiy + rj * ojy
                wz = ri * oiz + rj * ojz
                rvx += wy * nz - wz * ny
                rvy += wz * nx - wx * nz
                rvz += wx * ny - wy * nx
            cn = rvx * nx + rvy * ny + rvz * nz
            vt = (rvx - cn * nx, rvy - cn * ny, rvz - cn * nz)
            hx = pair_hist[k, 0]
            hy = pair_hist[k, 1]
            hz = pair_hist[k, 2]
            hn = hx * nx + hy * ny + hz * nz
            xi_t = (
                hx - hn * nx + vt[0] * dt * w,
                hy - hn * ny + vt[1] * dt * w,
                hz - hn * nz + vt[2] * dt * w,
            )
            ft, xi_new, _ = tangential_force(
                xi_t, vt, w, kn * de, params[P_KT], params[P_ETA_T_RATIO] * eta_n,
                params[P_TAN_PHI], params[P_COHESION],
            )  # fmt: skip
            pair_hist[k, 0] = xi_new[0]
            pair_hist[k, 1] = xi_new[1]
            pair_hist[k, 2] = xi_new[2]
            fx += ft[0]
            fy += ft[1]
            fz += ft[2]
            if omega is not None:
                cx = ny * ft[2] - nz * ft[1]
                cy = nz * ft[0] - nx * ft[2]
                cz = nx * ft[1] - ny * ft[0]
                torque[i, 0] += ri * cx
                torque[i, 1] += ri * cy
                torque[i, 2] += ri * cz
                torque[j, 0] += rj * cx
                torque[j, 1] += rj * cy
                torque[j, 2] += rj * cz
        busy[i] |= 1
        busy[j] |= 1
        force[i, 0] += fx
        force[i, 1] += fy
        force[i, 2] += fz
        force[j, 0] -= fx
        force[j, 1] -= fy
        force[j, 2] -= fz


@numba.njit(cache=True)
def _particle_pass(
    last, full, dt, time, pos, vel, acc, acc_prev, force, radius, mass, inv_mass,
    omega, alpha, alpha_prev, torque, inv_inertia,
    gravity, external, lo, hi, period, pipe, end_walls,
    wall_hist, wall_touch, ev_time, ev_index, ev_wall, ev_speed, ev_count,
    params, nl, busy, wall_eta, wall_margin, info, ratio, devbuf, radius_max,
):  # fmt: skip
    """Walls, external force, gravity; the kick that ends this step; unless ``last``, the next
    step's kick and drift, periodic wrap and the largest speed relative to the list's reference.
    Returns that largest relative speed (m/s; 0 when ``last``).

    ``busy[i]`` (bit 0 set by the pair pass: a contact force this step; bits 1-2: a contact in
    the last two steps) lets a free particle skip the force and acceleration bookkeeping: its
    acceleration is then the free one already stored (gravity plus the external force), and its
    two stored accelerations are equal, so skipping their copy changes no bit. ``full`` (the
    first step of a chunk, when the external force may have changed) does the whole update for
    every particle and flags it for two more.
    """
    n = pos.shape[0]
    h = 0.5 * dt
    gx = gravity[0]
    gy = gravity[1]
    gz = gravity[2]
    vrx = nl[NL_VREF_X]
    vry = nl[NL_VREF_Y]
    vrz = nl[NL_VREF_Z]
    kn = params[P_KN]
    kt = params[P_KT]
    eta_t_ratio = params[P_ETA_T_RATIO]
    tan_phi = params[P_TAN_PHI]
    cohesion = params[P_COHESION]
    overlap_limit = params[P_OVERLAP_LIMIT]
    dev2 = 0.0
    inner_free = -1.0
    if pipe is not None:
        inner_free = pipe[0] - radius_max - wall_margin
    for i in numba.prange(n):
        x = pos[i, 0]
        y = pos[i, 1]
        z = pos[i, 2]
        r = 0.0
        wfx = 0.0
        wfy = 0.0
        wfz = 0.0
        wtx = 0.0
        wty = 0.0
        wtz = 0.0
        touching = False
        for wall in range(3):
            if wall == WALL_PIPE:
                if pipe is None:
                    continue
                rho2 = x * x + y * y
                if inner_free > 0.0 and rho2 <= inner_free * inner_free:
                    if wall_touch is not None:
                        if wall_touch[i, wall]:
                            wall_touch[i, wall] = 0
                    continue
                r = radius[i]
                rho = math.sqrt(rho2)
                nz = 0.0
                if rho > 0.0:
                    inv_rho = 1.0 / rho
                    nx = x * inv_rho
                    ny = y * inv_rho
                else:
                    nx = 1.0
                    ny = 0.0
                delta = rho + r - pipe[0]
            else:
                if end_walls is None:
                    continue
                nx = 0.0
                ny = 0.0
                if wall == WALL_BOTTOM:
                    reach = end_walls[0] - z + radius_max
                    nz = -1.0
                else:
                    reach = z + radius_max - end_walls[1]
                    nz = 1.0
                if reach <= -wall_margin:
                    if wall_touch is not None:
                        if wall_touch[i, wall]:
                            wall_touch[i, wall] = 0
                    continue
                r = radius[i]
                delta = reach - radius_max + r
            vpx = vel[i, 0] + h * (2.0 * acc[i, 0] - acc_prev[i, 0])
            vpy = vel[i, 1] + h * (2.0 * acc[i, 1] - acc_prev[i, 1])
            vpz = vel[i, 2] + h * (2.0 * acc[i, 2] - acc_prev[i, 2])
            opx = 0.0
            opy = 0.0
            opz = 0.0
            if omega is not None:
                opx = omega[i, 0] + h * (2.0 * alpha[i, 0] - alpha_prev[i, 0])
                opy = omega[i, 1] + h * (2.0 * alpha[i, 1] - alpha_prev[i, 1])
                opz = omega[i, 2] + h * (2.0 * alpha[i, 2] - alpha_prev[i, 2])
            new = True
            if wall_touch is not None:
                new = wall_touch[i, wall] == 0
            if wall_hist is not None:
                if new:
                    hx = 0.0
                    hy = 0.0
                    hz = 0.0
                else:
                    hx = wall_hist[i, wall, 0]
                    hy = wall_hist[i, wall, 1]
                    hz = wall_hist[i, wall, 2]
                wf = _wall_force(
                    delta, nx, ny, nz, vpx, vpy, vpz, opx, opy, opz, r, wall_eta[i], dt, kn, kt,
                    eta_t_ratio, tan_phi, cohesion, True, omega is not None, hx, hy, hz,
                )  # fmt: skip
            else:
                wf = _wall_force(
                    delta, nx, ny, nz, vpx, vpy, vpz, opx, opy, opz, r, wall_eta[i], dt, kn, kt,
                    eta_t_ratio, tan_phi, cohesion, False, False, 0.0, 0.0, 0.0,
                )  # fmt: skip
            if wf[9] == 0.0:
                if wall_touch is not None:
                    wall_touch[i, wall] = 0
                continue
            touching = True
            if delta > ratio[0] * r:
                ratio[0] = delta / r
                if delta > overlap_limit * r:
                    info[I_STATUS] = STATUS_OVERLAP
                    info[I_PARTICLE] = i
            if wall_touch is not None:
                wall_touch[i, wall] = 1
            if wall_hist is not None:
                wall_hist[i, wall, 0] = wf[6]
                wall_hist[i, wall, 1] = wf[7]
                wall_hist[i, wall, 2] = wf[8]
            if ev_time is not None:
                if new:
                    c = ev_count[0]
                    if c < ev_time.size:
                        ev_time[c] = time
                        ev_index[c] = i
                        ev_wall[c] = wall
                        ev_speed[c] = max(wf[10], 0.0)  # 0: a contact first seen opening
                    ev_count[0] = c + 1
            wfx += wf[0]
            wfy += wf[1]
            wfz += wf[2]
            wtx += wf[3]
            wty += wf[4]
            wtz += wf[5]
        b = busy[i]
        rotating = False
        d2 = 0.0
        if full or b != 0 or touching:
            # force and torque hold pair contributions only: untouched unless paired
            paired = (b & 1) != 0
            fx = 0.0
            fy = 0.0
            fz = 0.0
            if paired:
                fx = force[i, 0]
                fy = force[i, 1]
                fz = force[i, 2]
                force[i, 0] = 0.0
                force[i, 1] = 0.0
                force[i, 2] = 0.0
            if external is not None:
                fx += external[i, 0]
                fy += external[i, 1]
                fz += external[i, 2]
            fx += wfx
            fy += wfy
            fz += wfz
            im = inv_mass[i]
            ax = fx * im + gx
            ay = fy * im + gy
            az = fz * im + gz
            acc_prev[i, 0] = acc[i, 0]
            acc_prev[i, 1] = acc[i, 1]
            acc_prev[i, 2] = acc[i, 2]
            acc[i, 0] = ax
            acc[i, 1] = ay
            acc[i, 2] = az
            bx = 0.0
            by = 0.0
            bz = 0.0
            if omega is not None:
                rotating = True
                ii = inv_inertia[i]
                if paired:
                    wtx += torque[i, 0]
                    wty += torque[i, 1]
                    wtz += torque[i, 2]
                    torque[i, 0] = 0.0
                    torque[i, 1] = 0.0
                    torque[i, 2] = 0.0
                bx = wtx * ii
                by = wty * ii
                bz = wtz * ii
                alpha_prev[i, 0] = alpha[i, 0]
                alpha_prev[i, 1] = alpha[i, 1]
                alpha_prev[i, 2] = alpha[i, 2]
                alpha[i, 0] = bx
                alpha[i, 1] = by
                alpha[i, 2] = bz
            if full:
                busy[i] = 2
            else:
                busy[i] = (2 if (b & 1) or touching else 0) | ((b & 2) << 1)
        else:
            if external is not None:
                ax = acc[i, 0]
                ay = acc[i, 1]
                az = acc[i, 2]
            else:
                # the stored free acceleration is 0 * inv_mass + g = g exactly
                ax = gx
                ay = gy
                az = gz
            bx = 0.0
            by = 0.0
            bz = 0.0
        if last:
            vel[i, 0] += h * ax
            vel[i, 1] += h * ay
            vel[i, 2] += h * az
            if rotating:
                omega[i, 0] += h * bx
                omega[i, 1] += h * by
                omega[i, 2] += h * bz
        else:
            # two half kicks, not one of dt: the same arithmetic as a chunk boundary, so that
            # a run split into chunks is bit for bit the same as one call
            vx = (vel[i, 0] + h * ax) + h * ax
            vy = (vel[i, 1] + h * ay) + h * ay
            vz = (vel[i, 2] + h * az) + h * az
            vel[i, 0] = vx
            vel[i, 1] = vy
            vel[i, 2] = vz
            x += dt * vx
            y += dt * vy
            z += dt * vz
            pos[i, 0] = _wrap(x, 0, lo, hi, period)
            pos[i, 1] = _wrap(y, 1, lo, hi, period)
            pos[i, 2] = _wrap(z, 2, lo, hi, period)
            ex = vx - vrx
            ey = vy - vry
            ez = vz - vrz
            d2 = ex * ex + ey * ey + ez * ez
            if not _PARALLEL:
                dev2 = max(dev2, d2)
            if rotating:
                omega[i, 0] = (omega[i, 0] + h * bx) + h * bx
                omega[i, 1] = (omega[i, 1] + h * by) + h * by
                omega[i, 2] = (omega[i, 2] + h * bz) + h * bz
        if _PARALLEL:
            devbuf[i] = d2
    if _PARALLEL:
        for i in range(n):
            dev2 = max(dev2, devbuf[i])
    return math.sqrt(dev2)


def _compiled_copy(dispatcher, name: str, constants: dict, **options):
    """The same Python function compiled again under another name (its own cache entry), with
    some of its global constants replaced (Numba freezes globals at compile time)."""
    py = dispatcher.py_func
    scope = {**py.__globals__, **constants}
    f = pytypes.FunctionType(py.__code__, scope, name, py.__defaults__, py.__closure__)
    f.__qualname__ = name
    f.__doc__ = py.__doc__
    return numba.njit(cache=True, **options)(f)


# The per-particle pass on several threads (numba.prange; no event buffer, whose counter the
# threads would share). Every particle's update is independent and the one reduction is a
# maximum, so it gives the serial pass's result bit for bit.
_particle_pass_parallel = _compiled_copy(
    _particle_pass, "_particle_pass_parallel", {"_PARALLEL": True}, parallel=True
)


@numba.njit(cache=True)
def _first_half(dt, pos, vel, acc, omega, alpha, lo, hi, period, nl):
    """Kick and drift that open a chunk (state at a whole step on entry); largest relative speed."""
    n = pos.shape[0]
    h = 0.5 * dt
    dev2 = 0.0
    for i in range(n):
        for a in range(3):
            vel[i, a] += h * acc[i, a]
            pos[i, a] = _wrap(pos[i, a] + dt * vel[i, a], a, lo, hi, period)
        ex = vel[i, 0] - nl[NL_VREF_X]
        ey = vel[i, 1] - nl[NL_VREF_Y]
        ez = vel[i, 2] - nl[NL_VREF_Z]
        dev2 = max(dev2, ex * ex + ey * ey + ez * ez)
        if omega is not None:
            for a in range(3):
                omega[i, a] += h * alpha[i, a]
    return math.sqrt(dev2)


@numba.njit(cache=True)
def reference_velocity(vel, nl):
    """Set the list's reference velocity to the mean velocity; return the largest deviation."""
    n = vel.shape[0]
    for a in range(3):
        s = 0.0
        for i in range(n):
            s += vel[i, a]
        nl[NL_VREF_X + a] = s / max(n, 1)
    dev2 = 0.0
    for i in range(n):
        ex = vel[i, 0] - nl[NL_VREF_X]
        ey = vel[i, 1] - nl[NL_VREF_Y]
        ez = vel[i, 2] - nl[NL_VREF_Z]
        dev2 = max(dev2, ex * ex + ey * ey + ez * ez)
    nl[NL_ACCUM] = 0.0
    nl[NL_DEV] = math.sqrt(dev2)
    return math.sqrt(dev2)


@numba.njit(cache=True)
def run_chunk(
    n_steps, dt, time, pos, vel, acc, acc_prev, force, radius, mass, inv_mass,
    omega, alpha, alpha_prev, torque, inv_inertia,
    gravity, external, lo, hi, period, grid_lo, grid_hi, pipe, end_walls,
    offsets, index, pair_hist, pair_touch, wall_hist, wall_touch,
    ev_time, ev_index, ev_wall, ev_speed, ev_count,
    pev_time, pev_i, pev_j, pev_speed, pev_count,
    params, nl, wall_eta, info, ratio, timers, parallel,
):  # fmt: skip
    """Advance ``n_steps`` steps from a whole-step state; return the (possibly rebuilt) list.

    ``lo``/``hi`` are the periodic bounds (``-inf``/``inf`` on axes that do not wrap, so that the
    wrap never fires there) and ``grid_lo``/``grid_hi`` the finite box of the cell grid.

    ``pair_hist``/``pair_touch`` are arrays (empty without friction); ``wall_hist`` is None in a
    frictionless scene, and that is what switches tangential forces off at compile time.

    Stops early, at a whole step, when an overlap exceeds ``params[P_OVERLAP_LIMIT]`` times the
    radius (``info[I_STATUS] = STATUS_OVERLAP``) or when the event buffer could overflow in the
    next step (``STATUS_EVENTS_FULL``); ``info[I_STEPS]`` says how many steps were done.
    """
    n = pos.shape[0]
    info[I_STATUS] = STATUS_OK
    info[I_STEPS] = 0
    if n_steps <= 0:
        return offsets, index, pair_hist, pair_touch
    busy = np.zeros(n, np.uint8)
    devbuf = np.empty(n)
    rows = pair_rows(offsets, index.size)
    radius_max = 0.0
    for i in range(n):
        radius_max = max(radius_max, radius[i])
    vref_speed = math.sqrt(nl[NL_VREF_X] ** 2 + nl[NL_VREF_Y] ** 2 + nl[NL_VREF_Z] ** 2)
    dev = _first_half(dt, pos, vel, acc, omega, alpha, lo, hi, period, nl)
    nl[NL_ACCUM] += dt * dev
    skin = nl[NL_SKIN]
    for s in range(n_steps):
        t = time + (s + 1) * dt
        margin_pair = 3.0 * dt * dev
        if timers is not None:
            c0 = cycle_counter()
        if 2.0 * nl[NL_ACCUM] + margin_pair > skin:
            new_offsets, new_index = build_neighbour_list(
                pos, radius, skin, grid_lo, grid_hi, period, index.size + n // 4 + 16
            )
            if wall_hist is not None:
                pair_hist, pair_touch = carry_history(
                    offsets, index, pair_hist, pair_touch, new_offsets, new_index
                )
            offsets = new_offsets
            index = new_index
            rows = pair_rows(offsets, index.size)
            dev = reference_velocity(vel, nl)
            vref_speed = math.sqrt(nl[NL_VREF_X] ** 2 + nl[NL_VREF_Y] ** 2 + nl[NL_VREF_Z] ** 2)
            margin_pair = 3.0 * dt * dev
            info[I_REBUILDS] += 1
        if timers is not None:
            c1 = cycle_counter()
            timers[T_NEIGHBOURS] += c1 - c0
        _pair_pass(
            dt, pos, vel, acc, acc_prev, force, radius, mass, omega, alpha, alpha_prev, torque,
            period, rows, index, wall_hist, pair_hist, pair_touch, params, margin_pair, busy,
            info, ratio, t, pev_time, pev_i, pev_j, pev_speed, pev_count,
        )  # fmt: skip
        if timers is not None:
            c2 = cycle_counter()
            timers[T_PAIRS] += c2 - c1
        last = s == n_steps - 1 or info[I_STATUS] != STATUS_OK
        if ev_time is not None:
            if ev_count[0] + 3 * n > ev_time.size:
                last = True
        if pev_time is not None:
            # room for the next step's contacts, should the list be rebuilt a little longer
            # (ImpactLog.drain refuses an overflow, advance() enlarges the buffer)
            if pev_count[0] + index.size + n // 4 + 16 > pev_time.size:
                last = True
        wall_margin = 1.5 * dt * (vref_speed + dev) + 1e-12
        if parallel is not None:
            dev = _particle_pass_parallel(
                last, s == 0, dt, t, pos, vel, acc, acc_prev, force, radius, mass, inv_mass,
                omega, alpha, alpha_prev, torque, inv_inertia,
                gravity, external, lo, hi, period, pipe, end_walls,
                wall_hist, wall_touch, None, None, None, None, None,
                params, nl, busy, wall_eta, wall_margin, info, ratio, devbuf, radius_max,
            )  # fmt: skip
        else:
            dev = _particle_pass(
                last, s == 0, dt, t, pos, vel, acc, acc_prev, force, radius, mass, inv_mass,
                omega, alpha, alpha_prev, torque, inv_inertia,
                gravity, external, lo, hi, period, pipe, end_walls,
                wall_hist, wall_touch, ev_time, ev_index, ev_wall, ev_speed, ev_count,
                params, nl, busy, wall_eta, wall_margin, info, ratio, devbuf, radius_max,
            )  # fmt: skip
        if timers is not None:
            timers[T_PARTICLES] += cycle_counter() - c2
        info[I_STEPS] = s + 1
        if last:
            if info[I_STATUS] == STATUS_OK and s != n_steps - 1:
                info[I_STATUS] = STATUS_EVENTS_FULL
            break
        nl[NL_ACCUM] += dt * dev
        if info[I_STATUS] != STATUS_OK:
            # a wall overlap found in this step's pass, after the next drift: step back to a
            # whole step (not bit-exact; the run is being stopped)
            for i in range(n):
                for a in range(3):
                    pos[i, a] = _wrap(pos[i, a] - dt * vel[i, a], a, lo, hi, period)
                    vel[i, a] -= 0.5 * dt * acc[i, a]
                if omega is not None:
                    for a in range(3):
                        omega[i, a] -= 0.5 * dt * alpha[i, a]
            break
    info[I_EVENTS] = ev_count[0] if ev_time is not None else 0
    return offsets, index, pair_hist, pair_touch


@numba.njit(cache=True)
def contact_diagnostics(
    pos, radius, period, offsets, index, pair_hist, pipe, end_walls, wall_hist, kn, kt
):  # fmt: skip
    """Pair contacts, wall contacts and elastic energy (J) of the springs at this instant."""
    n = pos.shape[0]
    n_pair = 0
    n_wall = 0
    energy = 0.0
    for i in range(n):
        for k in range(offsets[i], offsets[i + 1]):
            j = index[k]
            d2 = _image_distance2(pos, j, pos, i, period)
            delta = radius[i] + radius[j] - math.sqrt(d2)
            if delta > 0.0:
                n_pair += 1
                energy += 0.5 * kn * delta * delta
                if pair_hist is not None:
                    energy += (
                        0.5
                        * kt
                        * (pair_hist[k, 0] ** 2 + pair_hist[k, 1] ** 2 + pair_hist[k, 2] ** 2)
                    )
        r = radius[i]
        for wall in range(3):
            delta = -1.0
            if wall == WALL_PIPE and pipe is not None:
                delta = math.sqrt(pos[i, 0] ** 2 + pos[i, 1] ** 2) + r - pipe[0]
            elif wall == WALL_BOTTOM and end_walls is not None:
                delta = end_walls[0] - pos[i, 2] + r
            elif wall == WALL_TOP and end_walls is not None:
                delta = pos[i, 2] + r - end_walls[1]
            if delta > 0.0:
                n_wall += 1
                energy += 0.5 * kn * delta * delta
                if wall_hist is not None:
                    energy += (
                        0.5
                        * kt
                        * (
                            wall_hist[i, wall, 0] ** 2
                            + wall_hist[i, wall, 1] ** 2
                            + wall_hist[i, wall, 2] ** 2
                        )
                    )
    return n_pair, n_wall, energy


@numba.njit(cache=True)
def accept_without_overlap(candidates, radii, lo, hi, period, n_wanted):
    """Random sequential addition: keep candidates (in order) that overlap no kept one.

    Returns the indices of the kept candidates (at most ``n_wanted``).
    """
    m = candidates.shape[0]
    rmax = 0.0
    for i in range(m):
        rmax = max(rmax, radii[i])
    cutoff = 2.0 * rmax
    shape = np.empty(3, np.int64)
    for a in range(3):
        shape[a] = max(math.floor((hi[a] - lo[a]) / cutoff), 1)
    head = np.full(shape[0] * shape[1] * shape[2], -1, np.int64)
    nxt = np.full(m, -1, np.int64)
    kept = np.empty(n_wanted, np.int64)
    n_kept = 0
    for c in range(m):
        if n_kept == n_wanted:
            break
        cell = np.empty(3, np.int64)
        for a in range(3):
            q = math.floor((candidates[c, a] - lo[a]) / (hi[a] - lo[a]) * shape[a])
            cell[a] = min(max(q, 0), shape[a] - 1)
        ok = True
        for dz in range(-1, 2):
            for dy in range(-1, 2):
                for dx in range(-1, 2):
                    q = np.array([cell[0] + dx, cell[1] + dy, cell[2] + dz])
                    skip = False
                    for a in range(3):
                        if math.isfinite(period[a]):
                            q[a] %= shape[a]
                        elif q[a] < 0 or q[a] >= shape[a]:
                            skip = True
                    if skip or not ok:
                        continue
                    j = head[(q[2] * shape[1] + q[1]) * shape[0] + q[0]]
                    while j >= 0:
                        d2 = _image_distance2(candidates, c, candidates, j, period)
                        if d2 < (radii[c] + radii[j]) ** 2:
                            ok = False
                            break
                        j = nxt[j]
        if ok:
            h = (cell[2] * shape[1] + cell[1]) * shape[0] + cell[0]
            nxt[c] = head[h]
            head[h] = c
            kept[n_kept] = c
            n_kept += 1
    return kept[:n_kept].copy()
