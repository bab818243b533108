"""Angles and the soccer-math formulas the server and the agents share (numba kernels).

Angles are in degrees, as librcsc's ``AngleDeg`` (``rcsc/geom/angle_deg.h``) keeps
them; :func:`normalize_angle` maps to [-180, 180]. The geometric-series formulas
are librcsc's ``rcsc/math_util.h`` and ``rcsc/soccer_math.h``: a ball of speed v
decaying by d per cycle travels ``v (1 - d**n) / (1 - d)`` in n cycles.
"""

from __future__ import annotations

import math

import numpy as np

from hfo_sim.engine.jit import kernel


EPS = 1.0e-10                     # librcsc math_util.h / rcssserver utility.h
RAD2DEG = 180.0 / math.pi
DEG2RAD = math.pi / 180.0


@kernel
def normalize_angle(deg):
    """librcsc AngleDeg::normalize: the angle in [-180, 180] (degrees)."""
    if deg < -360.0 or deg > 360.0:
        deg = np.fmod(deg, 360.0)
    if deg < -180.0:
        deg += 360.0
    if deg > 180.0:
        deg -= 360.0
    return deg


@kernel
def atan2_deg(y, x):
    """librcsc AngleDeg::atan2_deg: the direction of (x, y) in degrees, 0 for the zero vector."""
    if x == 0.0 and y == 0.0:
        return 0.0
    return math.atan2(y, x) * RAD2DEG


@kernel
def angle_diff(a, b):
    """|a - b| as an angle in [0, 180] (librcsc ``(a - b).abs()``)."""
    return abs(normalize_angle(a - b))


@kernel
def is_left_of(a, b):
    """librcsc AngleDeg::isLeftOf: b - a in (0, 180) modulo 360."""
    diff = b - a
    return (0.0 < diff < 180.0) or diff < -180.0


@kernel
def is_right_of(a, b):
    """librcsc AngleDeg::isRightOf: a - b in (0, 180) (modulo 360)."""
    diff = a - b
    return (0.0 < diff < 180.0) or diff < -180.0


@kernel
def polar(r, deg):
    """(x, y) of the vector of length r at direction deg (librcsc Vector2D::polar2vector)."""
    a = deg * DEG2RAD
    return r * math.cos(a), r * math.sin(a)


@kernel
def rotate(x, y, deg):
    """(x, y) rotated by deg degrees (librcsc Vector2D::rotate)."""
    a = deg * DEG2RAD
    c = math.cos(a)
    s = math.sin(a)
    return c * x - s * y, s * x + c * y


@kernel
def dist(x0, y0, x1, y1):
    return math.sqrt((x1 - x0) * (x1 - x0) + (y1 - y0) * (y1 - y0))


@kernel
def dist2(x0, y0, x1, y1):
    return (x1 - x0) * (x1 - x0) + (y1 - y0) * (y1 - y0)


@kernel
def inertia_n_step_travel(vx, vy, n_step, decay):
    """(dx, dy) an object with velocity (vx, vy) travels in n_step cycles without acceleration."""
    k = (1.0 - decay ** n_step) / (1.0 - decay)
    return vx * k, vy * k


@kernel
def inertia_n_step_point(x, y, vx, vy, n_step, decay):
    """Position after n_step cycles of inertia (librcsc soccer_math inertia_n_step_point)."""
    k = (1.0 - decay ** n_step) / (1.0 - decay)
    return x + vx * k, y + vy * k


@kernel
def inertia_n_step_distance(speed, n_step, decay):
    """Distance travelled in n_step cycles from ``speed`` (n_step may be fractional)."""
    return speed * (1.0 - decay ** n_step) / (1.0 - decay)


@kernel
def inertia_final_point(x, y, vx, vy, decay):
    """Where an object coasting from (x, y) at (vx, vy) stops."""
    k = 1.0 / (1.0 - decay)
    return x + vx * k, y + vy * k


@kernel
def calc_first_term_geom_series(total, r, length):
    """First term f of a geometric series of ratio r and ``length`` terms summing to ``total``."""
    return total * (1.0 - r) / (1.0 - r ** length)


@kernel
def calc_first_term_geom_series_last(last_term, total, r):
    """First term of a geometric series of ratio r summing to ``total`` whose last term is ``last_term``."""
    if abs(last_term) < 0.001:
        return total * (1.0 - r)
    inverse = 1.0 / r
    tmp = 1.0 + total * (inverse - 1.0) / last_term
    if tmp < 0.001:
        return last_term
    return last_term * inverse ** (math.log(tmp) / math.log(inverse))


@kernel
def calc_sum_geom_series(first_term, r, n):
    """Sum of the first n terms of the geometric series first_term * r**k."""
    return first_term * (1.0 - r ** n) / (1.0 - r)


@kernel
def calc_length_geom_series(first_term, total, r):
    """Fractional number of terms of ratio r from ``first_term`` needed to sum to ``total``; -1 if never."""
    if first_term <= EPS or total < 0.0 or r <= EPS:
        return -1.0
    if total <= EPS:
        return 0.0
    tmp = 1.0 + total * (r - 1.0) / first_term
    if tmp <= EPS:
        return -1.0
    return math.log(tmp) / math.log(r)


@kernel
def bound(lo, x, hi):
    """x clamped to [lo, hi] (librcsc / rcss ``bound``)."""
    return lo if x < lo else (hi if x > hi else x)
