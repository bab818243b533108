"""agent2d's short dribble candidates for the DRIBBLE action: ``ShortDribbleGenerator`` (numba kernels).

For the kicker (ball kickable), 16 dash directions around the body are tried; for each the
generator counts the turns needed (at most 2), and for 4, 3 and 2 full-power dashes after
those turns it places the ball 0.525 m (player_size + 0.2 kickable_margin + ball_size) in
front of where the player will be, computes the one kick that brings the ball there exactly
in 1 + n_turn + n_dash cycles, and keeps the candidate when that kick is possible, the kicked
ball does not hit the kicker, and no opponent can reach the trap point first
(``checkOpponent``). The candidates are then sorted by distance to the opponent goal, with
libstdc++'s ``std::sort`` (an unstable introsort, ported so that ties come out in the same
order).

The candidate list is a float array (MAX_DRIBBLE_COURSES, N_DRIBBLE_FIELDS) whose columns are
the ``D_*`` constants (target point, first ball speed, kick/turn/dash counts, first dash power,
the generator's index, whether it is the queued dribble of IntentionNormalDribble).

Ported (LARG/HFO src/chain_action/short_dribble_generator.cpp unless noted):
- ShortDribbleGenerator::generate / courses               -> :func:`short_dribble_courses`
- ShortDribbleGenerator::createCourses                    -> :func:`short_dribble_courses`
- ShortDribbleGenerator::simulateKickTurnsDashes          -> :func:`simulate_kick_turns_dashes`
- ShortDribbleGenerator::createSelfCache                  -> :func:`create_self_cache`
- ShortDribbleGenerator::checkOpponent                    -> :func:`check_opponent`
- ShortDribbleGenerator::setQueuedAction (the queued dribble pushed first) -> arguments of
  :func:`short_dribble_courses`
- CooperativeAction::DistCompare + libstdc++ std::sort     -> :func:`hfo_sim.engine.stdsort.std_sort_indices`
- dribble.cpp Dribble (the action record)                  -> one row of the course array

Left out: ``simulateDashes`` (the "nokickDribble", disabled in the source by ``#if 0``).

Fullstate simplifications: opponents' posCount = bodyCount = 0 (so the turn count is always
predicted and the posCount bonus is 0); a tackling opponent (the fullstate's tackle flag,
:func:`hfo_sim.engine.world.is_tackling`) gets checkOpponent's bonus of -5; the kicker is never
frozen (a frozen player sends no command). Keepaway mode is off in HFO, so the pitch limits are 51.5 x 33.

Units: metres, m/cycle, degrees.
"""

from __future__ import annotations

import math

import numpy as np

from hfo_sim.engine import params as P
from hfo_sim.engine.field_analyzer import predict_player_turn_cycle
from hfo_sim.engine.geom import atan2_deg, normalize_angle, polar, rotate
from hfo_sim.engine.jit import alloc_kernel, kernel
from hfo_sim.engine.player_type import (cycles_to_reach_distance, effective_turn, player_inertia_point,
                                        stamina_simulate_dash, stamina_simulate_wait)
from hfo_sim.engine.stdsort import std_sort_indices
from hfo_sim.engine.world import is_kickable, is_tackling, self_kick_rate, sorted_from

# --- course record columns ---------------------------------------------------------------------
D_TX = 0            # target (trap) point
D_TY = 1
D_SPEED = 2         # first ball speed (m/cycle)
D_KICK = 3          # kick count (1: shortDribble, 0: queuedDribble)
D_TURN = 4          # turn count
D_DASH = 5          # dash count
D_DASH_POWER = 6    # first dash power (queuedDribble: max_dash_power; shortDribble: 0, unused)
D_INDEX = 7         # the generator's running index (M_total_count), 0 for the queued dribble
D_QUEUED = 8        # 1.0: the queued dribble re-proposed by IntentionNormalDribble
N_DRIBBLE_FIELDS = 9

# --- the generator's constants (createCourses / simulateKickTurnsDashes / checkOpponent) ---------
ANGLE_DIV = 16                    # dash directions around the body
ANGLE_STEP = 360.0 / ANGLE_DIV    # 22.5 deg
BACK_FILTER_X = 16.0              # self x < 16: no dash direction more than 100 deg off the x axis
BACK_FILTER_ANGLE = 100.0
OWN_GOAL_FILTER_X = -36.0         # self x < -36 and |y| < 20: no direction more than 45 deg off
OWN_GOAL_FILTER_Y = 20.0
OWN_GOAL_FILTER_ANGLE = 45.0
TURN_DIR_THR = 10.0               # turn until the direction differs by at most 10 deg
MAX_N_TURN = 2                    # n_turn >= 3: direction dropped
MAX_DASH = 4                      # dashes tried: 4, 3, 2 (2009-06-29)
MIN_DASH = 2
SELF_CACHE_LEN = 1 + MAX_N_TURN + MAX_DASH
TRAP_DIST = P.PLAYER_SIZE + P.KICKABLE_MARGIN * 0.2 + P.BALL_SIZE   # 0.525 m ahead of the body
PITCH_MAX_X = P.PITCH_HALF_LENGTH - 1.0   # 51.5 (keepaway mode off)
PITCH_MAX_Y = P.PITCH_HALF_WIDTH - 1.0    # 33.0
SELF_COLLIDE_DIST = P.PLAYER_SIZE + P.BALL_SIZE + 0.1   # the kicked ball must pass >= 0.485 m from the kicker
DASH_STAMINA_KEEP = 300.0         # createSelfCache: keep stamina above recover_dec_thr + 300
OPP_MAX_DIST = 20.0               # checkOpponent: opponents farther than 20 m from self are ignored
OPP_BEHIND_X = -4.0               # ... and those more than 4 m behind the ball's start (ball's frame)
OPP_REACH_EPS = 0.001             # target_dist - control_area < 0.001: reachable at once
OPP_DASH_BUF = 0.2                # dash distance = target_dist - control_area / 2 - 0.2
BONUS_X1 = 30.0                   # +1 step for trap points with x < 30 ...
BONUS_X2 = 0.0                    # ... and +1 more for x < 0
TACKLING_BONUS = -5               # a tackling opponent: bonus -5 instead

MAX_DRIBBLE_COURSES = ANGLE_DIV * (MAX_DASH - MIN_DASH + 1) + 1   # + the queued dribble

_THEIR_PENALTY_AREA_LINE_X = P.PITCH_HALF_LENGTH - P.PENALTY_AREA_LENGTH   # 36.0
_DASH_THR_STAMINA = P.RECOVER_DEC_THR * P.STAMINA_MAX                      # recoverDecThrValue 2400


@alloc_kernel
def new_dribble_buffer():
    """A course array large enough for one generation (all directions and dash counts + the queued one)."""
    return np.zeros((MAX_DRIBBLE_COURSES, N_DRIBBLE_FIELDS))


# --------------------------------------------------------------------------- the generator

@kernel
def create_self_cache(f, k, dash_angle, n_turn, n_dash, cache_x, cache_y):
    """ShortDribbleGenerator::createSelfCache: the kicker's positions after the kick, the turns and each dash.

    Entry 0 is the position just after the kick cycle (pos + vel), entries 1..n_turn the
    coasting turn cycles, then one entry per dash of power min(100, stamina - 2400 - 300)
    (at least 0) along ``dash_angle``, the stamina model run through the kick and turn
    cycles first. The speed is not capped at player_speed_max (as in the source).
    Returns the number of entries written (1 + n_turn + n_dash).
    """
    p = f.pl[k]
    stamina = p.stamina
    effort = p.effort
    recovery = p.recovery
    capacity = p.capacity
    x = p.x + p.vx
    y = p.y + p.vy
    vx = p.vx * P.PLAYER_DECAY
    vy = p.vy * P.PLAYER_DECAY
    cache_x[0] = x
    cache_y[0] = y
    n = 1
    for _ in range(n_turn):
        x += vx
        y += vy
        vx *= P.PLAYER_DECAY
        vy *= P.PLAYER_DECAY
        cache_x[n] = x
        cache_y[n] = y
        n += 1
    for _ in range(1 + n_turn):
        stamina, effort, recovery, capacity = stamina_simulate_wait(stamina, effort, recovery, capacity)
    ux, uy = polar(1.0, dash_angle)
    for _ in range(n_dash):
        available = max(0.0, stamina - _DASH_THR_STAMINA - DASH_STAMINA_KEEP)
        dash_power = min(available, P.MAX_DASH_POWER)
        accel = dash_power * P.DASH_POWER_RATE * effort
        vx += ux * accel
        vy += uy * accel
        x += vx
        y += vy
        vx *= P.PLAYER_DECAY
        vy *= P.PLAYER_DECAY
        stamina, effort, recovery, capacity = stamina_simulate_dash(stamina, effort, recovery, capacity,
                                                                    dash_power)
        cache_x[n] = x
        cache_y[n] = y
        n += 1
    return n


@kernel
def check_opponent(f, k, first_bx, first_by, trap_x, trap_y, dribble_step, opp_slots, n_opp):
    """ShortDribbleGenerator::checkOpponent: True when no opponent can reach the trap point within dribble_step.

    Opponents are visited nearest to the kicker first; the visit stops at the first one
    farther than 20 m. One more than 4 m behind the ball's start (in the frame of the ball's
    move) is skipped. Control area: catchable_area (1.3) for the goalie when the trap point is
    in their penalty area, else kickable_area (1.085). An opponent whose coasting position
    after dribble_step cycles is within the control area reaches at once; otherwise its
    steps are cyclesToReachDistance(d - control/2 - 0.2) dashes plus the predicted turns
    (+1 when it must turn), and it reaches when steps - bonus <= dribble_step, the bonus
    being 1 for trap x < 30 and 1 more for x < 0, or -5 for a tackling opponent
    (:func:`hfo_sim.engine.world.is_tackling`).
    """
    p = f.pl[k]
    move_angle = atan2_deg(trap_y - first_by, trap_x - first_bx)
    for i in range(n_opp):
        o = f.pl[opp_slots[i]]
        if math.sqrt((o.x - p.x) ** 2 + (o.y - p.y) ** 2) > OPP_MAX_DIST:
            break
        if (o.goalie and trap_x > _THEIR_PENALTY_AREA_LINE_X
                and abs(trap_y) < P.PENALTY_AREA_HALF_WIDTH):
            control_area = P.CATCHABLE_AREA
        else:
            control_area = P.KICKABLE_AREA
        ox, oy = player_inertia_point(o.x, o.y, o.vx, o.vy, dribble_step)
        relx, _ = rotate(o.x - first_bx, o.y - first_by, -move_angle)
        if relx < OPP_BEHIND_X:
            continue
        target_dist = math.sqrt((ox - trap_x) ** 2 + (oy - trap_y) ** 2)
        if target_dist - control_area < OPP_REACH_EPS:
            return False
        dash_dist = target_dist - control_area * 0.5 - OPP_DASH_BUF
        n_dash = cycles_to_reach_distance(dash_dist)
        n_turn = predict_player_turn_cycle(o.body, math.sqrt(o.vx * o.vx + o.vy * o.vy), target_dist,
                                           atan2_deg(trap_y - oy, trap_x - ox), control_area, True)
        n_step = n_dash if n_turn == 0 else n_turn + n_dash + 1
        bonus = 0
        if trap_x < BONUS_X1:
            bonus += 1
        if trap_x < BONUS_X2:
            bonus += 1
        if is_tackling(o):
            bonus = TACKLING_BONUS
        # (the posCount bonus is 0 under fullstate)
        if n_step - bonus <= dribble_step:
            return False
    return True


@alloc_kernel
def simulate_kick_turns_dashes(f, k, dash_angle, n_turn, first_bx, first_by, first_bvx, first_bvy,
                               total_count, courses, n, opp_slots, n_opp):
    """ShortDribbleGenerator::simulateKickTurnsDashes: the candidates of one dash direction (4, 3, 2 dashes).

    Appends the accepted candidates to ``courses`` from row n; returns (n, total_count)
    with total_count the generator's running index (incremented for every dash count tried).
    """
    cache_x = np.empty(SELF_CACHE_LEN)
    cache_y = np.empty(SELF_CACHE_LEN)
    create_self_cache(f, k, dash_angle, n_turn, MAX_DASH, cache_x, cache_y)
    trap_rx, trap_ry = polar(TRAP_DIST, dash_angle)
    kick_rate = self_kick_rate(f, k)
    for n_dash in range(MAX_DASH, MIN_DASH - 1, -1):
        trap_x = cache_x[n_turn + n_dash] + trap_rx
        trap_y = cache_y[n_turn + n_dash] + trap_ry
        total_count += 1
        if abs(trap_x) > PITCH_MAX_X or abs(trap_y) > PITCH_MAX_Y:
            continue
        term = (1.0 - P.BALL_DECAY ** (1 + n_turn + n_dash)) / (1.0 - P.BALL_DECAY)
        first_vx = (trap_x - first_bx) / term
        first_vy = (trap_y - first_by) / term
        accel_x = first_vx - first_bvx
        accel_y = first_vy - first_bvy
        accel_r2 = accel_x * accel_x + accel_y * accel_y
        accel_r = math.sqrt(accel_r2)
        # kick_rate > 0 whenever the kicker is kickable (1.03 m < kickable_area)
        kick_power = accel_r / kick_rate
        if (kick_power > P.MAX_POWER or accel_r2 > P.BALL_ACCEL_MAX ** 2
                or first_vx * first_vx + first_vy * first_vy > P.BALL_SPEED_MAX ** 2):
            continue
        if ((first_bx + first_vx - cache_x[0]) ** 2 + (first_by + first_vy - cache_y[0]) ** 2
                < SELF_COLLIDE_DIST ** 2):
            continue
        if check_opponent(f, k, first_bx, first_by, trap_x, trap_y, 1 + n_turn + n_dash, opp_slots, n_opp):
            c = courses[n]
            c[D_TX] = trap_x
            c[D_TY] = trap_y
            c[D_SPEED] = math.sqrt(first_vx * first_vx + first_vy * first_vy)
            c[D_KICK] = 1.0
            c[D_TURN] = n_turn
            c[D_DASH] = n_dash
            c[D_DASH_POWER] = 0.0
            c[D_INDEX] = total_count
            c[D_QUEUED] = 0.0
            n += 1
    return n, total_count


@alloc_kernel
def short_dribble_courses(f, k, courses, has_queued, q_x, q_y, q_speed, q_turn, q_dash):
    """ShortDribbleGenerator::generate + courses(wm): fill ``courses``, return their number.

    ``has_queued``: IntentionNormalDribble::execute registered its remaining dribble this
    cycle (setQueuedAction); it is pushed first as a "queuedDribble" (no kick, q_turn turns,
    q_dash dashes, first dash power max_dash_power), before the kickable check as in the source.
    Then, when the kicker can kick, createCourses runs over the 16 directions
    body + 22.5 * a; a direction is dropped when the kicker stands at x < 16 and it points
    more than 100 deg off the x axis, or when it needs 3 or more turns; the dash direction
    is the candidate direction moved back toward the body by what is left after the turns.
    Finally the list is sorted by squared distance to the goal centre (52.5, 0).
    """
    p = f.pl[k]
    n = 0
    if has_queued:
        c = courses[0]
        c[D_TX] = q_x
        c[D_TY] = q_y
        c[D_SPEED] = q_speed
        c[D_KICK] = 0.0
        c[D_TURN] = q_turn
        c[D_DASH] = q_dash
        c[D_DASH_POWER] = P.MAX_DASH_POWER
        c[D_INDEX] = 0.0
        c[D_QUEUED] = 1.0
        n = 1
    if not is_kickable(f, k):
        return n
    first_bx = f.ball.x
    first_by = f.ball.y
    first_bvx = f.ball.vx
    first_bvy = f.ball.vy
    opp_slots = np.empty(f.pl.shape[0], dtype=np.int64)
    n_opp = sorted_from(f, k, p.x, p.y, True, opp_slots)
    my_first_speed = math.sqrt(p.vx * p.vx + p.vy * p.vy)
    total_count = 0
    for a in range(ANGLE_DIV):
        dash_angle = normalize_angle(p.body + ANGLE_STEP * a)
        if p.x < BACK_FILTER_X and abs(dash_angle) > BACK_FILTER_ANGLE:
            continue
        if p.x < OWN_GOAL_FILTER_X and abs(p.y) < OWN_GOAL_FILTER_Y and abs(dash_angle) > OWN_GOAL_FILTER_ANGLE:
            continue
        n_turn = 0
        my_speed = my_first_speed * P.PLAYER_DECAY   # the first action is the kick
        dir_diff = abs(normalize_angle(ANGLE_STEP * a))
        while dir_diff > TURN_DIR_THR:
            dir_diff -= effective_turn(P.MAX_MOMENT, my_speed)
            if dir_diff < 0.0:
                dir_diff = 0.0
            my_speed *= P.PLAYER_DECAY
            n_turn += 1
        if n_turn > MAX_N_TURN:
            continue
        if ANGLE_STEP * a < 180.0:
            dash_angle = normalize_angle(dash_angle - dir_diff)
        else:
            dash_angle = normalize_angle(dash_angle + dir_diff)
        n, total_count = simulate_kick_turns_dashes(f, k, dash_angle, n_turn, first_bx, first_by,
                                                    first_bvx, first_bvy, total_count, courses, n,
                                                    opp_slots, n_opp)
    # std::sort with CooperativeAction::DistCompare(theirTeamGoalPos)
    keys = np.empty(n)
    order = np.empty(n, dtype=np.int64)
    for i in range(n):
        keys[i] = (courses[i, D_TX] - P.PITCH_HALF_LENGTH) ** 2 + courses[i, D_TY] ** 2
        order[i] = i
    std_sort_indices(keys, np.zeros(n), order, n)
    tmp = courses[:n].copy()
    for i in range(n):
        courses[i] = tmp[order[i]]
    return n
