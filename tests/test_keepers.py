"""The scripted keepers on hand-set KeeperViews, the loader, and (if the game exists) a light match."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from scripted_keeper import (Agent2DKeeper, Catch, KeeperError, KeeperView, Kick, LineKeeper, Move,
                             StaticKeeper, check_command, load_keeper)

FAR_ATTACKERS = np.array([[5.0, 30.0], [5.0, -30.0], [0.0, 0.0]])


def view(keeper_pos=(49.8, 0.0), ball=(40.0, 0.0), ball_vel=(0.0, 0.0), attackers=FAR_ATTACKERS,
         kickable=False, catchable=False, cycle=10) -> KeeperView:
    att = np.asarray(attackers, dtype=float).reshape(-1, 2)
    return KeeperView(cycle=cycle, position=np.array(keeper_pos, dtype=float), velocity=np.zeros(2),
                      ball_position=np.array(ball, dtype=float), ball_velocity=np.array(ball_vel, dtype=float),
                      attackers=att, attacker_velocities=np.zeros_like(att),
                      kickable=kickable, catchable=catchable)


def agent2d(v: KeeperView):
    keeper = Agent2DKeeper()
    keeper.reset(np.random.default_rng(0))
    return check_command(keeper, keeper.act(v))


def assert_move(cmd, x, y, tol=1e-9):
    assert isinstance(cmd, Move), cmd
    assert cmd.x == pytest.approx(x, abs=tol) and cmd.y == pytest.approx(y, abs=tol), cmd


# --- Agent2DKeeper: catch and clear ---------------------------------------------------------------

def test_agent2d_catches_when_catchable_even_if_kickable():
    assert isinstance(agent2d(view(ball=(49.0, 0.5), catchable=True, kickable=True)), Catch)
    assert isinstance(agent2d(view(ball=(48.7, -0.4), catchable=True)), Catch)


@pytest.mark.parametrize("ball,attackers", [
    ((48.8, 0.3), FAR_ATTACKERS),
    ((48.8, -2.0), FAR_ATTACKERS),
    ((48.8, 3.0), [[46.8, 8.0], [44.0, 3.0]]),          # attackers on the ball's side and upfield
    ((48.8, 0.0), [[47.0, 1.5], [46.0, -1.0], [44.0, 0.0]]),
])
def test_agent2d_clears_hard_away_from_goal_when_kickable(ball, attackers):
    cmd = agent2d(view(keeper_pos=(49.5, 0.0), ball=ball, attackers=attackers, kickable=True))
    assert isinstance(cmd, Kick), cmd
    assert cmd.speed == 3.0
    dx, dy = cmd.x - ball[0], cmd.y - ball[1]
    assert dx < 0.0                                         # upfield, away from the goal line
    gx, gy = 52.5 - ball[0], 0.0 - ball[1]
    assert dx * gx + dy * gy < 0.0                          # away from the goal centre
    course = math.atan2(dy, dx)
    for ax, ay in attackers:                                # not straight at an attacker
        bearing = math.atan2(ay - ball[1], ax - ball[0])
        assert abs((course - bearing + math.pi) % (2 * math.pi) - math.pi) > math.radians(10)


def test_agent2d_clears_toward_the_balls_touch_line_when_free():
    cmd = agent2d(view(ball=(48.8, 2.0), kickable=True))
    assert isinstance(cmd, Kick) and cmd.y > 2.0
    cmd = agent2d(view(ball=(48.8, -2.0), kickable=True))
    assert isinstance(cmd, Kick) and cmd.y < -2.0


# --- Agent2DKeeper: positioning ---------------------------------------------------------------------

def test_agent2d_positions_on_the_ball_to_base_point_line():
    # stationary ball at (40, 10): y = 10 * (59.5 - 49.8) / (59.5 - 40) = 4.974358...
    assert_move(agent2d(view(ball=(40.0, 10.0))), 49.8, 10 * 9.7 / 19.5)
    assert_move(agent2d(view(ball=(30.0, -5.0))), 49.8, -5 * 9.7 / 29.5)
    assert_move(agent2d(view(ball=(20.0, 0.0))), 49.8, 0.0)


def test_agent2d_clamps_y_to_6_51():
    assert_move(agent2d(view(ball=(40.0, 20.0))), 49.8, 6.51)      # unclamped 9.95
    assert_move(agent2d(view(ball=(35.0, -30.0))), 49.8, -6.51)


@pytest.mark.parametrize("ball,post_y", [((45.0, 15.0), 7.01), ((45.0, -15.0), -7.01), ((50.0, 25.0), 7.01)])
def test_agent2d_goes_to_the_near_post_for_a_wide_ball(ball, post_y):
    assert_move(agent2d(view(ball=ball)), 51.5, post_y)


def test_agent2d_positions_on_the_five_cycle_prediction_of_a_free_ball():
    # ball (30, 0) moving (1, 1): after 5 cycles it is at (30, 0) + (1, 1) * (1 - 0.94**5) / 0.06
    t5 = 4.434932960000005
    px, py = 30.0 + t5, t5
    assert_move(agent2d(view(ball=(30.0, 0.0), ball_vel=(1.0, 1.0))), 49.8, py * 9.7 / (59.5 - px))


def test_agent2d_predicts_only_until_an_attacker_reaches_the_ball():
    # attacker standing on the 3-cycle point of ball (30, 0) moving (2, 2); its distance to p_k:
    # k=0: 7.99 > 1.085, k=1: 5.16 > 2.085, k=2: 2.50 <= 3.085 -> it reaches the ball at k = 2
    t3 = 2.8236
    attacker = [[30.0 + 2 * t3, 2 * t3]]
    t2 = 1.94
    px, py = 30.0 + 2 * t2, 2 * t2
    assert_move(agent2d(view(ball=(30.0, 0.0), ball_vel=(2.0, 2.0), attackers=attacker)),
                49.8, py * 9.7 / (59.5 - px))
    # an attacker with the ball at its feet: no prediction at all
    assert_move(agent2d(view(ball=(30.0, 0.0), ball_vel=(2.0, 2.0), attackers=[[30.2, 0.3]])), 49.8, 0.0)


# --- Agent2DKeeper: chase -----------------------------------------------------------------------------

def test_agent2d_chases_a_shot_to_its_intercept_point():
    # ball (41, 2) at (2.5, 0) toward the mouth; keeper on the path at (49.8, 2):
    # p_k.x = 41 + 2.5 (1 - 0.94**k) / 0.06 -> k=1: 43.5 (6.3 m > 2.3), k=2: 45.85 (3.95 > 3.3),
    # k=3: 48.059 (1.741 <= 4.3): the keeper goes to (48.059, 2).
    cmd = agent2d(view(keeper_pos=(49.8, 2.0), ball=(41.0, 2.0), ball_vel=(2.5, 0.0)))
    assert_move(cmd, 41.0 + 2.5 * 2.8236, 2.0)


def test_agent2d_intercept_point_is_on_the_shot_path_and_reachable():
    cmd = agent2d(view(keeper_pos=(49.8, -3.0), ball=(41.0, 2.0), ball_vel=(2.5, -0.3)))
    assert isinstance(cmd, Move)
    # on the ball's ray
    assert abs((cmd.x - 41.0) * -0.3 - (cmd.y - 2.0) * 2.5) < 1e-9
    k = math.log(1.0 - (cmd.x - 41.0) / 2.5 * 0.06) / math.log(0.94)
    assert abs(k - round(k)) < 1e-6 and cmd.x < 52.5
    assert math.hypot(cmd.x - 49.8, cmd.y + 3.0) <= round(k) * 1.0 + 1.3


def test_agent2d_slides_across_a_shot_it_cannot_catch():
    # ball (41, 0) at (3.0, 0.9): crosses x = 52.5 at y = 3.45; keeper at (49.8, -6.5) cannot reach it
    # before the line, so it blocks the ray at its own x: y = 0.9 * (49.8 - 41) / 3.0 = 2.64
    cmd = agent2d(view(keeper_pos=(49.8, -6.5), ball=(41.0, 0.0), ball_vel=(3.0, 0.9)))
    assert_move(cmd, 49.8, 2.64)


def test_agent2d_ignores_a_shot_an_attacker_reaches_first():
    attackers = [[43.6, 2.0]]                                # stands on the ball's path, 1 cycle out
    cmd = agent2d(view(keeper_pos=(49.8, 2.0), ball=(41.0, 2.0), ball_vel=(2.5, 0.0), attackers=attackers))
    # the attacker reaches it at k = 1, before the keeper (k = 3): the keeper positions on the
    # 1-cycle prediction (43.5, 2): y = 2 * 9.7 / 16
    assert_move(cmd, 49.8, 2.0 * 9.7 / (59.5 - 43.5))


def test_agent2d_chases_a_loose_ball_in_the_danger_area():
    # stationary ball at (48, 3), within 8 m of the goal line, no attacker near: keeper goes to it
    assert_move(agent2d(view(ball=(48.0, 3.0))), 48.0, 3.0)


def test_agent2d_gives_way_in_the_danger_area_to_a_much_faster_attacker():
    # attacker on the ball at (45, 8); keeper far at (51.5, -7): keeper would need 16 cycles,
    # the attacker 0, so it positions: y = 8 * 9.7 / (59.5 - 45)
    cmd = agent2d(view(keeper_pos=(51.5, -7.0), ball=(45.0, 8.0), attackers=[[45.0, 8.6]]))
    assert_move(cmd, 49.8, 8.0 * 9.7 / 14.5)
    # the same ball but the keeper close by (3 cycles): it charges the attacker
    cmd = agent2d(view(keeper_pos=(47.0, 6.0), ball=(45.0, 8.0), attackers=[[45.0, 8.6]]))
    assert_move(cmd, 45.0, 8.0)


def test_agent2d_commands_are_valid_and_deterministic_on_random_views():
    rng = np.random.default_rng(1234)
    keeper = Agent2DKeeper()
    keeper.reset(np.random.default_rng(0))
    for _ in range(3000):
        v = view(keeper_pos=(rng.uniform(44, 52.5), rng.uniform(-10, 10)),
                 ball=(rng.uniform(0, 52.5), rng.uniform(-34, 34)),
                 ball_vel=tuple(rng.uniform(-3, 3, 2)),
                 attackers=np.column_stack([rng.uniform(0, 52.5, 3), rng.uniform(-34, 34, 3)]),
                 kickable=bool(rng.random() < 0.1), catchable=bool(rng.random() < 0.1))
        cmd = check_command(keeper, keeper.act(v))
        assert cmd == keeper.act(v)
        if isinstance(cmd, Catch):
            assert v.catchable
        if isinstance(cmd, Kick):
            assert v.kickable and not v.catchable
            assert cmd.x < v.ball_position[0]
        if isinstance(cmd, Move):
            assert not v.catchable and not v.kickable
            assert cmd.x <= 52.5 + 1e-9
        if v.catchable:
            assert isinstance(cmd, Catch)


# --- LineKeeper and StaticKeeper -------------------------------------------------------------------------

def test_line_keeper_stands_on_the_ball_to_goal_centre_line():
    k = LineKeeper()
    k.reset(np.random.default_rng(0))
    assert_move(k.act(view(ball=(40.0, 10.0))), 49.8, 10 * 2.7 / 12.5)     # 2.16
    assert_move(k.act(view(ball=(10.0, -30.0))), 49.8, -30 * 2.7 / 42.5)
    assert_move(k.act(view(ball=(45.0, 25.0))), 49.8, 6.51)                # clamped, no post stand
    assert_move(k.act(view(ball=(51.0, -3.0))), 49.8, -3.0)                # beside the line: mirrors y
    # ignores ball velocity (no prediction, no chase): a shot straight at the mouth changes nothing
    assert_move(k.act(view(ball=(41.0, 2.0), ball_vel=(2.5, 0.0))), 49.8, 2 * 2.7 / 11.5)


def test_line_keeper_catches_but_never_kicks():
    k = LineKeeper()
    k.reset(np.random.default_rng(0))
    assert isinstance(k.act(view(ball=(49.5, 0.5), catchable=True, kickable=True)), Catch)
    cmd = k.act(view(ball=(49.5, 0.5), kickable=True))
    assert isinstance(cmd, Move)


def test_static_keeper_holds_its_first_spot_and_never_catches_or_kicks():
    k = StaticKeeper()
    k.reset(np.random.default_rng(0))
    first = k.act(view(keeper_pos=(52.5, 0.0)))
    assert_move(first, 52.5, 0.0)
    for v in (view(keeper_pos=(51.0, 1.0), catchable=True, kickable=True),
              view(keeper_pos=(52.0, -0.5), ball=(52.0, 0.0), ball_vel=(2.0, 0.0))):
        assert k.act(v) is first
    k.reset(np.random.default_rng(1))
    assert_move(k.act(view(keeper_pos=(50.0, 3.0))), 50.0, 3.0)


# --- load_keeper --------------------------------------------------------------------------------------------

@pytest.mark.parametrize("spec,cls", [("agent2d", Agent2DKeeper), ("line", LineKeeper), ("static", StaticKeeper)])
def test_load_keeper_by_name(spec, cls):
    keeper = load_keeper(spec)
    assert type(keeper) is cls and keeper.name == spec
    assert load_keeper(spec) is not keeper                  # a fresh instance each time


def test_load_keeper_by_module_path(monkeypatch):
    monkeypatch.syspath_prepend(str(Path(__file__).parent))
    keeper = load_keeper("keeper_fixtures:CentreKeeper")
    assert keeper.name == "centre"
    keeper.reset(np.random.default_rng(0))
    assert keeper.act(view()) == Move(51.0, 0.0)
    assert isinstance(load_keeper("scripted_keeper.simple:LineKeeper"), LineKeeper)


@pytest.mark.parametrize("spec", [
    "keeper_fixtures:NoSuchKeeper",                 # class not found
    "no_such_package_xyz.keepers:Keeper",           # module fails to import
    "keeper_fixtures:NoActKeeper",                  # not a keeper (no act)
    "keeper_fixtures:NOT_A_CLASS",                  # not a class
    "keeper_fixtures:RaisingInitKeeper",            # its constructor raises
    "goalie",                                       # unknown name
    "keeper_fixtures:",                             # malformed
])
def test_load_keeper_errors_name_the_spec(spec, monkeypatch):
    monkeypatch.syspath_prepend(str(Path(__file__).parent))
    with pytest.raises(KeeperError) as err:
        load_keeper(spec)
    assert repr(spec) in str(err.value) and "\n" not in str(err.value)


def test_load_keeper_rejects_a_non_string():
    with pytest.raises(TypeError, match="keeper spec must be a str"):
        load_keeper(Agent2DKeeper)


# --- against the game (hfo_sim.game.HFOGame) --------------------------------------------------------------

FAR_TRIO = [[5.0, 25.0], [5.0, -25.0], [2.0, 0.0]]


def play_shot(keeper, ball, target, keeper_pos, speed=3.0):
    """Shoot from ``ball`` toward ``target`` at ``speed`` with idle attackers far away; return the status."""
    from hfo_sim.game import HFOGame

    game = HFOGame(offense=3, keeper=keeper)
    dx, dy = target[0] - ball[0], target[1] - ball[1]
    d = math.hypot(dx, dy)
    game.set_scene(ball, (speed * dx / d, speed * dy / d), FAR_TRIO, keeper_pos)
    for _ in range(60):
        if game.done:
            break
        game.simulate_cycle(None)
    return game.status.name


@pytest.mark.parametrize("ball,target", [((32.5, 0.0), (52.5, 5.6)), ((34.0, -8.0), (52.5, 5.6)),
                                         ((36.0, 10.0), (52.5, -5.6))])
def test_agent2d_saves_a_shot_from_distance_that_beats_the_static_keeper(ball, target):
    keeper_pos = (49.8, 0.0)
    assert play_shot(Agent2DKeeper(), ball, target, keeper_pos) == "CAPTURED_BY_DEFENSE"
    assert play_shot(StaticKeeper(), ball, target, keeper_pos) == "GOAL"


def test_static_and_line_keepers_concede_at_least_as_many_goals_as_agent2d_against_shooters():
    from hfo_sim.constants import Action, Status
    from hfo_sim.game import HFOGame

    goals = {}
    captured = {}
    for keeper in (Agent2DKeeper(), LineKeeper(), StaticKeeper()):
        game = HFOGame(offense=3, keeper=keeper, seed=0)
        statuses = []
        for trial in range(30):
            game.reset(1000 + trial)
            while not game.done:
                game.step([int(Action.SHOOT)] * len(game.deciders()))
            statuses.append(game.status)
        goals[keeper.name] = statuses.count(Status.GOAL)
        captured[keeper.name] = statuses.count(Status.CAPTURED_BY_DEFENSE)
    assert goals["static"] >= goals["agent2d"] and goals["line"] >= goals["agent2d"], goals
    # the static keeper never catches (a ball can still stop at its feet: a 2-cycle hold captures it)
    assert captured["agent2d"] >= 10 and captured["agent2d"] > captured["static"], captured


def test_benchmark_act_reports_every_measure():
    from scripted_keeper.agent2d import benchmark_act

    out = benchmark_act(n_calls=20, game_trials=2)
    for key in ("agent2d_act_position_us", "agent2d_act_free_ball_us", "agent2d_act_shot_us",
                "agent2d_act_danger_us", "agent2d_act_us", "agent2d_act_game_us", "line_act_game_us",
                "static_act_game_us"):
        assert out[key] > 0.0 and math.isfinite(out[key]), key
    assert out["game_views"] >= 2
