"""The six high-level HFO features of an attacker (docs/hfo.md, "The six features"): the one implementation.

:func:`hfo_sim.engine.features.features_into`, a numba kernel, computes them for one
attacker: the simulator's ``observation`` calls it on the field's own arrays,
:func:`hfo_features` (one attacker, checked arguments) and :func:`hfo_features_batch`
(every attacker in every cycle of a recorded episode, for the recorder) call the same
kernel, so all three give the same bits. This module loads numba only when one of its
functions is first called.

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
from hfo_sim.constants import OPPONENT_BLOCK_HALF_WIDTH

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
    from hfo_sim.engine.features import opening_angle

    opp = _opponent_array(opponents)
    return opening_angle(x, y, np.ascontiguousarray(opp[:, 0]), np.ascontiguousarray(opp[:, 1]))


def hfo_features(self_i: int, attackers: np.ndarray, kickable: bool, opponents: np.ndarray,
                 out: np.ndarray | None = None) -> np.ndarray:
    """The six HFO features (float64, each in [-1, 1]) of attacker ``self_i``.

    attackers: (n, 2) positions (m) of all attackers, self is row ``self_i``;
    kickable: whether the ball is within this attacker's kickable distance;
    opponents: (m, 2) positions of the defenders (the keeper).
    ``out``: optional float64 array of shape (6,) to fill; returned.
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
    from hfo_sim.engine.features import features_into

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
    from hfo_sim.engine.features import features_table

    T, n = att.shape[:2]
    xs = np.ascontiguousarray(np.concatenate([att[..., 0], opponents[..., 0]], axis=1), dtype=np.float64)
    ys = np.ascontiguousarray(np.concatenate([att[..., 1], opponents[..., 1]], axis=1), dtype=np.float64)
    out = np.empty((T, n, N_FEATURES))
    features_table(xs, ys, np.ascontiguousarray(kickable, dtype=np.bool_), n, out)
    return out
