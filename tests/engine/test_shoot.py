"""SHOOT: agent2d's ShootGenerator and Agent::doSmartKick (hfo_sim.engine.shoot, field_analyzer)."""

import math

import numpy as np
import pytest

from hfo_sim.engine import params as P
from hfo_sim.engine import server
from hfo_sim.engine import shoot as S
from hfo_sim.engine.field_analyzer import estimate_min_reach_cycle, predict_player_turn_cycle
from hfo_sim.engine.kicking import smart_kick
from hfo_sim.engine.rng import seed_stream
from hfo_sim.engine.state import CMD_KICK, CMD_NONE, Batch
from hfo_sim.engine.trial import reset_field


def scene(kicker_x, kicker_y=0.0, goalie=(52.0, 0.0), n_def=1, ball_dx=0.6):
    """One attacker (slot 0) with the ball 0.6 m in front of it (body 0), the goalie (slot 1)."""
    B = Batch(1, 1, n_def, noise=False)
    pl = B.players[0]
    pl[0]["x"], pl[0]["y"], pl[0]["body"] = kicker_x, kicker_y, 0.0
    if n_def:
        pl[1]["x"], pl[1]["y"], pl[1]["body"] = goalie[0], goalie[1], 180.0
    B.ball[0]["x"], B.ball[0]["y"] = kicker_x + ball_dx, kicker_y
    return B


def courses_of(B, consider=False):
    buf = S.new_course_buffer()
    n = S.shoot_courses(B.field(0), 0, consider, buf)
    return buf[:n].copy()


# --------------------------------------------------------------------------- field analyzer

def test_estimate_min_reach_cycle_hand_values():
    # ball leaves (0, 0) along +x; a player 3.5 m to the side needs floor(3.5 / 1.0) = 3 cycles
    # (real_speed_max of the default type: min(100 * 0.006 / 0.6, 1.05) = 1.0)
    assert P.REAL_SPEED_MAX == 1.0
    assert estimate_min_reach_cycle(5.0, 3.5, P.REAL_SPEED_MAX, 0.0, 0.0, 0.0) == 3
    # more than 1 m behind the start: never
    assert estimate_min_reach_cycle(-1.5, 0.0, P.REAL_SPEED_MAX, 0.0, 0.0, 0.0) == -1
    # on the line: at least one cycle
    assert estimate_min_reach_cycle(4.0, 0.2, P.REAL_SPEED_MAX, 0.0, 0.0, 0.0) == 1
    # the same player seen along a course turned by 90 degrees: lateral offset is now 5 m
    assert estimate_min_reach_cycle(5.0, 3.5, P.REAL_SPEED_MAX, 0.0, 0.0, 90.0) == 5
    # a slower player (0.7 m/cycle): floor(3.5 / 0.7) = 5
    assert estimate_min_reach_cycle(5.0, 3.5, 0.7, 0.0, 0.0, 0.0) == 5


def test_predict_player_turn_cycle_hand_values():
    # at rest one max turn (180 deg) covers 90 deg
    assert predict_player_turn_cycle(0.0, 0.0, 10.0, 90.0, 1.0, True) == 1
    # at 0.5 m/cycle: 180/3.5 = 51.4 deg, then (speed 0.2) 180/2 = 90 deg -> two turns
    assert predict_player_turn_cycle(0.0, 0.5, 10.0, 90.0, 1.0, True) == 2
    # a near target behind: back dash, |170 - 180| = 10 < asin(1/3) = 19.5 -> no turn
    assert predict_player_turn_cycle(0.0, 0.0, 3.0, 170.0, 1.0, True) == 0
    # the same without back dash needs a turn
    assert predict_player_turn_cycle(0.0, 0.0, 3.0, 170.0, 1.0, False) == 1
    # within dist_thr: margin 180, never turns
    assert predict_player_turn_cycle(0.0, 0.0, 0.5, 179.0, 1.0, False) == 0


# --------------------------------------------------------------------------- generator

def test_courses_from_10m_avoid_the_goalie_and_best_is_score_cmp():
    B = scene(42.0)
    c = courses_of(B)
    assert len(c) > 0
    # the goalie stands on the line at y = 0: no course aims within 1.5 m of it
    assert np.all(np.abs(c[:, S.C_TY]) > 1.5)
    # every course targets the goal mouth, inside the posts less the margin
    assert np.all(c[:, S.C_TX] == P.PITCH_HALF_LENGTH)
    assert np.all(np.abs(c[:, S.C_TY]) < P.GOAL_HALF_WIDTH - 0.6)
    assert np.all((c[:, S.C_SPEED] >= 1.5) & (c[:, S.C_SPEED] <= P.BALL_SPEED_MAX))
    # ScoreCmp + min_element: the first course of the highest score
    best = S.best_course(c, len(c))
    assert best == int(np.argmax(c[:, S.C_SCORE]))
    assert np.all(c[:best, S.C_SCORE] < c[best, S.C_SCORE])
    # symmetric scene: the mirror course has the same score, the first one (y < 0) wins
    assert c[best, S.C_TY] < 0.0
    assert np.any(np.isclose(c[:, S.C_TY], -c[best, S.C_TY]) & np.isclose(c[:, S.C_SCORE], c[best, S.C_SCORE]))
    # the generation is remembered: its FIRST course (not the best)
    p = B.players[0, 0]
    assert (p["shoot_mem_x"], p["shoot_mem_y"], p["shoot_mem_speed"]) == (c[0, S.C_TX], c[0, S.C_TY], c[0, S.C_SPEED])
    assert best != 0


def test_a_goalie_in_the_way_is_caught():
    """A course straight at a goalie standing in the path is rejected (maybeGoalieCatch)."""
    B = scene(42.0, goalie=(47.0, 0.0))
    c = courses_of(B)
    assert np.all(np.abs(c[:, S.C_ANGLE]) > 5.0)


def test_evaluate_courses_hand_computed():
    """evaluateCourses on two hand-made courses (ball at (42.6, 0), goalie at (52, 0) -> goalie angle 0)."""
    B = scene(42.0)
    f = B.field(0)
    fbx, fby = 42.6, 0.0
    buf = S.new_course_buffer()
    # course 0: to (52.5, -5), one kick, goalie and opponents never reach
    a0 = math.degrees(math.atan2(-5.0, 52.5 - fbx))
    buf[0, [S.C_TX, S.C_TY, S.C_ANGLE, S.C_GOALIE_NEVER, S.C_OPP_NEVER, S.C_KICK_STEP]] = [52.5, -5.0, a0, 1, 1, 1]
    # course 1: to (52.5, 2), three kicks, the goalie may reach
    a1 = math.degrees(math.atan2(2.0, 52.5 - fbx))
    buf[1, [S.C_TX, S.C_TY, S.C_ANGLE, S.C_GOALIE_NEVER, S.C_OPP_NEVER, S.C_KICK_STEP]] = [52.5, 2.0, a1, 0, 1, 3]
    S.evaluate_courses(f, 0, fbx, fby, buf, 2)
    # by hand: base 1 + 50 + 100 + 100 = 251; goalie_rate = 1 - exp(-a0^2 / 2); target 11.2 m away
    # (> 8 m): y_rate = exp(-(5 - 4)^2 / (2 * 5.51^2))
    s0 = 251.0 * (1.0 - math.exp(-(a0 ** 2) / 2.0)) * math.exp(-1.0 / (2.0 * 5.51 ** 2))
    # course 1: 1 + 100 = 101; variance 100; 10.0 m away but |y| = 2 < 4 -> y_rate 1
    s1 = 101.0 * (1.0 - math.exp(-(a1 ** 2) / 200.0))
    assert buf[0, S.C_SCORE] == pytest.approx(s0, rel=1e-12)
    assert buf[1, S.C_SCORE] == pytest.approx(s1, rel=1e-12)
    assert s0 == pytest.approx(246.90, abs=0.01) and s1 == pytest.approx(48.39, abs=0.01)
    assert S.best_course(buf, 2) == 0


def test_consider_shot_distance_limits_to_30m():
    # no defenders: every target is free
    B = scene(21.0, n_def=0)          # 31.5 m from the goal centre
    assert len(courses_of(B, consider=True)) == 0
    c = courses_of(B, consider=False)
    assert len(c) == S.DIST_DIVS      # first speed of every target is safe: one course each
    B = scene(23.0, n_def=0)          # 29.5 m
    assert len(courses_of(B, consider=True)) == S.DIST_DIVS


def test_unreachable_goal_counts_as_one_step_course():
    """From more than 50 m the ball never reaches the goal: calc_length_geom_series gives -1,
    ceil(-1) <= 1, and the source keeps the course as a one-step shot without any check."""
    B = scene(0.0)
    c = courses_of(B)
    assert len(c) == S.DIST_DIVS
    assert np.all(c[:, S.C_STEP] == 1) and np.all(c[:, S.C_SPEED] == P.BALL_SPEED_MAX)


def test_ball_out_of_reach_gives_no_course():
    B = scene(42.0, ball_dx=20.0)
    B.ball[0]["x"], B.ball[0]["y"] = 30.0, 20.0
    assert len(courses_of(B)) == 0


# --------------------------------------------------------------------------- doSmartKick

def same_kick_as(B, tx, ty, speed):
    """The command smart_kick(tx, ty, speed, speed * 0.99, 3) writes on a copy of B's field."""
    B2 = Batch(1, B.n_off, B.n_def, noise=False)
    B2.players[:] = B.players
    B2.ball[:] = B.ball
    B2.game[:] = B.game
    smart_kick(B2.field(0), 0, tx, ty, speed, speed * 0.99, 3)
    p = B2.players[0, 0]
    return p["cmd"], p["cmd_a"], p["cmd_b"]


def assert_same_command(p, expected):
    """The same command up to rounding (the kernels compiled into do_smart_kick may differ in the last bits)."""
    assert p["cmd"] == expected[0]
    assert p["cmd_a"] == pytest.approx(expected[1], abs=1e-9)
    assert p["cmd_b"] == pytest.approx(expected[2], abs=1e-9)


def test_do_smart_kick_kicks_the_best_course():
    B = scene(42.0)
    c = courses_of(scene(42.0))
    best = c[S.best_course(c, len(c))]
    expected = same_kick_as(B, best[S.C_TX], best[S.C_TY], best[S.C_SPEED])
    assert S.do_smart_kick(B.field(0), 0)
    p = B.players[0, 0]
    assert_same_command(p, expected)
    assert p["cmd"] == CMD_KICK
    server.server_cycle(B.field(0))
    b = B.ball[0]
    ang = math.degrees(math.atan2(b["vy"], b["vx"]))
    assert ang == pytest.approx(best[S.C_ANGLE], abs=3.0)


def test_far_from_goal_kicks_toward_the_remembered_first_course():
    B = scene(42.0)
    f = B.field(0)
    first = courses_of(B)[0]          # remembered: the first course of this generation
    # the same player 40 m from the goal: the goalie catches every course
    pl = B.players[0]
    pl[0]["x"], pl[0]["y"] = 12.0, 0.0
    B.ball[0]["x"], B.ball[0]["y"] = 12.6, 0.0
    assert len(courses_of(B)) == 0
    # the empty generation leaves the memory alone
    assert (pl[0]["shoot_mem_x"], pl[0]["shoot_mem_y"]) == (first[S.C_TX], first[S.C_TY])
    expected = same_kick_as(B, first[S.C_TX], first[S.C_TY], first[S.C_SPEED])
    assert S.do_smart_kick(f, 0)
    assert_same_command(pl[0], expected)
    server.server_cycle(f)
    b = B.ball[0]
    want = math.degrees(math.atan2(first[S.C_TY] - 0.0, first[S.C_TX] - 12.6))
    assert math.degrees(math.atan2(b["vy"], b["vx"])) == pytest.approx(want, abs=3.0)


def test_remembered_course_persists_across_a_trial_reset():
    B = scene(42.0)
    f = B.field(0)
    first = courses_of(B)[0]
    seed_stream(B.game[0]["rng"], 7)
    reset_field(f)
    p = B.players[0, 0]
    assert (p["shoot_mem_x"], p["shoot_mem_y"], p["shoot_mem_speed"]) == (
        first[S.C_TX], first[S.C_TY], first[S.C_SPEED])
    # a later empty generation in the new trial still uses it
    B.players[0, 0]["x"], B.players[0, 0]["y"], B.players[0, 0]["body"] = 12.0, 0.0, 0.0
    B.players[0, 1]["x"], B.players[0, 1]["y"] = 52.0, 0.0
    B.ball[0]["x"], B.ball[0]["y"], B.ball[0]["vx"], B.ball[0]["vy"] = 12.6, 0.0, 0.0, 0.0
    assert len(courses_of(B)) == 0
    expected = same_kick_as(B, first[S.C_TX], first[S.C_TY], first[S.C_SPEED])
    S.do_smart_kick(f, 0)
    assert_same_command(p, expected)


def test_fresh_memory_is_zero_target_and_speed():
    """Choice: before any non-empty generation the stale element is zeroed memory: (0, 0), speed 0."""
    B = scene(12.0)
    assert len(courses_of(B)) == 0
    p = B.players[0, 0]
    assert (p["shoot_mem_x"], p["shoot_mem_y"], p["shoot_mem_speed"]) == (0.0, 0.0, 0.0)
    expected = same_kick_as(B, 0.0, 0.0, 0.0)
    S.do_smart_kick(B.field(0), 0)
    assert_same_command(p, expected)


def test_not_kickable_does_not_kick():
    B = scene(42.0, ball_dx=5.0)
    assert not S.do_smart_kick(B.field(0), 0)
    assert B.players[0, 0]["cmd"] == CMD_NONE


def test_ball_one_cycle_away_generates_and_is_remembered_but_not_kicked():
    """Not kickable but reachable in one cycle: generate runs from the ball's next position with a
    0.1 m/cycle 'one-step speed' (no kick_step 1 course), and its first course becomes the
    remembered one even though Body_SmartKick then fails."""
    B = scene(42.0, ball_dx=1.8)
    B.ball[0]["vx"] = -0.8                      # next position 1.0 m ahead: kickable next cycle
    c = courses_of(B)
    assert len(c) > 0
    assert np.all(c[:, S.C_KICK_STEP] == 3)
    p = B.players[0, 0]
    assert (p["shoot_mem_x"], p["shoot_mem_y"], p["shoot_mem_speed"]) == (c[0, S.C_TX], c[0, S.C_TY], c[0, S.C_SPEED])
    # the courses start from the next ball position (43.0, 0)
    assert np.allclose(c[:, S.C_DIST], np.hypot(c[:, S.C_TX] - 43.0, c[:, S.C_TY]))
    assert not S.do_smart_kick(B.field(0), 0)
    assert p["cmd"] == CMD_NONE
