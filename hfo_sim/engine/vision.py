"""The attackers' vision: when they see, how wide and where they look (numba kernels).

HFO runs its agents with ``fullstate``, so every position is known exactly and vision
adds nothing to what an agent knows of the players and the ball. It still changes
decisions through one record librcsc keeps whatever the sensor: for each of 72
directions of 5 degrees, the cycles since the direction was last inside a view cone
(``WorldModel::M_dir_count``, rcsc/player/world_model.cpp: ``update`` adds one every
cycle, capped at 10; ``updateDirCount`` zeroes the directions a see message covers,
called by ``updateAfterSee`` also when the fullstate message came first). agent2d's
Force_Pass reads it (``WorldModel::dirRangeCount``, :func:`dir_range_count`): it drops
lead and through passes toward directions not seen lately and scales every route's
score by 0.95 per count (:mod:`hfo_sim.engine.passing`).

Three things decide the counts, each modelled from its source:

- **When see messages arrive.** The HFO agent does not ask for ``synch_see`` (its
  ``PlayerConfig`` default; only the base team's player.conf turns it on), so
  rcssserver sends it a see on every 2nd, 4th or 8th call of ``sendVisuals`` for a
  narrow, normal or wide view (``Player::change_view``, ``VisualSenderPlayerV1::sendVisual``),
  with view cones of 45, 90 and 180 degrees (librcsc ``ViewWidth::width``). In synch
  mode ``SyncTimer::run`` (rcssserver src/synctimer.cpp) calls ``sendVisuals`` at 40, 80,
  120, 150, 190, 230, 270 and 300 ms of every 300 ms, the cycles start at 0, 100 and
  200 ms and the agents think at +60 ms. So a cycle has 2, 2 or 1 calls before the
  decision (phase ``server_time % 3``) and one after it. A see before the decision
  zeroes its cone for this decision; one after it is counted 1 at the next. The cone is
  the face at the start of the cycle (body + neck, the fullstate values) and the view
  width the server has at the call (``change_view`` acts at once).
- **The agent's see synchronisation** (librcsc rcsc/player/see_state.cpp ``SeeState``,
  player_agent.cpp ``adjustSeeSynchSynchMode``, ``preAction``, ``doChangeView``). Before
  the first trial, with the game stopped, the agent asks for a narrow low-quality view
  (a see at every call: 3, 3, 2 sees a cycle), recognises that count pattern in a cycle
  with phase 1, switches to narrow high quality and takes its last see as timed 50 ms
  after the sense_body (HFO's agents print "see synch." at time [0, 5]). From then on
  each see moves the timing on (``getNextTiming``: 50_0 -> narrow 22_5 -> narrow 0_00 ->
  normal 50_0; wide keeps it); ``View_Synch`` asks for normal after a see timed 0_00,
  narrow otherwise; a view change needs a see this cycle and is refused where the timing
  makes it illegal (``canChangeViewTo``: narrow after 0_00, normal after 22_5). Left to
  View_Synch that gives one see per cycle, before every decision, with the widths normal,
  narrow, narrow; a second see in one cycle (``updateBySee``) or a decision without the
  expected see (``preAction``: "missed see synch") ends the synchronisation, and in PlayOn
  it is never made again: View_Synch then asks for narrow (``doTimerSynchView``: a
  synch-mode server). Real HFO game logs (rcssserver .rcg, always-PASS trials) show the
  agents synchronised in PlayOn: 50% of the attackers' cycles narrow, 46% normal and 4%
  wide (300 trials), normal every third cycle while nothing else asks for a width, and the agents never
  print "missed see synch". A new field's agents start in that steady pattern, at a cycle
  of phase 0: narrow view, the server's counter at 1, timing 22_5 (``state.Batch``).
- **The view width** each cycle, HFO's ``Agent::actionImpl`` default ``View_Tactical``
  (LARG/HFO src/view_tactical.cpp) unless a behaviour sets another: ball (where the
  fastest player reaches it) beyond 40 m wide, beyond 20 m normal, beyond 10 m and more
  than 120 degrees off the next body direction wide; nobody within 5 m of the ball, it
  beyond 10 m: normal; else ``View_Synch``; every width asked for passes the
  synchronised agent's ``doChangeView`` test above.
- **The neck**, turned after the body command, from the next body direction and
  position the command gives (librcsc ``ActionEffector::queuedNext*``): by default
  ``Neck_TurnToBallOrScan``, which under fullstate (ball posCount 0) is
  ``Neck_ScanField`` (rcsc/action/neck_scan_field.cpp: the 5-degree window of the next
  view width, within the neck's reach, with the largest summed count whose face point
  20 m away lies on the pitch; ``Neck_ScanPlayers`` needs 22 players and never applies
  in HFO). MOVE's intercept sets agent2d's ``Neck_OffensiveInterceptNeck`` (HFO
  src/neck_offensive_intercept_neck.cpp, with its own view widths), MOVE near a kickable
  opponent ``Neck_TurnToBall``, DRIBBLE the neck and views of ``Bhv_ChainAction``,
  ``Bhv_NormalDribble`` and ``IntentionNormalDribble``, a tackle ``Neck_TurnToPoint``.

The goalie's vision is not modelled: nothing the goalie does reads its counts.

Units: degrees (global directions as librcsc's ``AngleDeg``, [-180, 180]), metres.
State (player record, :mod:`hfo_sim.engine.state`): ``neck`` (relative to the body,
-90..90), ``view_width`` (NARROW/NORMAL/WIDE), ``see_calls`` (the server's visual counter),
``see_till`` (librcsc ``SeeState::cyclesTillNextSee``), ``see_timing`` (``SeeState::lastTiming``),
``seen_now`` (a see before this
cycle's decision), ``dir_count`` (72 ints, 0..10), ``chain_ready``
(``ActionChainHolder::initialized``: the agent has run DRIBBLE once), and the view and
neck actions a behaviour set this cycle (``view_act``, ``neck_act``, ``neck_thr``,
``neck_px``, ``neck_py``). One agent process lives for a whole HFO run, so a trial's
reset keeps all of it; the field's ``server_time`` keeps counting across trials.
"""

from __future__ import annotations

import math

import numpy as np

from hfo_sim.engine import params as P
from hfo_sim.engine.geom import atan2_deg, is_left_of, normalize_angle
from hfo_sim.engine.intercept import fastest_opponent, update_intercept
from hfo_sim.engine.jit import alloc_kernel, kernel
from hfo_sim.engine.player_type import dash_dir_rate, dash_rate, effective_turn
from hfo_sim.engine.shoot import C_TX, C_TY, MAX_COURSES, N_COURSE_FIELDS, best_course, shoot_courses
from hfo_sim.engine.state import (DIR_DIVS, CMD_DASH, CMD_KICK, CMD_TURN, NA_BALL_OR_SCAN, NA_GOALIE_OR_SCAN,
                                  NA_OFF_INTERCEPT, NA_POINT, NA_RECEIVER, NA_SCAN, NA_TURN_TO_BALL, NARROW,
                                  NORMAL, SEE_0_00, SEE_22_5, SEE_50_0, SEE_NOSYNCH, SIDE_OFFENSE, VA_NONE,
                                  VA_NORMAL, VA_SYNCH, VA_TACTICAL, VA_WIDE, WIDE)
from hfo_sim.engine.strategy import wm_ball_inertia_point, wm_ball_velocity
from hfo_sim.engine.world import (ball_dist_from, exist_kickable_opponent, exist_kickable_teammate, nearest_to_ball,
                                  opponent_goalie, self_kick_rate)

DIR_STEP = 360.0 / DIR_DIVS   # 5 deg
DIR_COUNT_MAX = 10            # WorldModel::update: min(10, count + 1)
LAST_MOVE_THR = 0.5           # updateDirCount: a wider buffer after a move of more than 0.5 m
GOALIE_RECT = (P.PITCH_HALF_LENGTH - 3.0, P.PITCH_HALF_LENGTH + 7.0, -15.0, 15.0)   # Neck_ScanField
SCAN_FACE_DIST = 20.0         # calcAngleDefault: face points 20 m away
SHOOT_NECK_ANGLE_BUF = 10.0   # Neck_OffensiveInterceptNeck::doTurnNeckToShootPoint
INVALID_ANGLE = -360.0


# --------------------------------------------------------------------------- server side

@kernel
def view_angle(width):
    """The view cone (deg) of a view width without synch_see (librcsc ViewWidth::width, rcssserver change_view)."""
    if width == NARROW:
        return 0.5 * P.VISIBLE_ANGLE
    if width == NORMAL:
        return P.VISIBLE_ANGLE
    return 2.0 * P.VISIBLE_ANGLE


@kernel
def send_interval(width):
    """rcssserver Player::change_view without synch_see: a see every 2, 4 or 8 sendVisuals calls."""
    if width == NARROW:
        return 2
    if width == NORMAL:
        return 4
    return 8


@kernel
def pre_think_calls(server_time):
    """sendVisuals calls between a cycle's start and the agents' think (SyncTimer::run): 2, 2, 1 by phase."""
    return 1 if server_time % 3 == 2 else 2


@kernel
def visual_call(p):
    """VisualSenderPlayerV1::sendVisual: count the call; True when it sends a see."""
    p.see_calls += 1
    if p.see_calls >= send_interval(p.view_width):
        p.see_calls = 0
        return True
    return False


# --------------------------------------------------------------------------- the agent's see timing

@kernel
def next_see_timing(timing, width):
    """SeeState::getNextTiming (high quality): the timing a see of this width moves the agent's estimate to."""
    if timing == SEE_0_00:
        return SEE_0_00 if width == WIDE else (SEE_50_0 if width == NORMAL else SEE_NOSYNCH)
    if timing == SEE_50_0:
        return SEE_50_0 if width == WIDE else (SEE_0_00 if width == NORMAL else SEE_22_5)
    if timing == SEE_22_5:
        return SEE_22_5 if width == WIDE else (SEE_NOSYNCH if width == NORMAL else SEE_0_00)
    return SEE_NOSYNCH


@kernel
def see_cycles_for_width(timing, width, current):
    """SeeState::setViewMode without synch_see: cycles till the next see for ``width`` (``current`` when it keeps them).

    After a see timed 0_00: wide 3, normal 1 (narrow is illegal there); 50_0: wide 3,
    normal 2, narrow 1; 22_5: wide 3, narrow 1 (normal illegal); not synchronised: kept.
    """
    if width == WIDE and timing != SEE_NOSYNCH:
        return 3
    if timing == SEE_0_00:
        return 1 if width == NORMAL else current
    if timing == SEE_50_0:
        return 2 if width == NORMAL else 1
    if timing == SEE_22_5:
        return 1 if width == NARROW else current
    return current


@kernel
def see_arrives(f, k, first):
    """A see message reaches attacker k: SeeState::updateBySee, and WorldModel::updateAfterSee for the first of a cycle.

    A second see in one cycle only breaks the synchronisation. The first zeroes the
    counts of its cone and, when synchronised, moves the timing on (after resetting the
    cycles till the next see through setViewMode, as updateBySee does when they were
    still counting).
    """
    p = f.pl[k]
    if not first:
        p.see_timing = SEE_NOSYNCH
        return
    update_dir_count(f, k, p.body + p.neck, view_angle(p.view_width))
    if p.see_timing != SEE_NOSYNCH:
        if p.see_till > 0:
            p.see_till = see_cycles_for_width(p.see_timing, p.view_width, 0)
        p.see_timing = next_see_timing(p.see_timing, p.view_width)


@kernel
def view_synch(p):
    """librcsc View_Synch for the HFO agent: normal after a see it timed 0_00, else narrow.

    Not synchronised, ``doTimerSynchView`` asks for narrow because the server runs in
    synch mode.
    """
    return NORMAL if p.see_timing == SEE_0_00 else NARROW


@kernel
def change_view(p, want, current):
    """PlayerAgent::doChangeView: the width left queued when a view action asks for ``want``.

    Synchronised, the change needs a see this cycle (``SeeState::canChangeViewTo``),
    and narrow is refused after a see timed 0_00, normal after one timed 22_5. In PlayOn
    an agent out of synchronisation may always change.
    """
    if p.see_timing != SEE_NOSYNCH:
        if not p.seen_now:
            return current
        if want == NARROW and p.see_timing == SEE_0_00:
            return current
        if want == NORMAL and p.see_timing == SEE_22_5:
            return current
    return want


# --------------------------------------------------------------------------- the counts

@kernel
def dir_index(angle):
    """The slot of a direction in WorldModel::dirCount (out of range -> 0, as the source)."""
    return _slot(normalize_angle(angle))


@kernel
def _slot(angle):
    """dir_index of an angle already normalised to [-180, 180]."""
    idx = int((angle - 0.5 + 180.0) / DIR_STEP)
    if idx < 0 or idx > DIR_DIVS - 1:
        idx = 0
    return idx


@kernel
def dir_range_count(f, k, angle, width):
    """WorldModel::dirRangeCount(angle, width) -> (max_count, sum_count, ave_count) of k's directions."""
    return _range_count(f.pl[k].dir_count, angle, width)


@kernel
def _range_count(counts, angle, width):
    """dirRangeCount on one agent's count array."""
    a = normalize_angle(angle - width * 0.5 if width > DIR_STEP else angle)
    add = 0.0
    n = 0
    total = 0
    most = 0
    while add < width:
        c = int(counts[_slot(a)])
        total += c
        if c > most:
            most = c
        add += DIR_STEP
        a = normalize_angle(a + DIR_STEP)
        n += 1
    return most, total, total // n


@kernel
def _left_of(a, b):
    """AngleDeg::isLeftOf on normalised angles."""
    return is_left_of(normalize_angle(a), normalize_angle(b))


@kernel
def update_dir_count(f, k, face, width):
    """WorldModel::updateDirCount: zero the directions inside the cone ``face`` +- ``width`` / 2, less a buffer.

    The buffer is half a direction, one degree more after a move of more than 0.5 m
    (SelfObject::lastMove = velocity / player_decay, invalid after a collision).
    """
    p = f.pl[k]
    counts = p.dir_count
    speed = math.sqrt(p.vx * p.vx + p.vy * p.vy)
    moved = not (p.collided_ball or p.collided_post) and speed / P.PLAYER_DECAY > LAST_MOVE_THR
    buf = DIR_STEP * 0.5 + 1.0 if moved else DIR_STEP * 0.5
    left_limit = normalize_angle(face - width * 0.5 + buf)
    right_limit = normalize_angle(face + width * 0.5 - buf)
    left_dir = normalize_angle(face - width * 0.5)
    idx = int((left_dir - 0.5 + 180.0) / DIR_STEP)
    d = normalize_angle(-180.0 + DIR_STEP * idx)
    while _left_of(d, left_limit):
        d = normalize_angle(d + DIR_STEP)
    while _left_of(d, right_limit):
        idx = int((d - 0.5 + 180.0) / DIR_STEP)
        idx = min(max(idx, 0), DIR_DIVS - 1)
        counts[idx] = 0
        d = normalize_angle(d + DIR_STEP)


@kernel
def vision_sense(f):
    """The start of a cycle for every attacker: counts +1 (max 10), then the see messages before the decision."""
    pre = pre_think_calls(f.game.server_time)
    f.game.server_time += 1
    for k in range(f.pl.shape[0]):
        p = f.pl[k]
        if not p.enabled or p.side != SIDE_OFFENSE:
            continue
        counts = p.dir_count
        for i in range(DIR_DIVS):
            if counts[i] < DIR_COUNT_MAX:
                counts[i] += 1
        if p.see_till > 0:
            p.see_till -= 1            # SeeState::setNewCycle
        p.seen_now = False
        for _ in range(pre):
            if visual_call(p):
                see_arrives(f, k, not p.seen_now)
                p.seen_now = True
        if p.see_timing != SEE_NOSYNCH and p.see_till == 0 and not p.seen_now:
            p.see_timing = SEE_NOSYNCH     # PlayerAgent::preAction: "missed see synch. action without see"


@kernel
def set_default_actions(p):
    """Agent::actionImpl before the action: View_Tactical and Neck_TurnToBallOrScan (the ball is always valid)."""
    p.view_act = VA_TACTICAL
    p.neck_act = NA_BALL_OR_SCAN
    p.neck_thr = 0


# --------------------------------------------------------------------------- the queued command

@kernel
def queued_next_self_pos(f, k):
    """ActionEffector::queuedNextSelfPos: position + velocity (+ this cycle's dash, speed capped)."""
    p = f.pl[k]
    vx = p.vx
    vy = p.vy
    if p.cmd == CMD_DASH:
        mag = min(abs(p.cmd_a * dash_dir_rate(p.cmd_b) * dash_rate(p.effort)), P.PLAYER_ACCEL_MAX)
        a = p.body + p.cmd_b + (180.0 if p.cmd_a < 0.0 else 0.0)
        vx += mag * math.cos(math.radians(a))
        vy += mag * math.sin(math.radians(a))
        s = math.sqrt(vx * vx + vy * vy)
        if s > P.AGENT_PLAYER_SPEED_MAX:
            vx *= P.AGENT_PLAYER_SPEED_MAX / s
            vy *= P.AGENT_PLAYER_SPEED_MAX / s
    return p.x + vx, p.y + vy


@kernel
def queued_next_self_body(f, k):
    """ActionEffector::queuedNextSelfBody: body + this cycle's turn after inertia."""
    p = f.pl[k]
    if p.cmd == CMD_TURN:
        return normalize_angle(p.body + effective_turn(p.cmd_a, math.sqrt(p.vx * p.vx + p.vy * p.vy)))
    return p.body


@kernel
def queued_next_ball_pos(f, k):
    """ActionEffector::queuedNextBallPos: ball + k's believed velocity (+ this cycle's kick)."""
    p = f.pl[k]
    vx, vy = wm_ball_velocity(f, k)
    if p.cmd == CMD_KICK:
        mag = p.cmd_a * self_kick_rate(f, k)
        a = math.radians(p.body + p.cmd_b)
        vx += mag * math.cos(a)
        vy += mag * math.sin(a)
    return f.ball.x + vx, f.ball.y + vy


# --------------------------------------------------------------------------- view actions

@kernel
def view_tactical(f, k, nx, ny, nb, bx, by):
    """View_Tactical::doDefault for a field player (HFO src/view_tactical.cpp): the width it asks for."""
    update_intercept(f, k)
    t = f.ic[k]
    px, py = wm_ball_inertia_point(f, k, min(t.self_reach, min(t.mate_reach, t.opp_reach)))
    ball_dist = math.sqrt((px - nx) ** 2 + (py - ny) ** 2)
    if ball_dist > 40.0:
        return WIDE
    if ball_dist > 20.0:
        return NORMAL
    if ball_dist > 10.0 and abs(normalize_angle(atan2_deg(by - ny, bx - nx) - nb)) > 120.0:
        return WIDE
    mate_dist = 1000.0
    j = nearest_to_ball(f, k, False)
    if j >= 0:
        mate_dist = math.sqrt((f.pl[j].x - f.ball.x) ** 2 + (f.pl[j].y - f.ball.y) ** 2)
    opp_dist = 1000.0
    j = nearest_to_ball(f, k, True)
    if j >= 0:
        opp_dist = math.sqrt((f.pl[j].x - f.ball.x) ** 2 + (f.pl[j].y - f.ball.y) ** 2)
    if mate_dist > 5.0 and opp_dist > 5.0 and ball_dist > 10.0 and ball_dist_from(f, k) > 10.0:
        return NORMAL
    return view_synch(f.pl[k])


@kernel
def view_width_of(f, k, act, current, nx, ny, nb, bx, by):
    """The width a view action leaves queued (``current`` if it asks for none or may not change it)."""
    if act == VA_TACTICAL:
        want = view_tactical(f, k, nx, ny, nb, bx, by)
    elif act == VA_SYNCH:
        want = view_synch(f.pl[k])
    elif act == VA_NORMAL:
        want = NORMAL
    elif act == VA_WIDE:
        want = WIDE
    else:
        return current
    return change_view(f.pl[k], want, current)


# --------------------------------------------------------------------------- neck actions

@kernel
def _in_rect(x, y, x0, x1, y0, y1):
    """Rect2D::contains (edges included)."""
    return x0 <= x <= x1 and y0 <= y <= y1


@kernel
def _on_pitch(x, y, margin):
    g = GOALIE_RECT
    return (_in_rect(x, y, -P.PITCH_HALF_LENGTH - margin, P.PITCH_HALF_LENGTH + margin,
                     -P.PITCH_HALF_WIDTH - margin, P.PITCH_HALF_WIDTH + margin)
            or _in_rect(x, y, g[0], g[1], g[2], g[3]))


@kernel
def scan_angle_default(f, k, w, nx, ny, nb, consider_pitch):
    """Neck_ScanField::calcAngleDefault: the face direction whose window of counts sums highest.

    The window is the next view width less 1.5 directions, slid in 5-degree steps over
    the neck's reach; a face point 20 m away must lie on the pitch (its view edges on the
    pitch widened by 3 m), or in front of the goal. As in the source, the first slide
    skips one direction (the window is refilled one step ahead).
    """
    width = view_angle(w)
    left_start = normalize_angle(nb + (P.MIN_NECK_ANGLE - width * 0.5))
    scan_range = (P.MAX_NECK_ANGLE - P.MIN_NECK_ANGLE) + width
    shrinked = width - DIR_STEP * 1.5
    sol = normalize_angle(left_start + scan_range * 0.5)
    if scan_range < shrinked:
        return sol
    counts = f.pl[k].dir_count
    ch = math.cos(math.radians(0.5 * width))
    sh = math.sin(math.radians(0.5 * width))
    size = int(np.rint(shrinked / DIR_STEP))
    tmp = left_start
    total = 0
    for i in range(size):
        total += int(counts[_slot(tmp)])
        tmp = normalize_angle(tmp + DIR_STEP)
    tail = left_start        # the window's oldest direction
    slide = 0
    best = 0
    add = shrinked
    while True:
        angle = normalize_angle(tmp - shrinked * 0.5)
        if total > best:
            ok = True
            if consider_pitch:
                # the face point, then the view's left and right edges (angle -+ width / 2), 20 m away
                ca = math.cos(math.radians(angle))
                sa = math.sin(math.radians(angle))
                ok = _on_pitch(nx + SCAN_FACE_DIST * ca, ny + SCAN_FACE_DIST * sa, 0.0)
                if ok:
                    ok = _on_pitch(nx + SCAN_FACE_DIST * (ca * ch + sa * sh), ny + SCAN_FACE_DIST * (sa * ch - ca * sh), 3.0)
                if ok:
                    ok = _on_pitch(nx + SCAN_FACE_DIST * (ca * ch - sa * sh), ny + SCAN_FACE_DIST * (sa * ch + ca * sh), 3.0)
            if ok:
                sol = angle
                best = total
        total -= int(counts[_slot(tail)])
        tail = normalize_angle(tail + DIR_STEP)
        if slide == size - 1:            # the direction the first slide skipped never enters the window
            tail = normalize_angle(tail + DIR_STEP)
        slide += 1
        add += DIR_STEP
        tmp = normalize_angle(tmp + DIR_STEP)
        total += int(counts[_slot(tmp)])
        if not add <= scan_range:
            break
    return sol


@kernel
def scan_angle_wide_edge(f, k, w):
    """Neck_ScanField::calcAngleForWidePitchEdge (wide view only): look back at the field from near its edges.

    Kept as the source has it: the y test uses pitch_half_length - 10 (never true on a
    34 m half width) and the x target is min(45.5, 45.5 * 0.7 * x * 0.3).
    """
    if w != WIDE:
        return INVALID_ANGLE
    p = f.pl[k]
    sx = p.x + p.vx
    sy = p.y + p.vy
    x_thr = P.PITCH_HALF_LENGTH - 15.0
    y_thr = P.PITCH_HALF_LENGTH - 10.0
    target = INVALID_ANGLE
    if abs(sy) > y_thr:
        tx = P.PITCH_HALF_LENGTH - 7.0
        tx = min(tx, tx * 0.7 * sx * 0.3)
        target = atan2_deg(0.0 - sy, tx - sx)
    if abs(sx) > x_thr:
        target = atan2_deg(0.0 - sy, P.PITCH_HALF_LENGTH * 0.5 - sx)
    return target


@kernel
def scan_field(f, k, w, nx, ny, nb):
    """Neck_ScanField::execute -> the neck moment (deg) it sends."""
    p = f.pl[k]
    angle = scan_angle_wide_edge(f, k, w)
    if angle == INVALID_ANGLE:
        # Neck_ScanPlayers::get_best_angle needs 22 players: never in HFO
        angle = scan_angle_default(f, k, w, nx, ny, nb, True)
        if abs(normalize_angle(angle - (p.body + p.neck))) < 5.0:
            angle = scan_angle_default(f, k, w, nx, ny, nb, False)
    return normalize_angle(angle - nb - p.neck)


@kernel
def turn_to_point(f, k, w, nx, ny, nb, tx, ty):
    """Neck_TurnToPoint: face the point if the neck can (5 deg inside the reach), else scan."""
    rel = normalize_angle(atan2_deg(ty - ny, tx - nx) - nb)
    if abs(rel) < P.MAX_NECK_ANGLE + 0.5 * view_angle(w) - 5.0:
        return normalize_angle(rel - f.pl[k].neck)
    return scan_field(f, k, w, nx, ny, nb)


@kernel
def turn_to_ball(f, k, w, nx, ny, nb, bx, by):
    """Neck_TurnToBall (librcsc basic_actions.cpp): keep the ball in view, toward the less recently seen side.

    Neck_ScanPlayers needs 11 opponents: never in HFO. The neck goes to the ball's
    direction -+ a buffer (half the width - 10, or - 20 with a player at the ball),
    whichever side's window sums the higher count.
    """
    p = f.pl[k]
    width = view_angle(w)
    rel = normalize_angle(atan2_deg(by - ny, bx - nx) - nb)
    if abs(rel) > P.MAX_NECK_ANGLE + width * 0.5:
        return scan_field(f, k, w, nx, ny, nb)
    buf = max(0.0, width * 0.5 - 10.0)
    ball_dist = math.sqrt((bx - nx) ** 2 + (by - ny) ** 2)
    if P.VISIBLE_DISTANCE * 0.7 < ball_dist < 15.0:
        near = exist_kickable_teammate(f, k) or exist_kickable_opponent(f, k)
        for opponents in (True, False):
            j = nearest_to_ball(f, k, opponents)
            if j >= 0 and math.sqrt((f.pl[j].x - f.ball.x) ** 2 + (f.pl[j].y - f.ball.y) ** 2) \
                    < P.KICKABLE_AREA + 0.3:
                near = True
        if near:
            buf = max(0.0, width * 0.5 - 20.0)
    left = min(max(normalize_angle(rel - buf), P.MIN_NECK_ANGLE), P.MAX_NECK_ANGLE)
    right = min(max(normalize_angle(rel + buf), P.MIN_NECK_ANGLE), P.MAX_NECK_ANGLE)
    _, left_sum, _ = _range_count(p.dir_count, nb + left, width)
    _, right_sum, _ = _range_count(p.dir_count, nb + right, width)
    if left_sum > right_sum:
        return normalize_angle(left - p.neck)
    return normalize_angle(right - p.neck)


@kernel
def ball_or_scan(f, k, w, nx, ny, nb, bx, by, count_thr):
    """Neck_TurnToBallOrScan(count_thr): scan when the ball's posCount (0 under fullstate) <= count_thr, or it is
    within 2.8 m, or the neck cannot bring it into view; else Neck_TurnToBall."""
    if 0 <= count_thr:
        return scan_field(f, k, w, nx, ny, nb)
    if math.sqrt((bx - nx) ** 2 + (by - ny) ** 2) < P.VISIBLE_DISTANCE - 0.2:
        return scan_field(f, k, w, nx, ny, nb)
    if abs(normalize_angle(atan2_deg(by - ny, bx - nx) - nb)) > P.MAX_NECK_ANGLE + view_angle(w) * 0.5 + 2.0:
        return scan_field(f, k, w, nx, ny, nb)
    return turn_to_ball(f, k, w, nx, ny, nb, bx, by)


@kernel
def _bisect(left, right):
    """AngleDeg::bisect(left, right)."""
    result = normalize_angle(left + normalize_angle(right - left) * 0.5)
    if _left_of(left, right):
        return result
    return normalize_angle(result + 180.0)


@kernel
def goalie_or_scan(f, k, w, nx, ny, nb, bx, by, count_thr):
    """Neck_TurnToGoalieOrScan(count_thr) (librcsc): under fullstate (posCount 0) it looks at the goalie only for count_thr -1."""
    g = opponent_goalie(f, k)
    if g < 0 or 0 <= count_thr:
        return ball_or_scan(f, k, w, nx, ny, nb, bx, by, 0)
    half = view_angle(w) * 0.5
    q = f.pl[g]
    gx = q.x + q.vx
    gy = q.y + q.vy
    ga = atan2_deg(gy - ny, gx - nx)
    if math.sqrt((gx - nx) ** 2 + (gy - ny) ** 2) < P.VISIBLE_DISTANCE - 1.0 \
            or abs(normalize_angle(ga - nb)) > P.MAX_NECK_ANGLE + half - 7.0:
        return ball_or_scan(f, k, w, nx, ny, nb, bx, by, 0)
    target = normalize_angle(ga - (half - 7.0) if gy < ny else ga + (half - 7.0))
    if abs(normalize_angle(target - nb)) < P.MAX_NECK_ANGLE:
        return normalize_angle(target - nb - f.pl[k].neck)
    goal_y = -P.GOAL_HALF_WIDTH if gy < ny else P.GOAL_HALF_WIDTH
    goal_a = atan2_deg(goal_y - ny, P.PITCH_HALF_LENGTH - 1.0 - nx)
    if abs(normalize_angle(goal_a - nb)) < P.MAX_NECK_ANGLE + half \
            and abs(normalize_angle(goal_a - ga)) < half * 2.0 - 10.0:
        target = _bisect(goal_a, ga) if _left_of(goal_a, ga) else _bisect(ga, goal_a)
        return normalize_angle(target - nb - f.pl[k].neck)
    return turn_to_point(f, k, w, nx, ny, nb, gx, gy)


@kernel
def ball_and_player(f, k, w, nx, ny, nb, bx, by, j):
    """Neck_TurnToBallAndPlayer(player j): both in view if the neck can, else the one it can, else scan."""
    q = f.pl[j]
    px = q.x + q.vx
    py = q.y + q.vy
    width = view_angle(w)
    ba = atan2_deg(by - ny, bx - nx)
    pa = atan2_deg(py - ny, px - nx)
    reach = P.MAX_NECK_ANGLE + width * 0.5 - 2.0
    face_ball = abs(normalize_angle(ba - nb)) < reach
    face_player = abs(normalize_angle(pa - nb)) < reach
    if not face_ball:
        # neither, or only the player (Neck_TurnToPlayerOrScan with posCount 0 <= 0): scan
        return scan_field(f, k, w, nx, ny, nb)
    if not face_player or abs(normalize_angle(ba - pa)) > width - 5.0:
        return turn_to_ball(f, k, w, nx, ny, nb, bx, by)
    target = _bisect(ba, pa) if _left_of(ba, pa) else _bisect(pa, ba)
    return normalize_angle(target - nb - f.pl[k].neck)


@kernel
def _queued_next_see_cycles(timing, w):
    """ActionEffector::queuedNextSeeCycles once cyclesTillNextSee is 0: by the last see's timing and the queued width.

    Synchronised, setViewMode's table with 3 where that table keeps the count; not
    synchronised, 1, 2 or 3 for narrow, normal or wide.
    """
    if timing == SEE_NOSYNCH:
        return 1 if w == NARROW else (2 if w == NORMAL else 3)
    return see_cycles_for_width(timing, w, 3)


@kernel
def can_see_with_turn_neck(f, k, w, nx, ny, nb, tx, ty, angle_buf):
    """ActionEffector::queuedNextCanSeeWithTurnNeck: a see next cycle, and the point within the neck's reach."""
    p = f.pl[k]
    see_cycle = p.see_till
    if see_cycle <= 0:
        see_cycle = _queued_next_see_cycles(p.see_timing, w)
    if see_cycle > 1:
        return False
    target = normalize_angle(atan2_deg(ty - ny, tx - nx) - nb)
    half = view_angle(w) - max(0.0, angle_buf)       # the source subtracts from the full width
    return P.MIN_NECK_ANGLE - half <= target <= P.MAX_NECK_ANGLE + half


@alloc_kernel
def offensive_intercept_neck(f, k, w, nx, ny, nb, bx, by):
    """Neck_OffensiveInterceptNeck::execute (HFO) -> (turns, neck moment, view width left queued).

    Under fullstate (posCounts 0, no ghosts): a kickable opponent -> ball and that
    player; else a view width by reach cycles; with the ball reached within a cycle,
    look at the best shoot course's target if a see comes next cycle and it is not in
    view now (or keep the neck when it is); before the agent's first DRIBBLE
    (``ActionChainHolder`` not initialised) no neck command; else, through
    Neck_DefaultInterceptNeck (its receiver branch needs a receiver not seen this cycle:
    never), the width and then: the ball (reach 5 cycles, fast ball), the goalie (ball
    in front of goal), or a scan (Neck_TurnToLowConfTeammate finds no teammate with
    posCount > 1).
    """
    p = f.pl[k]
    if exist_kickable_opponent(f, k):
        j = fastest_opponent(f, k)
        if j >= 0:
            return True, ball_and_player(f, k, w, nx, ny, nb, bx, by, j), w
    update_intercept(f, k)
    self_min = f.ic[k].self_reach
    opp_min = f.ic[k].opp_reach
    ball_safety = True
    in_visible = False
    if math.sqrt((bx - nx) ** 2 + (by - ny) ** 2) < P.VISIBLE_DISTANCE - 0.5:
        in_visible = True
        if opp_min <= 1:
            ball_safety = False
            in_visible = False
        else:
            best = -1
            best_d = 0.0
            for j in range(f.pl.shape[0]):
                q = f.pl[j]
                if q.enabled and q.side != p.side:
                    d = (q.x - bx) ** 2 + (q.y - by) ** 2
                    if best < 0 or d < best_d:
                        best = j
                        best_d = d
            if best >= 0:
                q = f.pl[best]
                if math.sqrt((bx - q.x - q.vx) ** 2 + (by - q.y - q.vy) ** 2) < P.KICKABLE_AREA + 0.3:
                    ball_safety = False
                    in_visible = False
    angle_diff = abs(normalize_angle(atan2_deg(by - ny, bx - nx) - nb)) - P.MAX_NECK_ANGLE
    vx, vy = wm_ball_velocity(f, k)
    trap_speed = math.sqrt(vx * vx + vy * vy) * P.BALL_DECAY ** 5
    view = VA_NONE
    if self_min == 4 and opp_min >= 3:
        view = VA_WIDE                                  # seenPosCount 0 under fullstate
    if view == VA_NONE and self_min == 3 and opp_min >= 2:
        view = VA_NORMAL
    if view == VA_NONE and not in_visible and self_min >= 4 and angle_diff > view_angle(NORMAL) * 0.5 - 3.0:
        view = VA_WIDE
    if view == VA_NONE and not in_visible and self_min >= 3 and angle_diff > view_angle(NARROW) * 0.5 - 3.0:
        view = VA_NORMAL
    if view == VA_NONE:
        if self_min > 10:
            view = VA_NORMAL
        elif self_min <= 6:
            view = VA_SYNCH
    # doTurnNeckToShootPoint (its ShootGenerator call also rewrites SHOOT's course memory, engine/shoot.py)
    if self_min <= 1:
        courses = np.empty((MAX_COURSES, N_COURSE_FIELDS))
        n = shoot_courses(f, k, True, courses)
        if n > 0:
            c = best_course(courses, n)
            tx = courses[c, C_TX]
            ty = courses[c, C_TY]
            if can_see_with_turn_neck(f, k, w, nx, ny, nb, tx, ty, SHOOT_NECK_ANGLE_BUF):
                if p.seen_now:
                    diff = abs(normalize_angle(atan2_deg(ty - p.y, tx - p.x) - (p.body + p.neck)))
                    if diff < view_angle(p.view_width) * 0.5 - SHOOT_NECK_ANGLE_BUF:
                        return False, 0.0, w
                return True, turn_to_point(f, k, w, nx, ny, nb, tx, ty), w
    if not p.chain_ready:
        return False, 0.0, w
    w = view_width_of(f, k, view, w, nx, ny, nb, bx, by)
    if self_min == 5 and trap_speed > P.KICKABLE_AREA * 1.7:
        return True, turn_to_ball(f, k, w, nx, ny, nb, bx, by), w
    if bx > 34.0 and abs(by) < 17.0 and (in_visible or ball_safety):
        thr = 0
        if (math.sqrt((P.PITCH_HALF_LENGTH - bx) ** 2 + by * by) < 13.0 and bx > P.PITCH_HALF_LENGTH - 7.0
                and abs(by) > P.GOAL_HALF_WIDTH + 3.0):
            thr = -1
        return True, goalie_or_scan(f, k, w, nx, ny, nb, bx, by, thr), w
    return True, scan_field(f, k, w, nx, ny, nb), w


@kernel
def neck_moment(f, k, w, nx, ny, nb, bx, by):
    """Run k's neck action for this cycle -> (turns, moment, view width left queued)."""
    p = f.pl[k]
    act = p.neck_act
    if act == NA_SCAN:
        return True, scan_field(f, k, w, nx, ny, nb), w
    if act == NA_BALL_OR_SCAN:
        return True, ball_or_scan(f, k, w, nx, ny, nb, bx, by, p.neck_thr), w
    if act == NA_TURN_TO_BALL:
        return True, turn_to_ball(f, k, w, nx, ny, nb, bx, by), w
    if act == NA_GOALIE_OR_SCAN:
        return True, goalie_or_scan(f, k, w, nx, ny, nb, bx, by, p.neck_thr), w
    if act == NA_POINT:
        return True, turn_to_point(f, k, w, nx, ny, nb, p.neck_px, p.neck_py), w
    if act == NA_RECEIVER:
        # Neck_TurnToReceiver with a dribble first (the receiver is the self): scan if the ball stays kickable
        if math.sqrt((bx - nx) ** 2 + (by - ny) ** 2) < P.KICKABLE_AREA - 0.06:
            return True, scan_field(f, k, w, nx, ny, nb), w
        return True, turn_to_ball(f, k, w, nx, ny, nb, bx, by), w
    if act == NA_OFF_INTERCEPT:
        return offensive_intercept_neck(f, k, w, nx, ny, nb, bx, by)
    return False, 0.0, w


@kernel
def turned_neck(neck, moment):
    """ActionEffector::setTurnNeck then rcssserver Player::turn_neck: the neck angle after a turn_neck.

    The moment is clipped to +-180 and rounded; the agent's predicted next neck is an AngleDeg
    (normalised), and a prediction outside +-90 replaces the moment by the one to that limit. So
    from +90 a moment of +176 (asked as -184, wrapped) predicts -94 and turns the neck to -90.
    """
    m = min(max(moment, P.MIN_NECK_MOMENT), P.MAX_NECK_MOMENT)
    m = np.rint(m)
    nxt = normalize_angle(neck + m)
    if nxt > P.MAX_NECK_ANGLE:
        m = np.rint(P.MAX_NECK_ANGLE - neck)
    if nxt < P.MIN_NECK_ANGLE:
        m = np.rint(P.MIN_NECK_ANGLE - neck)
    return min(max(neck + m, P.MIN_NECK_ANGLE), P.MAX_NECK_ANGLE)


@kernel
def vision_act(f, k):
    """After k's body command: its view and neck actions, then the see after the decision.

    PlayerAgent::executeAction order: the view action, then the neck action (which may
    change the queued width); SeeState::setViewMode sets the cycles until the next see
    when a see came this cycle; ``change_view`` takes effect at once in the server, the
    neck turn at the next cycle.
    """
    p = f.pl[k]
    if not p.enabled or p.side != SIDE_OFFENSE:
        return
    nx, ny = queued_next_self_pos(f, k)
    nb = queued_next_self_body(f, k)
    bx, by = queued_next_ball_pos(f, k)
    w = view_width_of(f, k, p.view_act, p.view_width, nx, ny, nb, bx, by)
    turns, moment, w = neck_moment(f, k, w, nx, ny, nb, bx, by)
    if p.seen_now:
        p.see_till = see_cycles_for_width(p.see_timing, w, p.see_till)
    p.view_width = w
    if visual_call(p):                           # counted 1 at the next decision
        see_arrives(f, k, not p.seen_now)
    if turns:
        p.neck = turned_neck(p.neck, moment)
