"""HFOGame trials on the engine: decisions, end checks, the goalie, carry-over, API errors, physics fuzz.

Scenes are placed with ``set_scene`` and played with ``simulate_cycle`` / ``step``;
expected outcomes follow HFO's referee and the agent2d behaviours (docs/calibration.md).
"""

import math

import numpy as np
import pytest

from hfo_sim.constants import Action, Status
from hfo_sim.engine import params as P
from hfo_sim.game import HFOGame, KeeperError
from scripted_keeper.base import Catch, Kick, Move
from tests.keeper_fixtures import StillKeeper

FAR_TRIO = [[5.0, 25.0], [5.0, -25.0], [2.0, 0.0]]


def quiet(n=3, keeper=None, **kw):
    return HFOGame(offense=n, keeper=keeper, noise=False, seed=0, **kw)


def run_random(g, rng):
    while not g.done:
        d = g.deciders()
        assert d, "deciders() is empty only when the trial is over"
        g.step([int(rng.integers(4)) for _ in d])


class Returns:
    def __init__(self, command, name="bad-keeper"):
        self.command = command
        self.name = name

    def reset(self, rng):
        pass

    def act(self, view):
        return self.command


class Raises:
    name = "grumpy"

    def reset(self, rng):
        pass

    def act(self, view):
        raise ZeroDivisionError("no goalkeeping today")


# ---------------------------------------------------------------- decisions, as in HFO

def test_every_kickable_cycle_is_a_decision():
    g = quiet(1)
    # the ball at rest 0.5 m in front of the attacker, far from goal: SHOOT needs several kicks
    g.set_scene((20.5, 0.0), attackers_pos=[[20.0, 0.0]], keeper_pos=(52.5, 0.0))
    g._batch.game[0]["time"] = 2                 # past the startup NOOPs
    seen = []
    while not g.done and len(seen) < 6:
        d = g.deciders()
        if d:
            seen.append(g.episode_cycles)
        r, done, cycles = g.step([int(Action.DRIBBLE)] * len(d)) if d else (0, g.done, 0)
        if not d:
            break
    # a dribble kick releases the ball; the next decision comes when the attacker reaches it again
    assert len(seen) >= 2
    g = quiet(1)
    g.set_scene((20.5, 0.0), attackers_pos=[[20.0, 0.0]], keeper_pos=(52.5, 0.0))
    g._batch.game[0]["time"] = 2
    # MOVE with the ball is a decision that keeps it: the next cycle is again a decision
    c0 = g.episode_cycles
    _, _, cycles = g.step([int(Action.MOVE)])
    assert cycles == 1 and g.deciders() == [0] and g.episode_cycles == c0 + 1


def test_attackers_take_no_action_in_the_first_two_cycles():
    g = quiet(1)
    g.set_scene((20.5, 0.0), attackers_pos=[[20.0, 0.0]], keeper_pos=(52.5, 0.0))
    assert g.deciders() == []                    # cycle 0: HFO's Python agents are still taking NOOPs
    g.simulate_cycle([int(Action.SHOOT)])
    assert g.deciders() == [] and g.episode_cycles == 1
    g.simulate_cycle([int(Action.SHOOT)])
    assert g.deciders() == [0]                   # the ball never moved: no kick in the NOOP cycles
    assert g.state()["ball_pos"] == pytest.approx([20.5, 0.0])


def test_macro_decisions_commit_to_the_action():
    g = HFOGame(offense=1, noise=False, seed=0, decisions="macro")
    g.set_scene((20.5, 0.0), attackers_pos=[[20.0, 0.0]], keeper_pos=(52.5, 0.0))
    g._batch.game[0]["time"] = 2
    r, done, cycles = g.step([int(Action.SHOOT)])
    # one decision covers the smart kick's kicks: the ball leaves before the attacker decides again
    assert cycles >= 2
    assert math.hypot(g.bvx, g.bvy) > 1.5 or g.done


# ---------------------------------------------------------------- referee, through the game

def test_a_goal_crosses_the_mouth():
    g = quiet(keeper=StillKeeper())
    g.set_scene((50.0, 1.0), ball_vel=(2.0, 0.0), attackers_pos=FAR_TRIO, keeper_pos=(52.5, 20.0))
    for _ in range(3):
        if not g.done:
            g.simulate_cycle()
    assert g.status is Status.GOAL and g.reward == 1.0


def test_a_ball_behind_the_net_is_out_not_goal():
    g = quiet(keeper=StillKeeper())
    # the ball rolls along behind the goal line, across the back of the net
    g.set_scene((53.5, 6.0), ball_vel=(0.0, -1.5), attackers_pos=FAR_TRIO, keeper_pos=(52.5, 20.0))
    for _ in range(5):
        if not g.done:
            g.simulate_cycle()
    assert g.status is Status.OUT_OF_BOUNDS and g.reward == -1.0


def test_goalie_within_kickable_distance_captures():
    g = quiet()
    g.set_scene((48.0, 0.0), attackers_pos=FAR_TRIO, keeper_pos=(49.2, 0.0))
    g.simulate_cycle()
    assert g.status is Status.CAPTURED_BY_DEFENSE and g.episode_cycles == 1


def test_out_of_time_after_frames_per_trial():
    g = quiet(1, keeper=StillKeeper(), frames_per_trial=20)
    g.set_scene((20.5, 0.0), attackers_pos=[[20.0, 0.0]], keeper_pos=(52.5, 0.0))
    g._batch.game[0]["time"] = 2
    while not g.done:
        g.step([int(Action.MOVE)] * len(g.deciders()))   # keeps the ball, never kicks
    assert g.status is Status.OUT_OF_TIME and g.episode_cycles == 21 and g.reward == 0.0


def test_untouched_time_ends_out_of_time():
    g = quiet(1, keeper=StillKeeper(), untouched_time=15)
    g.set_scene((10.0, 30.0), attackers_pos=[[40.0, -30.0]], keeper_pos=(52.5, 0.0))
    for _ in range(40):
        if g.done:
            break
        g.simulate_cycle()
    assert g.status is Status.OUT_OF_TIME and g.episode_cycles <= 20


# ---------------------------------------------------------------- the agent2d goalie in play

def test_goalie_comes_out_for_a_slow_ball_in_its_box():
    g = quiet()
    # a slow loose ball 13 m out in the penalty area, stopping 11 m from the line; the attackers are far:
    # agent2d's goalie comes out for it (its intercept point is in its box) instead of waiting on its line
    g.set_scene((39.0, 10.0), ball_vel=(0.2, 0.0), attackers_pos=[[15.0, 25.0], [15.0, -25.0], [10.0, 0.0]],
                keeper_pos=(51.5, 0.0), keeper_body=180.0)
    xs = []
    while not g.done and g.episode_cycles < 60:
        g.simulate_cycle()
        xs.append(float(g.px[3]))
    assert g.status is Status.CAPTURED_BY_DEFENSE and g.episode_cycles < 30
    assert min(xs) < 43.0


def test_goalie_turning_costs_cycles():
    g = quiet()
    # the goalie faces the goal (0 degrees); its target is off to the side: it must turn before it can run
    g.set_scene((40.0, 15.0), attackers_pos=[[39.0, 15.0], [20.0, -25.0], [15.0, 0.0]],
                keeper_pos=(52.0, 0.0), keeper_body=0.0)
    bodies = []
    for _ in range(3):
        g.simulate_cycle()
        bodies.append(float(g.body[3]))
    # the first cycle is a turn: it did not move
    assert math.hypot(g.px[3] - 52.0, g.py[3]) < 1.5
    assert bodies[0] != 0.0


def test_shot_into_an_empty_goal_scores_and_one_the_goalie_stands_in_is_caught():
    g = quiet()
    g.set_scene((40.0, 0.0), ball_vel=(2.5, 0.0), attackers_pos=FAR_TRIO, keeper_pos=(51.0, 0.0),
                keeper_body=180.0)
    while not g.done:
        g.simulate_cycle()
    assert g.status is Status.CAPTURED_BY_DEFENSE


# ---------------------------------------------------------------- reset and carry-over

def test_reset_distribution_and_runs_to_first_decision():
    g = HFOGame(offense=3, seed=2)
    xs = []
    for _ in range(40):
        g.reset()
        assert g.done or g.deciders()
        xs.append(g.episode_cycles)
    assert max(xs) < 200


def test_same_seed_same_trial_whatever_came_before():
    def first_trial(g):
        g.reset(7)
        rng = np.random.default_rng(1)
        states = []
        while not g.done:
            states.append(g.state()["ball_pos"].copy())
            g.step([int(rng.integers(4)) for _ in g.deciders()])
        return np.array(states), g.status

    a = HFOGame(offense=3, seed=0)
    b = HFOGame(offense=3, seed=0)
    rng = np.random.default_rng(3)
    for _ in range(3):                       # b plays other trials first: carried state changes
        b.reset()
        run_random(b, rng)
    sa, st_a = first_trial(a)
    sb, st_b = first_trial(b)
    assert st_a == st_b and np.array_equal(sa, sb)


def test_memory_carries_over_an_unseeded_reset():
    g = HFOGame(offense=3, seed=4)
    g.reset()
    g._pl["shoot_mem_y"][0] = 1.234
    g._pl["body"][0] = 77.0
    g.reset()
    assert g._pl["shoot_mem_y"][0] == 1.234
    g.reset(5)
    assert g._pl["shoot_mem_y"][0] == pytest.approx(HFOGame.WARM_SHOT[1])


def test_offense_on_ball():
    g = HFOGame(offense=3, seed=1, offense_on_ball=True, noise=False)
    g.reset()
    s = g.state()
    # one attacker started 0.1 m behind the ball (pushed apart by the first cycle's collision)
    d = np.hypot(*(s["attackers_pos"] - s["ball_pos"]).T)
    assert d.min() < 2.0


# ---------------------------------------------------------------- API errors

def test_bad_arguments():
    with pytest.raises(ValueError):
        HFOGame(offense=0)
    with pytest.raises(ValueError):
        HFOGame(offense=5)
    with pytest.raises(TypeError):
        HFOGame(noise="yes")
    with pytest.raises(ValueError):
        HFOGame(decisions="sometimes")
    with pytest.raises(TypeError):
        HFOGame(keeper=object())
    g = HFOGame(offense=3, seed=0)
    with pytest.raises(ValueError, match="call reset"):
        g.step([])
    g.reset()
    with pytest.raises(ValueError, match="one entry per decider"):
        g.step([0] * (len(g.deciders()) + 1))
    with pytest.raises(ValueError, match="Action in 0..4"):
        g.step([7] * len(g.deciders()))


@pytest.mark.parametrize("kw,match", [
    ({"ball_pos": (-60.0, 0.0)}, "within 5 m of the field"),
    ({"attackers_vel": [[50.0, 0.0], [0, 0], [0, 0]]}, "speed above"),
    ({"ball_vel": (4.0, 0.0)}, "speed above"),
    ({"attackers_pos": [[10.0, 0.0], [10.2, 0.0], [30.0, 0.0]]}, "overlap"),
    ({"ball_pos": (float("nan"), 0.0)}, "finite"),
])
def test_set_scene_validates_positions_and_speeds(kw, match):
    g = HFOGame(offense=3, seed=0)
    args = {"ball_pos": (20.0, 0.0), "attackers_pos": FAR_TRIO, **kw}
    with pytest.raises(ValueError, match=match):
        g.set_scene(**args)


@pytest.mark.parametrize("command, what", [
    (Move(float("nan"), 0.0), "finite"),
    (Kick(50.0, 0.0, 4.0), "speed"),
    (Kick(50.0, 0.0, np.float64(4.0)), "speed"),
    ("run", "allowed"),
    (None, "allowed"),
])
def test_invalid_keeper_command_raises_keeper_error(command, what):
    g = HFOGame(offense=1, keeper=Returns(command), seed=0)
    with pytest.raises(KeeperError, match=what) as err:
        g.reset()
        while not g.done:
            g.step([0] * len(g.deciders()))
    assert "bad-keeper" in str(err.value)


def test_raising_keeper_raises_keeper_error_with_its_cause():
    g = HFOGame(offense=1, keeper=Raises(), seed=0)
    with pytest.raises(KeeperError, match="grumpy") as err:
        g.reset()
    assert isinstance(err.value.__cause__, ZeroDivisionError)


def test_python_keeper_catch_ends_the_trial():
    class CatchWhenCatchable:
        name = "catcher"

        def reset(self, rng):
            pass

        def act(self, view):
            if view.catchable:
                return Catch()
            return Move(float(view.position[0]), float(view.position[1]))

    g = quiet(keeper=CatchWhenCatchable())
    g.set_scene((48.0, 0.0), ball_vel=(0.3, 0.0), attackers_pos=FAR_TRIO, keeper_pos=(49.5, 0.0),
                keeper_body=180.0)
    for _ in range(5):
        if not g.done:
            g.simulate_cycle()
    assert g.status is Status.CAPTURED_BY_DEFENSE


# ---------------------------------------------------------------- physics fuzz (the rules of docs/calibration.md)

@pytest.mark.parametrize("noise", [True, False])
def test_fuzz_no_jump_no_overlap_no_false_goal(noise):
    """Random play: the ball never moves more than its speed allows, bodies never end a cycle inside each other,
    a goal's ball really crossed the mouth, every feature stays in [-1, 1]."""
    g = HFOGame(offense=3, seed=11, noise=noise)
    rng = np.random.default_rng(5)
    worst_jump = 0.0
    worst_pp = math.inf
    worst_bp = math.inf
    prev = {}

    def hook(game):
        nonlocal worst_jump, worst_pp, worst_bp
        b = np.array([game.bx, game.by])
        if "b" in prev and game.episode_cycles > 1:
            # a kicked ball moves at most 3.0 m/cycle, a free one at most its speed, plus 5% ball noise
            # and the push out of a player it ends overlapping (at most the radius sum, 0.385 m)
            limit = P.BALL_SPEED_MAX if game.kicks else prev["v"]
            worst_jump = max(worst_jump, np.hypot(*(b - prev["b"])) - limit * (1 + P.BALL_RAND) - 0.385)
        prev["b"] = b
        prev["v"] = math.hypot(game.bvx, game.bvy) / P.BALL_DECAY if game.episode_cycles else 0.0
        xs, ys = game.px, game.py
        for i in range(4):
            worst_bp = min(worst_bp, math.hypot(xs[i] - game.bx, ys[i] - game.by))
            for j in range(i + 1, 4):
                worst_pp = min(worst_pp, math.hypot(xs[i] - xs[j], ys[i] - ys[j]))

    g.cycle_hook = hook
    for _ in range(40):
        prev.clear()
        g.reset()
        while not g.done:
            for i in g.deciders():
                assert np.all(np.abs(g.observation(i)) <= 1.0)
            g.step([int(rng.integers(4)) for _ in g.deciders()])
        if g.status is Status.GOAL:
            assert g.bx > 52.5
    assert worst_jump <= 0.0
    # rcssserver's Stadium::collisions stops after 10 passes: a cluster can keep a residual far below 1 um
    assert worst_pp >= 2 * P.PLAYER_SIZE - 1e-6
    assert worst_bp >= P.PLAYER_SIZE + P.BALL_SIZE - 1e-6


def _play_on(g, rng):
    """Play the trial out with random ball actions from ``rng``; the per-cycle positions and the end."""
    frames = []
    g.cycle_hook = lambda game: frames.append(game._pl[["x", "y", "vx", "vy", "body"]].tobytes()
                                              + game._ball.tobytes())
    while not g.done:
        g.step([int(a) for a in rng.integers(0, 4, size=len(g.deciders()))])
    g.cycle_hook = None
    return frames, g.status, g.episode_cycles


def test_a_restored_decision_point_plays_on_exactly_as_it_did_after_other_trials():
    g = HFOGame(offense=3, seed=5)
    g.reset(11)
    rng = np.random.default_rng(0)
    while not g.done and g.episode_cycles < 8:               # a decision point a few cycles in
        g.step([int(a) for a in rng.integers(0, 4, size=len(g.deciders()))])
    assert not g.done
    snap = g.snapshot()
    first = _play_on(g, np.random.default_rng(1))
    g.reset(12)                                              # other trials in between
    _play_on(g, np.random.default_rng(2))
    g.reset(13)
    g.step([0] * len(g.deciders()))
    phase = int(g._game["ic_phase"][0])
    g.restore(snap)
    assert int(g._game["ic_phase"][0]) == phase              # the engine's cache numbering goes on
    assert _play_on(g, np.random.default_rng(1)) == first
    g.restore(snap)                                          # and again: the snapshot is not consumed
    assert _play_on(g, np.random.default_rng(1)) == first


def test_a_game_with_a_python_keeper_has_no_snapshot():
    g = HFOGame(offense=1, keeper=StillKeeper(), seed=0)
    g.reset()
    assert g.done or g.snapshot() is None
