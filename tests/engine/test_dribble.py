"""HFO's DRIBBLE (hfo_sim.engine.dribble, chain_action, dribble_generator) against agent2d's formulas, by hand."""

import math

import numpy as np
import pytest

from hfo_sim.engine import params as P
from hfo_sim.engine import server
from hfo_sim.engine.chain_action import (INT_NONE, INT_NORMAL_DRIBBLE, INT_TURN_TO, action_chain_graph_calculate,
                                         can_shoot_from, evaluate_state, wm_ball_velocity)
from hfo_sim.engine.dribble import do_dribble, intention_normal_dribble_execute
from hfo_sim.engine.dribble_generator import (D_DASH, D_KICK, D_QUEUED, D_SPEED, D_TURN, D_TX, D_TY,
                                              new_dribble_buffer, short_dribble_courses)
from hfo_sim.engine.state import CMD_DASH, CMD_KICK, CMD_NONE, CMD_TURN, Batch
from hfo_sim.engine.stdsort import std_sort_indices
from hfo_sim.engine.world import is_kickable


def scene(self_xy, ball_xy, body=0.0, goalie_xy=(52.5, 0.0), n_off=1, n_def=1):
    """One attacker (slot 0) at rest with the ball at rest, the goalie (first defender) at rest facing its goal's front."""
    b = Batch(1, n_off, n_def, noise=False)
    pl = b.players[0]
    pl[0]["x"], pl[0]["y"] = self_xy
    pl[0]["body"] = body
    b.ball[0]["x"], b.ball[0]["y"] = ball_xy
    g = n_off
    pl[g]["x"], pl[g]["y"] = goalie_xy
    pl[g]["body"] = 180.0
    for k in range(1, n_off):          # other attackers far away, behind
        pl[k]["x"] = 0.0
        pl[k]["y"] = -30.0 + 5.0 * k
    for k in range(n_off + 1, n_off + n_def):
        pl[k]["x"] = 50.0
        pl[k]["y"] = 30.0 - 3.0 * k
    return b, b.field(0)


def generate(f, k=0):
    courses = new_dribble_buffer()
    n = short_dribble_courses(f, k, courses, False, 0.0, 0.0, 0.0, 0, 0)
    return courses, n


# --------------------------------------------------------------------------- libstdc++ std::sort

def test_std_sort_orders_ties_as_libstdcxx():
    # keys and the permutation g++ 12's std::sort gives for them (49 elements, 4 distinct keys)
    keys = np.array([2, 3, 0, 3, 1, 2, 0, 1, 1, 3, 2, 3, 1, 1, 1, 1, 2, 1, 3, 2, 2, 0, 1, 3, 3, 3, 2, 2, 0, 3, 1,
                     2, 2, 2, 1, 0, 0, 1, 1, 1, 1, 3, 0, 2, 0, 1, 0, 2, 2], dtype=float)
    expected = [28, 2, 42, 6, 21, 46, 35, 44, 36, 14, 30, 22, 34, 17, 15, 13, 12, 45, 37, 8, 7, 38, 4, 39, 40,
                20, 33, 32, 31, 27, 26, 0, 43, 19, 16, 10, 5, 47, 48, 41, 24, 29, 25, 23, 18, 11, 9, 3, 1]
    order = np.arange(49)
    std_sort_indices(keys, np.zeros(49), order, 49)
    assert list(order) == expected
    # the same order as two keys compared lexicographically (key // 2, then key % 2; the kick table's form)
    order = np.arange(49)
    std_sort_indices(keys // 2, keys % 2, order, 49)
    assert list(order) == expected
    # fewer than 16 elements: plain insertion sort (stable)
    keys = np.array([0, 1, 0, 0, 0, 1, 0, 1, 1, 1, 1, 1, 0, 1, 1, 0, 0, 1, 1, 0], dtype=float)
    order = np.arange(20)
    std_sort_indices(keys, np.zeros(20), order, 20)
    assert list(order) == [19, 2, 3, 4, 6, 16, 15, 0, 12, 10, 18, 17, 14, 13, 11, 9, 8, 7, 5, 1]


# --------------------------------------------------------------------------- generator and evaluator

# distances run by 1..4 full dashes from rest (accel 0.6, decay 0.4)
_RUN = (0.6, 1.44, 2.376, 3.3504)


def _hand_candidates(sx, sy, bx, by):
    """The short dribbles from rest with the ball at rest, no opponent within 20 m, far from the goal.

    Body 0: direction a * 22.5 deg needs no turn for a = 0 and one (a full 180-deg turn at
    speed 0) otherwise; the trap point is 0.525 m ahead of the self after n dashes; the kick
    must give first_vel = (trap - ball) / sum(0.94^i, i < 1 + turns + dashes), within power
    100 at the ball's kick rate, accel 2.7 and speed 3; the kicked ball must pass 0.485 m
    from the self. Returns (x, y, speed, n_turn, n_dash) in generation order.
    """
    rate = P.KICK_POWER_RATE * (1.0 - 0.25 * (math.hypot(bx - sx, by - sy) - 0.385) / 0.7
                                - 0.25 * abs(math.degrees(math.atan2(by - sy, bx - sx))) / 180.0)
    out = []
    for a in range(16):
        ang = math.radians(a * 22.5)
        n_turn = 0 if a == 0 else 1
        for n_dash in (4, 3, 2):
            d = _RUN[n_dash - 1] + 0.525
            tx = sx + d * math.cos(ang)
            ty = sy + d * math.sin(ang)
            term = sum(0.94 ** i for i in range(1 + n_turn + n_dash))
            vx = (tx - bx) / term
            vy = (ty - by) / term
            v = math.hypot(vx, vy)
            if v / rate > 100.0 or v > 2.7:
                continue
            if math.hypot(bx + vx - sx, by + vy - sy) < 0.485:
                continue
            out.append((tx, ty, v, n_turn, n_dash))
    return out


def _hand_value(x, y):
    return x + max(0.0, 40.0 - math.hypot(52.5 - x, y))


def test_generator_and_evaluator_match_a_hand_computation():
    b, f = scene((20.0, 5.0), (20.5, 5.0))
    courses, n = generate(f)
    hand = _hand_candidates(20.0, 5.0, 20.5, 5.0)
    assert n == len(hand)
    # sorted by distance to the goal centre
    hand.sort(key=lambda c: (c[0] - 52.5) ** 2 + c[1] ** 2)
    for i, (tx, ty, v, n_turn, n_dash) in enumerate(hand):
        assert courses[i, D_TX] == pytest.approx(tx, abs=1e-9)
        assert courses[i, D_TY] == pytest.approx(ty, abs=1e-9)
        assert courses[i, D_SPEED] == pytest.approx(v, abs=1e-9)
        assert (courses[i, D_KICK], courses[i, D_TURN], courses[i, D_DASH]) == (1, n_turn, n_dash)
    # the search keeps the first candidate strictly better than the current state and all before it
    current = _hand_value(20.5, 5.0)
    values = [_hand_value(c[0], c[1]) for c in hand]
    best, best_v = -1, current
    for i, v in enumerate(values):
        if v > best_v:
            best, best_v = i, v
    assert action_chain_graph_calculate(f, 0, courses, n) == best
    # straight ahead, four dashes: trap 3.3504 + 0.525 m ahead
    assert hand[best][:2] == pytest.approx((20.0 + 3.3504 + 0.525, 5.0))
    assert evaluate_state(f, 0, 20.5, 5.0, 0, 20.0, 5.0) == pytest.approx(current)


def test_dribble_kick_puts_the_ball_on_the_trap_point_in_one_plus_dashes_cycles():
    b, f = scene((20.0, 5.0), (20.5, 5.0))
    assert do_dribble(f, 0)
    p = b.players[0, 0]
    assert p["cmd"] == CMD_KICK
    # first speed 3.8754 - 0.5 over sum(0.94^i, i < 5); kick rate at 0.5 m straight ahead
    term = (1.0 - 0.94 ** 5) / 0.06
    speed = 3.3754 / term
    rate = P.KICK_POWER_RATE * (1.0 - 0.25 * (0.5 - 0.385) / 0.7)
    assert p["cmd_a"] == pytest.approx(speed / rate, abs=1e-3)
    assert p["cmd_b"] == pytest.approx(0.0)
    assert p["int_kind"] == INT_NORMAL_DRIBBLE
    assert list(p["int_i"][:3]) == [0, 4, 0]          # no turn, 4 dashes, queued at time 0
    assert tuple(p["int_f"][:2]) == pytest.approx((23.8754, 5.0))
    server.server_cycle(f)
    # released at the first speed, decayed once: inside the speeds HFO's dribbles show (0.6-0.9)
    released = math.hypot(b.ball[0]["vx"], b.ball[0]["vy"])
    assert released == pytest.approx(speed * 0.94, rel=1e-4)
    assert 0.6 < released < 0.9
    for _ in range(4):
        server.server_cycle(f)
    assert (b.ball[0]["x"], b.ball[0]["y"]) == pytest.approx((23.8754, 5.0), abs=2e-4)


def test_the_chosen_dribble_goes_around_the_goalie():
    b, f = scene((38.0, 0.0), (38.5, 0.0), goalie_xy=(44.0, 0.0))
    courses, n = generate(f)
    best = action_chain_graph_calculate(f, 0, courses, n)
    assert best >= 0
    tx, ty = courses[best, D_TX], courses[best, D_TY]
    # not straight at the goalie, and out of its catch area + a dash when the ball arrives
    assert abs(ty) > 1.0
    assert math.hypot(tx - 44.0, ty) > P.CATCHABLE_AREA + 1.0
    # the straight 3- and 4-dash dribbles (traps 2.9 and 3.9 m ahead) are rejected by checkOpponent
    for i in range(n):
        if abs(courses[i, D_TY]) < 1e-9:
            assert courses[i, D_DASH] == 2
    # the side dribbles from which the goal is open win the shoot bonus (1.5e6), the current state does not
    assert evaluate_state(f, 0, tx, ty, 0, tx, ty) > 1.0e6
    assert evaluate_state(f, 0, 38.5, 0.0, 0, 38.0, 0.0) < 1.0e6
    # mirror-image candidates tie exactly; std::sort puts the one at +y first here
    assert ty > 0.0
    assert do_dribble(f, 0)
    assert b.players[0, 0]["cmd"] == CMD_KICK
    assert tuple(b.players[0, 0]["int_f"][:2]) == pytest.approx((tx, ty))


def test_can_shoot_from_threshold_is_fixed_by_the_first_call():
    # from (40, 0) with the goalie 8 m ahead: the free angle beyond the goalie's hide angle
    # asin(1.2 / 8) = 8.6 deg is 27.5 - 8.6 = 18.9 deg at the posts: < 20, >= 15
    b, f = scene((40.0, 0.0), (40.5, 0.0), goalie_xy=(48.0, 0.0))
    assert not can_shoot_from(f, 0, True, 40.0, 0.0)
    assert b.players[0, 0]["csf_angle_thr"] == 20.0
    b, f = scene((40.0, 0.0), (40.5, 0.0), goalie_xy=(48.0, 0.0))
    can_shoot_from(f, 0, False, 0.0, 0.0)           # the agent's first call was for a teammate
    assert b.players[0, 0]["csf_angle_thr"] == 15.0
    assert can_shoot_from(f, 0, True, 40.0, 0.0)
    assert not can_shoot_from(f, 0, True, 30.0, 0.0)    # beyond 17 m


# --------------------------------------------------------------------------- the intention

def _names(cmd):
    return {CMD_NONE: "none", CMD_DASH: "dash", CMD_TURN: "turn", CMD_KICK: "kick"}[int(cmd)]


def test_intention_dashes_follow_the_ball_when_dribble_is_played_every_cycle():
    b, f = scene((20.0, 5.0), (20.5, 5.0))
    p = b.players[0, 0]
    story = []
    for _ in range(9):
        kickable = is_kickable(f, 0)
        do_dribble(f, 0)
        story.append((kickable, _names(p["cmd"]), int(p["int_i"][1])))
        if p["cmd"] == CMD_DASH:
            assert p["cmd_a"] == pytest.approx(100.0)     # full power (stamina is full), straight ahead
            assert p["cmd_b"] == 0.0
        server.server_cycle(f)
    # kick, then the queued dashes while the ball rolls ahead out of reach; kickable again
    # with one dash left: the search prefers a new kick (a farther trap point) and the
    # intention gives way to it
    assert story[:5] == [(True, "kick", 4), (False, "dash", 3), (False, "dash", 2), (False, "dash", 1),
                         (True, "kick", 4)]
    assert story[5:8] == [(False, "dash", 3), (False, "dash", 2), (False, "dash", 1)]
    assert story[8][:2] == (True, "kick")
    assert b.ball[0]["x"] > 26.0 and p["x"] > 25.0


def test_intention_is_dropped_after_a_cycle_without_dribble():
    b, f = scene((20.0, 5.0), (20.5, 5.0))
    p = b.players[0, 0]
    do_dribble(f, 0)
    server.server_cycle(f)
    # the agent plays something else this cycle (MOVE: here no body command at all)
    server.server_cycle(f)
    assert not is_kickable(f, 0)
    assert do_dribble(f, 0)                   # the default hold's True
    assert p["cmd"] == CMD_NONE               # stale intention finished; hold does nothing unkickable
    assert p["int_kind"] == INT_NONE


def test_queued_dribble_wins_the_search_and_dashes_at_full_power_even_when_the_intention_cancels():
    # the ball is kickable, the intention has no turn and 3 dashes left toward a far trap
    # point: it is re-proposed to the chain search ("queuedDribble") and beats the new kicks;
    # the intention's own dash check fails (next ball more than kickable_area - 0.1 to the
    # side) so doIntention returns False, but the chain keeps that search and its
    # Bhv_NormalDribble dashes anyway and queues the remaining 2 dashes
    b, f = scene((20.0, 5.0), (20.2, 5.99))
    p = b.players[0, 0]
    b.ball[0]["vx"] = 0.5
    b.game[0]["time"] = 10
    assert is_kickable(f, 0)
    p["int_kind"] = INT_NORMAL_DRIBBLE
    p["int_i"][:3] = (0, 3, 9)
    p["int_f"][:2] = (30.0, 5.0)
    courses = new_dribble_buffer()
    n = short_dribble_courses(f, 0, courses, True, 30.0, 5.0, 0.5, 0, 3)
    queued = [i for i in range(n) if courses[i, D_QUEUED] == 1.0]
    assert len(queued) == 1 and n > 1
    assert action_chain_graph_calculate(f, 0, courses, n) == queued[0]
    # the intention alone: it runs the search (kept for the chain), then its dash check fails
    b2, f2 = scene((20.0, 5.0), (20.2, 5.99))
    b2.ball[0]["vx"] = 0.5
    b2.game[0]["time"] = 10
    q = b2.players[0, 0]
    q["int_kind"] = INT_NORMAL_DRIBBLE
    q["int_i"][:3] = (0, 3, 9)
    q["int_f"][:2] = (30.0, 5.0)
    graph = np.zeros(3, dtype=np.int64)
    assert not intention_normal_dribble_execute(f2, 0, new_dribble_buffer(), graph)
    assert graph[0] == 1 and graph[2] >= 0
    assert list(q["int_i"][:2]) == [0, 0]           # cleared
    assert q["cmd"] == CMD_NONE
    # the whole action
    assert do_dribble(f, 0)
    assert p["cmd"] == CMD_DASH
    assert p["cmd_a"] == pytest.approx(100.0) and p["cmd_b"] == 0.0
    assert p["int_kind"] == INT_NORMAL_DRIBBLE
    assert list(p["int_i"][:3]) == [0, 2, 10]
    assert tuple(p["int_f"][:2]) == (30.0, 5.0)


def test_turn_to_forward_when_facing_backward():
    # body 180 deg, ball under the feet: Bhv_ChainAction turns toward (42, y / 2) before any dribble
    b, f = scene((20.0, 5.0), (19.5, 5.0), body=180.0)
    p = b.players[0, 0]
    assert do_dribble(f, 0)
    assert p["cmd"] == CMD_TURN
    want = math.degrees(math.atan2(2.5 - 5.0, 42.0 - 20.0)) - 180.0
    want = (want + 180.0) % 360.0 - 180.0
    assert p["cmd_a"] == pytest.approx(want, abs=1e-3)
    # an opponent within 4 m cancels the turn: the dribble goes on
    b, f = scene((20.0, 5.0), (19.5, 5.0), body=180.0, goalie_xy=(17.0, 5.0))
    do_dribble(f, 0)
    assert b.players[0, 0]["cmd"] == CMD_KICK
    assert b.players[0, 0]["int_kind"] == INT_NORMAL_DRIBBLE


def test_a_shot_of_the_preprocess_is_overwritten_by_the_dribble():
    # near the goal doShoot finds shoot courses and kicks (Bhv_StrictCheckShoot), but the
    # chain's dribble kick comes later in the cycle and replaces it; the shoot generation
    # still leaves its course memory (used by a later SHOOT with no course)
    b, f = scene((39.0, 4.0), (39.5, 4.0), goalie_xy=(52.0, -2.0))
    p = b.players[0, 0]
    assert do_dribble(f, 0)
    assert p["shoot_mem_speed"] > 1.0
    assert p["cmd"] == CMD_KICK and p["int_kind"] == INT_NORMAL_DRIBBLE
    server.server_cycle(f)
    assert math.hypot(b.ball[0]["vx"], b.ball[0]["vy"]) < 1.2        # a dribble, not a shot


def test_beyond_x_42_facing_the_goal_counts_as_facing_backward():
    # doTurnToForward measures the body against the point (42, 0): from (44, 4) that point is
    # 116.6 deg away from a body facing the goal, so the agent turns toward (42, 2) instead
    # of dribbling (no opponent within 4 m)
    b, f = scene((44.0, 4.0), (44.5, 4.0), goalie_xy=(52.0, -2.0))
    p = b.players[0, 0]
    assert do_dribble(f, 0)
    assert p["cmd"] == CMD_TURN
    assert p["cmd_a"] == pytest.approx(math.degrees(math.atan2(2.0 - 4.0, 42.0 - 44.0)), abs=1e-3)


def test_release_speeds_lie_where_hfo_measured_them():
    # HFO's dribbles leave the foot at 0.6-0.9 m/cycle (median 0.73) in the cycle after the kick
    rs = np.random.default_rng(3)
    speeds = []
    for _ in range(150):
        bx, by = rs.uniform(0.0, 45.0), rs.uniform(-27.0, 27.0)
        a = rs.uniform(-math.pi, math.pi)
        r = rs.uniform(0.3, 1.0)
        b, f = scene((bx - r * math.cos(a), by - r * math.sin(a)), (bx, by), body=rs.uniform(-180.0, 180.0))
        do_dribble(f, 0)
        p = b.players[0, 0]
        if p["cmd"] == CMD_KICK and p["int_kind"] == INT_NORMAL_DRIBBLE:
            server.server_cycle(f)
            speeds.append(math.hypot(b.ball[0]["vx"], b.ball[0]["vy"]))
    s = np.array(speeds)
    assert len(s) > 60
    q25, q50, q75 = np.percentile(s, [25, 50, 75])
    assert 0.6 < q25 and q75 < 0.9
    assert 0.68 < q50 < 0.78
    assert s.min() > 0.3 and s.max() < 1.2


def test_turn_to_forward_keeps_a_running_ball_then_turns():
    # facing backward with the ball rolling away: one kick keeps it 0.735 m from where the
    # self will be, an IntentionTurnTo is queued, and the next DRIBBLE turns
    b, f = scene((20.0, 5.0), (19.5, 5.0), body=180.0)
    b.ball[0]["vx"] = -0.8
    p = b.players[0, 0]
    assert do_dribble(f, 0)
    assert p["cmd"] == CMD_KICK
    assert p["int_kind"] == INT_TURN_TO
    assert tuple(p["int_f"][:2]) == pytest.approx((42.0, 2.5))
    server.server_cycle(f)
    assert is_kickable(f, 0)
    # the kept ball: 0.735 m from the self's position two cycles ahead (at rest: its position)
    bx = b.ball[0]["x"] + b.ball[0]["vx"]
    by = b.ball[0]["y"] + b.ball[0]["vy"]
    assert math.hypot(bx - p["x"], by - p["y"]) == pytest.approx(0.735, abs=0.02)
    assert do_dribble(f, 0)
    assert p["cmd"] == CMD_TURN


def test_believed_ball_velocity_is_zero_under_opponent_control():
    # an opponent at the ball and the agent out of reach: librcsc zeroes the ball velocity
    b, f = scene((20.0, 5.0), (23.0, 5.0), goalie_xy=(23.5, 5.0))
    b.ball[0]["vx"] = 0.7
    assert wm_ball_velocity(f, 0) == (0.0, 0.0)
    b, f = scene((20.0, 5.0), (20.5, 5.0), goalie_xy=(21.0, 5.0))      # the agent can kick too
    b.ball[0]["vx"] = 0.7
    assert wm_ball_velocity(f, 0) == (0.7, 0.0)
