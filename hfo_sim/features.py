"""The six high-level HFO features of an attacker (docs/hfo.md, "The six features"): the one implementation.

:func:`features_into`, a numba kernel, computes them for one attacker: the simulator's
``observation`` calls it on the field's own arrays, :func:`hfo_features` (one attacker,
checked arguments) and :func:`hfo_features_batch` (every attacker in every cycle of a
recorded episode, for the recorder) call the same kernel, so all three give the same bits.

These are the "high-level feature set" of the HFO platform (Hausknecht et al.,
"Half Field Offense: An Environment for Multiagent Learning and Ad Hoc
Teamwork", 2016) as used by the PSAF paper. Positions are global, in metres;
the offense attacks the goal at x = +52.5 (posts at (52.5, -7.01) and
(52.5, +7.01)). Every feature is in [-1, 1]:

=====  ==============================  ===========================================================
index  name                            value
=====  ==============================  ===========================================================
0      able_to_kick                    +1 if the attacker can kick the ball (the caller's ``kickable``), else -1
1      goal_centre_proximity           ``norm(dist(self, (52.5, 0)), 0, maxR)``; -1 at the goal centre
2      goal_centre_angle               ``norm(atan2(0 - y, 52.5 - x), -pi, pi)`` (global angle)
3      goal_opening_angle              ``norm(open, 0, pi)``; ``open`` from :func:`goal_opening_angle`
4      teammate1_goal_opening_angle    the same, seen from the nearest teammate
5      teammate2_goal_opening_angle    the same, seen from the farthest teammate
=====  ==============================  ===========================================================

``norm(v, lo, hi) = clip(2 (v - lo) / (hi - lo) - 1, -1, 1)`` and
``maxR = sqrt(52.5^2 + 68^2) = 85.91`` m.

Choices where the reference platform does something else or is silent:

- A missing teammate's feature is -2 in the HFO platform, outside the [-1, 1]
  observation box; here it is **-1** (the value of a fully blocked goal).
- With exactly one teammate, that teammate is both the nearest and the farthest:
  features 4 and 5 are equal.
- Teammates at equal distance keep their index order (stable sort).
- Every opponent blocks, whatever its distance (the HFO platform passes an
  unlimited distance for the goal angle), its bearing +- ``atan2(0.5425, d)``
  (0.5425 m is half the kickable distance).
- Angles are measured relative to the direction of the goal centre, so the
  post-to-post interval never wraps at +-pi: this holds for a player at a wide
  angle, next to a post, on the goal line or behind it. A player standing on
  the goal mouth itself (x = 52.5, |y| < 7.01) sees the half-plane x > 52.5
  (opening pi when free).
"""

from __future__ import annotations

import math

import numpy as np

from hfo_sim.checks import is_int
from hfo_sim.constants import GOAL_HALF_WIDTH, KICKABLE_DISTANCE, MAX_R, PITCH_HALF_LENGTH
from hfo_sim.engine.jit import alloc_kernel, kernel

__all__ = ["FEATURE_NAMES", "N_FEATURES", "OPPONENT_BLOCK_HALF_WIDTH", "features_into", "goal_opening_angle",
           "hfo_features", "hfo_features_batch"]

FEATURE_NAMES = (
    "able_to_kick",
    "goal_centre_proximity",
    "goal_centre_angle",
    "goal_opening_angle",
    "teammate1_goal_opening_angle",
    "teammate2_goal_opening_angle",
)
N_FEATURES = 6

#: Half the width (m) an opponent blocks across the line of sight: half the kickable distance.
OPPONENT_BLOCK_HALF_WIDTH = 0.5 * KICKABLE_DISTANCE   # 0.5425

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
def _opening_alloc(x, y, ox, oy):
    m = ox.shape[0]
    return _opening(x, y, ox, oy, np.empty((m + 1, 2)), np.empty((m + 1, 2)))


@alloc_kernel
def _features_table(xs, ys, kickable, n, out):
    """features_into for every cycle t and attacker i: xs, ys (T, m), kickable (T, n), out (T, n, 6)."""
    m = xs.shape[1] - n
    gaps = np.empty((m + 1, 2))
    spare = np.empty((m + 1, 2))
    for t in range(xs.shape[0]):
        for i in range(n):
            features_into(i, n, xs[t], ys[t], kickable[t, i], out[t, i], gaps, spare)


def _opponent_array(opponents) -> np.ndarray:
    if isinstance(opponents, np.ndarray):
        if opponents.ndim != 2 or opponents.shape[1] != 2:
            raise ValueError(f"opponents must have shape (m, 2), got {opponents.shape}")
        return opponents.astype(np.float64, copy=False)
    try:
        opp = [(float(p[0]), float(p[1])) for p in opponents]
        if any(len(p) != 2 for p in opponents):
            raise ValueError
    except (TypeError, ValueError, IndexError):
        raise ValueError("opponents must be an (m, 2) array of positions (x, y) in metres") from None
    return np.array(opp, dtype=np.float64).reshape(-1, 2)


def goal_opening_angle(x: float, y: float, opponents: np.ndarray) -> float:
    """Widest gap (radians, in [0, pi]) of the post-to-post angle seen from (x, y) left free by opponents.

    The goal mouth spans the angle between the posts (52.5, -7.01) and (52.5, 7.01);
    each opponent at distance d blocks its bearing +- atan2(0.5425, d) (docs/hfo.md).
    ``opponents`` is an (m, 2) array of positions in metres (m may be 0).
    """
    x = float(x)
    y = float(y)
    if not (math.isfinite(x) and math.isfinite(y)):
        raise ValueError(f"position must be finite, got ({x}, {y})")
    opp = _opponent_array(opponents)
    return _opening_alloc(x, y, np.ascontiguousarray(opp[:, 0]), np.ascontiguousarray(opp[:, 1]))


def hfo_features(self_i: int, attackers: np.ndarray, kickable: bool, opponents: np.ndarray,
                 out: np.ndarray | None = None) -> np.ndarray:
    """The six HFO features (float64, each in [-1, 1]) of attacker ``self_i``.

    attackers: (n, 2) positions (m) of all attackers, self is row ``self_i``;
    kickable: whether the ball is within this attacker's kickable distance;
    opponents: (m, 2) positions of the defenders (the keeper).
    ``out``: optional float64 array of shape (6,) to fill; returned.
    Order: able_to_kick, goal_centre_proximity, goal_centre_angle,
    goal_opening_angle, teammate1 (nearest), teammate2 (farthest) goal opening angle;
    a missing teammate's value is -1. (The simulator calls :func:`features_into`
    on its own arrays.)
    """
    if not isinstance(attackers, np.ndarray) or attackers.ndim != 2 or attackers.shape[1] != 2:
        raise ValueError(f"attackers must be an (n, 2) array of positions, got "
                         f"{getattr(attackers, 'shape', type(attackers).__name__)}")
    n = attackers.shape[0]
    if not is_int(self_i) or not 0 <= self_i < n:
        raise ValueError(f"self_i must be an attacker index in [0, {n - 1}], got {self_i!r}")
    if out is None:
        out = np.empty(N_FEATURES, dtype=np.float64)
    elif not isinstance(out, np.ndarray) or out.shape != (N_FEATURES,) or out.dtype != np.float64:
        raise ValueError("out must be a float64 array of shape (6,)")
    opp = _opponent_array(opponents)
    xs = np.concatenate([attackers[:, 0], opp[:, 0]]).astype(np.float64, copy=False)
    ys = np.concatenate([attackers[:, 1], opp[:, 1]]).astype(np.float64, copy=False)
    m = opp.shape[0]
    features_into(int(self_i), n, xs, ys, bool(kickable), out, np.empty((m + 1, 2)), np.empty((m + 1, 2)))
    return out


# --------------------------------------------------------------------------- a whole episode
def hfo_features_batch(att: np.ndarray, kickable: np.ndarray, opponents: np.ndarray) -> np.ndarray:
    """The six features of every attacker in every one of T cycles, shape (T, n, 6) (a recorded episode).

    att: (T, n, 2) attacker positions (m); kickable: (T, n) bool; opponents: (T, k, 2).
    Row [t, i] is exactly :func:`hfo_features` of attacker i at cycle t (the same kernel).
    """
    T, n = att.shape[:2]
    xs = np.ascontiguousarray(np.concatenate([att[..., 0], opponents[..., 0]], axis=1), dtype=np.float64)
    ys = np.ascontiguousarray(np.concatenate([att[..., 1], opponents[..., 1]], axis=1), dtype=np.float64)
    out = np.empty((T, n, N_FEATURES))
    _features_table(xs, ys, np.ascontiguousarray(kickable, dtype=np.bool_), n, out)
    return out
