"""Verlet neighbour lists built from a cell grid, O(N) per build.

A half list (each pair once, ``j > i``) holds every pair closer than ``r_i + r_j + skin``, in
compressed rows: the neighbours of ``i`` are ``index[offsets[i]:offsets[i + 1]]``. It is rebuilt
only when the particles could have moved far enough to bring an unlisted pair into contact: the
kernels add up, step by step, ``dt * max_i |v_i - v_ref|`` with ``v_ref`` the mean velocity at the
last build (any common velocity leaves pair separations unchanged, so measuring against the bulk
flow lets a pneumatic-conveying scene keep its list for many steps), and rebuild once that sum
exceeds half the skin. Tangential spring histories, stored per list entry, are carried over to
the new list for every pair that stays in it.

The grid has cells no smaller than the largest cutoff; periodic axes wrap (they need at least
three cells), others clamp, so a particle that left a non-periodic domain is still found.
"""

from __future__ import annotations

import math

import numba
import numpy as np

__all__ = ["build_neighbour_list", "carry_history", "grid_shape"]


@numba.njit(cache=True)
def grid_shape(lo, hi, period, cutoff):
    """Cells per axis (int64[3]) for cell edges of at least ``cutoff`` (m)."""
    shape = np.empty(3, np.int64)
    for a in range(3):
        n = math.floor((hi[a] - lo[a]) / cutoff)
        shape[a] = max(n, 1)
    return shape


@numba.njit(cache=True)
def _cell_coordinate(x, lo, length, n, periodic):
    c = math.floor((x - lo) / length * n)
    if periodic:
        c = c % n
    elif c < 0:
        c = 0
    elif c >= n:
        c = n - 1
    return c


@numba.njit(cache=True, inline="always")
def _wrap_cell(k, n, periodic):
    """Cell ``k`` (one beyond the grid at most) wrapped on a periodic axis, ``-1`` if outside
    the grid on another; ``k % n`` without an integer division (also for ``n < 3``)."""
    if periodic:
        if n < 2:
            return 0
        if k < 0:
            return k + n
        if k >= n:
            return k - n
        return k
    if k < 0 or k >= n:
        return -1
    return k


@numba.njit(cache=True, inline="always")
def _x_segment(k, cx, nx, periodic):
    """Cells ``[a, b]`` (along x) of segment ``k`` of the three neighbour columns of column
    ``cx``, in the order ``cx - 1, cx, cx + 1``: one segment unless a periodic axis wraps (then
    one cell each); ``b < a`` when the segment is empty."""
    if periodic and (cx == 0 or cx == nx - 1 or nx < 3):
        c = (cx + k - 1) % nx
        return c, c
    if k > 0:
        return 1, 0
    return max(cx - 1, 0), min(cx + 1, nx - 1)


@numba.njit(cache=True)
def build_neighbour_list(pos, radius, skin, lo, hi, period, capacity):
    """Half Verlet list of pairs within ``r_i + r_j + skin`` (minimum image on periodic axes).

    Returns ``(offsets int64[N+1], index int64[M])``. Each row lists its neighbours cell by cell
    (the 27 cells around, z then y then x) and, within a cell, by increasing index: the
    particles are sorted by cell once (counting sort), so that the neighbours of a row of three
    cells along x are one contiguous range.
    """
    n = pos.shape[0]
    rmax = 0.0
    for i in range(n):
        rmax = max(rmax, radius[i])
    cutoff = 2.0 * rmax + skin
    shape = grid_shape(lo, hi, period, cutoff)
    periodic = np.empty(3, np.bool_)
    length = np.empty(3)
    for a in range(3):
        periodic[a] = math.isfinite(period[a])
        length[a] = hi[a] - lo[a]
    ncells = shape[0] * shape[1] * shape[2]
    start = np.zeros(ncells + 1, np.int64)
    cx = np.empty(n, np.int64)
    cy = np.empty(n, np.int64)
    cz = np.empty(n, np.int64)
    cell = np.empty(n, np.int64)
    for i in range(n):
        cx[i] = _cell_coordinate(pos[i, 0], lo[0], length[0], shape[0], periodic[0])
        cy[i] = _cell_coordinate(pos[i, 1], lo[1], length[1], shape[1], periodic[1])
        cz[i] = _cell_coordinate(pos[i, 2], lo[2], length[2], shape[2], periodic[2])
        cell[i] = (cz[i] * shape[1] + cy[i]) * shape[0] + cx[i]
        start[cell[i] + 1] += 1
    for c in range(ncells):
        start[c + 1] += start[c]
    fill = start[:-1].copy()
    members = np.empty(n, np.int64)
    for i in range(n):
        members[fill[cell[i]]] = i
        fill[cell[i]] += 1
    half = np.empty(3)
    for a in range(3):
        half[a] = 0.5 * period[a]
    while True:
        offsets = np.empty(n + 1, np.int64)
        index = np.empty(max(capacity, 16), np.int64)
        m = 0
        overflow = False
        for i in range(n):
            offsets[i] = m
            xi = pos[i, 0]
            yi = pos[i, 1]
            zi = pos[i, 2]
            ri = radius[i]
            for dz in range(-1, 2):
                kz = _wrap_cell(cz[i] + dz, shape[2], periodic[2])
                if kz < 0:
                    continue
                for dy in range(-1, 2):
                    ky = _wrap_cell(cy[i] + dy, shape[1], periodic[1])
                    if ky < 0:
                        continue
                    row = (kz * shape[1] + ky) * shape[0]
                    for seg in range(3):
                        ka, kb = _x_segment(seg, cx[i], shape[0], periodic[0])
                        if kb < ka:
                            break
                        for q in range(start[row + ka], start[row + kb + 1]):
                            j = members[q]
                            ddx = xi - pos[j, 0]
                            ddy = yi - pos[j, 1]
                            ddz = zi - pos[j, 2]
                            if ddx > half[0]:
                                ddx -= period[0]
                            elif ddx < -half[0]:
                                ddx += period[0]
                            if ddy > half[1]:
                                ddy -= period[1]
                            elif ddy < -half[1]:
                                ddy += period[1]
                            if ddz > half[2]:
                                ddz -= period[2]
                            elif ddz < -half[2]:
                                ddz += period[2]
                            cut = ri + radius[j] + skin
                            # one rarely taken branch, not one on j > i (taken half the time,
                            # at random) and then another
                            if (j > i) & (ddx * ddx + ddy * ddy + ddz * ddz < cut * cut):
                                if m < index.size:
                                    index[m] = j
                                else:
                                    overflow = True
                                m += 1
        offsets[n] = m
        if not overflow:
            return offsets, index[:m].copy()
        capacity = 2 * m


@numba.njit(cache=True)
def carry_history(old_offsets, old_index, old_hist, old_touch, offsets, index):
    """Tangential histories (M,3) and touch flags (M,) of the new list, copied from the old one."""
    m = index.size
    hist = np.zeros((m, 3))
    touch = np.zeros(m, np.uint8)
    n = offsets.size - 1
    for i in range(n):
        for k in range(offsets[i], offsets[i + 1]):
            j = index[k]
            for q in range(old_offsets[i], old_offsets[i + 1]):
                if old_index[q] == j:
                    if old_touch[q]:
                        touch[k] = 1
                        hist[k, 0] = old_hist[q, 0]
                        hist[k, 1] = old_hist[q, 1]
                        hist[k, 2] = old_hist[q, 2]
                    break
    return hist, touch
