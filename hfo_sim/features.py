"""The six high-level HFO features of an attacker (docs/hfo.md, "The six features"): the one implementation.

:func:`hfo_features` computes them for one attacker at a decision point (the simulator's
``observation``); :func:`hfo_features_batch` for every attacker in every cycle of a recorded
episode at once (the recorder), with the same formulas vectorised.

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

__all__ = ["FEATURE_NAMES", "N_FEATURES", "OPPONENT_BLOCK_HALF_WIDTH", "goal_opening_angle", "hfo_features",
           "hfo_features_batch"]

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


def _wrap(a: float) -> float:
    """Angle a (radians) wrapped into [-pi, pi)."""
    return (a + _PI) % _TWO_PI - _PI


def _opening(x: float, y: float, opp: list) -> float:
    """Widest free angle (radians, [0, pi]) of the goal mouth seen from (x, y); opp: list of (ox, oy)."""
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
    if not opp:
        w = hi - lo
        return w if w < _PI else _PI
    mid = 0.5 * (lo + hi)
    gaps = [(lo, hi)]
    for ox, oy in opp:
        ex = ox - x
        ey = oy - y
        d = math.hypot(ex, ey)
        h = math.atan2(_H, d)
        # bearing relative to ref, wrapped around the interval's middle (no wrap at +-pi)
        rb = mid + _wrap(math.atan2(ey, ex) - ref - mid)
        b_lo = rb - h
        b_hi = rb + h
        if b_hi <= lo or b_lo >= hi:
            continue
        new = []
        for g_lo, g_hi in gaps:
            if b_hi <= g_lo or b_lo >= g_hi:
                new.append((g_lo, g_hi))
                continue
            if b_lo > g_lo:
                new.append((g_lo, b_lo))
            if b_hi < g_hi:
                new.append((b_hi, g_hi))
        gaps = new
        if not gaps:
            return 0.0
    best = 0.0
    for g_lo, g_hi in gaps:
        w = g_hi - g_lo
        if w > best:
            best = w
    return best if best < _PI else _PI


def _opponent_list(opponents) -> list:
    if isinstance(opponents, np.ndarray):
        if opponents.ndim != 2 or opponents.shape[1] != 2:
            raise ValueError(f"opponents must have shape (m, 2), got {opponents.shape}")
        return opponents.tolist()
    try:
        opp = [(float(p[0]), float(p[1])) for p in opponents]
        if any(len(p) != 2 for p in opponents):
            raise ValueError
    except (TypeError, ValueError, IndexError):
        raise ValueError("opponents must be an (m, 2) array of positions (x, y) in metres") from None
    return opp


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
    return _opening(x, y, _opponent_list(opponents))


def hfo_features(self_i: int, attackers: np.ndarray, kickable: bool, opponents: np.ndarray,
                 out: np.ndarray | None = None) -> np.ndarray:
    """The six HFO features (float64, each in [-1, 1]) of attacker ``self_i``.

    attackers: (n, 2) positions (m) of all attackers, self is row ``self_i``;
    kickable: whether the ball is within this attacker's kickable distance;
    opponents: (m, 2) positions of the defenders (the keeper).
    ``out``: optional float64 array of shape (6,) to fill (no allocation); returned.
    Order: able_to_kick, goal_centre_proximity, goal_centre_angle,
    goal_opening_angle, teammate1 (nearest), teammate2 (farthest) goal opening angle;
    a missing teammate's value is -1.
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
    opp = _opponent_list(opponents)
    pos = attackers.tolist()
    x, y = pos[self_i]
    dx = _GX - x
    out[0] = 1.0 if kickable else -1.0
    v = math.hypot(dx, y) * _INV_MAX_R2 - 1.0
    out[1] = v if v < 1.0 else 1.0
    out[2] = math.atan2(-y, dx) * _INV_PI       # atan2 in [-pi, pi]: already in [-1, 1]
    out[3] = _opening(x, y, opp) * _INV_PI2 - 1.0
    if n == 1:
        out[4] = -1.0
        out[5] = -1.0
    elif n == 2:
        tx, ty = pos[1 - self_i]
        out[4] = out[5] = _opening(tx, ty, opp) * _INV_PI2 - 1.0
    else:
        near = far = -1
        d_near = math.inf
        d_far = -1.0
        for j in range(n):
            if j == self_i:
                continue
            tx, ty = pos[j]
            d = (tx - x) * (tx - x) + (ty - y) * (ty - y)
            if d < d_near:
                d_near, near = d, j
            if d >= d_far:
                d_far, far = d, j
        tx, ty = pos[near]
        out[4] = _opening(tx, ty, opp) * _INV_PI2 - 1.0
        tx, ty = pos[far]
        out[5] = _opening(tx, ty, opp) * _INV_PI2 - 1.0
    return out


# --------------------------------------------------------------------------- batch: a whole episode
def _wrap_array(a: np.ndarray) -> np.ndarray:
    """:func:`_wrap` element-wise."""
    return np.remainder(a + _PI, _TWO_PI) - _PI


def _opening_one(x: np.ndarray, y: np.ndarray, ox: np.ndarray, oy: np.ndarray) -> np.ndarray:
    """:func:`_opening` with exactly one opponent, element-wise (radians).

    The same steps as the scalar code: the post-to-post interval measured from the
    direction of the goal centre, the opponent's bearing +- atan2(0.5425, distance)
    cut out of it, the widest remaining gap, at most pi.
    """
    gx, gw = _GX, _GW
    x, y, ox, oy = np.broadcast_arrays(x, y, ox, oy)
    dx = gx - x
    on_mouth = (dx == 0.0) & (-gw < y) & (y < gw)
    ref = np.where(on_mouth, 0.0, np.arctan2(-y, dx))
    a = _wrap_array(np.arctan2(gw - y, dx) - ref)
    b = _wrap_array(np.arctan2(-gw - y, dx) - ref)
    lo = np.where(a < b, a, b)
    hi = np.where(a < b, b, a)
    mid = 0.5 * (lo + hi)
    ex = ox - x
    ey = oy - y
    h = np.arctan2(_H, np.hypot(ex, ey))
    rb = mid + _wrap_array(np.arctan2(ey, ex) - ref - mid)
    b_lo = rb - h
    b_hi = rb + h
    free = (b_hi <= lo) | (b_lo >= hi)
    left = np.where(b_lo > lo, b_lo - lo, 0.0)
    right = np.where(b_hi < hi, hi - b_hi, 0.0)
    best = np.where(free, hi - lo, np.maximum(left, right))
    return np.minimum(best, _PI)


def hfo_features_batch(att: np.ndarray, kickable: np.ndarray, opponents: np.ndarray) -> np.ndarray:
    """The six features of every attacker in every one of T cycles, shape (T, n, 6) (a recorded episode).

    att: (T, n, 2) attacker positions (m); kickable: (T, n) bool; opponents: (T, k, 2).
    The values of :func:`hfo_features` row by row (to rounding: the tests check 1e-12), but
    each attacker's goal opening angle is computed once per cycle and reused as a teammate
    feature of the others, and everything is vectorised over the cycles (with one opponent,
    HFO's keeper; more opponents use the scalar opening code).
    """
    T, n = att.shape[:2]
    x = att[..., 0]
    y = att[..., 1]
    if opponents.shape[1] == 1:              # HFO's one keeper: vectorised
        opening = _opening_one(x, y, opponents[:, :1, 0], opponents[:, :1, 1])
    else:
        opening = np.empty((T, n))
        for t in range(T):
            opp = opponents[t]
            for j in range(n):
                opening[t, j] = goal_opening_angle(x[t, j], y[t, j], opp)
    f = np.empty((T, n, N_FEATURES))
    dx = _GX - x
    f[..., 0] = np.where(kickable, 1.0, -1.0)
    f[..., 1] = np.minimum(np.hypot(dx, y) * _INV_MAX_R2 - 1.0, 1.0)
    f[..., 2] = np.arctan2(-y, dx) * _INV_PI
    norm = opening * _INV_PI2 - 1.0
    f[..., 3] = norm
    if n == 1:
        f[..., 4] = -1.0
        f[..., 5] = -1.0
        return f
    ex = x[:, None, :] - x[:, :, None]          # [t, i, j] = x_j - x_i
    ey = y[:, None, :] - y[:, :, None]
    d = ex * ex + ey * ey
    eye = np.eye(n, dtype=bool)[None]
    near = np.where(eye, np.inf, d).argmin(axis=2)                    # first of the nearest
    far = n - 1 - np.where(eye, -1.0, d)[:, :, ::-1].argmax(axis=2)   # last of the farthest
    rows = np.arange(T)[:, None]
    f[..., 4] = norm[rows, near]
    f[..., 5] = norm[rows, far]
    return f
