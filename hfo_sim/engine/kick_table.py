"""librcsc's kick table: plan a kick of one, two or three steps that releases the ball toward a target (numba kernels).

A port of ``rcsc/action/kick_table.cpp`` / ``kick_table.h`` (KickTable) of the librcsc
HFO pins. The table is a static grid of 35 ball positions ("states") around the
kicker, relative to its body: 8 on a near circle (0.595 m), 12 on a middle one
(0.735 m), 15 on a far one (0.875 m). For each of 72 release directions (5-degree
steps, relative to the body) it keeps the 256 pairs (first sub-target, second
sub-target) that give the fastest release, sorted as librcsc sorts them. Each call
of :func:`kick_table_simulate` then

1. places the grid around the kicker's own positions of the next two cycles (its
   body direction kept as it is now) and marks every state with what the opponents
   could do there (kick it, tackle it, reach it after one dash: ``checkInterfereAt``)
   and whether it is off the pitch;
2. marks the states from which the release would be interfered with
   (``checkInterfereAfterRelease``) or collide with the kicker
   (``checkCollisionAfterRelease``);
3. tries the one-step kick, every two-step kick through one state and up to 256
   three-step kicks through two states (``simulateOneStep`` / ``TwoStep`` /
   ``ThreeStep``), keeping the candidate sequences;
4. scores them (``evaluate``) and returns the best.

Units: metres, m/cycle, degrees (librcsc AngleDeg). Positions are in the acting
player's own frame (:mod:`hfo_sim.engine.frame`: the defense plays on the field turned
by 180 degrees), so "their penalty area" is x >= 36.

Ported (source file::function -> here):

- KickTable::calc_near_dist / calc_mid_dist / calc_far_dist -> NEAR_DIST, MID_DIST, FAR_DIST
- KickTable::createStateList -> STATE_X, STATE_Y, STATE_DIST, STATE_KRATE (built at import)
- KickTable::createTable / createTables (with libstdc++'s std::sort and TableCmp)
  -> PATH_ORIGIN, PATH_DEST, PATH_MAX_SPEED, PATH_POWER (built at import)
- KickTable::calc_max_velocity -> :func:`calc_max_velocity`
- Circle2D::intersection(Ray2D) (rcsc/geom/circle_2d.cpp) -> :func:`circle_ray_intersection`
- KickTable::createStateCache / updateState -> :func:`_create_state_cache`
- KickTable::checkInterfereAt -> :func:`_check_interfere_at`
- KickTable::checkCollisionAfterRelease -> :func:`_check_collision_after_release`
- KickTable::checkInterfereAfterRelease (both overloads) -> :func:`_check_interfere_after_release`
- KickTable::simulateOneStep / simulateTwoStep / simulateThreeStep -> :func:`_simulate_one_step` ...
- KickTable::evaluate -> :func:`_evaluate`
- KickTable::simulate -> :func:`kick_table_simulate`, :func:`kick_table_sequence`,
  :func:`kick_table_simulate_carry`

The noise margins use player_rand, ball_rand and kick_rand as the agent knows them
(:func:`agent_rands`: player_rand and ball_rand are zero under HFO's ``--deterministic``,
i.e. ``game.noise`` 0; the agent's kick_rand is always 0, a librcsc start-up quirk).

Fullstate: every opponent is seen this cycle (posCount 0, body known), so the
``posCount() >= 8`` / ghost / ``bodyCount() <= 1`` branches always take the "known"
side. A tackling opponent (:func:`hfo_sim.engine.world.is_tackling`, the fullstate's tackle
flag) interferes only by collision: a state or released ball within player_size + ball_size of
it. Keepaway mode is off.

Checked bit for bit against librcsc's own answers on random scenes, the table order
included (tests/engine/test_kicking.py, data in tests/engine/kicking_reference.json).
"""

from __future__ import annotations

import math

import numpy as np

from hfo_sim.engine import params as P
from hfo_sim.engine.geom import DEG2RAD, angle_diff, atan2_deg
from hfo_sim.engine.jit import alloc_kernel, kernel
from hfo_sim.engine.player_type import kick_rate
from hfo_sim.engine.stdsort import std_sort_indices
from hfo_sim.engine.world import is_tackling, self_kick_rate, sorted_from

# --------------------------------------------------------------------------- constants of the source

NEAR_SIDE_RATE = 0.3              # kickable margin rate of the near sub-target circle
MID_RATE = 0.5                    # ... of the middle circle
FAR_SIDE_RATE = 0.7               # ... of the far circle
MAX_DEPTH = 2                     # future cycles of the state cache
STATE_DIVS_NEAR = 8
STATE_DIVS_MID = 12
STATE_DIVS_FAR = 15
NUM_STATE = STATE_DIVS_NEAR + STATE_DIVS_MID + STATE_DIVS_FAR   # 35
DEST_DIR_DIVS = 72                # release directions, 5-degree steps
MAX_TABLE_SIZE = 256              # paths kept per direction

# State / Sequence flags (KickTable::Flag)
SAFETY = 0x0000
NEXT_TACKLABLE = 0x0001
NEXT_KICKABLE = 0x0002
TACKLABLE = 0x0004
KICKABLE = 0x0008
SELF_COLLISION = 0x0010
RELEASE_INTERFERE = 0x0020
MAYBE_RELEASE_INTERFERE = 0x0040
OUT_OF_PITCH = 0x0080
KICK_MISS_POSSIBILITY = 0x0100

OPPONENT_CONSIDER_DIST = 10.0     # opponents farther than this from the ball are ignored (break)
KICKABLE_OPP_BUFFER = 0.15        # checkInterfereAt: opponent's control area + 0.15 -> KICKABLE
TACKLE_PROB_AT = 0.7              # checkInterfereAt: tackle success probability above this -> TACKLABLE
NEXT_TACKLE_MARGIN = 0.3          # checkInterfereAt: tackle_dist - 0.3 after one dash -> NEXT_TACKLABLE
RELEASE_CONTROL_BUFFER = 0.1      # checkInterfereAfterRelease: control area + 0.1
TACKLE_PROB_RELEASE = 0.8         # checkInterfereAfterRelease: tackle probability above this -> MAYBE
RELEASE_DASH_RATE = 0.8           # checkInterfereAfterRelease: the opponent's dash reach * 0.8
RELEASE_NEXT_KICK_MARGIN = 0.25   # ... reach circle: control area - 0.25
RELEASE_NEXT_TACKLE_MARGIN = 0.5  # ... tackle_dist - 0.5
TACKLE_WIDTH_RATE = 0.7           # |y| < tackle_width * 0.7 for the "next tackle" checks
KICK_MISS_BUFFER = 0.05           # two/three-step: noise must stay within kickable_area - state dist - 0.05
MAX_CANDIDATES = 64               # 1 (one step) + 36 (two steps) + 12 (three steps) at most

# evaluate(): score terms
SCORE_BASE = 1000.0
SCORE_TOO_SLOW = -10000.0
SCORE_TOO_SLOW_RATE = 100000.0
SCORE_ONE_STEP_SLOWER = 50.0
SCORE_TACKLABLE = 500.0
SCORE_NEXT_TACKLABLE = 300.0
SCORE_NEXT_KICKABLE = 600.0
SCORE_MAYBE_INTERFERE_1 = 250.0
SCORE_MAYBE_INTERFERE_N = 200.0
SCORE_THREE_STEPS = 200.0
SCORE_TWO_STEPS = 50.0
POWER_THR1 = P.MAX_POWER * 0.94
POWER_THR2 = P.MAX_POWER * 0.9
SCORE_POWER_THR1 = 75.0
SCORE_POWER_THR2 = 25.0
SCORE_POWER_RATE = 0.5
SCORE_KICK_MISS = 30.0

# librcsc's agents never learn the default player type's real kick_rand: PlayerTypeSet
# creates type 0 from the library's compile-time ServerParam defaults before the server's
# server_param / player_type messages arrive, and later inserts (std::map::insert) do not
# replace it. So the agent's own type has kick_rand 0.0 (and player_speed_max 1.2,
# extra_stamina 0.0), whatever the server says. Checked against librcsc built as HFO pins it.
AGENT_KICK_RAND = P.AGENT_KICK_RAND

_PLAYER_MAX_ACCEL = P.MAX_DASH_POWER * P.DASH_POWER_RATE * P.EFFORT_MAX   # 0.6
_COLLIDE_DIST2 = (P.PLAYER_SIZE + P.BALL_SIZE) ** 2
_CIRCLE_EPSILON = 1.0e-6          # Circle2D::EPSILON
_VECTOR_EPSILON = 1.0e-6          # Vector2D::EPSILON (setLength of a shorter vector is a no-op)
_RCSC_EPS = 1.0e-10               # rcsc::EPS (simulate's success test)
# the pitch of createStateCache (keepaway off): inclusive Rect2D
_PITCH_X = P.PITCH_HALF_LENGTH
_PITCH_Y = P.PITCH_HALF_WIDTH


def _bound(lo, x, hi):
    return min(max(lo, x), hi)


# KickTable::calc_near_dist / calc_mid_dist / calc_far_dist for the default player type
_DIST_LO = P.PLAYER_SIZE + P.BALL_SIZE + 0.1
_DIST_HI = P.KICKABLE_AREA - 0.2
NEAR_DIST = _bound(_DIST_LO, P.PLAYER_SIZE + P.KICKABLE_MARGIN * NEAR_SIDE_RATE + P.BALL_SIZE, _DIST_HI)  # 0.595
MID_DIST = _bound(_DIST_LO, P.PLAYER_SIZE + P.KICKABLE_MARGIN * MID_RATE + P.BALL_SIZE, _DIST_HI)        # 0.735
FAR_DIST = _bound(_DIST_LO, P.PLAYER_SIZE + P.KICKABLE_MARGIN * FAR_SIDE_RATE + P.BALL_SIZE, _DIST_HI)   # 0.875


# --------------------------------------------------------------------------- geometry helpers

@kernel
def _set_length(x, y, length):
    """Vector2D::setLength: scale to ``length``; a vector shorter than 1e-6 is left as it is."""
    mag = math.sqrt(x * x + y * y)
    if mag < _VECTOR_EPSILON:
        return x, y
    s = length / mag
    return x * s, y * s


@kernel
def _rotate(x, y, deg):
    """Vector2D::rotate(deg)."""
    c = math.cos(deg * DEG2RAD)
    s = math.sin(deg * DEG2RAD)
    return x * c - y * s, x * s + y * c


@kernel
def _quadratic(a, b, c):
    """QUADRATIC_FOMULA of circle_2d.cpp: (n, sol1, sol2); a discriminant within 1e-5 of 0 is one root."""
    d = b * b - 4.0 * a * c
    if abs(d) < 1.0e-5:
        return 1, -b / (2.0 * a), 0.0
    if d < 0.0:
        return 0, 0.0, 0.0
    d = math.sqrt(d)
    return 2, (-b + d) / (2.0 * a), (-b - d) / (2.0 * a)


@kernel
def circle_ray_intersection(cx, cy, r, ox, oy, dir_deg):
    """Circle2D::intersection(Ray2D) (rcsc/geom/circle_2d.cpp): where the ray from (ox, oy) along dir_deg meets the circle.

    Returns (n, x1, y1, x2, y2). Solutions are kept only if they lie within 1 degree of
    the ray's direction as seen from its origin (Ray2D::inRightDir(p, 1.0)); a dropped
    first solution is replaced by the second (which is (0, 0) when the line gave one).
    """
    la = -math.sin(dir_deg * DEG2RAD)
    lb = math.cos(dir_deg * DEG2RAD)
    lc = -la * ox - lb * oy
    x1 = 0.0
    y1 = 0.0
    x2 = 0.0
    y2 = 0.0
    if abs(la) < _CIRCLE_EPSILON:
        if abs(lb) < _CIRCLE_EPSILON:
            return 0, 0.0, 0.0, 0.0, 0.0
        t = lc / lb + cy
        n, s1, s2 = _quadratic(1.0, -2.0 * cx, cx * cx + t * t - r * r)
        if n > 0:
            yy = -lc / lb
            x1 = s1
            y1 = yy
            if n > 1:
                x2 = s2
                y2 = yy
    else:
        m = lb / la
        d = lc / la
        qa = 1.0 + m * m
        qb = 2.0 * (-cy + (d + cx) * m)
        qc = (d + cx) * (d + cx) + cy * cy - r * r
        n, s1, s2 = _quadratic(qa, qb, qc)
        if n > 0:
            y1 = s1
            x1 = -(lb * s1 + lc) / la
        if n > 1:
            y2 = s2
            x2 = -(lb * s2 + lc) / la
    if n > 1 and not angle_diff(atan2_deg(y2 - oy, x2 - ox), dir_deg) < 1.0:
        n -= 1
    if n > 0 and not angle_diff(atan2_deg(y1 - oy, x1 - ox), dir_deg) < 1.0:
        x1 = x2
        y1 = y2
        n -= 1
    return n, x1, y1, x2, y2


@kernel
def calc_max_velocity(target_angle_deg, kick_rate_, ball_vx, ball_vy):
    """KickTable::calc_max_velocity (kick_table.cpp): the fastest ball velocity along target_angle one kick can give.

    The kick can add any acceleration up to min(100 * kick_rate, 2.7): the reachable
    velocities form a circle around the ball's velocity. The answer is the farther
    point where the ray from 0 along the target angle meets that circle, cut to the
    ball's top speed 3.0; (0, 0) when the ray misses the circle or both points are
    faster than 3.0. Returns (vx, vy) (m/cycle).
    """
    ball_speed_max2 = P.BALL_SPEED_MAX * P.BALL_SPEED_MAX
    max_accel = min(P.MAX_POWER * kick_rate_, P.BALL_ACCEL_MAX)
    n, x1, y1, x2, y2 = circle_ray_intersection(ball_vx, ball_vy, max_accel, 0.0, 0.0, target_angle_deg)
    if n == 0:
        return 0.0, 0.0
    if n == 1:
        if x1 * x1 + y1 * y1 > ball_speed_max2:
            # the circle contains the origin: at least the angle can be adjusted
            if ball_vx * ball_vx + ball_vy * ball_vy < max_accel * max_accel:
                return _set_length(x1, y1, P.BALL_SPEED_MAX)
            return 0.0, 0.0
        return x1, y1
    l1 = x1 * x1 + y1 * y1
    l2 = x2 * x2 + y2 * y2
    if l1 < l2:
        x1, y1, x2, y2 = x2, y2, x1, y1
        l1, l2 = l2, l1
    if l1 > ball_speed_max2:
        if l2 > ball_speed_max2:
            return 0.0, 0.0
        return _set_length(x1, y1, P.BALL_SPEED_MAX)
    return x1, y1


# --------------------------------------------------------------------------- static tables (import time)

def _create_state_list():
    """KickTable::createStateList: the 35 states (position relative to the body, distance, kick rate)."""
    xs, ys, ds, ks = [], [], [], []
    for divs, dist in ((STATE_DIVS_NEAR, NEAR_DIST), (STATE_DIVS_MID, MID_DIST), (STATE_DIVS_FAR, FAR_DIST)):
        step = 360.0 / divs
        for i in range(divs):
            angle = -180.0 + step * i
            xs.append(dist * math.cos(angle * DEG2RAD))
            ys.append(dist * math.sin(angle * DEG2RAD))
            ds.append(dist)
            ks.append(getattr(kick_rate, "py_func", kick_rate)(dist, angle))
    return np.array(xs), np.array(ys), np.array(ds), np.array(ks)


STATE_X, STATE_Y, STATE_DIST, STATE_KRATE = _create_state_list()


@alloc_kernel
def _create_tables(state_x, state_y, state_krate):
    """KickTable::createTables / createTable: for each of the 72 release directions the 256 best (origin, dest) pairs.

    A path's max_speed is the release speed calc_max_velocity gives from dest when the
    ball arrives there from origin (velocity dest - origin, no decay, as the source
    writes it), its power the kick power of that release; sorted with libstdc++'s
    std::sort by TableCmp: max_speed descending, then power ascending.
    """
    n = state_x.shape[0]
    origin = np.empty((DEST_DIR_DIVS, MAX_TABLE_SIZE), np.int64)
    dest = np.empty((DEST_DIR_DIVS, MAX_TABLE_SIZE), np.int64)
    max_speed = np.empty((DEST_DIR_DIVS, MAX_TABLE_SIZE))
    power = np.empty((DEST_DIR_DIVS, MAX_TABLE_SIZE))
    neg_speed = np.empty(n * n)          # the first key: -max_speed ascending is max_speed descending
    pw = np.empty(n * n)
    order = np.empty(n * n, np.int64)
    angle = -180.0
    for d in range(DEST_DIR_DIVS):
        for o in range(n):
            for t in range(n):
                vx = state_x[t] - state_x[o]
                vy = state_y[t] - state_y[o]
                mx, my = calc_max_velocity(angle, state_krate[t], vx, vy)
                ax = mx - vx
                ay = my - vy
                i = o * n + t
                neg_speed[i] = -math.sqrt(mx * mx + my * my)
                pw[i] = math.sqrt(ax * ax + ay * ay) / state_krate[t]
                order[i] = i
        std_sort_indices(neg_speed, pw, order, n * n)
        for r in range(MAX_TABLE_SIZE):
            i = order[r]
            origin[d, r] = i // n
            dest[d, r] = i % n
            max_speed[d, r] = -neg_speed[i]
            power[d, r] = pw[i]
        angle += 360.0 / DEST_DIR_DIVS
        if angle > 180.0:
            angle -= 360.0
    return origin, dest, max_speed, power


PATH_ORIGIN, PATH_DEST, PATH_MAX_SPEED, PATH_POWER = _create_tables(STATE_X, STATE_Y, STATE_KRATE)
for _a in (STATE_X, STATE_Y, STATE_DIST, STATE_KRATE, PATH_ORIGIN, PATH_DEST, PATH_MAX_SPEED, PATH_POWER):
    _a.setflags(write=False)


# --------------------------------------------------------------------------- state flags

@kernel
def _in_their_penalty_area(x, y):
    """The static Rect2D of checkInterfereAt: their penalty area, edges included."""
    return (P.PENALTY_AREA_X <= x <= P.PENALTY_AREA_X + P.PENALTY_AREA_LENGTH
            and -P.PENALTY_AREA_HALF_WIDTH <= y <= P.PENALTY_AREA_HALF_WIDTH)


@kernel
def _player_inertia_point(x, y, vx, vy, n_step):
    """PlayerType::inertiaPoint (inertia_n_step_point with std::pow)."""
    k = (1.0 - math.pow(P.PLAYER_DECAY, float(n_step))) / (1.0 - P.PLAYER_DECAY)
    return x + vx * k, y + vy * k


@kernel
def _check_interfere_at(f, opp, n_opp, sx, sy):
    """KickTable::checkInterfereAt: what the opponents could do to a ball at (sx, sy) next cycle.

    Opponents are taken nearest the ball first and ignored beyond 10 m from it. One that
    can control the ball there (its next position within its kickable area + 0.15, the
    catchable area for their goalie when both are in their penalty area) sets KICKABLE
    and ends the search; otherwise a likely tackle (success > 0.7) sets TACKLABLE, a
    reach after one full dash NEXT_KICKABLE, or else a tackle after one dash
    NEXT_TACKLABLE. Returns the flag.
    """
    flag = 0
    bx = f.ball.x
    by = f.ball.y
    for i in range(n_opp):
        o = f.pl[opp[i]]
        if math.sqrt((o.x - bx) ** 2 + (o.y - by) ** 2) > OPPONENT_CONSIDER_DIST:
            break
        nx = o.x + o.vx
        ny = o.y + o.vy
        opp_dist = math.sqrt((nx - sx) ** 2 + (ny - sy) ** 2)
        if is_tackling(o):                   # frozen: it can only collide with the ball
            if opp_dist < P.PLAYER_SIZE + P.BALL_SIZE:
                flag |= KICKABLE
                break
            continue
        if o.goalie and _in_their_penalty_area(o.x, o.y) and _in_their_penalty_area(sx, sy):
            control_area = P.CATCHABLE_AREA
        else:
            control_area = P.KICKABLE_AREA
        if opp_dist < control_area + KICKABLE_OPP_BUFFER:
            flag |= KICKABLE
            break
        px, py = _rotate(sx - nx, sy - ny, -o.body)
        tackle_dist = P.TACKLE_DIST if px > 0.0 else P.TACKLE_BACK_DIST
        if tackle_dist > 1.0e-5:
            prob = (math.pow(abs(px) / tackle_dist, P.TACKLE_EXPONENT)
                    + math.pow(abs(py) / P.TACKLE_WIDTH, P.TACKLE_EXPONENT))
            if prob < 1.0 and 1.0 - prob > TACKLE_PROB_AT:
                flag |= TACKLABLE
        ma = _PLAYER_MAX_ACCEL
        if abs(py) < control_area and (abs(px) < ma
                                       or math.sqrt((px + ma) ** 2 + py * py) < control_area
                                       or math.sqrt((px - ma) ** 2 + py * py) < control_area):
            flag |= NEXT_KICKABLE
        elif (abs(py) < P.TACKLE_WIDTH * TACKLE_WIDTH_RATE and px > 0.0
              and px - ma < P.TACKLE_DIST - NEXT_TACKLE_MARGIN):
            flag |= NEXT_TACKLABLE
    return flag


@kernel
def _check_interfere_after_release(f, opp, n_opp, tx, ty, first_speed, cycle, sx, sy):
    """KickTable::checkInterfereAfterRelease (one state): flags for a release from (sx, sy) toward (tx, ty).

    The released ball is first_speed from the state toward the target; the opponents are
    where inertia takes them after ``cycle`` cycles. An opponent within its control area
    + 0.1 of that ball sets RELEASE_INTERFERE; otherwise a likely tackle (> 0.8) or a
    reach after a dash of 80% sets MAYBE_RELEASE_INTERFERE. Returns the bits to OR in.
    """
    flag = 0
    vx, vy = _set_length(tx - sx, ty - sy, first_speed)
    ball_x = vx + sx
    ball_y = vy + sy
    bx = f.ball.x
    by = f.ball.y
    for i in range(n_opp):
        o = f.pl[opp[i]]
        if math.sqrt((o.x - bx) ** 2 + (o.y - by) ** 2) > OPPONENT_CONSIDER_DIST:
            break
        ox, oy = _player_inertia_point(o.x, o.y, o.vx, o.vy, cycle)
        if is_tackling(o):                   # frozen: it can only collide with the ball
            if (ball_x - ox) ** 2 + (ball_y - oy) ** 2 < (P.PLAYER_SIZE + P.BALL_SIZE) ** 2:
                flag |= RELEASE_INTERFERE
            continue
        if o.goalie and _in_their_penalty_area(ox, oy) and _in_their_penalty_area(ball_x, ball_y):
            control_area = P.CATCHABLE_AREA
        else:
            control_area = P.KICKABLE_AREA
        control_area += RELEASE_CONTROL_BUFFER
        if (ball_x - ox) ** 2 + (ball_y - oy) ** 2 < control_area * control_area:
            flag |= RELEASE_INTERFERE      # cycle <= 1 or not: the source sets the same flag
            continue
        px, py = _rotate(ball_x - ox, ball_y - oy, -o.body)
        tackle_dist = P.TACKLE_DIST if px > 0.0 else P.TACKLE_BACK_DIST
        if tackle_dist > 1.0e-5:
            prob = (math.pow(abs(px) / tackle_dist, P.TACKLE_EXPONENT)
                    + math.pow(abs(py) / P.TACKLE_WIDTH, P.TACKLE_EXPONENT))
            if prob < 1.0 and 1.0 - prob > TACKLE_PROB_RELEASE:
                flag |= MAYBE_RELEASE_INTERFERE
        ma = _PLAYER_MAX_ACCEL * RELEASE_DASH_RATE
        if abs(py) < control_area - 0.1 and (
                abs(px) < ma
                or math.sqrt((px + ma) ** 2 + py * py) < control_area - RELEASE_NEXT_KICK_MARGIN
                or math.sqrt((px - ma) ** 2 + py * py) < control_area - RELEASE_NEXT_KICK_MARGIN):
            flag |= MAYBE_RELEASE_INTERFERE
        elif (abs(py) < P.TACKLE_WIDTH * TACKLE_WIDTH_RATE
              and px - ma < P.TACKLE_DIST - RELEASE_NEXT_TACKLE_MARGIN):
            # the source has no "in front" (px > 0) test here
            flag |= MAYBE_RELEASE_INTERFERE
    return flag


@kernel
def _create_state_cache(f, k, opp, n_opp, cache_x, cache_y, cache_krate, cache_flag):
    """KickTable::createStateCache: the grid around the kicker's next two positions, with the opponents' flags.

    The grid keeps the current body direction (the kicker kicks, it does not turn).
    Returns (kick rate, flag) of the current state (the ball where it is).
    """
    p = f.pl[k]
    cur_krate = self_kick_rate(f, k)
    cur_flag = _check_interfere_at(f, opp, n_opp, f.ball.x, f.ball.y)
    spx = p.x
    spy = p.y
    svx = p.vx
    svy = p.vy
    for i in range(MAX_DEPTH):
        spx += svx
        spy += svy
        svx *= P.PLAYER_DECAY
        svy *= P.PLAYER_DECAY
        for s in range(NUM_STATE):
            dist = STATE_DIST[s]
            cache_krate[i, s] = kick_rate(dist, atan2_deg(STATE_Y[s], STATE_X[s]))
            x, y = _rotate(STATE_X[s], STATE_Y[s], p.body)
            x, y = _set_length(x, y, dist)
            x += spx
            y += spy
            cache_x[i, s] = x
            cache_y[i, s] = y
            fl = _check_interfere_at(f, opp, n_opp, x, y)
            if not (-_PITCH_X <= x <= _PITCH_X and -_PITCH_Y <= y <= _PITCH_Y):
                fl |= OUT_OF_PITCH
            cache_flag[i, s] = fl
    return cur_krate, cur_flag


@kernel
def _check_collision_after_release(f, k, tx, ty, first_speed, cur_flag, cache_x, cache_y, cache_flag):
    """KickTable::checkCollisionAfterRelease: set or clear SELF_COLLISION on every state. Returns the current state's flag.

    Quirk kept from the source: the "release position" is the release *velocity*
    (target - state, set to first_speed long) without the state's position added, and it
    is compared with the kicker's *global* next position. So the flag only comes up when
    the kicker stands within 0.385 m of that small vector's tip, i.e. near the field's
    centre; elsewhere no state is ever marked.
    """
    p = f.pl[k]
    spx = p.x + p.vx
    spy = p.y + p.vy
    svx = p.vx * P.PLAYER_DECAY
    svy = p.vy * P.PLAYER_DECAY
    rx, ry = _set_length(tx - f.ball.x, ty - f.ball.y, first_speed)
    if (spx - rx) ** 2 + (spy - ry) ** 2 < _COLLIDE_DIST2:
        cur_flag |= SELF_COLLISION
    else:
        cur_flag &= ~SELF_COLLISION
    for i in range(MAX_DEPTH):
        spx += svx
        spy += svy
        svx *= P.PLAYER_DECAY
        svy *= P.PLAYER_DECAY
        for s in range(NUM_STATE):
            rx, ry = _set_length(tx - cache_x[i, s], ty - cache_y[i, s], first_speed)
            if (spx - rx) ** 2 + (spy - ry) ** 2 < _COLLIDE_DIST2:
                cache_flag[i, s] |= SELF_COLLISION
            else:
                cache_flag[i, s] &= ~SELF_COLLISION
    return cur_flag


# --------------------------------------------------------------------------- the searches

@kernel
def _push(c_flag, c_n, c_pos, c_speed, c_power, n_cand):
    """M_candidates.push_back(Sequence()): a fresh candidate (flag 0, no positions, speed 0, power 10000)."""
    c_flag[n_cand] = 0
    c_n[n_cand] = 0
    c_speed[n_cand] = 0.0
    c_power[n_cand] = 10000.0
    return n_cand + 1


@kernel
def agent_rands(f):
    """(player_rand, ball_rand, kick_rand) as the agent's world model has them.

    player_rand and ball_rand come from the server's server_param message: rcssserver's
    0.1 and 0.05, or 0 under HFO's ``--deterministic`` (``game.noise`` 0). The kick_rand
    of the agent's own player type is always 0 (:data:`AGENT_KICK_RAND`).
    """
    g = f.game.noise
    return P.PLAYER_RAND * g, P.BALL_RAND * g, AGENT_KICK_RAND


@kernel
def _noise_rates(f, k):
    """The kick-noise terms the two- and three-step searches share: (my_noise, pos_rate + speed_rate)."""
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


@kernel
def _simulate_one_step(f, k, tx, ty, first_speed, cur_krate, cur_flag,
                       c_flag, c_n, c_pos, c_speed, c_power, n_cand):
    """KickTable::simulateOneStep: the release in one kick. Returns (found, n_cand).

    No candidate when the current state is marked SELF_COLLISION or RELEASE_INTERFERE.
    Too far for one kick: the candidate is the fastest release along the same direction.
    """
    if cur_flag & SELF_COLLISION:
        return False, n_cand
    if cur_flag & RELEASE_INTERFERE:
        return False, n_cand
    b = f.ball
    current_max_accel = min(cur_krate * P.MAX_POWER, P.BALL_ACCEL_MAX)
    tvx, tvy = _set_length(tx - b.x, ty - b.y, first_speed)
    ax = tvx - b.vx
    ay = tvy - b.vy
    accel_r = math.sqrt(ax * ax + ay * ay)
    if accel_r > current_max_accel:
        mvx, mvy = calc_max_velocity(atan2_deg(tvy, tvx), cur_krate, b.vx, b.vy)
        ax = mvx - b.vx
        ay = mvy - b.vy
        i = n_cand
        n_cand = _push(c_flag, c_n, c_pos, c_speed, c_power, n_cand)
        c_flag[i] = cur_flag
        c_pos[i, 0, 0] = b.x + mvx
        c_pos[i, 0, 1] = b.y + mvy
        c_n[i] = 1
        c_speed[i] = math.sqrt(mvx * mvx + mvy * mvy)
        c_power[i] = math.sqrt(ax * ax + ay * ay) / cur_krate
        return False, n_cand
    i = n_cand
    n_cand = _push(c_flag, c_n, c_pos, c_speed, c_power, n_cand)
    c_flag[i] = cur_flag
    c_pos[i, 0, 0] = b.x + tvx
    c_pos[i, 0, 1] = b.y + tvy
    c_n[i] = 1
    c_speed[i] = first_speed
    c_power[i] = accel_r / cur_krate
    return True, n_cand


@kernel
def _simulate_two_step(f, k, tx, ty, first_speed, cur_krate, cur_flag, cache_x, cache_y, cache_krate, cache_flag,
                       c_flag, c_n, c_pos, c_speed, c_power, n_cand):
    """KickTable::simulateTwoStep: one kick to a state of the next cycle, then the release. Returns n_cand.

    The source never counts its successes here (its success_count stays 0, and it always
    returns false), so the "fastest failed release" candidate keeps being updated after
    successes and then overwrites the last candidate pushed (``M_candidates.back()``),
    which may be a successful one; ported as it is. A state whose release would be
    interfered with (RELEASE_INTERFERE) ends the whole search.
    """
    b = f.ball
    current_max_accel = min(cur_krate * P.MAX_POWER, P.BALL_ACCEL_MAX)
    my_noise, rates = _noise_rates(f, k)
    _, ball_rand, kick_rand = agent_rands(f)
    max_speed2 = 0.0
    for s in range(NUM_STATE):
        fl = cache_flag[0, s]
        if fl & OUT_OF_PITCH:
            continue
        if fl & KICKABLE:
            continue
        if fl & SELF_COLLISION:
            continue
        if fl & RELEASE_INTERFERE:
            return n_cand
        sx = cache_x[0, s]
        sy = cache_y[0, s]
        kick_miss_flag = SAFETY
        tvx, tvy = _set_length(tx - sx, ty - sy, first_speed)
        vx = sx - b.x
        vy = sy - b.y
        ax = vx - b.vx
        ay = vy - b.vy
        accel_r = math.sqrt(ax * ax + ay * ay)
        if accel_r > current_max_accel:
            continue
        kick_power = accel_r / cur_krate
        ball_noise = math.sqrt(vx * vx + vy * vy) * ball_rand
        max_kick_rand = kick_rand * (kick_power / P.MAX_POWER) * rates
        if my_noise + ball_noise + max_kick_rand > P.KICKABLE_AREA - STATE_DIST[s] - KICK_MISS_BUFFER:
            kick_miss_flag |= KICK_MISS_POSSIBILITY
        vx *= P.BALL_DECAY
        vy *= P.BALL_DECAY
        ax = tvx - vx
        ay = tvy - vy
        accel_r = math.sqrt(ax * ax + ay * ay)
        krate = cache_krate[0, s]
        if accel_r > min(krate * P.MAX_POWER, P.BALL_ACCEL_MAX):
            # success_count is always 0 in the source
            mvx, mvy = calc_max_velocity(atan2_deg(tvy, tvx), krate, vx, vy)
            d2 = mvx * mvx + mvy * mvy
            if max_speed2 < d2:
                if max_speed2 == 0.0:
                    n_cand = _push(c_flag, c_n, c_pos, c_speed, c_power, n_cand)
                max_speed2 = d2
                ax = mvx - vx
                ay = mvy - vy
                i = n_cand - 1                 # back()
                c_flag[i] = (cur_flag & ~RELEASE_INTERFERE) | fl
                c_pos[i, 0, 0] = sx
                c_pos[i, 0, 1] = sy
                c_pos[i, 1, 0] = sx + mvx
                c_pos[i, 1, 1] = sy + mvy
                c_n[i] = 2
                c_speed[i] = math.sqrt(max_speed2)
                c_power[i] = math.sqrt(ax * ax + ay * ay) / krate
            continue
        i = n_cand
        n_cand = _push(c_flag, c_n, c_pos, c_speed, c_power, n_cand)
        c_flag[i] = (cur_flag & ~RELEASE_INTERFERE) | fl | kick_miss_flag
        c_pos[i, 0, 0] = sx
        c_pos[i, 0, 1] = sy
        c_pos[i, 1, 0] = sx + tvx
        c_pos[i, 1, 1] = sy + tvy
        c_n[i] = 2
        c_speed[i] = first_speed
        c_power[i] = accel_r / krate
    return n_cand


@kernel
def _simulate_three_step(f, k, tx, ty, first_speed, cur_krate, cur_flag, cache_x, cache_y, cache_krate, cache_flag,
                         c_flag, c_n, c_pos, c_speed, c_power, n_cand):
    """KickTable::simulateThreeStep: two kicks through two states, then the release. Returns (found, n_cand).

    The paths come from the table of the target's direction relative to the body (seen
    from the kicker's position), in table order, until 11 successes. A second state whose
    release would be interfered with ends the search.
    """
    b = f.ball
    p = f.pl[k]
    current_max_accel = min(cur_krate * P.MAX_POWER, P.BALL_ACCEL_MAX)
    current_max_accel2 = current_max_accel * current_max_accel
    my_noise1, rates = _noise_rates(f, k)
    _, ball_rand, kick_rand = agent_rands(f)
    rel = atan2_deg(ty - p.y, tx - p.x) - p.body
    # AngleDeg normalisation of the relative angle
    if rel < -360.0 or rel > 360.0:
        rel = np.fmod(rel, 360.0)
    if rel < -180.0:
        rel += 360.0
    if rel > 180.0:
        rel -= 360.0
    index = int(np.rint(DEST_DIR_DIVS * ((rel + 180.0) / 360.0)))
    if index >= DEST_DIR_DIVS:
        index = 0
    success_count = 0
    max_speed2 = 0.0
    count = 0
    while count < MAX_TABLE_SIZE and success_count <= 10:
        o = PATH_ORIGIN[index, count]
        d = PATH_DEST[index, count]
        count += 1
        f1 = cache_flag[0, o]
        f2 = cache_flag[1, d]
        if f1 & OUT_OF_PITCH:
            continue
        if f2 & OUT_OF_PITCH:
            continue
        if f1 & KICKABLE:
            continue
        if f2 & KICKABLE:
            continue
        if f2 & SELF_COLLISION:
            continue
        if f2 & RELEASE_INTERFERE:
            return False, n_cand
        s1x = cache_x[0, o]
        s1y = cache_y[0, o]
        s2x = cache_x[1, d]
        s2y = cache_y[1, d]
        tvx, tvy = _set_length(tx - s2x, ty - s2y, first_speed)
        kick_miss_flag = SAFETY
        v1x = s1x - b.x
        v1y = s1y - b.y
        ax = v1x - b.vx
        ay = v1y - b.vy
        accel_r2 = ax * ax + ay * ay
        if accel_r2 > current_max_accel2:
            continue
        kick_power = math.sqrt(accel_r2) / cur_krate
        ball_noise = math.sqrt(v1x * v1x + v1y * v1y) * ball_rand
        max_kick_rand = kick_rand * (kick_power / P.MAX_POWER) * rates
        if my_noise1 + ball_noise + max_kick_rand > P.KICKABLE_AREA - STATE_DIST[o] - KICK_MISS_BUFFER:
            kick_miss_flag |= KICK_MISS_POSSIBILITY
        v1x *= P.BALL_DECAY
        v1y *= P.BALL_DECAY
        v2x = s2x - s1x
        v2y = s2y - s1y
        ax = v2x - v1x
        ay = v2y - v1y
        accel_r2 = ax * ax + ay * ay
        m1 = min(cache_krate[0, o] * P.MAX_POWER, P.BALL_ACCEL_MAX)
        if accel_r2 > m1 * m1:
            continue
        v2x *= P.BALL_DECAY
        v2y *= P.BALL_DECAY
        ax = tvx - v2x
        ay = tvy - v2y
        accel_r2 = ax * ax + ay * ay
        krate2 = cache_krate[1, d]
        m2 = min(krate2 * P.MAX_POWER, P.BALL_ACCEL_MAX)
        if accel_r2 > m2 * m2:
            if success_count == 0:
                mvx, mvy = calc_max_velocity(atan2_deg(tvy, tvx), krate2, v2x, v2y)
                d2 = mvx * mvx + mvy * mvy
                if max_speed2 < d2:
                    if max_speed2 == 0.0:
                        n_cand = _push(c_flag, c_n, c_pos, c_speed, c_power, n_cand)
                    max_speed2 = d2
                    ax = mvx - v2x
                    ay = mvy - v2y
                    i = n_cand - 1             # back()
                    c_flag[i] = (cur_flag & ~RELEASE_INTERFERE) | (f1 & ~RELEASE_INTERFERE) | f2
                    c_pos[i, 0, 0] = s1x
                    c_pos[i, 0, 1] = s1y
                    c_pos[i, 1, 0] = s2x
                    c_pos[i, 1, 1] = s2y
                    c_pos[i, 2, 0] = s2x + mvx
                    c_pos[i, 2, 1] = s2y + mvy
                    c_n[i] = 3
                    c_speed[i] = math.sqrt(max_speed2)
                    c_power[i] = math.sqrt(ax * ax + ay * ay) / krate2
            continue
        i = n_cand
        n_cand = _push(c_flag, c_n, c_pos, c_speed, c_power, n_cand)
        c_flag[i] = (cur_flag & ~RELEASE_INTERFERE) | (f1 & ~RELEASE_INTERFERE) | f2 | kick_miss_flag
        c_pos[i, 0, 0] = s1x
        c_pos[i, 0, 1] = s1y
        c_pos[i, 1, 0] = s2x
        c_pos[i, 1, 1] = s2y
        c_pos[i, 2, 0] = s2x + tvx
        c_pos[i, 2, 1] = s2y + tvy
        c_n[i] = 3
        c_speed[i] = first_speed
        c_power[i] = math.sqrt(accel_r2) / krate2
        success_count += 1
    return success_count > 0, n_cand


@kernel
def _evaluate(first_speed, allowable_speed, c_flag, c_n, c_speed, c_power, c_score, n_cand):
    """KickTable::evaluate: score every candidate (higher is better)."""
    for i in range(n_cand):
        n_kick = c_n[i]
        fl = c_flag[i]
        score = SCORE_BASE
        if c_speed[i] < first_speed:
            if n_kick > 1 or c_speed[i] < allowable_speed:
                score = SCORE_TOO_SLOW
                score -= (first_speed - c_speed[i]) * SCORE_TOO_SLOW_RATE
            else:
                score -= SCORE_ONE_STEP_SLOWER
        if fl & TACKLABLE:
            score -= SCORE_TACKLABLE
        if fl & NEXT_TACKLABLE:
            score -= SCORE_NEXT_TACKLABLE
        if fl & NEXT_KICKABLE:
            score -= SCORE_NEXT_KICKABLE
        if fl & MAYBE_RELEASE_INTERFERE:
            if n_kick == 1:
                score -= SCORE_MAYBE_INTERFERE_1
            else:
                score -= SCORE_MAYBE_INTERFERE_N
        if n_kick == 3:
            score -= SCORE_THREE_STEPS
        elif n_kick == 2:
            score -= SCORE_TWO_STEPS
        if n_kick > 1:
            if c_power[i] > POWER_THR1:
                score -= SCORE_POWER_THR1
            elif c_power[i] > POWER_THR2:
                score -= SCORE_POWER_THR2
        score -= c_power[i] * SCORE_POWER_RATE
        if fl & KICK_MISS_POSSIBILITY:
            score -= SCORE_KICK_MISS
        c_score[i] = score


@alloc_kernel
def _simulate(f, k, tx, ty, first_speed, first_speed_thr, max_step, carry_flag, out_pos):
    """KickTable::simulate. Writes the best sequence's ball positions into out_pos (3, 2).

    Returns (success, speed, power, n_steps, flag, score, current_state_flag).
    ``carry_flag``: RELEASE_INTERFERE / MAYBE_RELEASE_INTERFERE bits the current state
    kept from earlier calls in the same cycle (the source never clears them for the
    current state between calls of one cycle; 0 for the first call).
    """
    target_speed = min(max(0.0, first_speed), P.BALL_SPEED_MAX)
    speed_thr = min(max(0.0, first_speed_thr), target_speed)
    n_slots = f.pl.shape[0]
    opp = np.empty(n_slots, np.int64)
    n_opp = sorted_from(f, k, f.ball.x, f.ball.y, True, opp)
    cache_x = np.empty((MAX_DEPTH, NUM_STATE))
    cache_y = np.empty((MAX_DEPTH, NUM_STATE))
    cache_krate = np.empty((MAX_DEPTH, NUM_STATE))
    cache_flag = np.empty((MAX_DEPTH, NUM_STATE), np.int64)
    cur_krate, cur_flag = _create_state_cache(f, k, opp, n_opp, cache_x, cache_y, cache_krate, cache_flag)
    cur_flag |= carry_flag & (RELEASE_INTERFERE | MAYBE_RELEASE_INTERFERE)
    cur_flag = _check_collision_after_release(f, k, tx, ty, target_speed, cur_flag, cache_x, cache_y, cache_flag)
    # checkInterfereAfterRelease: the current state's bits are not cleared first (source)
    cur_flag |= _check_interfere_after_release(f, opp, n_opp, tx, ty, target_speed, 1, f.ball.x, f.ball.y)
    for i in range(MAX_DEPTH):
        for s in range(NUM_STATE):
            fl = cache_flag[i, s] & ~(RELEASE_INTERFERE | MAYBE_RELEASE_INTERFERE)
            cache_flag[i, s] = fl | _check_interfere_after_release(f, opp, n_opp, tx, ty, target_speed, i + 2,
                                                                   cache_x[i, s], cache_y[i, s])
    c_flag = np.zeros(MAX_CANDIDATES, np.int64)
    c_n = np.zeros(MAX_CANDIDATES, np.int64)
    c_pos = np.zeros((MAX_CANDIDATES, 3, 2))
    c_speed = np.zeros(MAX_CANDIDATES)
    c_power = np.zeros(MAX_CANDIDATES)
    c_score = np.zeros(MAX_CANDIDATES)
    n_cand = 0
    if max_step >= 1:
        _, n_cand = _simulate_one_step(f, k, tx, ty, target_speed, cur_krate, cur_flag,
                                       c_flag, c_n, c_pos, c_speed, c_power, n_cand)
    if max_step >= 2:
        n_cand = _simulate_two_step(f, k, tx, ty, target_speed, cur_krate, cur_flag,
                                    cache_x, cache_y, cache_krate, cache_flag,
                                    c_flag, c_n, c_pos, c_speed, c_power, n_cand)
    if max_step >= 3:
        _, n_cand = _simulate_three_step(f, k, tx, ty, target_speed, cur_krate, cur_flag,
                                         cache_x, cache_y, cache_krate, cache_flag,
                                         c_flag, c_n, c_pos, c_speed, c_power, n_cand)
    _evaluate(target_speed, speed_thr, c_flag, c_n, c_speed, c_power, c_score, n_cand)
    if n_cand == 0:
        out_pos[:, :] = np.nan
        return False, 0.0, 10000.0, 0, 0, 0.0, cur_flag
    best = 0
    for i in range(1, n_cand):          # std::max_element: the first of the best
        if c_score[best] < c_score[i]:
            best = i
    out_pos[:, :] = np.nan
    for j in range(c_n[best]):
        out_pos[j, 0] = c_pos[best, j, 0]
        out_pos[j, 1] = c_pos[best, j, 1]
    success = c_speed[best] >= target_speed - _RCSC_EPS
    return success, c_speed[best], c_power[best], c_n[best], c_flag[best], c_score[best], cur_flag


@kernel
def kick_table_sequence(f, k, tx, ty, first_speed, first_speed_thr, max_step, out_pos):
    """KickTable::simulate with the whole result: (success, speed, power, n_steps, flag, score).

    ``out_pos`` (3, 2) receives the sequence's ball positions (pos_list_), NaN past
    n_steps. The last position is where the released ball is one cycle after the last
    kick; the others are the sub-targets, where the ball is after each earlier kick.
    """
    success, speed, power, n, flag, score, _ = _simulate(f, k, tx, ty, first_speed, first_speed_thr,
                                                         max_step, 0, out_pos)
    return success, speed, power, n, flag, score


@alloc_kernel
def kick_table_simulate(f, k, tx, ty, first_speed, first_speed_thr, max_step):
    """KickTable::simulate (kick_table.cpp): the best kick sequence toward (tx, ty) at first_speed.

    Returns (success, speed, power, n_steps, first_x, first_y): whether the release
    reaches first_speed (bounded to [0, 3]) within rcsc::EPS, the release speed, the
    last kick's power, the number of kicks, and the ball's position after the first kick
    (pos_list_.front(); NaN when no candidate was found: speed 0, power 10000, 0 steps).
    """
    out_pos = np.empty((3, 2))
    success, speed, power, n, _, _, _ = _simulate(f, k, tx, ty, first_speed, first_speed_thr,
                                                  max_step, 0, out_pos)
    return success, speed, power, n, out_pos[0, 0], out_pos[0, 1]


@alloc_kernel
def kick_table_simulate_carry(f, k, tx, ty, first_speed, first_speed_thr, max_step, carry_flag):
    """:func:`kick_table_simulate` for a second (third...) call in the same cycle.

    librcsc keeps the current state's release flags of every call of the cycle (its
    state cache is rebuilt once per cycle, and checkInterfereAfterRelease only adds to
    the current state's flag). Pass the ``carry`` the previous call returned (0 first).
    Returns (success, speed, power, n_steps, first_x, first_y, carry).
    """
    out_pos = np.empty((3, 2))
    success, speed, power, n, _, _, cur_flag = _simulate(f, k, tx, ty, first_speed, first_speed_thr,
                                                         max_step, carry_flag, out_pos)
    carry = cur_flag & (RELEASE_INTERFERE | MAYBE_RELEASE_INTERFERE)
    return success, speed, power, n, out_pos[0, 0], out_pos[0, 1], carry
