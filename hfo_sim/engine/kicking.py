"""librcsc's kicking actions: smart kick, one-step kick, stop, hold and clear the ball (numba kernels).

Each function ports one librcsc ``Body_*::execute`` (``rcsc/action/``) for the player
in slot ``k``: it writes the body command librcsc's PlayerAgent would send this cycle
(:func:`hfo_sim.engine.world.command_kick` with the power and the direction relative
to the body exactly as ``PlayerAgent::doKick`` gets them, or ``command_turn``) and
returns the bool ``execute()`` returns.

Ported (source file::function -> here):

- body_smart_kick.cpp::Body_SmartKick::execute -> :func:`smart_kick` (:func:`smart_kick_carry`)
- body_kick_one_step.cpp::Body_KickOneStep::execute -> :func:`kick_one_step`
- body_kick_one_step.cpp::Body_KickOneStep::get_max_possible_vel -> :func:`max_possible_vel`
- body_stop_ball.cpp::Body_StopBall::execute, calcAccel -> :func:`stop_ball`, :func:`_stop_ball_accel`
- body_hold_ball2008.cpp::Body_HoldBall2008::execute, keepReverse, turnToPoint, keepFront,
  avoidOpponent, searchKeepPoint, createKeepPoints, evaluateKeepPoints, evaluateKeepPoint
  -> :func:`hold_ball` and the ``_hold_*`` kernels
- basic_actions.cpp::Body_TurnToPoint::execute -> :func:`turn_to_point`
- body_clear_ball2009.cpp::Body_ClearBall2009::execute, get_clear_course(_recursive),
  get_free_angle, get_minimum_evaluation -> :func:`clear_ball`, :func:`clear_course`

Units: metres, m/cycle, degrees. The field ``f`` is in the acting player's own frame
(:mod:`hfo_sim.engine.frame`: their goal at x = +52.5, ours at -52.5). Under fullstate
the ball's velocity is always known (``velValid()``), so the "unknown ball velocity"
branches (StopBall's kick-to-self, SmartKick's StopBall) never run and are left out.
The noise margins use the agent's player_rand, ball_rand and kick_rand
(:func:`hfo_sim.engine.kick_table.agent_rands`: the first two are 0 under HFO's
``--deterministic``; the agent's own kick_rand is always 0, see AGENT_KICK_RAND).
Body_KickToRelative is not ported: Body_HoldBall2008 includes its header but never uses it.
"""

from __future__ import annotations

import math

import numpy as np

from hfo_sim.engine import params as P
from hfo_sim.engine.geom import DEG2RAD, angle_diff, atan2_deg, normalize_angle, polar
from hfo_sim.engine.jit import alloc_kernel, kernel
from hfo_sim.engine.kick_table import (
    _in_their_penalty_area, _player_inertia_point, _rotate, _set_length, _simulate, agent_rands,
    circle_ray_intersection,
    MAYBE_RELEASE_INTERFERE, RELEASE_INTERFERE)
from hfo_sim.engine.player_type import kick_rate
from hfo_sim.engine.world import (command_kick, command_turn, exist_kickable_opponent, is_kickable, is_tackling,
                                 self_kick_rate, sorted_from)

# --------------------------------------------------------------------------- constants of the source

# Body_ClearBall2009
CLEAR_SMART_SPEED_THR = max(2.5, P.BALL_SPEED_MAX * 0.85)   # first_speed_thr of the smart clear (2.55)
CLEAR_SMART_MAX_STEP = 2
CLEAR_ONE_STEP_OPP_DIST = 1.5     # an opponent this close to the ball: clear in one kick
CLEAR_ENFORCE_DX = 10.0           # kickable opponent: one kick toward ball + (10, 0)
CLEAR_KICK_DIST = 30.0            # the kick target: 30 m from the ball along the clear course
CLEAR_SAFE_ANGLE = 25.0           # get_clear_course: first safe angle ...
CLEAR_RECURSIVE_COUNT = 4         # ... lowered by 0.7 up to 4 times
CLEAR_SAFE_ANGLE_RATE = 0.7
CLEAR_MIN_DIST2 = 10.0 * 10.0     # a clear point must be 10 m from the player
CLEAR_FREE_ANGLE_MAX = 360.0
# Body_HoldBall2008
HOLD_DEFAULT_SCORE = 100.0        # Body_HoldBall2008::DEFAULT_SCORE
HOLD_DIR_DIVS = 20                # createKeepPoints: 18-degree steps
HOLD_NEAR_RATE = 0.4              # keep point circles: player_size + ball_size + margin * rate
HOLD_MID_RATE = 0.6
HOLD_FAR_RATE = 0.8
HOLD_PITCH_BUFFER = 0.2           # keep points within pitch_half - 0.2
HOLD_NOISE_RATE = 0.95            # createKeepPoints: noise * 0.95 < kickable - dist - 0.1
HOLD_NOISE_BUFFER = 0.1
HOLD_FRONT_EXTRA = 0.05           # keepFront: player_size + ball_size + 0.05
HOLD_REVERSE_RATE = 0.7           # keepReverse: player_size + margin * 0.7 + ball_size, down by 0.05 ...
HOLD_REVERSE_STEP = 0.05
HOLD_REVERSE_MIN_EXTRA = 0.2      # ... while above player_size + ball_size + 0.2
HOLD_TURN_BUFFER = 0.15           # turnToPoint: next ball within kickable - noise - 0.15
HOLD_FACE_DX = 5.0                # default face point (pitch_half_length - 5, 0)
HOLD_FACED = 5.0                  # already facing within 5 degrees
HOLD_TURN_CYCLE = 100             # Body_TurnToPoint(face_point, 100)
HOLD_CONSIDER_DIST = P.TACKLE_DIST + P.PLAYER_SPEED_MAX + 1.0   # evaluateKeepPoint (4.05)
HOLD_FAR_MOVE_RATE = 1.6          # evaluateKeepPoint: ball moves > kickable * 1.6 ...
HOLD_FAR_MOVE_THR = 0.4           # ... then score *= 1 - 0.5 * max(0, (dist - (kickable - 0.4)) / 0.4)
# Body_StopBall
STOP_SAFETY_EXTRA = 0.1           # target distance at least player_size + ball_size + 0.1 ...
STOP_KICKABLE_BUFFER = 0.1        # ... at most kickable_area - 0.1
STOP_KEEP_RATE = 0.4              # keep distance player_size + margin * 0.4
STOP_MIN_ACCEL = 0.02             # below this: turn 0 instead of kicking
STOP_NO_ACCEL = 0.01
# Body_KickOneStep
ONE_STEP_POWER_TOLERANCE = 0.01   # power above max_power + 0.01: "unexpected reach"

_HOLD_MAX_X = P.PITCH_HALF_LENGTH - HOLD_PITCH_BUFFER
_HOLD_MAX_Y = P.PITCH_HALF_WIDTH - HOLD_PITCH_BUFFER
_EPS = 1.0e-10                    # rcsc::EPS


# --------------------------------------------------------------------------- small helpers

@kernel
def _kick_accel(f, k, ax, ay):
    """PlayerAgent::doKick(|a| / kickRate, a.th() - body): the kick giving the ball the acceleration (ax, ay)."""
    p = f.pl[k]
    command_kick(f, k, math.sqrt(ax * ax + ay * ay) / self_kick_rate(f, k), atan2_deg(ay, ax) - p.body)


@kernel
def _inertia_final_point(x, y, vx, vy):
    """PlayerType::inertiaFinalPoint (inertia_final_point: pos + vel / (1 - decay))."""
    return x + vx / (1.0 - P.PLAYER_DECAY), y + vy / (1.0 - P.PLAYER_DECAY)


@kernel
def _kick_noise_rates(f, k):
    """(my_noise, current_pos_rate + current_speed_rate) as Body_HoldBall2008 computes them."""
    p = f.pl[k]
    b = f.ball
    player_rand, _, _ = agent_rands(f)
    my_noise = math.sqrt(p.vx * p.vx + p.vy * p.vy) * player_rand
    rx = b.x - p.x
    ry = b.y - p.y
    dir_diff_rate = angle_diff(atan2_deg(ry, rx), p.body) / 180.0
    dist_rate = (math.sqrt(rx * rx + ry * ry) - P.PLAYER_SIZE - P.BALL_SIZE) / P.KICKABLE_MARGIN
    pos_rate = 0.5 + 0.25 * (dir_diff_rate + dist_rate)
    speed_rate = 0.5 + 0.5 * (math.sqrt(b.vx * b.vx + b.vy * b.vy) / (P.BALL_SPEED_MAX * P.BALL_DECAY))
    return my_noise, pos_rate + speed_rate


# --------------------------------------------------------------------------- Body_StopBall

@kernel
def _stop_ball_accel(f, k):
    """Body_StopBall::calcAccel: (accel_radius, accel_angle) of the kick that stops the ball near the player.

    Aims the ball at its current direction from the player, at a distance bounded to
    [player_size + ball_size + 0.1, kickable_area - 0.1], relative to where the player
    will be. If the kick cannot reach that, it pushes toward keeping the ball at
    player_size + 0.4 * kickable_margin, reversed when the ball would come closer.
    """
    p = f.pl[k]
    b = f.ball
    rx = b.x - p.x
    ry = b.y - p.y
    safety_dist = P.PLAYER_SIZE + P.BALL_SIZE + STOP_SAFETY_EXTRA
    target_dist = math.sqrt(rx * rx + ry * ry)
    if target_dist < safety_dist:
        target_dist = safety_dist
    if target_dist > P.KICKABLE_AREA - STOP_KICKABLE_BUFFER:
        target_dist = P.KICKABLE_AREA - STOP_KICKABLE_BUFFER
    trx, try_ = _set_length(rx, ry, target_dist)
    ax = p.vx
    ay = p.vy
    ax += trx
    ay += try_
    ax -= rx
    ay -= ry
    ax -= b.vx
    ay -= b.vy
    accel_radius = math.sqrt(ax * ax + ay * ay)
    if accel_radius < STOP_NO_ACCEL:
        return accel_radius, 0.0
    max_accel = P.MAX_POWER * self_kick_rate(f, k)
    if max_accel > accel_radius:
        return accel_radius, atan2_deg(ay, ax)
    nx = p.vx
    ny = p.vy
    nx -= rx
    ny -= ry
    nx -= b.vx
    ny -= b.vy
    keep_dist = P.PLAYER_SIZE + P.KICKABLE_MARGIN * STOP_KEEP_RATE
    accel_radius = min(max_accel, math.sqrt(nx * nx + ny * ny) - keep_dist)
    accel_angle = atan2_deg(ny, nx)
    if accel_radius < 0.0:
        accel_radius *= -1.0
        accel_radius = min(accel_radius, max_accel)
        accel_angle = normalize_angle(accel_angle - 180.0)
    return accel_radius, accel_angle


@kernel
def stop_ball(f, k):
    """Body_StopBall::execute (librcsc rcsc/action/body_stop_ball.cpp): kick so the ball stays by the player.

    Not kickable: False, no command. An acceleration below 0.02 is not worth a kick:
    turn 0 and return False. Otherwise kick with power min(accel / kick rate, 100).
    """
    if not is_kickable(f, k):
        return False
    accel_radius, accel_angle = _stop_ball_accel(f, k)
    if accel_radius < STOP_MIN_ACCEL:
        command_turn(f, k, 0.0)
        return False
    power = min(accel_radius / self_kick_rate(f, k), P.MAX_POWER)
    command_kick(f, k, power, accel_angle - f.pl[k].body)
    return True


# --------------------------------------------------------------------------- Body_HoldBall2008

@kernel
def _evaluate_keep_point(f, k, opp, n_opp, kx, ky):
    """Body_HoldBall2008::evaluateKeepPoint: 100 minus penalties for opponents that could take a ball at (kx, ky).

    Opponents nearest the ball first, up to 4.05 m from it (tackle_dist +
    player_speed_max + 1), tackling ones left out: next position within half / all / +0.1 of its control area
    (-100 / -50 / -50), within tackle_dist - 0.2 (-25); on its body line (-20 within 0.8
    of the control area, else -10); a likely tackle (> 0.7: -30); reachable after a dash
    forward (-20) or a tackle after one (-10). A keep point more than 1.6 kickable areas
    from the ball is scaled down with its distance from the player's next position.
    """
    p = f.pl[k]
    b = f.ball
    score = HOLD_DEFAULT_SCORE
    my_next_x = p.x + p.vx
    my_next_y = p.y + p.vy
    for i in range(n_opp):
        o = f.pl[opp[i]]
        if math.sqrt((o.x - b.x) ** 2 + (o.y - b.y) ** 2) > HOLD_CONSIDER_DIST:
            break
        if is_tackling(o):
            continue
        onx = o.x + o.vx
        ony = o.y + o.vy
        if o.goalie and _in_their_penalty_area(onx, ony) and _in_their_penalty_area(kx, ky):
            control_area = P.CATCHABLE_AREA
        else:
            control_area = P.KICKABLE_AREA
        opp_dist = math.sqrt((onx - kx) ** 2 + (ony - ky) ** 2)
        if opp_dist < control_area * 0.5:
            score -= 100.0
        elif opp_dist < control_area + 0.1:
            score -= 50.0
        elif opp_dist < P.TACKLE_DIST - 0.2:
            score -= 25.0
        # fullstate: bodyCount() == 0, the body is known
        opp_body = o.body
        # Line2D(opp_next, opp_body).dist(keep_point)
        la = -math.sin(opp_body * DEG2RAD)
        lb = math.cos(opp_body * DEG2RAD)
        lc = -la * onx - lb * ony
        line_dist = abs((la * kx + lb * ky + lc) / math.sqrt(la * la + lb * lb))
        if line_dist < control_area:
            if line_dist < control_area * 0.8:
                score -= 20.0
            else:
                score -= 10.0
        px, py = _rotate(kx - onx, ky - ony, -opp_body)
        tackle_dist = P.TACKLE_DIST if px > 0.0 else P.TACKLE_BACK_DIST
        if tackle_dist > 1.0e-5:
            prob = (math.pow(abs(px) / tackle_dist, P.TACKLE_EXPONENT)
                    + math.pow(abs(py) / P.TACKLE_WIDTH, P.TACKLE_EXPONENT))
            if prob < 1.0 and 1.0 - prob > 0.7:
                score -= 30.0
        ma = P.MAX_DASH_POWER * P.DASH_POWER_RATE * P.EFFORT_MAX
        if abs(py) < control_area and px > 0.0 and (
                abs(px) < ma or math.sqrt((px - ma) ** 2 + py * py) < control_area + 0.1):
            score -= 20.0
        elif abs(py) < P.TACKLE_WIDTH * 0.7 and px > 0.0 and px - ma < P.TACKLE_DIST - 0.25:
            score -= 10.0
    ball_move_dist = math.sqrt((kx - b.x) ** 2 + (ky - b.y) ** 2)
    if ball_move_dist > P.KICKABLE_AREA * HOLD_FAR_MOVE_RATE:
        next_ball_dist = math.sqrt((my_next_x - kx) ** 2 + (my_next_y - ky) ** 2)
        threshold = P.KICKABLE_AREA - HOLD_FAR_MOVE_THR
        rate = 1.0 - 0.5 * max(0.0, (next_ball_dist - threshold) / HOLD_FAR_MOVE_THR)
        score *= rate
    return score


@kernel
def _hold_keep_point_ok(f, k, krate_now, my_noise, rates, x, y, dist, dir_diff, check_noise):
    """createKeepPoints' tests of one candidate; returns its kick rate, or -1 when it is dropped."""
    b = f.ball
    if not (abs(x) < _HOLD_MAX_X and abs(y) < _HOLD_MAX_Y):
        return -1.0
    mx = x - b.x
    my = y - b.y
    ax = mx - b.vx
    ay = my - b.vy
    if not check_noise:
        # near point: can kick there in one step
        if not math.sqrt(ax * ax + ay * ay) < P.MAX_POWER * krate_now:
            return -1.0
        krate = kick_rate(dist, dir_diff)
        if math.sqrt(mx * mx + my * my) * P.BALL_DECAY < P.MAX_POWER * krate:
            return krate
        return -1.0
    kick_power = math.sqrt(ax * ax + ay * ay) / krate_now
    if not kick_power < P.MAX_POWER:
        return -1.0
    move_dist = math.sqrt(mx * mx + my * my)
    _, ball_rand, kick_rand = agent_rands(f)
    ball_noise = move_dist * ball_rand
    max_kick_rand = kick_rand * (kick_power / P.MAX_POWER) * rates
    if not (my_noise + ball_noise + max_kick_rand) * HOLD_NOISE_RATE < P.KICKABLE_AREA - dist - HOLD_NOISE_BUFFER:
        return -1.0
    krate = kick_rate(dist, dir_diff)
    if move_dist * P.BALL_DECAY < P.MAX_POWER * krate:
        return krate
    return -1.0


@kernel
def _hold_search_keep_point(f, k, opp, n_opp):
    """Body_HoldBall2008::searchKeepPoint / createKeepPoints / evaluateKeepPoints: the best keep point.

    60 candidates: 20 directions (global, from -180 in 18-degree steps) x the near, middle
    and far circles around the player's next position, each kept if one kick brings the
    ball there and the next kick could stop it (middle and far: also if the kick noise
    stays inside the kickable area). Score: the evaluation plus 1000 * kick rate when it
    is safe (>= 100), else plus the distance the ball moves. Returns (found, x, y).
    (The source's once-per-cycle cache never holds: its time stamp is never updated.)
    """
    p = f.pl[k]
    krate_now = self_kick_rate(f, k)
    my_noise, rates = _kick_noise_rates(f, k)
    near_dist = P.PLAYER_SIZE + P.BALL_SIZE + P.KICKABLE_MARGIN * HOLD_NEAR_RATE
    mid_dist = P.PLAYER_SIZE + P.BALL_SIZE + P.KICKABLE_MARGIN * HOLD_MID_RATE
    far_dist = P.PLAYER_SIZE + P.BALL_SIZE + P.KICKABLE_MARGIN * HOLD_FAR_RATE
    my_next_x = p.x + p.vx
    my_next_y = p.y + p.vy
    dir_step = 360.0 / HOLD_DIR_DIVS
    found = False
    best_x = 0.0
    best_y = 0.0
    best_score = 0.0
    d = -180.0
    while d < 180.0:
        dir_diff = angle_diff(d, p.body)
        ux, uy = polar(1.0, d)
        for j in range(3):
            if j == 0:
                dist = near_dist
            elif j == 1:
                dist = mid_dist
            else:
                dist = far_dist
            vx, vy = _set_length(ux, uy, dist)
            x = my_next_x + vx
            y = my_next_y + vy
            krate = _hold_keep_point_ok(f, k, krate_now, my_noise, rates, x, y, dist, dir_diff, j > 0)
            if krate < 0.0:
                continue
            score = _evaluate_keep_point(f, k, opp, n_opp, x, y)
            if score < HOLD_DEFAULT_SCORE:
                score += math.sqrt((x - f.ball.x) ** 2 + (y - f.ball.y) ** 2)
            else:
                score += krate * 1000.0
            if not found or best_score < score:      # std::max_element: the first of the best
                found = True
                best_score = score
                best_x = x
                best_y = y
        d += dir_step
    return found, best_x, best_y


@kernel
def _hold_avoid_opponent(f, k, opp, n_opp):
    """Body_HoldBall2008::avoidOpponent: kick the ball to the best keep point, if there is one."""
    found, x, y = _hold_search_keep_point(f, k, opp, n_opp)
    if not found:
        return False
    b = f.ball
    _kick_accel(f, k, (x - b.x) - b.vx, (y - b.y) - b.vy)
    return True


@kernel
def _hold_keep_front(f, k, opp, n_opp):
    """Body_HoldBall2008::keepFront: one kick to just in front of the body (0.435 m) if it is safe."""
    p = f.pl[k]
    b = f.ball
    front_keep_dist = P.PLAYER_SIZE + P.BALL_SIZE + HOLD_FRONT_EXTRA
    fx, fy = polar(front_keep_dist, p.body)
    fx += p.x + p.vx
    fy += p.y + p.vy
    if abs(fx) > _HOLD_MAX_X or abs(fy) > _HOLD_MAX_Y:
        return False
    ax = (fx - b.x) - b.vx
    ay = (fy - b.y) - b.vy
    kick_power = math.sqrt(ax * ax + ay * ay) / self_kick_rate(f, k)
    if kick_power > P.MAX_POWER:
        return False
    if _evaluate_keep_point(f, k, opp, n_opp, fx, fy) < HOLD_DEFAULT_SCORE:
        return False
    command_kick(f, k, kick_power, atan2_deg(ay, ax) - p.body)
    return True


@kernel
def _hold_keep_reverse(f, k, opp, n_opp, kick_target_x, kick_target_y):
    """Body_HoldBall2008::keepReverse: keep the ball on the far side from the next kick's target.

    Tries distances from 0.875 m down to 0.585 m (steps of 0.05) along the direction
    from the kick target to the player's next position; the first safe, one-kick
    reachable, low-noise, stoppable point is kicked to. Not tried without a kick target.
    """
    if math.isnan(kick_target_x) or math.isnan(kick_target_y):
        return False
    p = f.pl[k]
    b = f.ball
    mix = p.x + p.vx
    miy = p.y + p.vy
    my_noise, rates = _kick_noise_rates(f, k)
    _, ball_rand, kick_rand = agent_rands(f)
    krate_now = self_kick_rate(f, k)
    keep_angle = atan2_deg(miy - kick_target_y, mix - kick_target_x)
    dir_diff = angle_diff(keep_angle, p.body)
    min_dist = P.PLAYER_SIZE + P.BALL_SIZE + HOLD_REVERSE_MIN_EXTRA
    keep_dist = P.PLAYER_SIZE + P.KICKABLE_MARGIN * HOLD_REVERSE_RATE + P.BALL_SIZE
    while keep_dist > min_dist:
        vx, vy = polar(keep_dist, keep_angle)
        x = mix + vx
        y = miy + vy
        if abs(x) > _HOLD_MAX_X or abs(y) > _HOLD_MAX_Y:
            keep_dist -= HOLD_REVERSE_STEP
            continue
        mx = x - b.x
        my = y - b.y
        ax = mx - b.vx
        ay = my - b.vy
        kick_power = math.sqrt(ax * ax + ay * ay) / krate_now
        if kick_power > P.MAX_POWER:
            keep_dist -= HOLD_REVERSE_STEP
            continue
        move_dist = math.sqrt(mx * mx + my * my)
        ball_noise = move_dist * ball_rand
        max_kick_rand = kick_rand * (kick_power / P.MAX_POWER) * rates
        if my_noise + ball_noise + max_kick_rand > P.KICKABLE_AREA - keep_dist - HOLD_NOISE_BUFFER:
            keep_dist -= HOLD_REVERSE_STEP
            continue
        new_krate = kick_rate(keep_dist, dir_diff)
        if move_dist * P.BALL_DECAY > new_krate * P.MAX_POWER:
            keep_dist -= HOLD_REVERSE_STEP
            continue
        if _evaluate_keep_point(f, k, opp, n_opp, x, y) >= HOLD_DEFAULT_SCORE:
            command_kick(f, k, kick_power, atan2_deg(ay, ax) - p.body)
            return True
        keep_dist -= HOLD_REVERSE_STEP
    return False


@kernel
def turn_to_point(f, k, x, y, cycle):
    """Body_TurnToPoint::execute (librcsc rcsc/action/basic_actions.cpp): turn toward (x, y) seen from inertiaPoint(cycle).

    Returns False when already within 1 degree (the turn is sent anyway).
    """
    p = f.pl[k]
    mx, my = _player_inertia_point(p.x, p.y, p.vx, p.vy, cycle)
    rel = normalize_angle(atan2_deg(y - my, x - mx) - p.body)
    command_turn(f, k, rel)
    return not abs(rel) < 1.0


@kernel
def _hold_turn_to_point(f, k, opp, n_opp, do_turn, turn_target_x, turn_target_y):
    """Body_HoldBall2008::turnToPoint: turn (the ball stays kickable by inertia) if the next ball position is safe.

    Faces (pitch_half_length - 5, 0), their side, or the turn target with do_turn.
    """
    p = f.pl[k]
    b = f.ball
    mnx = p.x + p.vx
    mny = p.y + p.vy
    bnx = b.x + b.vx
    bny = b.y + b.vy
    if abs(bnx) > _HOLD_MAX_X or abs(bny) > _HOLD_MAX_Y:
        return False
    player_rand, ball_rand, _ = agent_rands(f)
    my_noise = math.sqrt(p.vx * p.vx + p.vy * p.vy) * player_rand
    ball_noise = math.sqrt(b.vx * b.vx + b.vy * b.vy) * ball_rand
    next_ball_dist = math.sqrt((mnx - bnx) ** 2 + (mny - bny) ** 2)
    if next_ball_dist > P.KICKABLE_AREA - my_noise - ball_noise - HOLD_TURN_BUFFER:
        return False
    face_x = P.PITCH_HALF_LENGTH - HOLD_FACE_DX
    face_y = 0.0
    if do_turn:
        face_x = turn_target_x
        face_y = turn_target_y
    ix, iy = _inertia_final_point(p.x, p.y, p.vx, p.vy)
    target_angle = atan2_deg(face_y - iy, face_x - ix)
    if angle_diff(p.body, target_angle) < HOLD_FACED:
        return False
    if _evaluate_keep_point(f, k, opp, n_opp, bnx, bny) < HOLD_DEFAULT_SCORE:
        return False
    turn_to_point(f, k, face_x, face_y, HOLD_TURN_CYCLE)
    return True


@alloc_kernel
def hold_ball(f, k, do_turn, turn_target_x, turn_target_y, kick_target_x, kick_target_y):
    """Body_HoldBall2008::execute (librcsc rcsc/action/body_hold_ball2008.cpp): keep the ball away from the opponents.

    In order, the first that applies: keep the ball on the far side from the kick target
    (keepReverse, only with a kick target), turn toward the face point while the ball
    rolls on (turnToPoint), kick it just in front of the body (keepFront), kick it to
    the best keep point (avoidOpponent), else Body_StopBall.

    Arguments as the constructor's: do_turn (librcsc default False) and turn_target
    (default (0, 0)) choose what turnToPoint faces; kick_target is the intended next
    kick's target, default Vector2D::INVALIDATED: pass NaN for it (no keepReverse).
    Body_HoldBall2008() is ``hold_ball(f, k, False, 0.0, 0.0, nan, nan)``. (No default
    arguments here: numba does not cache kernels compiled for omitted arguments.)
    Returns False only when the ball is not kickable or StopBall returns False.
    """
    if not is_kickable(f, k):
        return False
    n = f.pl.shape[0]
    opp = np.empty(n, np.int64)
    n_opp = sorted_from(f, k, f.ball.x, f.ball.y, True, opp)
    if _hold_keep_reverse(f, k, opp, n_opp, kick_target_x, kick_target_y):
        return True
    if _hold_turn_to_point(f, k, opp, n_opp, do_turn, turn_target_x, turn_target_y):
        return True
    if _hold_keep_front(f, k, opp, n_opp):
        return True
    if _hold_avoid_opponent(f, k, opp, n_opp):
        return True
    return stop_ball(f, k)


# --------------------------------------------------------------------------- Body_SmartKick

@alloc_kernel
def smart_kick_carry(f, k, tx, ty, first_speed, first_speed_thr, max_step, carry):
    """:func:`smart_kick` for a later call in the same cycle: returns (executed, carry).

    ``carry`` is the kick table's current-state release flags from the earlier calls of
    this cycle (0 for the first; see :func:`hfo_sim.engine.kick_table.kick_table_simulate_carry`).
    """
    if not is_kickable(f, k):
        return False, carry
    first_speed = min(first_speed, P.BALL_SPEED_MAX)
    first_speed_thr = max(0.0, first_speed_thr)
    max_step = max(1, max_step)
    pos = np.empty((3, 2))
    success, speed, _, n_steps, _, _, cur_flag = _simulate(f, k, tx, ty, first_speed, first_speed_thr,
                                                          max_step, carry, pos)
    carry = cur_flag & (RELEASE_INTERFERE | MAYBE_RELEASE_INTERFERE)
    # Choice: with no candidate at all the source would read an empty pos_list_ when
    # first_speed_thr <= 0 (speed_ 0 >= 0); here that case falls through to the hold.
    if (success or speed >= first_speed_thr) and n_steps > 0:
        b = f.ball
        _kick_accel(f, k, (pos[0, 0] - b.x) - b.vx, (pos[0, 1] - b.y) - b.vy)
        return True, carry
    hold_ball(f, k, False, tx, ty, tx, ty)
    return False, carry


@kernel
def smart_kick(f, k, tx, ty, first_speed, first_speed_thr, max_step):
    """Body_SmartKick::execute (librcsc rcsc/action/body_smart_kick.cpp): kick toward (tx, ty) at first_speed.

    Plans with the kick table (first_speed capped to 3.0, first_speed_thr >= 0,
    max_step >= 1) and, when the plan reaches first_speed or at least first_speed_thr,
    sends its first kick: power |a| / kick rate, direction a.th() - body, for the
    acceleration a that brings the ball to the plan's first position. Otherwise it holds
    the ball (Body_HoldBall2008(false, target, target)) and returns False.
    """
    executed, _ = smart_kick_carry(f, k, tx, ty, first_speed, first_speed_thr, max_step, 0)
    return executed


# --------------------------------------------------------------------------- Body_KickOneStep

@kernel
def max_possible_vel(target_angle_deg, krate, ball_vx, ball_vy):
    """Body_KickOneStep::get_max_possible_vel (body_kick_one_step.cpp): the fastest one-kick velocity along target_angle.

    As KickTable::calc_max_velocity but comparing lengths (not squares) with 3.0, and
    when the ray misses the reachable circle it returns the acceleration that stops the
    ball (-velocity, cut to the max acceleration) in place of a velocity, as the source
    does. Returns (vx, vy).
    """
    max_accel = min(P.MAX_POWER * krate, P.BALL_ACCEL_MAX)
    n, x1, y1, x2, y2 = circle_ray_intersection(ball_vx, ball_vy, max_accel, 0.0, 0.0, target_angle_deg)
    if n == 0:
        ax = -ball_vx
        ay = -ball_vy
        r = math.sqrt(ax * ax + ay * ay)
        if r > max_accel:
            ax *= max_accel / r
            ay *= max_accel / r
        return ax, ay
    if n == 1:
        if math.sqrt(x1 * x1 + y1 * y1) > P.BALL_SPEED_MAX:
            if ball_vx * ball_vx + ball_vy * ball_vy < max_accel * max_accel:
                return _set_length(x1, y1, P.BALL_SPEED_MAX)
            return 0.0, 0.0
        return x1, y1
    l1 = math.sqrt(x1 * x1 + y1 * y1)
    l2 = math.sqrt(x2 * x2 + y2 * y2)
    if l1 < l2:
        x1, y1, x2, y2 = x2, y2, x1, y1
        l1, l2 = l2, l1
    if l1 > P.BALL_SPEED_MAX:
        if l2 > P.BALL_SPEED_MAX:
            return 0.0, 0.0
        return _set_length(x1, y1, P.BALL_SPEED_MAX)
    return x1, y1


@kernel
def kick_one_step(f, k, tx, ty, first_speed, force_mode):
    """Body_KickOneStep::execute (librcsc rcsc/action/body_kick_one_step.cpp): one kick toward (tx, ty).

    The ball's new velocity is the fastest one kick gives along the direction from the
    ball to the target, shortened to first_speed (capped to 3.0). A power above
    100.01 (not expected) makes it hold the ball (Body_HoldBall2008(true, target,
    target)) unless force_mode, which kicks at 100. (librcsc's force_mode defaults to
    false; it only matters then, since the ball velocity is always known.)
    """
    if not is_kickable(f, k):
        return False
    b = f.ball
    p = f.pl[k]
    first_speed = min(first_speed, P.BALL_SPEED_MAX)
    target_angle = atan2_deg(ty - b.y, tx - b.x)
    krate = self_kick_rate(f, k)
    vx, vy = max_possible_vel(target_angle, krate, b.vx, b.vy)
    if math.sqrt(vx * vx + vy * vy) > first_speed:
        vx, vy = _set_length(vx, vy, first_speed)
    ax = vx - b.vx
    ay = vy - b.vy
    kick_power = math.sqrt(ax * ax + ay * ay) / krate
    kick_dir = atan2_deg(ay, ax) - p.body
    if kick_power > P.MAX_POWER + ONE_STEP_POWER_TOLERANCE:
        if not force_mode:
            return hold_ball(f, k, True, tx, ty, tx, ty)
        kick_power = P.MAX_POWER
    command_kick(f, k, kick_power, kick_dir)
    return True


# --------------------------------------------------------------------------- Body_ClearBall2009

@kernel
def _free_angle(f, k, bx, by, angle):
    """get_free_angle: the smallest angle between ``angle`` and an opponent's direction from the ball, at most 360."""
    v = 1.7976931348623157e308              # std::numeric_limits<double>::max()
    for j in range(f.pl.shape[0]):
        o = f.pl[j]
        if o.enabled and o.side != f.pl[k].side:
            a = angle_diff(atan2_deg(o.y - by, o.x - bx), angle)
            if a < v:
                v = a
    return min(v, CLEAR_FREE_ANGLE_MAX)


@kernel
def clear_course(f, k):
    """get_clear_course / get_clear_course_recursive (body_clear_ball2009.cpp): the clear direction (deg).

    With y_sign the side of the ball (+1 for y > 0, else -1) and a safe angle of 25
    degrees, lowered by 0.7 up to four times: the first point (x_self + 50, 40, 30, 20,
    y_sign * 32) at least 10 m away whose direction from the ball has that free angle,
    else the first free direction y_sign * 30..75 degrees, else y_sign * 30..-30. When
    none is free: away from our goal if that stays in the pitch 30 m on, else y_sign * 3
    (-y_sign * 3 when |y_self| > 25). (The source's recursion is a loop here; its
    once-per-cycle cache changes nothing.)
    """
    p = f.pl[k]
    b = f.ball
    y_sign = 1.0 if b.y > 0.0 else -1.0
    safe_angle = CLEAR_SAFE_ANGLE
    recursive_count = CLEAR_RECURSIVE_COUNT
    while True:
        x = 50.0
        while x > 11.0:
            cx = p.x + x
            cy = y_sign * (P.PITCH_HALF_WIDTH - 2.0)
            if (p.x - cx) ** 2 + (p.y - cy) ** 2 >= CLEAR_MIN_DIST2:
                clear_dir = atan2_deg(cy - b.y, cx - b.x)
                if _free_angle(f, k, b.x, b.y, clear_dir) >= safe_angle:
                    return clear_dir
            x -= 10.0
        d = 30.0
        while d <= 75.0 + _EPS:
            a = normalize_angle(y_sign * d)
            if _free_angle(f, k, b.x, b.y, a) >= safe_angle:
                return a
            d += 1.0
        d = 30.0
        while d >= -30.0 - _EPS:
            a = normalize_angle(y_sign * d)
            if _free_angle(f, k, b.x, b.y, a) >= safe_angle:
                return a
            d -= 1.0
        if recursive_count > 0:
            safe_angle *= CLEAR_SAFE_ANGLE_RATE
            recursive_count -= 1
            continue
        goal_away = atan2_deg(b.y - 0.0, b.x + P.PITCH_HALF_LENGTH)
        if abs(b.y + math.sin(goal_away * DEG2RAD) * 30.0) < P.PITCH_HALF_WIDTH:
            return goal_away
        if abs(p.y) <= 25.0:
            return y_sign * 3.0
        return -y_sign * 3.0


@kernel
def clear_ball(f, k):
    """Body_ClearBall2009::execute (librcsc rcsc/action/body_clear_ball2009.cpp): kick the ball away from danger.

    A kickable opponent: one full-speed kick toward ball + (10, 0). Else the target is
    30 m from the ball along :func:`clear_course`: one full-speed kick
    (Body_KickOneStep) if an opponent is within 1.5 m of the ball, else
    Body_SmartKick(target, 3.0, 2.55, 2). (Game mode is always PlayOn.)
    """
    b = f.ball
    if exist_kickable_opponent(f, k):
        return kick_one_step(f, k, b.x + CLEAR_ENFORCE_DX, b.y, P.BALL_SPEED_MAX, False)
    angle = clear_course(f, k)
    dx, dy = polar(CLEAR_KICK_DIST, angle)
    tx = b.x + dx
    ty = b.y + dy
    min_dist = 1.7976931348623157e308
    for j in range(f.pl.shape[0]):
        o = f.pl[j]
        if o.enabled and o.side != f.pl[k].side:
            d = math.sqrt((o.x - b.x) ** 2 + (o.y - b.y) ** 2)
            if d < min_dist:
                min_dist = d
    if min_dist < CLEAR_ONE_STEP_OPP_DIST:
        return kick_one_step(f, k, tx, ty, P.BALL_SPEED_MAX, False)
    return smart_kick(f, k, tx, ty, P.BALL_SPEED_MAX, CLEAR_SMART_SPEED_THR, CLEAR_SMART_MAX_STEP)
