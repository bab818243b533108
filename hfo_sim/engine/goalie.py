"""The goalie HFO runs as its defense NPC (agent2d's RoleGoalie, ``-g``) in PlayOn, as numba kernels.

The goalie acts on the MIRRORED field (:mod:`hfo_sim.engine.frame`): its own goal is
at x = -52.5, its penalty area at negative x, exactly the frame the agent2d / librcsc
sources are written in, so every coordinate below is the source's own. Units: metres,
cycles, m/cycle, degrees (librcsc AngleDeg, normalised to [-180, 180]), dash power
-100..100. ``f`` is a :data:`~hfo_sim.engine.state.Field`, ``k`` the goalie's slot.

:func:`goalie_act` chooses the goalie's body command for this cycle (through
:mod:`hfo_sim.engine.world` ``command_*`` and the librcsc body actions of
:mod:`~hfo_sim.engine.kicking`, :mod:`~hfo_sim.engine.movement` and
:mod:`~hfo_sim.engine.intercept`): catch, clear, chase the ball or keep its position.

Ported (HFO = github.com/LARG/HFO ``src/``, librcsc = github.com/mhauskn/librcsc ``rcsc/``,
rcssserver = github.com/mhauskn/rcssserver ``src/``):

- HFO role_goalie.cpp: RoleGoalie::execute, doKick, doMove → :func:`goalie_act`,
  :func:`goalie_can_catch`; SamplePlayer::doPreprocess's tackle freeze (sample_player.cpp).
- HFO bhv_goalie_chase_ball.cpp: Bhv_GoalieChaseBall::is_ball_chase_situation,
  is_ball_shoot_moving, execute, doGoToCatchPoint → :func:`is_ball_chase_situation`,
  :func:`is_ball_shoot_moving`, :func:`goalie_chase_ball`, :func:`go_to_catch_point`.
- HFO bhv_goalie_basic_move.cpp: Bhv_GoalieBasicMove::execute, getTargetPoint,
  getBasicDashPower, doPrepareDeepCross, doStopAtMovePoint, doMoveForDangerousState,
  doCorrectX, doCorrectBodyDir, doGoToMovePoint, doGoToPointLookBall →
  :func:`goalie_basic_move`, :func:`goalie_target_point`, :func:`basic_dash_power` and
  the ``_do_*`` kernels.
- librcsc action/bhv_go_to_point_look_ball.cpp: Bhv_GoToPointLookBall::execute →
  :func:`go_to_point_look_ball`.
- HFO bhv_basic_tackle.cpp: Bhv_BasicTackle::execute and executeV14 (HFO's agents run
  client version 14: bin/teams/base/config/player.conf) → :func:`basic_tackle`;
  HFO chain_action/tackle_generator.cpp: TackleGenerator::generate, calculate, evaluate,
  predictOpponentsReachStep, predictOpponentReachStep → :func:`tackle_best_result` and
  helpers (FieldAnalyzer's estimate_min_reach_cycle and predict_player_turn_cycle are
  :mod:`~hfo_sim.engine.field_analyzer`'s).
- librcsc player/self_object.cpp SelfObject::updateBallInfo (tackle and foul
  probabilities) and updateKickableState (the foul probability only when an opponent
  can kick now) → :func:`tackle_probability`, :func:`foul_probability`.
- librcsc player/world_model.cpp getPlayerNearestTo, opponentsFromBall().front() →
  :func:`nearest_opponent_dist`, :func:`nearest_opponent_from_ball` (existKickableTeammate /
  existKickableOpponent and the ball velocity the world model zeroes when an opponent
  controls the ball are :mod:`~hfo_sim.engine.strategy`'s).
- librcsc geom (Line2D, Ray2D, Segment2D::intersection / contains, Rect2D::intersection)
  → the ``_line_*`` / ``_ray_*`` / ``_segment_*`` / ``_pitch_*`` kernels.
- The server side of the tackle command (:data:`~hfo_sim.engine.state.CMD_TACKLE`),
  rcssserver Player::tackle, is :mod:`hfo_sim.engine.server`'s.

Fullstate: every object is seen this cycle (posCount = bodyCount = 0, no ghosts), so the
world model's count checks pass and the ball-search branches never run.

Choices (where the source depends on what we do not model):

- The catch time: librcsc sets SelfObject::catchTime to the cycle *after* the catch
  command (updateAfterSenseBody sees the catch as the last body command and stores
  ``current``), so :func:`goalie_act` stores ``game.time + 1`` in ``catch_time`` when it
  catches; the next catch is tried when ``time > catch_time + catch_ban_cycle``, i.e. 7
  cycles after the last one (the server's own ban is 5).
- The world model's ball velocity (``wm.ball().vel()``) is the one librcsc decides with:
  zero when an opponent can kick the ball and the goalie cannot (every prediction of the
  goalie's behaviours uses it; the server's tackle uses the true one).

In HFO the goalie never gets to clear: the referee ends the trial as soon as the ball is
within its kickable area (1.085 m, HFORef::analyse) and the agent's kickable distance is
1.03 m. What decides is the catch (ball within 1.25 m inside the shrunk area), the
chase/position moves, and the tackle: a ball 1.25-1.53 m ahead (tackle probability >=
0.8) that cannot be caught (outside the shrunk area, or within the catch wait) with an
attacker on it, or clearly first to it, makes the goalie tackle (and freezes it for 10
cycles).
"""

from __future__ import annotations

import math

from hfo_sim.engine import params as P
from hfo_sim.engine import field_analyzer, intercept, kicking, movement
from hfo_sim.engine.geom import (DEG2RAD, angle_diff, atan2_deg, calc_length_geom_series,
                                 inertia_final_point, inertia_n_step_point, normalize_angle, polar, rotate)
from hfo_sim.engine.jit import kernel
from hfo_sim.engine.player_type import (cycles_to_reach_distance, player_inertia_final_point,
                                        player_inertia_point, safety_dash_power)
from hfo_sim.engine.rng import drand
from hfo_sim.engine.state import CMD_NONE, CMD_TACKLE, NA_POINT
from hfo_sim.engine.strategy import wm_ball_inertia_point, wm_ball_velocity
from hfo_sim.engine.world import (ball_angle_from, ball_dist_from, command_catch, command_dash, command_turn,
                                  exist_kickable_opponent, exist_kickable_teammate, is_kickable, is_opponent, is_tackling)

# --------------------------------------------------------------------------- constants

#: librcsc Line2D::ERROR_VALUE / Vector2D::INVALIDATED: coordinates of "no point"
ERROR_VALUE = 1.7976931348623157e308
_LINE_EPS = 1.0e-10                  # Line2D::EPSILON
_SEGMENT_CALC_ERROR = 1.0e-9         # Segment2D::CALC_ERROR

# ServerParam derived values (the goalie's own frame)
_OUR_GOAL_X = -P.PITCH_HALF_LENGTH                           # ourTeamGoalLineX
_OUR_PENALTY_X = -P.PITCH_HALF_LENGTH + P.PENALTY_AREA_LENGTH  # ourPenaltyAreaLineX = -36
_THEIR_GOAL_X = P.PITCH_HALF_LENGTH

# RoleGoalie::execute: the catch is tried in the penalty area shrunk by 1 m on the three
# field sides, for a ball nearer than catchable_area - 0.05
_CATCH_RECT_LEFT = -P.PITCH_HALF_LENGTH
_CATCH_RECT_RIGHT = _CATCH_RECT_LEFT + (P.PENALTY_AREA_LENGTH - 1.0)          # -37.0
_CATCH_RECT_TOP = -P.PENALTY_AREA_HALF_WIDTH + 1.0                           # -19.16
_CATCH_RECT_BOTTOM = _CATCH_RECT_TOP + (2.0 * P.PENALTY_AREA_HALF_WIDTH - 2.0)  # 19.16
CATCH_DIST_BUFFER = 0.05

# Bhv_BasicTackle( 0.8, 90.0 ) as both goalie behaviours construct it
GOALIE_TACKLE_MIN_PROB = 0.8
GOALIE_TACKLE_BODY_THR = 90.0        # only used by the pre-v12 tackle, kept for the record

# librcsc WorldModel::updatePlayerStateCache: the opponent kickable check's error margins
_OPP_KICKABLE_BALL_ERROR_MAX = 0.25
_OPP_KICKABLE_BALL_ERROR_RATE = 0.02
_OPP_KICKABLE_DIST_ERROR_RATE = 0.02
# Bhv_GoalieChaseBall::is_ball_chase_situation: getOpponentNearestTo's default result
_NO_OPPONENT_DIST = 10000.0
# Bhv_GoalieBasicMove::doCorrectBodyDir: distance of the ball to an absent nearest opponent
_NO_OPPONENT_BALL_DIST = 100.0

# Bhv_GoalieBasicMove::getTargetPoint
_BASE_MOVE_X = -49.8
_DANGER_MOVE_X = -51.5
_LINE_X_BACK = 7.0                   # the base point is 7 m behind the goal line
_BALL_PRED_CYCLE = 5
_LINE_Y_BUF = 0.5

# TackleGenerator
_TACKLE_ANGLE_DIVS = 40
_TACKLE_FIRST_MIN_STEP = 50
_TACKLE_NO_REACH = 1000

# Bhv_GoToPointLookBall: the ball must stay within the view cone (max_neck_angle - 5)
_LOOK_BALL_ANGLE_THR = P.MAX_NECK_ANGLE - 5.0
_LOOK_BALL_BACK_DIR_MARGIN_MIN = 6.0
_GOALIE_BACK_POWER_RATE = 0.7        # Bhv_GoalieBasicMove::doGoToPointLookBall's default (unused by a goalie)
# Bhv_NeckBodyToBall's default angle buffer (rcsc/action/bhv_neck_body_to_ball.h)
_NECK_BODY_ANGLE_BUF = 5.0


# --------------------------------------------------------------------------- librcsc geometry

@kernel
def _line_from_points(x1, y1, x2, y2):
    """Line2D(p1, p2): the coefficients (a, b, c) of a x + b y + c = 0."""
    a = -(y2 - y1)
    b = x2 - x1
    return a, b, -a * x1 - b * y1


@kernel
def _line_from_dir(x, y, deg):
    """Line2D(origin, direction)."""
    a = -math.sin(deg * DEG2RAD)
    b = math.cos(deg * DEG2RAD)
    return a, b, -a * x - b * y


@kernel
def _line_intersection(a1, b1, c1, a2, b2, c2):
    """Line2D::intersection: (valid, x, y); parallel lines give no point."""
    tmp = a1 * b2 - b1 * a2
    if abs(tmp) < _LINE_EPS:
        return False, ERROR_VALUE, ERROR_VALUE
    return True, (b1 * c2 - b2 * c1) / tmp, (a2 * c1 - a1 * c2) / tmp


@kernel
def _line_dist(a, b, c, x, y):
    """Line2D::dist: distance from (x, y) to the line."""
    return abs((a * x + b * y + c) / math.sqrt(a * a + b * b))


@kernel
def _line_get_y(a, b, c, x):
    """Line2D::getY: the line's y at x (ERROR_VALUE for a vertical line)."""
    if abs(b) < _LINE_EPS:
        return ERROR_VALUE
    return -(a * x + c) / b


@kernel
def _ray_in_right_dir(ox, oy, direction, px, py, thr):
    """Ray2D::inRightDir: the point lies ahead of the ray within ``thr`` degrees."""
    return angle_diff(atan2_deg(py - oy, px - ox), direction) < thr


@kernel
def _ray_line_intersection(ox, oy, direction, a, b, c):
    """Ray2D::intersection(Line2D): (valid, x, y), the point must be ahead within 10 degrees."""
    ra, rb, rc = _line_from_dir(ox, oy, direction)
    ok, x, y = _line_intersection(ra, rb, rc, a, b, c)
    if not ok or not _ray_in_right_dir(ox, oy, direction, x, y, 10.0):
        return False, ERROR_VALUE, ERROR_VALUE
    return True, x, y


@kernel
def _segment_contains(ox, oy, tx, ty, px, py):
    """Segment2D::contains: the point lies in the segment's bounding box (with CALC_ERROR)."""
    return ((px - ox) * (px - tx) <= _SEGMENT_CALC_ERROR
            and (py - oy) * (py - ty) <= _SEGMENT_CALC_ERROR)


@kernel
def _segment_line_intersection(ox, oy, tx, ty, a, b, c):
    """Segment2D::intersection(Line2D): (valid, x, y)."""
    sa, sb, sc = _line_from_points(ox, oy, tx, ty)
    ok, x, y = _line_intersection(sa, sb, sc, a, b, c)
    if not ok or not _segment_contains(ox, oy, tx, ty, x, y):
        return False, ERROR_VALUE, ERROR_VALUE
    return True, x, y


@kernel
def _pitch_line_intersection(a, b, c):
    """Rect2D::intersection(Line2D) for the pitch (Rect2D::from_center(0, 0, 105, 68)).

    Returns (n, x1, y1, x2, y2); the edges are tried left, right, top, bottom.
    """
    left = -P.PITCH_HALF_LENGTH
    right = P.PITCH_HALF_LENGTH
    top = -P.PITCH_HALF_WIDTH
    bottom = P.PITCH_HALF_WIDTH
    n = 0
    x1 = ERROR_VALUE
    y1 = ERROR_VALUE
    x2 = ERROR_VALUE
    y2 = ERROR_VALUE
    for edge in range(4):
        if n >= 2:
            break
        if edge == 0:
            ea, eb, ec = _line_from_points(left, top, left, bottom)
        elif edge == 1:
            ea, eb, ec = _line_from_points(right, top, right, bottom)
        elif edge == 2:
            ea, eb, ec = _line_from_points(left, top, right, top)
        else:
            ea, eb, ec = _line_from_points(left, bottom, right, bottom)
        ok, x, y = _line_intersection(ea, eb, ec, a, b, c)
        if not ok:
            continue
        if edge < 2:
            inside = top <= y <= bottom
        else:
            inside = left <= x <= right
        if inside:
            if n == 0:
                x1 = x
                y1 = y
            else:
                x2 = x
                y2 = y
            n += 1
    if n == 2 and abs(x1 - x2) < 1.0e-5 and abs(y1 - y2) < 1.0e-5:
        n = 1
    return n, x1, y1, x2, y2


@kernel
def _pitch_segment_intersection(ox, oy, tx, ty):
    """Rect2D::intersection(Segment2D) for the pitch: (n, x1, y1)."""
    a, b, c = _line_from_points(ox, oy, tx, ty)
    n, x1, y1, x2, y2 = _pitch_line_intersection(a, b, c)
    if n > 1 and not _segment_contains(ox, oy, tx, ty, x2, y2):
        n -= 1
    if n > 0 and not _segment_contains(ox, oy, tx, ty, x1, y1):
        x1 = x2
        y1 = y2
        n -= 1
    return n, x1, y1


@kernel
def _pitch_ray_intersection(ox, oy, direction):
    """Rect2D::intersection(Ray2D) for the pitch (inRightDir within 1 degree): (n, x1, y1)."""
    a, b, c = _line_from_dir(ox, oy, direction)
    n, x1, y1, x2, y2 = _pitch_line_intersection(a, b, c)
    if n > 1 and not _ray_in_right_dir(ox, oy, direction, x2, y2, 1.0):
        n -= 1
    if n > 0 and not _ray_in_right_dir(ox, oy, direction, x1, y1, 1.0):
        x1 = x2
        y1 = y2
        n -= 1
    return n, x1, y1


@kernel
def _ball_vel(f, k):
    """wm.ball().vel() as the goalie's world model holds it at decision time: zero when an opponent
    can kick the ball and the goalie cannot (:func:`hfo_sim.engine.strategy.wm_ball_velocity`)."""
    return wm_ball_velocity(f, k)


@kernel
def _ball_inertia_point(f, k, n_step):
    """BallObject::inertiaPoint(n_step) in the goalie's world model."""
    return wm_ball_inertia_point(f, k, n_step)


# --------------------------------------------------------------------------- world model

@kernel
def nearest_opponent_from_ball(f, k):
    """WorldModel::opponentsFromBall().front(): (slot, distance to the ball), (-1, 0) if none."""
    bx = f.ball.x
    by = f.ball.y
    best = -1
    best_d2 = 0.0
    for j in range(f.pl.shape[0]):
        if not is_opponent(f, k, j):
            continue
        d2 = (f.pl[j].x - bx) ** 2 + (f.pl[j].y - by) ** 2
        if best < 0 or d2 < best_d2:
            best = j
            best_d2 = d2
    if best < 0:
        return -1, 0.0
    return best, math.sqrt(best_d2)


@kernel
def nearest_opponent_dist(f, k, x, y, default):
    """WorldModel::getOpponentNearestTo(point, count_thr, &dist): the distance, ``default`` if none.

    getPlayerNearestTo only considers players within 200 m (min_dist2 starts at 40000).
    """
    best_d2 = 40000.0
    found = False
    for j in range(f.pl.shape[0]):
        if not is_opponent(f, k, j):
            continue
        d2 = (f.pl[j].x - x) ** 2 + (f.pl[j].y - y) ** 2
        if d2 < best_d2:
            best_d2 = d2
            found = True
    return math.sqrt(best_d2) if found else default


@kernel
def _ball_rel_to_body(f, k):
    """(ball - self).rotatedVector(-body): the ball in the body's frame (x ahead)."""
    p = f.pl[k]
    return rotate(f.ball.x - p.x, f.ball.y - p.y, -p.body)


@kernel
def tackle_probability(f, k):
    """SelfObject::updateBallInfo: the tackle success probability, 1 - (x/2)^6 - (|y|/1.25)^6 (0 behind)."""
    rx, ry = _ball_rel_to_body(f, k)
    tackle_dist = P.TACKLE_DIST if rx > 0.0 else P.TACKLE_BACK_DIST
    if tackle_dist <= 1.0e-5:
        return 0.0
    fail = (abs(rx) / tackle_dist) ** P.TACKLE_EXPONENT + (abs(ry) / P.TACKLE_WIDTH) ** P.TACKLE_EXPONENT
    return 1.0 - fail if fail < 1.0 else 0.0


@kernel
def foul_probability(f, k, opp_min):
    """SelfObject::updateBallInfo's foul probability (exponent 10), zeroed by updateKickableState
    unless an opponent can kick the ball now (``opp_min`` = opponentReachCycle() == 0)."""
    if opp_min > 0:
        return 0.0
    rx, ry = _ball_rel_to_body(f, k)
    tackle_dist = P.TACKLE_DIST if rx > 0.0 else P.TACKLE_BACK_DIST
    if tackle_dist <= 1.0e-5:
        return 0.0
    fail = (abs(rx) / tackle_dist) ** P.FOUL_EXPONENT + (abs(ry) / P.TACKLE_WIDTH) ** P.FOUL_EXPONENT
    return 1.0 - fail if fail < 1.0 else 0.0


# --------------------------------------------------------------------------- L1 actions (one place each)

@kernel
def _go_to_point(f, k, tx, ty, dist_thr, dash_power):
    """Body_GoToPoint(point, dist_thr, max_dash_power) with librcsc's defaults
    (dash_speed -1, cycle 100, save_recovery true, dir_thr 15)."""
    return movement.go_to_point(f, k, tx, ty, dist_thr, dash_power, -1.0, 100, True, 15.0)


@kernel
def _turn_to_angle(f, k, angle):
    """Body_TurnToAngle(angle)."""
    return movement.turn_to_angle(f, k, angle)


@kernel
def _stop_dash(f, k, save_recovery):
    """Body_StopDash(save_recovery)."""
    return movement.stop_dash(f, k, save_recovery)


@kernel
def _body_intercept(f, k, save_recovery):
    """Body_Intercept(save_recovery) without a face point."""
    return intercept.body_intercept(f, k, save_recovery, ERROR_VALUE, ERROR_VALUE)


# --------------------------------------------------------------------------- Bhv_GoToPointLookBall

@kernel
def go_to_point_look_ball(f, k, tx, ty, dist_thr, dash_power, back_power_rate):
    """Bhv_GoToPointLookBall::execute (librcsc rcsc/action/bhv_go_to_point_look_ball.cpp).

    Already there (inertia final point within ``dist_thr``): turn 0 (fullstate: the ball
    is seen, so not Bhv_BodyNeckToBall). If the target and the ball are within 85
    degrees of each other seen from the next position: Body_GoToPoint, else
    Bhv_NeckBodyToBall (and False). Otherwise back up to the target: turn the back
    toward it (margin max(6, atan(buf / dist)), buf = catchable area for a goalie,
    kickable area otherwise), then back-dash with the safety power of -dash_power (a
    goalie) or -dash_power * back_power_rate.
    """
    p = f.pl[k]
    fx, fy = player_inertia_final_point(p.x, p.y, p.vx, p.vy)
    if (fx - tx) ** 2 + (fy - ty) ** 2 < dist_thr * dist_thr:
        command_turn(f, k, 0.0)
        return True
    mnx = p.x + p.vx
    mny = p.y + p.vy
    bvx, bvy = _ball_vel(f, k)
    bnx = f.ball.x + bvx
    bny = f.ball.y + bvy
    diff = angle_diff(atan2_deg(ty - mny, tx - mnx), atan2_deg(bny - mny, bnx - mnx))
    if diff < _LOOK_BALL_ANGLE_THR:
        if _go_to_point(f, k, tx, ty, dist_thr, dash_power):
            return True
        movement.neck_body_to_ball(f, k, _NECK_BODY_ANGLE_BUF)      # Bhv_NeckBodyToBall() = (5.0)
        return False
    target_reverse = atan2_deg(mny - ty, mnx - tx)
    dir_diff_abs = angle_diff(target_reverse, p.body)
    buf = P.CATCHABLE_AREA if p.goalie else P.KICKABLE_AREA
    dist = math.sqrt((tx - mnx) ** 2 + (ty - mny) ** 2)
    dir_margin = max(_LOOK_BALL_BACK_DIR_MARGIN_MIN, abs(atan2_deg(buf, dist)))
    if dir_diff_abs > dir_margin:
        _turn_to_angle(f, k, target_reverse)
    else:
        power = -dash_power if p.goalie else -dash_power * back_power_rate
        command_dash(f, k, safety_dash_power(p.stamina, p.capacity, power), 0.0)
    return True


# --------------------------------------------------------------------------- the tackle

@kernel
def _predict_opponent_reach_step(o, bx, by, bvx, bvy, move_angle, max_cycle):
    """TackleGenerator::predictOpponentReachStep: the first cycle < max_cycle the opponent
    (record ``o``) can reach the deflected ball, 1000 if none or the ball leaves the pitch first."""
    speed = math.sqrt(o.vx * o.vx + o.vy * o.vy)
    min_cycle = field_analyzer.estimate_min_reach_cycle(o.x, o.y, P.REAL_SPEED_MAX, bx, by, move_angle)
    if min_cycle < 0:
        min_cycle = 10
    for cycle in range(min_cycle, max_cycle):
        ball_x, ball_y = inertia_n_step_point(bx, by, bvx, bvy, cycle, P.BALL_DECAY)
        if abs(ball_x) > P.PITCH_HALF_LENGTH or abs(ball_y) > P.PITCH_HALF_WIDTH:
            return _TACKLE_NO_REACH
        ix, iy = player_inertia_point(o.x, o.y, o.vx, o.vy, cycle)
        target_dist = math.sqrt((ball_x - ix) ** 2 + (ball_y - iy) ** 2)
        if target_dist - P.KICKABLE_AREA < 0.001:
            return cycle
        dash_dist = target_dist
        if cycle > 1:
            dash_dist -= P.KICKABLE_AREA
            dash_dist -= 0.5                 # the source's "special bonus"
        if dash_dist > P.REAL_SPEED_MAX * cycle:
            continue
        n_dash = cycles_to_reach_distance(dash_dist)
        if n_dash > cycle:
            continue
        n_turn = field_analyzer.predict_player_turn_cycle(o.body, speed, target_dist,
                                                          atan2_deg(ball_y - iy, ball_x - ix), P.KICKABLE_AREA, True)
        n_step = n_dash if n_turn == 0 else n_turn + n_dash + 1
        if is_tackling(o):
            n_step += 5
        # n_step -= min(3, posCount()) : posCount is 0 under fullstate
        if n_step <= cycle:
            return cycle
    return _TACKLE_NO_REACH


@kernel
def _predict_opponents_reach_step(f, k, bx, by, bvx, bvy, move_angle):
    """TackleGenerator::predictOpponentsReachStep: the earliest step any opponent reaches the ball
    (1000 if none beats the bound: 50, or the step the ball leaves the pitch)."""
    first_min_step = _TACKLE_FIRST_MIN_STEP
    ex, ey = inertia_final_point(bx, by, bvx, bvy, P.BALL_DECAY)
    if abs(ex) > P.PITCH_HALF_LENGTH or abs(ey) > P.PITCH_HALF_WIDTH:
        n, sx, sy = _pitch_ray_intersection(bx, by, move_angle)
        if n == 1:
            # ServerParam::ballMoveStep: (int)(ceil(length) + 1e-10), truncating toward zero
            length = calc_length_geom_series(math.sqrt(bvx * bvx + bvy * bvy),
                                             math.sqrt((sx - bx) ** 2 + (sy - by) ** 2), P.BALL_DECAY)
            first_min_step = int(math.ceil(length) + 1.0e-10)
    min_step = first_min_step
    for j in range(f.pl.shape[0]):
        if not is_opponent(f, k, j):
            continue
        step = _predict_opponent_reach_step(f.pl[j], bx, by, bvx, bvy, move_angle, min_step)
        if step < min_step:
            min_step = step
    return _TACKLE_NO_REACH if min_step == first_min_step else min_step


@kernel
def _tackle_evaluate(f, k, bvx, bvy):
    """TackleGenerator::evaluate: the score of a tackle that gives the ball the velocity (bvx, bvy)."""
    bx = f.ball.x
    by = f.ball.y
    ball_speed = math.sqrt(bvx * bvx + bvy * bvy)
    move_angle = atan2_deg(bvy, bvx)
    ex, ey = inertia_final_point(bx, by, bvx, bvy, P.BALL_DECAY)
    # moving to their goal
    if ex > P.PITCH_HALF_LENGTH and (bx - _THEIR_GOAL_X) ** 2 + by * by < 20.0 ** 2:
        a, b, c = _line_from_points(P.PITCH_HALF_LENGTH, 10.0, P.PITCH_HALF_LENGTH, -10.0)
        ok, ix, iy = _segment_line_intersection(bx, by, ex, ey, a, b, c)
        if ok and abs(iy) < P.GOAL_HALF_WIDTH:
            speed_rate = 1.0 - math.exp(-ball_speed ** 2 / (2.0 * (P.BALL_SPEED_MAX * 0.5) ** 2))
            y_rate = math.exp(-abs(iy) ** 2 / (2.0 * (2.0 * P.GOAL_HALF_WIDTH) ** 2))
            return 1000000.0 * speed_rate * y_rate
    # moving to our goal
    if ex < -P.PITCH_HALF_LENGTH:
        a, b, c = _line_from_points(-P.PITCH_HALF_LENGTH, 10.0, -P.PITCH_HALF_LENGTH, -10.0)
        ok, ix, iy = _segment_line_intersection(bx, by, ex, ey, a, b, c)
        if ok and abs(iy) < P.GOAL_HALF_WIDTH + 1.0:
            y_penalty = -10000.0 * math.exp(-(abs(iy) - P.GOAL_HALF_WIDTH) ** 2
                                            / (2.0 * P.GOAL_HALF_WIDTH ** 2))
            speed_bonus = 10000.0 * math.exp(-ball_speed ** 2 / (2.0 * (P.BALL_SPEED_MAX * 0.5) ** 2))
            return y_penalty + speed_bonus
    # normal evaluation
    opponent_reach_step = _predict_opponents_reach_step(f, k, bx, by, bvx, bvy, move_angle)
    fx, fy = inertia_n_step_point(bx, by, bvx, bvy, opponent_reach_step, P.BALL_DECAY)
    n, sx, sy = _pitch_segment_intersection(bx, by, fx, fy)
    if n > 0:
        fx = sx
        fy = sy
    our_goal_angle = atan2_deg(0.0 - by, _OUR_GOAL_X - bx)
    goal_diff = angle_diff(our_goal_angle, move_angle)
    our_goal_angle_rate = 1.0 - math.exp(-goal_diff ** 2 / (2.0 * 40.0 ** 2))
    if abs(fy) > P.PITCH_HALF_WIDTH - 0.1:
        y_rate = 1.0
    else:
        y_rate = math.exp(-(abs(fy) - P.PITCH_HALF_WIDTH) ** 2 / (2.0 * (P.PITCH_HALF_WIDTH * 0.7) ** 2))
    opp_rate = 1.0 - math.exp(-float(opponent_reach_step) ** 2 / (2.0 * 30.0 ** 2))
    return 10000.0 * our_goal_angle_rate * y_rate * opp_rate


@kernel
def tackle_best_result(f, k, opp_min):
    """TackleGenerator::generate / calculate (HFO chain_action/tackle_generator.cpp): the best tackle.

    Returns (tackle_angle, ball_vx, ball_vy, score): the global tackle direction and the
    ball velocity it gives. 40 directions body + (-180 + 9 i); the push is
    tackle_power_rate * 100 * (1 - |dir|/180) * (1 - 0.5 |ball angle from body| / 180)
    along body + dir, added to the ball's velocity, capped at ball_speed_max; the first
    highest score wins. With a kickable ball or no chance to tackle (``opp_min``: the
    opponent reach cycle, for the foul probability) the generator stays cleared:
    (0, 0, 0, -DBL_MAX).

    Quirk kept: the source defines ``ASUUME_OPPONENT_KICK`` but tests
    ``ASSUME_OPPONENT_KICK``, so the assumed opponent shot is never added.
    """
    p = f.pl[k]
    if is_kickable(f, k):
        return 0.0, 0.0, 0.0, -ERROR_VALUE
    if tackle_probability(f, k) < 0.001 and foul_probability(f, k, opp_min) < 0.001:
        return 0.0, 0.0, 0.0, -ERROR_VALUE
    angle_step = abs(P.MAX_MOMENT - P.MIN_MOMENT) / _TACKLE_ANGLE_DIVS
    ball_rel_angle = normalize_angle(ball_angle_from(f, k) - p.body)
    tackle_rate = P.TACKLE_POWER_RATE * (1.0 - 0.5 * abs(ball_rel_angle) / 180.0)
    best_angle = 0.0
    best_vx = 0.0
    best_vy = 0.0
    best_score = -ERROR_VALUE
    bvx, bvy = _ball_vel(f, k)
    for i in range(_TACKLE_ANGLE_DIVS):
        d = normalize_angle(P.MIN_MOMENT + angle_step * i)
        eff_power = (P.MAX_BACK_TACKLE_POWER
                     + (P.MAX_TACKLE_POWER - P.MAX_BACK_TACKLE_POWER) * (1.0 - abs(d) / 180.0))
        eff_power *= tackle_rate
        angle = normalize_angle(p.body + d)
        ax, ay = polar(eff_power, angle)
        vx = bvx + ax
        vy = bvy + ay
        speed = math.sqrt(vx * vx + vy * vy)
        if speed > P.BALL_SPEED_MAX:
            vx *= P.BALL_SPEED_MAX / speed
            vy *= P.BALL_SPEED_MAX / speed
        score = _tackle_evaluate(f, k, vx, vy)
        if score > best_score:
            best_score = score
            best_angle = angle
            best_vx = vx
            best_vy = vy
    return best_angle, best_vx, best_vy, best_score


@kernel
def command_tackle(f, k, rel_dir, foul):
    """PlayerAgent::doTackle(power_or_dir, foul) (ActionEffector::setTackle, version >= 12: the
    direction relative to the body, normalised)."""
    p = f.pl[k]
    p.cmd = CMD_TACKLE
    p.cmd_a = normalize_angle(rel_dir)
    p.cmd_b = 1.0 if foul else 0.0


@kernel
def basic_tackle(f, k, min_prob, self_min, mate_min, opp_min, kick_opp):
    """Bhv_BasicTackle(min_prob, body_thr)::execute + executeV14 (HFO src/bhv_basic_tackle.cpp).

    The probability is the tackle probability, or the foul probability (foul on) when
    the ball is outside our penalty area (+0.5 m), no card (HFO gives none) and it is
    higher. Below ``min_prob``: no tackle. A tackle is wanted when an opponent can kick
    the ball, the ball would go into our goal (our reach point behind the goal line and
    the ball's ray meets the goal line within goal_half_width + 1), an opponent gets
    there clearly sooner (3 cycles before us and our teammates), or (an attacking
    chance) we are 5+ cycles away, the ball within 10 m of their goal and we face it.
    Then the best tackle of :func:`tackle_best_result` is commanded. Returns whether a
    tackle was commanded.
    """
    p = f.pl[k]
    b = f.ball
    use_foul = False
    prob = tackle_probability(f, k)
    foul_prob = foul_probability(f, k, opp_min)
    if ((b.x > _OUR_PENALTY_X + 0.5 or abs(b.y) > P.PENALTY_AREA_HALF_WIDTH + 0.5)
            and prob < foul_prob):
        prob = foul_prob
        use_foul = True
    if prob < min_prob:
        return False
    rx, ry = _ball_inertia_point(f, k, self_min)
    ball_will_be_in_our_goal = False
    if rx < -P.PITCH_HALF_LENGTH:
        bvx, bvy = _ball_vel(f, k)
        a, bb, c = _line_from_points(-P.PITCH_HALF_LENGTH, 10.0, -P.PITCH_HALF_LENGTH, -10.0)
        ok, ix, iy = _ray_line_intersection(b.x, b.y, atan2_deg(bvy, bvx), a, bb, c)
        if ok and abs(iy) < P.GOAL_HALF_WIDTH + 1.0:
            ball_will_be_in_our_goal = True
    if not (kick_opp
            or ball_will_be_in_our_goal
            or (opp_min < self_min - 3 and opp_min < mate_min - 3)
            or (self_min >= 5
                and (b.x - _THEIR_GOAL_X) ** 2 + b.y * b.y < 10.0 ** 2
                and angle_diff(atan2_deg(0.0 - p.y, _THEIR_GOAL_X - p.x), p.body) < 45.0)):
        return False
    angle, bvx, bvy, _ = tackle_best_result(f, k, opp_min)
    command_tackle(f, k, normalize_angle(angle - p.body), use_foul)
    p.neck_act = NA_POINT               # executeV14: Neck_TurnToPoint(ball + the tackle's ball velocity)
    p.neck_px = b.x + bvx
    p.neck_py = b.y + bvy
    return True


# --------------------------------------------------------------------------- Bhv_GoalieChaseBall

@kernel
def is_ball_shoot_moving(f, k, kick_mate, kick_opp):
    """Bhv_GoalieChaseBall::is_ball_shoot_moving: a free ball heading for our goal (or lying just in front).

    False if the ball is more than 30 m away, beyond x = -34.5 or someone can kick it.
    A nearly still ball (|vx| < 0.1) counts only within x < -46, |y| < goal_half_width + 2.
    Otherwise the ball's line must meet the goal line within goal_half_width + 2 (and
    not be nearly vertical), the ball lie at x < -40, |y| < 15, move faster than 0.5 and
    stop behind x = -50.5.
    """
    b = f.ball
    if ball_dist_from(f, k) > 30.0:
        return False
    if b.x > -34.5:
        return False
    if kick_opp:
        return False
    elif kick_mate:
        return False
    bvx, bvy = _ball_vel(f, k)
    if abs(bvx) < 0.1:
        if b.x < -46.0 and abs(b.y) < P.GOAL_HALF_WIDTH + 2.0:
            return True
        return False
    la, lb, lc = _line_from_dir(b.x, b.y, atan2_deg(bvy, bvx))
    intersection_y = _line_get_y(la, lb, lc, -P.PITCH_HALF_LENGTH)
    if abs(lb) > 0.1 and abs(intersection_y) < P.GOAL_HALF_WIDTH + 2.0:
        if b.x < -40.0 and abs(b.y) < 15.0:
            ex, ey = inertia_final_point(b.x, b.y, bvx, bvy, P.BALL_DECAY)
            if math.sqrt(bvx * bvx + bvy * bvy) > 0.5 and ex < -P.PITCH_HALF_LENGTH + 2.0:
                return True
    return False


@kernel
def is_ball_chase_situation(f, k, self_min, opp_min, kick_mate, kick_opp):
    """Bhv_GoalieChaseBall::is_ball_chase_situation (HFO src/bhv_goalie_chase_ball.cpp), PlayOn.

    ``self_min`` / ``opp_min``: the intercept table's self / opponent reach cycles;
    ``kick_mate`` / ``kick_opp``: existKickableTeammate / existKickableOpponent.

    1. Ball next position in the danger area (x < -44.5, |y| < goal_half_width + 3): not
       when a teammate can kick it (no back pass); chase if the ball is within 3 m and
       we reach it within 3 cycles; not if an opponent gets it more than 3 cycles before
       us and within 6; otherwise chase.
    2. A shot on our goal (:func:`is_ball_shoot_moving`) that we reach first: chase.
    3. Our intercept point outside the penalty area shrunk by pen_thr = 1 + 0.1 * ball
       distance: no chase.
    4. A teammate can kick and no opponent can: no. An opponent reaches it 2+ cycles
       before us: no. An opponent stands more than 2 m nearer our intercept point than
       we are: no. Otherwise chase.
    """
    b = f.ball
    p = f.pl[k]
    bvx, bvy = _ball_vel(f, k)
    bnx = b.x + bvx
    bny = b.y + bvy
    if bnx < -P.PITCH_HALF_LENGTH + 8.0 and abs(bny) < P.GOAL_HALF_WIDTH + 3.0:
        if kick_mate:
            return False
        elif ball_dist_from(f, k) < 3.0 and self_min <= 3:
            return True
        elif self_min > opp_min + 3 and opp_min < 7:
            return False
        else:
            return True
    if is_ball_shoot_moving(f, k, kick_mate, kick_opp) and self_min < opp_min:
        return True
    ix, iy = _ball_inertia_point(f, k, self_min)
    pen_thr = ball_dist_from(f, k) * 0.1 + 1.0
    if pen_thr < 1.0:
        pen_thr = 1.0
    if abs(iy) > P.PENALTY_AREA_HALF_WIDTH - pen_thr or ix > _OUR_PENALTY_X - pen_thr:
        return False
    if kick_mate and not kick_opp:
        return False
    if opp_min <= self_min - 2:
        return False
    my_dist_to_catch = math.sqrt((p.x - ix) ** 2 + (p.y - iy) ** 2)
    opp_min_dist = nearest_opponent_dist(f, k, ix, iy, _NO_OPPONENT_DIST)
    if opp_min_dist < my_dist_to_catch - 2.0:
        return False
    return True


@kernel
def go_to_catch_point(f, k, tx, ty):
    """Bhv_GoalieChaseBall::doGoToCatchPoint: dash straight at the point (forward or back) or turn to it.

    angle_buf = atan(0.9 * catchable_area / distance). Within it ahead: dash with
    min(stamina + extra_stamina, 100) (the agent's own type: extra_stamina 0); within it
    behind: back-dash at min_dash_power (or what stamina allows); otherwise turn the front
    (|angle| < 90) or the back to it.
    """
    p = f.pl[k]
    rx, ry = rotate(tx - p.x, ty - p.y, -p.body)
    rel_angle = atan2_deg(ry, rx)
    angle_buf = abs(atan2_deg(P.CATCHABLE_AREA * 0.9, math.sqrt(rx * rx + ry * ry)))
    if abs(rel_angle) < angle_buf:
        command_dash(f, k, min(p.stamina + P.AGENT_EXTRA_STAMINA, P.MAX_DASH_POWER), 0.0)
    elif abs(rel_angle) > 180.0 - angle_buf:
        dash_power = P.MIN_DASH_POWER
        required = P.MIN_DASH_POWER * -2.0 if P.MIN_DASH_POWER < 0.0 else P.MIN_DASH_POWER
        if p.stamina + P.AGENT_EXTRA_STAMINA < required:
            dash_power = p.stamina + P.AGENT_EXTRA_STAMINA
            if P.MIN_DASH_POWER < 0.0:
                dash_power *= -0.5
                if dash_power < P.MIN_DASH_POWER:
                    dash_power = P.MIN_DASH_POWER
        command_dash(f, k, dash_power, 0.0)
    elif abs(rel_angle) < 90.0:
        command_turn(f, k, rel_angle)
    else:
        command_turn(f, k, normalize_angle(rel_angle - 180.0))


@kernel
def goalie_chase_ball(f, k, self_min, mate_min, opp_min, kick_mate, kick_opp):
    """Bhv_GoalieChaseBall::execute (HFO src/bhv_goalie_chase_ball.cpp).

    Tackle first (Bhv_BasicTackle(0.8, 90)). If our intercept point lies inside the
    penalty area (x in (-53.5, -36 - pen_thr), |y| < 20.16 - pen_thr): Body_Intercept,
    saving recovery when the ball's line passes within the catchable area of us.
    Otherwise, with the ball line crossing our x at I: if there is no I, the ball line
    passes within 0.8 * catchable area, or |I.y| > goal_half_width + 3, and no opponent
    can kick: Body_Intercept(false) when we reach the ball within 2 cycles of the
    opponents at a point inside the area, else go straight at the ball. If I is out of
    range (|x| > 52.5 + catchable, x > -36 - catchable, |y| > 20.16 - catchable):
    Body_Intercept(false), else the basic move. If our inertia final point is within
    max(0.5, 0.2 + 0.1 * ball distance) of I: Body_StopDash(false). Otherwise slide to I
    (y halved, or 0 on the other side of the ball, when the ball is beyond x = -35).
    Returns True (the basic move's result in that branch).
    """
    if basic_tackle(f, k, GOALIE_TACKLE_MIN_PROB, self_min, mate_min, opp_min, kick_opp):
        return True
    p = f.pl[k]
    b = f.ball
    ix, iy = _ball_inertia_point(f, k, self_min)
    ball_dist = ball_dist_from(f, k)
    pen_thr = ball_dist * 0.1 + 1.0
    if pen_thr < 1.0:
        pen_thr = 1.0
    bvx, bvy = _ball_vel(f, k)
    la, lb, lc = _line_from_dir(b.x, b.y, atan2_deg(bvy, bvx))
    da, db, dc = _line_from_points(p.x, -10.0, p.x, 10.0)
    if (ix > -P.PITCH_HALF_LENGTH - 1.0 and ix < _OUR_PENALTY_X - pen_thr
            and abs(iy) < P.PENALTY_AREA_HALF_WIDTH - pen_thr):
        save_recovery = _line_dist(la, lb, lc, p.x, p.y) < P.CATCHABLE_AREA
        _body_intercept(f, k, save_recovery)
        return True
    ok, sx, sy = _line_intersection(la, lb, lc, da, db, dc)
    if (not ok or _line_dist(la, lb, lc, p.x, p.y) < P.CATCHABLE_AREA * 0.8
            or abs(sy) > P.GOAL_HALF_WIDTH + 3.0):
        if not kick_opp:
            if (self_min <= opp_min + 2
                    and ix > -P.PITCH_HALF_LENGTH - 2.0
                    and ix < _OUR_PENALTY_X - pen_thr
                    and abs(iy) < P.PENALTY_AREA_HALF_WIDTH - pen_thr):
                if _body_intercept(f, k, False):
                    return True
            go_to_catch_point(f, k, b.x, b.y)
            return True
    # an invalid intersection (kept as ERROR_VALUE) is "over range" here, as in the source
    if (abs(sx) > P.PITCH_HALF_LENGTH + P.CATCHABLE_AREA
            or sx > _OUR_PENALTY_X - P.CATCHABLE_AREA
            or abs(sy) > P.PENALTY_AREA_HALF_WIDTH - P.CATCHABLE_AREA):
        if _body_intercept(f, k, False):
            return True
        return goalie_basic_move(f, k, self_min, mate_min, opp_min, kick_mate, kick_opp)
    fx, fy = player_inertia_final_point(p.x, p.y, p.vx, p.vy)
    dist_thr = 0.2 + ball_dist * 0.1
    if dist_thr < 0.5:
        dist_thr = 0.5
    if math.sqrt((fx - sx) ** 2 + (fy - sy) ** 2) < dist_thr:
        _stop_dash(f, k, False)
        return True
    if b.x > -35.0:
        if b.y * sy < 0.0:
            sy = 0.0
        else:
            sy *= 0.5
    go_to_catch_point(f, k, sx, sy)
    return True


# --------------------------------------------------------------------------- Bhv_GoalieBasicMove

@kernel
def goalie_target_point(f, k, mate_min, opp_min, kick_mate, kick_opp):
    """Bhv_GoalieBasicMove::getTargetPoint (HFO src/bhv_goalie_basic_move.cpp): where the goalie stands.

    The base position is the ball when the first player reaches it (now if someone can
    kick it). A ball wide (|y| > goal_half_width + 3) at a sharp angle to the near post
    (direction to the post in (-140, -90) / (90, 140) degrees): the post, at x = -51.5.
    A ball near the goal line (x < -44.5, |y| > goal_half_width + 2): next to the post at
    x = -49.8. Otherwise on the line from the ball (its position ``min(5, opp_min)``
    cycles on from the base, or the base if an opponent can kick) to the base point
    (-59.5, 0), at x = -49.8, |y| <= goal_half_width - 0.5.

    Quirk kept: the ball is carried on from the base position with its *current* velocity.
    """
    ball_reach_step = 0
    if not kick_mate and not kick_opp:
        ball_reach_step = min(mate_min, opp_min)
    bx, by = _ball_inertia_point(f, k, ball_reach_step)
    if by > P.GOAL_HALF_WIDTH + 3.0:
        angle_to_pole = atan2_deg(P.GOAL_HALF_WIDTH - by, -P.PITCH_HALF_LENGTH - bx)
        if -140.0 < angle_to_pole < -90.0:
            return _DANGER_MOVE_X, P.GOAL_HALF_WIDTH + 0.001
    elif by < -P.GOAL_HALF_WIDTH - 3.0:
        angle_to_pole = atan2_deg(-P.GOAL_HALF_WIDTH - by, -P.PITCH_HALF_LENGTH - bx)
        if 90.0 < angle_to_pole < 140.0:
            return _DANGER_MOVE_X, -P.GOAL_HALF_WIDTH - 0.001
    if bx < -P.PITCH_HALF_LENGTH + 8.0 and abs(by) > P.GOAL_HALF_WIDTH + 2.0:
        ty = P.GOAL_HALF_WIDTH - 0.1
        if by < 0.0:
            ty *= -1.0
        return _BASE_MOVE_X, ty
    base_x = -P.PITCH_HALF_LENGTH - _LINE_X_BACK
    base_y = 0.0
    if kick_opp:
        px = bx
        py = by
    else:
        ball_pred_cycle = _BALL_PRED_CYCLE
        if opp_min < ball_pred_cycle:
            ball_pred_cycle = opp_min
        bvx, bvy = _ball_vel(f, k)
        px, py = inertia_n_step_point(bx, by, bvx, bvy, ball_pred_cycle, P.BALL_DECAY)
    if px < base_x + 0.1:
        px = base_x + 0.1
    la, lb, lc = _line_from_points(px, py, base_x, base_y)
    move_y = _line_get_y(la, lb, lc, _BASE_MOVE_X)
    if move_y > P.GOAL_HALF_WIDTH - _LINE_Y_BUF:
        move_y = P.GOAL_HALF_WIDTH - _LINE_Y_BUF
    if move_y < -P.GOAL_HALF_WIDTH + _LINE_Y_BUF:
        move_y = -P.GOAL_HALF_WIDTH + _LINE_Y_BUF
    return _BASE_MOVE_X, move_y


@kernel
def basic_dash_power(f, k, mx, my, opp_min):
    """Bhv_GoalieBasicMove::getBasicDashPower: full power more than 3 m off in x, else by the ball's zone.

    Ball beyond x = -30: stamina_inc_max * recovery (half below 90% stamina). Ball between
    x = -36 and -30: that within |y| > 20; half of it when the ball moves away (vx > 1);
    full power when an opponent reaches it within 3 cycles; 0.7 of it below 70%
    stamina; else 60. Ball inside x < -36: full power for |y| < 15 or the other side, else
    stamina_inc_max * recovery.
    """
    p = f.pl[k]
    b = f.ball
    my_inc = P.STAMINA_INC_MAX * p.recovery
    if abs(p.x - mx) > 3.0:
        return P.MAX_DASH_POWER
    if b.x > -30.0:
        if p.stamina < P.STAMINA_MAX * 0.9:
            return my_inc * 0.5
        return my_inc
    elif b.x > _OUR_PENALTY_X:
        if abs(b.y) > 20.0:
            return my_inc
        bvx, _ = _ball_vel(f, k)
        if bvx > 1.0:
            return my_inc * 0.5
        if opp_min <= 3:
            return P.MAX_DASH_POWER
        if p.stamina < P.STAMINA_MAX * 0.7:
            return my_inc * 0.7
        return P.MAX_DASH_POWER * 0.6
    else:
        if abs(b.y) < 15.0 or b.y * p.y < 0.0:
            return P.MAX_DASH_POWER
        return my_inc


@kernel
def _go_to_point_look_ball_goalie(f, k, tx, ty, dist_thr, dash_power):
    """Bhv_GoalieBasicMove::doGoToPointLookBall in PlayOn: Bhv_GoToPointLookBall(target, thr, power, 0.7)."""
    go_to_point_look_ball(f, k, tx, ty, dist_thr, dash_power, _GOALIE_BACK_POWER_RATE)


@kernel
def _do_prepare_deep_cross(f, k, mx, my, opp_min):
    """Bhv_GoalieBasicMove::doPrepareDeepCross: for a target next to a post (|y| >= goal_half_width - 0.8)
    and a ball wide of the goal (60+ degrees off its axis): go there, then face 10 degrees off the goal line."""
    if abs(my) < P.GOAL_HALF_WIDTH - 0.8:
        return False
    b = f.ball
    p = f.pl[k]
    if abs(atan2_deg(b.y, b.x - _OUR_GOAL_X)) < 60.0:
        return False
    fx, fy = player_inertia_final_point(p.x, p.y, p.vx, p.vy)
    dist_thr = ball_dist_from(f, k) * 0.1
    if dist_thr < 0.5:
        dist_thr = 0.5
    if math.sqrt((fx - mx) ** 2 + (fy - my) ** 2) > dist_thr:
        _go_to_point_look_ball_goalie(f, k, mx, my, dist_thr, basic_dash_power(f, k, mx, my, opp_min))
        return True
    _turn_to_angle(f, k, 10.0 if b.y < 0.0 else -10.0)
    return True


@kernel
def _do_stop_at_move_point(f, k, mx, my):
    """Bhv_GoalieBasicMove::doStopAtMovePoint: within max(0.5, 0.1 * ball distance) of the target but
    drifting out of it: Body_StopDash(true)."""
    p = f.pl[k]
    dist_thr = ball_dist_from(f, k) * 0.1
    if dist_thr < 0.5:
        dist_thr = 0.5
    if math.sqrt((p.x - mx) ** 2 + (p.y - my) ** 2) < dist_thr:
        fx, fy = inertia_final_point(p.x, p.y, p.vx, p.vy, P.PLAYER_DECAY)
        if math.sqrt((fx - mx) ** 2 + (fy - my) ** 2) < dist_thr:
            return False
        _stop_dash(f, k, True)
        return True
    return False


@kernel
def _do_move_for_dangerous_state(f, k, mx, my, opp_min, kick_opp):
    """Bhv_GoalieBasicMove::doMoveForDangerousState: more than 0.5 m off in x, the ball just in front of
    the goal (next x < -41.5, |y| < goal_half_width + 1) with an opponent within 2 m of it: block
    2.5 m in front of that opponent (not further out than we are) on the target's y.

    Quirk kept: if the block point's y is already matched, the fallback goes to the
    *move* point (not the block point) with full power.
    """
    p = f.pl[k]
    b = f.ball
    bvx, bvy = _ball_vel(f, k)
    bnx = b.x + bvx
    bny = b.y + bvy
    if (abs(mx - p.x) > 0.5
            and bnx < -P.PITCH_HALF_LENGTH + 11.0
            and abs(bny) < P.GOAL_HALF_WIDTH + 1.0):
        o, o_dist = nearest_opponent_from_ball(f, k)
        if o >= 0 and o_dist < 2.0:
            block_x = f.pl[o].x - 2.5
            block_y = my
            if p.x < block_x:
                block_x = p.x
            if _do_go_to_move_point(f, k, block_x, block_y, opp_min):
                return True
            dist_thr = ball_dist_from(f, k) * 0.1
            if dist_thr < 0.5:
                dist_thr = 0.5
            _go_to_point_look_ball_goalie(f, k, mx, my, dist_thr, P.MAX_DASH_POWER)
            return True
    return False


@kernel
def _do_correct_x(f, k, mx, my, opp_min, kick_opp):
    """Bhv_GoalieBasicMove::doCorrectX: more than 0.5 m off in x and no opponent about to play (none
    kickable, none within 3 cycles) or the ball more than 18 m away: go to the target (a plain
    Body_GoToPoint, else face sideways, when the ball is more than 30 m away and free)."""
    p = f.pl[k]
    x_buf = 0.5
    if abs(mx - p.x) < x_buf:
        return False
    ball_dist = ball_dist_from(f, k)
    if (not kick_opp and opp_min >= 4) or ball_dist > 18.0:
        dash_power = basic_dash_power(f, k, mx, my, opp_min)
        if not kick_opp and ball_dist > 30.0:
            if not _go_to_point(f, k, mx, my, x_buf, dash_power):
                _turn_to_angle(f, k, 90.0 if p.body > 0.0 else -90.0)
            return True
        _go_to_point_look_ball_goalie(f, k, mx, my, x_buf, dash_power)
        return True
    return False


@kernel
def _do_correct_body_dir(f, k, mx, my, consider_opp, kick_opp):
    """Bhv_GoalieBasicMove::doCorrectBodyDir: face along the goal line (+-90, toward the ball's side).

    Not needed within 5 degrees; not for a ball 60+ degrees off the goal's axis. With
    ``consider_opp`` only when no opponent is within 7 m of the ball, the ball is more
    than 20 m away, or our y is within 1 m of the target and no opponent can kick.
    """
    p = f.pl[k]
    b = f.ball
    _, bvy = _ball_vel(f, k)
    bny = b.y + bvy
    target_angle = -90.0 if bny < 0.0 else 90.0
    if angle_diff(p.body, target_angle) < 5.0:
        return False
    if abs(atan2_deg(b.y, b.x - _OUR_GOAL_X)) >= 60.0:
        return False
    o, o_dist = nearest_opponent_from_ball(f, k)
    opp_ball_dist = o_dist if o >= 0 else _NO_OPPONENT_BALL_DIST
    if (not consider_opp or opp_ball_dist > 7.0 or ball_dist_from(f, k) > 20.0
            or (abs(my - p.y) < 1.0 and not kick_opp)):
        _turn_to_angle(f, k, target_angle)
        return True
    return False


@kernel
def _do_go_to_move_point(f, k, mx, my, opp_min):
    """Bhv_GoalieBasicMove::doGoToMovePoint: correct y when it is off by max(0.5, 0.08 * ball distance).

    Facing along the goal line (|body| within 7 degrees of 90): dash (back-dash when the
    target is behind the body) with just the power to cover the y difference; otherwise
    Bhv_GoToPointLookBall.
    """
    p = f.pl[k]
    dist_thr = ball_dist_from(f, k) * 0.08
    if dist_thr < 0.5:
        dist_thr = 0.5
    y_diff = abs(my - p.y)
    if y_diff < dist_thr:
        return False
    dash_power = basic_dash_power(f, k, mx, my, opp_min)
    if abs(abs(p.body) - 90.0) < 7.0:
        required_power = y_diff / (p.effort * P.DASH_POWER_RATE)
        if dash_power > required_power:
            dash_power = required_power
        if my > p.y:
            if p.body < 0.0:
                dash_power *= -1.0
        else:
            if p.body > 0.0:
                dash_power *= -1.0
        dash_power = min(max(dash_power, P.MIN_DASH_POWER), P.MAX_DASH_POWER)
        command_dash(f, k, dash_power, 0.0)
    else:
        _go_to_point_look_ball_goalie(f, k, mx, my, dist_thr, dash_power)
    return True


@kernel
def goalie_basic_move(f, k, self_min, mate_min, opp_min, kick_mate, kick_opp):
    """Bhv_GoalieBasicMove::execute (HFO src/bhv_goalie_basic_move.cpp): keep the goalie's position.

    In order, the first that acts: tackle (Bhv_BasicTackle(0.8, 90)), prepare for a deep
    cross, stop at the target, block for a dangerous ball, correct x, correct the body
    direction (considering opponents), correct y, correct the body direction, else turn 0.
    Returns True.
    """
    mx, my = goalie_target_point(f, k, mate_min, opp_min, kick_mate, kick_opp)
    if basic_tackle(f, k, GOALIE_TACKLE_MIN_PROB, self_min, mate_min, opp_min, kick_opp):
        return True
    if _do_prepare_deep_cross(f, k, mx, my, opp_min):
        return True
    if _do_stop_at_move_point(f, k, mx, my):
        return True
    if _do_move_for_dangerous_state(f, k, mx, my, opp_min, kick_opp):
        return True
    if _do_correct_x(f, k, mx, my, opp_min, kick_opp):
        return True
    if _do_correct_body_dir(f, k, mx, my, True, kick_opp):
        return True
    if _do_go_to_move_point(f, k, mx, my, opp_min):
        return True
    if _do_correct_body_dir(f, k, mx, my, False, kick_opp):
        return True
    command_turn(f, k, 0.0)
    return True


# --------------------------------------------------------------------------- RoleGoalie

@kernel
def goalie_can_catch(f, k):
    """RoleGoalie::execute's catch condition: the ban since the last catch is over
    (time > catch_time + catch_ban_cycle), the ball nearer than catchable_area - 0.05 = 1.25 m,
    and the ball inside the penalty area shrunk by 1 m ([-52.5, -37] x [-19.16, 19.16])."""
    p = f.pl[k]
    b = f.ball
    return (f.game.time > p.catch_time + P.CATCH_BAN_CYCLE
            and ball_dist_from(f, k) < P.CATCHABLE_AREA - CATCH_DIST_BUFFER
            and _CATCH_RECT_LEFT <= b.x <= _CATCH_RECT_RIGHT
            and _CATCH_RECT_TOP <= b.y <= _CATCH_RECT_BOTTOM)


@kernel
def goalie_act(f, k):
    """RoleGoalie::execute (HFO src/role_goalie.cpp) in PlayOn: the goalie's command for this cycle.

    Frozen by its own tackle (SamplePlayer::doPreprocess): no command. Catch when
    :func:`goalie_can_catch` (and remember the catch time, see the module's choices);
    else clear a kickable ball (Body_ClearBall); else chase the ball when
    :func:`is_ball_chase_situation`, or keep the position (:func:`goalie_basic_move`).
    ``f`` is the goalie's (mirrored) field. Returns True.
    """
    p = f.pl[k]
    if p.tackle_cycles > 0:
        p.cmd = CMD_NONE
        return True
    if goalie_can_catch(f, k):
        command_catch(f, k)
        p.catch_time = f.game.time + 1
        return True
    if is_kickable(f, k):
        kicking.clear_ball(f, k)
        return True
    self_min = intercept.self_reach_cycle(f, k)
    mate_min = intercept.teammate_reach_cycle(f, k)
    opp_min = intercept.opponent_reach_cycle(f, k)
    kick_mate = exist_kickable_teammate(f, k)
    kick_opp = exist_kickable_opponent(f, k)
    if is_ball_chase_situation(f, k, self_min, opp_min, kick_mate, kick_opp):
        goalie_chase_ball(f, k, self_min, mate_min, opp_min, kick_mate, kick_opp)
    else:
        goalie_basic_move(f, k, self_min, mate_min, opp_min, kick_mate, kick_opp)
    return True
