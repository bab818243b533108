"""librcsc's kick table and kicking actions (hfo_sim.engine.kick_table, hfo_sim.engine.kicking).

Two kinds of checks:

- against librcsc itself: ``kicking_reference.json`` holds random scenes with what the
  librcsc HFO pins answered for them (KickTable::simulate, Body_SmartKick, Body_KickOneStep,
  Body_StopBall, Body_HoldBall2008, Body_ClearBall2009, with and without the server's
  noise parameters), the order of its 72 kick tables and calc_max_velocity samples;
- physics: the commands played through the server cycle (noise off) do what the source
  says they do, and hand-computed values of the source's formulas.
"""

from __future__ import annotations

import hashlib
import json
import math
import os

import numpy as np
import pytest

from hfo_sim.engine import kick_table as kt
from hfo_sim.engine import kicking as kk
from hfo_sim.engine import params as P
from hfo_sim.engine import server, world
from hfo_sim.engine.geom import angle_diff, atan2_deg
from hfo_sim.engine.player_type import kick_rate
from hfo_sim.engine.state import CMD_KICK, CMD_TURN, Batch

REFERENCE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "kicking_reference.json")
NAN = math.nan


@pytest.fixture(scope="module")
def reference():
    with open(REFERENCE) as fo:
        return json.load(fo)


def field_of(case):
    """The Batch of a reference case: slot 0 the kicker (unum 7), slot 1 a teammate, then the opponents."""
    sc = case["scene"]
    b = Batch(1, 2, case["n_opp"], noise=bool(case["noise"]))
    pl = b.players[0]
    for i, (x, y, vx, vy, body) in enumerate(sc["players"]):
        pl[i]["x"], pl[i]["y"], pl[i]["vx"], pl[i]["vy"], pl[i]["body"] = x, y, vx, vy, body
    b.ball[0]["x"], b.ball[0]["y"], b.ball[0]["vx"], b.ball[0]["vy"] = sc["ball"]
    return b, b.field(0)


def scene(px, py, body, bx, by, bvx=0.0, bvy=0.0, pvx=0.0, pvy=0.0, opps=()):
    """One kicker (slot 0) and its opponents (x, y, body, [vx, vy]); without opponents one stands far away."""
    b = Batch(1, 1, max(1, len(opps)), noise=False)
    pl = b.players[0]
    pl[0]["x"], pl[0]["y"], pl[0]["body"], pl[0]["vx"], pl[0]["vy"] = px, py, body, pvx, pvy
    pl[1]["x"], pl[1]["y"] = 40.0, -30.0
    for i, o in enumerate(opps):
        pl[1 + i]["x"], pl[1 + i]["y"], pl[1 + i]["body"] = o[:3]
        if len(o) > 3:
            pl[1 + i]["vx"], pl[1 + i]["vy"] = o[3:5]
    b.ball[0]["x"], b.ball[0]["y"], b.ball[0]["vx"], b.ball[0]["vy"] = bx, by, bvx, bvy
    b.game[0]["prev_bx"], b.game[0]["prev_by"] = bx, by
    return b, b.field(0)


def ball_speed_before_decay(b):
    return math.hypot(b.ball[0]["vx"], b.ball[0]["vy"]) / P.BALL_DECAY


def ball_dir(b):
    return atan2_deg(b.ball[0]["vy"], b.ball[0]["vx"])


def cmd(b, k=0):
    p = b.players[0, k]
    return int(p["cmd"]), float(p["cmd_a"]), float(p["cmd_b"])


# --------------------------------------------------------------------------- against librcsc

def test_kick_tables_are_librcscs_in_order(reference):
    """The 72 x 256 (origin, dest) paths in librcsc's order, ties included (libstdc++'s std::sort)."""
    pairs = " ".join("%d,%d" % (o, d) for o, d in zip(kt.PATH_ORIGIN.ravel(), kt.PATH_DEST.ravel()))
    assert hashlib.sha256(pairs.encode()).hexdigest() == reference["table_order_sha256"]


def test_calc_max_velocity_matches_librcsc(reference):
    for a, k, vx, vy, rx, ry in reference["calc_max_velocity"]:
        assert kt.calc_max_velocity(a, k, vx, vy) == pytest.approx((rx, ry), abs=1e-12)


def _check_sequence(case, got):
    ref = case["ref"]
    ok, speed, power, n, flag, score, pos = got
    assert (ok, n, flag) == (ref["ok"], ref["n"], ref["flag"]), case["task"]
    assert speed == pytest.approx(ref["speed"], abs=1e-9)
    assert power == pytest.approx(ref["power"], abs=1e-7)
    assert score == pytest.approx(ref["score"], abs=1e-6)
    assert pos[:n].ravel().tolist() == pytest.approx(ref["pos"], abs=1e-9)


def _check_command(case, b, ret):
    ref = case["ref"]
    c, a, d = cmd(b)
    name = {CMD_KICK: "kick", CMD_TURN: "turn"}.get(c, "none")
    assert (int(ret), name) == (ref["ret"], ref["cmd"]), case["task"]
    assert a == pytest.approx(ref["a"], abs=1e-9)
    if name == "kick":
        assert angle_diff(d, ref["b"]) < 1e-9


def _cases(reference, kind):
    cases = [c for c in reference["cases"] if c["task"][0] == kind]
    assert cases
    return cases


def test_kick_table_simulate_matches_librcsc(reference):
    for case in _cases(reference, "kt"):
        b, f = field_of(case)
        pos = np.empty((3, 2))
        got = kt.kick_table_sequence(f, 0, *case["task"][1:6], pos)
        _check_sequence(case, got + (pos,))
        ok, speed, power, n, fx, fy = kt.kick_table_simulate(f, 0, *case["task"][1:6])
        assert (ok, n) == (bool(case["ref"]["ok"]), case["ref"]["n"])
        if n:
            assert (fx, fy) == pytest.approx(case["ref"]["pos"][:2], abs=1e-9)


def test_second_simulation_of_a_cycle_matches_librcsc(reference):
    """librcsc keeps the current state's release flags of earlier calls in the same cycle (the carry)."""
    for case in _cases(reference, "kt2"):
        b, f = field_of(case)
        t = case["task"]
        carry = kt.kick_table_simulate_carry(f, 0, *t[1:6], 0)[-1]
        pos = np.empty((3, 2))
        got = kt._simulate(f, 0, t[1], t[2], *t[6:9], carry, pos)
        _check_sequence(case, got[:6] + (pos,))


@pytest.mark.parametrize("kind", ["smart", "onestep", "stop", "hold", "clear"])
def test_actions_match_librcsc(reference, kind):
    for case in _cases(reference, kind):
        b, f = field_of(case)
        t = case["task"]
        if kind == "smart":
            ret = kk.smart_kick(f, 0, *t[1:6])
        elif kind == "onestep":
            ret = kk.kick_one_step(f, 0, t[1], t[2], t[3], bool(t[4]))
        elif kind == "stop":
            ret = kk.stop_ball(f, 0)
        elif kind == "hold":
            do_turn, ttx, tty, valid, ktx, kty = t[1:]
            ret = kk.hold_ball(f, 0, bool(do_turn), ttx, tty, ktx if valid else NAN, kty if valid else NAN)
        else:
            ret = kk.clear_ball(f, 0)
        _check_command(case, b, ret)


def test_two_smart_kicks_in_one_cycle_match_librcsc(reference):
    for case in _cases(reference, "smart2"):
        b, f = field_of(case)
        t = case["task"]
        r1, carry = kk.smart_kick_carry(f, 0, *t[1:6], 0)
        r2, _ = kk.smart_kick_carry(f, 0, t[1], t[2], *t[6:9], carry)
        assert int(r1) == case["ref"]["ret1"]
        _check_command(case, b, r2)


# --------------------------------------------------------------------------- the static table

def test_state_grid():
    """35 states on circles of 0.595, 0.735 and 0.875 m (0.3 + 0.7 * {0.3, 0.5, 0.7} + 0.085) from -180 deg."""
    assert (kt.NEAR_DIST, kt.MID_DIST, kt.FAR_DIST) == pytest.approx((0.595, 0.735, 0.875), abs=1e-12)
    assert kt.STATE_X.shape == (35,)
    expect = ([(kt.NEAR_DIST, -180.0 + 45.0 * i) for i in range(8)]
              + [(kt.MID_DIST, -180.0 + 30.0 * i) for i in range(12)]
              + [(kt.FAR_DIST, -180.0 + 24.0 * i) for i in range(15)])
    for s, (d, a) in enumerate(expect):
        assert kt.STATE_X[s] == pytest.approx(d * math.cos(math.radians(a)), abs=1e-12)
        assert kt.STATE_Y[s] == pytest.approx(d * math.sin(math.radians(a)), abs=1e-12)
        # kick rate 0.027 * (1 - 0.25 |a| / 180 - 0.25 (d - 0.385) / 0.7)
        assert kt.STATE_KRATE[s] == pytest.approx(0.027 * (1 - 0.25 * abs(a) / 180 - 0.25 * (d - 0.385) / 0.7))


def test_tables_sorted_fastest_first_then_cheapest():
    assert kt.PATH_ORIGIN.shape == (72, 256)
    for d in range(72):
        ms = kt.PATH_MAX_SPEED[d]
        pw = kt.PATH_POWER[d]
        assert np.all(np.diff(ms) <= 0.0)
        same = np.diff(ms) == 0.0
        assert np.all(np.diff(pw)[same] >= 0.0)
        assert ms[0] <= P.BALL_SPEED_MAX + 1e-12


# --------------------------------------------------------------------------- calc_max_velocity by hand

@pytest.mark.parametrize("angle, krate, v, expect", [
    (30.0, 0.027, (0.0, 0.0), (2.7 * math.cos(math.radians(30)), 2.7 * math.sin(math.radians(30)))),  # accel cap 2.7
    (0.0, 0.02, (0.0, 0.0), (2.0, 0.0)),          # 100 * kick rate
    (0.0, 0.02, (1.0, 0.0), (3.0, 0.0)),          # 1 + 2 = 3: exactly the top speed
    (0.0, 0.02, (1.5, 0.0), (3.0, 0.0)),          # 3.5 cut to 3 (the circle holds the origin)
    (0.0, 0.02, (0.0, 1.0), (math.sqrt(3.0), 0.0)),   # circle (0, 1) r 2 meets the x axis at sqrt(3)
    (0.0, 0.01, (2.5, 0.5), (3.0, 0.0)),          # two points 2.5 +- 0.866: the far one cut to 3
    (0.0, 0.01, (0.0, 2.0), (0.0, 0.0)),          # the ray misses the circle
    (0.0, 0.005, (4.0, 0.0), (0.0, 0.0)),         # both points faster than 3
])
def test_calc_max_velocity_by_hand(angle, krate, v, expect):
    assert kt.calc_max_velocity(angle, krate, *v) == pytest.approx(expect, abs=1e-9)


# --------------------------------------------------------------------------- smart kick, played

def test_one_step_request_is_one_kick_at_the_exact_speed():
    """Ball at rest 0.6 m ahead: 1.5 m/cycle toward a point ahead-left is one kick, within the rounding of the power."""
    b, f = scene(20.0, 5.0, 0.0, 20.6, 5.0)
    tx, ty = 40.0, 12.0
    ok, speed, power, n, fx, fy = kt.kick_table_simulate(f, 0, tx, ty, 1.5, 1.5, 3)
    assert ok and n == 1 and speed == 1.5
    krate = world.self_kick_rate(f, 0)
    assert power == pytest.approx(1.5 / krate)      # from rest the acceleration is the velocity
    assert kk.smart_kick(f, 0, tx, ty, 1.5, 1.5, 3)
    assert cmd(b)[0] == CMD_KICK
    server.server_cycle(f)
    assert ball_speed_before_decay(b) == pytest.approx(1.5, abs=1e-4)     # power is sent to 0.001
    assert angle_diff(ball_dir(b), atan2_deg(ty - 5.0, tx - 20.6)) < 1e-6
    assert (b.ball[0]["x"], b.ball[0]["y"]) == pytest.approx((fx, fy), abs=1e-4)


def _play_plan(b, f, pos, n):
    """Kick the ball to each planned position in turn; returns whether the ball touched the kicker during the kicks."""
    touched = False
    for j in range(n):
        assert world.is_kickable(f, 0)
        ax = (pos[j, 0] - b.ball[0]["x"]) - b.ball[0]["vx"]
        ay = (pos[j, 1] - b.ball[0]["y"]) - b.ball[0]["vy"]
        assert world.command_kick_accel(f, 0, ax, ay)
        server.server_cycle(f)
        touched |= bool(b.players[0, 0]["collided_ball"])
        assert (b.ball[0]["x"], b.ball[0]["y"]) == pytest.approx(tuple(pos[j]), abs=2e-3)
    return touched


@pytest.mark.parametrize("target_angle", [0.0, 30.0, 90.0, 150.0, 180.0, -120.0])
def test_full_speed_kick_from_rest(target_angle):
    """3.0 m/cycle from a ball at rest in front: the plan needs 2-3 kicks; played as planned it leaves at
    3.0 toward the target; re-planned every cycle as the agents do, it leaves at >= 2.5 within 4 kicks."""
    a = math.radians(target_angle)
    tx, ty = 20.0 + 20.0 * math.cos(a), 5.0 + 20.0 * math.sin(a)
    b, f = scene(20.0, 5.0, 0.0, 20.6, 5.0)
    pos = np.empty((3, 2))
    ok, speed, power, n, flag, score = kt.kick_table_sequence(f, 0, tx, ty, 3.0, 2.5, 3, pos)
    assert ok and speed == 3.0 and 2 <= n <= 3
    assert not _play_plan(b, f, pos, n)
    assert ball_speed_before_decay(b) == pytest.approx(3.0, abs=1e-3)
    assert angle_diff(ball_dir(b), atan2_deg(ty - pos[n - 2, 1], tx - pos[n - 2, 0])) < 0.05

    b, f = scene(20.0, 5.0, 0.0, 20.6, 5.0)
    for kicks in range(1, 5):
        assert kk.smart_kick(f, 0, tx, ty, 3.0, 2.5, 3)
        server.server_cycle(f)
        assert not b.players[0, 0]["collided_ball"]
        if not world.is_kickable(f, 0):
            break
    assert not world.is_kickable(f, 0)
    assert ball_speed_before_decay(b) >= 2.5
    assert angle_diff(ball_dir(b), atan2_deg(ty - b.ball[0]["y"], tx - b.ball[0]["x"])) < 1.0


def test_planned_sub_targets_never_touch_the_kicker():
    """Random scenes: every planned kick before the release leaves the ball clear of the kicker's body (no collision
    in those cycles) and where the plan says; the release itself reaches the planned speed unless it hits the body."""
    rng = np.random.default_rng(7)
    released_into_body = 0
    multi = 0
    for _ in range(200):
        px, py, body = rng.uniform(-40, 40), rng.uniform(-25, 25), rng.uniform(-180, 180)
        sa, spd = rng.uniform(-math.pi, math.pi), rng.choice([0.0, rng.uniform(0.0, 0.5)])
        d, a = rng.uniform(0.45, 1.0), rng.uniform(-math.pi, math.pi)
        ba, bs = rng.uniform(-math.pi, math.pi), rng.choice([0.0, rng.uniform(0.0, 1.0)])
        b, f = scene(px, py, body, px + d * math.cos(a), py + d * math.sin(a), bs * math.cos(ba), bs * math.sin(ba),
                     spd * math.cos(sa), spd * math.sin(sa))
        t = rng.uniform(-math.pi, math.pi)
        tx, ty = px + 20.0 * math.cos(t), py + 20.0 * math.sin(t)
        fs = rng.uniform(1.0, 3.0)
        pos = np.empty((3, 2))
        ok, speed, power, n, flag, score = kt.kick_table_sequence(f, 0, tx, ty, fs, 0.9 * fs, 3, pos)
        assert n >= 1
        multi += n > 1
        assert not _play_plan(b, f, pos, n - 1)
        kicked = world.command_kick_accel(f, 0, (pos[n - 1, 0] - b.ball[0]["x"]) - b.ball[0]["vx"],
                                         (pos[n - 1, 1] - b.ball[0]["y"]) - b.ball[0]["vy"])
        assert kicked
        server.server_cycle(f)
        if b.players[0, 0]["collided_ball"]:
            released_into_body += 1
            continue
        assert ball_speed_before_decay(b) == pytest.approx(min(speed, P.BALL_SPEED_MAX), abs=2e-3)
    assert multi > 20
    assert released_into_body <= 5          # librcsc's release check is broken (see the next test)


def test_release_collision_check_quirk():
    """checkCollisionAfterRelease compares the kicker's position with the release *velocity*: a one-kick release
    that ends inside the kicker is planned anyway, and the same geometry near the field's centre is refused."""
    # ball 0.6 m behind, 0.8 m/cycle forward: it ends 0.2 m in front of the kicker's centre
    b, f = scene(20.0, 0.0, 0.0, 19.4, 0.0)
    pos = np.empty((3, 2))
    ok, speed, power, n, flag, score = kt.kick_table_sequence(f, 0, 40.0, 0.0, 0.8, 0.7, 1, pos)
    assert ok and n == 1 and not flag & kt.SELF_COLLISION
    assert tuple(pos[0]) == pytest.approx((20.2, 0.0))
    assert kk.smart_kick(f, 0, 40.0, 0.0, 0.8, 0.7, 1)
    server.server_cycle(f)
    assert b.players[0, 0]["collided_ball"]
    # the kicker at (0.8, 0) stands on the release velocity's tip (0.8, 0): no one-step candidate at all
    b, f = scene(0.8, 0.0, 0.0, 0.2, 0.0)
    ok, speed, power, n, flag, score = kt.kick_table_sequence(f, 0, 20.8, 0.0, 0.8, 0.7, 1, pos)
    assert not ok and n == 0


def test_release_interference_is_carried_to_later_calls_of_the_cycle():
    """An opponent 2.4 m ahead of the ball takes a 2.5 m/cycle release (RELEASE_INTERFERE); a second, slower
    request in the same cycle still finds the current state marked, so it gets no one-step kick."""
    b, f = scene(20.0, 0.0, 0.0, 20.6, 0.0, opps=((23.0, 0.0, 180.0),))
    r = kt.kick_table_simulate_carry(f, 0, 40.0, 0.0, 2.5, 2.0, 1, 0)
    carry = r[-1]
    assert carry & kt.RELEASE_INTERFERE
    fresh = kt.kick_table_simulate_carry(f, 0, 40.0, 0.0, 1.0, 0.9, 1, 0)
    assert fresh[3] == 1 and fresh[1] == 1.0
    later = kt.kick_table_simulate_carry(f, 0, 40.0, 0.0, 1.0, 0.9, 1, carry)
    assert later[3] == 0 and not later[0]


def test_smart_kick_that_cannot_reach_the_threshold_holds_the_ball():
    """3.0 in one kick from rest is impossible (max 100 * kick rate < 2.7): Body_HoldBall2008(false, t, t), False."""
    b, f = scene(20.0, 5.0, 0.0, 20.6, 5.0)
    assert not kk.smart_kick(f, 0, 40.0, 5.0, 3.0, 3.0, 1)
    got = cmd(b)
    b2, f2 = scene(20.0, 5.0, 0.0, 20.6, 5.0)
    kk.hold_ball(f2, 0, False, 40.0, 5.0, 40.0, 5.0)
    assert got == cmd(b2)


def test_no_kick_when_the_ball_is_not_kickable():
    b, f = scene(20.0, 5.0, 0.0, 21.1, 5.0)        # 1.1 m > 1.03
    for ret in (kk.smart_kick(f, 0, 40.0, 5.0, 2.0, 1.0, 3), kk.kick_one_step(f, 0, 40.0, 5.0, 2.0, False),
                kk.stop_ball(f, 0), kk.hold_ball(f, 0, False, 0.0, 0.0, NAN, NAN)):
        assert not ret
    assert cmd(b)[0] == 0


# --------------------------------------------------------------------------- one step kick

def test_kick_one_step_exact_velocity():
    """Ball rolling (0.3, -0.2), target up-left: the new velocity is 1.2 m/cycle toward the target."""
    b, f = scene(10.0, 0.0, 45.0, 10.4, 0.3, 0.3, -0.2)
    tx, ty = 0.0, 20.0
    assert kk.kick_one_step(f, 0, tx, ty, 1.2, False)
    server.server_cycle(f)
    assert ball_speed_before_decay(b) == pytest.approx(1.2, abs=1e-4)
    assert angle_diff(ball_dir(b), atan2_deg(ty - 0.3, tx - 10.4)) < 1e-3


def test_kick_one_step_too_fast_gives_the_max_possible_speed():
    """From rest, 3.0 asked: the ball gets 100 * kick rate along the target direction (kick rate at 0.6 m, 0 deg)."""
    b, f = scene(10.0, 0.0, 0.0, 10.6, 0.0)
    krate = kick_rate(0.6, 0.0)
    assert kk.kick_one_step(f, 0, 30.0, 0.0, 3.0, False)
    assert cmd(b)[1] == pytest.approx(100.0)
    server.server_cycle(f)
    assert ball_speed_before_decay(b) == pytest.approx(100.0 * krate, abs=1e-6)


def test_max_possible_vel_without_solution_returns_the_stopping_acceleration():
    """Body_KickOneStep::get_max_possible_vel: a ray missing the circle gives -velocity (cut to the max accel)."""
    assert kk.max_possible_vel(0.0, 0.01, 0.0, 2.0) == pytest.approx((0.0, -1.0))
    assert kk.max_possible_vel(0.0, 0.01, 0.0, 0.5) == pytest.approx((math.sqrt(0.75), 0.0))   # the ray hits


# --------------------------------------------------------------------------- stop / hold

def test_stop_ball_stops_a_rolling_ball_where_it_is():
    """Player at rest, ball 0.7 m away rolling (0.4, 0.3): one kick cancels its velocity; it stays 0.7 m away."""
    b, f = scene(20.0, 0.0, 0.0, 20.7, 0.0, 0.4, 0.3)
    assert kk.stop_ball(f, 0)
    server.server_cycle(f)
    assert math.hypot(b.ball[0]["vx"], b.ball[0]["vy"]) < 1e-4
    assert world.ball_dist_from(f, 0) == pytest.approx(0.7, abs=1e-4)


def test_stop_ball_pulls_a_far_ball_in_and_turns_when_nothing_to_do():
    b, f = scene(20.0, 0.0, 0.0, 21.02, 0.0)          # beyond kickable_area - 0.1 = 0.985: pulled to 0.985
    assert kk.stop_ball(f, 0)
    server.server_cycle(f)
    assert world.ball_dist_from(f, 0) == pytest.approx(P.KICKABLE_AREA - 0.1, abs=1e-4)
    b, f = scene(20.0, 0.0, 0.0, 20.7, 0.0)           # at rest within the band: no kick, turn 0
    assert not kk.stop_ball(f, 0)
    assert cmd(b) == (CMD_TURN, 0.0, 0.0)


def test_hold_ball_keeps_the_ball_from_a_near_opponent():
    """An opponent 2 m away: ten cycles of hold keep the ball kickable and no closer to the opponent."""
    ox, oy = 22.0, 1.0
    b, f = scene(20.0, 0.0, 0.0, 20.6, 0.2, opps=((ox, oy, 180.0),))
    start = math.hypot(b.ball[0]["x"] - ox, b.ball[0]["y"] - oy)
    for _ in range(10):
        assert kk.hold_ball(f, 0, False, 0.0, 0.0, NAN, NAN)
        server.server_cycle(f)
        assert world.is_kickable(f, 0)
    assert math.hypot(b.ball[0]["x"] - ox, b.ball[0]["y"] - oy) >= start


def test_hold_ball_keeps_the_ball_opposite_the_kick_target():
    """keepReverse: with a kick target ahead the ball goes to the far side of the player (0.875 m when safe)."""
    b, f = scene(20.0, 0.0, 0.0, 20.6, 0.0)
    assert kk.hold_ball(f, 0, False, 0.0, 0.0, 40.0, 0.0)
    server.server_cycle(f)
    assert b.ball[0]["x"] < 20.0 and world.is_kickable(f, 0)
    assert world.ball_dist_from(f, 0) == pytest.approx(0.3 + 0.7 * 0.7 + 0.085, abs=1e-3)


def test_hold_ball_turns_toward_the_face_point():
    """turnToPoint: ball safe next cycle, body 90 deg off: turn toward (47.5, 0), or the turn target with do_turn."""
    b, f = scene(20.0, 0.0, 90.0, 20.0, 0.6)
    assert kk.hold_ball(f, 0, False, 0.0, 0.0, NAN, NAN)
    c = cmd(b)
    assert c[0] == CMD_TURN and c[1] == pytest.approx(-90.0)
    b, f = scene(20.0, 0.0, 90.0, 20.0, 0.6)
    assert kk.hold_ball(f, 0, True, 20.0, -30.0, NAN, NAN)
    c = cmd(b)
    assert c[0] == CMD_TURN and abs(c[1]) == pytest.approx(180.0)


# --------------------------------------------------------------------------- clear

@pytest.mark.parametrize("body, opps", [
    (180.0, ()), (0.0, ()), (90.0, ()),
    (180.0, ((-40.0, 8.0, 180.0),)), (90.0, ((-40.0, 8.0, 180.0),)),
    (0.0, ((-44.0, 4.0, 180.0),)),
])
def test_clear_ball_sends_the_ball_away_from_our_goal(body, opps):
    """A player at (-45, 3) near our goal (x = -52.5): after the clear the ball runs away from our goal."""
    a = math.radians(body)
    b, f = scene(-45.0, 3.0, body, -45.0 + 0.6 * math.cos(a), 3.0 + 0.6 * math.sin(a), opps=opps)
    for _ in range(5):
        if not world.is_kickable(f, 0):
            break
        kk.clear_ball(f, 0)
        server.server_cycle(f)
    assert not world.is_kickable(f, 0)
    assert b.ball[0]["vx"] > 0.0
    assert ball_speed_before_decay(b) > 2.0


def test_clear_ball_with_a_kickable_opponent_kicks_once_toward_plus_x():
    b, f = scene(-45.0, 3.0, 90.0, -44.4, 3.0, opps=((-44.0, 4.0, 180.0),))
    assert world.exist_kickable_opponent(f, 0)
    assert kk.clear_ball(f, 0)
    server.server_cycle(f)
    assert angle_diff(ball_dir(b), 0.0) < 1e-3


def test_clear_course_by_hand():
    """No opponent: the first clear point (x_self + 50, 32 * sign(ball y)) is free; with the ball at y <= 0 it is -32."""
    b, f = scene(-45.0, 3.0, 0.0, -44.4, 3.0)
    b.players[0, 1]["enabled"] = False
    assert kk.clear_course(f, 0) == pytest.approx(atan2_deg(32.0 - 3.0, 5.0 + 44.4))
    b, f = scene(-45.0, -3.0, 0.0, -44.4, 0.0)
    b.players[0, 1]["enabled"] = False
    assert kk.clear_course(f, 0) == pytest.approx(atan2_deg(-32.0, 5.0 + 44.4))


def test_exist_kickable_opponent_threshold():
    """Nearest opponent to the ball within 1.085 + min(0.25, 0.02 my ball dist) + min(0.25, 0.02 its dist from me)."""
    # me at (0, 0), ball at (0.5, 0): ball error 0.01; opponent on the x axis at x: its error 0.02 x
    for x, expect in ((0.5 + 1.085 + 0.01 + 0.02 * 1.62 - 1e-3, True), (0.5 + 1.085 + 0.01 + 0.02 * 1.63 + 1e-3, False)):
        b, f = scene(0.0, 10.0, 0.0, 0.5, 10.0, opps=((x, 10.0, 0.0),))
        assert world.exist_kickable_opponent(f, 0) == expect


def test_noise_margins_follow_the_servers_noise():
    """The kick-miss flag of a two-step kick (my noise 0.1 * 0.96 + ball noise 0.05 * move > 1.085 - 0.875 - 0.05
    for a far sub-target) is raised with the server's noise and not under --deterministic (game.noise 0)."""
    a = math.radians(-116.5)
    b, f = scene(20.0, 0.0, 0.0, 20.0 + 0.928 * math.cos(a), 0.928 * math.sin(a), pvx=0.96)
    t = math.radians(90.8)
    tx, ty = 20.0 + 20.0 * math.cos(t), 20.0 * math.sin(t)
    pos = np.empty((3, 2))
    assert kt.agent_rands(f) == (0.0, 0.0, 0.0)
    quiet = kt.kick_table_sequence(f, 0, tx, ty, 2.79, 2.79 * 0.9, 2, pos)
    b.game[0]["noise"] = 1.0
    assert kt.agent_rands(f) == (P.PLAYER_RAND, P.BALL_RAND, 0.0)      # the agent's own kick_rand is 0
    noisy = kt.kick_table_sequence(f, 0, tx, ty, 2.79, 2.79 * 0.9, 2, pos)
    assert noisy[:4] == quiet[:4] and noisy[3] == 2
    assert noisy[4] == kt.KICK_MISS_POSSIBILITY and quiet[4] == 0
    assert noisy[5] == pytest.approx(quiet[5] - 30.0)
