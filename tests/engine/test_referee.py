"""HFO's referee (hfo_sim.engine.referee) and trial reset (hfo_sim.engine.trial) against rcssserver's HFORef."""

import math

import numpy as np
import pytest

from hfo_sim.engine import params as P
from hfo_sim.engine import referee, rng, server, trial
from hfo_sim.engine.referee import CAPTURED_BY_DEFENSE, GOAL, IN_GAME, OUT_OF_BOUNDS, OUT_OF_TIME
from hfo_sim.engine.state import Batch


def field(n_off=1, n_def=1, **kw):
    b = Batch(1, n_off, n_def, noise=False, **kw)
    rng.seed_stream(b.game[0]["rng"], 0)
    pl = b.players[0]
    for k in range(n_off + n_def):
        pl[k]["x"], pl[k]["y"] = 5.0 + 3.0 * k, -30.0
    return b, b.field(0)


def ball_at(b, x, y, vx=0.0, vy=0.0):
    ball = b.ball[0]
    ball["x"], ball["y"], ball["vx"], ball["vy"] = x, y, vx, vy
    b.game[0]["prev_bx"], b.game[0]["prev_by"] = x, y


def test_cross_goal_line_segment_test():
    assert referee.cross_goal_line(51.0, 0.0, 53.0, 0.0)
    assert referee.cross_goal_line(51.0, 6.0, 53.0, 7.1)          # crosses x = 52.585 at y = 6.87 < 7.07
    assert not referee.cross_goal_line(51.0, 7.0, 53.0, 9.0)      # crosses at y = 8.6: beside the post
    assert not referee.cross_goal_line(53.0, 0.0, 54.0, 0.0)      # already behind the line
    assert not referee.cross_goal_line(52.6, 9.0, 53.5, 3.0)      # from behind the line, beside the goal
    assert not referee.cross_goal_line(51.0, 0.0, 52.5, 0.0)      # not past the ball radius yet


def test_goal_when_the_ball_crosses_the_mouth():
    b, f = field()
    ball_at(b, 51.0, 1.0, 2.0, 0.0)
    server.server_cycle(f)
    assert b.game[0]["status"] == GOAL


def test_a_ball_behind_the_goal_is_out_not_goal():
    b, f = field()
    # the ball is already behind the line inside the net's area: no crossing, and it is outside the half
    ball_at(b, 53.5, 1.0, 0.5, 0.0)
    server.server_cycle(f)
    assert b.game[0]["status"] == OUT_OF_BOUNDS
    # a ball passing behind the goal from the side never scores
    b, f = field()
    ball_at(b, 53.0, 12.0, 0.0, -2.5)
    for _ in range(3):
        server.server_cycle(f)
    assert b.game[0]["status"] == OUT_OF_BOUNDS


def test_out_of_bounds_is_called_one_cycle_late():
    b, f = field()
    ball_at(b, 30.0, 33.5, 0.0, 1.0)
    server.server_cycle(f)              # now at y = 34.5, but the referee looks at the previous position
    assert b.game[0]["status"] == IN_GAME
    server.server_cycle(f)
    assert b.game[0]["status"] == OUT_OF_BOUNDS
    assert b.game[0]["time"] == 2


def test_goalie_within_kickable_distance_captures_at_once():
    b, f = field()
    g = b.players[0, 1]
    g["x"], g["y"] = 50.0, 0.0
    ball_at(b, 49.0, 0.0)
    server.server_cycle(f)
    assert b.game[0]["status"] == CAPTURED_BY_DEFENSE


def test_field_defender_captures_after_turnover_time():
    b, f = field(n_off=1, n_def=2)
    d = b.players[0, 2]                 # second defender: not the goalie
    d["x"], d["y"] = 40.0, 10.0
    ball_at(b, 40.5, 10.0)
    server.server_cycle(f)
    assert b.game[0]["status"] == IN_GAME and b.game[0]["take_time"] == 1
    server.server_cycle(f)
    assert b.game[0]["take_time"] == 2 and b.game[0]["status"] == IN_GAME
    server.server_cycle(f)              # checked at the start of the next analysis
    assert b.game[0]["status"] == CAPTURED_BY_DEFENSE


def test_untouched_time_and_frames_per_trial():
    b, f = field(untouched_time=5)
    ball_at(b, 20.0, 0.0)
    for _ in range(6):
        server.server_cycle(f)
    assert b.game[0]["status"] == IN_GAME      # untouched == 5 is not more than 5
    server.server_cycle(f)
    assert b.game[0]["status"] == OUT_OF_TIME
    b, f = field(frames_per_trial=3)
    a = b.players[0, 0]
    a["x"], a["y"] = 20.0, 0.5
    ball_at(b, 20.0, 0.0)                      # an attacker keeps the ball untouched-time at 0
    for _ in range(3):
        server.server_cycle(f)
    assert b.game[0]["status"] == IN_GAME
    server.server_cycle(f)
    assert b.game[0]["status"] == OUT_OF_TIME and b.game[0]["time"] == 4


def test_reset_distribution_follows_hfo():
    b = Batch(1, 3, 1, noise=False)
    rng.seed_stream(b.game[0]["rng"], 1)
    f = b.field(0)
    xs, ys, offs = [], [], []
    for _ in range(400):
        trial.reset_field(f)
        ball = b.ball[0]
        xs.append(ball["x"])
        ys.append(ball["y"])
        pl = b.players[0]
        assert (pl[3]["x"], pl[3]["y"]) == (52.5, 0.0)
        for k in range(3):
            assert -0.1 <= pl[k]["x"] <= 52.5 and abs(pl[k]["y"]) <= P.HFO_CLAMP_Y
            assert pl[k]["stamina"] == P.STAMINA_MAX and pl[k]["vx"] == 0.0
            # offsets are multiples of 10.5 plus U(0, 1) * 10.5 per axis: recover the offset where unclamped
            ox = math.floor((pl[k]["x"] - ball["x"]) / 10.5)
            oy = math.floor((pl[k]["y"] - ball["y"]) / 10.5)
            if -0.1 < pl[k]["x"] < 52.5 and abs(pl[k]["y"]) < P.HFO_CLAMP_Y:
                offs.append((ox, oy))
        assert b.game[0]["status"] == IN_GAME and b.game[0]["time"] == 0
    assert 0.0 <= min(xs) and max(xs) <= 10.5 and min(ys) >= -P.HFO_CLAMP_Y and max(ys) <= P.HFO_CLAMP_Y
    assert np.mean(xs) == pytest.approx(5.25, abs=0.5)
    assert set(offs) <= set(P.HFO_OFFSETS)


def test_offense_on_ball_places_an_attacker_behind_the_ball():
    b = Batch(1, 3, 1, noise=False, offense_on_ball=2)
    rng.seed_stream(b.game[0]["rng"], 1)
    trial.reset_field(b.field(0))
    a = b.players[0, 1]
    assert (a["x"], a["y"]) == pytest.approx((b.ball[0]["x"] - 0.1, b.ball[0]["y"]))
