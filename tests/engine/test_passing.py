"""PASS: Agent::doPassTo and agent2d's Force_Pass (hfo_sim.engine.passing)."""

import math

import numpy as np
import pytest

from hfo_sim.engine import passing as PS
from hfo_sim.engine import server
from hfo_sim.engine.state import CMD_KICK, CMD_NONE, Batch
from hfo_sim.engine.strategy import update_lines


def scene(mates=((20.0, 0.0),), defenders=((45.0, 20.0),), passer=(10.0, 0.0)):
    """Passer in slot 0 with the ball 0.6 m ahead (body 0), teammates, the goalie at (52, 0) facing -x,
    then field defenders (all facing -x, at rest). The passer has seen every direction this cycle
    (its direction counts are 0; tests/engine/test_vision.py covers the others)."""
    n_off = 1 + len(mates)
    B = Batch(1, n_off, 1 + len(defenders), noise=False)
    pl = B.players[0]
    pl["dir_count"] = 0
    pl[0]["x"], pl[0]["y"], pl[0]["body"] = passer[0], passer[1], 0.0
    for i, (x, y) in enumerate(mates):
        pl[1 + i]["x"], pl[1 + i]["y"], pl[1 + i]["body"] = x, y, 0.0
    g = n_off
    pl[g]["x"], pl[g]["y"], pl[g]["body"] = 52.0, 0.0, 180.0
    for i, (x, y) in enumerate(defenders):
        pl[g + 1 + i]["x"], pl[g + 1 + i]["y"], pl[g + 1 + i]["body"] = x, y, 180.0
    B.ball[0]["x"], B.ball[0]["y"] = passer[0] + 0.6, passer[1]
    update_lines(B.field(0), 0)     # WorldModel::updateJustBeforeDecision's lines, as the driver does
    return B


def copy_of(B):
    B2 = Batch(1, B.n_off, B.n_def, noise=False)
    B2.players[:] = B.players
    B2.ball[:] = B.ball
    B2.game[:] = B.game
    return B2


def routes_of(B):
    R = PS.new_route_buffer(B.players.shape[1])
    n = PS.create_routes(B.field(0), 0, R)
    return R[:n].copy()


# --------------------------------------------------------------------------- world-model lines

def test_routes_use_the_stored_offside_line():
    """Force_Pass reads offsideLineX from the record strategy.update_lines filled (here 45: the
    second-deepest defender); a receiver more than 1 m beyond it gets no route."""
    B = scene()
    assert B.players[0, 0]["their_defense_line_x"] == 45.0
    assert len(routes_of(B)) > 0
    B.players[0, 0]["their_defense_line_x"] = 18.9
    assert len(routes_of(B)) == 0
    B.players[0, 0]["their_defense_line_x"] = 19.0
    assert len(routes_of(B)) > 0


# --------------------------------------------------------------------------- routes

def test_direct_pass_to_teammate_10m_away_hand_computed():
    """Receiver at rest 9.4 m from the ball: the first speed that arrives with 1.5 m/cycle is
    calc_first_term_geom_series_last(1.5, 9.4, 0.94) = 1.5 * (1 + 9.4 (1/0.94 - 1) / 1.5) = 2.1."""
    B = scene()
    R = routes_of(B)
    direct = R[(R[:, PS.R_TYPE] == PS.DIRECT) & (R[:, PS.R_X] == 20.0) & (R[:, PS.R_Y] == 0.0)]
    assert len(direct) == 1
    assert direct[0, PS.R_SPEED] == pytest.approx(1.5 + 9.4 * (1.0 / 0.94 - 1.0), rel=1e-12)
    assert direct[0, PS.R_SPEED] == pytest.approx(2.1, rel=1e-12)
    # one kick gives 2.1 (kick rate 0.027 (1 - 0.25 (0.6 - 0.385) / 0.7) * 100 = 2.49)
    assert direct[0, PS.R_ONE_STEP] == 1.0
    # score: no opponent within 30 m of (20, 0), x_diff 10 -> 0.98**20, |dy| < 5 -> 0.98**5, one kick * 1.2
    assert direct[0, PS.R_SCORE] == pytest.approx(1000.0 * 0.98 ** 20 * 0.98 ** 5 * 1.2, rel=1e-12)
    # the two side variants: speed * 0.94, angle +/- 360 * 1.085 / (2 pi 9.4)
    side = R[(R[:, PS.R_TYPE] == PS.DIRECT) & (R[:, PS.R_Y] != 0.0)]
    buf = 360.0 * 1.085 / (2.0 * math.pi * 9.4)
    assert len(side) == 2
    assert np.allclose(side[:, PS.R_SPEED], 2.1 * 0.94)
    assert np.allclose(np.degrees(np.arctan2(side[:, PS.R_Y], side[:, PS.R_X] - 10.6)), [buf, -buf])
    # lead passes exist and all routes go to the one teammate
    assert np.any(R[:, PS.R_TYPE] == PS.LEAD)
    assert np.all(R[:, PS.R_RECEIVER] == 1)
    found, tx, ty, speed, receiver = PS.get_best_pass(B.field(0), 0)
    assert found and (tx, ty, receiver) == (20.0, 0.0, 1)
    assert speed == pytest.approx(2.1, rel=1e-12)


def test_receiver_velocity_is_led():
    """The direct pass aims at pos + vel / player_decay (velCount 0 under fullstate)."""
    B = scene()
    B.players[0, 1]["vx"], B.players[0, 1]["vy"] = 0.2, 0.1
    R = routes_of(B)
    first = R[R[:, PS.R_TYPE] == PS.DIRECT][0]
    assert (first[PS.R_X], first[PS.R_Y]) == pytest.approx((20.5, 0.25))


def test_verify_direct_pass_rejects_an_opponent_on_the_line():
    B = scene(defenders=((15.0, 0.5),))
    f = B.field(0)
    # in the frame of the ball after one cycle the opponent is 2.3 m ahead, 0.5 m off the line:
    # 0.5 - 1.085 - 0.1 < 0
    assert not PS.verify_direct_pass(f, 0, 20.0, 0.0, 9.4, 0.0, 2.1)
    B.players[0, 3]["y"] = 6.0    # 6 - 1.185 = 4.8 m to cover before the ball passes (~1.2 cycles)
    assert PS.verify_direct_pass(f, 0, 20.0, 0.0, 9.4, 0.0, 2.1)
    B.players[0, 3]["x"], B.players[0, 3]["y"] = 21.0, 1.0   # within 3 m of the target
    assert not PS.verify_direct_pass(f, 0, 20.0, 0.0, 9.4, 0.0, 2.1)


def test_angle_from_self_is_zero_so_back_passes_are_direct_routes():
    """librcsc's PlayerObject::angleFromSelf() is always 0 (a hidden member, engine/world.py), so the
    back-pass test of create_direct_pass never rejects: a teammate 10 m behind the passer and 8 m
    to its side (141 degrees off +x, behind the x + 5 line) gets the three direct routes."""
    B = scene(mates=((2.0, 6.0),))
    routes = routes_of(B)
    direct = routes[routes[:, PS.R_TYPE] == PS.DIRECT]
    assert len(direct) == 3
    # with the opponents ignored for passes more than 100 degrees off +x, a defender on the line
    # does not stop it either (verify_direct_pass reads the same angle)
    B2 = scene(mates=((2.0, 6.0),), defenders=((45.0, 20.0), (7.0, 2.6)))
    assert (routes_of(B2)[:, PS.R_TYPE] == PS.DIRECT).sum() == 3


def test_verify_direct_pass_ignores_opponents_for_passes_beyond_100_degrees():
    B = scene(defenders=((9.0, 0.3),))
    f = B.field(0)
    # an opponent just behind the ball on the line of a pass toward -x (180 degrees): ignored
    assert PS.verify_direct_pass(f, 0, 1.0, 0.0, 9.6, 180.0, 2.0)
    # the same opponent on a forward pass's line is not
    B.players[0, 3]["x"] = 13.0
    assert not PS.verify_direct_pass(f, 0, 20.0, 0.0, 9.4, 0.0, 2.1)


# --------------------------------------------------------------------------- doPassTo

def test_do_pass_to_kicks_toward_the_receiver_at_the_computed_speed():
    B = scene()
    f = B.field(0)
    assert PS.do_pass_to(f, 0, 1)
    assert B.players[0, 0]["cmd"] == CMD_KICK
    server.server_cycle(f)
    b = B.ball[0]
    assert math.degrees(math.atan2(b["vy"], b["vx"])) == pytest.approx(0.0, abs=0.5)
    # after the kick cycle the ball moved with the first speed and decayed once
    speed = math.hypot(b["vx"], b["vy"])
    assert 2.1 * 0.96 * 0.94 - 1e-6 <= speed <= 2.1 * 0.94 + 0.01
    assert b["x"] - 10.6 == pytest.approx(speed / 0.94, abs=1e-9)


def test_receiver_argument_is_ignored_best_route_wins():
    """Force_Pass::execute re-plans with get_best_pass over all teammates: PASS(B) passes to A."""
    B = scene(mates=((20.0, 0.0), (10.0, 15.0)))
    f = B.field(0)
    # get_pass_to_player would pass to slot 2 (a lead pass: a point at its distance from the ball) ...
    found, tx, ty, speed = PS.get_pass_to_player(f, 0, 2)
    assert found and math.hypot(tx - 10.6, ty) == pytest.approx(math.hypot(10.0 - 10.6, 15.0))
    # ... but the kick goes where get_best_pass says: the route to slot 1
    found, bx, by, bspeed, receiver = PS.get_best_pass(f, 0)
    assert found and receiver == 1
    B1 = copy_of(B)
    assert PS.do_pass_to(f, 0, 2)
    assert PS.do_pass_to(B1.field(0), 0, 1)
    p, p1 = B.players[0, 0], B1.players[0, 0]
    assert p["cmd"] == CMD_KICK
    assert (p["cmd"], p["cmd_a"], p["cmd_b"]) == (p1["cmd"], p1["cmd_a"], p1["cmd_b"])
    server.server_cycle(f)
    ang = math.degrees(math.atan2(B.ball[0]["vy"], B.ball[0]["vx"]))
    assert ang == pytest.approx(math.degrees(math.atan2(by - 0.0, bx - 10.6)), abs=1.0)


def test_no_route_no_kick_unless_collided_with_ball():
    """With only the goalie the offside line is the ball's next x (librcsc's second-deepest
    "opponent" is its initial 0): a teammate ahead is 'offside', no route;
    get_pass_to_player's forced pass exists but is not used."""
    B = scene(defenders=())
    f = B.field(0)
    assert B.players[0, 0]["their_defense_line_x"] == pytest.approx(10.6)
    assert len(routes_of(B)) == 0
    found, tx, ty, speed = PS.get_pass_to_player(f, 0, 1)
    assert found and (tx, ty) == (20.0, 0.0) and speed == pytest.approx(2.1, rel=1e-12)
    assert not PS.do_pass_to(f, 0, 1)
    assert B.players[0, 0]["cmd"] == CMD_NONE
    B.players[0, 0]["collided_ball"] = True
    assert PS.do_pass_to(f, 0, 1)
    assert B.players[0, 0]["cmd"] == CMD_NONE


def test_not_kickable_does_not_pass():
    B = scene()
    B.ball[0]["x"] = 13.0
    assert not PS.do_pass_to(B.field(0), 0, 1)
    assert B.players[0, 0]["cmd"] == CMD_NONE
