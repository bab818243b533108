"""HFO's DRIBBLE high-level action for an attacker: ``Agent::doDribble`` (LARG/HFO src/agent.cpp), numba kernels.

WHAT doDribble DOES (PlayOn, fullstate). It sets the action chain's evaluator and generator
(only short dribbles, chains of length 1), runs ``Agent::doPreprocess`` and then, whatever
the preprocess did, ``ActionChainHolder::update`` and ``Bhv_ChainAction(graph).execute``;
it returns whether either of the two succeeded. In librcsc a later body command of the same
cycle REPLACES an earlier one (ActionEffector::setKick/setDash/setTurn delete the previous
command), so the command that reaches the server is:

- ball kickable: always the chain's (Bhv_ChainAction always issues one when the ball is
  kickable: doTurnToForward's turn or kick, Bhv_NormalDribble's kick or dash, or
  Body_HoldBall, whose last resort Body_StopBall sends at least a turn(0)). A shot of
  doShoot, a queued intention's turn/dash or doForceKick's kick are therefore overwritten.
  The preprocess still matters through its side effects: doShoot's shoot-course generation
  (the shoot port's course memory) and its intention reset; and IntentionNormalDribble,
  when executed with the ball kickable and no turn left, re-proposes its remaining dashes to
  the chain search ("queuedDribble", computed right there, and the chain keeps that search):
  if the search still prefers it, the chain's Bhv_NormalDribble dashes with power 100
  (NOT the intention's safety-limited, checked dash) and queues the remaining dashes again;
  this happens even when the intention itself then cancelled (opponent near, collision,
  ball not kickable after the dash).
- ball not kickable: the generator proposes nothing, the chain is the default hold and
  Body_HoldBall does nothing (not kickable), so the preprocess's command reaches the server:
  the queued intention's turn or dash (IntentionNormalDribble, IntentionTurnTo). Exception:
  doTurnToForward, which the source runs without a kickable check: with the body 110 deg or
  more away from (42, 0) and no opponent within 4 m it sends a turn (overriding the
  intention's dash) or queues an IntentionTurnTo that replaces the dribble intention.

WHEN THE INTENTION RUNS. ``doIntention`` is called only from ``Agent::doPreprocess`` (DRIBBLE)
and ``Agent::doReorient`` (REORIENT) in HFO's agent (and in SamplePlayer for the NPCs). An
agent that is not kickable and plays MOVE (Bhv_BasicMove) -- which is what the scripted and
random policies do, since they choose a ball action only when the ball is kickable -- never
executes the intention: after the dribble kick the ball is usually out of reach, the agent
moves (intercepts the ball it just kicked), and the next DRIBBLE finds the intention stale
(``M_last_execute_time + 1 != now``: finished, dropped). The queued turns and dashes run only
for an agent that keeps choosing DRIBBLE (or REORIENT) while the ball rolls ahead.

Intention record (player fields): ``int_kind`` = INT_NORMAL_DRIBBLE, ``int_i[0]`` turns left,
``int_i[1]`` dashes left, ``int_i[2]`` the last execution (or queueing) time (game.time),
``int_f[0:2]`` the target (trap) point.

Ported (src/agent.cpp unless noted):
- Agent::doDribble                                         -> :func:`do_dribble`
- Agent::doPreprocess                                      -> :func:`do_preprocess`
- Agent::doShoot + chain_action/bhv_strict_check_shoot.cpp Bhv_StrictCheckShoot::execute
                                                           -> :func:`do_shoot`, :func:`bhv_strict_check_shoot`
- Agent::doForceKick                                       -> :func:`do_force_kick`
- Agent::doHeardPassReceive                                -> :func:`do_heard_pass_receive` (never fires, see there)
- librcsc PlayerAgent::doIntention                         -> :func:`do_intention`
- bhv_normal_dribble.cpp IntentionNormalDribble::finished / execute / checkOpponent / doTurn / doDash
                                                           -> :func:`intention_normal_dribble_finished`, ...

Left out: Strategy::update (the formation port computes positions on demand; nothing in the
dribble reads it), the frozen / before-kick-off / lost-position / lost-ball branches of
doPreprocess (impossible in PlayOn under fullstate), neck and view actions, debug output.

Units: metres, m/cycle, degrees.
"""

from __future__ import annotations

import math

import numpy as np

from hfo_sim.engine import params as P
from hfo_sim.engine.chain_action import (INT_NONE, INT_NORMAL_DRIBBLE, INT_TURN_TO, action_chain_holder_update,
                                         bhv_chain_action, intention_turn_to_execute, intention_turn_to_finished)
from hfo_sim.engine.dribble_generator import D_TX, D_TY, new_dribble_buffer
from hfo_sim.engine.geom import angle_diff, atan2_deg, polar, rotate
from hfo_sim.engine.jit import alloc_kernel, kernel
from hfo_sim.engine.kick_table import calc_max_velocity
from hfo_sim.engine.kicking import kick_one_step, smart_kick
from hfo_sim.engine.player_type import player_inertia_point, safety_dash_power
from hfo_sim.engine.shoot import C_SPEED, C_TX, C_TY, MAX_COURSES, N_COURSE_FIELDS, best_course, shoot_courses
from hfo_sim.engine.state import NA_BALL_OR_SCAN, NA_SCAN, VA_NORMAL, VA_SYNCH
from hfo_sim.engine.world import (command_dash, command_turn, exist_kickable_opponent, exist_kickable_teammate,
                                  is_kickable, opponent_goalie, self_kick_rate, sorted_from, speed_of)

# --- IntentionNormalDribble ------------------------------------------------------------------------
REACHED_DIST = 1.0                 # finished: ball and self within 1 m of the target
OUT_OF_PITCH_MARGIN = 0.5          # finished: next ball beyond the pitch minus 0.5 m
TURN_DIST_THR = 0.5                # doTurn: margin max(15, atan2(0.5, distance)) ...
TURN_MIN_MARGIN = 15.0
GOALIE_NEAR_DIST = P.CATCHABLE_AREA + P.PLAYER_SPEED_MAX   # checkOpponent: goalie within 2.35 m of the ball
NEAREST_OPP_COUNT_THR = 5          # getOpponentNearestToSelf(5)
OPP_KICKABLE_BUF = 0.2             # an opponent within default kickable area + 0.2 of the ball
OPP_NEXT_BUF = 0.3                 # an opponent within speed max + kickable area + 0.3 of the next ball ...
OPP_LINE_DIST = 1.2                # ... moving on a line passing farther than 1.2 m never reaches
OPP_NEXT_DIST_KNOWN = 0.6 + 1.2    # ... else reaches when its next position is within 1.8 m
OPP_NEXT_DIST_UNKNOWN = 1.2 + 1.2  # (body direction unknown: never under fullstate)
DASH_Y_BUF = 0.1                   # doDash: next ball at most kickable_area - 0.1 sideways
DASH_LAST_BUF = 0.15               # doDash: after the last dash the ball within kickable_area - 0.15
DASH_OVERRUN_BUF = 0.2             # doDash: ball behind and beyond kickable_area - 0.2: overrun

# --- Agent::doForceKick ----------------------------------------------------------------------------------
FORCE_KICK_CROSS_X = 36.0          # self x > 36 and |y| > 10: aim at (45, 0) instead of the goal centre
FORCE_KICK_CROSS_Y = 10.0
FORCE_KICK_CROSS_TARGET_X = 45.0

# --- Bhv_StrictCheckShoot ----------------------------------------------------------------------------------
SHOOT_SPEED_THR_RATE = 0.99
SHOOT_ONE_STEP_EPS = 0.0001
SHOOT_MAX_STEP = 3


# --------------------------------------------------------------------------- IntentionNormalDribble

@kernel
def intention_normal_dribble_finished(f, k):
    """IntentionNormalDribble::finished: no steps left, not executed last cycle, another player kickable,
    target reached (ball and self within 1 m), or the ball leaving the pitch next cycle.

    (The heard-pass-request check never fires: no HFO player sends pass requests.)
    """
    p = f.pl[k]
    if p.int_i[0] + p.int_i[1] == 0:
        return True
    if p.int_i[2] + 1 != f.game.time:
        return True
    if exist_kickable_teammate(f, k) or exist_kickable_opponent(f, k):
        return True
    tx = p.int_f[0]
    ty = p.int_f[1]
    if ((f.ball.x - tx) ** 2 + (f.ball.y - ty) ** 2 < REACHED_DIST ** 2
            and (p.x - tx) ** 2 + (p.y - ty) ** 2 < REACHED_DIST ** 2):
        return True
    bnx = f.ball.x + f.ball.vx
    bny = f.ball.y + f.ball.vy
    if (abs(bnx) > P.PITCH_HALF_LENGTH - OUT_OF_PITCH_MARGIN
            or abs(bny) > P.PITCH_HALF_WIDTH - OUT_OF_PITCH_MARGIN):
        return True
    return False


@kernel
def intention_normal_dribble_clear(f, k):
    """IntentionNormalDribble::clear: no turns or dashes left."""
    p = f.pl[k]
    p.int_i[0] = 0
    p.int_i[1] = 0


@alloc_kernel
def intention_normal_dribble_check_opponent(f, k):
    """IntentionNormalDribble::checkOpponent: True (and the queue cleared) when an opponent threatens the ball.

    The goalie within catchable_area + player_speed_max (2.35 m) of the ball when the next
    ball is in their penalty area; the opponent nearest to the self within kickable_area
    + 0.2 of the ball; or that opponent near the next ball (within 1.05 + 1.085 + 0.3) and,
    its body direction being known under fullstate, on a line through its next position
    passing within 1.2 m of the next ball and its next position within 1.8 m of it.
    """
    p = f.pl[k]
    bnx = f.ball.x + f.ball.vx
    bny = f.ball.y + f.ball.vy
    if bnx > P.PITCH_HALF_LENGTH - P.PENALTY_AREA_LENGTH and abs(bny) < P.PENALTY_AREA_HALF_WIDTH:
        g = opponent_goalie(f, k)
        if g >= 0:
            o = f.pl[g]
            if math.sqrt((o.x - f.ball.x) ** 2 + (o.y - f.ball.y) ** 2) < GOALIE_NEAR_DIST:
                intention_normal_dribble_clear(f, k)
                return True
    slots = np.empty(f.pl.shape[0], dtype=np.int64)
    n = sorted_from(f, k, p.x, p.y, True, slots)
    if n == 0:
        return False
    o = f.pl[slots[0]]
    if math.sqrt((o.x - f.ball.x) ** 2 + (o.y - f.ball.y) ** 2) < P.KICKABLE_AREA + OPP_KICKABLE_BUF:
        intention_normal_dribble_clear(f, k)
        return True
    if math.sqrt((o.x - bnx) ** 2 + (o.y - bny) ** 2) < P.PLAYER_SPEED_MAX + P.KICKABLE_AREA + OPP_NEXT_BUF:
        onx = o.x + o.vx
        ony = o.y + o.vy
        # bodyCount() == 0 under fullstate: the line follows the body direction
        la, lb = polar(1.0, o.body)
        a = -lb
        b = la
        c = -a * onx - b * ony
        line_dist = abs((a * bnx + b * bny + c) / math.sqrt(a * a + b * b))
        if line_dist > OPP_LINE_DIST:
            pass    # never reaches
        elif math.sqrt((onx - bnx) ** 2 + (ony - bny) ** 2) < OPP_NEXT_DIST_KNOWN:
            intention_normal_dribble_clear(f, k)
            return True
    return False


@kernel
def intention_normal_dribble_do_turn(f, k):
    """IntentionNormalDribble::doTurn: turn toward the target seen from the coasting end of the queue.

    Fails (queue cleared) when already facing it within max(15, atan2(0.5, distance)) deg.
    """
    p = f.pl[k]
    if p.int_i[0] <= 0:
        return False
    p.int_i[0] -= 1
    ix, iy = player_inertia_point(p.x, p.y, p.vx, p.vy, p.int_i[0] + p.int_i[1])
    tx = p.int_f[0]
    ty = p.int_f[1]
    target_angle = atan2_deg(ty - iy, tx - ix)
    target_dist = math.sqrt((tx - ix) ** 2 + (ty - iy) ** 2)
    margin = max(TURN_MIN_MARGIN, abs(atan2_deg(TURN_DIST_THR, target_dist)))
    if angle_diff(target_angle, p.body) < margin:
        intention_normal_dribble_clear(f, k)
        return False
    command_turn(f, k, target_angle - p.body)
    return True


@kernel
def intention_normal_dribble_do_dash(f, k):
    """IntentionNormalDribble::doDash: a safety-limited full dash ahead, unless the ball would be lost.

    Fails (queue cleared) when the next ball would touch the self (within player_size +
    ball_size), lie more than kickable_area - 0.1 sideways, be out of kickable_area - 0.15
    after the last dash, or be behind and beyond kickable_area - 0.2 with dashes left.
    """
    p = f.pl[k]
    if p.int_i[1] <= 0:
        return False
    p.int_i[1] -= 1
    dash_power = safety_dash_power(p.stamina, p.capacity, P.MAX_DASH_POWER)
    accel = dash_power * p.effort * P.DASH_POWER_RATE
    ax, ay = polar(accel, p.body)
    mnx = p.x + p.vx + ax
    mny = p.y + p.vy + ay
    bnx = f.ball.x + f.ball.vx
    bny = f.ball.y + f.ball.vy
    rx, ry = rotate(bnx - mnx, bny - mny, -p.body)
    ball_next_dist = math.sqrt(rx * rx + ry * ry)
    if ball_next_dist < P.PLAYER_SIZE + P.BALL_SIZE:
        intention_normal_dribble_clear(f, k)
        return False
    if abs(ry) > P.KICKABLE_AREA - DASH_Y_BUF:
        intention_normal_dribble_clear(f, k)
        return False
    if p.int_i[1] <= 0:
        if ball_next_dist > P.KICKABLE_AREA - DASH_LAST_BUF:
            intention_normal_dribble_clear(f, k)
            return False
    if p.int_i[1] > 0:
        if (angle_diff(p.body, atan2_deg(bny - mny, bnx - mnx)) > 90.0
                and ball_next_dist > P.KICKABLE_AREA - DASH_OVERRUN_BUF):
            intention_normal_dribble_clear(f, k)
            return False
    command_dash(f, k, dash_power, 0.0)
    return True


@kernel
def intention_normal_dribble_execute(f, k, courses, graph):
    """IntentionNormalDribble::execute: the next queued turn or dash, after two checks.

    With the ball kickable and no turn left, the remaining dashes are re-proposed to the
    chain search as the queued dribble (ShortDribbleGenerator::setQueuedAction, then
    ActionChainHolder::update: the search is done here and kept in ``graph`` = [done, n,
    best] for Bhv_ChainAction); the intention gives up when the search prefers something
    else (a different first action or target). Then checkOpponent; then the turn or dash.
    On success the execution time is recorded.
    """
    p = f.pl[k]
    if p.int_i[0] + p.int_i[1] == 0:
        return False
    if is_kickable(f, k) and p.int_i[0] <= 0:
        tx = p.int_f[0]
        ty = p.int_f[1]
        n, best = action_chain_holder_update(f, k, courses, True, tx, ty, speed_of(f.ball),
                                             p.int_i[0], p.int_i[1])
        graph[0] = 1
        graph[1] = n
        graph[2] = best
        if best < 0 or not (courses[best, D_TX] == tx and courses[best, D_TY] == ty):
            return False
    if intention_normal_dribble_check_opponent(f, k):
        return False
    if p.int_i[0] > 0:
        if not intention_normal_dribble_do_turn(f, k):
            intention_normal_dribble_clear(f, k)
            return False
    elif p.int_i[1] > 0:
        if not intention_normal_dribble_do_dash(f, k):
            intention_normal_dribble_clear(f, k)
            return False
    else:
        intention_normal_dribble_clear(f, k)
        return False
    p.int_i[2] = f.game.time
    # the intention's view: synch for its last step, else normal; its neck: Neck_TurnToBallOrScan(0)
    p.view_act = VA_SYNCH if p.int_i[0] + p.int_i[1] <= 1 else VA_NORMAL
    p.neck_act = NA_BALL_OR_SCAN
    p.neck_thr = 0
    return True


@kernel
def do_intention(f, k, courses, graph):
    """PlayerAgent::doIntention: drop a finished intention, else execute it (returns its result).

    ``courses`` / ``graph``: the DRIBBLE chain search buffers (IntentionNormalDribble may
    run the search, see :func:`intention_normal_dribble_execute`).
    """
    p = f.pl[k]
    kind = p.int_kind
    if kind == INT_NORMAL_DRIBBLE:
        if intention_normal_dribble_finished(f, k):
            p.int_kind = INT_NONE
            return False
        return intention_normal_dribble_execute(f, k, courses, graph)
    if kind == INT_TURN_TO:
        if intention_turn_to_finished(f, k):
            p.int_kind = INT_NONE
            return False
        return intention_turn_to_execute(f, k)
    return False


# --------------------------------------------------------------------------- doPreprocess

@alloc_kernel
def bhv_strict_check_shoot(f, k):
    """Bhv_StrictCheckShoot::execute: kick the best shoot course (ShootGenerator, consider_shot_distance = true).

    When one kick can give more than 0.99 of the course's speed, Body_SmartKick in one
    step at that one-step speed first; otherwise (or if that fails) Body_SmartKick with the
    course's speed, threshold 0.99 of it, up to 3 steps. False without courses.
    """
    if not is_kickable(f, k):
        return False
    courses = np.empty((MAX_COURSES, N_COURSE_FIELDS))
    n = shoot_courses(f, k, True, courses)
    if n == 0:
        return False
    b = best_course(courses, n)
    tx = courses[b, C_TX]
    ty = courses[b, C_TY]
    speed = courses[b, C_SPEED]
    vx, vy = calc_max_velocity(atan2_deg(ty - f.ball.y, tx - f.ball.x), self_kick_rate(f, k),
                               f.ball.vx, f.ball.vy)
    one_step_speed = math.sqrt(vx * vx + vy * vy)
    if one_step_speed > speed * SHOOT_SPEED_THR_RATE:
        if smart_kick(f, k, tx, ty, one_step_speed, one_step_speed * SHOOT_SPEED_THR_RATE - SHOOT_ONE_STEP_EPS, 1):
            return True
    return smart_kick(f, k, tx, ty, speed, speed * SHOOT_SPEED_THR_RATE, SHOOT_MAX_STEP)


@kernel
def do_shoot(f, k):
    """Agent::doShoot: with the ball kickable, Bhv_StrictCheckShoot; on success the intention is reset."""
    if is_kickable(f, k) and bhv_strict_check_shoot(f, k):
        f.pl[k].int_kind = INT_NONE
        return True
    return False


@kernel
def do_force_kick(f, k):
    """Agent::doForceKick: kickable with a kickable opponent too: Body_KickOneStep toward the goal at ball_speed_max.

    The target is the goal centre, or (45, 0) when the self is beyond x = 36 and |y| > 10.
    True whenever the situation applies (the kick's own result is ignored, as in the source).
    """
    p = f.pl[k]
    if p.goalie or not is_kickable(f, k) or not exist_kickable_opponent(f, k):
        return False
    gx = P.PITCH_HALF_LENGTH
    if p.x > FORCE_KICK_CROSS_X and abs(p.y) > FORCE_KICK_CROSS_Y:
        gx = FORCE_KICK_CROSS_TARGET_X
    kick_one_step(f, k, gx, 0.0, P.BALL_SPEED_MAX, False)
    p.neck_act = NA_SCAN
    return True


@kernel
def do_heard_pass_receive(f, k):
    """Agent::doHeardPassReceive: act on a pass message heard THIS cycle naming the self as receiver.

    Never fires here. Force_Pass (PASS) says a PassMessage (use_communication is on in HFO's
    player.conf), but rcssserver delivers a say at once, stamped with the current cycle, while
    the teammates are deciding the same cycle; librcsc dates the heard pass to that cycle, so
    at the receiver's next decision passTime() != time() and the receive branch is skipped --
    unless the receiver's process happened to parse the message before deciding in the same
    cycle, a race between processes that we do not model. Returns False.
    """
    return False


@kernel
def do_preprocess(f, k, courses, graph):
    """Agent::doPreprocess in PlayOn under fullstate: doShoot, doIntention, doForceKick, doHeardPassReceive, first success wins."""
    if do_shoot(f, k):
        return True
    if do_intention(f, k, courses, graph):
        return True
    if do_force_kick(f, k):
        return True
    if do_heard_pass_receive(f, k):
        return True
    return False


@alloc_kernel
def do_dribble(f, k):
    """Agent::doDribble: doPreprocess, then the dribble chain (search unless the intention already did it) and Bhv_ChainAction.

    The body command left in ``f.pl[k]`` is the last one issued (see the module docstring).
    Returns preprocess success or chain success.
    """
    f.pl[k].chain_ready = True          # ActionChainHolder::update: initialized() from now on
    courses = new_dribble_buffer()
    graph = np.zeros(3, dtype=np.int64)
    pre = do_preprocess(f, k, courses, graph)
    if graph[0] == 0:
        n, best = action_chain_holder_update(f, k, courses, False, 0.0, 0.0, 0.0, 0, 0)
        graph[0] = 1
        graph[1] = n
        graph[2] = best
    ok = bhv_chain_action(f, k, courses, graph[2])
    return ok or pre
