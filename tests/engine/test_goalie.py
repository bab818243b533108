"""The agent2d goalie (hfo_sim.engine.goalie) against the source's rules, worked by hand, and in play.

Scenes are written in the goalie's own frame (its goal at x = -52.5, as the agent2d
source); :class:`Scene` stores them in the global frame and runs the goalie the way the
driver does: mirror the field (frame.mirror_into), act, copy the command back
(frame.copy_back), then one server cycle (server.server_cycle) of the global field.
"""

import math

import pytest

from hfo_sim.engine import frame, goalie, intercept, rng, server, strategy, world
from hfo_sim.engine import params as P
from hfo_sim.engine.geom import normalize_angle
from hfo_sim.engine.player_type import effective_turn
from hfo_sim.engine.referee import CAPTURED_BY_DEFENSE, IN_GAME
from hfo_sim.engine.state import (CATCH_TIME_NEVER, CMD_CATCH, CMD_DASH, CMD_KICK, CMD_NONE, CMD_TACKLE, CMD_TURN,
                                  Batch)

FAR = (0.0, 30.0)        # an attacker out of the play (goalie frame; global (0, -30) is in the HFO area)


class Scene:
    """A field of ``n_off`` attackers and ``n_def`` defenders (goalie first), placed in the goalie's frame."""

    def __init__(self, n_off=1, n_def=1, seed=0):
        self.B = Batch(1, n_off, n_def, noise=False)
        self.M = Batch(1, n_off, n_def, noise=False)       # the goalie's mirrored view
        rng.seed_stream(self.B.game[0]["rng"], seed)
        self.f = self.B.field(0)
        self.m = self.M.field(0)
        self.g = n_off                                       # the goalie's slot
        for k in range(n_off + n_def):
            self.put(k, FAR[0] - 3.0 * k, FAR[1])

    def put(self, k, x, y, vx=0.0, vy=0.0, body=0.0):
        p = self.B.players[0, k]
        p["x"], p["y"], p["vx"], p["vy"] = -x, -y, -vx, -vy
        p["body"] = normalize_angle(body + 180.0)

    def ball(self, x, y, vx=0.0, vy=0.0):
        b = self.B.ball[0]
        b["x"], b["y"], b["vx"], b["vy"] = -x, -y, -vx, -vy
        self.B.game[0]["prev_bx"] = -x
        self.B.game[0]["prev_by"] = -y

    def pos(self, k):
        """(x, y, vx, vy, body) of slot k in the goalie's frame."""
        p = self.B.players[0, k]
        return -p["x"], -p["y"], -p["vx"], -p["vy"], normalize_angle(p["body"] + 180.0)

    def ball_pos(self):
        b = self.B.ball[0]
        return -b["x"], -b["y"], -b["vx"], -b["vy"]

    def view(self):
        """The goalie's field (the mirrored copy), up to date."""
        frame.mirror_into(self.f, self.m)
        return self.m

    def act(self):
        """goalie_act on the mirrored field; the command copied back to the global one. Returns the goalie record."""
        m = self.view()
        goalie.goalie_act(m, self.g)
        frame.copy_back(m, self.f, self.g)
        return self.B.players[0, self.g]

    def step(self):
        cmd = self.act()["cmd"]
        server.server_cycle(self.f)
        return cmd

    @property
    def status(self):
        return self.B.game[0]["status"]

    @property
    def time(self):
        return self.B.game[0]["time"]


# --------------------------------------------------------------------------- the catch

def test_catch_condition_ban_distance_and_area():
    s = Scene()
    g = s.g
    s.put(g, -50.0, 0.0)
    s.ball(-49.0, 0.5)                          # 1.118 m away, inside the shrunk area
    m = s.view()
    assert goalie.goalie_can_catch(m, g)
    # the ban: the next catch only when time > catch_time + 5
    m.pl[g]["catch_time"] = 10
    for t, ok in ((15, False), (16, True)):
        m.game["time"] = t
        assert goalie.goalie_can_catch(m, g) == ok, t
    m.pl[g]["catch_time"] = CATCH_TIME_NEVER
    # the distance: strictly nearer than catchable_area - 0.05 = 1.25 m
    for d, ok in ((1.249, True), (1.251, False)):
        s.ball(-50.0 + d, 0.0)
        assert goalie.goalie_can_catch(s.view(), g) == ok, d
    # the area: [-52.5, -37] x [-19.16, 19.16]; the real penalty area reaches x = -36
    s.put(g, -37.5, 0.0)
    for bx, ok in ((-37.0, True), (-36.99, False)):
        s.ball(bx, 0.0)
        assert goalie.goalie_can_catch(s.view(), g) == ok, bx
    s.put(g, -45.0, 18.5)
    for by, ok in ((19.16, True), (19.17, False)):
        s.ball(-45.0, by)
        assert goalie.goalie_can_catch(s.view(), g) == ok, by


def test_catches_a_slow_ball_in_its_area_and_the_trial_ends():
    s = Scene()
    s.put(s.g, -50.0, 0.0)
    s.ball(-48.9, 0.4, -0.1, 0.0)
    assert s.step() == CMD_CATCH
    assert s.B.players[0, s.g]["catch_time"] == 1            # the cycle after the catch command
    # the server moved the goalie next to the ball: HFO's referee ends the trial
    x, y, *_ = s.pos(s.g)
    bx, by, *_ = s.ball_pos()
    assert math.hypot(bx - x, by - y) < P.KICKABLE_AREA
    assert s.status == CAPTURED_BY_DEFENSE


def test_no_catch_outside_the_area_or_within_the_ban():
    s = Scene()
    s.put(s.g, -36.5, 0.0)
    s.ball(-35.6, 0.0)                                        # 0.9 m ahead but beyond x = -37
    assert s.act()["cmd"] != CMD_CATCH
    s = Scene()
    s.put(s.g, -50.0, 0.0)
    s.ball(-48.9, 0.4)
    s.B.game[0]["time"] = 20
    s.B.players[0, s.g]["catch_time"] = 16                    # caught at 15: 20 > 21 is false
    assert s.act()["cmd"] != CMD_CATCH
    s.B.game[0]["time"] = 22
    assert s.act()["cmd"] == CMD_CATCH


# --------------------------------------------------------------------------- the kick

def test_clears_a_kickable_ball_away_from_its_goal():
    # outside the catch area (x > -37), the ball kickable; an attacker next to it: a one-step
    # clear toward +x at full speed (Body_ClearBall with a kickable opponent)
    s = Scene()
    s.put(s.g, -36.2, 0.0, body=0.0)
    s.ball(-35.6, 0.0)
    s.put(0, -35.6, 1.0)
    assert s.step() == CMD_KICK
    bx, by, bvx, bvy = s.ball_pos()
    assert bvx > 1.0
    # and with nobody near: the ball leaves fast toward the far side within two kicks
    s = Scene()
    s.put(s.g, -36.2, 5.0, body=0.0)
    s.ball(-35.6, 5.0)
    for _ in range(2):
        if s.step() != CMD_KICK:
            break
    bx, by, bvx, bvy = s.ball_pos()
    assert bvx > 0.5 and math.hypot(bvx, bvy) > 1.5


# --------------------------------------------------------------------------- chasing

def test_chase_rules_with_given_reach_cycles():
    s = Scene()
    g = s.g
    s.put(g, -50.0, 0.0)
    s.ball(-44.0, 8.0, -0.3, 0.0)                # not in the danger area, not a shot (too slow)
    s.put(0, -20.0, 25.0)
    m = s.view()
    assert not goalie.is_ball_shoot_moving(m, g, False, False)
    # the intercept point (ball after 10 cycles) lies in the area, no attacker nearer: chase
    assert goalie.is_ball_chase_situation(m, g, 10, 30, False, False)
    # an attacker reaching it 2 cycles before us: no
    assert not goalie.is_ball_chase_situation(m, g, 10, 8, False, False)
    assert goalie.is_ball_chase_situation(m, g, 10, 9, False, False)
    # an attacker standing more than 2 m nearer our intercept point than we are: no
    ix, iy = -44.0 - 0.3 * (1 - 0.94 ** 10) / 0.06, 8.0
    my_dist = math.hypot(ix + 50.0, iy)
    s.put(0, ix, iy + my_dist - 2.1)
    assert not goalie.is_ball_chase_situation(s.view(), g, 10, 30, False, False)
    s.put(0, ix, iy + my_dist - 1.9)
    assert goalie.is_ball_chase_situation(s.view(), g, 10, 30, False, False)
    # a teammate can kick and no attacker can: leave it
    assert not goalie.is_ball_chase_situation(s.view(), g, 10, 30, True, False)
    # the intercept point outside the shrunk area (x > -36 - (1 + 0.1 * ball distance)): no
    s.put(0, -20.0, 25.0)
    s.ball(-40.0, 8.0, 0.5, 0.0)
    assert not goalie.is_ball_chase_situation(s.view(), g, 10, 30, False, False)


def test_danger_area_and_shot_rules():
    s = Scene()
    g = s.g
    s.put(g, -50.0, 0.0)
    s.put(0, -20.0, 25.0)
    # ball next in front of the goal (x < -44.5, |y| < 10.01)
    s.ball(-46.0, 2.0)
    m = s.view()
    assert goalie.is_ball_chase_situation(m, g, 3, 1, False, False)       # 4.5 m away; the attacker not 4 cycles sooner
    assert not goalie.is_ball_chase_situation(m, g, 6, 2, False, False)   # an attacker 4 cycles sooner, within 6
    assert not goalie.is_ball_chase_situation(m, g, 1, 30, True, False)   # a teammate has it: no back pass
    s.ball(-48.0, 1.0)                                                    # 2.2 m away, we reach it in 3
    assert goalie.is_ball_chase_situation(s.view(), g, 3, 0, False, False)
    # a shot: ball at x < -40 moving > 0.5 toward the goal mouth, stopping behind x = -50.5
    s.ball(-41.0, 3.0, -2.0, -0.1)
    m = s.view()
    assert goalie.is_ball_shoot_moving(m, g, False, False)
    assert not goalie.is_ball_shoot_moving(m, g, False, True)            # an attacker has it
    assert goalie.is_ball_chase_situation(m, g, 4, 5, False, False)
    assert goalie.is_ball_chase_situation(m, g, 5, 4, False, False)      # not first, but our point is in the area
    assert not goalie.is_ball_chase_situation(m, g, 5, 3, False, False)  # an attacker 2 cycles sooner
    s.ball(-38.0, 3.0, -2.0, -0.1)                                        # not yet inside x = -40
    assert not goalie.is_ball_shoot_moving(s.view(), g, False, False)
    s.ball(-41.0, 3.0, -2.0, 1.5)                                         # wide of the goal
    assert not goalie.is_ball_shoot_moving(s.view(), g, False, False)


def test_comes_out_for_a_slow_loose_ball_in_the_box_and_gets_it():
    s = Scene()
    s.put(s.g, -50.0, 0.0, body=0.0)
    s.ball(-44.0, 8.0, -0.3, 0.0)
    s.put(0, -20.0, 25.0)
    m = s.view()
    self_min = intercept.self_reach_cycle(m, s.g)
    opp_min = intercept.opponent_reach_cycle(m, s.g)
    assert self_min < opp_min
    assert goalie.is_ball_chase_situation(m, s.g, self_min, opp_min, False, False)
    for _ in range(self_min + 6):
        s.step()
        if s.status != IN_GAME:
            break
    assert s.status == CAPTURED_BY_DEFENSE
    x, y, *_ = s.pos(s.g)
    assert x > -48.0 and y > 4.0                               # it went out to the ball


def test_go_to_catch_point_dashes_forward_back_or_turns():
    s = Scene()
    g = s.g
    s.put(g, -45.0, 0.0, body=0.0)
    s.ball(-30.0, 0.0)
    for (tx, ty), cmd, a in (((-40.0, 0.5), CMD_DASH, 100.0),     # within atan(1.17 / 5) = 13.2 deg ahead
                             ((-50.0, 0.5), CMD_DASH, -100.0),    # the same behind
                             ((-42.0, 2.0), CMD_TURN, None),      # 33.7 deg: turn the front
                             ((-48.0, 2.0), CMD_TURN, None)):     # 146.3 deg: turn the back
        m = s.view()
        goalie.go_to_catch_point(m, g, tx, ty)
        p = m.pl[g]
        assert p["cmd"] == cmd, (tx, ty)
        if a is not None:
            assert p["cmd_a"] == pytest.approx(a)
    m = s.view()
    goalie.go_to_catch_point(m, g, -42.0, 2.0)
    assert m.pl[g]["cmd_a"] == pytest.approx(math.degrees(math.atan2(2.0, 3.0)), abs=1e-3)
    goalie.go_to_catch_point(m, g, -48.0, 2.0)
    assert m.pl[g]["cmd_a"] == pytest.approx(normalize_angle(math.degrees(math.atan2(2.0, -3.0)) - 180.0), abs=1e-3)


def test_catches_a_shot_in_the_global_frame():
    # global coordinates: the goalie defends x = +52.5
    s = Scene()
    b = s.B
    p = b.players[0, s.g]
    p["x"], p["y"], p["body"] = 49.8, 0.0, 180.0
    q = b.players[0, 0]
    q["x"], q["y"] = 20.0, 20.0
    d = math.hypot(52.5 - 38.0, 0.0 + 2.0)
    ball = b.ball[0]
    ball["x"], ball["y"] = 38.0, -2.0
    ball["vx"], ball["vy"] = 2.0 * (52.5 - 38.0) / d, 2.0 * 2.0 / d
    b.game[0]["prev_bx"], b.game[0]["prev_by"] = 38.0, -2.0
    for _ in range(15):
        s.step()
        if s.status != IN_GAME:
            break
    assert s.status == CAPTURED_BY_DEFENSE
    assert b.players[0, s.g]["x"] > 45.0 and b.ball[0]["x"] < 52.5


# --------------------------------------------------------------------------- the basic move

def test_target_point_cases():
    s = Scene()
    g = s.g
    s.put(g, -50.0, 0.0)
    # a ball held far away: on the line from it to (-59.5, 0), at x = -49.8
    s.ball(-38.0, 12.0)
    assert goalie.goalie_target_point(s.view(), g, 0, 0, False, True) == pytest.approx((-49.8, 12.0 * 9.7 / 21.5))
    # clamped to goal_half_width - 0.5
    s.ball(-20.0, 30.0)
    assert goalie.goalie_target_point(s.view(), g, 0, 0, False, True) == pytest.approx((-49.8, 7.01 - 0.5))
    # a moving free ball: the base is where the first player gets it, then min(5, opp) cycles on
    s.ball(-30.0, 10.0, -1.0, 0.5)
    k1 = (1 - 0.94 ** 3) / 0.06
    bx, by = -30.0 - k1, 10.0 + 0.5 * k1
    k2 = (1 - 0.94 ** 4) / 0.06
    px, py = bx - k2, by + 0.5 * k2
    expect = py * (-49.8 + 59.5) / (px + 59.5)
    assert goalie.goalie_target_point(s.view(), g, 3, 4, False, False) == pytest.approx((-49.8, expect))
    # a wide ball at a sharp angle to the near post: the post
    s.ball(-45.0, 15.0)
    assert goalie.goalie_target_point(s.view(), g, 0, 0, False, True) == pytest.approx((-51.5, 7.011))
    s.ball(-45.0, -15.0)
    assert goalie.goalie_target_point(s.view(), g, 0, 0, False, True) == pytest.approx((-51.5, -7.011))
    # near the goal line beside the goal: next to the post on the base line
    s.ball(-48.0, -9.5)
    assert goalie.goalie_target_point(s.view(), g, 0, 0, False, True) == pytest.approx((-49.8, -6.91))


def test_stands_on_the_line_from_the_ball_to_its_base_point():
    s = Scene()
    s.put(s.g, -49.8, -2.0, body=90.0)
    s.ball(-38.0, 12.0)
    s.put(0, -37.5, 12.0, body=180.0)                 # an attacker holding the ball
    ty = 12.0 * 9.7 / 21.5
    for _ in range(40):
        s.step()
    assert s.status == IN_GAME
    x, y, vx, vy, body = s.pos(s.g)
    bx, by, *_ = s.ball_pos()
    y_thr = max(0.5, 0.08 * math.hypot(bx - x, by - y))   # doGoToMovePoint's "already there"
    assert abs(x + 49.8) < 0.5 + 0.1
    assert abs(y - ty) < y_thr + 0.1
    assert y > 2.0                                      # it moved toward the ball's side


def test_turning_costs_cycles():
    # moving sideways at 0.5 m/cycle a turn gives at most 180 / (1 + 5 * 0.5) = 51.4 degrees
    s = Scene()
    s.put(s.g, -49.8, 0.0, vx=0.0, vy=0.5, body=0.0)
    s.ball(-20.0, 0.3)
    s.put(0, -19.5, 0.3, body=180.0)
    bodies = []
    for _ in range(4):
        x, y, vx, vy, body = s.pos(s.g)
        cmd = s.step()
        nbody = s.pos(s.g)[4]
        turned = abs(normalize_angle(nbody - body))
        if cmd == CMD_TURN:
            assert turned <= effective_turn(180.0, math.hypot(vx, vy)) + 1e-9
        else:
            assert turned == pytest.approx(0.0, abs=1e-9)
        bodies.append(nbody)
    # it wants to face along the goal line (+90: the ball's side) and needs two cycles for it
    assert bodies[0] == pytest.approx(180.0 / 3.5)
    assert bodies[1] == pytest.approx(90.0, abs=1e-2)


def test_go_to_point_look_ball_backs_up_facing_the_ball():
    s = Scene()
    g = s.g
    s.put(g, -45.0, 0.0, body=0.0)
    s.ball(-30.0, 0.0)
    m = s.view()
    assert goalie.go_to_point_look_ball(m, g, -49.0, 0.0, 0.5, 80.0, 0.7)
    p = m.pl[g]
    # target behind, ball ahead: a back dash (a goalie at the full -power, saving stamina)
    assert p["cmd"] == CMD_DASH and p["cmd_a"] == pytest.approx(-80.0)
    # facing away from the target line: turn the back to it first
    s.put(g, -45.0, 0.0, body=30.0)
    m = s.view()
    goalie.go_to_point_look_ball(m, g, -49.0, 0.0, 0.5, 80.0, 0.7)
    assert m.pl[g]["cmd"] == CMD_TURN and m.pl[g]["cmd_a"] == pytest.approx(-30.0)
    # already there (inertia final point within the threshold): turn 0
    s.put(g, -48.8, 0.0, vx=-0.05, body=0.0)
    m = s.view()
    goalie.go_to_point_look_ball(m, g, -49.0, 0.0, 0.5, 80.0, 0.7)
    assert m.pl[g]["cmd"] == CMD_TURN and m.pl[g]["cmd_a"] == 0.0


# --------------------------------------------------------------------------- the tackle

def test_tackle_and_foul_probabilities():
    s = Scene()
    g = s.g
    s.put(g, -45.0, 0.0, body=0.0)
    for (bx, by), prob in (((-44.0, 0.0), 1.0 - 0.5 ** 6),
                           ((-43.5, 0.5), 1.0 - 0.75 ** 6 - 0.4 ** 6),
                           ((-46.0, 0.0), 0.0),                       # behind: tackle_back_dist = 0
                           ((-43.0, 0.0), 0.0)):                      # 2 m ahead: the edge
        s.ball(bx, by)
        m = s.view()
        assert goalie.tackle_probability(m, g) == pytest.approx(prob), (bx, by)
    s.ball(-43.5, 0.5)
    m = s.view()
    assert goalie.foul_probability(m, g, 0) == pytest.approx(1.0 - 0.75 ** 10 - 0.4 ** 10)
    assert goalie.foul_probability(m, g, 1) == 0.0                     # no opponent on the ball now


def test_tackles_an_attacker_dribbling_past_it_then_is_frozen():
    s = Scene(seed=3)
    g = s.g
    s.put(g, -45.0, 0.0, body=0.0)
    s.ball(-43.7, 0.0)                     # 1.3 m ahead: too far to catch, tackle probability 0.925
    s.put(0, -43.2, 0.0, body=180.0)       # the attacker has it
    m = s.view()
    assert world.exist_kickable_opponent(m, g)
    angle, vx, vy, score = goalie.tackle_best_result(m, g, 0)
    p = s.act()
    assert p["cmd"] == CMD_TACKLE
    assert p["cmd_a"] == pytest.approx(normalize_angle(angle - 0.0))
    assert p["cmd_b"] == 0.0                                          # inside our penalty area: no foul
    # the server's tackle gives the ball exactly the velocity the generator predicted
    f = s.f
    ok = server._tackle(f, g, p["cmd_a"], False)
    assert ok
    b = s.B.ball[0]
    assert (-(b["vx"] + b["ax"]), -(b["vy"] + b["ay"])) == pytest.approx((vx, vy))
    assert s.B.players[0, g]["tackle_cycles"] == P.TACKLE_CYCLES
    # frozen: 9 more cycles without a command, then it acts again
    p["cmd"] = CMD_NONE
    server.server_cycle(f)
    for _ in range(P.TACKLE_CYCLES - 1):
        assert s.act()["cmd"] == CMD_NONE
        server.server_cycle(f)
        if s.status != IN_GAME:
            break
    if s.status == IN_GAME:
        assert s.act()["cmd"] != CMD_NONE


def test_server_tackle_success_rate_foul_and_push():
    # the ball 1.7818 m ahead: fail = (0.8909)^6 = 0.5, so half the tackles succeed
    n = 400
    wins = 0
    for seed in range(n):
        s = Scene(seed=seed)
        s.put(s.g, -45.0, 0.0, body=0.0)
        s.ball(-45.0 + 2.0 * 0.5 ** (1.0 / 6.0), 0.0)
        wins += server._tackle(s.f, s.g, 0.0, False)
    assert abs(wins / n - 0.5) < 0.08
    # a successful push straight ahead: 100 * 0.027 along the body (the ball dead ahead)
    s = Scene(seed=1)
    s.put(s.g, -45.0, 0.0, body=0.0)
    s.ball(-44.5, 0.0)
    assert server._tackle(s.f, s.g, 0.0, False)
    b = s.B.ball[0]
    assert (-b["ax"], -b["ay"]) == pytest.approx((100.0 * 0.027, 0.0))
    # 90 degrees off the body: half the power
    s = Scene(seed=1)
    s.put(s.g, -45.0, 0.0, body=0.0)
    s.ball(-44.5, 0.0)
    server._tackle(s.f, s.g, 90.0, False)
    assert (-s.B.ball[0]["ax"], -s.B.ball[0]["ay"]) == pytest.approx((0.0, 50.0 * 0.027), abs=1e-12)
    # a foul needs an opponent on the ball; a successful foul tackle does not freeze
    s = Scene(seed=1)
    s.put(s.g, -30.0, 0.0, body=0.0)
    s.ball(-29.5, 0.0)
    s.put(0, -29.0, 0.0)
    assert server._tackle(s.f, s.g, 0.0, True)
    assert s.B.players[0, s.g]["tackle_cycles"] == 0
    s.put(0, -20.0, 0.0)
    assert server._tackle(s.f, s.g, 0.0, True)
    assert s.B.players[0, s.g]["tackle_cycles"] == P.TACKLE_CYCLES


def test_foul_tackle_outside_the_area():
    # beyond x = -35.5 the agent asks for a foul when an attacker has the ball (opponent reach 0)
    s = Scene()
    g = s.g
    s.put(g, -34.0, 0.0, body=0.0)
    s.ball(-32.5, 0.0)                                 # 1.5 m ahead: tackle 0.822, foul 0.944
    s.put(0, -32.0, 0.0, body=180.0)
    m = s.view()
    assert goalie.basic_tackle(m, g, 0.8, 5, 1000, 0, True)
    assert m.pl[g]["cmd"] == CMD_TACKLE and m.pl[g]["cmd_b"] == 1.0
    # no attacker on the ball and nothing urgent: no tackle
    s.put(0, -20.0, 10.0)
    m = s.view()
    assert not goalie.basic_tackle(m, g, 0.8, 5, 1000, 10, False)


def test_decides_with_a_standing_ball_while_an_attacker_controls_it():
    # librcsc zeroes the ball's velocity in the world model when an opponent can kick it:
    # a ball rolling into the danger area (next x -45.5 < -44.5) is then judged where it is
    s = Scene()
    g = s.g
    s.put(g, -50.0, 0.0)
    s.ball(-43.5, 0.0, -2.0, 0.0)
    s.put(0, -42.8, 0.0)                                 # 0.7 m from the ball: it has it
    m = s.view()
    assert world.exist_kickable_opponent(m, g)
    assert strategy.wm_ball_velocity(m, g) == (0.0, 0.0)
    assert not goalie.is_ball_chase_situation(m, g, 3, 0, False, True)
    s.put(0, -20.0, 25.0)                                # nobody on it: the rolling ball is a danger
    assert goalie.is_ball_chase_situation(s.view(), g, 3, 0, False, False)
