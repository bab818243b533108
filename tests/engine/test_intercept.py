"""librcsc's InterceptTable, updateLastKicker and Body_Intercept2009 (hfo_sim.engine.intercept).

- against librcsc itself: ``intercept_reference.json`` holds random scenes (3 attackers and 1 or 2
  defenders, seen by attacker 7, the goalie and defender 2, with and without the server's noise
  parameters) with what librcsc as HFO pins it answered (the whole InterceptTable with its
  InterceptInfo list, Body_Intercept2009's command; Body_GoToPoint2010 / Body_StopDash /
  Body_TurnTo* for test_movement.py), produced by an offline librcsc PlayerAgent fed fullstate
  messages (the harness is not part of the project);
- physics: the predicted reach cycles against what the server does when the player runs
  Body_Intercept every cycle (noise off), hand-made scenes for the fastest players, the goalie's
  catch mode, the last-kicker belief and the caching.
"""

import json
import math
import os

import numpy as np
import pytest

from hfo_sim.engine import frame as FR
from hfo_sim.engine import intercept as I
from hfo_sim.engine import params as P
from hfo_sim.engine import server, world
from hfo_sim.engine import strategy as S
from hfo_sim.engine.state import CMD_DASH, CMD_TURN, INFO_NORMAL, Batch


def scene(n_off, n_def, players, ball, ball_vel=(0.0, 0.0)):
    """Players given as (x, y, body) or None (disabled), noise off."""
    b = Batch(1, n_off, n_def, noise=False)
    pl = b.players[0]
    for k, v in enumerate(players):
        if v is None:
            pl[k]["enabled"] = False
        else:
            pl[k]["x"], pl[k]["y"], pl[k]["body"] = v
    b.ball[0]["x"], b.ball[0]["y"] = ball
    b.ball[0]["vx"], b.ball[0]["vy"] = ball_vel
    b.game[0]["prev_bx"], b.game[0]["prev_by"] = ball      # inside the HFO area: no referee end
    return b, b.field(0)


def believe_last_kicker(b, k, side):
    """Set what agent k believes kicked last, as if its world model had updated it this cycle."""
    p = b.players[0, k]
    p["last_kicker_side"] = side
    p["lk_time"] = b.game[0]["time"]
    p["lk_ball_x"], p["lk_ball_y"] = b.ball[0]["x"], b.ball[0]["y"]


def infos(b, f, k):
    n = I.self_cache_size(f, k)
    return b.intercept_info[0, k, :n]


def step(f):
    """One server cycle without the referee (the scenes may lie outside the HFO half)."""
    server.apply_commands(f)
    server.move_objects(f)
    f.game["time"] += 1
    server.update_stamina(f)


def intercept_until_kickable(f, k, max_cycles=60):
    """k runs Body_Intercept every cycle; the cycle at which it can kick the ball (-1: never)."""
    for c in range(max_cycles):
        if world.is_kickable(f, k):
            return c
        S.update_lines(f, k)                # the world model's lines, every cycle before deciding
        I.body_intercept(f, k)
        step(f)
    return -1


# --------------------------------------------------------------------------- self reach

def test_kickable_ball_gives_reach_zero_and_no_self_cache():
    b, f = scene(1, 1, [(0.0, 0.0, 0.0), None], (0.6, 0.3), (0.5, 0.0))
    assert I.self_reach_cycle(f, 0) == 0
    assert I.self_cache_size(f, 0) == 0


def test_ball_arriving_next_to_a_standing_player_needs_no_dash():
    # next cycle the ball is 0.9 m away (< 1.085 - 0.15 - noise): no dash, one "turn" cycle
    b, f = scene(1, 1, [(0.0, 0.0, 0.0), None], (1.3, 0.0), (-0.4, 0.0))
    assert I.self_reach_cycle(f, 0) == 1
    first = infos(b, f, 0)[0]
    assert (first["turn"], first["dash"], first["mode"]) == (1, 0, INFO_NORMAL)
    assert first["ball_dist"] == pytest.approx(0.9)
    # Body_Intercept only turns to the face point (here (50.5, 0) straight ahead: a null turn)
    I.body_intercept(f, 0)
    assert b.players[0, 0]["cmd"] == CMD_TURN
    step(f)
    assert world.is_kickable(f, 0)


def test_ball_rolling_toward_a_player_is_reached_in_the_predicted_cycles():
    b, f = scene(1, 1, [(0.0, 0.0, 0.0), None], (10.0, 0.0), (-1.5, 0.0))
    reach = I.self_reach_cycle(f, 0)
    assert 3 <= reach <= 6
    assert abs(intercept_until_kickable(f, 0) - reach) <= 1


def test_ball_moving_away_faster_than_the_player_gives_a_large_reach():
    b, f = scene(1, 1, [(0.0, 0.0, 0.0), None], (2.0, 0.0), (2.5, 0.0))
    reach = I.self_reach_cycle(f, 0)
    assert reach > I.MAX_CYCLE          # beyond the ball cache: the final-point estimate
    got = intercept_until_kickable(f, 0, 80)
    assert got > 20                     # the player only gets it after the ball slowed down


def test_self_cache_is_sorted_by_reach_then_turns():
    rs = np.random.default_rng(5)
    for _ in range(20):
        b, f = scene(1, 1, [(rs.uniform(-5, 5), rs.uniform(-5, 5), rs.uniform(-180, 180)), None],
                     (0.0, 0.0), (rs.uniform(-1.5, 1.5), rs.uniform(-1.5, 1.5)))
        if world.is_kickable(f, 0):
            continue
        inf = infos(b, f, 0)
        key = [(int(r["turn"] + r["dash"]), int(r["turn"])) for r in inf]
        assert len(key) > 0 and key == sorted(key)
        first_normal = [r["turn"] + r["dash"] for r in inf if r["mode"] == INFO_NORMAL]
        if inf[0]["mode"] == INFO_NORMAL:
            assert I.self_reach_cycle(f, 0) == first_normal[0]


def test_goalie_uses_the_catchable_area_after_an_opponent_kick():
    # the defense goalie (slot 1) in its own frame, our goal at x = -52.5; the ball 1.1 m away at rest
    for last_kicker, catch in ((1, True), (0, True), (-1, False)):
        b, f = scene(1, 1, [(20.0, 20.0, 0.0), (-50.0, 0.0, 0.0)], (-48.9, 0.0))
        believe_last_kicker(b, 1, last_kicker)
        first = infos(b, f, 1)[0]
        if catch:       # within catchable_area 1.3 - 0.15: no dash needed
            assert (first["turn"], first["dash"]) == (1, 0)
        else:           # kickable_area 1.085 - 0.15 < 1.1: a dash toward it
            assert (first["turn"], first["dash"]) == (0, 1)


# --------------------------------------------------------------------------- teammates and opponents

def test_fastest_teammate_and_opponent_on_a_hand_made_scene():
    # 3 attackers at 8, 3.2 and 6 m from the ball at rest, one defender at 5.4 m
    b, f = scene(3, 1, [(-8.0, 0.0, 0.0), (3.0, 1.0, 0.0), (0.0, 6.0, 0.0), (5.0, -2.0, 180.0)], (0.0, 0.0))
    assert I.fastest_teammate(f, 0) == 1
    assert I.second_teammate(f, 0) == 2
    assert I.teammate_reach_cycle(f, 0) < I.second_teammate_reach_cycle(f, 0) < 1000
    assert I.fastest_opponent(f, 0) == 3
    assert I.teammate_reach_cycle(f, 0) < I.opponent_reach_cycle(f, 0) < I.self_reach_cycle(f, 0)
    # the teammates' view: slot 1 is its own self; slot 0 is not the fastest for anyone
    assert I.fastest_teammate(f, 1) == 2 and I.second_teammate(f, 1) == 0
    assert I.fastest_teammate(f, 2) == 1
    # the defender has no teammate; its fastest opponent is the attacker nearest the ball
    assert I.fastest_teammate(f, 3) == -1 and I.teammate_reach_cycle(f, 3) == 1000
    assert I.fastest_opponent(f, 3) == 1
    assert I.opponent_reach_cycle(f, 3) == I.teammate_reach_cycle(f, 0)   # the same prediction of slot 1


def test_own_goalie_is_not_a_fastest_teammate_but_an_opponent_goalie_is():
    # defense: goalie (slot 1) next to the ball, defender (slot 2) farther
    b, f = scene(1, 2, [(30.0, 10.0, 0.0), (45.0, 0.0, 0.0), (38.0, 5.0, 0.0)], (43.0, 0.0))
    assert I.fastest_teammate(f, 2) == -1
    assert I.teammate_reach_cycle(f, 2) == 1000
    assert I.goalie_reach_cycle(f, 2) < I.self_reach_cycle(f, 2)
    assert I.fastest_opponent(f, 0) == 1                 # the attacker sees the goalie as the fastest


def test_kickable_teammate_and_opponent_give_reach_zero():
    b, f = scene(2, 1, [(0.0, 0.0, 0.0), (10.5, 0.0, 0.0), (20.0, 0.0, 0.0)], (11.5, 0.0))
    assert I.teammate_reach_cycle(f, 0) == 0 and I.fastest_teammate(f, 0) == 1
    # the opponent at 8.5 m from the ball: not kickable for anybody's test
    assert I.opponent_reach_cycle(f, 0) > 0
    # an opponent 1.2 m from the ball (> 1.085) counts as kickable for a viewer 5 m away:
    # 1.085 + min(0.25, 0.02 * 5) + min(0.25, 0.02 * 6.2) = 1.309
    b, f = scene(1, 1, [(-5.0, 0.0, 0.0), (1.2, 0.0, 180.0)], (0.0, 0.0), (1.0, 0.0))
    assert world.exist_kickable_opponent(f, 0)
    assert I.opponent_reach_cycle(f, 0) == 0 and I.fastest_opponent(f, 0) == 1
    # and the viewer's world model then holds the ball still (setOpponentControlEffect)
    assert S.wm_ball_velocity(f, 0) == (0.0, 0.0)
    assert (b.intercept[0, 0]["ball_vx"], b.intercept[0, 0]["ball_vy"]) == (0.0, 0.0)
    # but not for a viewer 1.1 m from the ball: 1.085 + 0.022 + 0.046 = 1.153 < 1.2
    b, f = scene(1, 1, [(-1.1, 0.0, 0.0), (1.2, 0.0, 180.0)], (0.0, 0.0), (1.0, 0.0))
    assert not world.exist_kickable_opponent(f, 0)
    assert S.wm_ball_velocity(f, 0) == (1.0, 0.0)
    assert I.opponent_reach_cycle(f, 0) > 0


# --------------------------------------------------------------------------- last kicker

def test_last_kicker_follows_kicks_and_a_ball_bouncing_off_a_player():
    # attacker 0 watches; attacker 1 next to the ball, the defender far away
    b, f = scene(2, 1, [(-20.0, 0.0, 0.0), (0.0, -0.7, 90.0), (30.0, 0.0, 180.0)], (0.0, 0.0))
    pl = b.players[0]
    for k in range(3):
        I.update_last_kicker(f, k)
    assert list(pl["last_kicker_side"]) == [0, 0, 0]          # the ball at rest: nothing changed
    # attacker 1 kicks the ball toward the defender: everybody sees the offense kick it
    world.command_kick(f, 1, 100.0, -90.0)
    step(f)
    assert pl[1]["kicked"]
    for k in range(3):
        assert I.update_last_kicker(f, k) == 1
    # the ball rolls into the defender's body and bounces off; but once the defender can kick it, the
    # watchers' world model holds the ball still (opponent control), so the bounce goes unnoticed
    for _ in range(40):
        step(f)
        for k in range(3):
            I.update_last_kicker(f, k)
        if b.ball[0]["vx"] < 0.0:
            break
    assert b.ball[0]["vx"] < 0.0
    assert pl[0]["last_kicker_side"] == 1
    # a second call in the same cycle changes nothing (the ball record is this cycle's)
    assert I.update_last_kicker(f, 0) == 1


def test_last_kicker_is_the_player_the_ball_bounced_off():
    # the ball rolls into attacker 1; attacker 0 believed the defense kicked last
    b, f = scene(2, 1, [(-20.0, 0.0, 0.0), (10.0, 0.0, 180.0), (30.0, 20.0, 180.0)], (5.0, 0.0), (1.0, 0.0))
    pl = b.players[0]
    for k in range(3):
        believe_last_kicker(b, k, -1)
        pl[k]["lk_ball_vx"] = 1.0
    for _ in range(20):
        step(f)
        for k in range(3):
            I.update_last_kicker(f, k)
        if b.ball[0]["vx"] < 0.0:
            break
    assert b.ball[0]["vx"] < 0.0                           # bounced
    assert pl[0]["last_kicker_side"] == 1                 # attacker 1 was clearly nearest: "our" kick
    assert pl[2]["last_kicker_side"] == -1                # the defender: an opponent controlled it, unchanged
    assert pl[1]["last_kicker_side"] == -1                # attacker 1 never credits itself (self is skipped)


def test_last_kicker_is_our_side_after_our_own_kick():
    b, f = scene(1, 1, [(0.0, 0.0, 0.0), (30.0, 0.0, 180.0)], (0.7, 0.0))
    believe_last_kicker(b, 0, -1)
    world.command_kick(f, 0, 50.0, 0.0)
    step(f)
    assert I.update_last_kicker(f, 0) == 1
    # the goalie (slot 1) is 30 m away: for it too the ball's change comes from an opponent kicker
    assert I.update_last_kicker(f, 1) == 1


# --------------------------------------------------------------------------- caching

def test_table_is_reused_in_a_cycle_and_recomputed_when_the_field_changes():
    b, f = scene(1, 1, [(0.0, 0.0, 0.0), (30.0, 0.0, 0.0)], (10.0, 0.0), (-1.5, 0.0))
    r0 = I.self_reach_cycle(f, 0)
    assert b.intercept[0, 0]["valid"] and not b.intercept[0, 1]["valid"]
    b.intercept[0, 0]["self_reach"] = 77                 # a reused table is not recomputed
    assert I.self_reach_cycle(f, 0) == 77
    b.ball[0]["vx"] = -1.4                              # an edited scene is
    assert I.self_reach_cycle(f, 0) == r0
    I.update_intercept_all(f)
    assert b.intercept[0]["valid"].all()
    step(f)                                             # the next cycle is
    assert not I.self_reach_cycle(f, 0) == 77
    assert b.intercept[0, 0]["valid"] and not b.intercept[0, 1]["valid"]




def test_frozen_tables_skip_the_snapshot_until_thawed():
    b, f = scene(1, 1, [(0.0, 0.0, 0.0), (30.0, 0.0, 0.0)], (10.0, 0.0), (-1.5, 0.0))
    I.freeze_tables(f)                                  # the snapshot is compared once, here
    r0 = I.self_reach_cycle(f, 0)
    b.ball[0]["vx"] = -0.2                              # a change inside the frozen phase is not seen
    assert I.self_reach_cycle(f, 0) == r0
    I.thaw_tables(f)                                    # after it, the next query compares again
    r1 = I.self_reach_cycle(f, 0)
    assert r1 != r0
    fresh_b, fresh_f = scene(1, 1, [(0.0, 0.0, 0.0), (30.0, 0.0, 0.0)], (10.0, 0.0), (-0.2, 0.0))
    assert r1 == I.self_reach_cycle(fresh_f, 0)


def test_a_cycle_leaves_the_tables_thawed():
    from hfo_sim.engine import play

    b, f = scene(1, 1, [(0.0, 0.0, 0.0), (30.0, 0.0, 0.0)], (10.0, 0.0), (-1.5, 0.0))
    m = Batch(1, 1, 1, noise=False).field(0)
    play.play_cycle(f, m, np.full(1, play.MOVE, dtype=np.int64))
    assert not b.game[0]["ic_frozen"] and not m.game["ic_frozen"]
# --------------------------------------------------------------------------- Body_Intercept

def random_scene(rs, toward_minus_x=False):
    """One attacker and a ball 1.5 to 15 m away moving at up to 2.5 m/cycle (the defender disabled)."""
    bx, by = rs.uniform(-20, 20), rs.uniform(-15, 15)
    speed, th = rs.uniform(0.0, 2.5), rs.uniform(-math.pi, math.pi)
    if toward_minus_x:
        th = rs.uniform(0.5 * math.pi, 1.5 * math.pi)
    d, a = rs.uniform(1.5, 15.0), rs.uniform(-math.pi, math.pi)
    b, f = scene(1, 1, [(bx + d * math.cos(a), by + d * math.sin(a), rs.uniform(-180, 180)), None],
                 (bx, by), (speed * math.cos(th), speed * math.sin(th)))
    sv, sa = rs.uniform(0.0, 0.5), rs.uniform(-math.pi, math.pi)
    b.players[0, 0]["vx"], b.players[0, 0]["vy"] = sv * math.cos(sa), sv * math.sin(sa)
    return b, f


@pytest.mark.parametrize("toward_minus_x", [False, True])
def test_body_intercept_reaches_the_ball_when_the_self_reach_cycle_says(toward_minus_x):
    """Predicted self reach vs. the cycle Body_Intercept (every cycle, noise off) makes the ball kickable.

    Only scenes the ball cache covers (reach <= 30; beyond, the source's final-point
    estimate is coarse). Body_Intercept may pick a later, better trap than the fastest
    (getBestIntercept's attacker type chases a ball moving toward x = +52.5 as far forward
    as it can), so balls moving toward -x match more closely.
    """
    rs = np.random.default_rng(11 if toward_minus_x else 12)
    diffs = []
    while len(diffs) < 150:
        b, f = random_scene(rs, toward_minus_x)
        reach = I.self_reach_cycle(f, 0)
        if reach > I.MAX_CYCLE:
            continue
        got = intercept_until_kickable(f, 0)
        assert got >= 0
        diffs.append(got - reach)
    diffs = np.array(diffs)
    within_one = np.mean(np.abs(diffs) <= 1)
    assert within_one >= (0.97 if toward_minus_x else 0.9), np.unique(diffs, return_counts=True)


def test_body_intercept_turns_to_the_face_point_while_the_ball_comes():
    b, f = scene(1, 1, [(0.0, 0.0, 0.0), None], (1.3, 0.0), (-0.4, 0.0))
    I.body_intercept(f, 0, True, 0.0, 20.0)
    p = b.players[0, 0]
    assert p["cmd"] == CMD_TURN and p["cmd_a"] == pytest.approx(90.0)


def test_body_intercept_goes_to_a_kickable_opponent_ahead_of_us():
    # an opponent with the ball 1 m ahead of us and farther from our goal: step onto its next position
    b, f = scene(1, 1, [(-10.0, 0.0, 0.0), (-9.0, 0.0, 180.0)], (-8.5, 0.0))
    assert I.body_intercept(f, 0)
    assert (b.players[0, 0]["cmd"], b.players[0, 0]["cmd_a"], b.players[0, 0]["cmd_b"]) == (CMD_DASH, 100.0, 0.0)


def test_body_intercept_when_already_kickable_turns_toward_the_ball_final_point():
    b, f = scene(1, 1, [(0.0, 0.0, 0.0), None], (0.5, 0.0), (0.0, 0.6))
    I.body_intercept(f, 0)
    p = b.players[0, 0]
    # the default InterceptInfo (10000 turns): turn toward the ball's final point (0.5, 10)
    final_angle = math.degrees(math.atan2(0.6 / (1.0 - P.BALL_DECAY), 0.5))
    assert p["cmd"] == CMD_TURN and p["cmd_a"] == pytest.approx(final_angle, abs=1e-3)


def test_tired_player_has_no_normal_solution_and_goes_to_the_ball_final_point():
    # with 2450 stamina, even the recovery-saving dashes take stamina to 2400, where recovery starts to
    # fall (canReachAfterDash keeps stamina >= 2400, not > 2400): every solution is EXHAUST, and the
    # table's loop stops at that first entry, so selfReachCycle stays 1000 (the source's quirk)
    b, f = scene(1, 1, [(0.0, 0.0, 0.0), None], (8.0, 0.0), (0.3, 0.0))
    b.players[0, 0]["stamina"] = 2450.0
    assert I.self_reach_cycle(f, 0) == 1000
    assert I.self_exhaust_reach_cycle(f, 0) < 1000
    assert all(r["mode"] != INFO_NORMAL for r in infos(b, f, 0))
    assert I.body_intercept(f, 0)
    p = b.players[0, 0]
    # Body_GoToPoint(final point, 2 m, 100) saving recovery: power 2450 - 2401
    assert (p["cmd"], p["cmd_a"], p["cmd_b"]) == (CMD_DASH, pytest.approx(49.0), 0.0)
    b.players[0, 0]["stamina"] = 8000.0
    assert I.self_reach_cycle(f, 0) < 1000


# --------------------------------------------------------------------------- against librcsc itself

REFERENCE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "intercept_reference.json")
VIEW_SLOT = {"l7": 0, "r1g": 3, "r2": 4}       # attacker 7, the goalie, defender 2 (3 attackers, then defense)


def reference_field(case):
    """The Batch of a reference case, in the viewer's own frame (the defense's mirrored), with the
    reference's own memory-dependent beliefs (last kicker, offside line) set for the viewer."""
    b = Batch(1, 3, case["n_def"], noise=bool(case["noise"]))
    pl = b.players[0]
    for i, (x, y, vx, vy, body, st, ef, rc, cap) in enumerate(case["players"]):
        p = pl[i]
        p["x"], p["y"], p["vx"], p["vy"], p["body"] = x, y, vx, vy, body
        p["stamina"], p["effort"], p["recovery"], p["capacity"] = st, ef, rc, cap
        p["kicked"] = bool(case["kicked"][i])
    b.ball[0]["x"], b.ball[0]["y"], b.ball[0]["vx"], b.ball[0]["vy"] = case["ball"]
    if case["view"] != "l7":
        m = Batch(1, 3, case["n_def"], noise=bool(case["noise"]))
        FR.mirror_into(b.field(0), m.field(0))
        b = m
    k = VIEW_SLOT[case["view"]]
    believe_last_kicker(b, k, case["ref"]["last_kicker"])
    b.players[0, k]["their_defense_line_x"] = case["ref"]["offside_x"]
    return b, b.field(0), k


def test_matches_librcsc_on_reference_scenes():
    """librcsc's own InterceptTable and Body_Intercept2009 answers for random scenes (3 attackers, 1 or 2
    defenders, viewed by attacker 7, the goalie and defender 2, with and without the noise parameters):
    every reach cycle, fastest player, InterceptInfo and command is the same.

    intercept_reference.json was produced by librcsc built as HFO pins it (an offline PlayerAgent fed
    fullstate messages); the harness is not part of the project.
    """
    with open(REFERENCE) as fo:
        cases = json.load(fo)["cases"]
    n = 0
    for case in cases:
        task, ref = case["task"], case["ref"]
        if task[0] not in ("table", "intercept"):
            continue
        b, f, k = reference_field(case)
        assert S.wm_ball_velocity(f, k) == pytest.approx(tuple(ref["ball_vel"]), abs=1e-12)
        if task[0] == "table":
            t = b.intercept[0, k]
            I.update_intercept(f, k)
            reach = [t[name] for name in ("self_reach", "self_exhaust_reach", "mate_reach", "second_mate_reach",
                                          "goalie_reach", "opp_reach", "second_opp_reach")]
            assert reach == ref["reach"], case
            assert [t[name] for name in ("fastest_mate", "second_mate", "fastest_opp", "second_opp")] == ref["slots"]
            assert I.self_cache_size(f, k) == len(ref["info"])     # the whole list (completed on demand)
            for r, e in zip(infos(b, f, k), ref["info"]):
                assert (r["mode"], r["turn"], r["dash"]) == tuple(e[:3])
                mine = [r["power"], r["angle"], r["self_x"], r["self_y"], r["ball_dist"], r["stamina"]]
                assert mine == pytest.approx(e[3:], rel=1e-9, abs=1e-9)
            assert [world.exist_kickable_teammate(f, k), world.exist_kickable_opponent(f, k)] == [bool(v) for v in
                                                                                           ref["exist_kickable"]]
        else:
            save, valid, fx, fy = task[1:]
            if not valid:
                fx = fy = I.NO_FACE
            executed = I.body_intercept(f, k, bool(save), fx, fy)
            p = b.players[0, k]
            name = {CMD_DASH: "dash", CMD_TURN: "turn"}.get(int(p["cmd"]), "none")
            assert [int(executed), name] == ref["cmd"][:2], case
            assert p["cmd_a"] == pytest.approx(ref["cmd"][2], abs=1e-9)
            if name == "dash":
                assert p["cmd_b"] == pytest.approx(ref["cmd"][3], abs=1e-9)
        n += 1
    assert n >= 100
