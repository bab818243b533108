"""librcsc's basic body movements as numba kernels: turn to a point / angle / the ball, stop, go to a point.

Each function is one librcsc ``SoccerBehavior::execute`` of the acting player ``k``
of field ``f``: it writes the body command it chooses with
:func:`hfo_sim.engine.world.command_turn` / :func:`~hfo_sim.engine.world.command_dash`
(a later command in the same cycle replaces an earlier one, as in librcsc) and returns
what ``execute()`` returns. The player knows everything exactly (fullstate), so the
``posValid()`` / ``faceValid()`` / ``velValid()`` guards of the source always pass.
Neck, view and arm actions do not exist here (no effect under fullstate): the
``Bhv_BodyNeckTo*`` / ``Bhv_NeckBodyTo*`` ports keep only their body command.

The ball's velocity is the one the agent believes (zero when an opponent controls the
ball, :func:`hfo_sim.engine.strategy.wm_ball_velocity`); the agents' player-type model
has a top speed of 1.2 and no extra stamina (``params.AGENT_*``).

Units: metres, cycles, m/cycle, degrees (librcsc ``AngleDeg``, [-180, 180]), dash power
-100..100. The frame is the agent's own (librcsc: our goal at x = -52.5; the defense
runs on the mirrored field of :mod:`hfo_sim.engine.frame`).

Ported (librcsc as HFO pins it, ``rcsc/action/``):

- ``basic_actions.cpp``: Body_TurnToAngle::execute → :func:`turn_to_angle`,
  Body_TurnToPoint::execute → :func:`turn_to_point`, Body_TurnToBall::execute →
  :func:`turn_to_ball`, Bhv_BodyNeckToPoint / Bhv_BodyNeckToBall →
  :func:`body_neck_to_point` / :func:`body_neck_to_ball`, Bhv_NeckBodyToPoint /
  Bhv_NeckBodyToBall → :func:`neck_body_to_point` / :func:`neck_body_to_ball`;
- ``body_stop_dash.cpp``: Body_StopDash::execute → :func:`stop_dash`;
- ``body_go_to_point2010.cpp`` (``Body_GoToPoint`` is a typedef of it): execute,
  checkGoalPost, doAdjustDash, doTurn, doDash → :func:`go_to_point`.
"""

from __future__ import annotations

import math

from hfo_sim.engine import params as P
from hfo_sim.engine.geom import (DEG2RAD, RAD2DEG, atan2_deg, calc_first_term_geom_series, inertia_n_step_point,
                                 is_left_of, normalize_angle)
from hfo_sim.engine.jit import kernel
from hfo_sim.engine.player_type import (dash_dir_rate, discretize_dash_angle, effective_turn, player_inertia_point,
                                        safety_dash_power, stamina_simulate_dash)
from hfo_sim.engine.strategy import wm_ball_velocity
from hfo_sim.engine.world import command_dash, command_turn

# --- constants of the source ------------------------------------------------------------------
# the dash directions librcsc's omni-directional loops try: dash_angle_step = max(15, 45) = 45 and,
# since min_dash_angle = -180 and max_dash_angle = 180 are not inside (-180, 180), the loop runs
# dir = 45 * int(-180 / 45) = -180 while dir < 45 * int(180 / 45) - 1 = 179: -180, -135, ..., 135
DASH_DIR_STEP = max(15.0, P.DASH_ANGLE_STEP)
DASH_DIR_MIN = DASH_DIR_STEP * int(-180.0 / DASH_DIR_STEP)
DASH_DIR_MAX = DASH_DIR_STEP * int(180.0 / DASH_DIR_STEP) - 1.0
N_DASH_DIRS = int(math.ceil((DASH_DIR_MAX - DASH_DIR_MIN) / DASH_DIR_STEP))     # 8

RECOVER_DEC_THR_VALUE = P.RECOVER_DEC_THR * P.STAMINA_MAX      # ServerParam::recoverDecThrValue(), 2400

# Body_GoToPoint2010 (anonymous namespace of body_go_to_point2010.cpp)
GTP_ADJUSTABLE_DIST = 1.0         # adjustable_dist: omni-dash adjustment within dist_thr + 1 m of the target
GTP_ILLEGAL_POWER = -65535.0      # ILLEGAL_POWER
GTP_ADJUST_MAX_CYCLE = 3          # doAdjustDash simulates at most 3 dashes
GTP_ADJUST_MAX_DIR = 100.0        # doAdjustDash ignores dash directions beyond +-100 deg
GTP_BACK_MAX_DIST = 2.0           # doTurn: back dash only for targets nearer than 2 m ...
GTP_BACK_STAMINA_MARGIN = 500.0   # ... and with stamina above recoverDecThrValue + 500
# Body_GoToPoint2010 constructor defaults
GTP_DEFAULT_DASH_SPEED = -1.0
GTP_DEFAULT_CYCLE = 100
GTP_DEFAULT_DIR_THR = 15.0

# checkGoalPost: the posts of our goal (x = -52.5)
_POST_X = -P.PITCH_HALF_LENGTH + P.GOAL_POST_RADIUS
_POST_Y = P.GOAL_HALF_WIDTH + P.GOAL_POST_RADIUS
_POST_COLLISION_DIST = P.PLAYER_SIZE + P.GOAL_POST_RADIUS + 0.2
_LINE_EPS = 1.0e-6                # Circle2D::EPSILON
_SEGMENT_CALC_ERROR = 1.0e-9      # Segment2D::CALC_ERROR


# --------------------------------------------------------------------------- turns

@kernel
def turn_to_angle(f, k, angle):
    """Body_TurnToAngle::execute (librcsc rcsc/action/basic_actions.cpp): turn the body toward ``angle`` (global, deg).

    One turn command asking for ``angle - body`` (clipped by what one turn can give at
    the current speed, PlayerAgent::doTurn). Returns True.
    """
    command_turn(f, k, normalize_angle(angle - f.pl[k].body))
    return True


@kernel
def turn_to_point(f, k, tx, ty, cycle=1):
    """Body_TurnToPoint::execute (librcsc rcsc/action/basic_actions.cpp): face (tx, ty) as seen from where inertia
    carries the player in ``cycle`` cycles (default 1, the constructor's).

    The turn asks for the whole angle greedily (one command; the server's inertia limits
    it). Returns False when the body already points within 1 degree, else True.
    """
    p = f.pl[k]
    mx, my = player_inertia_point(p.x, p.y, p.vx, p.vy, cycle)
    rel = normalize_angle(atan2_deg(ty - my, tx - mx) - p.body)
    command_turn(f, k, rel)
    return not abs(rel) < 1.0


@kernel
def turn_to_ball(f, k, cycle=1):
    """Body_TurnToBall::execute (librcsc rcsc/action/basic_actions.cpp): Body_TurnToPoint(ball in ``cycle``, cycle)."""
    b = f.ball
    vx, vy = wm_ball_velocity(f, k)
    bx, by = inertia_n_step_point(b.x, b.y, vx, vy, cycle, P.BALL_DECAY)
    return turn_to_point(f, k, bx, by, cycle)


@kernel
def body_neck_to_point(f, k, tx, ty):
    """Bhv_BodyNeckToPoint::execute (librcsc rcsc/action/basic_actions.cpp), body part: turn toward (tx, ty).

    Seen from the next position (pos + vel); whether the source calls Body_TurnToPoint
    (when one turn suffices) or doTurn (otherwise), the command is the same turn toward
    the point; the neck action it adds does not exist here. Returns True.
    """
    p = f.pl[k]
    rel = normalize_angle(atan2_deg(ty - (p.y + p.vy), tx - (p.x + p.vx)) - p.body)
    command_turn(f, k, rel)
    return True


@kernel
def body_neck_to_ball(f, k):
    """Bhv_BodyNeckToBall::execute (librcsc rcsc/action/basic_actions.cpp): Bhv_BodyNeckToPoint(ball pos + vel)."""
    b = f.ball
    vx, vy = wm_ball_velocity(f, k)
    return body_neck_to_point(f, k, b.x + vx, b.y + vy)


@kernel
def neck_body_to_point(f, k, tx, ty, angle_buf=0.0):
    """Bhv_NeckBodyToPoint::execute (librcsc rcsc/action/basic_actions.cpp), body part.

    If the neck alone could face the point (relative angle within the neck range
    narrowed by ``angle_buf``) the body does not turn (doTurn(0)); otherwise the body
    turns toward it. Returns True.
    """
    p = f.pl[k]
    buf = min(max(angle_buf, 0.0), 180.0)
    rel = normalize_angle(atan2_deg(ty - (p.y + p.vy), tx - (p.x + p.vx)) - p.body)
    if P.MIN_NECK_ANGLE + buf < rel < P.MAX_NECK_ANGLE - buf:
        command_turn(f, k, 0.0)
    else:
        command_turn(f, k, rel)
    return True


@kernel
def neck_body_to_ball(f, k, angle_buf=0.0):
    """Bhv_NeckBodyToBall::execute (librcsc rcsc/action/basic_actions.cpp): Bhv_NeckBodyToPoint(ball pos + vel)."""
    b = f.ball
    vx, vy = wm_ball_velocity(f, k)
    return neck_body_to_point(f, k, b.x + vx, b.y + vy, angle_buf)


# --------------------------------------------------------------------------- stop

@kernel
def stop_dash(f, k, save_recovery):
    """Body_StopDash::execute (librcsc rcsc/action/body_stop_dash.cpp): the one dash that leaves the least speed.

    Tries the 8 dash directions (-180, -135, ..., 135 deg relative to the body) with the
    power that cancels the velocity along each (normalised to -100..100 and, with
    ``save_recovery``, reduced to keep stamina above the recovery threshold), keeps the
    smallest resulting speed (first one on ties). Returns False **without a command**
    when the best power is below 1 (the source does so too), else dashes and returns True.
    """
    p = f.pl[k]
    rate = p.effort * P.DASH_POWER_RATE
    best_dir = -360.0
    best_speed = 100.0
    best_power = 0.0
    for i in range(N_DASH_DIRS):
        d = DASH_DIR_MIN + DASH_DIR_STEP * i
        dash_rate = rate * dash_dir_rate(d)
        dash_angle = normalize_angle(p.body + discretize_dash_angle(min(max(d, P.MIN_DASH_ANGLE), P.MAX_DASH_ANGLE)))
        a = dash_angle * DEG2RAD
        c = math.cos(a)
        s = math.sin(a)
        rel_vx = c * p.vx + s * p.vy
        power = -rel_vx / dash_rate
        power = min(max(power, P.MIN_DASH_POWER), P.MAX_DASH_POWER)
        if save_recovery:
            power = safety_dash_power(p.stamina, p.capacity, power)
        rvx = p.vx + power * dash_rate * c
        rvy = p.vy + power * dash_rate * s
        speed = math.sqrt(rvx * rvx + rvy * rvy)
        if speed < best_speed:
            best_dir = d
            best_speed = speed
            best_power = power
    if best_dir == -360.0:
        return False
    if abs(best_power) < 1.0:
        return False
    command_dash(f, k, best_power, best_dir)
    return True


# --------------------------------------------------------------------------- go to point

@kernel
def _segment_contains(px, py, ox, oy, tx, ty):
    """Segment2D::contains: p inside the box spanned by the segment's ends."""
    return (px - ox) * (px - tx) <= _SEGMENT_CALC_ERROR and (py - oy) * (py - ty) <= _SEGMENT_CALC_ERROR


@kernel
def _quadratic(a, b, c):
    """QUADRATIC_FOMULA (rcsc/geom/circle_2d.cpp): (n_sol, sol1, sol2); a tiny discriminant counts as one root."""
    d = b * b - 4.0 * a * c
    if abs(d) < 1.0e-5:
        return 1, -b / (2.0 * a), 0.0
    if d < 0.0:
        return 0, 0.0, 0.0
    d = math.sqrt(d)
    return 2, (-b + d) / (2.0 * a), (-b - d) / (2.0 * a)


@kernel
def circle_segment_intersections(cx, cy, r, ox, oy, tx, ty):
    """Circle2D::intersection(Segment2D) (rcsc/geom/circle_2d.cpp): how many points of the segment lie on the circle."""
    # Segment2D::line(): Line2D(origin, terminal)
    la = -(ty - oy)
    lb = tx - ox
    lc = -la * ox - lb * oy
    if abs(la) < _LINE_EPS:
        if abs(lb) < _LINE_EPS:
            return 0
        n, x1, x2 = _quadratic(1.0, -2.0 * cx, cx * cx + (lc / lb + cy) ** 2 - r * r)
        y1 = -lc / lb
        s1x, s1y, s2x, s2y = x1, y1, x2, y1
    else:
        m = lb / la
        d = lc / la
        n, y1, y2 = _quadratic(1.0 + m * m, 2.0 * (-cy + (d + cx) * m), (d + cx) ** 2 + cy * cy - r * r)
        s1x = -(lb * y1 + lc) / la
        s1y = y1
        s2x = -(lb * y2 + lc) / la
        s2y = y2
    if n > 1 and not _segment_contains(s2x, s2y, ox, oy, tx, ty):
        n -= 1
    if n > 0 and not _segment_contains(s1x, s1y, ox, oy, tx, ty):
        s1x, s1y = s2x, s2y
        n -= 1
    return n


@kernel
def _gtp_check_goal_post(f, k, tx, ty):
    """Body_GoToPoint2010::checkGoalPost: a target whose path meets a post of our goal moves beside the post.

    Quirk kept: the source compares the *squared* distance to the nearest post with
    ``collision_dist + real_speed_max + 0.5`` (so it acts only within ~1.4 m of a post).
    """
    p = f.pl[k]
    dl = (p.x - _POST_X) ** 2 + (p.y + _POST_Y) ** 2
    dr = (p.x - _POST_X) ** 2 + (p.y - _POST_Y) ** 2
    if dl < dr:
        post_x = _POST_X
        post_y = -_POST_Y
    else:
        post_x = _POST_X
        post_y = _POST_Y
    dist_post = min(dl, dr)
    if dist_post > _POST_COLLISION_DIST + P.REAL_SPEED_MAX + 0.5:
        return tx, ty
    if circle_segment_intersections(post_x, post_y, _POST_COLLISION_DIST, p.x, p.y, tx, ty) == 0:
        return tx, ty
    post_angle = atan2_deg(post_y - p.y, post_x - p.x)
    if is_left_of(post_angle, p.body):
        a = (post_angle + 90.0) * DEG2RAD
    else:
        a = (post_angle - 90.0) * DEG2RAD
    return post_x + (_POST_COLLISION_DIST + 0.1) * math.cos(a), post_y + (_POST_COLLISION_DIST + 0.1) * math.sin(a)


@kernel
def _gtp_adjust_dash(f, k, tx, ty, dist_thr, max_dash_power, cycle, save_recovery, dir_thr):
    """Body_GoToPoint2010::doAdjustDash: an omni-directional dash when the target is near but off to the side.

    Only when the target is within dist_thr + 1 m of the inertia point, more than dist_thr
    to the side and more than dir_thr off the body direction. Tries dashes at +-45 and
    +-90 deg (directions within 90 deg of the target), simulating up to min(3, cycle)
    dashes of the power that would reach the target; keeps the direction that ends within
    dist_thr, preferring the nearest end (then fewer dashes or more stamina when the end
    is within 0.1 m or ties the best within 1 mm). Quirk kept: the simulation starts from
    the inertia point after ``cycle`` cycles and still adds the initial velocity.
    Returns True when it dashed.
    """
    p = f.pl[k]
    ix, iy = player_inertia_point(p.x, p.y, p.vx, p.vy, cycle)
    rx = tx - ix
    ry = ty - iy
    if rx * rx + ry * ry > (dist_thr + GTP_ADJUSTABLE_DIST) ** 2:
        return False
    a = -p.body * DEG2RAD
    c = math.cos(a)
    s = math.sin(a)
    trx = c * rx - s * ry
    try_ = s * rx + c * ry
    if abs(try_) < dist_thr:
        return False
    target_angle = atan2_deg(try_, trx)
    if abs(target_angle) < dir_thr:
        return False
    rvx = c * p.vx - s * p.vy
    rvy = s * p.vx + c * p.vy
    rate = p.effort * P.DASH_POWER_RATE
    max_cycle = min(GTP_ADJUST_MAX_CYCLE, cycle)
    best_dir = -360.0
    best_dist = 1000000.0
    best_cycle = 1000
    best_power = 0.0
    best_stamina = 0.0
    for i in range(N_DASH_DIRS):
        d = DASH_DIR_MIN + DASH_DIR_STEP * i
        if abs(d) < 0.5:
            continue
        if abs(d) > GTP_ADJUST_MAX_DIR:
            continue
        dash_angle = discretize_dash_angle(min(max(d, P.MIN_DASH_ANGLE), P.MAX_DASH_ANGLE))
        if abs(normalize_angle(dash_angle - target_angle)) > 90.0:
            continue
        dash_rate = rate * dash_dir_rate(d)
        da = dash_angle * DEG2RAD
        dc = math.cos(da)
        ds = math.sin(da)
        stamina = p.stamina
        effort = p.effort
        recovery = p.recovery
        capacity = p.capacity
        first_power = GTP_ILLEGAL_POWER
        mx, my = inertia_n_step_point(0.0, 0.0, rvx, rvy, cycle, P.PLAYER_DECAY)
        vx = rvx
        vy = rvy
        n = 0
        while n < max_cycle:
            qx = trx - mx
            qy = try_ - my
            req_x = dc * qx + ds * qy             # rotated by -dash_angle
            required_x_accel = calc_first_term_geom_series(req_x, P.PLAYER_DECAY, cycle - n)
            if required_x_accel < 0.01:
                break
            required_power = required_x_accel / dash_rate
            if save_recovery:
                available = max(0.0, stamina - RECOVER_DEC_THR_VALUE - 1.0)
            else:
                available = stamina + P.AGENT_EXTRA_STAMINA
            power = min(available, max_dash_power)
            power = min(power, required_power)
            power = min(power, P.MAX_DASH_POWER)
            if n == 0:
                first_power = power
            vx += power * dash_rate * dc
            vy += power * dash_rate * ds
            mx += vx
            my += vy
            vx *= P.PLAYER_DECAY
            vy *= P.PLAYER_DECAY
            stamina, effort, recovery, capacity = stamina_simulate_dash(stamina, effort, recovery, capacity, power)
            n += 1
        if first_power == GTP_ILLEGAL_POWER:
            continue
        last_dist = math.sqrt((trx - mx) ** 2 + (try_ - my) ** 2)
        if last_dist < dist_thr:
            update = False
            if last_dist < 0.1 or abs(last_dist - best_dist) < 0.001:
                if n < best_cycle or stamina > best_stamina:
                    update = True
            elif last_dist < best_dist:
                update = True
            if update:
                best_dir = d
                best_dist = last_dist
                best_cycle = n
                best_power = first_power
                best_stamina = stamina
    if best_dir != -360.0:
        command_dash(f, k, best_power,
                     discretize_dash_angle(min(max(best_dir, P.MIN_DASH_ANGLE), P.MAX_DASH_ANGLE)))
        return True
    return False


@kernel
def _gtp_turn(f, k, tx, ty, dist_thr, cycle, dir_thr):
    """Body_GoToPoint2010::doTurn: turn when the target lies outside the cone asin(dist_thr / dist) (at least dir_thr).

    A target nearer than 2 m more than 90 deg (and more than one turn) behind, with
    stamina above 2900, switches to back-dash mode (turn the back toward it). Returns
    (turned, back_mode).
    """
    p = f.pl[k]
    ix, iy = player_inertia_point(p.x, p.y, p.vx, p.vy, cycle)
    rx = tx - ix
    ry = ty - iy
    target_dist = math.sqrt(rx * rx + ry * ry)
    max_turn = effective_turn(P.MAX_MOMENT, math.sqrt(p.vx * p.vx + p.vy * p.vy))
    turn_moment = normalize_angle(atan2_deg(ry, rx) - p.body)
    back_mode = False
    if (abs(turn_moment) > max_turn and abs(turn_moment) > 90.0 and target_dist < GTP_BACK_MAX_DIST
            and p.stamina > RECOVER_DEC_THR_VALUE + GTP_BACK_STAMINA_MARGIN):
        rate = p.effort * P.DASH_POWER_RATE
        effective_power = P.MAX_DASH_POWER * rate
        effective_back_power = P.MIN_DASH_POWER * rate
        if abs(effective_back_power) > abs(effective_power) * 0.75:
            back_mode = True
            turn_moment = normalize_angle(turn_moment + 180.0)
    turn_thr = 180.0
    if dist_thr < target_dist:
        turn_thr = _asin_deg(dist_thr / target_dist)
    turn_thr = max(dir_thr, turn_thr)
    if abs(turn_moment) < turn_thr:
        return False, back_mode
    command_turn(f, k, turn_moment)
    return True, back_mode


@kernel
def _gtp_dash(f, k, tx, ty, max_dash_power, dash_speed, cycle, save_recovery, back_mode):
    """Body_GoToPoint2010::doDash: the dash whose speed, coasting afterwards, covers the distance in ``cycle`` cycles.

    The first speed of the geometric series (capped at player_speed_max and, when
    dash_speed > 0, at dash_speed) minus the current velocity along the accel direction;
    no dash when that is below 0.05. Power capped at max_dash_power, negated in back
    mode, normalised, and with ``save_recovery`` reduced to keep stamina above the
    recovery threshold. Returns True when it dashed.
    """
    p = f.pl[k]
    ix, iy = player_inertia_point(p.x, p.y, p.vx, p.vy, cycle)
    accel_angle = p.body + 180.0 if back_mode else p.body
    a = -accel_angle * DEG2RAD
    c = math.cos(a)
    s = math.sin(a)
    rel_x = c * (tx - ix) - s * (ty - iy)
    first_speed = calc_first_term_geom_series(rel_x, P.PLAYER_DECAY, cycle)
    first_speed = min(max(first_speed, -P.AGENT_PLAYER_SPEED_MAX), P.AGENT_PLAYER_SPEED_MAX)
    if dash_speed > 0.0:
        if first_speed > 0.0:
            first_speed = min(first_speed, dash_speed)
        else:
            first_speed = max(first_speed, -dash_speed)
    rel_vx = c * p.vx - s * p.vy
    required_accel = first_speed - rel_vx
    if abs(required_accel) < 0.05:
        return False
    power = required_accel / (p.effort * P.DASH_POWER_RATE)
    power = min(power, max_dash_power)
    if back_mode:
        power = -power
    power = min(max(power, P.MIN_DASH_POWER), P.MAX_DASH_POWER)
    if save_recovery:
        power = safety_dash_power(p.stamina, p.capacity, power)
    command_dash(f, k, power, 0.0)
    return True


@kernel
def _asin_deg(sine):
    """AngleDeg::asin_deg: arcsine in degrees, the argument clipped to [-1, 1]."""
    if sine >= 1.0:
        return 90.0
    if sine <= -1.0:
        return -90.0
    return math.asin(sine) * RAD2DEG


@kernel
def go_to_point(f, k, tx, ty, dist_thr, max_dash_power, dash_speed=GTP_DEFAULT_DASH_SPEED,
                cycle=GTP_DEFAULT_CYCLE, save_recovery=True, dir_thr=GTP_DEFAULT_DIR_THR):
    """Body_GoToPoint2010::execute (librcsc rcsc/action/body_go_to_point2010.cpp; Body_GoToPoint is its typedef).

    Go toward (tx, ty) (global, m) until the point where inertia would carry the player in
    ``cycle`` cycles lies within ``dist_thr`` of it. Arguments and defaults as the
    constructor's: ``max_dash_power`` (its absolute value is used), ``dash_speed`` = -1
    (no speed cap; > 0 caps the first speed), ``cycle`` = 100 (the cycles the dash is
    planned over: the default plans to arrive and stop), ``save_recovery`` = True (keep
    stamina above the recovery-decrease threshold), ``dir_thr`` = 15 deg (the smallest
    turn it bothers with).

    Order as the source: already there → a dummy doTurn(0) and False; the target
    beside a post of our goal is moved around it (checkGoalPost); a side-step
    omni-directional dash when the target is within dist_thr + 1 m but off to the side
    (doAdjustDash); a turn when the target is outside the allowed cone, with back-dash
    mode for a near target behind (doTurn); else the dash (doDash); if nothing applies,
    a dummy doTurn(0) and False. max_dash_power < 0.1 or |dash_speed| < 0.001 → doTurn(0)
    and False. Returns True when it turned or dashed toward the target.

    Choice: the pinned source's constructor has no omni-dash distance or back-dash
    switch (later librcsc versions add them): the omni-dash window is the fixed 1 m
    (``GTP_ADJUSTABLE_DIST``) and back dash is decided inside doTurn as in the source.
    """
    max_dash_power = abs(max_dash_power)
    if abs(max_dash_power) < 0.1 or abs(dash_speed) < 0.001:
        command_turn(f, k, 0.0)
        return False
    p = f.pl[k]
    ix, iy = player_inertia_point(p.x, p.y, p.vx, p.vy, cycle)
    if math.sqrt((tx - ix) ** 2 + (ty - iy) ** 2) < dist_thr:
        command_turn(f, k, 0.0)
        return False
    tx, ty = _gtp_check_goal_post(f, k, tx, ty)
    if _gtp_adjust_dash(f, k, tx, ty, dist_thr, max_dash_power, cycle, save_recovery, dir_thr):
        return True
    turned, back_mode = _gtp_turn(f, k, tx, ty, dist_thr, cycle, dir_thr)
    if turned:
        return True
    if _gtp_dash(f, k, tx, ty, max_dash_power, dash_speed, cycle, save_recovery, back_mode):
        return True
    command_turn(f, k, 0.0)
    return False
