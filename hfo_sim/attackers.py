"""The attackers' behaviours (SPEC section 2): automatic MOVE and the ball macro-actions.

Units: metres, cycles, m/cycle. Commands are plain tuples the game applies:
``None`` (do nothing: the player's velocity just decays), ``(x, y)`` (run toward
the point, :func:`hfo_sim.physics.dash_velocity`) or ``(x, y, speed)`` (kick the
ball toward the point at ``speed``, :func:`hfo_sim.physics.kick_velocity_change`).

These follow the HFO platform's scripted offense (Hausknecht et al., 2016, built on
agent2d) in spirit; the parameters below were chosen as docs/calibration.md describes.

MOVE (off the ball)
    If no attacker can kick, each attacker predicts the ball (decay 0.94 per cycle)
    and finds the first cycle t at which it can be within 0.885 m of it (kickable
    distance minus 0.2) running at 1.0 m/cycle. The fastest attacker(s) and any
    attacker with t <= 3 run to that predicted point. Everyone else takes a
    formation slot (:func:`formation_slots`): two wide slots 8 m ahead of the ball
    at y = ball_y/2 +- 9 and one in front of the goal mouth; slots closer than 6 m
    to the ball or to each other are pushed apart sideways; attackers take the
    nearest free slot in index order, so they never bunch.
SHOOT
    Targets on the goal line from post to post, inset by ``min(1.5, 0.6 + 0.042 d)``
    (d: ball to goal centre); for each the ball's path at the speed the kick can
    reach is rolled forward cycle by cycle and scored by the keeper's worst margin
    ``|keeper - ball_t| - 1.3 - 1.0 t`` (catch reach plus one metre per cycle); the
    best-scoring course is kicked at 3.0 m/cycle. If the ball sits badly (a single
    kick reaches less than 2.0 m/cycle) and kicks remain, a first kick places it
    0.5 m in front of the player's heading. At most 3 kicks.
PASS_NEAR / PASS_FAR
    To the nearest / farthest teammate (by distance from the passer), aimed at its
    position plus up to 3 cycles of its current running velocity, at the speed that
    leaves 1.0 m/cycle on arrival (``v0 = 1.0 + 0.06 D``, capped at 3.0). With no
    teammate the pass is a wasted cycle. At most 2 kicks.
DRIBBLE
    Kicks the ball 0.9 m/cycle toward the goal centre, turned away from a keeper
    within 10 m whose bearing is within 35 degrees of that line; the ball runs
    about 3-4 m before the dribbler, following it with MOVE, collects it again. At most 2 kicks.

A macro-action ends when the ball leaves the player's control, when it did not
kick in a cycle, or after its largest number of kicks (``MAX_KICKS``).
"""

from __future__ import annotations

import math

from hfo_sim.constants import (
    BALL_ACCEL_MAX, BALL_DECAY, BALL_SPEED_MAX, CATCHABLE_AREA, GOAL_HALF_WIDTH, KICKABLE_DISTANCE,
    PITCH_HALF_LENGTH, PITCH_HALF_WIDTH, PLAYER_DECAY, PLAYER_RADIUS, BALL_RADIUS, PLAYER_SPEED_MAX,
    Action,
)
from hfo_sim.physics import kick_effectiveness

__all__ = ["MAX_KICKS", "plan", "intercept", "formation_slots", "shoot_command", "pass_command",
           "dribble_command"]

MAX_KICKS = {Action.SHOOT: 3, Action.PASS_NEAR: 2, Action.PASS_FAR: 2, Action.DRIBBLE: 2}

INTERCEPT_REACH = KICKABLE_DISTANCE - 0.2     # m: aim to have the ball this close
INTERCEPT_RUN_SPEED = 1.0                     # m/cycle assumed when predicting reach
INTERCEPT_HORIZON = 60                        # cycles of ball prediction
INTERCEPT_CLOSE = 3                           # an attacker this many cycles from the ball goes anyway
FORMATION_AHEAD = 8.0
FORMATION_WIDE = 9.0
FORMATION_MAX_Y = 20.0
FORMATION_MAX_X = 46.0
FORMATION_MIN_X = 12.0
FORMATION_MOUTH_AHEAD = 14.0
FORMATION_MOUTH_X = 48.0
FORMATION_MOUTH_Y = 5.0
FORMATION_BALL_CLEAR = 6.0
SHOT_TARGETS = 9
SHOT_SPEED = BALL_SPEED_MAX
SHOT_PREP_BELOW = 2.0                         # m/cycle: below this a single kick is too weak; place the ball first
SHOT_PREP_DIST = 0.5                          # m, centre to centre, in front of the heading
PASS_ARRIVAL_SPEED = 1.0
PASS_LEAD_CYCLES = 3.0
DRIBBLE_SPEED = 0.9
DRIBBLE_AHEAD = 5.0
DRIBBLE_AVOID_DIST = 10.0
DRIBBLE_AVOID_ANGLE = math.radians(35.0)

_GX = PITCH_HALF_LENGTH
_GW = GOAL_HALF_WIDTH
_HW = PITCH_HALF_WIDTH
_D = BALL_DECAY
_INV_1MD = 1.0 / (1.0 - BALL_DECAY)
_BP = BALL_RADIUS + PLAYER_RADIUS
_MOVE = Action.MOVE
_SHOOT = Action.SHOOT
_DRIBBLE = Action.DRIBBLE
_PASS_NEAR = Action.PASS_NEAR


def intercept(bx: float, by: float, bvx: float, bvy: float, px: float, py: float) -> tuple[int, float, float]:
    """(t, x, y): first cycle t at which a player at (px, py) can be near the predicted ball, and the ball's point then.

    The ball (velocity = next cycle's displacement) decays by 0.94 per cycle, so after
    t cycles it is at ``b + v (1 - 0.94**t) / 0.06``; the player runs at
    INTERCEPT_RUN_SPEED and needs to come within INTERCEPT_REACH. The search starts
    at the lower bound ``(|b - p| - reach) / (1 + |v|)`` (the ball moves at most |v|
    per cycle). Beyond INTERCEPT_HORIZON: (horizon + 1, the ball's point at the horizon).
    """
    r = INTERCEPT_REACH
    dx = bx - px
    dy = by - py
    d2 = dx * dx + dy * dy
    if d2 <= r * r:
        return 0, bx, by
    d = math.sqrt(d2)
    t = intercept_lower_bound(d, (dx * bvx + dy * bvy) / d)
    dp = _D ** t
    while t <= INTERCEPT_HORIZON:
        g = (1.0 - dp) * _INV_1MD
        x = bx + bvx * g
        y = by + bvy * g
        rr = r + INTERCEPT_RUN_SPEED * t
        dx = x - px
        dy = y - py
        if dx * dx + dy * dy <= rr * rr:
            return t, x, y
        t += 1
        dp *= _D
    g = (1.0 - _D ** INTERCEPT_HORIZON) * _INV_1MD
    return INTERCEPT_HORIZON + 1, bx + bvx * g, by + bvy * g


def intercept_lower_bound(dist: float, away: float) -> int:
    """A cycle count (1..horizon + 1) no larger than :func:`intercept`'s t.

    dist: player to ball (m); away: the ball's velocity component along the player->ball
    direction (m/cycle, negative when it comes toward the player). Projecting on that
    direction, ``|b_t - p| >= dist + away * G(t)`` with ``G(t) = (1 - 0.94**t) / 0.06``,
    so reaching the ball needs ``t >= gap + away * G(t)``, gap = dist - reach. Moving away,
    G is increasing, so iterating ``t <- gap + away * G(t)`` from ``t = gap`` stays below the
    answer; coming closer, ``G(t) <= min(t, 1/0.06)`` gives ``gap / (1 - away)`` and ``gap + away / 0.06``.
    """
    gap = dist - INTERCEPT_REACH
    if gap <= 0.0:
        return 1
    if away >= 0.0:
        t = gap / INTERCEPT_RUN_SPEED
        for _ in range(3):
            t = (gap + away * (1.0 - _D ** t) * _INV_1MD) / INTERCEPT_RUN_SPEED
    else:
        a = gap / (INTERCEPT_RUN_SPEED - away)
        b = (gap + away * _INV_1MD) / INTERCEPT_RUN_SPEED
        t = a if a > b else b
    t = int(t - 1e-9)
    if t > INTERCEPT_HORIZON + 1:
        return INTERCEPT_HORIZON + 1      # intercept reports the horizon + 1 for every later t
    return t if t > 1 else 1


def intercept_all(bx: float, by: float, bvx: float, bvy: float, px: list, py: list, n: int) -> list:
    """:func:`intercept` of players 0..n-1."""
    return [intercept(bx, by, bvx, bvy, px[i], py[i]) for i in range(n)]


def _clear(sx: float, sy: float, others: list, r2: float) -> bool:
    for ox, oy in others:
        dx = sx - ox
        dy = sy - oy
        if dx * dx + dy * dy < r2:
            return False
    return True


def _place_clear(sx: float, sy: float, others: list, r: float) -> tuple[float, float]:
    """(sx, y) with y the nearest to sy (0.25 m steps, |y| <= FORMATION_MAX_Y) at least r from every point of others."""
    r2 = r * r
    if _clear(sx, sy, others, r2):
        return sx, sy
    for k in range(1, 4 * int(2 * FORMATION_MAX_Y) + 2):
        for y in (sy + 0.25 * k, sy - 0.25 * k):
            if -FORMATION_MAX_Y <= y <= FORMATION_MAX_Y and _clear(sx, y, others, r2):
                return sx, y
    return sx, sy


FORMATION_GRID = 0.5                          # m: the formation follows the ball on this grid (cached)
_slot_cache: dict = {}


def formation_for(bx: float, by: float) -> list[tuple[float, float]]:
    """A fresh list of the formation slots of the ball's 0.5 m grid point (memoised; a pure function of it)."""
    key = (round(bx / FORMATION_GRID), round(by / FORMATION_GRID))
    slots = _slot_cache.get(key)
    if slots is None:
        if len(_slot_cache) > 100_000:
            _slot_cache.clear()
        slots = formation_slots(key[0] * FORMATION_GRID, key[1] * FORMATION_GRID)
        _slot_cache[key] = slots
    return list(slots)


def formation_slots(bx: float, by: float) -> list[tuple[float, float]]:
    """Three formation points (m) for off-ball attackers given the ball: two wide, one at the goal mouth.

    Wide: ``(clip(bx + 8, 12, 46), clip(by/2 +- 9, -20, 20))``; mouth:
    ``(min(bx + 14, 48), clip(by/2, -5, 5))``. A slot nearer than 6 m to the ball or to an
    earlier slot is moved sideways (along y) to the nearest place 6 m clear of them.
    """
    bx = min(max(bx, 0.0), _GX)
    by = min(max(by, -_HW), _HW)
    fx = min(max(bx + FORMATION_AHEAD, FORMATION_MIN_X), FORMATION_MAX_X)
    cands = (
        (fx, min(max(0.5 * by + FORMATION_WIDE, -FORMATION_MAX_Y), FORMATION_MAX_Y)),
        (fx, min(max(0.5 * by - FORMATION_WIDE, -FORMATION_MAX_Y), FORMATION_MAX_Y)),
        (min(bx + FORMATION_MOUTH_AHEAD, FORMATION_MOUTH_X), min(max(0.5 * by, -FORMATION_MOUTH_Y), FORMATION_MOUTH_Y)),
    )
    others = [(bx, by)]
    for sx, sy in cands:
        others.append(_place_clear(sx, sy, others, FORMATION_BALL_CLEAR))
    return others[1:]


def _chasers(bx: float, by: float, bvx: float, bvy: float, px: list, py: list, n: int):
    """(intercepts, chaser flags): attacker i chases when its intercept t is the best or <= INTERCEPT_CLOSE.

    Exact intercepts are computed in order of their lower bounds and only while a bound
    could still make a chaser; the others (entries None) cannot be chasers.
    """
    lbs = []
    for i in range(n):
        dx = bx - px[i]
        dy = by - py[i]
        d = math.sqrt(dx * dx + dy * dy)
        lbs.append((0 if d <= INTERCEPT_REACH else intercept_lower_bound(d, (dx * bvx + dy * bvy) / d), i))
    lbs.sort()
    ts = [None] * n
    best = INTERCEPT_HORIZON + 2
    for lb, i in lbs:
        if lb > best and lb > INTERCEPT_CLOSE:
            break
        t = intercept(bx, by, bvx, bvy, px[i], py[i])
        ts[i] = t
        if t[0] < best:
            best = t[0]
    return ts, [t is not None and (t[0] <= best or t[0] <= INTERCEPT_CLOSE) for t in ts]


def plan(game, cmds: list) -> None:
    """Fill ``cmds[i]`` with the command of every attacker for the coming cycle."""
    n = game.n_agents
    ko = game.kick_ok
    px = game.px
    py = game.py
    ca = game.current_action
    waste = game._waste
    team_has = False
    for i in range(n):
        if ko[i]:
            team_has = True
            break
    chasers = None
    if not team_has:
        ts, chasers = _chasers(game.bx, game.by, game.bvx, game.bvy, px, py, n)
    free = None
    for i in range(n):
        if waste[i]:
            cmds[i] = None
            continue
        a = ca[i]
        if a is not _MOVE and ko[i]:
            if a is _SHOOT:
                cmds[i] = shoot_command(game, i, game._kicks_done[i])
            elif a is _DRIBBLE:
                cmds[i] = dribble_command(game, i)
            else:
                cmds[i] = pass_command(game, i, a is not _PASS_NEAR)
            continue
        if chasers is not None and chasers[i]:
            t = ts[i]
            cmds[i] = (t[1], t[2])
            continue
        if ko[i]:
            cmds[i] = None         # holds the ball, waiting for its decision
            continue
        if free is None:
            free = formation_for(game.bx, game.by)
        bi = 0
        bd = math.inf
        for k, (sx, sy) in enumerate(free):
            dx = sx - px[i]
            dy = sy - py[i]
            d = dx * dx + dy * dy
            if d < bd:
                bd = d
                bi = k
        cmds[i] = free.pop(bi) if len(free) > 1 else free[0]


def _achievable(game, i: int, ux: float, uy: float, eff: float) -> float:
    """Ball speed (m/cycle) one kick can reach along unit (ux, uy), roughly: its along-speed plus the kick."""
    s = game.bvx * ux + game.bvy * uy + BALL_ACCEL_MAX * eff
    return s if s < BALL_SPEED_MAX else BALL_SPEED_MAX


def shoot_command(game, i: int, kicks_done: int):
    """SHOOT: the kick toward the goal-mouth target the keeper is least likely to reach (see the module docstring)."""
    n = game.n_agents
    bx, by = game.bx, game.by
    kx, ky = game.px[n], game.py[n]
    px, py = game.px[i], game.py[i]
    eff = kick_effectiveness(px, py, game.hx[i], game.hy[i], bx, by)
    dist = math.hypot(_GX - bx, by)
    inset = min(1.5, 0.6 + 0.042 * dist)
    lo = -_GW + inset
    hi = _GW - inset
    best_y = 0.0
    best_m = -math.inf
    best_s = SHOT_SPEED
    for k in range(SHOT_TARGETS):
        ty = lo + (hi - lo) * k / (SHOT_TARGETS - 1)
        dx = _GX - bx
        dy = ty - by
        D = math.hypot(dx, dy)
        if D < 1e-9:
            continue
        ux = dx / D
        uy = dy / D
        s = _achievable(game, i, ux, uy, eff)
        if s <= 0.0:
            continue
        m = math.inf
        x, y, sp, trav = bx, by, s, 0.0
        t = 0
        while trav < D and t < INTERCEPT_HORIZON:
            t += 1
            x += ux * sp
            y += uy * sp
            trav += sp
            sp *= _D
            g = math.hypot(kx - x, ky - y) - CATCHABLE_AREA - INTERCEPT_RUN_SPEED * t
            if g < m:
                m = g
                if m <= best_m:
                    break        # already no better than the best course
        if trav < D and m > best_m:
            m -= 100.0           # the ball stops short of the line
        if m > best_m:
            best_m = m
            best_y = ty
            best_s = s
    if best_s < SHOT_PREP_BELOW and kicks_done < MAX_KICKS[_SHOOT] - 1:
        prep = _prep_kick(game, i, eff)
        if prep is not None:
            return prep
    return (_GX, best_y, SHOT_SPEED)


def _prep_kick(game, i: int, eff: float):
    """A kick moving the ball to SHOT_PREP_DIST in front of player i's heading, or None if the path is blocked."""
    px, py = game.px[i], game.py[i]
    sx = px + game.hx[i] * SHOT_PREP_DIST
    sy = py + game.hy[i] * SHOT_PREP_DIST
    bx, by = game.bx, game.by
    ddx = sx - bx
    ddy = sy - by
    d = math.hypot(ddx, ddy)
    if d < 0.05:
        return None
    # the straight path must stay clear of the player's body
    t = ((px - bx) * ddx + (py - by) * ddy) / (d * d)
    t = 0.0 if t < 0.0 else (1.0 if t > 1.0 else t)
    cx = bx + t * ddx - px
    cy = by + t * ddy - py
    if cx * cx + cy * cy < (_BP + 0.02) ** 2:
        return None
    need = math.hypot(ddx - game.bvx, ddy - game.bvy)
    if need > BALL_ACCEL_MAX * eff:
        return None
    return (sx, sy, d)


def pass_command(game, i: int, far: bool):
    """PASS_NEAR (far=False) / PASS_FAR: a led pass arriving at PASS_ARRIVAL_SPEED; None without a teammate."""
    n = game.n_agents
    if n < 2:
        return None
    px, py = game.px, game.py
    best = -1
    bd = 0.0
    for j in range(n):
        if j == i:
            continue
        d = (px[j] - px[i]) ** 2 + (py[j] - py[i]) ** 2
        if best < 0 or (d > bd if far else d < bd):
            best = j
            bd = d
    bx, by = game.bx, game.by
    rvx = game.vx[best] / PLAYER_DECAY
    rvy = game.vy[best] / PLAYER_DECAY
    rs = math.hypot(rvx, rvy)
    if rs > PLAYER_SPEED_MAX:
        rvx *= PLAYER_SPEED_MAX / rs
        rvy *= PLAYER_SPEED_MAX / rs
    ax, ay = px[best], py[best]
    for _ in range(2):
        D = math.hypot(ax - bx, ay - by)
        v0 = min(BALL_SPEED_MAX, PASS_ARRIVAL_SPEED + (1.0 - _D) * D)
        t = min(D / (0.5 * (v0 + PASS_ARRIVAL_SPEED)), PASS_LEAD_CYCLES)
        ax = px[best] + rvx * t
        ay = py[best] + rvy * t
    D = math.hypot(ax - bx, ay - by)
    v0 = min(BALL_SPEED_MAX, PASS_ARRIVAL_SPEED + (1.0 - _D) * D)
    return (ax, ay, v0)


def dribble_command(game, i: int):
    """DRIBBLE: push the ball DRIBBLE_SPEED toward the goal centre, turned away from a close keeper."""
    n = game.n_agents
    bx, by = game.bx, game.by
    dx = _GX - bx
    dy = -by
    d = math.hypot(dx, dy)
    if d < 1e-9:
        dx, dy, d = 1.0, 0.0, 1.0
    ang = math.atan2(dy, dx)
    kx = game.px[n] - bx
    ky = game.py[n] - by
    kd = math.hypot(kx, ky)
    if kd < DRIBBLE_AVOID_DIST:
        rel = math.atan2(ky, kx) - ang
        rel = (rel + math.pi) % (2.0 * math.pi) - math.pi
        if abs(rel) < DRIBBLE_AVOID_ANGLE:
            ang += (-1.0 if rel >= 0.0 else 1.0) * (DRIBBLE_AVOID_ANGLE - abs(rel))
    tx = bx + DRIBBLE_AHEAD * math.cos(ang)
    ty = by + DRIBBLE_AHEAD * math.sin(ang)
    return (tx, ty, DRIBBLE_SPEED)
