"""librcsc's ball-interception predictions (InterceptTable) and Body_Intercept2009, as numba kernels.

An agent's InterceptTable answers "in how many cycles can I / my fastest teammate / the
fastest opponent get the ball?". It is computed per **viewer** (the agent in slot k),
because the source makes it viewer dependent even under fullstate: the ball's future
positions are not predicted at all when the viewer can already kick it, the "kickable
opponent" test widens with the viewer's distances, the viewer's own goalie is kept out of
the fastest-teammate race, and an opponent's no-solution estimate shrinks with its
distance from the viewer. So each slot k has its own table in ``f.ic[k]`` and its own
InterceptInfo list (``selfCache()``) in ``f.ic_info[k, :f.ic[k].n_info]`` (sorted by
reach cycle, then turn cycles, as the source sorts it).

Caching: a table is computed on first use in a cycle and reused by every behaviour of
that agent in the same cycle. Validity is checked against a snapshot of everything the
tables read (``f.ic_snap``: time, ball, noise, and per slot position, velocity, body,
stamina, effort, recovery, capacity, enabled, tackle freeze; and the agent's own last-kicker belief):
any change (the next cycle, a trial reset, a scene edited by hand) recomputes, so no
reset hook is needed. During a cycle's decision phase nothing the snapshot holds can
change, so :func:`hfo_sim.engine.play.play_cycle` compares it once
(:func:`freeze_tables`) and the queries until :func:`thaw_tables` skip the comparison.
:func:`update_intercept` computes one agent's table if needed. A
mirrored field (:mod:`hfo_sim.engine.frame`) should have intercept arrays of its own
(sharing the real field's would stay correct but recompute at every switch of frame).
The InterceptInfo list is finished on demand: predictLongStep stops at its first solution
and :func:`complete_self_cache` adds the ten cycles after it when the list itself is read
(Body_Intercept, :func:`self_cache_size`); the reach cycles never depend on them.

Fullstate (HFO): every object is seen every cycle, so posCount / seenPosCount / velCount
are 0 and nobody is a ghost; the branches that depend on them collapse (noted where they
change a decision). A tackling player (:func:`hfo_sim.engine.world.is_tackling`, the
fullstate's tackle flag) reaches the ball later by librcsc's tackle penalty. All players have the
default player type, which the agents model with librcsc's compiled-in values
(``params.AGENT_PLAYER_SPEED_MAX`` 1.2, ``AGENT_EXTRA_STAMINA`` 0). The agents know the
server's noise parameters: ``ball_rand`` 0.05 and ``player_rand`` 0.1 times
``game.noise`` (HFO's --deterministic sends 0). ``WorldModel::lastKickerSide`` is
``f.pl[k].last_kicker_side``, kept by :func:`update_last_kicker` (a port of
WorldModel::updateLastKicker). When an opponent can kick the ball and the viewer cannot,
librcsc's world model zeroes the ball's velocity before deciding
(:func:`hfo_sim.engine.strategy.wm_ball_velocity`); the viewer's predictions here use
that velocity (stored in ``f.ic[k].ball_vx/ball_vy``). Body_Intercept reads
``offsideLineX`` from the player record, where :func:`hfo_sim.engine.strategy.update_lines`
stores this cycle's value (call it first, as agent2d's world model does every cycle).

Per agent and cycle, before its decision (agent2d's WorldModel::updateJustBeforeDecision
order): :func:`hfo_sim.engine.strategy.update_lines`, then :func:`update_last_kicker`
(:func:`update_intercept` runs it if it was not), then the behaviours.

Checked against librcsc itself (an offline PlayerAgent of the pinned librcsc fed fullstate
messages): every table value, InterceptInfo and command on thousands of random scenes and
along simulated trajectories (tests/engine/intercept_reference.json keeps 204 of them).

Units: metres, cycles, m/cycle, degrees; the agent's own frame (our goal at x = -52.5).

Ported (librcsc as HFO pins it):

- ``rcsc/player/intercept_table.cpp``: InterceptTable::update, createBallCache,
  predictSelf, predictTeammate, predictOpponent and the accessors selfReachCycle,
  selfExhaustReachCycle, teammateReachCycle, secondTeammateReachCycle,
  goalieReachCycle, opponentReachCycle, secondOpponentReachCycle, fastestTeammate,
  secondTeammate, fastestOpponent, secondOpponent, selfCache → :func:`update_intercept`,
  :func:`self_reach_cycle` ... :func:`self_cache_size`;
- ``rcsc/player/self_intercept_v13.cpp``: SelfInterceptV13::predict, predictOneStep,
  predictNoDash, predictOneDash, predictOneDashAdjust, getOneStepDashPower,
  predictShortStep, predictTurnDashShort, predictTurnCycleShort, predictDashCycleShort,
  predictOmniDashShort, predictAdjustOmniDash, predictLongStep, predictFinal,
  canReachAfterTurnDash, predictTurnCycle, canBackDashChase, canReachAfterDash (the
  long-step turn-dash variants are compiled out in the source (#if 0) and not ported);
- ``rcsc/player/player_intercept.cpp``: PlayerIntercept::predict,
  canReachAfterTurnDash, predictTurnCycle, canReachAfterDash, predictFinal;
- ``rcsc/player/world_model.cpp``: updateLastKicker → :func:`update_last_kicker` (the other
  world-model pieces: existKickableTeammate / existKickableOpponent are
  :mod:`hfo_sim.engine.world`'s, the opponent-control effect and offsideLineX
  :mod:`hfo_sim.engine.strategy`'s);
- ``rcsc/action/body_intercept2009.cpp`` (Body_Intercept is its typedef): execute,
  doKickableOpponentCheck, getBestIntercept, doWaitTurn, doInertiaDash →
  :func:`body_intercept`.
"""

from __future__ import annotations

import math
import sys

import numpy as np

from hfo_sim.engine import params as P
from hfo_sim.engine.geom import (DEG2RAD, RAD2DEG, atan2_deg, calc_first_term_geom_series, inertia_n_step_distance,
                                 inertia_n_step_point, normalize_angle)
from hfo_sim.engine.jit import kernel, stack_array
from hfo_sim.engine.movement import DASH_DIR_MIN, DASH_DIR_STEP, N_DASH_DIRS, go_to_point, turn_to_point
from hfo_sim.engine.player_type import (cycles_to_reach_distance, dash_dir_rate, discretize_dash_angle,
                                        effective_turn, kick_rate, player_inertia_point, safety_dash_power,
                                        stamina_simulate_dash, stamina_simulate_wait)
from hfo_sim.engine.state import INFO_EXHAUST, INFO_NORMAL, INTERCEPT_SNAP_HEAD, INTERCEPT_SNAP_SLOT, MAX_SLOTS
from hfo_sim.engine.strategy import wm_ball_velocity
from hfo_sim.engine.world import (command_dash, command_turn, exist_kickable_opponent, exist_kickable_teammate,
                                  is_kickable, tackle_penalty)

# --- InterceptTable (intercept_table.cpp) -------------------------------------------------------
MAX_CYCLE = 30                    # InterceptTable::MAX_CYCLE: ball positions predicted
NO_REACH = 1000                   # the reach cycle of "not predicted" (clear())
BALL_CACHE_LEN = MAX_CYCLE + 2
BALL_STOP_SPEED2 = 0.01 * 0.01    # createBallCache: the ball has stopped (after 5 cycles)
BALL_CACHE_X_MAX = P.PITCH_HALF_LENGTH + 5.0    # createBallCache: the ball is out of the pitch
BALL_CACHE_Y_MAX = P.PITCH_HALF_WIDTH + 5.0
MATE_MAX_POS_COUNT = 10           # predictTeammate skips posCount >= 10 (never under fullstate)
OPP_MAX_POS_COUNT = 15            # predictOpponent skips posCount >= 15 (never under fullstate)

# --- SelfInterceptV13 (self_intercept_v13.cpp) --------------------------------------------------
MAX_SHORT_STEP = 5                # SelfInterceptV13::MAX_SHORT_STEP
MIN_TURN_THR = 12.5               # SelfInterceptV13::MIN_TURN_THR
BACK_DASH_THR_ANGLE = 100.0       # SelfInterceptV13::BACK_DASH_THR_ANGLE
CONTROL_AREA_BUF = 0.15           # control_area_buf (2009-07-03)
ONE_STEP_NOISE_BUF = 0.15         # predictNoDash: next ball within control_area - 0.15 - noise
ONE_DASH_CONTROL_BUF = 0.075      # predictOneDashAdjust: control_area - 0.075
SAFETY_BALL_DIST_BUF = 0.2        # predictOneDash / predictShortStep: control_area - 0.2 - noise
SAFETY_BALL_DIST_MIN = P.PLAYER_SIZE + P.BALL_SIZE + P.KICKABLE_MARGIN * 0.4
TURN_MARGIN_NEAR_BUF = 0.4        # predictShortStep: turn margin distance control_area - 0.4
OMNI_LINE_BUF = 0.4               # predictOmniDashShort: already within control_area - 0.4 of the line
OMNI_MAX_DASH = 2                 # predictAdjustOmniDash: at most 2 omni dashes
OMNI_MAX_CYCLE = 2                # predictShortStep: omni dash only for cycles <= 2
OMNI_MAX_ANGLE_DIFF = 91.0        # predictOmniDashShort: dash direction within 91 deg of the ball
LONG_START_BUF = 0.2              # predictLongStep: start cycle from |y| - kickable_area - 0.2
LONG_EXTRA_CYCLES = 10            # predictLongStep: look 10 cycles past the first solution
LONG_PITCH_MARGIN = 10.0          # predictLongStep: stop when the ball is 10 m outside the pitch
TURN_CONTROL_BUF = 0.25           # predictTurnCycle: control_area - 0.25 (at least 0.5)
TURN_CONTROL_BUF_MIN = 0.5
BACK_DASH_MAX_CYCLE = 5           # canBackDashChase: back dash only before cycle 5 ...
GOALIE_BACK_DASH_MAX_CYCLE = 15   # ... (a goalie after an opponent's kick: before 15, ...)
GOALIE_BACK_DASH_GOAL_DIST = 21.0  # ... and with the ball within 21 m of our goal)
BACK_DASH_STAMINA_MARGIN = 205.0  # canBackDashChase: stamina left above recoverDecThr + 205
REACH_RUN_OVER_MARGIN = 0.1       # canReachAfterDash: tmp_pos.x * noise_rate + 0.1 > ball x
REACH_LAST_BUF = 0.2              # canReachAfterDash: final distance buffer 0.2 + noises ...
REACH_LAST_BUF_MAX = 0.225        # ... but at least control_area - 0.225
FINAL_GOALIE_BUF = 0.15           # predictFinal: a goalie's catchable area - 0.15

# --- PlayerIntercept (player_intercept.cpp) -----------------------------------------------------
PI_NEVER_REACH_BUF = 0.5          # predict: control_area + speed * cycle + 0.5 < distance
PI_MIN_TURN_MARGIN = 12.0         # predictTurnCycle: turn margin at least 12 deg
PI_BACK_DASH_DIST = 5.0           # predictTurnCycle: assume back dash for targets within 5 m
PI_OPP_DIST_RATE = 0.03           # predictFinal: an opponent's distance shortened by 3% of its distance
PI_FINAL_CYCLE = 100              # predictFinal: the ball's and the player's position after 100 cycles
_PI_FINAL_CYCLE = np.int64(PI_FINAL_CYCLE)

# --- Body_Intercept2009 (body_intercept2009.cpp) ------------------------------------------------
BI_NO_SOLUTION_CYCLE = 100        # execute: reach cycle > 100 means "no solution"
BI_FINAL_POINT_DIST_THR = 2.0     # execute: go to the ball's final point within 2 m
BI_OPP_CHECK_BALL_DIST = 2.0      # doKickableOpponentCheck: ball within 2 m
BI_FACE_X = 50.5                  # default face point x (toward the opponent goal) ...
BI_FACE_Y_RATE = 0.75             # ... y = self y * 0.75 (0.9 in doWaitTurn)
BI_WAIT_FACE_Y_RATE = 0.9
BI_GOAL_X = 65.0                  # getBestIntercept: the "goal" scored against (65, 0)
BI_ATTACKER_MAX_X = 47.0
BI_ATTACKER_MIN_X = 35.0
BI_WAIT_OPP_DIST = 3.0            # doWaitTurn: no waiting with an opponent within 3 m
BI_LOOK_BALL_ANGLE = P.MAX_NECK_ANGLE + P.VISIBLE_ANGLE - 10.0    # doInertiaDash: 170 deg

NO_FACE = sys.float_info.max      # body_intercept: "no face point" (Vector2D::INVALIDATED: ERROR_VALUE = DBL_MAX)
RECOVER_DEC_THR_VALUE = P.RECOVER_DEC_THR * P.STAMINA_MAX       # 2400
OUR_PENALTY_X = -(P.PITCH_HALF_LENGTH - P.PENALTY_AREA_LENGTH)  # ServerParam::ourPenaltyAreaLineX(), -36
THEIR_PENALTY_X = P.PITCH_HALF_LENGTH - P.PENALTY_AREA_LENGTH   # 36

# Non-literal argument constants: numba compiles a separate specialization of a kernel for every
# literal int / bool value it is called with, so constant arguments are passed as numpy scalars.
_FORWARD = np.bool_(False)        # back_dash = false
_BACK = np.bool_(True)            # back_dash = true
_TEAMMATES = np.bool_(False)      # opponents = false
_OPPONENTS = np.bool_(True)
_TRUE = np.bool_(True)
_I0 = np.int64(0)
_I1 = np.int64(1)
_I100 = np.int64(100)             # the "final point" horizon of the source (inertiaPoint(100), predictTurnCycle(100))
_MODE_NORMAL = np.int64(INFO_NORMAL)
_NO_REACH = np.int64(NO_REACH)

# candidate rows of the temporary caches (tmp_cache) of predictOneDash / predictShortStep
_C_MODE = 0
_C_TURN = 1
_C_DASH = 2
_C_POWER = 3
_C_ANGLE = 4
_C_SX = 5
_C_SY = 6
_C_BDIST = 7
_C_STAMINA = 8
_N_C = 9
_TMP_MAX = 32


# =========================================================================== small helpers

@kernel
def _asin_deg(sine):
    """AngleDeg::asin_deg: arcsine in degrees, the argument clipped to [-1, 1]."""
    if sine >= 1.0:
        return 90.0
    if sine <= -1.0:
        return -90.0
    return math.asin(sine) * RAD2DEG


@kernel
def _rotate(x, y, deg):
    a = deg * DEG2RAD
    c = math.cos(a)
    s = math.sin(a)
    return c * x - s * y, s * x + c * y


@kernel
def _line_dist(ox, oy, deg, px, py):
    """Line2D(origin, angle).dist(p): distance from p to the line through o in direction deg."""
    a = deg * DEG2RAD
    la = -math.sin(a)
    lb = math.cos(a)
    lc = -la * ox - lb * oy
    return abs((la * px + lb * py + lc) / math.sqrt(la * la + lb * lb))


@kernel
def _line_projection(x1, y1, x2, y2, px, py):
    """Line2D(p1, p2).projection(p): the foot of the perpendicular from p (p itself if the lines are parallel)."""
    la = -(y2 - y1)
    lb = x2 - x1
    lc = -la * x1 - lb * y1
    # perpendicular(p): Line2D(b, -a, a * p.y - b * p.x)
    pa = lb
    pb = -la
    pc = la * py - lb * px
    tmp = la * pb - lb * pa
    if abs(tmp) < 1.0e-10:
        return px, py                           # Vector2D::INVALIDATED in the source (never: |tmp| = |p2 - p1|^2)
    return (lb * pc - pb * lc) / tmp, (pa * lc - la * pc) / tmp


@kernel
def _segment_dist(ox, oy, tx, ty, px, py):
    """Segment2D(o, t).dist(p)."""
    vx = tx - ox
    vy = ty - oy
    length = math.sqrt(vx * vx + vy * vy)
    if length == 0.0:
        return math.sqrt((px - ox) ** 2 + (py - oy) ** 2)
    prod = vx * (px - ox) + vy * (py - oy)
    if 0.0 <= prod <= length * length:
        area2 = (ox - px) * (ty - py) + (tx - px) * (py - oy)
        return abs(area2 / length)
    return math.sqrt(min((px - ox) ** 2 + (py - oy) ** 2, (px - tx) ** 2 + (py - ty) ** 2))


@kernel
def _normalize_accel_vec(vx, vy, ax, ay):
    """PlayerType::normalizeAccel(vel, &accel): shorten accel so vel + accel stays within player_speed_max."""
    mx = vx + ax
    my = vy + ay
    if mx * mx + my * my > P.AGENT_PLAYER_SPEED_MAX * P.AGENT_PLAYER_SPEED_MAX + 0.0001:
        th = atan2_deg(ay, ax)
        rvx, rvy = _rotate(vx, vy, -th)
        max_dash_x = math.sqrt(P.AGENT_PLAYER_SPEED_MAX * P.AGENT_PLAYER_SPEED_MAX - rvy * rvy)
        mag = math.sqrt(ax * ax + ay * ay)
        if mag < 1.0e-6:                        # Vector2D::setLength leaves a null vector alone
            return ax, ay
        scale = (max_dash_x - rvx) / mag
        return ax * scale, ay * scale
    return ax, ay


@kernel
def _can_over_speed_max(dash_power, effort):
    """PlayerType::canOverSpeedMax."""
    return abs(dash_power) * P.DASH_POWER_RATE * effort > P.AGENT_PLAYER_SPEED_MAX * (1.0 - P.PLAYER_DECAY)


@kernel
def _capacity_is_empty(capacity):
    """StaminaModel::capacityIsEmpty."""
    return 0.0 <= capacity <= 1.0e-5


@kernel
def _waits(stamina, effort, recovery, capacity, n):
    """StaminaModel::simulateWaits."""
    for _ in range(n):
        stamina, effort, recovery, capacity = stamina_simulate_wait(stamina, effort, recovery, capacity)
    return stamina, effort, recovery, capacity


@kernel
def _dashes(stamina, effort, recovery, capacity, n, power):
    """StaminaModel::simulateDashes."""
    for _ in range(n):
        stamina, effort, recovery, capacity = stamina_simulate_dash(stamina, effort, recovery, capacity, power)
    return stamina, effort, recovery, capacity


@kernel
def _ball_rand(f):
    """ServerParam::ballRand() as the agents receive it (0 with HFO's --deterministic, game.noise = 0)."""
    return P.BALL_RAND * f.game.noise


@kernel
def _player_rand(f):
    """ServerParam::playerRand() as the agents receive it."""
    return P.PLAYER_RAND * f.game.noise


@kernel
def _bvel(f, k):
    """k's ball velocity stored by the table update (strategy.wm_ball_velocity)."""
    return f.ic[k].ball_vx, f.ic[k].ball_vy


@kernel
def _ball_point(f, k, n):
    """BallObject::inertiaPoint(n) in k's world model."""
    b = f.ball
    vx, vy = _bvel(f, k)
    return inertia_n_step_point(b.x, b.y, vx, vy, n, P.BALL_DECAY)


@kernel
def _goalie_mode(f, k, bx, by, x_thr, y_thr):
    """The recurring ``goalie_mode`` test: k is a goalie, the last kick was not ours, the ball inside our area."""
    p = f.pl[k]
    return p.goalie and p.last_kicker_side != p.side and bx < x_thr and abs(by) < y_thr


@kernel
def _push(info, n, mode, turn, dash, power, angle, sx, sy, ball_dist, stamina):
    """self_cache.push_back(InterceptInfo(...)); returns the new size."""
    if n >= info.shape[0]:
        return n
    r = info[n]
    r.mode = mode
    r.turn = turn
    r.dash = dash
    r.power = power
    r.angle = angle
    r.self_x = sx
    r.self_y = sy
    r.ball_dist = ball_dist
    r.stamina = stamina
    return n + 1


@kernel
def _tmp_push(tmp, n, mode, turn, dash, power, angle, sx, sy, ball_dist, stamina):
    if n >= tmp.shape[0]:
        return n
    tmp[n, _C_MODE] = mode
    tmp[n, _C_TURN] = turn
    tmp[n, _C_DASH] = dash
    tmp[n, _C_POWER] = power
    tmp[n, _C_ANGLE] = angle
    tmp[n, _C_SX] = sx
    tmp[n, _C_SY] = sy
    tmp[n, _C_BDIST] = ball_dist
    tmp[n, _C_STAMINA] = stamina
    return n + 1


@kernel
def _push_row(info, n, tmp, i):
    return _push(info, n, int(tmp[i, _C_MODE]), int(tmp[i, _C_TURN]), int(tmp[i, _C_DASH]), tmp[i, _C_POWER],
                 tmp[i, _C_ANGLE], tmp[i, _C_SX], tmp[i, _C_SY], tmp[i, _C_BDIST], tmp[i, _C_STAMINA])


# =========================================================================== world-model queries

@kernel
def _sorted_from_ball(f, k, opponents, out):
    """Slots of k's opponents (or teammates, not k) sorted by distance from the ball (WorldModel *FromBall)."""
    n = 0
    bx = f.ball.x
    by = f.ball.y
    for j in range(f.pl.shape[0]):
        q = f.pl[j]
        if not q.enabled or j == k:
            continue
        if (q.side != f.pl[k].side) != opponents:
            continue
        d = (q.x - bx) ** 2 + (q.y - by) ** 2
        i = n
        while i > 0 and (f.pl[out[i - 1]].x - bx) ** 2 + (f.pl[out[i - 1]].y - by) ** 2 > d:
            out[i] = out[i - 1]
            i -= 1
        out[i] = j
        n += 1
    return n


@kernel
def _dist_pl(f, i, j):
    return math.sqrt((f.pl[i].x - f.pl[j].x) ** 2 + (f.pl[i].y - f.pl[j].y) ** 2)


@kernel
def _dist_ball(f, j):
    return math.sqrt((f.pl[j].x - f.ball.x) ** 2 + (f.pl[j].y - f.ball.y) ** 2)


# =========================================================================== PlayerIntercept

@kernel
def _pi_control_area(q, bx, by):
    if q.goalie and abs(bx) > THEIR_PENALTY_X and abs(by) < P.PENALTY_AREA_HALF_WIDTH:
        return P.CATCHABLE_AREA
    return P.KICKABLE_AREA


@kernel
def _pi_turn_cycle(q, cycle, control_area, bx, by):
    """PlayerIntercept::predictTurnCycle: 0 or 1 turn (the source's single ``if``)."""
    ix, iy = player_inertia_point(q.x, q.y, q.vx, q.vy, cycle)
    rx = bx - ix
    ry = by - iy
    target_dist = math.sqrt(rx * rx + ry * ry)
    turn_margin = 180.0
    if control_area < target_dist:
        turn_margin = _asin_deg(control_area / target_dist)
    turn_margin = max(turn_margin, PI_MIN_TURN_MARGIN)
    angle_diff = abs(normalize_angle(atan2_deg(ry, rx) - q.body))
    if target_dist < PI_BACK_DASH_DIST and angle_diff > 90.0:
        angle_diff = 180.0 - angle_diff
    return 1 if angle_diff > turn_margin else 0


@kernel
def _pi_can_reach_after_dash(q, n_turn, max_dash, control_area, bx, by):
    """PlayerIntercept::canReachAfterDash (posCount 0: the dash corrections are 0).

    A tackling player needs :func:`~hfo_sim.engine.world.tackle_penalty` more dashes
    (unless the ball comes within its control area by inertia alone).
    """
    px, py = inertia_n_step_point(q.x, q.y, q.vx, q.vy, n_turn + max_dash, P.PLAYER_DECAY)
    d = math.sqrt((bx - px) ** 2 + (by - py) ** 2) - control_area
    if d < 0.0:
        return True
    return cycles_to_reach_distance(d) + tackle_penalty(q) <= max_dash


@kernel
def _pi_predict_final(f, k, j, bc, nbc):
    """PlayerIntercept::predictFinal: reach estimate for the ball's last cached position."""
    q = f.pl[j]
    bx = bc[nbc - 1, 0]
    by = bc[nbc - 1, 1]
    control_area = _pi_control_area(q, bx, by)
    n_turn = _pi_turn_cycle(q, _PI_FINAL_CYCLE, control_area, bx, by)
    ix, iy = player_inertia_point(q.x, q.y, q.vx, q.vy, _PI_FINAL_CYCLE)
    dash_dist = math.sqrt((ix - bx) ** 2 + (iy - by) ** 2) - control_area
    if q.side != f.pl[k].side:
        dash_dist -= _dist_pl(f, k, j) * PI_OPP_DIST_RATE
    if dash_dist < 0.0:
        return nbc
    n_dash = max(1, cycles_to_reach_distance(dash_dist))
    return max(nbc, n_turn + n_dash)


@kernel
def _same_bits(a, b):
    """a and b are the same float, the sign of a zero included."""
    return a == b and math.copysign(1.0, a) == math.copysign(1.0, b)


@kernel
def _pi_predict(f, k, j, bc, nbc, max_cycle):
    """PlayerIntercept::predict: the first cached cycle at which player j (seen by k) can control the ball.

    From the lower bound |y| / real_speed_max of j's distance across the ball's path (plus
    the tackle penalty of a tackling player), up to min(max_cycle, cache size) - 1;
    otherwise predictFinal. The scan depends only on j and the ball k believes in (its
    velocity and the cache size, which is 1 when k can kick), so it is kept in ``f.ic[j]``
    for the other viewers of this field state (:func:`_snapshot_check` clears it): its first
    cycle c answers every max_cycle > c, and predictFinal every other.
    """
    wvx, wvy = _bvel(f, k)
    t = f.ic[j]
    if not (t.pi_valid and t.pi_nbc == nbc and _same_bits(t.pi_bvx, wvx) and _same_bits(t.pi_bvy, wvy)):
        t.pi_cycle = _pi_scan(f, k, j, bc, nbc)
        t.pi_bvx = wvx
        t.pi_bvy = wvy
        t.pi_nbc = nbc
        t.pi_valid = True
    if 0 <= t.pi_cycle < max_cycle:
        return t.pi_cycle
    return _pi_predict_final(f, k, j, bc, nbc)


@kernel
def _pi_scan(f, k, j, bc, nbc):
    """PlayerIntercept::predict's loop over every cached cycle: the first at which j controls the ball, or -1."""
    wvx, wvy = _bvel(f, k)
    q = f.pl[j]
    b = f.ball
    rx, ry = _rotate(q.x - b.x, q.y - b.y, -atan2_deg(wvy, wvx))
    min_cycle = max(0, int(math.floor(abs(ry) / P.REAL_SPEED_MAX)) + tackle_penalty(q))
    for cycle in range(min_cycle, nbc):
        bx = bc[cycle, 0]
        by = bc[cycle, 1]
        control_area = _pi_control_area(q, bx, by)
        if control_area + P.REAL_SPEED_MAX * cycle + PI_NEVER_REACH_BUF < math.sqrt((q.x - bx) ** 2 + (q.y - by) ** 2):
            continue
        n_turn = _pi_turn_cycle(q, cycle, control_area, bx, by)
        n_dash = cycle - n_turn
        if n_dash < 0:
            continue
        if _pi_can_reach_after_dash(q, n_turn, n_dash, control_area, bx, by):
            return cycle
    return -1


# =========================================================================== SelfInterceptV13: one step

@kernel
def _predict_no_dash(f, k, info, n):
    """SelfInterceptV13::predictNoDash: the ball comes within control without a dash. Returns (found, n)."""
    wvx, wvy = _bvel(f, k)
    p = f.pl[k]
    b = f.ball
    mnx = p.x + p.vx
    mny = p.y + p.vy
    bnx = b.x + wvx
    bny = b.y + wvy
    goalie_mode = _goalie_mode(f, k, bnx, bny, OUR_PENALTY_X, P.PENALTY_AREA_HALF_WIDTH)
    control_area = P.CATCHABLE_AREA if goalie_mode else P.KICKABLE_AREA
    relx, rely = _rotate(bnx - mnx, bny - mny, -p.body)
    ball_noise = math.sqrt(wvx * wvx + wvy * wvy) * _ball_rand(f)
    next_ball_dist = math.sqrt(relx * relx + rely * rely)
    if next_ball_dist > control_area - ONE_STEP_NOISE_BUF - ball_noise:
        return False, n
    if not goalie_mode and next_ball_dist > P.PLAYER_SIZE + P.BALL_SIZE:
        rate = kick_rate(next_ball_dist, atan2_deg(rely, relx))
        next_speed = math.sqrt(wvx * wvx + wvy * wvy) * P.BALL_DECAY
        if P.MAX_POWER * rate <= next_speed * P.BALL_DECAY * 1.1:
            return False, n                     # maybe cannot stop the ball
    stamina, _, _, _ = stamina_simulate_wait(p.stamina, p.effort, p.recovery, p.capacity)
    n = _push(info, n, _MODE_NORMAL, _I1, _I0, 0.0, 0.0, mnx, mny, next_ball_dist, stamina)
    return True, n


@kernel
def _one_step_dash_power(f, k, ball_rel_x, ball_rel_y, dash_angle, max_forward_accel_x, max_back_accel_x):
    """SelfInterceptV13::getOneStepDashPower: the smallest power putting the ball at the best trap distance.

    Quirk kept: the dash-direction rate is taken of the *global* dash angle.
    Returns -1000 when no trap distance is reachable.
    """
    p = f.pl[k]
    dash_rate = p.effort * P.DASH_POWER_RATE * dash_dir_rate(dash_angle)
    best_forward = P.PLAYER_SIZE + 0.5 * P.KICKABLE_MARGIN + P.BALL_SIZE
    best_backward = P.PLAYER_SIZE + 0.3 * P.KICKABLE_MARGIN + P.BALL_SIZE
    if abs(ball_rel_y) > best_forward:
        return ball_rel_x / dash_rate           # just put the ball on the side
    fwd2 = best_forward * best_forward - ball_rel_y * ball_rel_y
    bwd2 = best_backward * best_backward - ball_rel_y * ball_rel_y
    min_power = 10000.0
    if fwd2 >= 0.0 and bwd2 >= 0.0:             # the source's sqrt of a negative gives NaN: no trap loop
        forward_trap = ball_rel_x - math.sqrt(fwd2)
        backward_trap = ball_rel_x + math.sqrt(bwd2)
        x_step = (backward_trap - forward_trap) / 5.0
        if x_step > 0.0:
            accel_x = forward_trap
            while accel_x < backward_trap + 0.01:
                if (accel_x >= 0.0 and max_forward_accel_x > accel_x) or (accel_x < 0.0 and max_back_accel_x < accel_x):
                    power = accel_x / dash_rate
                    if abs(power) < abs(min_power):
                        min_power = power
                accel_x += x_step
    if min_power < 1000.0:
        return min_power
    return -1000.0


@kernel
def _one_dash_adjust(f, k, dash_angle, fax, fay, bax, bay, control_area, tmp, nt):
    """SelfInterceptV13::predictOneDashAdjust: one dash along dash_angle that brings the ball under control.

    Appends the solution to tmp; returns (found, nt).
    """
    wvx, wvy = _bvel(f, k)
    p = f.pl[k]
    b = f.ball
    control_buf = control_area - ONE_DASH_CONTROL_BUF
    dash_dir = normalize_angle(dash_angle - p.body)
    bnx = b.x + wvx
    bny = b.y + wvy
    snx = p.x + p.vx
    sny = p.y + p.vy
    brx, bry = _rotate(bnx - snx, bny - sny, -dash_angle)
    frx, fry = _rotate(fax, fay, -dash_angle)
    krx, kry = _rotate(bax, bay, -dash_angle)
    dash_rate = p.effort * P.DASH_POWER_RATE * dash_dir_rate(dash_dir)
    if abs(bry) > control_buf or _segment_dist(frx, fry, krx, kry, brx, bry) > control_buf:
        return False, nt
    dash_power = -1000.0
    if krx < brx < frx:
        dash_power = _one_step_dash_power(f, k, brx, bry, dash_angle, frx, krx)
    if dash_power < -999.0 and frx < brx:
        if math.sqrt((brx - frx) ** 2 + (bry - fry) ** 2) < control_buf:
            dash_power = frx / dash_rate
    if dash_power < -999.0 and brx < krx:
        if math.sqrt((brx - krx) ** 2 + (bry - kry) ** 2) < control_buf:
            dash_power = krx / dash_rate
    if dash_power < -999.0 and krx < brx < frx:
        dash_power = brx / dash_rate
    if dash_power < -999.0:
        return False, nt
    a = dash_angle * DEG2RAD
    vx = p.vx + dash_power * dash_rate * math.cos(a)
    vy = p.vy + dash_power * dash_rate * math.sin(a)
    mx = p.x + vx
    my = p.y + vy
    stamina, _, _, capacity = stamina_simulate_dash(p.stamina, p.effort, p.recovery, p.capacity, dash_power)
    mode = INFO_NORMAL
    if stamina < RECOVER_DEC_THR_VALUE and not _capacity_is_empty(capacity):
        mode = INFO_EXHAUST
    nt = _tmp_push(tmp, nt, float(mode), 0.0, 1.0, dash_power, dash_dir, mx, my,
                   math.sqrt((mx - bnx) ** 2 + (my - bny) ** 2), stamina)
    return True, nt


@kernel
def _predict_one_dash(f, k, info, n, tmp):
    """SelfInterceptV13::predictOneDash: the best single dash (8 directions; stamina-saving power, then full power)."""
    wvx, wvy = _bvel(f, k)
    p = f.pl[k]
    b = f.ball
    bnx = b.x + wvx
    bny = b.y + wvy
    goalie_mode = _goalie_mode(f, k, bnx, bny, OUR_PENALTY_X, P.PENALTY_AREA_HALF_WIDTH)
    control_area = P.CATCHABLE_AREA if goalie_mode else P.KICKABLE_AREA
    rate = p.effort * P.DASH_POWER_RATE
    nt = _I0
    for i in range(N_DASH_DIRS):
        d = DASH_DIR_MIN + DASH_DIR_STEP * i
        dash_angle = normalize_angle(p.body + discretize_dash_angle(min(max(d, P.MIN_DASH_ANGLE), P.MAX_DASH_ANGLE)))
        dash_rate = rate * dash_dir_rate(d)
        forward_power = min(max(p.stamina - RECOVER_DEC_THR_VALUE - 1.0, 0.0), P.MAX_DASH_POWER)
        back_power = min(max((p.stamina - RECOVER_DEC_THR_VALUE - 1.0) * -0.5, P.MIN_DASH_POWER), 0.0)
        a = dash_angle * DEG2RAD
        c = math.cos(a)
        s = math.sin(a)
        fax, fay = _normalize_accel_vec(p.vx, p.vy, forward_power * dash_rate * c, forward_power * dash_rate * s)
        bax, bay = _normalize_accel_vec(p.vx, p.vy, back_power * dash_rate * c, back_power * dash_rate * s)
        ok, nt = _one_dash_adjust(f, k, dash_angle, fax, fay, bax, bay, control_area, tmp, nt)
        if ok:
            continue
        if abs(forward_power - P.MAX_DASH_POWER) < 1.0 and abs(back_power - P.MIN_DASH_POWER) < 1.0:
            continue
        fax, fay = _normalize_accel_vec(p.vx, p.vy, P.MAX_DASH_POWER * dash_rate * c, P.MAX_DASH_POWER * dash_rate * s)
        bax, bay = _normalize_accel_vec(p.vx, p.vy, P.MIN_DASH_POWER * dash_rate * c, P.MIN_DASH_POWER * dash_rate * s)
        ok, nt = _one_dash_adjust(f, k, dash_angle, fax, fay, bax, bay, control_area, tmp, nt)
    if nt == 0:
        return n
    safety_ball_dist = max(control_area - SAFETY_BALL_DIST_BUF - math.sqrt(wvx * wvx + wvy * wvy) * _ball_rand(f),
                           SAFETY_BALL_DIST_MIN)
    best = _I0
    for i in range(1, nt):
        if tmp[best, _C_BDIST] < safety_ball_dist and tmp[i, _C_BDIST] < safety_ball_dist:
            if tmp[best, _C_STAMINA] < tmp[i, _C_STAMINA]:
                best = i
        else:
            if (tmp[best, _C_BDIST] > tmp[i, _C_BDIST]
                    or (abs(tmp[best, _C_BDIST] - tmp[i, _C_BDIST]) < 0.001
                        and tmp[best, _C_STAMINA] < tmp[i, _C_STAMINA])):
                best = i
    return _push_row(info, n, tmp, best)


@kernel
def _predict_one_step(f, k, info, n, tmp):
    """SelfInterceptV13::predictOneStep: no dash, or else the best single dash (next cycle's ball)."""
    wvx, wvy = _bvel(f, k)
    p = f.pl[k]
    b = f.ball
    bnx = b.x + wvx
    bny = b.y + wvy
    goalie_mode = _goalie_mode(f, k, bnx, bny, OUR_PENALTY_X, P.PENALTY_AREA_HALF_WIDTH)
    control_area = P.CATCHABLE_AREA if goalie_mode else P.KICKABLE_AREA
    if math.sqrt((b.x - p.x) ** 2 + (b.y - p.y) ** 2) > P.BALL_SPEED_MAX + P.REAL_SPEED_MAX + control_area:
        return n
    found, n = _predict_no_dash(f, k, info, n)
    if found:
        return n
    return _predict_one_dash(f, k, info, n, tmp)


# =========================================================================== SelfInterceptV13: short step

@kernel
def _turn_cycle_short(f, k, cycle, bx, by, back_dash, turn_margin_dist):
    """SelfInterceptV13::predictTurnCycleShort (and the identical predictTurnCycleLong with dist control_area - 0.1).

    Returns (n_turn, dash_angle).
    """
    p = f.pl[k]
    ix, iy = player_inertia_point(p.x, p.y, p.vx, p.vy, cycle)
    rx = bx - ix
    ry = by - iy
    target_dist = math.sqrt(rx * rx + ry * ry)
    target_angle = atan2_deg(ry, rx)
    body_angle = normalize_angle(p.body + 180.0) if back_dash else p.body
    angle_diff = abs(normalize_angle(target_angle - body_angle))
    turn_margin = 180.0
    if turn_margin_dist < target_dist:
        turn_margin = max(MIN_TURN_THR, _asin_deg(turn_margin_dist / target_dist))
    n_turn = 0
    if angle_diff > turn_margin:
        speed = math.sqrt(p.vx * p.vx + p.vy * p.vy)
        while angle_diff > turn_margin:
            angle_diff -= effective_turn(P.MAX_MOMENT, speed)
            speed *= P.PLAYER_DECAY
            n_turn += 1
    dash_angle = body_angle
    if n_turn > 0:
        angle_diff = max(0.0, angle_diff)
        if normalize_angle(target_angle - body_angle) > 0.0:
            dash_angle = normalize_angle(target_angle - angle_diff)
        else:
            dash_angle = normalize_angle(target_angle + angle_diff)
    return n_turn, dash_angle


@kernel
def _dash_cycle_short(f, k, cycle, n_turn, bx, by, dash_angle, control_area, save_recovery, back_dash, tmp, nt):
    """SelfInterceptV13::predictDashCycleShort: after n_turn turns, dashes that stop the player at the ball."""
    p = f.pl[k]
    recover_dec_thr = RECOVER_DEC_THR_VALUE + 1.0
    max_dash = cycle - n_turn
    mix, miy = player_inertia_point(p.x, p.y, p.vx, p.vy, cycle)
    mx, my = player_inertia_point(p.x, p.y, p.vx, p.vy, n_turn)
    decay_n = P.PLAYER_DECAY ** n_turn
    vx = p.vx * decay_n
    vy = p.vy * decay_n
    stamina, effort, recovery, capacity = _waits(p.stamina, p.effort, p.recovery, p.capacity, n_turn)
    ctrl2 = (control_area - CONTROL_AREA_BUF) ** 2
    if (mix - bx) ** 2 + (miy - by) ** 2 < ctrl2:
        ts, _, _, _ = _waits(stamina, effort, recovery, capacity, cycle - n_turn)
        nt = _tmp_push(tmp, nt, float(INFO_NORMAL), float(n_turn), float(cycle - n_turn), 0.0, 0.0, mix, miy,
                       math.sqrt((mix - bx) ** 2 + (miy - by) ** 2), ts)
    target_angle = atan2_deg(by - miy, bx - mix)
    if abs(normalize_angle(target_angle - dash_angle)) > 90.0:
        return nt
    a = dash_angle * DEG2RAD
    ux = math.cos(a)
    uy = math.sin(a)
    first_dash_power = 0.0
    for n_dash in range(1, max_dash + 1):
        brx, _ = _rotate(bx - mx, by - my, -dash_angle)
        first_speed = calc_first_term_geom_series(brx, P.PLAYER_DECAY, max_dash - n_dash + 1)
        rvx, _ = _rotate(vx, vy, -dash_angle)
        required_accel = first_speed - rvx
        dash_power = required_accel / (effort * P.DASH_POWER_RATE)
        if back_dash:
            dash_power = -dash_power
        if save_recovery:
            available = max(0.0, stamina - recover_dec_thr)
        else:
            available = stamina + P.AGENT_EXTRA_STAMINA
        if back_dash:
            dash_power = min(max(dash_power, P.MIN_DASH_POWER), 0.0)
            dash_power = max(dash_power, available * -0.5)
        else:
            dash_power = min(max(dash_power, 0.0), P.MAX_DASH_POWER)
            dash_power = min(available, dash_power)
        if n_dash == 1:
            first_dash_power = dash_power
        accel_mag = abs(dash_power * effort * P.DASH_POWER_RATE)
        vx += ux * accel_mag
        vy += uy * accel_mag
        mx += vx
        my += vy
        vx *= P.PLAYER_DECAY
        vy *= P.PLAYER_DECAY
        stamina, effort, recovery, capacity = stamina_simulate_dash(stamina, effort, recovery, capacity, dash_power)
    if ((mx - bx) ** 2 + (my - by) ** 2 < ctrl2
            or (mx - p.x) ** 2 + (my - p.y) ** 2 > (bx - p.x) ** 2 + (by - p.y) ** 2):
        mode = INFO_NORMAL
        if stamina < RECOVER_DEC_THR_VALUE and not _capacity_is_empty(capacity):
            mode = INFO_EXHAUST
        nt = _tmp_push(tmp, nt, float(mode), float(n_turn), float(cycle - n_turn), first_dash_power, 0.0, mx, my,
                       math.sqrt((mx - bx) ** 2 + (my - by) ** 2), stamina)
    return nt


@kernel
def _turn_dash_short(f, k, cycle, bx, by, control_area, save_recovery, back_dash, turn_margin_dist, tmp, nt):
    """SelfInterceptV13::predictTurnDashShort."""
    n_turn, dash_angle = _turn_cycle_short(f, k, cycle, bx, by, back_dash, turn_margin_dist)
    if n_turn > cycle:
        return nt
    return _dash_cycle_short(f, k, cycle, n_turn, bx, by, dash_angle, control_area, save_recovery, back_dash,
                             tmp, nt)


@kernel
def _adjust_omni_dash(f, k, cycle, bx, by, control_area, save_recovery, back_dash, dash_rel_dir):
    """SelfInterceptV13::predictAdjustOmniDash: up to 2 side dashes that bring the player onto the ball's body line.

    Returns (n_omni_dash or -1, first_dash_power, x, y, vx, vy, stamina, effort,
    recovery, capacity) after the omni dashes.
    """
    p = f.pl[k]
    recover_dec_thr = RECOVER_DEC_THR_VALUE + 1.0
    max_omni_dash = min(OMNI_MAX_DASH, cycle)
    body_angle = normalize_angle(p.body + 180.0) if back_dash else p.body
    mix, miy = player_inertia_point(p.x, p.y, p.vx, p.vy, cycle)
    mx = p.x
    my = p.y
    vx = p.vx
    vy = p.vy
    stamina = p.stamina
    effort = p.effort
    recovery = p.recovery
    capacity = p.capacity
    if _line_dist(bx, by, body_angle, mix, miy) < control_area - OMNI_LINE_BUF:
        return 0, 0.0, mx, my, vx, vy, stamina, effort, recovery, capacity
    dash_angle = normalize_angle(body_angle + discretize_dash_angle(min(max(dash_rel_dir, P.MIN_DASH_ANGLE),
                                                                        P.MAX_DASH_ANGLE)))
    a = dash_angle * DEG2RAD
    ux = math.cos(a)
    uy = math.sin(a)
    dir_rate = dash_dir_rate(dash_rel_dir)
    first_dash_power = 0.0
    for n_omni in range(1, max_omni_dash + 1):
        first_speed = calc_first_term_geom_series(max(0.0, _line_dist(bx, by, body_angle, mx, my)),
                                                  P.PLAYER_DECAY, cycle - n_omni + 1)
        rvx, _ = _rotate(vx, vy, -dash_angle)
        required_accel = first_speed - rvx
        if abs(required_accel) < 0.01:
            return n_omni - 1, first_dash_power, mx, my, vx, vy, stamina, effort, recovery, capacity
        dash_power = required_accel / (effort * P.DASH_POWER_RATE * dir_rate)
        if save_recovery:
            available = max(0.0, stamina - recover_dec_thr)
        else:
            available = stamina + P.AGENT_EXTRA_STAMINA
        if back_dash:
            dash_power = min(max(dash_power, P.MIN_DASH_POWER), 0.0)
            dash_power = max(dash_power, available * -0.5)
        else:
            dash_power = min(max(dash_power, 0.0), P.MAX_DASH_POWER)
            dash_power = min(available, dash_power)
        if n_omni == 1:
            first_dash_power = dash_power
        accel_mag = abs(dash_power) * effort * P.DASH_POWER_RATE * dir_rate
        vx += ux * accel_mag
        vy += uy * accel_mag
        mx += vx
        my += vy
        vx *= P.PLAYER_DECAY
        vy *= P.PLAYER_DECAY
        stamina, effort, recovery, capacity = stamina_simulate_dash(stamina, effort, recovery, capacity, dash_power)
        ix, iy = player_inertia_point(mx, my, vx, vy, cycle - n_omni)
        if _line_dist(bx, by, body_angle, ix, iy) < control_area - CONTROL_AREA_BUF:
            return n_omni, first_dash_power, mx, my, vx, vy, stamina, effort, recovery, capacity
    return -1, first_dash_power, mx, my, vx, vy, stamina, effort, recovery, capacity


@kernel
def _omni_dash_short(f, k, cycle, bx, by, control_area, save_recovery, back_dash, tmp, nt):
    """SelfInterceptV13::predictOmniDashShort: side dashes onto the ball's line, then dashes along the body."""
    p = f.pl[k]
    recover_dec_thr = RECOVER_DEC_THR_VALUE + 1.0
    body_angle = normalize_angle(p.body + 180.0) if back_dash else p.body
    mix, miy = player_inertia_point(p.x, p.y, p.vx, p.vy, cycle)
    if _line_dist(bx, by, body_angle, mix, miy) < control_area - OMNI_LINE_BUF:
        return nt
    target_angle = atan2_deg(by - miy, bx - mix)
    ba = body_angle * DEG2RAD
    bux = math.cos(ba)
    buy = math.sin(ba)
    for i in range(N_DASH_DIRS):
        d = DASH_DIR_MIN + DASH_DIR_STEP * i
        if abs(d) < 1.0:
            continue
        rel = discretize_dash_angle(min(max(d, P.MIN_DASH_ANGLE), P.MAX_DASH_ANGLE))
        dash_angle = normalize_angle(body_angle + rel)
        if abs(normalize_angle(dash_angle - target_angle)) > OMNI_MAX_ANGLE_DIFF:
            continue
        (n_omni, first_dash_power, mx, my, vx, vy,
         stamina, effort, recovery, capacity) = _adjust_omni_dash(f, k, cycle, bx, by, control_area,
                                                                   save_recovery, back_dash, d)
        if n_omni < 0:
            continue
        if n_omni == 0:
            continue
        ix, iy = player_inertia_point(mx, my, vx, vy, cycle - n_omni)
        trx, _ = _rotate(bx - ix, by - iy, -body_angle)
        if (back_dash and trx > 0.0) or (not back_dash and trx < 0.0):
            continue
        for n_dash in range(n_omni + 1, cycle + 1):
            brx, _ = _rotate(bx - mx, by - my, -body_angle)
            first_speed = calc_first_term_geom_series(brx, P.PLAYER_DECAY, cycle - n_dash + 1)
            rvx, _ = _rotate(vx, vy, -body_angle)
            required_accel = first_speed - rvx
            dash_power = required_accel / (effort * P.DASH_POWER_RATE)
            if back_dash:
                dash_power = -dash_power
            if save_recovery:
                available = max(0.0, stamina - recover_dec_thr)
            else:
                available = stamina + P.AGENT_EXTRA_STAMINA
            if back_dash:
                dash_power = min(max(dash_power, P.MIN_DASH_POWER), 0.0)
                dash_power = max(dash_power, available * -0.5)
            else:
                dash_power = min(max(dash_power, 0.0), P.MAX_DASH_POWER)
                dash_power = min(available, dash_power)
            accel_mag = abs(dash_power) * effort * P.DASH_POWER_RATE
            vx += bux * accel_mag
            vy += buy * accel_mag
            mx += vx
            my += vy
            vx *= P.PLAYER_DECAY
            vy *= P.PLAYER_DECAY
            stamina, effort, recovery, capacity = stamina_simulate_dash(stamina, effort, recovery, capacity,
                                                                        dash_power)
        movx = mx - p.x
        movy = my - p.y
        move_r = math.sqrt(movx * movx + movy * movy)
        relx, _ = _rotate(bx - p.x, by - p.y, -atan2_deg(movy, movx))
        if (mx - bx) ** 2 + (my - by) ** 2 < (control_area - CONTROL_AREA_BUF) ** 2 or move_r > abs(relx):
            mode = INFO_NORMAL
            if recovery < p.recovery and not _capacity_is_empty(capacity):
                mode = INFO_EXHAUST
            nt = _tmp_push(tmp, nt, float(mode), 0.0, float(cycle), first_dash_power, d, mx, my,
                           math.sqrt((mx - bx) ** 2 + (my - by) ** 2), stamina)
    return nt


@kernel
def _predict_short_step(f, k, max_cycle, save_recovery, info, n, tmp):
    """SelfInterceptV13::predictShortStep: cycles 2..5, turn-dash forward/back and omni dashes; the best per cycle."""
    wvx, wvy = _bvel(f, k)
    p = f.pl[k]
    b = f.ball
    max_loop = min(MAX_SHORT_STEP, max_cycle)
    pen_area_x = OUR_PENALTY_X - 0.5
    pen_area_y = P.PENALTY_AREA_HALF_WIDTH - 0.5
    _, ry = _rotate(p.x - b.x, p.y - b.y, -atan2_deg(wvy, wvx))
    min_cycle = int(math.ceil((abs(ry) - P.KICKABLE_AREA) / P.REAL_SPEED_MAX))
    if min_cycle >= max_loop:
        return n
    if min_cycle < 2:
        min_cycle = 2
    bx, by = _ball_point(f, k, min_cycle - 1)
    dn = P.BALL_DECAY ** (min_cycle - 1)
    bvx = wvx * dn
    bvy = wvy * dn
    for cycle in range(min_cycle, max_loop + 1):
        nt = _I0
        bx += bvx
        by += bvy
        bvx *= P.BALL_DECAY
        bvy *= P.BALL_DECAY
        goalie_mode = _goalie_mode(f, k, bx, by, pen_area_x, pen_area_y)
        control_area = P.CATCHABLE_AREA if goalie_mode else P.KICKABLE_AREA
        if (control_area + P.REAL_SPEED_MAX * cycle) ** 2 < (p.x - bx) ** 2 + (p.y - by) ** 2:
            continue
        nt = _turn_dash_short(f, k, cycle, bx, by, control_area, save_recovery, _FORWARD,
                              max(0.1, control_area - TURN_MARGIN_NEAR_BUF), tmp, nt)
        nt = _turn_dash_short(f, k, cycle, bx, by, control_area, save_recovery, _FORWARD,
                              max(0.1, control_area - CONTROL_AREA_BUF), tmp, nt)
        nt = _turn_dash_short(f, k, cycle, bx, by, control_area, save_recovery, _BACK,
                              max(0.1, control_area - TURN_MARGIN_NEAR_BUF), tmp, nt)
        nt = _turn_dash_short(f, k, cycle, bx, by, control_area, save_recovery, _BACK,
                              control_area - CONTROL_AREA_BUF, tmp, nt)
        if cycle <= OMNI_MAX_CYCLE:
            nt = _omni_dash_short(f, k, cycle, bx, by, control_area, save_recovery, _FORWARD, tmp, nt)
        if nt == 0:
            continue
        safety_ball_dist = max(control_area - SAFETY_BALL_DIST_BUF
                               - math.sqrt((b.x - bx) ** 2 + (b.y - by) ** 2) * _ball_rand(f),
                               SAFETY_BALL_DIST_MIN)
        best = _I0
        for i in range(1, nt):
            if tmp[best, _C_BDIST] < safety_ball_dist and tmp[i, _C_BDIST] < safety_ball_dist:
                if tmp[best, _C_TURN] > tmp[i, _C_TURN]:
                    best = i
                elif tmp[best, _C_TURN] == tmp[i, _C_TURN] and tmp[best, _C_STAMINA] < tmp[i, _C_STAMINA]:
                    best = i
            else:
                if tmp[best, _C_TURN] >= tmp[i, _C_TURN] and (
                        tmp[best, _C_BDIST] > tmp[i, _C_BDIST]
                        or (abs(tmp[best, _C_BDIST] - tmp[i, _C_BDIST]) < 0.001
                            and tmp[best, _C_STAMINA] < tmp[i, _C_STAMINA])):
                    best = i
        n = _push_row(info, n, tmp, best)
    return n


# =========================================================================== SelfInterceptV13: long step

@kernel
def _can_back_dash_chase(f, k, cycle, angle_diff):
    """SelfInterceptV13::canBackDashChase."""
    p = f.pl[k]
    if angle_diff < BACK_DASH_THR_ANGLE:
        return False
    opp_kick = p.last_kicker_side != p.side
    if (not p.goalie or not opp_kick) and cycle >= BACK_DASH_MAX_CYCLE:
        return False
    if p.goalie and opp_kick and cycle >= BACK_DASH_MAX_CYCLE:
        if cycle >= GOALIE_BACK_DASH_MAX_CYCLE:
            return False
        bx, by = _ball_point(f, k, cycle)
        if math.sqrt((bx + P.PITCH_HALF_LENGTH) ** 2 + by * by) > GOALIE_BACK_DASH_GOAL_DIST:
            return False
    total_consume = -P.MIN_DASH_POWER * 2.0 * cycle
    total_recover = P.STAMINA_INC_MAX * p.recovery * (cycle - 1)
    result_stamina = p.stamina - total_consume + total_recover
    if result_stamina < RECOVER_DEC_THR_VALUE + BACK_DASH_STAMINA_MARGIN:
        return False
    return True


@kernel
def _predict_turn_cycle(f, k, cycle, bx, by, control_area):
    """SelfInterceptV13::predictTurnCycle: turns (with 10% less moment than max) to face the ball point.

    Quirk kept: after turning, the dash angle is put on the far side of the target
    (target + remaining difference when the target was to the left). Returns
    (n_turn, dash_angle, back_dash).
    """
    p = f.pl[k]
    ix, iy = player_inertia_point(p.x, p.y, p.vx, p.vy, cycle)
    rx = bx - ix
    ry = by - iy
    target_angle = atan2_deg(ry, rx)
    dash_angle = p.body
    angle_diff = normalize_angle(target_angle - dash_angle)
    diff_is_positive = angle_diff > 0.0
    angle_diff = abs(angle_diff)
    target_dist = math.sqrt(rx * rx + ry * ry)
    turn_margin = 180.0
    control_buf = max(TURN_CONTROL_BUF_MIN, control_area - TURN_CONTROL_BUF)
    if control_buf < target_dist:
        turn_margin = _asin_deg(control_buf / target_dist)
    turn_margin = max(turn_margin, MIN_TURN_THR)
    back_dash = False
    if _can_back_dash_chase(f, k, cycle, angle_diff):
        back_dash = True
        dash_angle = normalize_angle(dash_angle + 180.0)
        angle_diff = 180.0 - angle_diff
    max_moment = P.MAX_MOMENT * (1.0 - _player_rand(f))
    speed = math.sqrt(p.vx * p.vx + p.vy * p.vy)
    n_turn = 0
    while angle_diff > turn_margin:
        angle_diff -= effective_turn(max_moment, speed)
        speed *= P.PLAYER_DECAY
        n_turn += 1
    if n_turn > 0:
        angle_diff = max(0.0, angle_diff)
        dash_angle = normalize_angle(target_angle + (angle_diff if diff_is_positive else -angle_diff))
    return n_turn, dash_angle, back_dash


@kernel
def _can_reach_after_dash(f, k, n_turn, n_dash, bx, by, control_area, save_recovery, dash_angle, back_dash,
                          info, n):
    """SelfInterceptV13::canReachAfterDash: full-power dashes (stamina permitting) along dash_angle reach the ball.

    Success when the player runs past the ball's (noise-widened) position along the dash
    line, or ends close enough to it. Returns (reached, n).
    """
    p = f.pl[k]
    b = f.ball
    player_noise_rate = 1.0 - _player_rand(f) * 0.01
    mix, miy = player_inertia_point(p.x, p.y, p.vx, p.vy, n_turn + n_dash)
    recover_dec_thr = RECOVER_DEC_THR_VALUE           # here without the + 1 of the other predictors
    brx, bry = _rotate(bx - p.x, by - p.y, -dash_angle)
    ball_noise = math.sqrt((b.x - bx) ** 2 + (b.y - by) ** 2) * _ball_rand(f) * 0.5
    noised_ball_x = brx + ball_noise
    k_turn = (1.0 - P.PLAYER_DECAY ** n_turn) / (1.0 - P.PLAYER_DECAY)
    tx, ty = _rotate(p.vx * k_turn, p.vy * k_turn, -dash_angle)
    dn = P.PLAYER_DECAY ** n_turn
    tvx, tvy = _rotate(p.vx * dn, p.vy * dn, -dash_angle)
    stamina, effort, recovery, capacity = _waits(p.stamina, p.effort, p.recovery, p.capacity, n_turn)
    prev_effort = effort
    dash_power_abs = P.MAX_DASH_POWER
    dash_accel_x = dash_power_abs * effort * P.DASH_POWER_RATE
    can_over = _can_over_speed_max(dash_power_abs, effort)
    sign = -1.0 if back_dash else 1.0
    first_dash_power = dash_power_abs * sign
    smax2 = P.AGENT_PLAYER_SPEED_MAX * P.AGENT_PLAYER_SPEED_MAX
    for i in range(n_dash):
        if save_recovery:
            available = max(0.0, stamina - recover_dec_thr)
        else:
            available = stamina + P.AGENT_EXTRA_STAMINA
        if back_dash:
            available *= 0.5
        available = min(max(0.0, available), P.MAX_DASH_POWER)
        if available < dash_power_abs or effort < prev_effort or (not can_over and dash_power_abs < available):
            dash_power_abs = available
            dash_accel_x = dash_power_abs * effort * P.DASH_POWER_RATE
            can_over = _can_over_speed_max(dash_power_abs, effort)
            if i == 0:
                first_dash_power = dash_power_abs * sign
        tvx += dash_accel_x
        if can_over and tvx * tvx + tvy * tvy > smax2:
            tvx -= dash_accel_x
            max_dash_x = math.sqrt(smax2 - tvy * tvy)
            dash_accel_x = max_dash_x - tvx
            dash_power_abs = abs(dash_accel_x / (effort * P.DASH_POWER_RATE))
            tvx += dash_accel_x
            can_over = _can_over_speed_max(dash_power_abs, effort)
        tx += tvx
        ty += tvy
        tvx *= P.PLAYER_DECAY
        tvy *= P.PLAYER_DECAY
        stamina, effort, recovery, capacity = stamina_simulate_dash(stamina, effort, recovery, capacity,
                                                                    dash_power_abs * sign)
        if tx * player_noise_rate + REACH_RUN_OVER_MARGIN > noised_ball_x:
            gx, gy = _rotate(tx, ty, dash_angle)
            fx = p.x + gx
            fy = p.y + gy
            if (mix - fx) ** 2 + (miy - fy) ** 2 > 0.01:
                fx, fy = _line_projection(mix, miy, fx, fy, bx, by)
            stamina, effort, recovery, capacity = _waits(stamina, effort, recovery, capacity, n_dash - (i + 1))
            mode = INFO_NORMAL
            if recovery < p.recovery and not _capacity_is_empty(capacity):
                mode = INFO_EXHAUST
            n = _push(info, n, mode, n_turn, n_dash, first_dash_power, 0.0, fx, fy,
                      math.sqrt((fx - bx) ** 2 + (fy - by) ** 2), stamina)
            return True, n
    player_travel = math.sqrt(tx * tx + ty * ty)
    player_noise = player_travel * _player_rand(f) * 0.5
    last_ball_dist = math.sqrt((brx - tx) ** 2 + (bry - ty) ** 2)
    buf = REACH_LAST_BUF + player_noise + ball_noise
    if last_ball_dist < max(control_area - REACH_LAST_BUF_MAX, control_area - buf):
        gx, gy = _rotate(tx, ty, dash_angle)
        fx = p.x + gx
        fy = p.y + gy
        mode = INFO_NORMAL
        if recovery < p.recovery and not _capacity_is_empty(capacity):
            mode = INFO_EXHAUST
        n = _push(info, n, mode, n_turn, n_dash, first_dash_power, 0.0, fx, fy,
                  math.sqrt((fx - bx) ** 2 + (fy - by) ** 2), stamina)
        return True, n
    return False, n


@kernel
def _predict_final(f, k, max_cycle, info, n):
    """SelfInterceptV13::predictFinal: register the ball's final point (turns + full-power dashes to it)."""
    p = f.pl[k]
    mfx, mfy = player_inertia_point(p.x, p.y, p.vx, p.vy, _I100)
    bfx, bfy = _ball_point(f, k, _I100)
    goalie_mode = _goalie_mode(f, k, bfx, bfy, OUR_PENALTY_X, P.PENALTY_AREA_HALF_WIDTH)
    control_area = P.CATCHABLE_AREA - FINAL_GOALIE_BUF if goalie_mode else P.KICKABLE_AREA
    n_turn, _, _ = _predict_turn_cycle(f, k, _I100, bfx, bfy, control_area)
    dash_dist = math.sqrt((mfx - bfx) ** 2 + (mfy - bfy) ** 2) - control_area
    n_dash = cycles_to_reach_distance(dash_dist)
    if max_cycle > n_turn + n_dash:
        n_dash = max_cycle - n_turn
    stamina, effort, recovery, capacity = _waits(p.stamina, p.effort, p.recovery, p.capacity, n_turn)
    stamina, effort, recovery, capacity = _dashes(stamina, effort, recovery, capacity, n_dash, P.MAX_DASH_POWER)
    return _push(info, n, _MODE_NORMAL, n_turn, n_dash, P.MAX_DASH_POWER, 0.0, bfx, bfy, 0.0, stamina)


@kernel
def _predict_long_step(f, k, max_cycle, save_recovery, info, n):
    """SelfInterceptV13::predictLongStep: cycles 6.. (or from the ball-line distance), up to 10 past the first hit.

    Stops after the first solution, leaving the 10 cycles after it to
    :func:`complete_self_cache` (state in ``f.ic[k].long_*``): their entries all come
    later in the sorted list (each solution's reach is its cycle), so the reach cycles
    are known without them, and only Body_Intercept reads the whole list.
    """
    wvx, wvy = _bvel(f, k)
    p = f.pl[k]
    b = f.ball
    _, ry = _rotate(p.x - b.x, p.y - b.y, -atan2_deg(wvy, wvx))
    start_cycle = int(math.ceil((abs(ry) - P.KICKABLE_AREA - LONG_START_BUF) / P.REAL_SPEED_MAX))
    if start_cycle <= MAX_SHORT_STEP:
        start_cycle = MAX_SHORT_STEP + 1
    bx, by = _ball_point(f, k, start_cycle - 1)
    dn = P.BALL_DECAY ** (start_cycle - 1)
    bvx = wvx * dn
    bvy = wvy * dn
    n, found = _long_step_loop(f, k, start_cycle, max_cycle, max_cycle, save_recovery, False, bx, by, bvx, bvy,
                               info, n)
    if not found and save_recovery:
        n = _predict_final(f, k, max_cycle, info, n)
    if n == 0:
        n = _predict_final(f, k, max_cycle, info, n)
    return n


@kernel
def _long_step_loop(f, k, cycle, max_loop, max_cycle, save_recovery, found, bx, by, bvx, bvy, info, n):
    """predictLongStep's loop from ``cycle`` (the ball at (bx, by), velocity (bvx, bvy) one cycle before).

    Before the first solution (``found`` false) it returns at that solution, storing where
    to go on in ``f.ic[k]`` (``long_pending``); after it, it runs to ``max_loop``.
    Returns (n, found).
    """
    p = f.pl[k]
    while cycle < max_loop:
        bx += bvx
        by += bvy
        bvx *= P.BALL_DECAY
        bvy *= P.BALL_DECAY
        if abs(bx) > P.PITCH_HALF_LENGTH + LONG_PITCH_MARGIN or abs(by) > P.PITCH_HALF_WIDTH + LONG_PITCH_MARGIN:
            break
        goalie_mode = _goalie_mode(f, k, bx, by, OUR_PENALTY_X, P.PENALTY_AREA_HALF_WIDTH)
        control_area = P.CATCHABLE_AREA if goalie_mode else P.KICKABLE_AREA
        if control_area + P.REAL_SPEED_MAX * cycle < math.sqrt((p.x - bx) ** 2 + (p.y - by) ** 2):
            cycle += 1
            continue
        # canReachAfterTurnDash
        n_turn, dash_angle, back_dash = _predict_turn_cycle(f, k, cycle, bx, by, control_area)
        if n_turn <= cycle:
            ok, n = _can_reach_after_dash(f, k, n_turn, max(0, cycle - n_turn), bx, by, control_area,
                                          save_recovery, dash_angle, back_dash, info, n)
            if ok and not found:
                t = f.ic[k]
                t.long_pending = True
                t.long_save_recovery = save_recovery
                t.long_cycle = cycle + 1
                t.long_max_loop = min(max_cycle, cycle + LONG_EXTRA_CYCLES)
                t.long_max_cycle = max_cycle
                t.long_bx = bx
                t.long_by = by
                t.long_bvx = bvx
                t.long_bvy = bvy
                return n, True
        cycle += 1
    return n, found


@kernel
def complete_self_cache(f, k):
    """Finish slot k's InterceptInfo list: the cycles predictLongStep left after its first solution, then sort.

    The list is then exactly SelfInterceptV13::predict's (:func:`_predict_long_step`).
    """
    t = f.ic[k]
    if not t.long_pending:
        return
    t.long_pending = False
    info = f.ic_info[k]
    n, _ = _long_step_loop(f, k, t.long_cycle, t.long_max_loop, t.long_max_cycle, t.long_save_recovery, True,
                           t.long_bx, t.long_by, t.long_bvx, t.long_bvy, info, t.n_info)
    _sort_info(info, n)
    t.n_info = n


@kernel
def _sort_info(info, n):
    """std::sort(..., InterceptInfo::Cmp) of at most 16 entries: libstdc++ sorts them by insertion (stable)."""
    for i in range(1, n):
        j = i
        while j > 0:
            a = info[j - 1]
            c = info[j]
            ra = a.turn + a.dash
            rc = c.turn + c.dash
            if rc < ra or (rc == ra and c.turn < a.turn):
                mode, turn, dash, power, angle = a.mode, a.turn, a.dash, a.power, a.angle
                sx, sy, bd, st = a.self_x, a.self_y, a.ball_dist, a.stamina
                a.mode, a.turn, a.dash, a.power, a.angle = c.mode, c.turn, c.dash, c.power, c.angle
                a.self_x, a.self_y, a.ball_dist, a.stamina = c.self_x, c.self_y, c.ball_dist, c.stamina
                c.mode, c.turn, c.dash, c.power, c.angle = mode, turn, dash, power, angle
                c.self_x, c.self_y, c.ball_dist, c.stamina = sx, sy, bd, st
                j -= 1
            else:
                break


@kernel
def _self_predict(f, k, max_cycle, info):
    """SelfInterceptV13::predict: one step, short steps, long steps, sorted. Returns the list size."""
    p = f.pl[k]
    save_recovery = p.capacity != 0.0
    tmp = stack_array((_TMP_MAX, _N_C), np.float64)
    n = _I0
    n = _predict_one_step(f, k, info, n, tmp)
    n = _predict_short_step(f, k, max_cycle, save_recovery, info, n, tmp)
    n = _predict_long_step(f, k, max_cycle, save_recovery, info, n)
    _sort_info(info, n)
    return n


# =========================================================================== WorldModel::updateLastKicker

LK_KICKER_DIST = P.BALL_SPEED_MAX * 2.0      # updateLastKicker: a kicker within 6 m of the ball
LK_SPEED_UP = 0.1                            # the ball's velocity "changed": 0.1 faster, ...
LK_SLOW_RATE = 0.5                           # ... slower than half the decayed speed, ...
LK_TURN_MIN_SPEED = 0.5                      # ... or turned by more than 20 deg at more than 0.5 m/cycle
LK_TURN_ANGLE = 20.0
LK_NEAR_DIST2 = P.BALL_SPEED_MAX ** 2         # a player within 3 m of the ball's last position ...
LK_NEAREST_MARGIN = 3.0                      # ... the nearest by 3 m, within kickable + one dash of it
LK_KICKABLE_MOVE = P.KICKABLE_AREA + P.REAL_SPEED_MAX * P.PLAYER_DECAY ** 2


@kernel
def _last_kicker(f, k, vx, vy):
    """The new lastKickerSide of agent k (WorldModel::updateLastKicker in PlayOn); (vx, vy) the believed ball velocity."""
    p = f.pl[k]
    side = p.last_kicker_side
    if p.kicked:
        return p.side
    order = stack_array(MAX_SLOTS, np.int64)       # k's teammates, then its opponents: at most n - 1 slots
    nm = _sorted_from_ball(f, k, _TEAMMATES, order)
    no = _sorted_from_ball(f, k, _OPPONENTS, order[nm:])
    n_all = nm + no
    n_kickers = 0
    kicker = -1
    kick_mate = False
    kick_opp = False
    for i in range(n_all):
        q = f.pl[order[i]]
        if q.kicked and _dist_ball(f, order[i]) < LK_KICKER_DIST:
            n_kickers += 1
            kicker = order[i]
            if q.side == p.side:
                kick_mate = True
            else:
                kick_opp = True
    pvx = p.lk_ball_vx
    pvy = p.lk_ball_vy
    angle_diff = abs(normalize_angle(atan2_deg(vy, vx) - atan2_deg(pvy, pvx)))
    prev_speed = math.sqrt(pvx * pvx + pvy * pvy)
    cur_speed = math.sqrt(vx * vx + vy * vy)
    changed = (cur_speed > prev_speed + LK_SPEED_UP or cur_speed < prev_speed * P.BALL_DECAY * LK_SLOW_RATE
               or (prev_speed > LK_TURN_MIN_SPEED and angle_diff > LK_TURN_ANGLE))
    if changed and n_kickers > 0:
        if n_kickers == 1:
            return p.side if f.pl[kicker].side == p.side else -p.side
        if kick_mate and kick_opp:
            return 0
        if not kick_opp:
            return p.side
        return -p.side
    if changed:
        exist_mate = False
        exist_opp = False
        nearest = -1
        min_d2 = math.inf
        second_d2 = math.inf
        for i in range(n_all):                 # allPlayers() without self: teammates, then opponents
            j = order[i]
            q = f.pl[j]
            d2 = (q.x - p.lk_ball_x) ** 2 + (q.y - p.lk_ball_y) ** 2
            if d2 < LK_NEAR_DIST2:
                if q.side == p.side:
                    exist_mate = True
                else:
                    exist_opp = True
            if d2 < second_d2:
                second_d2 = d2
                if second_d2 < min_d2:
                    min_d2, second_d2 = second_d2, min_d2
                    nearest = j
        min_d = math.sqrt(min_d2)
        second_d = math.sqrt(second_d2)
        if nearest >= 0 and min_d < P.BALL_SPEED_MAX and min_d < second_d - LK_NEAREST_MARGIN:
            q = f.pl[nearest]
            if math.sqrt((q.x - p.lk_ball_x) ** 2 + (q.y - p.lk_ball_y) ** 2) < LK_KICKABLE_MOVE:
                return p.side if q.side == p.side else -p.side
        if exist_mate and exist_opp:
            return 0
    if n_kickers > 0 and kick_mate:
        return p.side
    return side


@kernel
def update_last_kicker(f, k):
    """WorldModel::updateLastKicker (librcsc rcsc/player/world_model.cpp) for agent k, once per cycle.

    Who kicked the ball last, as k believes (the side, +1/-1, or 0 neutral), in
    ``f.pl[k].last_kicker_side``; it decides the goalie's catch mode in the intercept
    predictions. In order: k kicked -> its side; the ball's believed velocity changed
    (0.1 faster, under half the decayed speed, or turned > 20 deg at > 0.5 m/cycle) and
    other players within 6 m of the ball kicked -> their side (neutral when both
    sides); else a change with one player (not k) clearly nearest (3 m closer than the
    next, within 3 m) to the ball's last position and within kickable area + one dash of
    it -> its side, or neutral with players of both sides within 3 m; else a teammate
    kicker -> our side; otherwise unchanged. Then k's ball record is this cycle's
    believed ball (position, :func:`hfo_sim.engine.strategy.wm_ball_velocity`).

    Call it every cycle for every agent before its decision (as agent2d's world model
    does, with :func:`hfo_sim.engine.strategy.update_lines`); :func:`update_intercept`
    calls it if it has not run this cycle. Kept across trials (one agent process).

    Choices: "kicked" is ``p.kicked`` (a kick that took effect last cycle; librcsc's self
    flag is "my last command was a kick" and the fullstate 'k' flag lasts one to two
    cycles after any kick command; a tackle command sets it too). The first update compares with
    librcsc's initial record (ball at rest at (0, 0)).
    """
    p = f.pl[k]
    b = f.ball
    if p.lk_time == f.game.time and p.lk_ball_x == b.x and p.lk_ball_y == b.y:
        return p.last_kicker_side
    vx, vy = wm_ball_velocity(f, k)
    p.last_kicker_side = _last_kicker(f, k, vx, vy)
    p.lk_time = f.game.time
    p.lk_ball_x = b.x
    p.lk_ball_y = b.y
    p.lk_ball_vx = vx
    p.lk_ball_vy = vy
    return p.last_kicker_side


# =========================================================================== InterceptTable

@kernel
def _create_ball_cache(f, k, bc):
    """InterceptTable::createBallCache: the ball's positions for cycles 0..30 (until it stops or leaves the pitch).

    Only the current position when k can already kick the ball (the source returns
    before its "at least two entries" step, so the cache then has one entry: the other
    players' reach is at least 1 and their final-point estimate uses ball_step = 1).
    """
    wvx, wvy = _bvel(f, k)
    b = f.ball
    x = b.x
    y = b.y
    vx = wvx
    vy = wvy
    bc[0, 0] = x
    bc[0, 1] = y
    n = 1
    if is_kickable(f, k):
        return n
    for i in range(1, MAX_CYCLE + 1):
        x += vx
        y += vy
        vx *= P.BALL_DECAY
        vy *= P.BALL_DECAY
        bc[n, 0] = x
        bc[n, 1] = y
        n += 1
        if i >= 5 and vx * vx + vy * vy < BALL_STOP_SPEED2:
            break
        if abs(x) > BALL_CACHE_X_MAX or abs(y) > BALL_CACHE_Y_MAX:
            break
    if n == 1:
        bc[1, 0] = x
        bc[1, 1] = y
        n = 2
    return n


@kernel
def _snapshot_check(f):
    """Compare the field with the snapshot the tables were computed from; on change store it and invalidate all.

    While :func:`freeze_tables` holds, the field is known not to have changed: no comparison.
    """
    s = f.ic_snap
    same = True
    if f.game.ic_frozen:
        return True
    vals = (float(f.game.time), f.ball.x, f.ball.y, f.ball.vx, f.ball.vy, f.game.noise)
    for i in range(INTERCEPT_SNAP_HEAD):
        if s[i] != vals[i]:
            same = False
            s[i] = vals[i]
    for j in range(f.pl.shape[0]):
        q = f.pl[j]
        o = INTERCEPT_SNAP_HEAD + INTERCEPT_SNAP_SLOT * j
        pv = (q.x, q.y, q.vx, q.vy, q.body, q.stamina, q.effort, q.recovery, q.capacity, 1.0 if q.enabled else 0.0,
              float(q.tackle_cycles))
        for i in range(INTERCEPT_SNAP_SLOT):
            if s[o + i] != pv[i]:
                same = False
                s[o + i] = pv[i]
    if not same:
        for j in range(f.pl.shape[0]):
            f.ic[j].valid = False
            f.ic[j].pi_valid = False
    return same


@kernel
def freeze_tables(f):
    """Check the snapshot once and trust it until :func:`thaw_tables`.

    For the decision phase of a cycle: between the world models' update and the server's
    move, no position, velocity, body, stamina, ball or clock of the field changes (the
    players' commands wait for the server), so the tables' snapshot needs one comparison
    per phase instead of one per query, and :mod:`hfo_sim.engine.world` keeps each agent's
    kickable-teammate and kickable-opponent answers for the phase.
    """
    _snapshot_check(f)
    f.game.ic_frozen = True
    f.game.ic_phase += 1


@kernel
def thaw_tables(f):
    """End :func:`freeze_tables`: every later query compares the snapshot again."""
    f.game.ic_frozen = False


@kernel
def _predict_players(f, k, bc, nbc, opponents):
    """InterceptTable::predictOpponent / predictTeammate for viewer k."""
    t = f.ic[k]
    order = stack_array(MAX_SLOTS, np.int64)
    n = _sorted_from_ball(f, k, opponents, order)
    kickable = exist_kickable_opponent(f, k) if opponents else exist_kickable_teammate(f, k)
    if kickable:
        if opponents:
            t.opp_reach = 0
            t.fastest_opp = order[0] if n > 0 else -1
        else:
            t.mate_reach = 0
            t.fastest_mate = order[0] if n > 0 else -1
        return
    min_cycle = _NO_REACH
    second_min_cycle = _NO_REACH
    fastest = -1
    second = -1
    for i in range(n):
        j = order[i]
        cycle = _pi_predict(f, k, j, bc, nbc, second_min_cycle)
        if not opponents and f.pl[j].goalie:
            t.goalie_reach = cycle
        elif cycle < second_min_cycle:
            second_min_cycle = cycle
            second = j
            if second_min_cycle < min_cycle:
                min_cycle, second_min_cycle = second_min_cycle, min_cycle
                fastest, second = second, fastest
    if opponents:
        t.second_opp = second
        t.fastest_opp = fastest
        if second >= 0 and second_min_cycle < NO_REACH:
            t.second_opp_reach = second_min_cycle
        if fastest >= 0 and min_cycle < NO_REACH:
            t.opp_reach = min_cycle
    else:
        t.second_mate = second
        t.fastest_mate = fastest
        if second >= 0 and second_min_cycle < NO_REACH:
            t.second_mate_reach = second_min_cycle
        if fastest >= 0 and min_cycle < NO_REACH:
            t.mate_reach = min_cycle


@kernel
def _compute_table(f, k):
    """InterceptTable::update for the agent in slot k (clear, ball cache, self, opponents, teammates)."""
    t = f.ic[k]
    t.n_info = 0
    t.self_reach = NO_REACH
    t.self_exhaust_reach = NO_REACH
    t.mate_reach = NO_REACH
    t.second_mate_reach = NO_REACH
    t.goalie_reach = NO_REACH
    t.opp_reach = NO_REACH
    t.second_opp_reach = NO_REACH
    t.fastest_mate = -1
    t.second_mate = -1
    t.fastest_opp = -1
    t.second_opp = -1
    t.long_pending = False
    t.ball_vx, t.ball_vy = wm_ball_velocity(f, k)
    t.last_kicker_side = f.pl[k].last_kicker_side
    bc = stack_array((BALL_CACHE_LEN, 2), np.float64)
    nbc = _create_ball_cache(f, k, bc)
    # predictSelf
    if is_kickable(f, k):
        t.self_reach = 0
    else:
        info = f.ic_info[k]
        n = _self_predict(f, k, min(MAX_CYCLE, nbc), info)
        t.n_info = n
        # the source stops at the first entry of either mode (quirk kept: an EXHAUST first entry
        # leaves selfReachCycle at 1000)
        for i in range(n):
            r = info[i].turn + info[i].dash
            if info[i].mode == INFO_NORMAL:
                if r < t.self_reach:
                    t.self_reach = r
                    break
            elif info[i].mode == INFO_EXHAUST:
                if r < t.self_exhaust_reach:
                    t.self_exhaust_reach = r
                    break
    _predict_players(f, k, bc, nbc, _OPPONENTS)
    _predict_players(f, k, bc, nbc, _TEAMMATES)
    t.valid = True


@kernel
def update_intercept(f, k):
    """InterceptTable::update for the agent in slot k, unless already computed for this field state.

    Runs k's :func:`update_last_kicker` first if it has not run this cycle.
    """
    update_last_kicker(f, k)
    _snapshot_check(f)
    if not f.ic[k].valid or f.ic[k].last_kicker_side != f.pl[k].last_kicker_side:
        _compute_table(f, k)


@kernel
def update_intercept_all(f):
    """Every enabled agent's InterceptTable (as each agent's world model computes its own)."""
    for k in range(f.pl.shape[0]):
        if f.pl[k].enabled:
            update_intercept(f, k)


@kernel
def self_reach_cycle(f, k):
    """InterceptTable::selfReachCycle: cycles until k controls the ball without exhausting stamina.

    0 when k can kick it now; 1000 when no NORMAL solution comes first in the list.
    """
    update_intercept(f, k)
    return f.ic[k].self_reach


@kernel
def self_exhaust_reach_cycle(f, k):
    """InterceptTable::selfExhaustReachCycle."""
    update_intercept(f, k)
    return f.ic[k].self_exhaust_reach


@kernel
def teammate_reach_cycle(f, k):
    """InterceptTable::teammateReachCycle (goalie teammates excluded; 0 when a teammate can kick; 1000 none)."""
    update_intercept(f, k)
    return f.ic[k].mate_reach


@kernel
def second_teammate_reach_cycle(f, k):
    """InterceptTable::secondTeammateReachCycle."""
    update_intercept(f, k)
    return f.ic[k].second_mate_reach


@kernel
def goalie_reach_cycle(f, k):
    """InterceptTable::goalieReachCycle: k's own goalie (a teammate), 1000 when not predicted."""
    update_intercept(f, k)
    return f.ic[k].goalie_reach


@kernel
def opponent_reach_cycle(f, k):
    """InterceptTable::opponentReachCycle (0 when an opponent can kick; 1000 none)."""
    update_intercept(f, k)
    return f.ic[k].opp_reach


@kernel
def second_opponent_reach_cycle(f, k):
    """InterceptTable::secondOpponentReachCycle."""
    update_intercept(f, k)
    return f.ic[k].second_opp_reach


@kernel
def fastest_teammate(f, k):
    """InterceptTable::fastestTeammate: slot or -1."""
    update_intercept(f, k)
    return f.ic[k].fastest_mate


@kernel
def second_teammate(f, k):
    """InterceptTable::secondTeammate: slot or -1."""
    update_intercept(f, k)
    return f.ic[k].second_mate


@kernel
def fastest_opponent(f, k):
    """InterceptTable::fastestOpponent: slot or -1."""
    update_intercept(f, k)
    return f.ic[k].fastest_opp


@kernel
def second_opponent(f, k):
    """InterceptTable::secondOpponent: slot or -1."""
    update_intercept(f, k)
    return f.ic[k].second_opp


@kernel
def self_cache_size(f, k):
    """len(InterceptTable::selfCache()): the entries are ``f.ic_info[k, :size]`` (sorted; empty when kickable)."""
    update_intercept(f, k)
    complete_self_cache(f, k)
    return f.ic[k].n_info


# =========================================================================== Body_Intercept2009

@kernel
def _face_valid(x, y):
    """Vector2D::isValid: neither coordinate is ERROR_VALUE (:data:`NO_FACE`)."""
    return x != NO_FACE and y != NO_FACE


@kernel
def _info_fields(f, k, idx):
    """(turn, dash, power, angle, ball_dist) of self-cache entry idx; idx < 0 is the default InterceptInfo()."""
    if idx < 0:
        return 10000, 10000, 100000.0, 0.0, 10000000.0
    r = f.ic_info[k, idx]
    return r.turn, r.dash, r.power, r.angle, r.ball_dist


@kernel
def _best_intercept(f, k, save_recovery):
    """Body_Intercept2009::getBestIntercept (USE_GOALIE_MODE on): index of the chosen self-cache entry, -1 if empty.

    Scores each entry (skipping EXHAUST ones when saving recovery, balls that end
    outside the pitch less 1 m, and cycles >= 0.7 (0.95 for the attacker type) of the
    opponent's): a goalie's safest catch / most aggressive trap, the attacker type
    (fast ball into the box), the no-turn type (fewest cycles), the forward type (nearest
    to (65, 0)) and the nearest trap; then chooses among them as the source does.
    """
    complete_self_cache(f, k)
    wvx, wvy = _bvel(f, k)
    p = f.pl[k]
    b = f.ball
    t = f.ic[k]
    n = t.n_info
    if n == 0:
        return -1
    info = f.ic_info[k]
    max_pitch_x = P.PITCH_HALF_LENGTH - 1.0
    max_pitch_y = P.PITCH_HALF_WIDTH - 1.0
    penalty_x = OUR_PENALTY_X
    penalty_y = P.PENALTY_AREA_HALF_WIDTH
    speed_max = P.REAL_SPEED_MAX * 0.9
    opp_min = t.opp_reach
    mate_min = t.mate_reach
    opp_kick = p.last_kicker_side != p.side
    offside_x = f.pl[k].their_defense_line_x      # WorldModel::offsideLineX (strategy.update_lines)
    attacker_best = -1
    attacker_score = 0.0
    forward_best = -1
    forward_score = 0.0
    noturn_best = -1
    noturn_score = 10000.0
    nearest_best = -1
    nearest_score = 10000.0
    goalie_best = -1
    goalie_score = -10000.0
    goalie_aggressive_best = -1
    goalie_aggressive_score = -10000.0
    for i in range(n):
        r = info[i]
        if save_recovery and r.mode != INFO_NORMAL:
            continue
        cycle = r.turn + r.dash
        sx, sy = player_inertia_point(p.x, p.y, p.vx, p.vy, cycle)
        bx, by = _ball_point(f, k, cycle)
        dn = P.BALL_DECAY ** cycle
        bvx = wvx * dn
        bvy = wvy * dn
        if abs(bx) > max_pitch_x or abs(by) > max_pitch_y:
            continue
        if (p.goalie and opp_kick and bx < penalty_x - 1.0 and abs(by) < penalty_y - 1.0
                and cycle < opp_min - 1):
            if (r.turn == 0 and r.ball_dist < P.CATCHABLE_AREA * 0.5) or r.ball_dist < 0.01:
                d = (bx + P.PITCH_HALF_LENGTH) ** 2 + by * by
                if d > goalie_score:
                    goalie_score = d
                    goalie_best = i
        if (p.goalie and opp_kick and cycle < mate_min - 3 and cycle < opp_min - 5
                and (bx > penalty_x - 1.0 or abs(by) > penalty_y - 1.0)):
            if (r.turn == 0 and r.ball_dist < P.KICKABLE_AREA * 0.5) or r.ball_dist < 0.01:
                if bx > goalie_aggressive_score:
                    goalie_aggressive_score = bx
                    goalie_aggressive_best = i
        attacker = (bvx > 0.5 and bvx * bvx + bvy * bvy > speed_max * speed_max and r.power >= 0.0
                    and bx < BI_ATTACKER_MAX_X and (bx > BI_ATTACKER_MIN_X or bx > offside_x))
        opp_rate = 0.95 if attacker else 0.7
        if cycle >= opp_min * opp_rate:
            continue
        if attacker:
            goal_dist = 100.0 - min(100.0, math.sqrt((bx - BI_GOAL_X) ** 2 + by * by))
            x_diff = BI_ATTACKER_MAX_X - bx
            score = (goal_dist / 100.0) * math.exp(-(x_diff * x_diff) / (2.0 * 100.0))
            if score > attacker_score:
                attacker_best = i
                attacker_score = score
            continue
        if r.turn == 0:
            score = float(cycle)
            if score < noturn_score:
                noturn_best = i
                noturn_score = score
            continue
        if bvx > 0.1 and cycle <= opp_min - 5 and bvx * bvx + bvy * bvy > 0.6 * 0.6:
            score = 100.0 * 100.0 - min(100.0 * 100.0, (bx - BI_GOAL_X) ** 2 + by * by)
            if score > forward_score:
                forward_best = i
                forward_score = score
            continue
        d = (sx - bx) ** 2 + (sy - by) ** 2
        if d < nearest_score:
            nearest_best = i
            nearest_score = d
    if goalie_aggressive_best >= 0:
        return goalie_aggressive_best
    if goalie_best >= 0:
        return goalie_best
    if attacker_best >= 0:
        return attacker_best
    if noturn_best >= 0 and forward_best >= 0:
        nc = info[noturn_best].turn + info[noturn_best].dash
        fc = info[forward_best].turn + info[forward_best].dash
        dn = P.BALL_DECAY ** nc
        nvx = wvx * dn
        nvy = wvy * dn
        if nvx > 0.1 and (math.sqrt(nvx * nvx + nvy * nvy) > speed_max or nc <= fc + 2):
            return noturn_best
    if forward_best >= 0:
        return forward_best
    c0 = info[0].turn + info[0].dash
    fx, fy = _ball_point(f, k, c0)
    dn = P.BALL_DECAY ** c0
    fvx = wvx * dn
    fvy = wvy * dn
    if (fx > -33.0 or abs(fy) > 20.0) and (c0 >= 10 or math.sqrt(fvx * fvx + fvy * fvy) < 1.2):
        return 0
    if noturn_best >= 0 and nearest_best >= 0:
        nc = info[noturn_best].turn + info[noturn_best].dash
        mc = info[nearest_best].turn + info[nearest_best].dash
        nsx, nsy = player_inertia_point(p.x, p.y, p.vx, p.vy, nc)
        nbx, nby = _ball_point(f, k, nc)
        msx, msy = player_inertia_point(p.x, p.y, p.vx, p.vy, mc)
        mbx, mby = _ball_point(f, k, mc)
        if (nsx - nbx) ** 2 + (nsy - nby) ** 2 < (msx - mbx) ** 2 + (msy - mby) ** 2:
            return noturn_best
        if mc <= nc + 2:
            dm = P.BALL_DECAY ** mc
            mvx = wvx * dm
            mvy = wvy * dm
            nearest_ball_speed = math.sqrt(mvx * mvx + mvy * mvy)
            if nearest_ball_speed < 0.7:
                return nearest_best
            dnn = P.BALL_DECAY ** nc
            nvx = wvx * dnn
            nvy = wvy * dnn
            if (info[nearest_best].ball_dist < P.KICKABLE_AREA - 0.4
                    and info[nearest_best].ball_dist < info[noturn_best].ball_dist
                    and nvx < 0.5 and nvx * nvx + nvy * nvy > 1.0 and nbx > mbx):
                return nearest_best
            if nearest_ball_speed > 0.7 and math.sqrt((msx - mbx) ** 2 + (msy - mby) ** 2) < P.KICKABLE_AREA:
                return nearest_best
        return noturn_best
    if noturn_best >= 0:
        return noturn_best
    if nearest_best >= 0:
        return nearest_best
    if (p.x > 40.0 and math.sqrt(wvx * wvx + wvy * wvy) > 1.8 and abs(atan2_deg(wvy, wvx)) < 100.0
            and c0 > 1):
        chance_best = -1
        for i in range(n):
            ci = info[i].turn + info[i].dash
            if ci <= c0 + 3 and ci <= opp_min - 2:
                chance_best = i
        if chance_best >= 0:
            return chance_best
    return 0


@kernel
def _kickable_opponent_check(f, k):
    """Body_Intercept2009::doKickableOpponentCheck: an opponent can kick a ball within 2 m and stands farther from
    our goal than us → go to where it will be next cycle (Body_GoToPoint(..., 0.1, 100, -1, 1, true, 15))."""
    p = f.pl[k]
    b = f.ball
    if math.sqrt((b.x - p.x) ** 2 + (b.y - p.y) ** 2) < BI_OPP_CHECK_BALL_DIST and exist_kickable_opponent(f, k):
        order = stack_array(MAX_SLOTS, np.int64)
        n = _sorted_from_ball(f, k, _OPPONENTS, order)
        if n > 0:
            o = f.pl[order[0]]
            gx = -P.PITCH_HALF_LENGTH
            mnx = p.x + p.vx
            mny = p.y + p.vy
            ax = o.x + o.vx
            ay = o.y + o.vy
            if (ax - gx) ** 2 + ay * ay > (mnx - gx) ** 2 + mny * mny:
                go_to_point(f, k, ax, ay, 0.1, P.MAX_DASH_POWER, -1.0, _I1, _TRUE, 15.0)
                return True
    return False


@kernel
def _nearest_opponent_dist(f, k):
    """Distance from k to the nearest opponent (WorldModel::getOpponentNearestToSelf(5)); inf when none."""
    best = math.inf
    for j in range(f.pl.shape[0]):
        q = f.pl[j]
        if q.enabled and q.side != f.pl[k].side:
            best = min(best, _dist_pl(f, k, j))
    return best


@kernel
def _wait_turn(f, k, tx, ty, reach, turn, face_x, face_y):
    """Body_Intercept2009::doWaitTurn: when the ball will come to us anyway, turn toward the face point instead.

    Not with an opponent within 3 m or reaching the ball within reach + 5 cycles.
    Quirk kept: the face-relative check rotates the target by +face_angle.
    """
    wvx, wvy = _bvel(f, k)
    p = f.pl[k]
    b = f.ball
    if _nearest_opponent_dist(f, k) < BI_WAIT_OPP_DIST:
        return False
    opp_min = f.ic[k].opp_reach
    if reach > opp_min - 5:
        return False
    mix, miy = player_inertia_point(p.x, p.y, p.vx, p.vy, reach)
    trx, try_ = _rotate(tx - mix, ty - miy, -p.body)
    target_dist = math.sqrt(trx * trx + try_ * try_)
    ball_travel = inertia_n_step_distance(math.sqrt(wvx * wvx + wvy * wvy), reach, P.BALL_DECAY)
    ball_noise = ball_travel * _ball_rand(f)
    if reach == 1 and turn == 1:
        fx = face_x
        fy = face_y
        if not _face_valid(fx, fy):
            fx = BI_FACE_X
            fy = p.y * BI_WAIT_FACE_Y_RATE
        turn_to_point(f, k, fx, fy, _I1)
        return True
    extra_buf = 0.1 * min(max(reach - 1, 0), 4)
    angle_diff = abs(normalize_angle(atan2_deg(wvy, wvx) - p.body))
    if angle_diff < 10.0 or 170.0 < angle_diff:
        extra_buf = 0.0
    dist_buf = P.KICKABLE_AREA - 0.3 + extra_buf
    dist_buf -= 0.1 * 0                         # ball().seenPosCount() = 0 under fullstate
    if target_dist > dist_buf:
        return False
    fx = face_x
    fy = face_y
    if reach > 2:
        rx, ry = _rotate(b.x - mix, b.y - miy, 90.0)
        fx = mix + rx
        fy = miy + ry
        if fx < mix:
            rx, ry = _rotate(b.x - mix, b.y - miy, -90.0)
            fx = mix + rx
            fy = miy + ry
    if not _face_valid(fx, fy):
        fx = BI_FACE_X
        fy = p.y * BI_WAIT_FACE_Y_RATE
    face_angle = atan2_deg(fy - miy, fx - mix)
    _, fry = _rotate(tx - mix, ty - miy, face_angle)
    if abs(fry) > P.KICKABLE_AREA - ball_noise - 0.2:
        return False
    turn_to_point(f, k, fx, fy, _I1)
    return True


@kernel
def _inertia_dash(f, k, tx, ty, reach, power, angle, save_recovery, face_x, face_y):
    """Body_Intercept2009::doInertiaDash: the dash toward the intercept point, adjusted to stop there.

    A field player facing the opponent goal (|body| < 50) aims short of the point by a
    buffer; a near, slow, straight-ahead intercept recomputes the power from the
    geometric series; a late intercept (>= 4 cycles) needing little dash turns toward
    the face point (or the ball) instead.
    """
    wvx, wvy = _bvel(f, k)
    p = f.pl[k]
    b = f.ball
    if reach == 1:
        command_dash(f, k, power, angle)
        return True
    trx, try_ = _rotate(tx - p.x, ty - p.y, -p.body)
    dn = P.BALL_DECAY ** reach
    bvx = wvx * dn
    bvy = wvy * dn
    if (not p.goalie or p.last_kicker_side == p.side) and abs(p.body) < 50.0:
        buf = 0.3
        if reach >= 8:
            buf = 0.0
        elif abs(try_) > P.KICKABLE_AREA - 0.25:
            buf = 0.0
        elif trx < 0.0:
            if reach >= 3:
                buf = 0.5
        elif trx < 0.3:
            if reach >= 3:
                buf = 0.5
        elif abs(try_) < 0.5:
            if reach >= 3:
                buf = 0.5
            if reach == 2:
                buf = min(trx, 0.5)
        elif math.sqrt(bvx * bvx + bvy * bvy) < 1.6:
            buf = 0.4
        else:
            if reach >= 4:
                buf = 0.3
            elif reach == 3:
                buf = 0.3
            elif reach == 2:
                buf = min(trx, 0.3)
        trx -= buf
    used_power = power
    rate = p.effort * P.DASH_POWER_RATE
    if (math.sqrt(wvx * wvx + wvy * wvy) * dn < P.KICKABLE_AREA * 1.5 and abs(angle) < 5.0
            and abs(trx) < P.KICKABLE_AREA + rate * P.MAX_DASH_POWER * 0.8):    # seenPosCount 0 <= 2
        first_speed = calc_first_term_geom_series(trx, P.PLAYER_DECAY, reach)
        first_speed = min(max(first_speed, -P.AGENT_PLAYER_SPEED_MAX), P.AGENT_PLAYER_SPEED_MAX)
        rvx, _ = _rotate(p.vx, p.vy, -p.body)
        required_accel = first_speed - rvx
        used_power = required_accel / rate
        used_power /= dash_dir_rate(angle)
        used_power = min(max(used_power, P.MIN_DASH_POWER), P.MAX_DASH_POWER)
        if save_recovery:
            used_power = safety_dash_power(p.stamina, p.capacity, used_power)
    if reach >= 4 and (abs(trx) < 0.5 or abs(used_power) < 5.0):
        mix, miy = player_inertia_point(p.x, p.y, p.vx, p.vy, reach)
        fx = face_x
        fy = face_y
        if not _face_valid(fx, fy):
            fx = BI_FACE_X
            fy = p.y * BI_FACE_Y_RATE
        face_angle = atan2_deg(fy - miy, fx - mix)
        bnx = b.x + wvx
        bny = b.y + wvy
        ball_angle = atan2_deg(bny - miy, bnx - mix)
        if abs(normalize_angle(ball_angle - face_angle)) > BI_LOOK_BALL_ANGLE:
            fx = mix
            if bny > miy + 1.0:
                fy = 50.0
            elif bny < miy - 1.0:
                fy = -50.0
            else:
                fx = bnx
                fy = bny
        turn_to_point(f, k, fx, fy, _I1)
        return True
    command_dash(f, k, used_power, angle)
    return True


@kernel
def body_intercept(f, k, save_recovery=True, face_x=NO_FACE, face_y=NO_FACE):
    """Body_Intercept2009::execute (librcsc rcsc/action/body_intercept2009.cpp; Body_Intercept is its typedef).

    Chase the ball by k's own intercept prediction. ``save_recovery`` (default True, the
    constructor's) keeps stamina above the recovery threshold; (face_x, face_y) is the
    point to face while waiting for the ball — pass :data:`NO_FACE` (DBL_MAX, the default)
    for none (Vector2D::INVALIDATED; the source then faces (50.5, 0.75 y) or (50.5, 0.9 y)).

    In order: a kickable opponent next to the ball and ahead of us toward our goal →
    go to it (doKickableOpponentCheck); no solution within 100 cycles → go to the ball's
    final point (2 m); the chosen InterceptInfo (getBestIntercept) with no dash → turn
    to the face point; with turns → turn toward the intercept point (back toward it for a
    back dash); else wait-turn if the ball comes anyway (doWaitTurn); a dash that would
    break the recovery threshold → doTurn(0) and False; else the dash (doInertiaDash).
    Returns True except in that stamina case.

    When k can already kick the ball its self cache is empty (the source predicts
    nothing) and getBestIntercept gives the default InterceptInfo (10000 turns): k turns
    toward the ball's final point, as in the source.
    """
    if _kickable_opponent_check(f, k):
        return True
    update_intercept(f, k)
    wvx, wvy = _bvel(f, k)
    p = f.pl[k]
    b = f.ball
    t = f.ic[k]
    if t.self_reach > BI_NO_SOLUTION_CYCLE:
        fx = b.x + wvx / (1.0 - P.BALL_DECAY)
        fy = b.y + wvy / (1.0 - P.BALL_DECAY)
        go_to_point(f, k, fx, fy, BI_FINAL_POINT_DIST_THR, P.MAX_DASH_POWER, -1.0, _I100, _TRUE, 15.0)
        return True
    idx = _best_intercept(f, k, save_recovery)
    turn, dash, power, angle, _ = _info_fields(f, k, idx)
    reach = turn + dash
    tx, ty = _ball_point(f, k, reach)
    if dash == 0:
        fx = face_x
        fy = face_y
        if not _face_valid(fx, fy):
            fx = BI_FACE_X
            fy = p.y * BI_FACE_Y_RATE
        turn_to_point(f, k, fx, fy, reach)
        return True
    if turn > 0:
        mix, miy = player_inertia_point(p.x, p.y, p.vx, p.vy, reach)
        target_angle = atan2_deg(ty - miy, tx - mix)
        if power < 0.0:
            target_angle -= 180.0
        command_turn(f, k, normalize_angle(target_angle - p.body))
        return True
    if _wait_turn(f, k, tx, ty, reach, turn, face_x, face_y):
        return True
    if save_recovery and not _capacity_is_empty(p.capacity):
        consumed = power * -2.0 if power < 0.0 else power
        if p.stamina - consumed < RECOVER_DEC_THR_VALUE + 1.0:
            command_turn(f, k, 0.0)
            return False
    return _inertia_dash(f, k, tx, ty, reach, power, angle, save_recovery, face_x, face_y)
