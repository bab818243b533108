"""librcsc's body movements (hfo_sim.engine.movement): against the server's physics, hand-worked values
of the source's formulas, and librcsc's own commands for random scenes (intercept_reference.json)."""

import json
import math
import os

import pytest

from hfo_sim.engine import movement as M
from hfo_sim.engine import params as P
from hfo_sim.engine import server
from hfo_sim.engine.player_type import cycles_to_reach_distance, effective_turn
from hfo_sim.engine.state import CMD_DASH, CMD_NONE, CMD_TURN, Batch


def scene(x=0.0, y=0.0, body=0.0, vx=0.0, vy=0.0):
    """One attacker alone (the defender disabled), noise off, the ball far away at rest."""
    b = Batch(1, 1, 1, noise=False)
    pl = b.players[0]
    pl[1]["enabled"] = False
    pl[0]["x"], pl[0]["y"], pl[0]["body"], pl[0]["vx"], pl[0]["vy"] = x, y, body, vx, vy
    b.ball[0]["x"], b.ball[0]["y"] = 30.0, 30.0
    b.game[0]["prev_bx"], b.game[0]["prev_by"] = 30.0, 30.0
    return b, b.field(0), pl[0]


def cmd(p):
    return int(p["cmd"]), float(p["cmd_a"]), float(p["cmd_b"])


# --------------------------------------------------------------------------- turns

def test_turn_to_point_at_rest_gives_the_exact_body_after_one_cycle():
    b, f, p = scene(body=10.0)
    assert M.turn_to_point(f, 0, 20.0 * math.cos(math.radians(70.0)), 20.0 * math.sin(math.radians(70.0)))
    assert cmd(p)[0] == CMD_TURN
    server.server_cycle(f)
    assert p["body"] == pytest.approx(70.0, abs=1e-3)       # the command is rounded to 0.001 deg
    # facing it now: False (within 1 degree), a null turn
    assert not M.turn_to_point(f, 0, 20.0 * math.cos(math.radians(70.0)), 20.0 * math.sin(math.radians(70.0)))
    assert cmd(p)[1] == pytest.approx(0.0, abs=1e-3)


def test_turn_to_point_at_speed_is_limited_by_inertia():
    speed = 0.5
    b, f, p = scene(body=0.0, vx=0.0, vy=speed)
    M.turn_to_point(f, 0, -1000.0, 1000.0)                  # about 135 deg to the left, far away
    server.server_cycle(f)
    # one turn of the max moment gives 180 / (1 + 5 * 0.5) = 51.43 deg
    assert p["body"] == pytest.approx(effective_turn(P.MAX_MOMENT, speed), abs=1e-6)


def test_turn_to_point_looks_from_the_inertia_point_of_cycle():
    b, f, p = scene(body=0.0, vx=0.3)
    # a point at (2, 1): from the next position (0.3, 0) it lies 30.5 deg left; from where inertia
    # stops the player (0.3 / 0.6 = 0.5 m ahead) 33.7 deg; the moment asked is that times 1 + 5 * 0.3
    for cycle, ahead in ((1, 0.3), (100, 0.3 / 0.6)):
        M.turn_to_point(f, 0, 2.0, 1.0, cycle)
        expected = math.degrees(math.atan2(1.0, 2.0 - ahead)) * (1.0 + 5.0 * 0.3)
        assert cmd(p)[1] == pytest.approx(expected, abs=1e-3)


def test_turn_to_angle_and_turn_to_ball():
    b, f, p = scene(body=-30.0)
    assert M.turn_to_angle(f, 0, 45.0)
    server.server_cycle(f)
    assert p["body"] == pytest.approx(45.0, abs=1e-3)
    b.ball[0]["x"], b.ball[0]["y"], b.ball[0]["vx"] = -10.0, 0.0, 1.0
    M.turn_to_ball(f, 0)
    server.server_cycle(f)
    # the ball's position next cycle (-9, 0) seen from the player's next position (0, 0)
    assert abs(p["body"]) == pytest.approx(180.0, abs=1e-3)


def test_body_neck_and_neck_body_turns():
    b, f, p = scene(body=0.0)
    M.body_neck_to_point(f, 0, 0.0, 10.0)
    assert cmd(p)[:2] == (CMD_TURN, pytest.approx(90.0))
    # the neck alone covers +-90: no body turn for a point 60 deg left, a turn for one behind
    M.neck_body_to_point(f, 0, 10.0 * math.cos(math.radians(60.0)), 10.0 * math.sin(math.radians(60.0)))
    assert cmd(p)[:2] == (CMD_TURN, pytest.approx(0.0))
    M.neck_body_to_point(f, 0, -10.0, 1.0)
    assert cmd(p)[1] == pytest.approx(180.0 - math.degrees(math.atan2(1.0, 10.0)), abs=1e-3)


# --------------------------------------------------------------------------- stop

def test_stop_dash_cancels_the_velocity():
    b, f, p = scene(body=20.0, vx=0.5 * math.cos(math.radians(20.0)), vy=0.5 * math.sin(math.radians(20.0)))
    assert M.stop_dash(f, 0, True)
    c, power, direction = cmd(p)
    assert c == CMD_DASH and direction == 0.0
    assert power == pytest.approx(-0.5 / P.DASH_POWER_RATE, abs=1e-3)
    server.server_cycle(f)
    assert math.hypot(p["vx"], p["vy"]) < 1e-5


def test_stop_dash_too_fast_uses_full_back_power():
    b, f, p = scene(body=0.0, vx=0.8)
    assert M.stop_dash(f, 0, False)
    assert cmd(p) == (CMD_DASH, -100.0, 0.0)       # 0.8 - 0.6 = 0.2 left: the best of the 8 directions


def test_stop_dash_at_rest_or_without_stamina_does_nothing():
    b, f, p = scene()
    assert not M.stop_dash(f, 0, True)
    assert cmd(p)[0] == CMD_NONE                    # the source returns without a command
    b, f, p = scene(vx=0.5)
    p["stamina"] = P.RECOVER_DEC_THR * P.STAMINA_MAX   # saving recovery leaves no power
    assert not M.stop_dash(f, 0, True)
    assert cmd(p)[0] == CMD_NONE


# --------------------------------------------------------------------------- go to point

def run_go_to(f, p, tx, ty, dist_thr=0.5, max_cycles=60):
    """go_to_point every cycle until it says it is there; the commands it gave."""
    log = []
    for _ in range(max_cycles):
        if not M.go_to_point(f, 0, tx, ty, dist_thr, 100.0):
            return log
        log.append(cmd(p))
        server.server_cycle(f)
    raise AssertionError("never arrived")


@pytest.mark.parametrize("dist", [2.0, 5.0, 10.0, 20.0])
def test_go_to_point_straight_ahead_takes_cycles_to_reach_distance(dist):
    b, f, p = scene()
    log = run_go_to(f, p, dist, 0.0)
    assert all(c == CMD_DASH and d == 0.0 for c, _, d in log)
    assert abs(len(log) - cycles_to_reach_distance(dist)) <= 1
    # the point where inertia stops the player is within dist_thr of the target
    stop_x = p["x"] + p["vx"] / (1.0 - P.PLAYER_DECAY)
    assert abs(stop_x - dist) < 0.5


def test_go_to_point_turns_first_when_the_target_is_off_the_body():
    b, f, p = scene(body=100.0)
    log = run_go_to(f, p, 10.0, 0.0)
    assert log[0][0] == CMD_TURN                    # at rest one turn faces the target
    assert all(c == CMD_DASH for c, _, _ in log[1:])
    assert abs(len(log) - (1 + cycles_to_reach_distance(10.0))) <= 1
    assert abs(p["y"]) < 0.5


def test_go_to_point_keeps_going_within_the_direction_threshold():
    b, f, p = scene(body=10.0)                      # 10 deg off: less than dir_thr = 15, no turn
    log = run_go_to(f, p, 10.0, 0.0)
    assert log[0][0] == CMD_DASH


def test_go_to_point_back_dashes_to_a_near_target_behind_when_moving():
    b, f, p = scene(body=0.0, vx=0.5)
    assert M.go_to_point(f, 0, -1.0, 0.0, 0.1, 100.0)
    c, power, direction = cmd(p)
    assert c == CMD_DASH and power < 0.0 and direction == 0.0
    x0 = p["x"] + p["vx"]
    server.server_cycle(f)
    assert p["x"] < x0                              # slowed down toward the target behind


def test_go_to_point_side_steps_to_a_near_target_beside():
    b, f, p = scene(body=0.0)
    assert M.go_to_point(f, 0, 0.0, 1.2, 0.5, 100.0)
    c, power, direction = cmd(p)
    assert c == CMD_DASH and direction == 90.0 and power > 0.0
    server.server_cycle(f)
    assert p["y"] > 0.0 and p["body"] == 0.0


def test_go_to_point_already_there_and_zero_power():
    b, f, p = scene()
    assert not M.go_to_point(f, 0, 0.3, 0.0, 0.5, 100.0)
    assert cmd(p) == (CMD_TURN, 0.0, 0.0)
    assert not M.go_to_point(f, 0, 10.0, 0.0, 0.5, 0.0)
    assert cmd(p) == (CMD_TURN, 0.0, 0.0)


def test_go_to_point_dash_speed_caps_the_speed():
    b, f, p = scene()
    for _ in range(6):
        M.go_to_point(f, 0, 20.0, 0.0, 0.5, 100.0, 0.3)
        server.server_cycle(f)
        # the dash aims at a speed of at most 0.3 m/cycle before the decay
        assert p["vx"] / P.PLAYER_DECAY <= 0.3 + 1e-6


def test_go_to_point_moves_the_target_around_our_goal_post():
    # right beside our left post (-52.44, -7.07), heading along the goal line through it
    assert M.circle_segment_intersections(-52.44, -7.07, 0.56, -52.44, -8.3, -52.44, -5.0) == 2
    b, f, p = scene(x=-52.44, y=-8.3, body=90.0)
    # the target moves 0.66 m beside the post (post angle 90 deg is not left of the body: -90 side)
    tx, ty = M._gtp_check_goal_post(f, 0, -52.44, -5.0)
    assert (tx, ty) == (pytest.approx(-52.44 + 0.66), pytest.approx(-7.07))
    M.go_to_point(f, 0, -52.44, -5.0, 0.5, 100.0)
    assert cmd(p) == (CMD_DASH, 100.0, -45.0)      # a side step toward the moved target
    # the same path away from the posts: straight on
    b, f, p = scene(x=-30.0, y=-8.3, body=90.0)
    assert M._gtp_check_goal_post(f, 0, -30.0, -5.0) == (-30.0, -5.0)
    M.go_to_point(f, 0, -30.0, -5.0, 0.5, 100.0)
    assert cmd(p) == (CMD_DASH, 100.0, 0.0)


def test_circle_segment_intersections():
    assert M.circle_segment_intersections(0.0, 0.0, 1.0, -2.0, 0.0, 2.0, 0.0) == 2
    assert M.circle_segment_intersections(0.0, 0.0, 1.0, 0.0, 0.0, 2.0, 0.0) == 1
    assert M.circle_segment_intersections(0.0, 0.0, 1.0, 2.0, 0.0, 3.0, 0.0) == 0
    assert M.circle_segment_intersections(0.0, 0.0, 1.0, -2.0, 2.0, 2.0, 2.0) == 0
    assert M.circle_segment_intersections(0.0, 0.0, 1.0, 0.5, -3.0, 0.5, 3.0) == 2


# --------------------------------------------------------------------------- against librcsc itself

REFERENCE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "intercept_reference.json")


def test_matches_librcsc_on_reference_scenes():
    """librcsc's own Body_GoToPoint2010, Body_StopDash, Body_TurnToPoint and Body_TurnToBall commands for random
    scenes (attacker 7's view; the opponent-control effect included): the same command and result.

    The cases live in intercept_reference.json (see tests/engine/test_intercept.py).
    """
    with open(REFERENCE) as fo:
        cases = json.load(fo)["cases"]
    n = 0
    for case in cases:
        task, ref = case["task"], case["ref"]
        if task[0] not in ("gtp", "stop", "turnpt", "turnball") or case["view"] != "l7":
            continue
        b = Batch(1, 3, case["n_def"], noise=bool(case["noise"]))
        pl = b.players[0]
        for i, (x, y, vx, vy, body, st, ef, rc, cap) in enumerate(case["players"]):
            p = pl[i]
            p["x"], p["y"], p["vx"], p["vy"], p["body"] = x, y, vx, vy, body
            p["stamina"], p["effort"], p["recovery"], p["capacity"] = st, ef, rc, cap
        b.ball[0]["x"], b.ball[0]["y"], b.ball[0]["vx"], b.ball[0]["vy"] = case["ball"]
        f = b.field(0)
        if task[0] == "gtp":
            tx, ty, thr, power, speed, cycle, save, dir_thr = task[1:]
            executed = M.go_to_point(f, 0, tx, ty, thr, power, speed, cycle, bool(save), dir_thr)
        elif task[0] == "stop":
            executed = M.stop_dash(f, 0, bool(task[1]))
        elif task[0] == "turnpt":
            executed = M.turn_to_point(f, 0, task[1], task[2], task[3])
        else:
            executed = M.turn_to_ball(f, 0, task[1])
        c, a, d = cmd(pl[0])
        name = {CMD_DASH: "dash", CMD_TURN: "turn"}.get(c, "none")
        assert [int(executed), name] == ref["cmd"][:2], case
        assert a == pytest.approx(ref["cmd"][2], abs=1e-9)
        if name == "dash":
            assert d == pytest.approx(ref["cmd"][3], abs=1e-9)
        n += 1
    assert n >= 40
