"""agent2d's action chain for HFO's DRIBBLE: evaluator, one-step chain search, Bhv_ChainAction (numba kernels).

``Agent::doDribble`` (LARG/HFO src/agent.cpp) searches an action chain whose only generator
is ``ActGen_MaxActionChainLengthFilter(ActGen_ShortDribble, 1)``: the chain is at most one
dribble long. ``ActionChainGraph`` (best-first search) evaluates the current state and every
dribble candidate with ``SampleFieldEvaluator`` and keeps the first candidate whose value is
STRICTLY greater than every earlier one, the current state included; when no candidate beats
the current state the chain is empty and a default "hold" is used. ``Bhv_ChainAction`` then
first tries ``doTurnToForward`` (turn, or keep the ball and turn, when the body faces more than
110 deg away from (42, 0) and no opponent is within 4 m), else runs the first action:
``Bhv_NormalDribble`` (the dribble kick, and the IntentionNormalDribble that dashes after it)
or ``Body_HoldBall``.

The evaluator (sample_field_evaluator.cpp): value = ball x + max(0, 40 - distance from the
ball to the goal centre), + 1e6 when the holder can shoot from where it stands
(FieldAnalyzer::can_shoot_from) and + 5e5 more when the holder is the agent itself;
+1e7 for a ball in their goal, -1e7 in ours, -DBL_MAX/2 outside the pitch. For the current
state the holder is the nearest teammate to the ball if strictly nearer than the agent, and it
stands where it is; for a dribble the agent is the holder and stands at the trap point.

THE STATIC THRESHOLD QUIRK. ``can_shoot_from`` declares its angle threshold
``static const double SHOOT_ANGLE_THRESHOLD = is_self ? 20 : 15``: a function-local static,
initialised once per agent process by the FIRST call, whatever ``is_self`` later calls pass.
The first call is the evaluation of the current state in the agent's first DRIBBLE of the
run, so the threshold is 15 deg for the whole run if a teammate was nearer to the ball then,
20 deg otherwise (always 20 with one attacker). It is kept in the player record
(``csf_angle_thr``, 0 until set), which trial resets do not touch.

THE FORWARD-TURN QUIRK. doTurnToForward compares the body with the direction to the fixed
point (42, 0). Beyond x = 42 that point lies behind an attacker facing the goal: from (44, 4)
it is 116.6 deg off a body facing +x, so with no opponent within 4 m the attacker turns back
toward (42, y / 2) instead of dribbling, and then dribbles with its body facing its own half.

Intentions (librcsc SoccerIntention, one per player, in the record fields ``int_kind``,
``int_i``, ``int_f``): :data:`INT_NORMAL_DRIBBLE` (see :mod:`hfo_sim.engine.dribble`) and
:data:`INT_TURN_TO` (IntentionTurnTo of bhv_chain_action.cpp: ``int_i[0]`` the step count,
``int_f[0:2]`` the face point).

Ported:
- sample_field_evaluator.cpp SampleFieldEvaluator::operator() / evaluate_state -> :func:`evaluate_state`
- predict_state.cpp PredictState(wm) ball holder                     -> :func:`current_ball_holder`
- field_analyzer.cpp FieldAnalyzer::can_shoot_from                   -> :func:`can_shoot_from`
- field_analyzer.cpp FieldAnalyzer::predict_player_reach_cycle       -> :func:`predict_player_reach_cycle`
- action_chain_graph.cpp ActionChainGraph::calculateResult / calculateResultBestFirstSearch
  (with the length-1 dribble generator)                              -> :func:`action_chain_graph_calculate`
- action_chain_holder.cpp ActionChainHolder::update                   -> :func:`action_chain_holder_update`
- actgen_short_dribble.cpp ActGen_ShortDribble::generate              -> the candidates of the search
- bhv_chain_action.cpp Bhv_ChainAction::execute                       -> :func:`bhv_chain_action`
- bhv_chain_action.cpp Bhv_ChainAction::doTurnToForward               -> :func:`do_turn_to_forward`
- bhv_chain_action.cpp Bhv_ChainAction::getKeepBallVel                -> :func:`get_keep_ball_vel`
- bhv_chain_action.cpp IntentionTurnTo::finished / execute            -> :func:`intention_turn_to_finished`,
  :func:`intention_turn_to_execute`
- bhv_normal_dribble.cpp Bhv_NormalDribble::execute                   -> :func:`bhv_normal_dribble`
- librcsc PlayerAgent::doKick (refused when not kickable)            -> :func:`do_kick`
- librcsc WorldModel::updateJustBeforeDecision's opponent control effect on the ball velocity
                                                                      -> :func:`wm_ball_velocity`

Fullstate simplifications: every player's posCount is 0 (all opponents count for
can_shoot_from; the never-valid PredictPlayerObjects of absent uniform numbers, with
posCount 1000, never do), nobody is a ghost or tackling, the game mode is PlayOn.
Neck and view actions are skipped.

Units: metres, m/cycle, degrees.
"""

from __future__ import annotations

import math

import numpy as np

from hfo_sim.engine import params as P
from hfo_sim.engine.dribble_generator import (D_DASH, D_DASH_POWER, D_KICK, D_SPEED, D_TURN, D_TX, D_TY,
                                              short_dribble_courses)
from hfo_sim.engine.field_analyzer import predict_player_turn_cycle
from hfo_sim.engine.geom import RAD2DEG, angle_diff, atan2_deg, polar
from hfo_sim.engine.intercept import opponent_reach_cycle
from hfo_sim.engine.jit import alloc_kernel, kernel
from hfo_sim.engine.kick_table import calc_max_velocity
from hfo_sim.engine.kicking import clear_ball, hold_ball
from hfo_sim.engine.movement import turn_to_point
from hfo_sim.engine.player_type import (cycles_to_reach_distance, player_inertia_final_point,
                                        player_inertia_point)
from hfo_sim.engine.state import NA_GOALIE_OR_SCAN, NA_RECEIVER, NA_SCAN, VA_NORMAL
from hfo_sim.engine.world import (command_dash, command_kick, command_turn, exist_kickable_opponent, is_kickable,
                                  self_kick_rate, sorted_from, speed_of)

# --- intentions (player record int_kind) ---------------------------------------------------------
INT_NONE = 0
INT_NORMAL_DRIBBLE = 1    # bhv_normal_dribble.cpp IntentionNormalDribble
INT_TURN_TO = 2           # bhv_chain_action.cpp IntentionTurnTo

#: Vector2D::INVALIDATED passed as a point argument (e.g. Body_HoldBall's kick target)
NO_POINT = math.nan

# --- SampleFieldEvaluator -------------------------------------------------------------------------
EVAL_OUT_OF_PITCH = -1.7976931348623157e308 / 2.0   # -DBL_MAX / 2 (also: no holder)
EVAL_THEIR_GOAL = 1.0e7
EVAL_OUR_GOAL = -1.0e7
EVAL_GOAL_X_MARGIN = 0.1          # ball beyond pitch_half_length - 0.1 ...
EVAL_THEIR_GOAL_Y_MARGIN = 2.0    # ... and |y| < goal_half_width + 2: in their goal
EVAL_GOAL_DIST_BONUS = 40.0       # + max(0, 40 - distance to the goal centre)
EVAL_SHOOT_BONUS = 1.0e6          # the holder can shoot from its position
EVAL_SHOOT_SELF_BONUS = 5.0e5     # ... and it is the agent itself
VALID_PLAYER_THRESHOLD = 8        # posCount threshold of the evaluator and PredictState

# --- FieldAnalyzer::can_shoot_from ----------------------------------------------------------------
CSF_SHOOT_DIST_THR = 17.0         # only from within 17 m of the goal centre
CSF_ANGLE_THR_SELF = 20.0         # the function-static threshold when the first call is for self ...
CSF_ANGLE_THR_OTHER = 15.0        # ... or for a teammate
CSF_OPPONENT_DIST_THR = 20.0      # opponents farther than 20 m from the point are ignored
CSF_GOAL_POST_MARGIN = 0.5        # shoot angles between (52.5, -+(goal_half_width - 0.5))
CSF_MIN_ANGLE_STEP = 2.0          # angle step max(2, width / 10)
CSF_ANGLE_DIVS = 10.0

# --- FieldAnalyzer::predict_player_reach_cycle ------------------------------------------------------
REACH_MAX_CYCLE = 6               # the step-by-step check covers cycles 0..6

# --- Bhv_ChainAction ---------------------------------------------------------------------------------
DRIBBLE_LOOK_GOALIE_DIST = 18.0   # Bhv_ChainAction: a dribble target this close to their goal: look at the goalie
DRIBBLE_LOOK_GOALIE_CLOSE = 13.0  # ... with count_thr -1 within 13 m
FORWARD_FACE_X = 42.0             # doTurnToForward: face (42, self y / 2) ...
FORWARD_ANGLE_THR = 110.0         # ... when the body is 110 deg or more away from (42, 0)
FORWARD_OPP_DIST_THR = 4.0        # no turn with an opponent within 4 m ...
FORWARD_OPP_SCAN_DIST = 10.0      # ... (opponents scanned up to 10 m)
FORWARD_KICKABLE_BUF = 0.2        # next-cycle kickable margin for the plain turn
KEEP_ANGLE_DIVS = 12              # getKeepBallVel: keep points around the self two cycles ahead
KEEP_FIELD_MARGIN = 0.2
KEEP_DIST = P.PLAYER_SIZE + P.KICKABLE_MARGIN * 0.5 + P.BALL_SIZE   # 0.735 m
KEEP_OPP_SCAN_DIST = 10.0
KEEP_COLLIDE_RATE = -0.1          # a ball hitting the kicker bounces back with -0.1 of its speed
HOLD_CLEAR_X = -P.PITCH_HALF_LENGTH + 8.0   # hold near our goal -> clear instead
HOLD_CLEAR_Y = P.GOAL_HALF_WIDTH + 1.0
TURN_TO_MAX_STEP = 2              # IntentionTurnTo lasts one execution
TURN_TO_KICKABLE_BUF = 0.15

# --- Bhv_NormalDribble -------------------------------------------------------------------------------
KICK_POWER_OVER_EPS = 1.0e-5      # only logged in the source


# --------------------------------------------------------------------------- world-model helpers

@kernel
def do_kick(f, k, power, rel_dir):
    """PlayerAgent::doKick: register the kick only when the ball is kickable (returns whether it did)."""
    if not is_kickable(f, k):
        return False
    command_kick(f, k, power, rel_dir)
    return True


@kernel
def wm_ball_velocity(f, k):
    """The ball velocity in k's world model: zero when an opponent can kick the ball and k cannot.

    WorldModel::updateJustBeforeDecision: with existKickableOpponent() and not
    self().isKickable(), BallObject::setOpponentControlEffect sets the believed velocity to
    0 for the whole decision. (The same as strategy.wm_ball_velocity of the formation port.)
    Of the dribble code only doTurnToForward can run in that situation (everything else
    needs the ball kickable or ends on the kickable opponent first).
    """
    if exist_kickable_opponent(f, k) and not is_kickable(f, k):
        return 0.0, 0.0
    return f.ball.vx, f.ball.vy


# --------------------------------------------------------------------------- FieldAnalyzer

@alloc_kernel
def can_shoot_from(f, k, is_self, x, y):
    """FieldAnalyzer::can_shoot_from: whether some shoot angle from (x, y) has no opponent within the threshold.

    Only from within 17 m of the goal centre. The opponents within 20 m of the point hide
    asin(control / distance) deg around their direction (control: catch_area_l 1.2 for the
    goalie, kickable_area else; both from their coasting end point); shoot directions from
    the post (52.5, -6.51) to (52.5, 6.51) in steps of max(2, width / 10) deg; for each the
    smallest angle to an opponent minus its hide angle (half of it when not is_self); the
    result is whether the largest of these is at least the threshold. The threshold is set
    by the agent's first call (see the module docstring) and kept in ``csf_angle_thr``.
    """
    p = f.pl[k]
    if p.csf_angle_thr == 0.0:
        p.csf_angle_thr = CSF_ANGLE_THR_SELF if is_self else CSF_ANGLE_THR_OTHER
    thr = p.csf_angle_thr
    if (P.PITCH_HALF_LENGTH - x) ** 2 + y * y > CSF_SHOOT_DIST_THR ** 2:
        return False
    minus_angle = atan2_deg(-P.GOAL_HALF_WIDTH + CSF_GOAL_POST_MARGIN - y, P.PITCH_HALF_LENGTH - x)
    plus_angle = atan2_deg(P.GOAL_HALF_WIDTH - CSF_GOAL_POST_MARGIN - y, P.PITCH_HALF_LENGTH - x)
    n_all = f.pl.shape[0]
    opp_angle = np.empty(n_all)
    opp_hide = np.empty(n_all)
    n = 0
    for j in range(n_all):
        o = f.pl[j]
        if not (o.enabled and o.side != p.side):
            continue
        if (o.x - x) ** 2 + (o.y - y) ** 2 > CSF_OPPONENT_DIST_THR ** 2:
            continue
        ix, iy = player_inertia_final_point(o.x, o.y, o.vx, o.vy)
        control = P.CATCH_AREA_LENGTH if o.goalie else P.KICKABLE_AREA
        d = math.sqrt((ix - x) ** 2 + (iy - y) ** 2)
        ratio = 1.0 if d == 0.0 else min(control / d, 1.0)
        opp_angle[n] = atan2_deg(iy - y, ix - x)
        opp_hide[n] = math.asin(ratio) * RAD2DEG
        n += 1
    width = angle_diff(plus_angle, minus_angle)
    step = max(CSF_MIN_ANGLE_STEP, width / CSF_ANGLE_DIVS)
    max_angle_diff = 0.0
    a = 0.0
    while a < width + 0.001:
        shoot_angle = minus_angle + a
        min_angle_diff = 180.0
        for i in range(n):
            d = angle_diff(opp_angle[i], shoot_angle)
            if is_self:
                d -= opp_hide[i]
            else:
                d -= opp_hide[i] * 0.5
            if d < min_angle_diff:
                min_angle_diff = d
                if min_angle_diff < thr:
                    break
        if min_angle_diff > max_angle_diff:
            max_angle_diff = min_angle_diff
        a += step
    return max_angle_diff >= thr


@kernel
def predict_player_reach_cycle(f, j, tx, ty, dist_thr, penalty_distance, body_count_thr, default_n_turn,
                               wait_cycle, use_back_dash):
    """FieldAnalyzer::predict_player_reach_cycle: cycles player j needs to bring (tx, ty) within dist_thr.

    First an estimate from the coasting end point (turns + dashes + wait); above 6 cycles it
    is returned as is, otherwise cycles 0..6 are checked one by one (coasting point, dash
    distance target - dist_thr / 2 within real_speed_max per cycle, dashes and turns within
    the cycle). Under fullstate the seen position/velocity are the true ones and bodyCount is
    0, so the turn count is always predicted (body_count_thr and default_n_turn unused).
    """
    o = f.pl[j]
    speed = math.sqrt(o.vx * o.vx + o.vy * o.vy) * P.PLAYER_DECAY ** wait_cycle
    ix, iy = player_inertia_final_point(o.x, o.y, o.vx, o.vy)
    target_dist = math.sqrt((ix - tx) ** 2 + (iy - ty) ** 2)
    n_turn = predict_player_turn_cycle(o.body, speed, target_dist, atan2_deg(ty - iy, tx - ix), dist_thr,
                                       use_back_dash)
    n_dash = cycles_to_reach_distance(target_dist + penalty_distance)
    final_reach_cycle = wait_cycle + n_turn + n_dash
    if final_reach_cycle > REACH_MAX_CYCLE:
        return final_reach_cycle
    for cycle in range(max(0, wait_cycle), REACH_MAX_CYCLE + 1):
        ix, iy = player_inertia_point(o.x, o.y, o.vx, o.vy, cycle)
        target_dist = math.sqrt((ix - tx) ** 2 + (iy - ty) ** 2) + penalty_distance
        if target_dist < dist_thr:
            return cycle
        dash_dist = target_dist - dist_thr * 0.5
        if dash_dist < 0.001:
            return cycle
        if dash_dist > P.REAL_SPEED_MAX * (cycle - wait_cycle):
            continue
        n_dash = cycles_to_reach_distance(dash_dist)
        if wait_cycle + n_dash > cycle:
            continue
        n_turn = predict_player_turn_cycle(o.body, speed, target_dist, atan2_deg(ty - iy, tx - ix), dist_thr,
                                           use_back_dash)
        if wait_cycle + n_turn + n_dash <= cycle:
            return cycle
    return final_reach_cycle


# --------------------------------------------------------------------------- evaluator and search

@alloc_kernel
def current_ball_holder(f, k):
    """PredictState(wm)'s ball holder: the teammate nearest to the ball if strictly nearer than the agent, else the agent."""
    slots = np.empty(f.pl.shape[0], dtype=np.int64)
    n = sorted_from(f, k, f.ball.x, f.ball.y, False, slots)
    p = f.pl[k]
    if n > 0:
        t = f.pl[slots[0]]
        if ((f.ball.x - t.x) ** 2 + (f.ball.y - t.y) ** 2
                < (f.ball.x - p.x) ** 2 + (f.ball.y - p.y) ** 2):
            return slots[0]
    return k


@kernel
def evaluate_state(f, k, ball_x, ball_y, holder, holder_x, holder_y):
    """SampleFieldEvaluator's evaluate_state for a state with the ball at (ball_x, ball_y) held by slot ``holder`` at (holder_x, holder_y)."""
    if ball_x > P.PITCH_HALF_LENGTH - EVAL_GOAL_X_MARGIN and abs(ball_y) < P.GOAL_HALF_WIDTH + EVAL_THEIR_GOAL_Y_MARGIN:
        return EVAL_THEIR_GOAL
    if ball_x < -(P.PITCH_HALF_LENGTH - EVAL_GOAL_X_MARGIN) and abs(ball_y) < P.GOAL_HALF_WIDTH:
        return EVAL_OUR_GOAL
    if abs(ball_x) > P.PITCH_HALF_LENGTH or abs(ball_y) > P.PITCH_HALF_WIDTH:
        return EVAL_OUT_OF_PITCH
    point = ball_x
    point += max(0.0, EVAL_GOAL_DIST_BONUS - math.sqrt((P.PITCH_HALF_LENGTH - ball_x) ** 2 + ball_y ** 2))
    if can_shoot_from(f, k, holder == k, holder_x, holder_y):
        point += EVAL_SHOOT_BONUS
        if holder == k:
            point += EVAL_SHOOT_SELF_BONUS
    return point


@kernel
def action_chain_graph_calculate(f, k, courses, n):
    """ActionChainGraph::calculateResult (best-first search, chains of at most one dribble).

    Evaluates the current state, then the n candidates in their (sorted) order; the result
    is the first candidate whose value is strictly greater than the best so far (the
    current state's value to begin with). Returns the row of the chosen candidate, or -1
    for the empty chain, which calculateResult replaces by the default HoldBall.
    The evaluation limit (500) is never reached by at most 49 candidates.
    """
    holder = current_ball_holder(f, k)
    best_value = evaluate_state(f, k, f.ball.x, f.ball.y, holder, f.pl[holder].x, f.pl[holder].y)
    best = -1
    for i in range(n):
        tx = courses[i, D_TX]
        ty = courses[i, D_TY]
        ev = evaluate_state(f, k, tx, ty, k, tx, ty)
        if ev > best_value:
            best_value = ev
            best = i
    return best


@kernel
def action_chain_holder_update(f, k, courses, has_queued, q_x, q_y, q_speed, q_turn, q_dash):
    """ActionChainHolder::update with the DRIBBLE generator: generate the candidates and search. Returns (n, best)."""
    n = short_dribble_courses(f, k, courses, has_queued, q_x, q_y, q_speed, q_turn, q_dash)
    return n, action_chain_graph_calculate(f, k, courses, n)


# --------------------------------------------------------------------------- Bhv_NormalDribble

@kernel
def set_intention_normal_dribble(f, k, tx, ty, n_turn, n_dash):
    """PlayerAgent::setIntention(new IntentionNormalDribble(target, n_turn, n_dash, wm.time()))."""
    p = f.pl[k]
    p.int_kind = INT_NORMAL_DRIBBLE
    p.int_i[0] = n_turn
    p.int_i[1] = n_dash
    p.int_i[2] = f.game.time      # M_last_execute_time
    p.int_i[3] = 0
    p.int_f[0] = tx
    p.int_f[1] = ty


@kernel
def bhv_normal_dribble(f, k, courses, i):
    """Bhv_NormalDribble(action).execute for the candidate in row i of ``courses``.

    Not kickable: False. With a kick (shortDribble): kick the ball toward the target at the
    candidate's first speed (power |first_vel - ball_vel| / kick_rate, clipped to 100 by
    the command); with no kick but turns: turn by the first turn moment (0); with only dashes
    (the queuedDribble): dash with the first dash power (max_dash_power) straight ahead.
    Then queue IntentionNormalDribble(target, n_turn, duration - n_turn - 1 dashes).
    """
    if not is_kickable(f, k):
        return False
    p = f.pl[k]
    tx = courses[i, D_TX]
    ty = courses[i, D_TY]
    n_kick = int(courses[i, D_KICK])
    n_turn = int(courses[i, D_TURN])
    n_dash = int(courses[i, D_DASH])
    total = n_kick + n_turn + n_dash
    if total <= 0:
        return False
    if n_kick > 0:
        dx = tx - f.ball.x
        dy = ty - f.ball.y
        mag = math.sqrt(dx * dx + dy * dy)
        speed = courses[i, D_SPEED]
        if mag > 1.0e-6:            # Vector2D::setLength (EPSILON)
            dx *= speed / mag
            dy *= speed / mag
        ax = dx - f.ball.vx
        ay = dy - f.ball.vy
        kick_power = math.sqrt(ax * ax + ay * ay) / self_kick_rate(f, k)
        command_kick(f, k, kick_power, atan2_deg(ay, ax) - p.body)
    elif n_turn > 0:
        command_turn(f, k, 0.0)     # M_first_turn_moment is never set for dribbles
    elif n_dash > 0:
        command_dash(f, k, courses[i, D_DASH_POWER], 0.0)
    else:
        return False
    set_intention_normal_dribble(f, k, tx, ty, n_turn, total - n_turn - 1)
    if n_turn + n_dash >= 3:
        p.view_act = VA_NORMAL
    goal_dist = math.sqrt((P.PITCH_HALF_LENGTH - tx) ** 2 + ty * ty)
    if goal_dist < DRIBBLE_LOOK_GOALIE_DIST:      # Bhv_ChainAction: Neck_TurnToGoalieOrScan near the goal
        p.neck_act = NA_GOALIE_OR_SCAN
        p.neck_thr = -1 if goal_dist < DRIBBLE_LOOK_GOALIE_CLOSE else 0
    else:
        p.neck_act = NA_SCAN
    return True


# --------------------------------------------------------------------------- doTurnToForward

@alloc_kernel
def get_keep_ball_vel(f, k):
    """Bhv_ChainAction::getKeepBallVel: the ball velocity keeping the ball 0.735 m from the self two cycles ahead.

    12 keep points around the self's position two cycles ahead (coasting); for each the
    speed that reaches it in two cycles must be within one kick's reach (calc_max_velocity);
    a ball that would hit the self next cycle ends at its bounce point. The point whose
    nearest opponent (within 10 m of the self, scanned nearest first, the scan stopping at
    one that is already there) needs most cycles wins, ties to the slower ball.
    Returns (valid, vx, vy).
    """
    p = f.pl[k]
    collide_dist2 = (P.PLAYER_SIZE + P.BALL_SIZE) ** 2
    next_x = p.x + p.vx
    next_y = p.y + p.vy
    next2_x = next_x + p.vx * P.PLAYER_DECAY
    next2_y = next_y + p.vy * P.PLAYER_DECAY
    opp_slots = np.empty(f.pl.shape[0], dtype=np.int64)
    n_opp = sorted_from(f, k, p.x, p.y, True, opp_slots)
    kick_rate = self_kick_rate(f, k)
    wbvx, wbvy = wm_ball_velocity(f, k)
    valid = False
    best_vx = 0.0
    best_vy = 0.0
    best_opponent_step = 0
    best_ball_speed = 1000.0
    for a in range(KEEP_ANGLE_DIVS):
        rx, ry = polar(KEEP_DIST, 360.0 / KEEP_ANGLE_DIVS * a)
        keep_x = next2_x + rx
        keep_y = next2_y + ry
        if (abs(keep_x) > P.PITCH_HALF_LENGTH - KEEP_FIELD_MARGIN
                or abs(keep_y) > P.PITCH_HALF_WIDTH - KEEP_FIELD_MARGIN):
            continue
        mx = keep_x - f.ball.x
        my = keep_y - f.ball.y
        move = math.sqrt(mx * mx + my * my)
        ball_speed = move / (1.0 + P.BALL_DECAY)
        mvx, mvy = calc_max_velocity(atan2_deg(my, mx), kick_rate, wbvx, wbvy)
        if mvx * mvx + mvy * mvy < ball_speed * ball_speed:
            continue
        nn_x = keep_x
        nn_y = keep_y
        if move > 1.0e-6:
            bvx = mx * ball_speed / move
            bvy = my * ball_speed / move
        else:
            bvx = mx
            bvy = my
        bnx = f.ball.x + bvx
        bny = f.ball.y + bvy
        if (next_x - bnx) ** 2 + (next_y - bny) ** 2 < collide_dist2:
            nn_x = bnx + bvx * (P.BALL_DECAY * KEEP_COLLIDE_RATE)
            nn_y = bny + bvy * (P.BALL_DECAY * KEEP_COLLIDE_RATE)
        min_step = 1000
        for i in range(n_opp):
            o = f.pl[opp_slots[i]]
            if math.sqrt((o.x - p.x) ** 2 + (o.y - p.y) ** 2) > KEEP_OPP_SCAN_DIST:
                break
            o_step = predict_player_reach_cycle(f, opp_slots[i], nn_x, nn_y, P.KICKABLE_AREA, 0.0, 1, 1, 0, True)
            if o_step <= 0:
                break
            if o_step < min_step:
                min_step = o_step
        if min_step > best_opponent_step:
            valid = True
            best_vx = bvx
            best_vy = bvy
            best_opponent_step = min_step
            best_ball_speed = ball_speed
        elif min_step == best_opponent_step:
            if best_ball_speed > ball_speed:
                valid = True
                best_vx = bvx
                best_vy = bvy
                best_opponent_step = min_step
                best_ball_speed = ball_speed
    return valid, best_vx, best_vy


@alloc_kernel
def do_turn_to_forward(f, k):
    """Bhv_ChainAction::doTurnToForward: face forward when the body points 110 deg or more away from (42, 0).

    Not with an opponent within 4 m (opponents scanned nearest first up to 10 m). The face
    point is (42, self y / 2). If the ball stays kickable next cycle without a kick (margin
    0.2 and the noise terms), Body_TurnToPoint; otherwise kick the ball to the keep velocity
    of :func:`get_keep_ball_vel` (Body_HoldBall(true, face point) when that needs more than
    max power) and queue IntentionTurnTo(face point). Note the source checks neither here
    nor in its caller that the ball is kickable: the turn is sent anyway, a kick is refused
    by PlayerAgent::doKick, but the intention is queued and True returned.
    """
    p = f.pl[k]
    if angle_diff(atan2_deg(0.0 - p.y, FORWARD_FACE_X - p.x), p.body) < FORWARD_ANGLE_THR:
        return False
    opp_slots = np.empty(f.pl.shape[0], dtype=np.int64)
    n_opp = sorted_from(f, k, p.x, p.y, True, opp_slots)
    for i in range(n_opp):
        o = f.pl[opp_slots[i]]
        d = math.sqrt((o.x - p.x) ** 2 + (o.y - p.y) ** 2)   # - bound(0, posCount, 3) * speed: posCount 0
        if d < FORWARD_OPP_DIST_THR:
            return False
        if d > FORWARD_OPP_SCAN_DIST:
            break
    face_x = FORWARD_FACE_X
    face_y = p.y * 0.5
    wbvx, wbvy = wm_ball_velocity(f, k)
    kickable2 = (P.KICKABLE_AREA - speed_of(p) * P.PLAYER_RAND - math.sqrt(wbvx * wbvx + wbvy * wbvy) * P.BALL_RAND
                 - FORWARD_KICKABLE_BUF) ** 2
    if ((p.x + p.vx - f.ball.x - wbvx) ** 2 + (p.y + p.vy - f.ball.y - wbvy) ** 2) < kickable2:
        turn_to_point(f, k, face_x, face_y, 1)
        p.neck_act = NA_SCAN
        return True
    valid, bvx, bvy = get_keep_ball_vel(f, k)
    if not valid:
        return False
    ax = bvx - wbvx
    ay = bvy - wbvy
    rate = self_kick_rate(f, k)
    accel = math.sqrt(ax * ax + ay * ay)
    kick_power = accel / rate if rate > 0.0 else math.inf
    if kick_power > P.MAX_POWER:
        hold_ball(f, k, True, face_x, face_y, NO_POINT, NO_POINT)
    else:
        do_kick(f, k, kick_power, atan2_deg(ay, ax) - p.body)
    p.int_kind = INT_TURN_TO
    p.int_i[0] = 0
    p.int_f[0] = face_x
    p.int_f[1] = face_y
    p.neck_act = NA_SCAN
    return True


@kernel
def intention_turn_to_finished(f, k):
    """IntentionTurnTo::finished: counts a step (finished from the second); also when the ball is lost or may be lost."""
    p = f.pl[k]
    p.int_i[0] += 1
    if p.int_i[0] >= TURN_TO_MAX_STEP:
        return True
    if not is_kickable(f, k):
        return True
    if exist_kickable_opponent(f, k):
        return True
    if opponent_reach_cycle(f, k) <= 1:
        return True
    kickable2 = (P.KICKABLE_AREA - speed_of(p) * P.PLAYER_RAND - speed_of(f.ball) * P.BALL_RAND
                 - TURN_TO_KICKABLE_BUF) ** 2
    if ((p.x + p.vx - f.ball.x - f.ball.vx) ** 2 + (p.y + p.vy - f.ball.y - f.ball.vy) ** 2) > kickable2:
        return True
    return False


@kernel
def intention_turn_to_execute(f, k):
    """IntentionTurnTo::execute: Body_TurnToPoint(face point)."""
    p = f.pl[k]
    turn_to_point(f, k, p.int_f[0], p.int_f[1], 1)
    p.neck_act = NA_SCAN
    return True


# --------------------------------------------------------------------------- Bhv_ChainAction

@kernel
def bhv_chain_action(f, k, courses, best):
    """Bhv_ChainAction(graph).execute: doTurnToForward, else the first action of the chain.

    ``best`` is the chosen candidate's row in ``courses`` (-1: the default hold).
    Dribble: Bhv_NormalDribble (False when it fails, e.g. not kickable). Hold: Body_ClearBall
    near our goal (ball x < -44.5, |y| < 8.01; never in HFO's half field), else Body_HoldBall()
    -- and True in both cases, even when HoldBall did nothing because the ball is not kickable.
    """
    if do_turn_to_forward(f, k):
        return True
    f.pl[k].neck_act = NA_RECEIVER
    if best >= 0:
        return bhv_normal_dribble(f, k, courses, best)
    f.pl[k].neck_act = NA_SCAN
    if f.ball.x < HOLD_CLEAR_X and abs(f.ball.y) < HOLD_CLEAR_Y:
        clear_ball(f, k)
        return True
    hold_ball(f, k, False, 0.0, 0.0, NO_POINT, NO_POINT)
    return True
