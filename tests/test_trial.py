"""Trial logic (SPEC section 1): reset distribution, catch and its ban, hold rule, time limits, API errors, fuzz."""

import math

import numpy as np
import pytest

from hfo_sim.constants import (CATCHABLE_AREA, RESET_OFFSETS, Action, Status)
from hfo_sim.game import HFOGame, KeeperError
from scripted_keeper.base import Catch, Kick, Move
from tests.keeper_fixtures import StillKeeper


class CatchAlways:
    name = "catch-always"

    def reset(self, rng):
        self.catchable = []

    def act(self, view):
        self.catchable.append(view.catchable)
        return Catch()


class CatchAt:
    """Tries a Catch in the given cycles, otherwise stands still."""

    name = "catch-at"

    def __init__(self, cycles):
        self.cycles = set(cycles)

    def reset(self, rng):
        self.catchable = {}

    def act(self, view):
        self.catchable[view.cycle] = view.catchable
        if view.cycle in self.cycles:
            return Catch()
        return Move(float(view.position[0]), float(view.position[1]))


class FirstView:
    """Records the positions it sees in cycle 0 (the reset positions) and stands still."""

    def reset_positions(self, g):
        """Reset positions: the game's own if reset() ran no cycle (an attacker could kick at once), else cycle 0's view."""
        if g.episode_cycles == 0:
            s = g.state()
            return s["ball_pos"], s["attackers_pos"], s["keeper_pos"]
        return self.first

    name = "first-view"

    def reset(self, rng):
        self.first = None

    def act(self, view):
        if self.first is None:
            self.first = (view.ball_position.copy(), view.attackers.copy(), view.position.copy())
        return Move(float(view.position[0]), float(view.position[1]))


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


def run_trial(g, rng):
    while not g.done:
        d = g.deciders()
        assert d, "deciders() is empty only when the trial is over"
        g.step([int(rng.integers(4)) for _ in d])


# ------------------------------------------------------------------ catching
def test_catch_inside_box_ends_captured():
    k = CatchAlways()
    g = HFOGame(offense=1, keeper=k)
    g.set_scene((50.0, 1.0), (0.1, 0.0), attackers_pos=[(30.0, 0.0)], keeper_pos=(51.0, 1.0))
    g.simulate_cycle()
    assert k.catchable == [True]
    assert g.status is Status.CAPTURED_BY_DEFENSE and g.done and g.reward == -1.0
    assert g.state()["ball_vel"] == pytest.approx([0.0, 0.0])


def test_no_catch_outside_box_or_out_of_reach():
    k = CatchAlways()
    g = HFOGame(offense=1, keeper=k)
    # keeper outside its penalty area (x < 36), ball within reach
    g.set_scene((33.0, 1.0), attackers_pos=[(20.0, 0.0)], keeper_pos=(34.0, 1.0))
    g.simulate_cycle()
    assert g.status is Status.IN_GAME and k.catchable == [False]
    # inside the box, ball just beyond the catch reach
    g.set_scene((50.0 - CATCHABLE_AREA - 0.05, 0.0), attackers_pos=[(20.0, 0.0)], keeper_pos=(50.0, 0.0))
    g.simulate_cycle()
    assert g.status is Status.IN_GAME and k.catchable == [False]


def ban_scene(k):
    """Cycle 0: keeper outside its box (x=35.9), drifting in at 0.3; the ball rests 1.1 m ahead of where it stops
    (within the 1.3 m catch reach, beyond the 1.085 m kickable distance, so the hold rule never fires)."""
    g = HFOGame(offense=1, keeper=k)
    g.set_scene((37.3, 0.0), attackers_pos=[(20.0, 0.0)], keeper_pos=(35.9, 0.0), keeper_vel=(0.3, 0.0))
    return g


@pytest.mark.parametrize("retry", [1, 2, 3, 4, 5])
def test_catch_banned_for_5_cycles_after_a_try(retry):
    k = CatchAt({0, retry})
    g = ban_scene(k)
    g.simulate_cycle()
    assert g.state()["keeper_pos"] == pytest.approx([36.2, 0.0])     # inside the box, ball 1.1 m away
    for _ in range(retry):
        g.simulate_cycle()
    assert g.status is Status.IN_GAME          # the retry inside the ban failed
    assert k.catchable[0] is False and k.catchable[retry] is False


def test_catch_allowed_again_after_the_ban():
    k = CatchAt({0, 6})
    g = ban_scene(k)
    for _ in range(7):
        g.simulate_cycle()
        if g.done:
            break
    assert g.status is Status.CAPTURED_BY_DEFENSE and g.episode_cycles == 7
    assert [k.catchable[c] for c in range(0, 7)] == [False] * 6 + [True]


def test_keeper_holding_ball_two_cycles_captures():
    g = HFOGame(offense=1, keeper=StillKeeper())
    g.set_scene((30.8, 0.0), attackers_pos=[(10.0, 0.0)], keeper_pos=(30.0, 0.0))
    g.simulate_cycle()
    assert g.status is Status.IN_GAME
    g.simulate_cycle()
    assert g.status is Status.CAPTURED_BY_DEFENSE and g.episode_cycles == 2


def test_no_hold_capture_while_an_attacker_can_kick():
    g = HFOGame(offense=1, keeper=StillKeeper())
    g.set_scene((30.8, 0.0), attackers_pos=[(31.6, 0.0)], keeper_pos=(30.0, 0.0))
    for _ in range(5):
        g.simulate_cycle()
    assert g.status is Status.IN_GAME


def test_keeper_kick_uses_the_kick_model():
    g = HFOGame(offense=1, keeper=Returns(Kick(0.0, 0.0, 3.0), name="kicker"))
    # ball in front of the keeper's heading (-x), touching: full power 2.7 toward x=0
    g.set_scene((45.0 - 0.385, 0.0), attackers_pos=[(10.0, 10.0)], keeper_pos=(45.0, 0.0))
    g.simulate_cycle()
    assert g.kicks == [(-1, None, pytest.approx(-2.7), pytest.approx(0.0, abs=1e-12))]
    assert g.state()["ball_vel"][0] == pytest.approx(-2.7 * 0.94)


# ----------------------------------------------------------------- time limits
def test_trials_never_exceed_frames_per_trial():
    g = HFOGame(offense=2, keeper=StillKeeper(), frames_per_trial=30, seed=3)
    rng = np.random.default_rng(0)
    lengths = []
    for _ in range(40):
        g.reset()
        run_trial(g, rng)
        lengths.append(g.episode_cycles)
        if g.status is Status.OUT_OF_TIME:
            assert g.reward == 0.0
    assert max(lengths) <= 30
    assert 30 in lengths


def test_untouched_time_ends_out_of_time():
    g = HFOGame(offense=1, keeper=StillKeeper(), untouched_time=10)
    g.set_scene((20.0, 0.0), attackers_pos=[(5.0, 0.0)])
    for c in range(1, 11):
        g.simulate_cycle()
        assert g.done == (c == 10)
    assert g.status is Status.OUT_OF_TIME and g.episode_cycles == 10


def test_touching_restarts_the_untouched_count():
    g = HFOGame(offense=1, keeper=StillKeeper(), untouched_time=10)
    g.set_scene((20.0, 0.0), attackers_pos=[(19.4, 0.0)])      # ball kickable the whole time
    for _ in range(30):
        g.simulate_cycle()
    assert g.status is Status.IN_GAME


# --------------------------------------------------------------------- reset
def test_reset_distribution():
    k = FirstView()
    g = HFOGame(offense=4, keeper=k, seed=11)
    seen_offsets = set()
    for _ in range(200):
        g.reset()
        ball, att, kp = k.reset_positions(g)
        assert 0.0 <= ball[0] <= 10.5 and -27.2 <= ball[1] <= 27.2
        assert kp == pytest.approx([52.5, 0.0])
        assert np.all(att[:, 0] >= -0.1) and np.all(att[:, 0] <= 52.5)
        assert np.all(np.abs(att[:, 1]) <= 27.2)
        offs = []
        for x, y in att:
            rel = (np.array([x, y]) - ball) / 10.5
            if -0.1 < x < 52.5 and abs(y) < 27.2:      # unclamped: the offset is the floor
                offs.append((int(math.floor(rel[0])), int(math.floor(rel[1]))))
        assert all(o in RESET_OFFSETS for o in offs)
        assert len(set(offs)) == len(offs)            # distinct offsets
        seen_offsets.update(offs)
    # ox = -2 puts x at ball_x + 10.5 (U - 2) <= 0: nearly always clamped to -0.1, so unseen here
    assert seen_offsets >= {o for o in RESET_OFFSETS if o[0] != -2}


def test_reset_clamps_hit():
    k = FirstView()
    g = HFOGame(offense=3, keeper=k, seed=2)
    xs = []
    for _ in range(100):
        g.reset()
        xs.extend(k.reset_positions(g)[1][:, 0].tolist())
    assert min(xs) == -0.1


def test_offense_on_ball():
    k = FirstView()
    g = HFOGame(offense=3, keeper=k, offense_on_ball=True, seed=4)
    for _ in range(20):
        g.reset()
        ball, att, _ = k.reset_positions(g)
        d = att - ball
        assert np.any(np.all(np.isclose(d, [-0.485, 0.0]), axis=1))


def test_reset_runs_to_first_decision():
    g = HFOGame(offense=3, keeper=StillKeeper(), seed=1)
    for s in range(10):
        g.reset(s)
        assert g.done or (g.deciders() and all(g.kickable(i) for i in g.deciders()))


# ----------------------------------------------------------------- API errors
def test_bad_arguments():
    with pytest.raises(ValueError, match="offense"):
        HFOGame(offense=0, keeper=StillKeeper())
    with pytest.raises(TypeError, match="offense"):
        HFOGame(offense=2.0, keeper=StillKeeper())
    with pytest.raises(ValueError, match="frames_per_trial"):
        HFOGame(frames_per_trial=0, keeper=StillKeeper())
    with pytest.raises(TypeError, match="keeper"):
        HFOGame(keeper=object())
    with pytest.raises(ValueError, match="seed"):
        HFOGame(keeper=StillKeeper(), seed=-1)
    g = HFOGame(offense=2, keeper=StillKeeper(), seed=0)
    with pytest.raises(ValueError, match="reset"):
        g.step([0])
    g.set_scene((20.0, 0.0), attackers_pos=[(19.5, 0.0), (10.0, 10.0)])
    assert g.deciders() == [0]
    with pytest.raises(ValueError, match="one entry per decider"):
        g.step([0, 1])
    with pytest.raises(ValueError, match="Action in 0..4"):
        g.step([7])
    with pytest.raises(ValueError, match="attacker index"):
        g.kickable(2)


def test_move_with_ball_wastes_one_cycle():
    g = HFOGame(offense=1, keeper=StillKeeper())
    g.set_scene((20.0, 0.0), attackers_pos=[(19.5, 0.0)])
    r, done, cycles = g.step([Action.MOVE])
    assert (r, done, cycles) == (0.0, False, 1)
    assert g.deciders() == [0]
    assert g.state()["ball_pos"] == pytest.approx([20.0, 0.0])


@pytest.mark.parametrize("command, what", [
    (Move(float("nan"), 0.0), "finite"),
    (Kick(0.0, 0.0, 5.0), "speed"),
    ("run", "allowed"),
    (None, "allowed"),
])
def test_invalid_keeper_command_raises_keeper_error(command, what):
    g = HFOGame(offense=1, keeper=Returns(command, name="bad-keeper"))
    g.set_scene((20.0, 0.0), attackers_pos=[(10.0, 0.0)])
    with pytest.raises(KeeperError, match="bad-keeper") as e:
        g.simulate_cycle()
    assert what in str(e.value)


def test_raising_keeper_raises_keeper_error():
    g = HFOGame(offense=1, keeper=Raises())
    g.set_scene((20.0, 0.0), attackers_pos=[(10.0, 0.0)])
    with pytest.raises(KeeperError, match="grumpy.*ZeroDivisionError.*no goalkeeping today"):
        g.simulate_cycle()


def test_rewards_and_step_returns():
    g = HFOGame(offense=1, keeper=StillKeeper(), seed=0)
    g.set_scene((45.0, 0.0), attackers_pos=[(44.6, 0.0)], keeper_pos=(52.5, 6.5))
    total = 0
    while not g.done:
        r, done, c = g.step([Action.SHOOT] * len(g.deciders()))
        total += c
        assert c >= 1
    assert g.status is Status.GOAL and r == 1.0 and g.reward == 1.0 and total == g.episode_cycles


# ----------------------------------------------------------------------- fuzz
@pytest.mark.parametrize("deterministic, n_cycles", [(True, 20_000), (False, 5_000)])
def test_fuzz_random_actions_finite_and_features_in_range(deterministic, n_cycles):
    g = HFOGame(offense=3, seed=123, deterministic=deterministic)          # default keeper
    rng = np.random.default_rng(7)
    cycles = 0
    inside = 0
    statuses = set()
    while cycles < n_cycles:
        g.reset()
        while not g.done:
            d = g.deciders()
            for i in d:
                o = g.observation(i)
                assert o.shape == (6,) and o.dtype == np.float64
                assert np.all(o >= -1.0) and np.all(o <= 1.0)
                assert o[0] == 1.0
            g.step([int(rng.integers(5)) for _ in d])
            s = g.state()
            for key in ("ball_pos", "ball_vel", "attackers_pos", "attackers_vel", "keeper_pos", "keeper_vel"):
                assert np.all(np.isfinite(s[key])), key
            assert math.hypot(*s["ball_vel"]) <= 3.0 * 0.94 + 1e-9   # capped after the step, noise or not
            bodies = np.vstack([s["attackers_pos"], s["keeper_pos"]])
            inside += int(np.any(np.hypot(*(bodies - s["ball_pos"]).T) < 0.385 - 0.011))
            assert np.all(np.hypot(*s["attackers_vel"].T) <= 1.05 * 0.4 + 1e-9)   # capped after the step
        for i in range(3):
            assert np.all(np.abs(g.observation(i)) <= 1.0)
        statuses.add(g.status)
        assert g.episode_cycles <= 200
        cycles += g.episode_cycles
    assert Status.IN_GAME not in statuses and len(statuses) >= 3
    # a ball left inside a player is moved out to touching; only one squeezed between two may stay
    assert inside <= 0.001 * cycles


def test_wilson_interval_hand_value():
    from hfo_sim.benchmarks.sim import wilson_interval
    lo, hi = wilson_interval(5, 10)
    assert (lo, hi) == pytest.approx((0.2366, 0.7634), abs=1e-4)
    assert wilson_interval(0, 1000)[0] == pytest.approx(0.0, abs=1e-12) and wilson_interval(0, 1000)[1] == pytest.approx(0.00383, abs=1e-4)
    with pytest.raises(ValueError, match="n must be positive"):
        wilson_interval(0, 0)
