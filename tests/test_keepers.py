"""The scripted keepers on hand-set KeeperViews, the loader, and (if the game exists) a light match."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from scripted_keeper import (Agent2DKeeper, Catch, Dash, KeeperError, KeeperView, Kick, LineKeeper, Move,
                             StaticKeeper, Turn, check_command, load_keeper)

FAR_ATTACKERS = np.array([[5.0, 30.0], [5.0, -30.0], [0.0, 0.0]])


def view(keeper_pos=(49.8, 0.0), ball=(40.0, 0.0), ball_vel=(0.0, 0.0), attackers=FAR_ATTACKERS,
         kickable=False, catchable=False, cycle=10) -> KeeperView:
    att = np.asarray(attackers, dtype=float).reshape(-1, 2)
    return KeeperView(cycle=cycle, position=np.array(keeper_pos, dtype=float), velocity=np.zeros(2),
                      ball_position=np.array(ball, dtype=float), ball_velocity=np.array(ball_vel, dtype=float),
                      attackers=att, attacker_velocities=np.zeros_like(att),
                      kickable=kickable, catchable=catchable)


def assert_move(cmd, x, y, tol=1e-9):
    assert isinstance(cmd, Move), cmd
    assert cmd.x == pytest.approx(x, abs=tol) and cmd.y == pytest.approx(y, abs=tol), cmd


# --- Agent2DKeeper: the engine's compiled goalie ---------------------------------------------------

def test_agent2d_is_the_engine_goalie_and_the_default():
    from hfo_sim.game import HFOGame

    assert Agent2DKeeper.engine_goalie is True and Agent2DKeeper().name == "agent2d"
    g = HFOGame(offense=1, seed=0)
    assert g.keeper_name == "agent2d" and not g._python_keeper
    g = HFOGame(offense=1, keeper=Agent2DKeeper(), seed=0)
    assert not g._python_keeper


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

    game = HFOGame(offense=3, keeper=keeper, seed=0, noise=False)
    dx, dy = target[0] - ball[0], target[1] - ball[1]
    d = math.hypot(dx, dy)
    game.set_scene(ball, (speed * dx / d, speed * dy / d), FAR_TRIO, keeper_pos, keeper_body=180.0)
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
        game = HFOGame(offense=3, keeper=keeper, seed=0, noise=False)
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


@pytest.mark.parametrize("cmd,ok", [
    (Move(50.0, 1.0), True), (Kick(40.0, 0.0, 2.0), True), (Catch(), True), (Dash(80.0, -45.0), True),
    (Turn(30.0), True), (Kick(40.0, 0.0, np.float32(3.5)), False), (Dash(150.0, 0.0), False),
    (Turn(float("inf")), False), (Move(True, 0.0), False), ("dash", False),
])
def test_check_command_accepts_the_five_commands_with_finite_numbers(cmd, ok):
    if ok:
        assert check_command(LineKeeper(), cmd) is cmd
    else:
        with pytest.raises(KeeperError, match="line"):
            check_command(LineKeeper(), cmd)


def test_a_python_keeper_runs_with_the_body_model():
    """A Python keeper's Move is carried out as HFO's MOVE_TO: it turns toward the point first, then runs."""
    from hfo_sim.game import HFOGame

    class GoSideways:
        name = "sideways"

        def reset(self, rng):
            self.bodies = []

        def act(self, view):
            self.bodies.append(view.body)
            return Move(52.0, 6.0)

    k = GoSideways()
    g = HFOGame(offense=3, keeper=k, noise=False, seed=0)
    g.set_scene((20.0, 0.0), attackers_pos=FAR_TRIO, keeper_pos=(52.0, 0.0), keeper_body=180.0)
    for _ in range(12):
        if not g.done:
            g.simulate_cycle()
    assert k.bodies[0] == 180.0 and abs(k.bodies[1]) != 180.0     # the first cycle was a turn
    assert g.py[3] == pytest.approx(6.0, abs=0.3)
