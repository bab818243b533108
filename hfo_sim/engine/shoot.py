"""HFO's SHOOT action: agent2d's shoot course generator and ``Agent::doSmartKick`` (numba kernels).

``Agent::doSmartKick`` (LARG/HFO ``src/agent.cpp``) asks ``ShootGenerator`` (``src/chain_action/
shoot_generator.cpp``) for shoot courses, takes the one ``ScoreCmp`` prefers and kicks it with
``Body_SmartKick(target, speed, speed * 0.99, 3)``. The generator aims at 25 points spread on
the goal mouth, for each tries first ball speeds from a minimum up to ball_speed_max in 0.3
steps, rejects the courses the goalie could catch or a field opponent could reach (with the
agent2d reach estimates of :mod:`hfo_sim.engine.field_analyzer`), and scores the rest.

The course list lives in a (n, N_COURSE_FIELDS) float array; the columns are the ``C_*``
constants (target point, first ball speed, move angle, move distance, ball reach step,
goalie/opponent-never-reach flags, estimated kick steps, score).

THE EMPTY-CONTAINER QUIRK. ``doSmartKick`` dereferences ``std::min_element`` of the course
container without checking that it is empty. The container is the ``std::vector`` of a
``thread_local`` singleton (one per agent process, alive for the whole HFO run), ``reserve(32)``'d
at construction and emptied with ``clear()`` at every generation; ``Course`` is trivially
destructible, so ``clear()`` leaves the bytes in place and ``*begin()`` of the empty vector reads
the element 0 written by the agent's LAST NON-EMPTY generation: the first course pushed then
(not the best one). That generation may have been any caller's: SHOOT (consider_shot_distance =
false), the dribble's ``Agent::doShoot`` -> ``Bhv_StrictCheckShoot`` and
``Neck_OffensiveInterceptNeck`` (both true), and also one in which the agent could not kick (the
generator also runs when the ball is one cycle away). :func:`shoot_courses` therefore stores the
first course of every non-empty generation in the player record (``shoot_mem_x``,
``shoot_mem_y``, ``shoot_mem_speed``), which no trial reset touches, and :func:`do_smart_kick`
uses it when the generation is empty.
Choice: before any non-empty generation the memory is what ``reserve()`` got from the allocator,
unknowable; we take zeroed memory (a fresh heap chunk): target (0, 0), first speed 0 (the
Batch's zero-initialised record).

Ported (shoot_generator.cpp unless noted):
- agent.cpp Agent::doSmartKick                           -> :func:`do_smart_kick`
- ShootGenerator::generate / courses                     -> :func:`shoot_courses`
- ShootGenerator::createShoot (target point)             -> :func:`create_shoot_target`
- ShootGenerator::createShoot (target, speed, angle, d)  -> :func:`create_shoot`
- ShootGenerator::maybeGoalieCatch                       -> :func:`maybe_goalie_catch`
- ShootGenerator::opponentCanReach                       -> :func:`opponent_can_reach`
- ShootGenerator::evaluateCourses                        -> :func:`evaluate_courses`
- ShootGenerator::ScoreCmp with std::min_element         -> :func:`best_course`
- PlayerObject::inertiaPoint (librcsc)                   -> player_type.player_inertia_point
(KickTable::calc_max_velocity is kick_table.calc_max_velocity, Body_SmartKick kicking.smart_kick.)

Fullstate simplifications (every object seen this cycle): posCount = bodyCount = 0, no ghosts,
so the goalie's low-direction-accuracy skip in createShoot (needs 5 < posCount < 30) never fires;
a tackling opponent (:func:`hfo_sim.engine.world.is_tackling`, the fullstate's tackle flag) is
skipped by createShoot and is 5 steps slower in opponentCanReach. The game mode is PlayOn: ball_speed_max is the server's 3.0, and the set-play returns
of generate never fire.
Choice: generate's ``static s_update_time`` cache (a second call in the same cycle returns the
first call's courses whatever its consider_shot_distance) is not modelled: each high-level
action makes at most one generation per cycle, or two with the same argument (the dribble's
doShoot and the neck it sets), which give the same courses anyway.

Units: metres, m/cycle, degrees.
"""

from __future__ import annotations

import math

import numpy as np

from hfo_sim.engine import params as P
from hfo_sim.engine.field_analyzer import estimate_min_reach_cycle, predict_player_turn_cycle
from hfo_sim.engine.geom import (angle_diff, atan2_deg, bound, calc_length_geom_series, dist,
                                 inertia_n_step_point, polar)
from hfo_sim.engine.intercept import self_reach_cycle
from hfo_sim.engine.jit import alloc_kernel, kernel
from hfo_sim.engine.kick_table import calc_max_velocity
from hfo_sim.engine.kicking import smart_kick
from hfo_sim.engine.player_type import cycles_to_reach_distance, player_inertia_point
from hfo_sim.engine.strategy import wm_ball_velocity
from hfo_sim.engine.world import (is_kickable, is_tackling, opponent_goalie, player_angle_from_self, self_kick_rate,
                                  sorted_from)

# --- course record columns --------------------------------------------------------------------
C_TX = 0            # target point on the goal line
C_TY = 1
C_SPEED = 2         # first ball speed
C_ANGLE = 3         # ball move angle (deg)
C_DIST = 4          # ball move distance
C_STEP = 5          # ball reach step
C_GOALIE_NEVER = 6  # 1.0: the goalie never reaches
C_OPP_NEVER = 7     # 1.0: no field opponent reaches
C_KICK_STEP = 8     # estimated kick steps (1 or 3)
C_SCORE = 9         # evaluateCourses' value
N_COURSE_FIELDS = 10

# --- the generator's constants ------------------------------------------------------------------
DIST_DIVS = 25                    # target points on the goal mouth
SHOOT_DIST_THR = 30.0             # consider_shot_distance: no shot from farther than this from the goal
GOAL_Y_MARGIN_MAX = 1.5           # target range shrinks by min(1.5, 0.6 + 0.042 * distance) per post
GOAL_Y_MARGIN_BASE = 0.6
GOAL_Y_MARGIN_RATE = 0.042
NEAR_GOAL_LINE = 1.0              # kicker beyond pitch_half_length - 1 in the mouth: aim 1.5 m ahead
NEAR_GOAL_AIM_AHEAD = 1.5
SPEED_EXTRA_DIST = 5.0            # minimum first speed: (move dist + 5) * (1 - ball_decay) ...
MIN_FIRST_SPEED = 1.5             # ... and at least 1.5 m/cycle
SPEED_STEP = 0.3                  # first-speed increment per try
NOT_KICKABLE_ONE_STEP_SPEED = 0.1  # "max one-step speed" when the ball is not kickable yet
OPPONENT_X_BACK = 30.0            # opponents behind their penalty-area line - 30 m are ignored
CONTROL_AREA_BUF = 0.15           # maybeGoalieCatch: buffer for the kick table
GOALIE_SEEN_DIST_NOISE = 0.02     # maybeGoalieCatch: seen-distance noise per metre
GOALIE_DASH_CONTROL_RATE = 0.9    # maybeGoalieCatch: dash distance -= control_area * 0.9 ...
GOALIE_DASH_DIST_RATE = 0.999     # ... then * 0.999 (from the second cycle)
OPP_DASH_CONTROL_RATE = 0.8       # opponentCanReach: dash distance -= control_area * 0.8
OPP_PENALTY_STEP = -1             # opponentCanReach: penalty step ...
OPP_TACKLING_PENALTY = 5          # ... and 5 more for a tackling opponent
Y_DIST_THR2 = 8.0 ** 2            # evaluateCourses: y_rate only for targets farther than 8 m
Y_RATE_FREE = 4.0                 # evaluateCourses: |y| below 4 m is free
GOALIE_VARIANCE2_NEVER = 1.0      # evaluateCourses: goalie-angle variance (deg^2), never reach ...
GOALIE_VARIANCE2_MAYBE = 10.0 ** 2  # ... and may reach
SCORE_ONE_STEP = 50.0
SCORE_GOALIE_NEVER = 100.0
SCORE_OPP_NEVER = 100.0
SMART_KICK_THR_RATE = 0.99        # doSmartKick: first_speed_thr = speed * 0.99
SMART_KICK_MAX_STEP = 3

# speeds tried per target: from at least MIN_FIRST_SPEED up to BALL_SPEED_MAX in 0.3 steps
MAX_COURSES = DIST_DIVS * (int(math.ceil((P.BALL_SPEED_MAX - MIN_FIRST_SPEED) / SPEED_STEP)) + 2)

_THEIR_PENALTY_AREA_LINE_X = P.PITCH_HALF_LENGTH - P.PENALTY_AREA_LENGTH   # 36.0
_BALL_SPEED_MAX = P.BALL_SPEED_MAX   # PlayOn


def new_course_buffer():
    """A scratch array for :func:`shoot_courses` (Python side, e.g. for tests)."""
    return np.zeros((MAX_COURSES, N_COURSE_FIELDS))


@kernel
def _in_their_penalty_area(x, y):
    """Rect2D::contains of ShootGenerator's penalty_area (top-left (36, -20.16), size 16.5 x 40.32)."""
    return (_THEIR_PENALTY_AREA_LINE_X <= x <= _THEIR_PENALTY_AREA_LINE_X + P.PENALTY_AREA_LENGTH
            and -P.PENALTY_AREA_HALF_WIDTH <= y <= P.PENALTY_AREA_HALF_WIDTH)


@kernel
def maybe_goalie_catch(f, k, g, fbx, fby, courses, i):
    """ShootGenerator::maybeGoalieCatch: whether goalie slot g catches course i; may clear its goalie_never flag.

    (fbx, fby) is the generator's first ball position. The ball's position is followed from
    estimate_min_reach_cycle to the ball reach step (stopping once it is past the goal line);
    inside the penalty area the goalie's control area is the catchable area (1.3 m) and its
    distance is shortened by the seen-distance noise (2 % of its distance from the kicker),
    outside it is the kickable area. Caught: within control area + 0.15 without moving, or
    turn + dash steps within the cycle (minus 1 outside the area). Inside the area a goalie
    one step short makes the course "goalie may reach".
    """
    gp = f.pl[g]
    angle = courses[i, C_ANGLE]
    min_cycle = estimate_min_reach_cycle(gp.x, gp.y, P.REAL_SPEED_MAX, fbx, fby, angle)
    if min_cycle < 0:
        return False
    goalie_speed = math.sqrt(gp.vx * gp.vx + gp.vy * gp.vy)
    seen_dist_noise = dist(f.pl[k].x, f.pl[k].y, gp.x, gp.y) * GOALIE_SEEN_DIST_NOISE
    max_cycle = int(courses[i, C_STEP])
    vx, vy = polar(courses[i, C_SPEED], angle)
    pos_count = 0   # fullstate
    for cycle in range(min_cycle, max_cycle):
        bx, by = inertia_n_step_point(fbx, fby, vx, vy, cycle, P.BALL_DECAY)
        if bx > P.PITCH_HALF_LENGTH:
            break
        in_penalty_area = _in_their_penalty_area(bx, by)
        control_area = P.CATCHABLE_AREA if in_penalty_area else P.KICKABLE_AREA
        ix, iy = player_inertia_point(gp.x, gp.y, gp.vx, gp.vy, cycle)
        target_dist = dist(ix, iy, bx, by)
        if in_penalty_area:
            target_dist -= seen_dist_noise
        if target_dist - control_area - CONTROL_AREA_BUF < 0.001:
            return True
        dash_dist = target_dist
        if cycle > 1:
            dash_dist -= control_area * GOALIE_DASH_CONTROL_RATE
            dash_dist *= GOALIE_DASH_DIST_RATE
        n_dash = cycles_to_reach_distance(dash_dist)
        if n_dash > cycle + pos_count:
            continue
        # bodyCount() == 0 <= 1 under fullstate: the turn is predicted
        n_turn = predict_player_turn_cycle(gp.body, goalie_speed, target_dist,
                                           atan2_deg(by - iy, bx - ix), control_area + 0.1, True)
        n_step = n_dash if n_turn == 0 else n_turn + n_dash + 1
        if in_penalty_area:
            bonus_step = bound(0, pos_count, 5)
        else:
            bonus_step = bound(0, pos_count - 1, 1) - 1
        if n_step <= cycle + bonus_step:
            return True
        if in_penalty_area and n_step <= cycle + pos_count + 1:
            courses[i, C_GOALIE_NEVER] = 0.0
    return False


@kernel
def opponent_can_reach(f, k, o, fbx, fby, courses, i):
    """ShootGenerator::opponentCanReach: whether field opponent o reaches course i; may clear its opp_never flag.

    Reached: the ball passes within the kickable area of o's inertia point, or o's turn +
    dash steps (dash distance less 0.8 kickable areas from the second cycle) are within the
    cycle - 1 (cycle - 6 for a tackling opponent); within cycle + 1 makes the course
    "opponent may reach".
    """
    op = f.pl[o]
    angle = courses[i, C_ANGLE]
    control_area = P.KICKABLE_AREA
    min_cycle = estimate_min_reach_cycle(op.x, op.y, P.REAL_SPEED_MAX, fbx, fby, angle)
    if min_cycle < 0:
        return False
    opponent_speed = math.sqrt(op.vx * op.vx + op.vy * op.vy)
    max_cycle = int(courses[i, C_STEP])
    vx, vy = polar(courses[i, C_SPEED], angle)
    pos_count = 0   # fullstate
    maybe_reach = False
    nearest_step_diff = 1000
    for cycle in range(min_cycle, max_cycle):
        bx, by = inertia_n_step_point(fbx, fby, vx, vy, cycle, P.BALL_DECAY)
        ix, iy = player_inertia_point(op.x, op.y, op.vx, op.vy, cycle)
        target_dist = dist(ix, iy, bx, by)
        if target_dist - control_area < 0.001:
            return True
        dash_dist = target_dist
        if cycle > 1:
            dash_dist -= control_area * OPP_DASH_CONTROL_RATE
        n_dash = cycles_to_reach_distance(dash_dist)
        if n_dash > cycle + pos_count:
            continue
        # bodyCount() == 0 under fullstate: the turn is predicted
        n_turn = predict_player_turn_cycle(op.body, opponent_speed, target_dist,
                                           atan2_deg(by - iy, bx - ix), control_area, True)
        n_step = n_dash if n_turn == 0 else n_turn + n_dash + 1
        bonus_step = bound(0, pos_count, 1)
        penalty_step = OPP_PENALTY_STEP
        if is_tackling(op):
            penalty_step -= OPP_TACKLING_PENALTY
        if n_step <= cycle + bonus_step + penalty_step:
            return True
        if n_step <= cycle + pos_count + 1:
            maybe_reach = True
            diff = cycle + pos_count - n_step
            if diff < nearest_step_diff:
                nearest_step_diff = diff
    if maybe_reach:
        courses[i, C_OPP_NEVER] = 0.0
    return False


@kernel
def create_shoot(f, k, fbx, fby, tx, ty, first_ball_speed, ball_move_angle, ball_move_dist,
                 courses, n, opp_slots, n_opp):
    """ShootGenerator::createShoot(wm, target, speed, angle, dist): build course n and keep it if safe.

    Writes the course in row n of ``courses``; returns True when it is kept (the caller then
    counts it). A ball reaching the target in one step is always kept; otherwise every
    opponent not tackling "in front of the course" (|move angle - its angleFromSelf()| <= 90; that angle
    is always 0 in librcsc, :func:`hfo_sim.engine.world.player_angle_from_self`, so no opponent is
    checked for a course more than 90 degrees from +x),
    not behind x = 6 and within the penalty-area width, is checked: the goalie with
    :func:`maybe_goalie_catch`, field players with :func:`opponent_can_reach`.
    ``opp_slots[:n_opp]``: the opponents sorted by distance from the kicker (opponentsFromSelf).
    """
    if n >= courses.shape[0]:
        return False
    step = int(math.ceil(calc_length_geom_series(first_ball_speed, ball_move_dist, P.BALL_DECAY)))
    courses[n, C_TX] = tx
    courses[n, C_TY] = ty
    courses[n, C_SPEED] = first_ball_speed
    courses[n, C_ANGLE] = ball_move_angle
    courses[n, C_DIST] = ball_move_dist
    courses[n, C_STEP] = step
    courses[n, C_GOALIE_NEVER] = 1.0
    courses[n, C_OPP_NEVER] = 1.0
    courses[n, C_KICK_STEP] = 3.0
    courses[n, C_SCORE] = 0.0
    if step <= 1:
        courses[n, C_STEP] = 1.0
        return True
    opponent_x_thr = _THEIR_PENALTY_AREA_LINE_X - OPPONENT_X_BACK
    opponent_y_thr = P.PENALTY_AREA_HALF_WIDTH
    for m in range(n_opp):
        o = opp_slots[m]
        op = f.pl[o]
        if is_tackling(op):
            continue
        if op.x < opponent_x_thr:
            continue
        if abs(op.y) > opponent_y_thr:
            continue
        if angle_diff(ball_move_angle, player_angle_from_self(f, k, o)) > 90.0:   # always 0 (world.py)
            continue
        if op.goalie:
            if maybe_goalie_catch(f, k, o, fbx, fby, courses, n):
                return False
            continue
        if opponent_can_reach(f, k, o, fbx, fby, courses, n):
            return False
    return True


@kernel
def create_shoot_target(f, k, fbx, fby, tx, ty, courses, n, opp_slots, n_opp):
    """ShootGenerator::createShoot(wm, target): try first speeds for one target; returns the new course count.

    The first speed starts at max((move dist + 5) * (1 - ball_decay), max one-step speed, 1.5)
    and grows by 0.3 up to ball_speed_max (the last try exactly at it). With
    SEARCH_UNTIL_MAX_SPEED_AT_SAME_POINT (defined in the source) every kept course is
    recorded and the search of this target stops at the first course neither the goalie
    nor an opponent may reach. A course whose speed one kick can give gets kick_step 1.
    """
    ball_move_angle = atan2_deg(ty - fby, tx - fbx)
    ball_move_dist = dist(fbx, fby, tx, ty)
    if is_kickable(f, k):
        mvx, mvy = calc_max_velocity(ball_move_angle, self_kick_rate(f, k), f.ball.vx, f.ball.vy)
        max_one_step_speed = math.sqrt(mvx * mvx + mvy * mvy)
    else:
        # (target - first ball pos).setLengthVector(0.1)
        max_one_step_speed = NOT_KICKABLE_ONE_STEP_SPEED if ball_move_dist > 1.0e-10 else 0.0
    first_ball_speed = max((ball_move_dist + SPEED_EXTRA_DIST) * (1.0 - P.BALL_DECAY),
                           max(max_one_step_speed, MIN_FIRST_SPEED))
    over_max = False
    while not over_max:
        if first_ball_speed > _BALL_SPEED_MAX - 0.001:
            over_max = True
            first_ball_speed = _BALL_SPEED_MAX
        if create_shoot(f, k, fbx, fby, tx, ty, first_ball_speed, ball_move_angle, ball_move_dist,
                        courses, n, opp_slots, n_opp):
            if first_ball_speed <= max_one_step_speed + 0.001:
                courses[n, C_KICK_STEP] = 1.0
            n += 1
            if courses[n - 1, C_GOALIE_NEVER] > 0.0 and courses[n - 1, C_OPP_NEVER] > 0.0:
                return n
        first_ball_speed += SPEED_STEP
    return n


@kernel
def evaluate_courses(f, k, fbx, fby, courses, n):
    """ShootGenerator::evaluateCourses: score = (1 + 50 one-kick + 100 goalie never + 100 opponents never)
    * goalie_rate * y_rate.

    goalie_rate = 1 - exp(-d^2 / (2 v)), d the angle (deg) between the course and the
    direction from the first ball position to the goalie, v = 1 if the goalie never
    reaches else 100 (1 without a goalie); y_rate = exp(-max(0, |target y| - 4)^2 /
    (2 (goal_half_width - 1.5)^2)) for targets more than 8 m away, else 1.
    """
    g = opponent_goalie(f, k)
    goalie_angle = 180.0
    if g >= 0:
        goalie_angle = atan2_deg(f.pl[g].y - fby, f.pl[g].x - fbx)
    for i in range(n):
        score = 1.0
        if courses[i, C_KICK_STEP] == 1.0:
            score += SCORE_ONE_STEP
        if courses[i, C_GOALIE_NEVER] > 0.0:
            score += SCORE_GOALIE_NEVER
        if courses[i, C_OPP_NEVER] > 0.0:
            score += SCORE_OPP_NEVER
        goalie_rate = 1.0
        if g >= 0:
            variance2 = GOALIE_VARIANCE2_NEVER if courses[i, C_GOALIE_NEVER] > 0.0 else GOALIE_VARIANCE2_MAYBE
            d = angle_diff(courses[i, C_ANGLE], goalie_angle)
            goalie_rate = 1.0 - math.exp(-(d * d) / (2.0 * variance2))
        y_rate = 1.0
        tx = courses[i, C_TX]
        ty = courses[i, C_TY]
        if (tx - fbx) ** 2 + (ty - fby) ** 2 > Y_DIST_THR2:
            y_dist = max(0.0, abs(ty) - Y_RATE_FREE)
            y_rate = math.exp(-(y_dist ** 2.0) / (2.0 * (P.GOAL_HALF_WIDTH - 1.5) ** 2))
        score *= goalie_rate
        score *= y_rate
        courses[i, C_SCORE] = score


@kernel
def best_course(courses, n):
    """std::min_element with ShootGenerator::ScoreCmp (lhs.score > rhs.score): the first course of the highest score; -1 if none."""
    if n <= 0:
        return -1
    best = 0
    for i in range(1, n):
        if courses[i, C_SCORE] > courses[best, C_SCORE]:
            best = i
    return best


@alloc_kernel
def shoot_courses(f, k, consider_shot_distance, courses):
    """ShootGenerator::generate + courses(wm, consider_shot_distance): fill ``courses``, return their number.

    Empty when the ball is neither kickable nor reachable in one cycle (self reach cycle > 1),
    or, with consider_shot_distance, when the kicker is farther than 30 m from the goal centre.
    The first ball position is the ball (kickable) or its next position (with the velocity the
    agent believes: zero when an opponent controls the ball). Targets: 25 points
    from (52.5, -7.01 + m_l) to (52.5, 7.01 - m_r), m = min(1.5, 0.6 + 0.042 * distance of
    the post from the first ball position); x = self x + 1.5 when the kicker stands beyond
    x = 51.5 inside the mouth. A non-empty result is also remembered in the player record
    (first course: target, speed) for the empty-container quirk of :func:`do_smart_kick`.
    """
    p = f.pl[k]
    kickable = is_kickable(f, k)
    if not kickable and self_reach_cycle(f, k) > 1:
        return 0
    if consider_shot_distance and (p.x - P.PITCH_HALF_LENGTH) ** 2 + p.y ** 2 > SHOOT_DIST_THR ** 2:
        return 0
    if kickable:
        fbx = f.ball.x
        fby = f.ball.y
    else:
        # the believed ball velocity: zero when an opponent controls the ball (strategy.wm_ball_velocity)
        bvx, bvy = wm_ball_velocity(f, k)
        fbx = f.ball.x + bvx
        fby = f.ball.y + bvy
    glx = P.PITCH_HALF_LENGTH
    gly = -P.GOAL_HALF_WIDTH
    grx = P.PITCH_HALF_LENGTH
    gry = P.GOAL_HALF_WIDTH
    gly += min(GOAL_Y_MARGIN_MAX, GOAL_Y_MARGIN_BASE + dist(glx, gly, fbx, fby) * GOAL_Y_MARGIN_RATE)
    gry -= min(GOAL_Y_MARGIN_MAX, GOAL_Y_MARGIN_BASE + dist(grx, gry, fbx, fby) * GOAL_Y_MARGIN_RATE)
    if p.x > P.PITCH_HALF_LENGTH - NEAR_GOAL_LINE and abs(p.y) < P.GOAL_HALF_WIDTH:
        glx = p.x + NEAR_GOAL_AIM_AHEAD
        grx = p.x + NEAR_GOAL_AIM_AHEAD
    dist_step = abs(gly - gry) / (DIST_DIVS - 1)
    opp_slots = np.empty(f.pl.shape[0], dtype=np.int64)
    n_opp = sorted_from(f, k, p.x, p.y, True, opp_slots)
    n = 0
    for i in range(DIST_DIVS):
        n = create_shoot_target(f, k, fbx, fby, glx, gly + dist_step * i, courses, n, opp_slots, n_opp)
    evaluate_courses(f, k, fbx, fby, courses, n)
    if n > 0:
        p.shoot_mem_x = courses[0, C_TX]
        p.shoot_mem_y = courses[0, C_TY]
        p.shoot_mem_speed = courses[0, C_SPEED]
    return n


@alloc_kernel
def do_smart_kick(f, k):
    """Agent::doSmartKick (LARG/HFO src/agent.cpp): the SHOOT action.

    Generates the courses with consider_shot_distance = false and kicks the best one with
    Body_SmartKick(target, speed, speed * 0.99, 3). When the generation is empty the source
    dereferences begin() of the empty vector: the first course of this agent's last non-empty
    generation (the remembered ``shoot_mem_*``; zeros before any, see the module docstring).
    Returns Body_SmartKick's result (false when the ball is not kickable).
    """
    courses = np.empty((MAX_COURSES, N_COURSE_FIELDS))
    n = shoot_courses(f, k, False, courses)
    if n > 0:
        b = best_course(courses, n)
        tx = courses[b, C_TX]
        ty = courses[b, C_TY]
        speed = courses[b, C_SPEED]
    else:
        p = f.pl[k]
        tx = p.shoot_mem_x
        ty = p.shoot_mem_y
        speed = p.shoot_mem_speed
    return smart_kick(f, k, tx, ty, speed, speed * SMART_KICK_THR_RATE, SMART_KICK_MAX_STEP)
