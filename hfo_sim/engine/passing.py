"""HFO's PASS action: ``Agent::doPassTo`` and agent2d's ``Force_Pass`` (numba kernels).

``Agent::doPassTo(receiver)`` (LARG/HFO ``src/agent.cpp``) calls
``Force_Pass::get_pass_to_player(wm, receiver)`` and then ``Force_Pass::execute``
(``src/bhv_force_pass.cpp``), and reports success when execute succeeded or the agent's body
collided with the ball last cycle.

THE RECEIVER IS IGNORED. ``get_pass_to_player`` builds the routes to the requested teammate (with
a forced direct pass as fallback) into the class-static route list and keeps its result in its
OWN function-local statics, which nothing reads; its return value is discarded by doPassTo.
``execute`` then calls ``get_best_pass``, whose own once-per-cycle statics are stale, so it
rebuilds the list with ``create_routes`` over ALL teammates (direct, lead and through passes,
no forced fallback) and kicks the best of them. So PASS(unum) passes to whichever teammate
Force_Pass rates best, and does nothing (returns false) when no route survives. We port both
(:func:`get_pass_to_player` for completeness and tests) and :func:`do_pass_to` does exactly what
the source does: it skips the dead get_pass_to_player call (no effect besides a stderr line).

The kick is ``Body_SmartKick(receive point, speed, speed * 0.96, 3)`` in PlayOn; when it fails
execute returns false (Body_KickOneStep is only the set-play fallback; the HoldBall / StopBall
headers the file includes are not used by Force_Pass).

Communication: execute then says a ``PassMessage`` (the agent config's use_communication is
on): receiver unum, receive point = the target + 1 m further along the kicker->target direction,
and the ball's next position and velocity as the ActionEffector predicts them after this kick.
Only ``Agent::doHeardPassReceive`` (reached through doDribble's doPreprocess) acts on it; we do
not model communication here.

Routes live in a (n, N_ROUTE_FIELDS) float array, columns ``R_*``.

World-model pieces: offsideLineX and ourDefenseLineX are read from the player record, where
:func:`hfo_sim.engine.strategy.update_lines` (librcsc WorldModel::updateJustBeforeDecision, with
its smoothing by last cycle's value) stores them once per cycle before the decision: the driver
must call it first. WorldModel::getPlayerNearestTo and existOpponentIn(Sector2D) are ported here.
``dirRangeCount`` reads the passer's per-direction counts (cycles since a 5-degree direction
was last in a view cone, up to 10; :mod:`hfo_sim.engine.vision`): lead and through passes
toward directions with max_count > 9 or ave_count > 3 are dropped ("low direction
accuracy"), and every route's score is scaled by 0.95 ** max_count toward its receive point.

Fullstate simplifications: posCount = velCount = 0, no ghosts: the receiver's velocity is
always used (base position = pos + vel / player_decay), virtual dashes are 0, pos_conf_rate 1.

Ported (bhv_force_pass.cpp unless noted):
- agent.cpp Agent::doPassTo              -> :func:`do_pass_to`
- Force_Pass::execute                    -> :func:`force_pass_execute`
- Force_Pass::get_best_pass              -> :func:`get_best_pass`
- Force_Pass::get_pass_to_player         -> :func:`get_pass_to_player`
- Force_Pass::create_routes              -> :func:`create_routes`
- Force_Pass::create_routes_to_player    -> :func:`create_routes_to_player`
- Force_Pass::create_direct_pass         -> :func:`create_direct_pass`
- Force_Pass::create_lead_pass           -> :func:`create_lead_pass`
- Force_Pass::create_through_pass        -> :func:`create_through_pass`
- Force_Pass::create_forced_pass         -> :func:`create_forced_pass`
- Force_Pass::verify_direct_pass         -> :func:`verify_direct_pass`
- Force_Pass::verify_through_pass        -> :func:`verify_through_pass`
- Force_Pass::evaluate_routes            -> :func:`evaluate_routes`
- Force_Pass::can_kick_by_one_step       -> :func:`can_kick_by_one_step`
- librcsc WorldModel::dirRangeCount                             -> :func:`hfo_sim.engine.vision.dir_range_count`

Units: metres, m/cycle, degrees.
"""

from __future__ import annotations

import math

import numpy as np

from hfo_sim.engine import params as P
from hfo_sim.engine.geom import (angle_diff, atan2_deg, calc_first_term_geom_series_last,
                                 calc_length_geom_series, dist, dist2, normalize_angle, polar, rotate)
from hfo_sim.engine.jit import alloc_kernel, kernel
from hfo_sim.engine.kicking import smart_kick
from hfo_sim.engine.vision import dir_range_count
from hfo_sim.engine.world import (is_kickable, is_opponent, is_teammate, player_angle_from_self, self_kick_rate,
                                  sorted_from)

# --- route record columns ------------------------------------------------------------------------
R_TYPE = 0        # DIRECT, LEAD or THROUGH
R_RECEIVER = 1    # receiver slot
R_X = 2           # receive point
R_Y = 3
R_SPEED = 4       # ball first speed
R_ONE_STEP = 5    # 1.0: one kick gives the first speed
R_SCORE = 6
N_ROUTE_FIELDS = 7

DIRECT = 1
LEAD = 2
THROUGH = 3

# --- Force_Pass constants ------------------------------------------------------------------------
_BALL_FINAL_DIST = P.BALL_SPEED_MAX / (1.0 - P.BALL_DECAY)       # inertia_final_distance(3.0, 0.94) = 50
MAX_DIRECT_PASS_DIST = 0.8 * _BALL_FINAL_DIST                      # 40
MAX_LEAD_PASS_DIST = 0.7 * _BALL_FINAL_DIST                        # 35
MAX_THROUGH_PASS_DIST = 0.9 * _BALL_FINAL_DIST                     # 45
SHRINKED_PITCH_MARGIN = 3.0                                        # shrinked_pitch: the pitch less 3 m
DIRECT_MIN_DIST = 6.0            # direct pass: receiver at least this far
DIRECT_END_SPEED = 1.5           # direct pass: ball speed at the receiver, first try ...
DIRECT_END_SPEED_MIN = 0.8       # ... lowered by 0.1 while above this
END_SPEED_STEP = 0.1
LEAD_MIN_DIST = 2.0
LEAD_RECEIVER_DASH_SPEED = 0.8
LEAD_MAX_ADD_ANGLE = 31.0        # lead pass: angles off the receiver below this ...
LEAD_MAX_COUNT = 5               # ... at most 5 steps
LEAD_MIN_ANGLE_STEP = 5.0
LEAD_END_SPEED = 1.2             # lead pass: end speed 1.2 - 0.11 * step ...
LEAD_END_SPEED_STEP = 0.11
LEAD_END_SPEED_MIN = 0.5         # ... lowered by 0.1 while above this
THROUGH_RECEIVER_DASH_SPEED = 1.0
THROUGH_MIN_DASH = 5.0
THROUGH_MAX_DASH = 25.0
THROUGH_DASH_INC = 4.0
THROUGH_DASH_LOOP = int(math.ceil((THROUGH_MAX_DASH - THROUGH_MIN_DASH) / THROUGH_DASH_INC)) + 1   # 6
THROUGH_MIN_ANGLE = -20.0
THROUGH_MAX_ANGLE = 20.0
THROUGH_ANGLE_INC = 10.0
THROUGH_ANGLE_LOOP = int(math.ceil(abs(THROUGH_MIN_ANGLE - THROUGH_MAX_ANGLE) / THROUGH_ANGLE_INC)) + 1   # 5
THROUGH_END_SPEED = 0.81
THROUGH_END_SPEED_MIN = 0.5
VERIFY_PLAYER_DASH_SPEED = 1.0
VERIFY_ON_TARGET_DIST2 = 3.0 * 3.0
VERIFY_ANGLE_THR = 100.0
VERIFY_LINE_BUF = 0.1
DIR_RANGE_WIDTH = 20.0           # dirRangeCount width (deg)
DIR_MAX_COUNT_THR = 9
DIR_AVE_COUNT_THR = 3
EVAL_OPP_DIST = 30.0
EVAL_OPP_RATE = 0.99
EVAL_X_DIFF = 30.0
EVAL_X_RATE = 0.98
EVAL_POS_CONF_RATE = 0.98
EVAL_DIR_CONF_RATE = 0.95
EVAL_OFFENSE_RATE = 0.98
EVAL_OFFENSE_MIN_Y = 5.0
EVAL_SECTOR_RADIUS = 10.0
EVAL_SECTOR_HALF_ANGLE = 45.0
EVAL_FRONT_SPACE_RATE = 0.95
EVAL_ONE_STEP_RATE = 1.2
EVAL_BASE_SCORE = 1000.0
KICK_THR_RATE = 0.96             # execute: Body_SmartKick(target, speed, speed * 0.96, 3)
KICK_MAX_STEP = 3
MESSAGE_TARGET_BUF = 1.0         # PassMessage: receive point 1 m beyond the target
ROUTES_PER_RECEIVER = 3 + 2 * LEAD_MAX_COUNT + THROUGH_DASH_LOOP * THROUGH_ANGLE_LOOP   # 43

# --- librcsc world-model constants ---------------------------------------------------------------
_THEIR_PENALTY_AREA_LINE_X = P.PITCH_HALF_LENGTH - P.PENALTY_AREA_LENGTH    # 36
_PENALTY_AREA_WIDTH = 2.0 * P.PENALTY_AREA_HALF_WIDTH                     # 40.32


def new_route_buffer(n_slots):
    """A scratch array for the route builders (Python side, e.g. for tests)."""
    return np.zeros((ROUTES_PER_RECEIVER * n_slots, N_ROUTE_FIELDS))


# --------------------------------------------------------------------------- world model

@kernel
def offside_line_x(f, k):
    """WorldModel::offsideLineX of player k: the value :func:`hfo_sim.engine.strategy.update_lines` stored this cycle."""
    return f.pl[k].their_defense_line_x


@kernel
def our_defense_line_x(f, k):
    """WorldModel::ourDefenseLineX of player k: the value :func:`hfo_sim.engine.strategy.update_lines` stored this cycle."""
    return f.pl[k].our_defense_line_x


@kernel
def _is_left_equal_of(a, b):
    """AngleDeg::isLeftEqualOf: b - a in [0, 180) modulo 360."""
    diff = b - a
    return (0.0 <= diff < 180.0) or diff < -180.0


@kernel
def _is_within(a, left, right):
    """AngleDeg::isWithin(left, right)."""
    if _is_left_equal_of(left, right):
        return _is_left_equal_of(left, a) and _is_left_equal_of(a, right)
    return _is_left_equal_of(a, right) or _is_left_equal_of(left, a)


@kernel
def _in_shrinked_pitch(x, y):
    """Rect2D::contains of Force_Pass's shrinked_pitch (the pitch less 3 m on every side)."""
    hx = P.PITCH_HALF_LENGTH - SHRINKED_PITCH_MARGIN
    hy = P.PITCH_HALF_WIDTH - SHRINKED_PITCH_MARGIN
    return -hx <= x <= hx and -hy <= y <= hy


# --------------------------------------------------------------------------- Force_Pass

@kernel
def can_kick_by_one_step(f, k, first_speed, target_angle):
    """Force_Pass::can_kick_by_one_step: kick_rate * max_power > |polar(first_speed, angle) - ball vel|."""
    vx, vy = polar(first_speed, target_angle)
    ax = vx - f.ball.vx
    ay = vy - f.ball.vy
    return self_kick_rate(f, k) * P.MAX_POWER > math.sqrt(ax * ax + ay * ay)


@kernel
def verify_direct_pass(f, k, tx, ty, target_dist, target_angle, first_speed):
    """Force_Pass::verify_direct_pass: no opponent within 3 m of the target or able to cut the line in time.

    Opponents more than 100 degrees off the pass as their ``angleFromSelf()`` gives it are
    ignored: that angle is always 0 (:func:`hfo_sim.engine.world.player_angle_from_self`), so
    every opponent is ignored when the pass points more than 100 degrees from +x. For
    the others, taken in the frame of the ball after one cycle, one between the start and
    the target fails the pass if its distance to the line less the kickable area and 0.1 is
    negative, or if it could cover that distance (1 m/cycle) before the ball passes it.
    """
    fvx, fvy = polar(first_speed, target_angle)
    next_speed = first_speed * P.BALL_DECAY
    virtual_dash = 0.0   # player_dash_speed * 0.8 * min(5, posCount) with posCount 0
    for j in range(f.pl.shape[0]):
        if not is_opponent(f, k, j):
            continue
        o = f.pl[j]
        if angle_diff(player_angle_from_self(f, k, j), target_angle) > VERIFY_ANGLE_THR:
            continue
        if dist2(o.x, o.y, tx, ty) < VERIFY_ON_TARGET_DIST2:
            return False
        rx, ry = rotate(o.x - f.ball.x - fvx, o.y - f.ball.y - fvy, -target_angle)
        if 0.0 < rx < target_dist:
            opp2line = abs(ry) - virtual_dash - P.KICKABLE_AREA - VERIFY_LINE_BUF
            if opp2line < 0.0:
                return False
            steps = calc_length_geom_series(next_speed, rx, P.BALL_DECAY)
            if steps < 0.0 or opp2line / VERIFY_PLAYER_DASH_SPEED < steps:
                return False
    return True


@kernel
def verify_through_pass(f, k, receiver_x, receiver_y, tx, ty, target_dist, target_angle, first_speed):
    """Force_Pass::verify_through_pass: the receiver must be nearer the target than every opponent, and no
    opponent may cut the line (as in :func:`verify_direct_pass`, without the angle filter).

    "Very aggressive" targets (far forward) relax the distance margin (0.8 x + 0.5 instead of
    1 x + 2). The goalie is ignored for targets off its area (|y| > penalty_area_width - 3, the
    full width as the source writes it, or x < 38).
    """
    fvx, fvy = polar(first_speed, target_angle)
    next_speed = first_speed * P.BALL_DECAY
    receiver_to_target = dist(receiver_x, receiver_y, tx, ty)
    offside = offside_line_x(f, k)
    bx = f.ball.x
    very_aggressive = False
    if tx > 28.0 and tx > bx + 20.0:
        very_aggressive = True
    elif tx > offside + 15.0 and tx > bx + 15.0:
        very_aggressive = True
    elif tx > 38.0 and tx > offside and abs(ty) < 14.0:
        very_aggressive = True
    dist_rate = 0.8 if very_aggressive else 1.0
    dist_buf = 0.5 if very_aggressive else 2.0
    virtual_dash = 0.0   # player_dash_speed * min(2, posCount) with posCount 0
    for j in range(f.pl.shape[0]):
        if not is_opponent(f, k, j):
            continue
        o = f.pl[j]
        if o.goalie:
            if abs(ty) > _PENALTY_AREA_WIDTH - 3.0 or tx < _THEIR_PENALTY_AREA_LINE_X + 2.0:
                continue
        opp_to_target = dist(o.x, o.y, tx, ty)
        if opp_to_target - virtual_dash < receiver_to_target * dist_rate + dist_buf:
            return False
        rx, ry = rotate(o.x - bx - fvx, o.y - f.ball.y - fvy, -target_angle)
        if 0.0 < rx < target_dist:
            opp2line = abs(ry) - virtual_dash - P.KICKABLE_AREA - VERIFY_LINE_BUF
            if opp2line < 0.0:
                return False
            steps = calc_length_geom_series(next_speed, rx, P.BALL_DECAY)
            if steps < 0.0 or opp2line / VERIFY_PLAYER_DASH_SPEED < steps:
                return False
    return True


@kernel
def _push(routes, n, kind, r, x, y, speed, one_step):
    if n >= routes.shape[0]:
        return n
    routes[n, R_TYPE] = kind
    routes[n, R_RECEIVER] = r
    routes[n, R_X] = x
    routes[n, R_Y] = y
    routes[n, R_SPEED] = speed
    routes[n, R_ONE_STEP] = 1.0 if one_step else 0.0
    routes[n, R_SCORE] = 0.0
    return n + 1


@kernel
def _receiver_base_pos(f, r):
    """The receiver's predicted position: pos + vel / player_decay * min(velCount + 1, 2) (velCount 0)."""
    p = f.pl[r]
    return p.x + p.vx / P.PLAYER_DECAY, p.y + p.vy / P.PLAYER_DECAY


@kernel
def _direct_first_speed(receiver_dist):
    """The first speed loop of create_direct_pass / create_forced_pass: end speed 1.5, lowered by 0.1 while > 0.8."""
    end_speed = DIRECT_END_SPEED
    first_speed = 100.0
    while True:
        first_speed = calc_first_term_geom_series_last(end_speed, receiver_dist, P.BALL_DECAY)
        if first_speed < P.BALL_SPEED_MAX:
            break
        end_speed -= END_SPEED_STEP
        if not end_speed > DIRECT_END_SPEED_MIN:
            break
    return first_speed


@kernel
def create_direct_pass(f, k, r, routes, n):
    """Force_Pass::create_direct_pass: up to three direct passes to receiver slot r; returns the new count.

    Receiver inside the pitch less 3 m, 6 to 40 m from the kicker and not deep in our half.
    (The source's back-pass test reads the receiver's ``angleFromSelf()``, always 0 in librcsc:
    within 40 degrees, so it never rejects; :func:`hfo_sim.engine.world.player_angle_from_self`.)
    The first speed makes the ball arrive at the receiver's predicted position with
    1.5 m/cycle (less if that needs more than 3.0). Then the same with first speed * decay at
    the receiver's distance, the angle turned by +/- the angle the kickable area subtends.
    """
    s = f.pl[k]
    rp = f.pl[r]
    if abs(rp.x) > P.PITCH_HALF_LENGTH - 3.0 or abs(rp.y) > P.PITCH_HALF_WIDTH - 3.0:
        return n
    d_self = dist(s.x, s.y, rp.x, rp.y)
    if d_self > MAX_DIRECT_PASS_DIST:
        return n
    if d_self < DIRECT_MIN_DIST:
        return n
    if rp.x < s.x + 5.0:
        # the back-pass test; angleFromSelf() is always 0 (world.player_angle_from_self), so it never rejects
        if abs(player_angle_from_self(f, k, r)) < 40.0 or (rp.x > our_defense_line_x(f, k) + 10.0 and rp.x > 0.0):
            pass
        else:
            return n
    if rp.x < -20.0:
        if rp.x > s.x + 13.0:
            pass
        elif rp.x > s.x + 5.0 and abs(rp.y) > 20.0 and abs(rp.y - s.y) < 20.0:
            pass
        else:
            return n
    bpx, bpy = _receiver_base_pos(f, r)
    relx = bpx - f.ball.x
    rely = bpy - f.ball.y
    receiver_dist = math.sqrt(relx * relx + rely * rely)
    receiver_angle = atan2_deg(rely, relx)
    first_speed = _direct_first_speed(receiver_dist)
    if first_speed > P.BALL_SPEED_MAX:
        return n
    if verify_direct_pass(f, k, bpx, bpy, receiver_dist, receiver_angle, first_speed):
        n = _push(routes, n, DIRECT, r, bpx, bpy, first_speed,
                  can_kick_by_one_step(f, k, first_speed, receiver_angle))
    kickable_angle_buf = 360.0 * (P.KICKABLE_AREA / (2.0 * math.pi * receiver_dist))
    first_speed *= P.BALL_DECAY
    for sign in (1.0, -1.0):
        angle_new = normalize_angle(receiver_angle + sign * kickable_angle_buf)
        dx, dy = polar(receiver_dist, angle_new)
        tx = f.ball.x + dx
        ty = f.ball.y + dy
        if verify_direct_pass(f, k, tx, ty, receiver_dist, angle_new, first_speed):
            n = _push(routes, n, DIRECT, r, tx, ty, first_speed,
                      can_kick_by_one_step(f, k, first_speed, angle_new))
    return n


@kernel
def create_lead_pass(f, k, r, routes, n):
    """Force_Pass::create_lead_pass: passes to points at the receiver's distance, turned off its direction.

    Receiver 2 to 35 m from the kicker, not far behind. Angles off the receiver's direction
    (from the ball) grow by max(5, the angle of a 2 m arc) while below 31 degrees, at most 5
    steps; at step c the ball should arrive with 1.2 - 0.11 c m/cycle (lowered by 0.1 while the
    first speed exceeds 3 and the receiver could not dash the arc of one step first). Each
    side (-, then +) is kept when the point is forward enough, inside the pitch less 3 m and
    :func:`verify_through_pass` accepts it (from the receiver's current position).
    """
    s = f.pl[k]
    rp = f.pl[r]
    d_self = dist(s.x, s.y, rp.x, rp.y)
    if d_self > MAX_LEAD_PASS_DIST:
        return n
    if d_self < LEAD_MIN_DIST:
        return n
    if rp.x < s.x - 15.0 and rp.x < 15.0:
        return n
    if rp.x < -10.0 and abs(rp.y - s.y) > 20.0:
        return n
    relx = rp.x - f.ball.x
    rely = rp.y - f.ball.y
    receiver_dist = math.sqrt(relx * relx + rely * rely)
    receiver_angle = atan2_deg(rely, relx)
    circum = 2.0 * receiver_dist * math.pi
    angle_step_abs = max(LEAD_MIN_ANGLE_STEP, 360.0 * (2.0 / circum))
    defense_line = our_defense_line_x(f, k)
    total_add_angle_abs = angle_step_abs
    count = 0
    while total_add_angle_abs < LEAD_MAX_ADD_ANGLE and count < LEAD_MAX_COUNT:
        dash_step = ((angle_step_abs / 360.0) * circum) / LEAD_RECEIVER_DASH_SPEED + 2.0
        end_speed = LEAD_END_SPEED - LEAD_END_SPEED_STEP * count
        first_speed = 100.0
        while True:
            first_speed = calc_first_term_geom_series_last(end_speed, receiver_dist, P.BALL_DECAY)
            if first_speed < P.BALL_SPEED_MAX:
                break
            ball_steps_to_target = calc_length_geom_series(first_speed, receiver_dist, P.BALL_DECAY)
            if dash_step < ball_steps_to_target:
                break
            end_speed -= END_SPEED_STEP
            if not end_speed > LEAD_END_SPEED_MIN:
                break
        if not first_speed > P.BALL_SPEED_MAX:
            for i in range(2):
                if i == 0:
                    target_angle = normalize_angle(receiver_angle - total_add_angle_abs)
                else:
                    target_angle = normalize_angle(receiver_angle + total_add_angle_abs)
                max_count, _, ave_count = dir_range_count(f, k, target_angle, DIR_RANGE_WIDTH)
                if max_count > DIR_MAX_COUNT_THR or ave_count > DIR_AVE_COUNT_THR:
                    continue
                dx, dy = polar(receiver_dist, target_angle)
                tx = f.ball.x + dx
                ty = f.ball.y + dy
                if tx < 0.0 and tx < s.x:
                    continue
                if tx < 0.0 and tx < rp.x - 3.0:
                    continue
                if tx < rp.x - 6.0:
                    continue
                if not _in_shrinked_pitch(tx, ty):
                    continue
                if tx < -10.0:
                    if tx < defense_line + 10.0:
                        continue
                    elif tx > s.x + 20.0 and abs(ty - s.y) < 20.0:
                        pass
                    elif tx > s.x + 5.0 and abs(ty - s.y) < 20.0:
                        pass
                    elif tx > defense_line + 20.0:
                        pass
                    else:
                        continue
                if verify_through_pass(f, k, rp.x, rp.y, tx, ty, receiver_dist, target_angle, first_speed):
                    n = _push(routes, n, LEAD, r, tx, ty, first_speed,
                              can_kick_by_one_step(f, k, first_speed, target_angle))
        total_add_angle_abs += angle_step_abs
        count += 1
    return n


@kernel
def create_through_pass(f, k, r, routes, n):
    """Force_Pass::create_through_pass: passes into the space in front of the receiver.

    Receiver onside (0.5 m behind the offside line), not behind the kicker by 10 m, within 35 m
    in y, not too far behind the lines (the source's "more than 135 degrees off straight ahead"
    test reads ``angleFromSelf()``, always 0, and never rejects). Targets:
    receiver + 5, 9, ..., 25 m along directions -20, -10, ..., 20 degrees, inside the pitch less
    3 m, 3 m ahead of the kicker, at most 45 m from the ball and farther from it than the
    dash; the ball must arrive (end speed from 0.81 down by 0.1) after the receiver could dash
    there at 1 m/cycle, and :func:`verify_through_pass` must accept.
    """
    s = f.pl[k]
    rp = f.pl[r]
    offside = offside_line_x(f, k)
    defense_line = our_defense_line_x(f, k)
    if rp.x > offside - 0.5:
        return n
    if rp.x < s.x - 10.0:
        return n
    if abs(rp.y - s.y) > 35.0:
        return n
    if defense_line < 0.0 and rp.x < defense_line - 15.0:
        return n
    if offside < 30.0 and rp.x < offside - 15.0:
        return n
    if abs(player_angle_from_self(f, k, r)) > 135.0:      # always 0 (world.player_angle_from_self)
        return n
    dash_angle = THROUGH_MIN_ANGLE
    for i in range(THROUGH_ANGLE_LOOP):
        bdx, bdy = polar(1.0, dash_angle)
        dash_dist = THROUGH_MIN_DASH
        for j in range(THROUGH_DASH_LOOP):
            tx = bdx * dash_dist + rp.x
            ty = bdy * dash_dist + rp.y
            ok = True
            if not _in_shrinked_pitch(tx, ty):
                ok = False
            elif tx < s.x + 3.0:
                ok = False
            if ok:
                relx = tx - f.ball.x
                rely = ty - f.ball.y
                target_dist = math.sqrt(relx * relx + rely * rely)
                target_angle = atan2_deg(rely, relx)
                max_count, _, ave_count = dir_range_count(f, k, target_angle, DIR_RANGE_WIDTH)
                if max_count > DIR_MAX_COUNT_THR or ave_count > DIR_AVE_COUNT_THR:
                    ok = False
                elif target_dist > MAX_THROUGH_PASS_DIST:
                    ok = False
                elif target_dist < dash_dist:
                    ok = False
            if ok:
                dash_step = dash_dist / THROUGH_RECEIVER_DASH_SPEED
                end_speed = THROUGH_END_SPEED
                first_speed = 100.0
                ball_steps_to_target = 100.0
                while True:
                    first_speed = calc_first_term_geom_series_last(end_speed, target_dist, P.BALL_DECAY)
                    if first_speed > P.BALL_SPEED_MAX:
                        end_speed -= END_SPEED_STEP
                    else:
                        ball_steps_to_target = calc_length_geom_series(first_speed, target_dist, P.BALL_DECAY)
                        if dash_step < ball_steps_to_target:
                            break
                        end_speed -= END_SPEED_STEP
                    if not end_speed > THROUGH_END_SPEED_MIN:
                        break
                if first_speed > P.BALL_SPEED_MAX or dash_step > ball_steps_to_target:
                    ok = False
                if ok and verify_through_pass(f, k, rp.x, rp.y, tx, ty, target_dist, target_angle, first_speed):
                    n = _push(routes, n, THROUGH, r, tx, ty, first_speed,
                              can_kick_by_one_step(f, k, first_speed, target_angle))
            dash_dist += THROUGH_DASH_INC
        dash_angle = normalize_angle(dash_angle + THROUGH_ANGLE_INC)
    return n


@kernel
def create_forced_pass(f, k, r, routes, n):
    """Force_Pass::create_forced_pass: the direct pass to the receiver's predicted position, unverified."""
    bpx, bpy = _receiver_base_pos(f, r)
    relx = bpx - f.ball.x
    rely = bpy - f.ball.y
    receiver_dist = math.sqrt(relx * relx + rely * rely)
    receiver_angle = atan2_deg(rely, relx)
    first_speed = _direct_first_speed(receiver_dist)
    return _push(routes, n, DIRECT, r, bpx, bpy, first_speed,
                 can_kick_by_one_step(f, k, first_speed, receiver_angle))


@kernel
def evaluate_routes(f, k, routes, n):
    """Force_Pass::evaluate_routes: score = 1000 * opp_dist_rate * x_diff_rate * pos_conf * dir_conf
    * offense_rate * front_space_rate (* 1.2 for a one-kick pass).

    opp_dist_rate = 0.99**max(0, 30 - nearest opponent's distance to the receive point),
    x_diff_rate = 0.98**max(0, 30 - (receive x - kicker x)), offense_rate =
    0.98**max(5, |receive y - ball y|), front_space_rate = 0.95 when an opponent stands within
    10 m of the receive point in the global directions -45..45 degrees. pos_conf is 1
    (fullstate: posCount 0); dir_conf = 0.95**max_count, the largest count (cycles since
    seen, 0 to 10) of the passer's 5-degree directions in the 20 degrees centred on the
    kicker->receive point direction (``dirRangeCount``).
    """
    s = f.pl[k]
    for i in range(n):
        rx = routes[i, R_X]
        ry = routes[i, R_Y]
        opp_dist = 100.0
        best2 = 40000.0
        found = False
        front = False
        for j in range(f.pl.shape[0]):
            if not is_opponent(f, k, j):
                continue
            o = f.pl[j]
            d2 = dist2(o.x, o.y, rx, ry)
            if d2 < best2:
                best2 = d2
                found = True
            if d2 <= EVAL_SECTOR_RADIUS * EVAL_SECTOR_RADIUS and _is_within(
                    atan2_deg(o.y - ry, o.x - rx), -EVAL_SECTOR_HALF_ANGLE, EVAL_SECTOR_HALF_ANGLE):
                front = True
        if found:
            opp_dist = math.sqrt(best2)
        opp_dist_rate = EVAL_OPP_RATE ** max(0.0, EVAL_OPP_DIST - opp_dist)
        x_diff_rate = EVAL_X_RATE ** max(0.0, EVAL_X_DIFF - (rx - s.x))
        receiver_move_rate = 1.0
        pos_conf_rate = EVAL_POS_CONF_RATE ** 0
        max_count, _, _ = dir_range_count(f, k, atan2_deg(ry - s.y, rx - s.x), DIR_RANGE_WIDTH)
        dir_conf_rate = EVAL_DIR_CONF_RATE ** max_count
        offense_rate = EVAL_OFFENSE_RATE ** max(EVAL_OFFENSE_MIN_Y, abs(ry - f.ball.y))
        front_space_rate = EVAL_FRONT_SPACE_RATE if front else 1.0
        score = EVAL_BASE_SCORE
        score *= opp_dist_rate
        score *= x_diff_rate
        score *= receiver_move_rate
        score *= pos_conf_rate
        score *= dir_conf_rate
        score *= offense_rate
        score *= front_space_rate
        if routes[i, R_ONE_STEP] > 0.0:
            score *= EVAL_ONE_STEP_RATE
        routes[i, R_SCORE] = score


@kernel
def _receiver_ok(f, k, r):
    """The receiver filter of create_routes / create_routes_to_player."""
    t = f.pl[r]
    if t.goalie and t.x < -22.0:
        return False
    # posCount() > 3: never under fullstate
    if t.x > offside_line_x(f, k) + 1.0:
        return False
    if t.x < f.ball.x - 25.0:
        return False
    return True


@kernel
def _routes_for(f, k, r, routes, n):
    n = create_direct_pass(f, k, r, routes, n)
    n = create_lead_pass(f, k, r, routes, n)
    if f.pl[k].x > offside_line_x(f, k) - 20.0:
        n = create_through_pass(f, k, r, routes, n)
    return n


@alloc_kernel
def create_routes(f, k, routes):
    """Force_Pass::create_routes: the routes to every eligible teammate (teammatesFromSelf order), scored."""
    s = f.pl[k]
    mates = np.empty(f.pl.shape[0], dtype=np.int64)
    n_mates = sorted_from(f, k, s.x, s.y, False, mates)
    n = 0
    for m in range(n_mates):
        r = mates[m]
        if not _receiver_ok(f, k, r):
            continue
        n = _routes_for(f, k, r, routes, n)
    evaluate_routes(f, k, routes, n)
    return n


@kernel
def create_routes_to_player(f, k, r, routes):
    """Force_Pass::create_routes_to_player: the routes to teammate slot r only, scored."""
    n = 0
    if not _receiver_ok(f, k, r):
        return 0
    n = _routes_for(f, k, r, routes, n)
    evaluate_routes(f, k, routes, n)
    return n


@kernel
def _max_route(routes, n):
    """std::max_element with PassRouteScoreComp (lhs.score < rhs.score): the first route of the highest score."""
    best = 0
    for i in range(1, n):
        if routes[best, R_SCORE] < routes[i, R_SCORE]:
            best = i
    return best


@alloc_kernel
def get_best_pass(f, k):
    """Force_Pass::get_best_pass: (found, receive x, receive y, first speed, receiver slot) of the best route.

    Choice: the once-per-cycle static cache is not modelled (one call per cycle in HFO).
    """
    routes = np.empty((ROUTES_PER_RECEIVER * f.pl.shape[0], N_ROUTE_FIELDS))
    n = create_routes(f, k, routes)
    if n == 0:
        return False, 0.0, 0.0, 0.0, -1
    b = _max_route(routes, n)
    return True, routes[b, R_X], routes[b, R_Y], routes[b, R_SPEED], int(routes[b, R_RECEIVER])


@alloc_kernel
def get_pass_to_player(f, k, receiver_slot):
    """Force_Pass::get_pass_to_player: the best route to ``receiver_slot`` (forced direct pass if none).

    Returns (found, receive x, receive y, first speed). The source keeps this result in
    function-local statics that nothing reads (see the module docstring); do_pass_to does not
    use it. A receiver behind x = -10 (or not a teammate) gives nothing.
    """
    if not is_teammate(f, k, receiver_slot) or not f.pl[receiver_slot].x > -10.0:
        return False, 0.0, 0.0, 0.0
    routes = np.empty((ROUTES_PER_RECEIVER + 1, N_ROUTE_FIELDS))
    n = create_routes_to_player(f, k, receiver_slot, routes)
    if n == 0:
        n = create_forced_pass(f, k, receiver_slot, routes, 0)
        evaluate_routes(f, k, routes, n)
    b = _max_route(routes, n)
    return True, routes[b, R_X], routes[b, R_Y], routes[b, R_SPEED]


@kernel
def force_pass_execute(f, k):
    """Force_Pass::execute in PlayOn: Body_SmartKick(best route's point, speed, speed * 0.96, 3).

    False when the ball is not kickable, no route exists or the kick fails (PlayOn has no
    one-step fallback). The PassMessage it would say is not modelled (module docstring).
    """
    if not is_kickable(f, k):
        return False
    found, tx, ty, speed, receiver = get_best_pass(f, k)
    if not found:
        return False
    return smart_kick(f, k, tx, ty, speed, speed * KICK_THR_RATE, KICK_MAX_STEP)


@kernel
def do_pass_to(f, k, receiver_slot):
    """Agent::doPassTo (LARG/HFO src/agent.cpp): the PASS action.

    ``receiver_slot`` has no effect: the source's get_pass_to_player result is discarded and
    Force_Pass::execute passes along the best route to any teammate (module docstring).
    True when execute succeeded or the body collided with the ball last cycle
    (SelfObject::collidesWithBall from sense_body).
    """
    if force_pass_execute(f, k):
        return True
    return bool(f.pl[k].collided_ball)
