"""Numba loops of the DEM engine (Eqs. 4-9); no Python runs inside a chunk of steps.

Time integration: velocity Verlet, kick-drift-kick,

    v_{n+1/2} = v_n + dt/2 a_n,   x_{n+1} = x_n + dt v_{n+1/2},
    a_{n+1} = a(x_{n+1}, v*_{n+1}),   v_{n+1} = v_{n+1/2} + dt/2 a_{n+1},

(the same for the angular velocity, Eq. 5) with the velocity-dependent forces (dashpots, Eqs. 8-9,
and the tangential spring increment) evaluated at the second-order Adams-Bashforth prediction of
the step-point velocity ``v*_{n+1} = v_{n+1/2} + dt/2 (2 a_n - a_{n-1})`` (:func:`_predict`), and
contact onset and separation resolved inside the step
(:func:`attrition.dem.contact.window_overlap`). The scheme is second order in ``dt``, through
contacts with damping included (``tests/dem/test_integrator_order.py``); for conservative forces,
away from the steps where a contact begins or ends, it is plain velocity Verlet.

Eq. 9's contact kinematics (the slip velocity of the contact points, rotation included:
:func:`_slip_velocity`) and the tangential spring (projected into the tangent plane, advanced,
capped by Coulomb's rule: :func:`_tangential_spring`) are written once, for walls and pairs alike.

Numba's on-disk cache keys each function on its own source file only: after editing
``contact.py``, ``hertz.py`` or ``neighbours.py``, whose functions are compiled into these
kernels, delete ``src/attrition/dem/__pycache__`` (a fresh checkout, as in CI, has no cache).

Contact laws: the paper's linear springs, or the Hertz-Mindlin law of :mod:`attrition.dem.hertz`
where the ``hertz`` argument (its moduli and damping factors) is given; ``hertz=None``, the
linear law, compiles the Hertz code out, so that the linear kernels are those of before it.

Layout: flat arrays, one per quantity (vectors as ``(N, 3)``), grouped into named tuples
(:class:`Particles`, :class:`Rotation`, :class:`Domain`, :class:`WallImpacts`,
:class:`PairImpacts`). The two passes index the ``(N, 3)`` arrays through flat views
(:func:`_flat`, entry ``3 i + k``): one offset shared by all of them instead of one pointer per
array, which the compiler otherwise keeps on the stack and advances every iteration. A step is
two passes: the pair pass over the Verlet list, then one fused per-particle pass that adds the
wall contacts, the external force and gravity, finishes the step's kick and, except on a chunk's
last step, does the next step's kick and drift, periodic wrap and neighbour-list bookkeeping.
Chunks of many steps run inside one compiled call (:func:`run_chunk`); the neighbour list is
rebuilt inside it.

Specialisation: everything a scene does not have is passed as ``None`` (no :class:`Rotation` for
a frictionless scene, no pipe, no end walls, no external force, no impact buffers, no timers).
Numba compiles one version per combination and removes the ``arg is None`` branches at compile
time, so no switch is tested per particle per step. That pruning works on arguments only, not on
a ``None`` member of a tuple (whose other branch would not even type): so a group is either whole
or ``None``, and what may be absent on its own (pipe, end walls, wall contact flags) is an
argument of its own. Numba drops a branch before typing only where the argument is None; where
it is present, the ``else`` of an ``arg is not None`` test is still typed and lowered (LLVM
removes it later), which costs compile time: keep such ``else`` branches small (one wall-force
call serves the frictional and the frictionless pass).

Free flight is cheap: a particle with no contact in this step or the two before skips the force
and acceleration bookkeeping (its acceleration is the stored free one), which leaves only the
kick, drift, wrap and list bound; that is most particles in a dilute flow.

Threads: ``_particle_pass_parallel`` is the same per-particle pass under ``numba.prange`` (bit
for bit the serial result); the pair pass and list builds stay serial (the pair pass writes both
particles of a pair).

This module is longer than the package's 450-line guide: the two passes and the chunk loop are
one compiled unit whose free-flight shortcut and fused wall/kick/drift loop rely on each other's
array conventions, and splitting them across modules would also split Numba's per-file cache
(see above) so that an edit in one file would silently reuse stale code compiled from another.
"""

from __future__ import annotations

import math
import types as pytypes
from typing import NamedTuple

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
from attrition.dem.hertz import hertz_forces, hertz_window
from attrition.dem.neighbours import build_neighbour_list, carry_history


class Particles(NamedTuple):
    """Per-particle arrays every kernel needs (SI units; ``(N, 3)`` vectors, ``(N,)`` scalars)."""

    position: np.ndarray  #: m
    velocity: np.ndarray  #: m/s
    acceleration: np.ndarray  #: m/s^2, this step's
    acceleration_prev: np.ndarray  #: m/s^2, the previous step's (for the AB2 prediction)
    force: np.ndarray  #: N, pair forces accumulated by the pair pass (zeroed after use)
    radius: np.ndarray  #: m
    mass: np.ndarray  #: kg
    inv_mass: np.ndarray  #: 1/kg
    wall_eta: np.ndarray  #: kg/s, normal dashpot of each particle against a wall (Eq. 8)


class Rotation(NamedTuple):
    """Rotation (Eq. 5) and the wall springs of Eqs. 7 and 9: present (not None) exactly when the
    scene has tangential forces (friction or cohesion)."""

    angular_velocity: np.ndarray  #: rad/s, (N, 3)
    angular_acceleration: np.ndarray  #: rad/s^2, (N, 3)
    angular_acceleration_prev: np.ndarray  #: rad/s^2, (N, 3)
    torque: np.ndarray  #: N m, pair torques accumulated by the pair pass (zeroed after use)
    inv_inertia: np.ndarray  #: 1/(kg m^2), (N,)
    wall_history: np.ndarray  #: m, tangential spring of each particle at each wall, (N, 3, 3)


class Domain(NamedTuple):
    """Gravity and the periodic box (arrays of 3)."""

    gravity: np.ndarray  #: m/s^2
    lo: np.ndarray  #: m, periodic bounds (``-inf`` on axes that do not wrap)
    hi: np.ndarray  #: m, periodic bounds (``inf`` on axes that do not wrap)
    period: np.ndarray  #: m, ``inf`` on axes that do not wrap
    grid_lo: np.ndarray  #: m, finite box of the cell grid
    grid_hi: np.ndarray  #: m


class WallImpacts(NamedTuple):
    """Buffers of particle-wall impacts (one entry per new contact), and their count (1,)."""

    time: np.ndarray  #: s
    particle: np.ndarray  #: int64
    wall: np.ndarray  #: int8, WALL_PIPE, WALL_BOTTOM or WALL_TOP
    speed: np.ndarray  #: m/s, normal approach speed at first contact
    count: np.ndarray  #: int64 (1,)


class PairImpacts(NamedTuple):
    """Buffers of particle-particle impacts (one entry per new pair contact), and their count."""

    time: np.ndarray  #: s
    particle: np.ndarray  #: int64, the pair's first particle (the list's row)
    partner: np.ndarray  #: int64
    speed: np.ndarray  #: m/s, normal approach speed at first contact
    count: np.ndarray  #: int64 (1,)


# params layout
P_KN, P_KT, P_TAN_PHI, P_COHESION, P_BETA_PP, P_BETA_PW, P_ETA_T_RATIO, P_OVERLAP_LIMIT = range(8)
N_PARAMS = 8
# the contact choices of attrition.dem.contact (float64 array, 1.0: the value other than the
# paper's), passed as `contact`; None for the paper's law, which compiles the choices out
C_COULOMB_TOTAL, C_SPRING_ONLY, C_HALF_OVERLAP_LEVER, C_HALF_STEP_VELOCITY, C_STEP_ONSET = range(5)
N_CONTACT = 5
# the Hertz-Mindlin law (attrition.dem.hertz; float64 array), passed as `hertz`; None for the
# linear springs, which compiles the Hertz code out: E* and G* (Pa) and the damping factor of
# pair and wall contacts
H_E_PP, H_G_PP, H_BETA_PP, H_E_PW, H_G_PW, H_BETA_PW = range(6)
N_HERTZ = 6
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
def _predict(v, a, a_prev, q, h):
    """Second-order Adams-Bashforth prediction of a particle's step-point velocity (or angular
    velocity), ``v + h (2 a - a_prev)`` with ``h = dt/2``, from flat views of ``(N, 3)`` arrays
    (:func:`_flat`) at the particle's first entry ``q = 3 i``; a float triple."""
    return (
        v[q] + h * (2.0 * a[q] - a_prev[q]),
        v[q + 1] + h * (2.0 * a[q + 1] - a_prev[q + 1]),
        v[q + 2] + h * (2.0 * a[q + 2] - a_prev[q + 2]),
    )


@numba.njit(cache=True, inline="always")
def _flat(a):
    """A flat view of a C-contiguous array: the hot loops index ``(N, 3)`` arrays as ``3 i + k``,
    one shared offset for all of them, where 2-D indexing makes the compiler keep (and spill)
    one pointer per array."""
    return a.reshape(a.size)


@numba.njit(cache=True, inline="always")
def _cross(ax, ay, az, bx, by, bz):
    """``a x b`` as a float triple."""
    return ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx


@numba.njit(cache=True, inline="always")
def _slip_velocity(vx, vy, vz, scale, wx, wy, wz, nx, ny, nz):
    """Eq. 9's kinematics: the relative velocity of the contact points, ``v + scale (w x n)``
    (``v`` the relative velocity of the centres, ``scale w`` their radius-weighted spin, ``n``
    the unit normal), less its normal part: the tangential slip velocity (m/s), a float triple.
    A wall contact passes ``scale = r`` and the particle's ``w``; a pair ``scale = 1`` and
    ``r_i w_i + r_j w_j``."""
    sx, sy, sz = _cross(wx, wy, wz, nx, ny, nz)
    cx = vx + scale * sx
    cy = vy + scale * sy
    cz = vz + scale * sz
    cn = cx * nx + cy * ny + cz * nz
    return cx - cn * nx, cy - cn * ny, cz - cn * nz


@numba.njit(cache=True, inline="always")
def _tangential_spring(
    hx, hy, hz, nx, ny, nz, vt, w, dt, coulomb_normal, kt, eta_t, tan_phi, cohesion, spring_only
):  # fmt: skip
    """Eqs. 7 and 9 for one contact: the stored spring ``h`` (m) projected into the tangent plane
    of normal ``n``, advanced by the slip ``vt dt w`` (``w`` the in-contact fraction of the step)
    and capped by Coulomb's rule (:func:`~attrition.dem.contact.tangential_force`, with
    ``coulomb_normal`` the normal force of the bound, N: ``k_n delta_eff`` in the paper's law).
    Returns ``(f_t, xi_new)``: the tangential force on the particle (N) and the spring to store
    (m), float triples."""
    hn = hx * nx + hy * ny + hz * nz
    xi = (
        hx - hn * nx + vt[0] * dt * w,
        hy - hn * ny + vt[1] * dt * w,
        hz - hn * nz + vt[2] * dt * w,
    )
    ft, xi_new, _ = tangential_force(
        xi, vt, w, coulomb_normal, kt, eta_t, tan_phi, cohesion, spring_only
    )
    return ft, xi_new


@numba.njit(cache=True, inline="always")
def _wall_force(
    delta, nx, ny, nz, vpx, vpy, vpz, opx, opy, opz, r, eta_n, dt, window, kn, kt, eta_t_ratio,
    tan_phi, cohesion, friction, hx, hy, hz, coulomb_total, spring_only, half_overlap_lever,
    hertz_on, hertz_wall,
):  # fmt: skip
    """Force and torque of a wall on a particle (scalars in, scalars out; no arrays, so that the
    inlined code carries no reference counting). ``n`` points from the particle to the wall,
    ``op`` is the predicted angular velocity and ``h`` the tangential spring (both used if
    ``friction``, which brings rotation with it). ``window`` is the kick window of the onset
    (``dt``, or 0 for ``dem.contact.contact_onset = step``); the last three flags are the other
    contact choices (:mod:`attrition.dem.contact`). ``hertz_on`` (a constant of the
    specialisation) switches to the Hertz-Mindlin law (:mod:`attrition.dem.hertz`) of a particle
    against a wall of its own material, ``hertz_wall = (m, E*, G*, beta)``; then
    ``kn``, ``kt``, ``eta_n`` and ``eta_t_ratio`` are not used. Returns ``(fx, fy, fz, tx, ty,
    tz, hx, hy, hz, w, rate)``; ``w = 0`` means no contact."""
    rate = vpx * nx + vpy * ny + vpz * nz
    if hertz_on:
        de, w, m32, m14 = hertz_window(delta, rate, window)
    else:
        de, w = window_overlap(delta, rate, window)
        m32 = 0.0
        m14 = 0.0
    if w == 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, rate
    if hertz_on:
        m, e_star, g_star, beta_h = hertz_wall
        fn, elastic, kt, eta_t = hertz_forces(de, w, m32, m14, rate, r, m, e_star, g_star, beta_h)
    else:
        fn = normal_force(de, w, rate, kn, eta_n)
        elastic = kn * de
        eta_t = eta_t_ratio * eta_n
    fx = -fn * nx
    fy = -fn * ny
    fz = -fn * nz
    tx = 0.0
    ty = 0.0
    tz = 0.0
    if friction:
        arm = r
        if half_overlap_lever:
            arm = r - 0.5 * delta
        # contact-point velocity v + omega x (r n)
        vt = _slip_velocity(vpx, vpy, vpz, arm, opx, opy, opz, nx, ny, nz)
        cn = elastic
        if coulomb_total:
            cn = fn
        ft, xi_new = _tangential_spring(
            hx, hy, hz, nx, ny, nz, vt, w, dt, cn, kt, eta_t, tan_phi, cohesion, spring_only,
        )  # fmt: skip
        hx = xi_new[0]
        hy = xi_new[1]
        hz = xi_new[2]
        fx += ft[0]
        fy += ft[1]
        fz += ft[2]
        tx, ty, tz = _cross(nx, ny, nz, ft[0], ft[1], ft[2])
        tx = arm * tx
        ty = arm * ty
        tz = arm * tz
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
    dt, particles, rotation, period, rows, index, pair_hist, pair_touch, params, margin, busy,
    info, ratio, time, pair_impacts, contact, hertz,
):  # fmt: skip
    """Eqs. 6-9 for every listed pair, accumulated into ``particles.force`` (and
    ``rotation.torque``); marks both particles of a touching pair in ``busy`` (bit 0).
    ``rotation`` is None in a frictionless scene (then ``pair_hist`` and ``pair_touch`` are not
    touched).

    ``pair_impacts`` (None unless pair impacts are logged, which needs friction: the contact flag
    ``pair_touch`` says when a contact is new) receives one entry per new pair contact at its
    first step: time ``time`` (s), the two particles, and the normal approach speed (m/s).
    ``contact`` (None: the paper's law) holds the contact choices (``C_*`` flags), ``hertz``
    (None: the linear springs) the Hertz-Mindlin law's moduli (``H_*``).

    One flat loop over the list's entries (``rows[k]``, ``index[k]``), in row order: no branch
    on empty rows, which with 10^5 particles the branch predictor could not learn."""
    pos = _flat(particles.position)
    force = _flat(particles.force)
    radius = particles.radius
    mass = particles.mass
    vel = _flat(particles.velocity)
    acc = _flat(particles.acceleration)
    acc_prev = _flat(particles.acceleration_prev)
    if rotation is not None:
        omega = _flat(rotation.angular_velocity)
        alpha = _flat(rotation.angular_acceleration)
        alpha_prev = _flat(rotation.angular_acceleration_prev)
        torque = _flat(rotation.torque)
    kn = params[P_KN]
    beta = params[P_BETA_PP]
    limit = params[P_OVERLAP_LIMIT]
    h = 0.5 * dt
    # the contact choices: constants of the paper's law unless ``contact`` is given; the
    # prediction's half step (0: the half-step velocity) and the onset's window (0: none)
    coulomb_total = False
    spring_only = False
    half_overlap_lever = False
    window = dt
    if contact is not None:
        coulomb_total = contact[C_COULOMB_TOTAL] != 0.0
        spring_only = contact[C_SPRING_ONLY] != 0.0
        half_overlap_lever = contact[C_HALF_OVERLAP_LEVER] != 0.0
        if contact[C_HALF_STEP_VELOCITY] != 0.0:
            h = 0.0
        if contact[C_STEP_ONSET] != 0.0:
            window = 0.0
    hx_ = 0.5 * period[0]
    hy_ = 0.5 * period[1]
    hz_ = 0.5 * period[2]
    for k in range(index.size):
        i = rows[k]
        xi = pos[3 * i]
        yi = pos[3 * i + 1]
        zi = pos[3 * i + 2]
        ri = radius[i]
        j = index[k]
        dx = pos[3 * j] - xi
        dy = pos[3 * j + 1] - yi
        dz = pos[3 * j + 2] - zi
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
            if rotation is not None:
                if pair_touch[k]:
                    pair_touch[k] = 0
            continue
        dist = math.sqrt(r2)
        nx = dx / dist
        ny = dy / dist
        nz = dz / dist
        delta = ri + rj - dist
        vix, viy, viz = _predict(vel, acc, acc_prev, 3 * i, h)
        vjx, vjy, vjz = _predict(vel, acc, acc_prev, 3 * j, h)
        rvx = vix - vjx
        rvy = viy - vjy
        rvz = viz - vjz
        rate = rvx * nx + rvy * ny + rvz * nz
        if hertz is not None:
            de, w, m32, m14 = hertz_window(delta, rate, window)
        else:
            de, w = window_overlap(delta, rate, window)
        if w == 0.0:
            if rotation is not None:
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
        if hertz is not None:
            fn, elastic, kt, eta_t = hertz_forces(
                de, w, m32, m14, rate, ri * rj / (ri + rj), mi * mj / (mi + mj),
                hertz[H_E_PP], hertz[H_G_PP], hertz[H_BETA_PP],
            )  # fmt: skip
        else:
            eta_n = damping_coefficient(beta, mi * mj / (mi + mj), kn)
            fn = normal_force(de, w, rate, kn, eta_n)
        fx = -fn * nx
        fy = -fn * ny
        fz = -fn * nz
        if rotation is not None:
            if pair_touch[k] == 0:
                pair_touch[k] = 1
                pair_hist[k, 0] = 0.0
                pair_hist[k, 1] = 0.0
                pair_hist[k, 2] = 0.0
                if pair_impacts is not None:
                    c = pair_impacts.count[0]
                    if c < pair_impacts.time.size:
                        pair_impacts.time[c] = time
                        pair_impacts.particle[c] = i
                        pair_impacts.partner[c] = j
                        # a contact first seen already opening (say, across a list rebuild)
                        # is logged with approach speed 0
                        pair_impacts.speed[c] = max(rate, 0.0)
                    pair_impacts.count[0] = c + 1
            oix, oiy, oiz = _predict(omega, alpha, alpha_prev, 3 * i, h)
            ojx, ojy, ojz = _predict(omega, alpha, alpha_prev, 3 * j, h)
            ai = ri
            aj = rj
            if half_overlap_lever:
                ai = ri - 0.5 * delta
                aj = rj - 0.5 * delta
            # v_c,i - v_c,j = v_i - v_j + (r_i w_i + r_j w_j) x n  (Eq. 9's rotation term)
            vt = _slip_velocity(
                rvx, rvy, rvz, 1.0, ai * oix + aj * ojx, ai * oiy + aj * ojy,
                ai * oiz + aj * ojz, nx, ny, nz,
            )  # fmt: skip
            if hertz is not None:
                cn = elastic
            else:
                cn = kn * de
                kt = params[P_KT]
                eta_t = params[P_ETA_T_RATIO] * eta_n
            if coulomb_total:
                cn = fn
            ft, xi_new = _tangential_spring(
                pair_hist[k, 0], pair_hist[k, 1], pair_hist[k, 2], nx, ny, nz, vt, w, dt,
                cn, kt, eta_t, params[P_TAN_PHI], params[P_COHESION], spring_only,
            )  # fmt: skip
            pair_hist[k, 0] = xi_new[0]
            pair_hist[k, 1] = xi_new[1]
            pair_hist[k, 2] = xi_new[2]
            fx += ft[0]
            fy += ft[1]
            fz += ft[2]
            cx, cy, cz = _cross(nx, ny, nz, ft[0], ft[1], ft[2])
            torque[3 * i] += ai * cx
            torque[3 * i + 1] += ai * cy
            torque[3 * i + 2] += ai * cz
            torque[3 * j] += aj * cx
            torque[3 * j + 1] += aj * cy
            torque[3 * j + 2] += aj * cz
        busy[i] |= 1
        busy[j] |= 1
        force[3 * i] += fx
        force[3 * i + 1] += fy
        force[3 * i + 2] += fz
        force[3 * j] -= fx
        force[3 * j + 1] -= fy
        force[3 * j + 2] -= fz


@numba.njit(cache=True)
def _particle_pass(
    last, full, dt, time, particles, rotation, domain, external, pipe, end_walls, wall_touch,
    wall_impacts, params, nl, busy, wall_margin, info, ratio, devbuf, radius_max, contact,
    hertz,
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

    ``rotation`` (None without friction) brings the wall springs and the angular update;
    ``wall_touch`` (None unless friction or impacts) flags each particle's wall contacts;
    ``wall_impacts`` (None unless logged) receives one entry per new wall contact;
    ``contact`` (None: the paper's law) holds the contact choices (``C_*`` flags), ``hertz``
    (None: the linear springs) the Hertz-Mindlin law's moduli (``H_*``).
    """
    pos = _flat(particles.position)
    vel = _flat(particles.velocity)
    acc = _flat(particles.acceleration)
    acc_prev = _flat(particles.acceleration_prev)
    force = _flat(particles.force)
    radius = particles.radius
    inv_mass = particles.inv_mass
    wall_eta = particles.wall_eta
    gravity = domain.gravity
    lo = domain.lo
    hi = domain.hi
    period = domain.period
    if rotation is not None:
        # unpacked outside the loop: under numba.prange, writes into arrays reached through a
        # tuple inside the loop body are lost (Numba 0.6x parfor lowering)
        omega = _flat(rotation.angular_velocity)
        alpha = _flat(rotation.angular_acceleration)
        alpha_prev = _flat(rotation.angular_acceleration_prev)
        torque = _flat(rotation.torque)
        inv_inertia = rotation.inv_inertia
        wall_hist = _flat(rotation.wall_history)
    if wall_touch is not None:
        touch = _flat(wall_touch)
    if external is not None:
        ext = _flat(external)
    n = particles.position.shape[0]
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
    # the contact choices, as in _pair_pass; hp is the wall forces' prediction half step
    coulomb_total = False
    spring_only = False
    half_overlap_lever = False
    hp = h
    window = dt
    if contact is not None:
        coulomb_total = contact[C_COULOMB_TOTAL] != 0.0
        spring_only = contact[C_SPRING_ONLY] != 0.0
        half_overlap_lever = contact[C_HALF_OVERLAP_LEVER] != 0.0
        if contact[C_HALF_STEP_VELOCITY] != 0.0:
            hp = 0.0
        if contact[C_STEP_ONSET] != 0.0:
            window = 0.0
    hertz_on = False
    e_star = 0.0
    g_star = 0.0
    beta_h = 0.0
    if hertz is not None:
        hertz_on = True
        e_star = hertz[H_E_PW]
        g_star = hertz[H_G_PW]
        beta_h = hertz[H_BETA_PW]
        mass = particles.mass
    dev2 = 0.0
    inner_free = -1.0
    if pipe is not None:
        inner_free = pipe[0] - radius_max - wall_margin
    for i in numba.prange(n):
        q = 3 * i
        x = pos[q]
        y = pos[q + 1]
        z = pos[q + 2]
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
                        if touch[q + wall]:
                            touch[q + wall] = 0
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
                        if touch[q + wall]:
                            touch[q + wall] = 0
                    continue
                r = radius[i]
                delta = reach - radius_max + r
            vpx, vpy, vpz = _predict(vel, acc, acc_prev, q, hp)
            new = True
            if wall_touch is not None:
                new = touch[q + wall] == 0
            # one call, no `else`: Numba drops the branches of an `arg is None` test at compile
            # time only when arg is None, so a frictionless twin would be compiled alongside
            opx = 0.0
            opy = 0.0
            opz = 0.0
            hx = 0.0
            hy = 0.0
            hz = 0.0
            if rotation is not None:
                opx, opy, opz = _predict(omega, alpha, alpha_prev, q, hp)
                if not new:
                    hx = wall_hist[9 * i + 3 * wall + 0]
                    hy = wall_hist[9 * i + 3 * wall + 1]
                    hz = wall_hist[9 * i + 3 * wall + 2]
            m = 0.0
            if hertz is not None:
                m = mass[i]
            wf = _wall_force(
                delta, nx, ny, nz, vpx, vpy, vpz, opx, opy, opz, r, wall_eta[i], dt, window, kn,
                kt, eta_t_ratio, tan_phi, cohesion, rotation is not None, hx, hy, hz,
                coulomb_total, spring_only, half_overlap_lever, hertz_on,
                (m, e_star, g_star, beta_h),
            )  # fmt: skip
            if wf[9] == 0.0:
                if wall_touch is not None:
                    touch[q + wall] = 0
                continue
            touching = True
            if delta > ratio[0] * r:
                ratio[0] = delta / r
                if delta > overlap_limit * r:
                    info[I_STATUS] = STATUS_OVERLAP
                    info[I_PARTICLE] = i
            if wall_touch is not None:
                touch[q + wall] = 1
            if rotation is not None:
                wall_hist[9 * i + 3 * wall + 0] = wf[6]
                wall_hist[9 * i + 3 * wall + 1] = wf[7]
                wall_hist[9 * i + 3 * wall + 2] = wf[8]
            if wall_impacts is not None:
                if new:
                    c = wall_impacts.count[0]
                    if c < wall_impacts.time.size:
                        wall_impacts.time[c] = time
                        wall_impacts.particle[c] = i
                        wall_impacts.wall[c] = wall
                        # 0: a contact first seen opening
                        wall_impacts.speed[c] = max(wf[10], 0.0)
                    wall_impacts.count[0] = c + 1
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
                fx = force[q]
                fy = force[q + 1]
                fz = force[q + 2]
                force[q] = 0.0
                force[q + 1] = 0.0
                force[q + 2] = 0.0
            if external is not None:
                fx += ext[q]
                fy += ext[q + 1]
                fz += ext[q + 2]
            fx += wfx
            fy += wfy
            fz += wfz
            im = inv_mass[i]
            ax = fx * im + gx
            ay = fy * im + gy
            az = fz * im + gz
            acc_prev[q] = acc[q]
            acc_prev[q + 1] = acc[q + 1]
            acc_prev[q + 2] = acc[q + 2]
            acc[q] = ax
            acc[q + 1] = ay
            acc[q + 2] = az
            bx = 0.0
            by = 0.0
            bz = 0.0
            if rotation is not None:
                rotating = True
                ii = inv_inertia[i]
                if paired:
                    wtx += torque[q]
                    wty += torque[q + 1]
                    wtz += torque[q + 2]
                    torque[q] = 0.0
                    torque[q + 1] = 0.0
                    torque[q + 2] = 0.0
                bx = wtx * ii
                by = wty * ii
                bz = wtz * ii
                alpha_prev[q] = alpha[q]
                alpha_prev[q + 1] = alpha[q + 1]
                alpha_prev[q + 2] = alpha[q + 2]
                alpha[q] = bx
                alpha[q + 1] = by
                alpha[q + 2] = bz
            if full:
                busy[i] = 2
            else:
                busy[i] = (2 if (b & 1) or touching else 0) | ((b & 2) << 1)
        else:
            if external is not None:
                ax = acc[q]
                ay = acc[q + 1]
                az = acc[q + 2]
            else:
                # the stored free acceleration is 0 * inv_mass + g = g exactly
                ax = gx
                ay = gy
                az = gz
            bx = 0.0
            by = 0.0
            bz = 0.0
        if last:
            vel[q] += h * ax
            vel[q + 1] += h * ay
            vel[q + 2] += h * az
            if rotating:
                omega[q] += h * bx
                omega[q + 1] += h * by
                omega[q + 2] += h * bz
        else:
            # two half kicks, not one of dt: the same arithmetic as a chunk boundary, so that
            # a run split into chunks is bit for bit the same as one call
            vx = (vel[q] + h * ax) + h * ax
            vy = (vel[q + 1] + h * ay) + h * ay
            vz = (vel[q + 2] + h * az) + h * az
            vel[q] = vx
            vel[q + 1] = vy
            vel[q + 2] = vz
            x += dt * vx
            y += dt * vy
            z += dt * vz
            pos[q] = _wrap(x, 0, lo, hi, period)
            pos[q + 1] = _wrap(y, 1, lo, hi, period)
            pos[q + 2] = _wrap(z, 2, lo, hi, period)
            ex = vx - vrx
            ey = vy - vry
            ez = vz - vrz
            d2 = ex * ex + ey * ey + ez * ez
            if not _PARALLEL:
                dev2 = max(dev2, d2)
            if rotating:
                omega[q] = (omega[q] + h * bx) + h * bx
                omega[q + 1] = (omega[q + 1] + h * by) + h * by
                omega[q + 2] = (omega[q + 2] + h * bz) + h * bz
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
def _first_half(dt, particles, rotation, domain, nl):
    """Kick and drift that open a chunk (state at a whole step on entry); largest relative speed."""
    pos = particles.position
    vel = particles.velocity
    acc = particles.acceleration
    lo = domain.lo
    hi = domain.hi
    period = domain.period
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
        if rotation is not None:
            for a in range(3):
                rotation.angular_velocity[i, a] += h * rotation.angular_acceleration[i, a]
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
    n_steps, dt, time, particles, rotation, domain, external, pipe, end_walls, wall_touch,
    offsets, index, pair_hist, pair_touch, wall_impacts, pair_impacts, params, nl, info, ratio,
    timers, parallel, contact=None, hertz=None,
):  # fmt: skip
    """Advance ``n_steps`` steps from a whole-step state; return the (possibly rebuilt) list.

    ``domain.lo``/``hi`` are the periodic bounds (``-inf``/``inf`` on axes that do not wrap, so
    that the wrap never fires there) and ``domain.grid_lo``/``grid_hi`` the finite box of the
    cell grid. ``pipe`` (its radius, m, shape (1,)) and ``end_walls`` (z of the bottom and top
    walls, m, ``-inf``/``inf`` where absent) are None where the scene has none; ``external`` is
    the external force (N, (N, 3)) or None.

    ``pair_hist``/``pair_touch`` are arrays (empty without friction); ``rotation`` is None in a
    frictionless scene, and that is what switches tangential forces off at compile time.
    ``wall_impacts``/``pair_impacts`` (None unless logged) receive the impacts; ``timers``
    (uint64, ``N_TIMERS``) compiles cycle counters in; ``parallel`` (not None) runs the
    per-particle pass on Numba's threads (then ``wall_impacts`` must be None). ``contact``
    (float64, ``N_CONTACT``) holds the contact law's choices; None, the paper's law, compiles
    them out. ``hertz`` (float64, ``N_HERTZ``) switches the linear springs to the Hertz-Mindlin
    law (:mod:`attrition.dem.hertz`); None, the linear springs, compiles it out.

    Stops early, at a whole step, when an overlap exceeds ``params[P_OVERLAP_LIMIT]`` times the
    radius (``info[I_STATUS] = STATUS_OVERLAP``) or when the event buffer could overflow in the
    next step (``STATUS_EVENTS_FULL``); ``info[I_STEPS]`` says how many steps were done.
    """
    pos = particles.position
    vel = particles.velocity
    acc = particles.acceleration
    radius = particles.radius
    lo = domain.lo
    hi = domain.hi
    period = domain.period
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
    dev = _first_half(dt, particles, rotation, domain, nl)
    nl[NL_ACCUM] += dt * dev
    skin = nl[NL_SKIN]
    for s in range(n_steps):
        t = time + (s + 1) * dt
        margin_pair = 3.0 * dt * dev
        if timers is not None:
            c0 = cycle_counter()
        if 2.0 * nl[NL_ACCUM] + margin_pair > skin:
            new_offsets, new_index = build_neighbour_list(
                pos, radius, skin, domain.grid_lo, domain.grid_hi, period, index.size + n // 4 + 16
            )
            if rotation is not None:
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
            dt, particles, rotation, period, rows, index, pair_hist, pair_touch, params,
            margin_pair, busy, info, ratio, t, pair_impacts, contact, hertz,
        )  # fmt: skip
        if timers is not None:
            c2 = cycle_counter()
            timers[T_PAIRS] += c2 - c1
        last = s == n_steps - 1 or info[I_STATUS] != STATUS_OK
        if wall_impacts is not None:
            if wall_impacts.count[0] + 3 * n > wall_impacts.time.size:
                last = True
        if pair_impacts is not None:
            # room for the next step's contacts, should the list be rebuilt a little longer
            # (ImpactLog.drain refuses an overflow, advance() enlarges the buffer)
            if pair_impacts.count[0] + index.size + n // 4 + 16 > pair_impacts.time.size:
                last = True
        wall_margin = 1.5 * dt * (vref_speed + dev) + 1e-12
        if parallel is not None:
            dev = _particle_pass_parallel(
                last, s == 0, dt, t, particles, rotation, domain, external, pipe, end_walls,
                wall_touch, None, params, nl, busy, wall_margin, info, ratio, devbuf, radius_max,
                contact, hertz,
            )  # fmt: skip
        else:
            dev = _particle_pass(
                last, s == 0, dt, t, particles, rotation, domain, external, pipe, end_walls,
                wall_touch, wall_impacts, params, nl, busy, wall_margin, info, ratio, devbuf,
                radius_max, contact, hertz,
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
                if rotation is not None:
                    for a in range(3):
                        rotation.angular_velocity[i, a] -= (
                            0.5 * dt * rotation.angular_acceleration[i, a]
                        )
            break
    info[I_EVENTS] = wall_impacts.count[0] if wall_impacts is not None else 0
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
