"""The six HFO features against hand-computed values (docs/hfo.md, "The six features")."""

import math

import numpy as np
import pytest

from hfo_sim.features import FEATURE_NAMES, goal_opening_angle, hfo_features

NO_OPP = np.zeros((0, 2))
MAX_R = math.hypot(52.5, 68.0)


def norm(v, lo, hi):
    return min(1.0, max(-1.0, 2.0 * (v - lo) / (hi - lo) - 1.0))


def test_free_goal_from_the_penalty_spot_is_the_post_to_post_angle():
    assert goal_opening_angle(40.0, 0.0, NO_OPP) == pytest.approx(2 * math.atan(7.01 / 12.5), abs=1e-12)


def test_keeper_far_off_to_the_side_does_not_block():
    keeper = np.array([[30.0, 30.0]])
    assert goal_opening_angle(40.0, 0.0, keeper) == pytest.approx(2 * math.atan(7.01 / 12.5), abs=1e-12)


def test_keeper_between_player_and_goal_centre_leaves_two_equal_gaps():
    # player (40, 0), keeper (46, 0): half-angle to a post atan(7.01/12.5), keeper blocks +- atan(0.5425/6)
    gap = math.atan(7.01 / 12.5) - math.atan(0.5425 / 6.0)
    assert goal_opening_angle(40.0, 0.0, np.array([[46.0, 0.0]])) == pytest.approx(gap, abs=1e-12)


def test_keeper_off_centre_leaves_the_larger_gap():
    # keeper at bearing theta from (40, 0): gaps are [-a, theta - h] and [theta + h, a]
    kx, ky = 50.0, 2.0
    a = math.atan(7.01 / 12.5)
    theta = math.atan2(ky, kx - 40.0)
    h = math.atan2(0.5425, math.hypot(kx - 40.0, ky))
    expected = max(theta - h + a, a - theta - h)
    assert goal_opening_angle(40.0, 0.0, np.array([[kx, ky]])) == pytest.approx(expected, abs=1e-12)


def test_keeper_hugging_the_player_blocks_everything():
    assert goal_opening_angle(40.0, 0.0, np.array([[40.3, 0.0]])) == 0.0


def test_wide_angle_player_at_y_30():
    # from (40, 30): posts at bearings atan2(7.01 - 30, 12.5) and atan2(-7.01 - 30, 12.5)
    expected = math.atan2(7.01 - 30.0, 12.5) - math.atan2(-7.01 - 30.0, 12.5)
    assert goal_opening_angle(40.0, 30.0, NO_OPP) == pytest.approx(expected, abs=1e-12)
    assert goal_opening_angle(40.0, -30.0, NO_OPP) == pytest.approx(expected, abs=1e-12)


def test_close_to_a_post():
    # from (52, 7.5) the top post is down-right, the bottom post almost straight down
    expected = math.atan2(7.01 - 7.5, 0.5) - math.atan2(-7.01 - 7.5, 0.5)
    assert goal_opening_angle(52.0, 7.5, NO_OPP) == pytest.approx(expected, abs=1e-12)


def test_goal_line_and_behind_it():
    # on the mouth the player faces the open half-plane
    assert goal_opening_angle(52.5, 0.0, NO_OPP) == pytest.approx(math.pi)
    assert goal_opening_angle(52.5, 3.0, NO_OPP) == pytest.approx(math.pi)
    # just in front of the mouth, off-centre: almost pi, continuous with the goal-line value
    assert goal_opening_angle(52.49, 3.0, NO_OPP) == pytest.approx(math.pi, abs=0.01)
    # on the goal line beside the goal: the mouth is edge-on
    assert goal_opening_angle(52.5, 10.0, NO_OPP) == pytest.approx(0.0, abs=1e-12)
    # behind the line, beside the goal: a thin sliver (the angle between the two post directions)
    expected = abs(math.atan2(7.01 - 10.0, -0.5) - math.atan2(-7.01 - 10.0, -0.5))
    assert goal_opening_angle(53.0, 10.0, NO_OPP) == pytest.approx(expected, abs=1e-12)
    # inside the net, seeing the mouth from behind: the interval crosses +-pi without wrapping trouble
    expected = 2 * math.atan(7.01 / 1.0)
    assert goal_opening_angle(53.5, 0.0, NO_OPP) == pytest.approx(expected, abs=1e-12)
    keeper_in_mouth = np.array([[52.5, 0.0]])
    gap = math.atan(7.01 / 1.0) - math.atan(0.5425 / 1.0)
    assert goal_opening_angle(53.5, 0.0, keeper_in_mouth) == pytest.approx(gap, abs=1e-12)


def test_two_opponents_split_the_mouth_into_three_gaps():
    a = math.atan(7.01 / 12.5)
    opp = np.array([[46.0, 0.0], [52.5, -5.0]])
    h1 = math.atan(0.5425 / 6.0)
    t2 = math.atan2(-5.0, 12.5)
    h2 = math.atan2(0.5425, math.hypot(12.5, 5.0))
    gaps = [a - h1, -h1 - (t2 + h2), (t2 - h2) + a]
    assert goal_opening_angle(40.0, 0.0, opp) == pytest.approx(max(gaps), abs=1e-12)


def test_features_hand_computed_scene():
    attackers = np.array([[40.0, 0.0], [30.0, 20.0], [45.0, -5.0]])
    keeper = np.array([[46.0, 0.0]])
    f = hfo_features(0, attackers, True, keeper)
    assert f.shape == (6,) and f.dtype == np.float64
    assert f[0] == 1.0
    assert f[1] == pytest.approx(norm(12.5, 0.0, MAX_R), abs=1e-12)
    assert f[2] == pytest.approx(0.0, abs=1e-12)
    gap = math.atan(7.01 / 12.5) - math.atan(0.5425 / 6.0)
    assert f[3] == pytest.approx(norm(gap, 0.0, math.pi), abs=1e-12)
    # nearest teammate is (45, -5) (distance 7.07), farthest (30, 20) (distance 22.4)
    assert f[4] == pytest.approx(norm(goal_opening_angle(45.0, -5.0, keeper), 0, math.pi), abs=1e-12)
    assert f[5] == pytest.approx(norm(goal_opening_angle(30.0, 20.0, keeper), 0, math.pi), abs=1e-12)
    assert f[4] != f[5]


def test_teammates_sorted_by_distance_to_self_not_by_index():
    attackers = np.array([[20.0, 0.0], [45.0, 15.0], [22.0, 1.0], [10.0, -10.0]])
    f = hfo_features(0, attackers, False, NO_OPP)
    assert f[0] == -1.0
    assert f[4] == pytest.approx(norm(goal_opening_angle(22.0, 1.0, NO_OPP), 0, math.pi))
    assert f[5] == pytest.approx(norm(goal_opening_angle(45.0, 15.0, NO_OPP), 0, math.pi))
    # seen from attacker 1, the nearest is attacker 2 and the farthest attacker 3
    g = hfo_features(1, attackers, False, NO_OPP)
    assert g[4] == pytest.approx(norm(goal_opening_angle(22.0, 1.0, NO_OPP), 0, math.pi))
    assert g[5] == pytest.approx(norm(goal_opening_angle(10.0, -10.0, NO_OPP), 0, math.pi))


def test_goal_centre_angle_is_global_and_signed():
    f = hfo_features(0, np.array([[40.0, 12.5]]), False, NO_OPP)
    assert f[2] == pytest.approx(norm(-math.pi / 4, -math.pi, math.pi))
    assert f[2] == pytest.approx(-0.25)
    g = hfo_features(0, np.array([[40.0, -12.5]]), False, NO_OPP)
    assert g[2] == pytest.approx(0.25)


def test_missing_and_single_teammate():
    alone = hfo_features(0, np.array([[30.0, 0.0]]), False, NO_OPP)
    assert alone[4] == -1.0 and alone[5] == -1.0
    pair = hfo_features(1, np.array([[30.0, 5.0], [40.0, 0.0]]), True, NO_OPP)
    expected = norm(goal_opening_angle(30.0, 5.0, NO_OPP), 0, math.pi)
    assert pair[4] == pytest.approx(expected) and pair[5] == pytest.approx(expected)


def test_out_buffer_is_filled_and_returned():
    out = np.full(6, 7.0)
    res = hfo_features(0, np.array([[30.0, 5.0], [40.0, 0.0]]), True, np.array([[52.0, 0.0]]), out=out)
    assert res is out
    assert np.array_equal(out, hfo_features(0, np.array([[30.0, 5.0], [40.0, 0.0]]), True, np.array([[52.0, 0.0]])))


def test_every_value_in_range_on_random_scenes_including_extremes():
    rng = np.random.default_rng(3)
    for _ in range(500):
        n = int(rng.integers(1, 5))
        attackers = np.column_stack([rng.uniform(-0.1, 55.0, n), rng.uniform(-34.0, 34.0, n)])
        keeper = np.column_stack([rng.uniform(30.0, 55.0, 1), rng.uniform(-20.0, 20.0, 1)])
        f = hfo_features(int(rng.integers(0, n)), attackers, bool(rng.integers(0, 2)), keeper)
        assert np.all(f >= -1.0) and np.all(f <= 1.0) and np.all(np.isfinite(f))
    corners = np.array([[0.0, -34.0], [0.0, 34.0], [52.5, 7.01], [52.5, -7.01], [52.5, 0.0], [55.0, 0.0]])
    for i in range(len(corners)):
        f = hfo_features(i, corners, True, np.array([[52.5, 0.0]]))
        assert np.all(f >= -1.0) and np.all(f <= 1.0)
    far = hfo_features(0, np.array([[-50.0, 60.0]]), False, NO_OPP)
    assert far[1] == 1.0


def test_every_feature_has_a_name():
    f = hfo_features(0, np.array([[40.0, 0.0], [30.0, 5.0]]), True, np.array([[52.5, 0.0]]))
    assert len(FEATURE_NAMES) == len(set(FEATURE_NAMES)) == f.shape[0]


@pytest.mark.parametrize("bad", [
    dict(self_i=3), dict(self_i=-1), dict(attackers=np.zeros(4)), dict(opponents=np.zeros((2, 3))),
    dict(out=np.zeros(5)), dict(out=np.zeros(6, dtype=np.float32)), dict(self_i=True),
])
def test_bad_input_raises_value_error(bad):
    kw = dict(self_i=0, attackers=np.zeros((3, 2)), kickable=True, opponents=np.zeros((1, 2)), out=None)
    kw.update(bad)
    with pytest.raises(ValueError):
        hfo_features(**kw)


def test_goal_opening_angle_bad_input():
    with pytest.raises(ValueError, match="finite"):
        goal_opening_angle(math.nan, 0.0, NO_OPP)
    with pytest.raises(ValueError, match="opponents"):
        goal_opening_angle(40.0, 0.0, np.zeros((1, 3)))


def test_the_games_observation_is_hfo_features_of_its_state_bit_for_bit():
    from hfo_sim.game import HFOGame

    rng = np.random.default_rng(3)
    for n in (1, 2, 3, 4):
        game = HFOGame(offense=n, seed=n)
        for _ in range(3):
            game.reset()
            while not game.done:
                att = np.column_stack([game.px[:n], game.py[:n]])
                opp = np.column_stack([game.px[n:], game.py[n:]])
                for i in range(n):
                    ref = hfo_features(i, att, bool(game.kick_ok[i]), opp)
                    assert game.kickable(i) == bool(game.kick_ok[i])
                    assert np.array_equal(game.observation(i), ref), (n, game.episode_cycles, i)
                game.step([int(a) for a in rng.integers(0, 4, len(game.deciders()))])
