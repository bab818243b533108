"""Physics of one cycle: kick-power model, dash, decay, caps, sub-steps, posts and net (SPEC section 1)."""

import math

import numpy as np
import pytest

from hfo_sim.constants import BALL_DECAY, PLAYER_DECAY, SUBSTEP_DISP_BALL_POST, Status
from hfo_sim.game import HFOGame
from hfo_sim.physics import dash_velocity, kick_effectiveness, kick_velocity_change, substeps_for
from scripted_keeper.base import Kick, Move
from tests.keeper_fixtures import StillKeeper


def game(n=1, **kw):
    return HFOGame(offense=n, keeper=StillKeeper(), **kw)


# ---------------------------------------------------------------- pure model
def test_kick_effectiveness_hand_values():
    # ball straight ahead, touching the player (gap 0): full power
    assert kick_effectiveness(0, 0, 1, 0, 0.385, 0) == pytest.approx(1.0)
    # ball at 90 degrees, gap 0.35: 1 - 0.25*0.5 - 0.25*0.35/0.7 = 0.75
    assert kick_effectiveness(0, 0, 1, 0, 0, 0.735) == pytest.approx(0.75)
    # ball behind, gap 0.7 (the kickable edge): 1 - 0.25 - 0.25 = 0.5
    assert kick_effectiveness(0, 0, 1, 0, -1.085, 0) == pytest.approx(0.5)


def test_kick_velocity_change_capped_by_power():
    # ball at rest, full effectiveness: wants 3.0 along +x, gets 2.7
    ax, ay = kick_velocity_change(1.0, 0.0, 0.0, 0.0, 0.0, 10.0, 0.0, 3.0)
    assert (ax, ay) == pytest.approx((2.7, 0.0))
    # half effectiveness: 1.35
    ax, ay = kick_velocity_change(0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 10.0, 3.0)
    assert (ax, ay) == pytest.approx((0.0, 1.35))
    # a moving ball only needs the difference: 2.0 along +x, wants 3.0 -> +1.0
    ax, ay = kick_velocity_change(1.0, 2.0, 0.0, 0.0, 0.0, 10.0, 0.0, 3.0)
    assert (ax, ay) == pytest.approx((1.0, 0.0))
    # target on the ball: stop it
    ax, ay = kick_velocity_change(1.0, 0.3, -0.4, 5.0, 5.0, 5.0, 5.0, 1.0)
    assert (ax, ay) == pytest.approx((-0.3, 0.4))


def test_dash_velocity():
    assert dash_velocity(0, 0, 0, 0, 10, 0) == pytest.approx((1.0, 0.0))        # accel cap 1.0
    assert dash_velocity(0, 0, 0.4, 0, 10, 0) == pytest.approx((1.05, 0.0))     # speed cap 1.05
    assert dash_velocity(0, 0, 0, 0, 0, 0.3) == pytest.approx((0.0, 0.3))       # arrives without overshoot
    assert dash_velocity(0, 0, 0.5, 0.0, 0, 0) == pytest.approx((0.0, 0.0))     # Move to itself stops


def test_substeps_open_play_and_near_post():
    far = [10.0], [10.0], [1.0], [0.0]
    assert substeps_for(30.0, 0.0, 3.0, 0.0, *far) == 1
    # a 3.0 m/cycle ball heading for the post: 0.1 m per sub-step
    assert substeps_for(50.0, 7.01, 3.0, 0.0, *far) == 30
    # the same ball moving away from the goal: nothing to hit
    assert substeps_for(50.0, 7.01, -3.0, 0.0, *far) == 1
    # ball about to meet a player running at it: relative 4.0 / 0.25 = 16
    assert substeps_for(20.0, 0.0, 3.0, 0.0, [22.0], [0.0], [-1.0], [0.0]) == 16
    # ball passing 1 m beside a player: no contact possible
    assert substeps_for(20.0, 0.0, 3.0, 0.0, [21.5], [1.0], [0.0], [0.0]) == 1
    # two players running into each other: relative 2.0 / 0.3 -> 7
    assert substeps_for(5.0, 30.0, 0.0, 0.0, [10.0, 11.5], [0.0, 0.0], [1.0, -1.0], [0.0, 0.0]) == 7


# ------------------------------------------------------------- in the game
def test_ball_decays_094_and_moves_its_velocity():
    g = game()
    g.set_scene((20.0, 0.0), (2.0, 0.5), attackers_pos=[(5.0, 20.0)])
    g.simulate_cycle()
    s = g.state()
    assert s["ball_pos"] == pytest.approx([22.0, 0.5], abs=1e-9)
    assert s["ball_vel"] == pytest.approx([2.0 * BALL_DECAY, 0.5 * BALL_DECAY], abs=1e-12)
    g.simulate_cycle()
    assert g.state()["ball_vel"] == pytest.approx([2.0 * BALL_DECAY ** 2, 0.5 * BALL_DECAY ** 2], abs=1e-12)


def test_ball_speed_capped_at_3():
    # two attackers both kick a still ball along +x as hard as they can: 2 x 2.7 capped to 3.0
    g = game(2)
    g.set_scene((20.0, 0.0), attackers_pos=[(19.615, 0.0), (20.0, -0.385)], attackers_vel=[(0.0, 0.0), (0.0, 0.0)])
    g.hx[1], g.hy[1] = 0.0, 1.0          # the second faces the ball too
    g.simulate_cycle([Kick(40.0, 0.0, 3.0), Kick(40.0, 0.0, 3.0)])
    assert len(g.kicks) == 2
    speed = math.hypot(*g.state()["ball_vel"]) / BALL_DECAY
    assert speed == pytest.approx(3.0, abs=1e-6)


def test_single_kick_at_most_27():
    g = game()
    g.set_scene((20.0, 0.0), attackers_pos=[(19.615, 0.0)])
    g.simulate_cycle([Kick(40.0, 0.0, 3.0)])
    assert math.hypot(*g.state()["ball_vel"]) / BALL_DECAY == pytest.approx(2.7, abs=1e-6)
    assert g.kicks[0][0] == 0 and g.kicks[0][2] == pytest.approx(2.7)


@pytest.mark.parametrize("offset, expected", [
    ((0.385, 0.0), 2.7),                        # in front, touching
    ((0.0, 0.735), 2.7 * 0.75),                 # to the side, gap 0.35
    ((1.08, 0.0), 2.7 * (1 - 0.25 * 0.695 / 0.7)),  # in front but at the edge
    ((-1.0, 0.0), 2.7 * (1 - 0.25 - 0.25 * 0.615 / 0.7)),  # behind and far
])
def test_kick_weaker_when_ball_to_side_or_far(offset, expected):
    g = game()
    g.set_scene((20.0 + offset[0], offset[1]), attackers_pos=[(20.0, 0.0)])
    g.simulate_cycle([Kick(40.0, 30.0, 3.0)])
    assert math.hypot(*g.state()["ball_vel"]) / BALL_DECAY == pytest.approx(expected, rel=1e-6)


def test_player_top_speed_about_one():
    g = game()
    g.set_scene((5.0, 30.0), attackers_pos=[(10.0, 0.0)])
    xs = [10.0]
    for _ in range(12):
        g.simulate_cycle([Move(40.0, 0.0)])
        xs.append(g.state()["attackers_pos"][0, 0])
    steps = np.diff(xs)
    assert steps[0] == pytest.approx(1.0, abs=1e-6)           # from rest: accel cap 1.0
    assert np.all(steps[1:] > 0.95) and np.all(steps[1:] <= 1.05 + 1e-9)
    assert g.state()["attackers_vel"][0, 0] == pytest.approx(1.05 * PLAYER_DECAY, abs=1e-9)


class SubstepRecorder:
    """Wraps the field's chipmunk step: records the ball position after every sub-step."""

    def __init__(self, field):
        self.real = field.cp_step
        self.ball = field.ball
        self.positions = []

    def __call__(self, space, dt):
        self.real(space, dt)
        self.positions.append(tuple(self.ball.position))


@pytest.mark.parametrize("dy", [0.0, 0.03, -0.03])
@pytest.mark.parametrize("post_y", [7.01, -7.01])
def test_ball_at_3_straight_at_post_bounces_and_never_crosses(post_y, dy):
    g = game()
    g.set_scene((49.0, post_y + dy), (3.0, 0.0), attackers_pos=[(10.0, 0.0)], keeper_pos=(52.0, 0.0))
    rec = SubstepRecorder(g.field)
    g.field.cp_step = rec
    for _ in range(4):
        if g.done:
            break
        g.simulate_cycle()
    assert len(rec.positions) >= 30          # fast ball near the post: many sub-steps
    for x, y in rec.positions:
        # overlap at most one sub-step's displacement (0.1 m) before pymunk pushes it out: no tunnelling
        assert math.hypot(x - 52.5, y - post_y) >= 0.145 - SUBSTEP_DISP_BALL_POST
        assert x < 52.5 - 0.04
    assert g.state()["ball_vel"][0] < 0.0     # it came back
    assert g.status is not Status.GOAL


def test_ball_into_mouth_is_goal_and_beside_post_out():
    g = game()
    g.set_scene((48.0, 3.0), (1.5, 0.0), attackers_pos=[(10.0, 0.0)], keeper_pos=(52.0, -6.0))
    for _ in range(10):
        if g.done:
            break
        g.simulate_cycle()
    assert g.status is Status.GOAL and g.reward == 1.0
    g.set_scene((48.0, 7.6), (1.5, 0.0), attackers_pos=[(10.0, 0.0)], keeper_pos=(52.0, -6.0))
    for _ in range(10):
        if g.done:
            break
        g.simulate_cycle()
    assert g.status is Status.OUT_OF_BOUNDS and g.reward == -1.0


@pytest.mark.parametrize("start, vel", [((30.0, 33.5), (0.0, 1.0)), ((1.0, 0.0), (-1.5, 0.0)),
                                         ((30.0, -33.5), (0.3, -1.0))])
def test_ball_leaving_the_half_is_out_of_bounds(start, vel):
    g = game()
    g.set_scene(start, vel, attackers_pos=[(20.0, 0.0)])
    g.simulate_cycle()
    assert g.status is Status.OUT_OF_BOUNDS and g.done


def test_ball_bounces_off_a_player():
    g = game()
    g.set_scene((20.0, 0.0), (2.0, 0.0), attackers_pos=[(22.0, 0.0)])
    for _ in range(3):
        g.simulate_cycle()
    s = g.state()
    # never through the player; moves back slowly (restitution 0.1)
    assert s["ball_pos"][0] < 22.0 - 0.385 + 0.01
    assert s["ball_vel"][0] < 0.0


def test_simulate_cycle_rejects_bad_commands():
    g = game()
    g.set_scene((20.0, 0.0), attackers_pos=[(19.6, 0.0)])
    with pytest.raises(ValueError, match="entries"):
        g.simulate_cycle([None, None])
    with pytest.raises(TypeError, match="Move or Kick"):
        g.simulate_cycle([(1.0, 2.0)])
    with pytest.raises(ValueError, match="finite"):
        g.simulate_cycle([Move(float("nan"), 0.0)])
    with pytest.raises(ValueError, match="kick speed"):
        g.simulate_cycle([Kick(30.0, 0.0, 4.0)])


def test_ball_inside_a_player_is_moved_out_to_touching():
    g = game()
    g.set_scene((20.2, 0.0), attackers_pos=[(20.0, 0.0)])
    s = g.state()
    assert s["ball_pos"] == pytest.approx([20.385, 0.0])
    assert g.kickable(0)
    g.simulate_cycle()
    d = math.dist(g.state()["ball_pos"], g.state()["attackers_pos"][0])
    assert d >= 0.385 - 0.01


def test_server_noise_bounded_and_off_by_default():
    moved = []
    for seed in range(20):
        g = game(deterministic=False, seed=seed)
        g.set_scene((20.0, 0.0), (2.0, 0.0), attackers_pos=[(5.0, 20.0)])
        g.simulate_cycle()
        moved.append(g.state()["ball_pos"] - [20.0, 0.0])
    moved = np.array(moved)
    # ball_rand 0.05: each axis of the velocity moves by at most 0.05 * |v| = 0.1
    assert np.all(np.abs(moved - [2.0, 0.0]) <= 0.1 + 1e-12)
    assert np.std(moved[:, 1]) > 0.01
    g = game(seed=0)
    g.set_scene((20.0, 0.0), (2.0, 0.0), attackers_pos=[(5.0, 20.0)])
    g.simulate_cycle()
    assert g.state()["ball_pos"] == pytest.approx([22.0, 0.0], abs=1e-12)
