"""The six HFO features as numba kernels: the one implementation of their formulas.

The features, their ranges and the platform's choices are documented in
:mod:`hfo_sim.features` (and docs/hfo.md, "The six features"); that module's
``hfo_features``, ``goal_opening_angle`` and ``hfo_features_batch`` and
``HFOGame.observation`` all call the kernels here. Positions in metres, angles in
radians; every feature is in [-1, 1].
"""

from __future__ import annotations

import math

import numpy as np

from hfo_sim.constants import GOAL_HALF_WIDTH, MAX_R, OPPONENT_BLOCK_HALF_WIDTH, PITCH_HALF_LENGTH
from hfo_sim.engine.jit import alloc_kernel, kernel

__all__ = ["features_into", "features_table", "opening_angle"]

_PI = math.pi
_TWO_PI = 2.0 * math.pi
_GX = PITCH_HALF_LENGTH
_GW = GOAL_HALF_WIDTH
_H = OPPONENT_BLOCK_HALF_WIDTH
_INV_MAX_R2 = 2.0 / MAX_R
_INV_PI = 1.0 / math.pi
_INV_PI2 = 2.0 / math.pi


@kernel
def _wrap(a):
    """Angle a (radians) wrapped into [-pi, pi)."""
    return (a + _PI) % _TWO_PI - _PI


@kernel
def _opening(x, y, ox, oy, gaps, spare):
    """Widest free angle (radians, [0, pi]) of the goal mouth seen from (x, y).

    ox, oy: the m opponents' coordinates (m); gaps, spare: scratch of shape (m + 1, 2)
    (each opponent splits at most one free interval in two).
    """
    dx = _GX - x
    if dx == 0.0 and -_GW < y < _GW:
        ref = 0.0                      # on the mouth: face into the goal
    else:
        ref = math.atan2(-y, dx)       # direction of the goal centre
    a = _wrap(math.atan2(_GW - y, dx) - ref)
    b = _wrap(math.atan2(-_GW - y, dx) - ref)
    if a < b:
        lo, hi = a, b
    else:
        lo, hi = b, a
    m = ox.shape[0]
    if m == 0:
        w = hi - lo
        return w if w < _PI else _PI
    mid = 0.5 * (lo + hi)
    gaps[0, 0] = lo
    gaps[0, 1] = hi
    n_gaps = 1
    for j in range(m):
        ex = ox[j] - x
        ey = oy[j] - y
        h = math.atan2(_H, math.hypot(ex, ey))
        # bearing relative to ref, wrapped around the interval's middle (no wrap at +-pi)
        rb = mid + _wrap(math.atan2(ey, ex) - ref - mid)
        b_lo = rb - h
        b_hi = rb + h
        if b_hi <= lo or b_lo >= hi:
            continue
        n_new = 0
        for g in range(n_gaps):
            g_lo = gaps[g, 0]
            g_hi = gaps[g, 1]
            if b_hi <= g_lo or b_lo >= g_hi:
                spare[n_new, 0] = g_lo
                spare[n_new, 1] = g_hi
                n_new += 1
                continue
            if b_lo > g_lo:
                spare[n_new, 0] = g_lo
                spare[n_new, 1] = b_lo
                n_new += 1
            if b_hi < g_hi:
                spare[n_new, 0] = b_hi
                spare[n_new, 1] = g_hi
                n_new += 1
        gaps, spare = spare, gaps
        n_gaps = n_new
        if n_gaps == 0:
            return 0.0
    best = 0.0
    for g in range(n_gaps):
        w = gaps[g, 1] - gaps[g, 0]
        if w > best:
            best = w
    return best if best < _PI else _PI


@kernel
def features_into(i, n, xs, ys, kickable, out, gaps, spare):
    """The six features of attacker ``i`` into ``out`` (6,): the one implementation.

    xs, ys: coordinates (m) of the n attackers (entries 0..n-1) followed by the
    opponents; kickable: whether attacker i can kick; gaps, spare: scratch of shape
    (number of opponents + 1, 2). Teammates at equal distance keep their index order.
    """
    x = xs[i]
    y = ys[i]
    ox = xs[n:]
    oy = ys[n:]
    dx = _GX - x
    out[0] = 1.0 if kickable else -1.0
    v = math.hypot(dx, y) * _INV_MAX_R2 - 1.0
    out[1] = v if v < 1.0 else 1.0
    out[2] = math.atan2(-y, dx) * _INV_PI       # atan2 in [-pi, pi]: already in [-1, 1]
    out[3] = _opening(x, y, ox, oy, gaps, spare) * _INV_PI2 - 1.0
    if n == 1:
        out[4] = -1.0
        out[5] = -1.0
        return
    near = -1
    far = -1
    d_near = math.inf
    d_far = -1.0
    for j in range(n):
        if j == i:
            continue
        d = (xs[j] - x) * (xs[j] - x) + (ys[j] - y) * (ys[j] - y)
        if d < d_near:
            d_near = d
            near = j
        if d >= d_far:
            d_far = d
            far = j
    out[4] = _opening(xs[near], ys[near], ox, oy, gaps, spare) * _INV_PI2 - 1.0
    out[5] = out[4] if far == near else _opening(xs[far], ys[far], ox, oy, gaps, spare) * _INV_PI2 - 1.0


@alloc_kernel
def opening_angle(x, y, ox, oy):
    """_opening with its own scratch: the goal opening angle (radians) from (x, y)."""
    m = ox.shape[0]
    return _opening(x, y, ox, oy, np.empty((m + 1, 2)), np.empty((m + 1, 2)))


@alloc_kernel
def features_table(xs, ys, kickable, n, out):
    """features_into for every cycle t and attacker i: xs, ys (T, m), kickable (T, n), out (T, n, 6)."""
    m = xs.shape[1] - n
    gaps = np.empty((m + 1, 2))
    spare = np.empty((m + 1, 2))
    for t in range(xs.shape[0]):
        for i in range(n):
            features_into(i, n, xs[t], ys[t], kickable[t, i], out[t, i], gaps, spare)
