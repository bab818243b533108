"""Scripted ball policies: their choices on hand-built feature vectors."""

import math

import numpy as np
import pytest

from hfo_sim.constants import Action
from hfo_sim.features import goal_opening_angle, hfo_features
from hfo_sim.policies import POLICIES, random_ball_policy, scripted_ball_policy, shoot_policy

MAX_R = math.hypot(52.5, 68.0)


def obs(dist, own, near=None, far=None, kick=1.0):
    """Feature vector from a distance to goal (m) and opening angles (rad); None = missing teammate."""
    def ang(a):
        return -1.0 if a is None else 2.0 * a / math.pi - 1.0
    return np.array([kick, 2.0 * dist / MAX_R - 1.0, 0.0, ang(own), ang(near), ang(far)])


def test_policies_table():
    assert set(POLICIES) == {"random", "shoot", "scripted"}
    assert POLICIES["random"] is random_ball_policy
    assert POLICIES["shoot"] is shoot_policy
    assert POLICIES["scripted"] is scripted_ball_policy


def test_random_policy_is_uniform_over_ball_actions_and_seeded():
    rng = np.random.default_rng(0)
    picks = [random_ball_policy(obs(30, 0.3), rng) for _ in range(4000)]
    counts = np.bincount([int(p) for p in picks], minlength=5)
    assert counts[4] == 0
    assert np.all(np.abs(counts[:4] / 4000 - 0.25) < 0.03)
    assert all(isinstance(p, Action) for p in picks[:10])
    again = [random_ball_policy(obs(30, 0.3), np.random.default_rng(0)) for _ in range(1)]
    assert again[0] == picks[0]


def test_shoot_policy_always_shoots():
    rng = np.random.default_rng(1)
    for o in (obs(5, 0.5), obs(60, 0.0, 1.0, 1.0)):
        assert shoot_policy(o, rng) is Action.SHOOT


def test_scripted_shoots_close_with_an_opening():
    rng = np.random.default_rng(2)
    assert scripted_ball_policy(obs(15, 0.5, 1.0, 1.0), rng) is Action.SHOOT
    assert scripted_ball_policy(obs(8, 0.06), rng) is Action.SHOOT          # very close, small gap


def test_scripted_does_not_shoot_far_or_blocked():
    rng = np.random.default_rng(2)
    assert scripted_ball_policy(obs(35, 0.4), rng) is Action.DRIBBLE
    assert scripted_ball_policy(obs(15, 0.05), rng) is Action.DRIBBLE


def test_scripted_passes_to_the_clearly_better_teammate():
    rng = np.random.default_rng(3)
    assert scripted_ball_policy(obs(35, 0.2, near=0.6, far=0.3), rng) is Action.PASS_NEAR
    assert scripted_ball_policy(obs(35, 0.2, near=0.3, far=0.7), rng) is Action.PASS_FAR
    # only slightly better: keep the ball
    assert scripted_ball_policy(obs(35, 0.2, near=0.3, far=0.35), rng) is Action.DRIBBLE
    # missing teammates are never passed to
    assert scripted_ball_policy(obs(35, 0.0, None, None), rng) is Action.DRIBBLE


def test_scripted_on_real_features():
    # attacker alone 12.5 m in front of an empty goal: shoots
    f = hfo_features(0, np.array([[40.0, 0.0]]), True, np.zeros((0, 2)))
    assert scripted_ball_policy(f, np.random.default_rng(0)) is Action.SHOOT
    # far out on the wing with a teammate free in front of goal: passes to it
    keeper = np.array([[50.0, 0.0]])
    f = hfo_features(0, np.array([[20.0, 25.0], [40.0, 2.0]]), True, keeper)
    assert goal_opening_angle(40.0, 2.0, keeper) > goal_opening_angle(20.0, 25.0, keeper) + 0.2
    assert scripted_ball_policy(f, np.random.default_rng(0)) is Action.PASS_NEAR


@pytest.mark.parametrize("name", sorted(POLICIES))
def test_bad_observation_raises(name):
    with pytest.raises(ValueError, match="6 HFO features"):
        POLICIES[name](np.zeros(5), np.random.default_rng(0))
