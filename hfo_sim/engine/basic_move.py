"""HFO's MOVE for an attacker: agent2d's Bhv_BasicMove in PlayOn (numba kernel).

``Agent::doMove`` (LARG/HFO ``src/agent.cpp``) updates the Strategy and executes
``Bhv_BasicMove`` (``src/bhv_basic_move.cpp``), in this order:

1. ``Bhv_BasicTackle(0.8, 80)``: tackle (a foul tackle outside the own penalty area)
   when the tackle probability is at least 0.8 and the situation asks for it
   (:func:`hfo_sim.engine.goalie.basic_tackle`);
2. intercept (``Body_Intercept``) when no teammate can kick the ball and this player
   reaches it within 3 cycles, or first among the teammates and less than 3 cycles
   after the fastest opponent;
3. otherwise run to the home position of the formation for the ball
   (``Strategy::getPosition``, :func:`hfo_sim.engine.strategy.strategy_home_position`)
   at ``Strategy::get_normal_dash_power``, within max(1, ball distance / 10) m
   (``Body_GoToPoint``), and face the ball when already there (``Body_TurnToBall``).

The neck actions (carried out by :mod:`hfo_sim.engine.vision` after the body command):
``Neck_OffensiveInterceptNeck`` when intercepting (it also asks agent2d's ShootGenerator
for courses when the player reaches the ball within a cycle, and a non-empty answer
rewrites the course SHOOT falls back on far from goal, :mod:`hfo_sim.engine.shoot`);
``Neck_TurnToBall`` with a kickable opponent and the ball within 18 m; else
``Neck_TurnToBallOrScan``. A tackle sets its own (``Bhv_BasicTackle``).

Units: metres, cycles, degrees, dash power 0..100.
"""

from __future__ import annotations


from hfo_sim.engine.goalie import basic_tackle
from hfo_sim.engine.intercept import (NO_FACE, body_intercept, opponent_reach_cycle, self_reach_cycle,
                                      teammate_reach_cycle)
from hfo_sim.engine.jit import kernel
from hfo_sim.engine.movement import go_to_point, turn_to_ball
from hfo_sim.engine.state import NA_BALL_OR_SCAN, NA_OFF_INTERCEPT, NA_TURN_TO_BALL
from hfo_sim.engine.strategy import get_normal_dash_power, strategy_home_position
from hfo_sim.engine.world import ball_dist_from, exist_kickable_opponent, exist_kickable_teammate

TACKLE_MIN_PROB = 0.8      # Bhv_BasicMove: Bhv_BasicTackle( 0.8, 80.0 )
INTERCEPT_CLOSE = 3        # self_min <= 3: intercept anyway
INTERCEPT_OPP_MARGIN = 3   # self_min < opp_min + 3
DIST_THR_RATE = 0.1        # dist_thr = ball distance * 0.1, at least 1 m
DIST_THR_MIN = 1.0
TURN_TO_BALL_DIST = 18.0   # Neck_TurnToBall with a kickable opponent and the ball within 18 m


@kernel
def bhv_basic_move(f, k):
    """Bhv_BasicMove::execute (HFO src/bhv_basic_move.cpp) for attacker k; returns what execute() returns."""
    self_min = self_reach_cycle(f, k)
    mate_min = teammate_reach_cycle(f, k)
    opp_min = opponent_reach_cycle(f, k)
    if basic_tackle(f, k, TACKLE_MIN_PROB, self_min, mate_min, opp_min, exist_kickable_opponent(f, k)):
        return True
    if not exist_kickable_teammate(f, k) and (
            self_min <= INTERCEPT_CLOSE or (self_min <= mate_min and self_min < opp_min + INTERCEPT_OPP_MARGIN)):
        ok = body_intercept(f, k, True, NO_FACE, NO_FACE)
        f.pl[k].neck_act = NA_OFF_INTERCEPT
        return ok
    tx, ty, _ = strategy_home_position(f, k, self_min, mate_min, opp_min)
    dash_power = get_normal_dash_power(f, k, self_min, mate_min, opp_min)
    dist_thr = ball_dist_from(f, k) * DIST_THR_RATE
    if dist_thr < DIST_THR_MIN:
        dist_thr = DIST_THR_MIN
    ok = go_to_point(f, k, tx, ty, dist_thr, abs(dash_power)) or turn_to_ball(f, k, 1)
    if exist_kickable_opponent(f, k) and ball_dist_from(f, k) < TURN_TO_BALL_DIST:
        f.pl[k].neck_act = NA_TURN_TO_BALL
    else:
        f.pl[k].neck_act = NA_BALL_OR_SCAN
        f.pl[k].neck_thr = 0
    return ok
