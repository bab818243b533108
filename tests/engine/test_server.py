"""The server's cycle (hfo_sim.engine.server) against rcssserver's formulas, worked by hand."""

import math

import numpy as np
import pytest

from hfo_sim.engine import params as P
from hfo_sim.engine import rng, server
from hfo_sim.engine.state import CMD_CATCH, CMD_DASH, CMD_KICK, CMD_TURN, Batch


def scene(n_off=1, n_def=1, noise=False, seed=0):
    """A field with players far apart (no contact) and the ball at rest in the middle."""
    b = Batch(1, n_off, n_def, noise=noise)
    rng.seed_stream(b.game[0]["rng"], seed)
    pl = b.players[0]
    for k in range(n_off + n_def):
        pl[k]["x"] = 10.0 + 5.0 * k
        pl[k]["y"] = -20.0
    b.ball[0]["x"] = 30.0
    b.ball[0]["y"] = 10.0
    b.game[0]["prev_bx"] = 30.0
    b.game[0]["prev_by"] = 10.0
    return b, b.field(0)


def command(b, k, cmd, a=0.0, c=0.0):
    p = b.players[0, k]
    p["cmd"] = cmd
    p["cmd_a"] = a
    p["cmd_b"] = c


def test_dash_from_rest_accelerates_by_power_times_rate_then_decays():
    b, f = scene()
    command(b, 0, CMD_DASH, 100.0, 0.0)
    server.server_cycle(f)
    p = b.players[0, 0]
    # accel 100 * 0.006 = 0.6 along the body (0 deg); moved 0.6, velocity decays by 0.4
    assert p["x"] == pytest.approx(10.6)
    assert p["vx"] == pytest.approx(0.24)
    # stamina: 8000 - 100 + 45 (recovery 1.0)
    assert p["stamina"] == pytest.approx(8000.0 - 100.0 + 45.0)


def test_dash_sideways_and_backwards_are_weaker():
    for direction, rate in ((90.0, P.SIDE_DASH_RATE), (180.0, P.BACK_DASH_RATE), (45.0, 0.7)):
        b, f = scene()
        command(b, 0, CMD_DASH, 100.0, direction)
        server.server_cycle(f)
        p = b.players[0, 0]
        moved = math.hypot(p["x"] - 10.0, p["y"] + 20.0)
        assert moved == pytest.approx(0.6 * rate), direction
        assert math.degrees(math.atan2(p["y"] + 20.0, p["x"] - 10.0)) == pytest.approx(direction, abs=1e-9)


def test_dash_direction_rounds_to_45_degrees():
    b, f = scene()
    command(b, 0, CMD_DASH, 100.0, 30.0)         # rounds to 45
    server.server_cycle(f)
    p = b.players[0, 0]
    assert math.degrees(math.atan2(p["y"] + 20.0, p["x"] - 10.0)) == pytest.approx(45.0)


def test_turn_is_slowed_by_speed():
    b, f = scene()
    p = b.players[0, 0]
    p["vx"] = 0.6
    command(b, 0, CMD_TURN, 90.0)
    server.server_cycle(f)
    # moment / (1 + 5 * 0.6) = 22.5 degrees; the player coasts meanwhile
    assert b.players[0, 0]["body"] == pytest.approx(22.5)
    assert b.players[0, 0]["x"] == pytest.approx(10.6)


def test_turn_at_rest_turns_fully_and_is_clipped_to_180():
    b, f = scene()
    command(b, 0, CMD_TURN, 250.0)
    server.server_cycle(f)
    assert abs(b.players[0, 0]["body"]) == pytest.approx(180.0)


def test_kick_power_falls_with_angle_and_distance():
    b, f = scene()
    p = b.players[0, 0]
    ball = b.ball[0]
    # ball 0.735 m straight to the left of a player facing +x: dir_diff 90, gap 0.35
    ball["x"] = p["x"]
    ball["y"] = p["y"] + 0.735
    x0, y0 = ball["x"], ball["y"]
    command(b, 0, CMD_KICK, 100.0, 0.0)
    server.server_cycle(f)
    eff = 100.0 * 0.027 * (1.0 - 0.25 * 0.5 - 0.25 * 0.35 / 0.7)
    assert ball["x"] - x0 == pytest.approx(eff)
    assert ball["y"] == pytest.approx(y0)
    assert ball["vx"] == pytest.approx(eff * 0.94)
    assert b.players[0, 0]["kicked"]


def test_kick_of_an_unreachable_ball_does_nothing():
    b, f = scene()
    command(b, 0, CMD_KICK, 100.0, 0.0)
    server.server_cycle(f)
    assert b.ball[0]["vx"] == 0.0 and not b.players[0, 0]["kicked"]


def test_ball_speed_capped_before_noise_and_accel_capped():
    b, f = scene()
    p = b.players[0, 0]
    ball = b.ball[0]
    ball["x"] = p["x"] + 0.385
    ball["y"] = p["y"]
    ball["vx"] = 1.5
    command(b, 0, CMD_KICK, 100.0, 0.0)            # +2.7 along x: 4.2 capped to 3.0
    server.server_cycle(f)
    assert ball["vx"] == pytest.approx(3.0 * 0.94)


def test_ball_reflects_off_a_post_elastically():
    b, f = scene()
    ball = b.ball[0]
    # straight at the centre of the post at (52.44, 7.07) from 1 m before contact
    ball["x"] = 52.44 - 0.145 - 1.0
    ball["y"] = 7.07
    ball["vx"] = 2.0
    b.game[0]["prev_bx"] = ball["x"]
    b.game[0]["prev_by"] = ball["y"]
    server.server_cycle(f)
    # 1 m to the contact, 1 m back: ends where it started, moving back at full speed (decayed)
    assert ball["x"] == pytest.approx(52.44 - 0.145 - 1.0, abs=1e-6)
    assert ball["vx"] == pytest.approx(-2.0 * 0.94)
    assert math.hypot(ball["x"] - 52.44, ball["y"] - 7.07) >= 0.145 - 1e-9


def test_overlapping_bodies_are_separated_and_reversed():
    b, f = scene(n_off=2, n_def=0)
    pl = b.players[0]
    pl[0]["x"], pl[0]["y"], pl[0]["vx"] = 20.0, 0.0, 0.5
    pl[1]["x"], pl[1]["y"], pl[1]["vx"] = 20.9, 0.0, -0.5
    server.server_cycle(f)
    # after the move they are 0.0 apart -> exactly on top of each other: separated at a random angle
    d = math.hypot(pl[0]["x"] - pl[1]["x"], pl[0]["y"] - pl[1]["y"])
    assert d >= 0.6 - 1e-9
    assert pl[0]["vx"] == pytest.approx(-0.1 * 0.5 * 0.4)
    assert pl[1]["vx"] == pytest.approx(0.1 * 0.5 * 0.4)


def test_ball_into_a_player_stops_at_touching_distance():
    b, f = scene()
    p = b.players[0, 0]
    ball = b.ball[0]
    p["x"], p["y"] = 20.0, 0.0
    ball["x"], ball["y"], ball["vx"] = 19.0, 0.0, 0.8       # ends 0.2 from the player's centre
    server.server_cycle(f)
    assert math.hypot(ball["x"] - p["x"], ball["y"] - p["y"]) >= 0.385 - 1e-9
    assert ball["vx"] == pytest.approx(-0.1 * 0.8 * 0.94)


def test_goalie_catch_moves_it_to_the_ball_and_starts_the_ban():
    b, f = scene(n_off=1, n_def=1)
    g = b.players[0, 1]
    ball = b.ball[0]
    g["x"], g["y"], g["body"] = 50.0, 0.0, 180.0
    ball["x"], ball["y"] = 49.0, 0.0                        # 1 m straight ahead
    command(b, 1, CMD_CATCH, 0.0)
    server.server_cycle(f)
    g = b.players[0, 1]
    assert g["x"] == pytest.approx(49.0 + 0.385)
    assert g["vx"] == 0.0
    assert g["catch_ban"] == P.CATCH_BAN_CYCLE - 1          # set to 5, counted down once this cycle


def test_catch_outside_the_area_fails_but_still_bans():
    b, f = scene(n_off=1, n_def=1)
    g = b.players[0, 1]
    ball = b.ball[0]
    g["x"], g["y"], g["body"] = 50.0, 0.0, 180.0
    ball["x"], ball["y"] = 48.7, 0.0                        # 1.3 m: beyond the 1.2 m area length
    command(b, 1, CMD_CATCH, 0.0)
    server.server_cycle(f)
    assert b.players[0, 1]["x"] == pytest.approx(50.0)
    assert b.players[0, 1]["catch_ban"] == P.CATCH_BAN_CYCLE - 1


def test_noise_is_drawn_from_the_field_stream():
    def play(seed):
        b, f = scene(noise=True, seed=seed)
        p = b.players[0, 0]
        p["vx"] = 0.5
        b.ball[0]["vx"] = 1.0
        for _ in range(5):
            server.server_cycle(f)
        return b.players[0, 0]["x"], b.ball[0]["x"]
    assert play(3) == play(3)
    assert play(3) != play(4)
    # the player's noise is at most 0.1 x its speed per cycle
    b, f = scene(noise=True, seed=5)
    b.players[0, 0]["vx"] = 1.0
    server.server_cycle(f)
    assert abs(b.players[0, 0]["x"] - 11.0) <= 0.1 + 1e-12


def test_fuzz_no_body_ends_a_cycle_inside_another_or_a_post():
    b = Batch(1, 3, 1, noise=True)
    f = b.field(0)
    rng.seed_stream(b.game[0]["rng"], 11)
    from hfo_sim.engine import trial
    r = np.random.default_rng(0)
    cmds = (CMD_DASH, CMD_TURN, CMD_KICK, CMD_CATCH)
    worst_pp = worst_bp = worst_post = math.inf
    for _ in range(60):
        trial.reset_field(f)
        for _ in range(150):
            for k in range(4):
                c = cmds[r.integers(4)]
                command(b, k, c, r.uniform(0, 100) if c == CMD_KICK else r.uniform(-100, 100), r.uniform(-180, 180))
            server.server_cycle(f)
            pl = b.players[0]
            ball = b.ball[0]
            for i in range(4):
                worst_bp = min(worst_bp, math.hypot(pl[i]["x"] - ball["x"], pl[i]["y"] - ball["y"]))
                for j in range(i + 1, 4):
                    worst_pp = min(worst_pp, math.hypot(pl[i]["x"] - pl[j]["x"], pl[i]["y"] - pl[j]["y"]))
            for sy in (P.POST_Y, -P.POST_Y):
                worst_post = min(worst_post, math.hypot(ball["x"] - P.POST_X, ball["y"] - sy))
    assert worst_pp >= 0.6 - 1e-9
    assert worst_bp >= 0.385 - 1e-9
    assert worst_post >= 0.145 - 1e-9
