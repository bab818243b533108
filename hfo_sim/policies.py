"""Scripted ball policies of an attacker, as functions of its six HFO features.

Each policy is called only when the attacker can kick (a decision point) and maps
``(obs, rng) -> Action`` with ``obs`` the (6,) feature vector of
:func:`hfo_sim.features.hfo_features` (values in [-1, 1]) and ``rng`` a
``numpy.random.Generator`` (the only source of randomness). They return one of
the four ball actions SHOOT, PASS_NEAR, PASS_FAR, DRIBBLE, never MOVE.

- ``random``: uniform over the four ball actions (the usual "random teammate"
  baseline of the HFO platform's example agents).
- ``shoot``: always SHOOT.
- ``scripted``: a hand-written attacker (see :func:`scripted_ball_policy`).

They drive the non-learning attackers of :class:`hfo_sim.envs.gym_env.HFOEnv`
and the offense of the keeper harness.
"""

from __future__ import annotations

import math

import numpy as np

from hfo_sim.constants import BALL_ACTIONS, MAX_R, N_BALL_ACTIONS, Action
from hfo_sim.features import N_FEATURES

__all__ = ["POLICIES", "random_ball_policy", "shoot_policy", "scripted_ball_policy",
           "SHOOT_DISTANCE", "SHOOT_MIN_OPENING", "CLOSE_SHOT_DISTANCE", "CLOSE_SHOT_MIN_OPENING", "PASS_MARGIN"]


#: Shoot from within this distance (m) of the goal centre when the opening is at least SHOOT_MIN_OPENING.
SHOOT_DISTANCE = 22.0
#: Smallest free goal angle (radians, about 8 degrees) worth a shot from SHOOT_DISTANCE.
SHOOT_MIN_OPENING = 0.14
#: Within this distance (m) any free gap at all (CLOSE_SHOT_MIN_OPENING) is worth a shot.
CLOSE_SHOT_DISTANCE = 10.0
#: The smallest free goal angle (radians, about 2 degrees) worth a shot from CLOSE_SHOT_DISTANCE.
CLOSE_SHOT_MIN_OPENING = 0.04
#: A teammate's goal opening angle must beat one's own by this much (radians, about 11 degrees) to pass.
PASS_MARGIN = 0.2


def _check(obs) -> None:
    if len(obs) != N_FEATURES:
        raise ValueError(f"obs must be the 6 HFO features, got length {len(obs)}")


def random_ball_policy(obs, rng: np.random.Generator) -> Action:
    """A ball action drawn uniformly from SHOOT, PASS_NEAR, PASS_FAR, DRIBBLE."""
    _check(obs)
    return BALL_ACTIONS[int(rng.integers(N_BALL_ACTIONS))]


def shoot_policy(obs, rng: np.random.Generator) -> Action:
    """Always SHOOT."""
    _check(obs)
    return Action.SHOOT


def scripted_ball_policy(obs, rng: np.random.Generator) -> Action:
    """A sensible hand-written attacker; deterministic given obs (rng unused, kept for the interface).

    Decodes the features back to metres and radians (docs/hfo.md, "The six features"):
    distance to the goal centre ``d = (obs[1] + 1) / 2 * maxR`` and goal opening
    angles ``open = (obs[k] + 1) / 2 * pi``. Then, in order:

    1. SHOOT if ``d <= 22`` m and ``open >= 0.14`` rad, or ``d <= 10`` m and ``open >= 0.04`` rad;
    2. PASS_NEAR / PASS_FAR to the teammate whose opening beats one's own by at
       least 0.2 rad (the better of the two; nearest on a tie);
    3. otherwise DRIBBLE (toward goal).

    A missing teammate's feature is -1 (opening 0), so it is never passed to.
    """
    _check(obs)
    dist = (float(obs[1]) + 1.0) * 0.5 * MAX_R
    own = (float(obs[3]) + 1.0) * 0.5 * math.pi
    if (dist <= SHOOT_DISTANCE and own >= SHOOT_MIN_OPENING) or (dist <= CLOSE_SHOT_DISTANCE and own >= CLOSE_SHOT_MIN_OPENING):
        return Action.SHOOT
    near = (float(obs[4]) + 1.0) * 0.5 * math.pi
    far = (float(obs[5]) + 1.0) * 0.5 * math.pi
    if near >= far and near >= own + PASS_MARGIN:
        return Action.PASS_NEAR
    if far > near and far >= own + PASS_MARGIN:
        return Action.PASS_FAR
    return Action.DRIBBLE


#: Policy name -> policy; the keys are the values allowed for ``teammate_policy``.
POLICIES = {
    "random": random_ball_policy,
    "shoot": shoot_policy,
    "scripted": scripted_ball_policy,
}
