"""Server-like physics of one HFO cycle on a pymunk field (RoboCup 2D server defaults, SPEC section 1).

Units: metres, cycles (1 cycle = 100 ms), speeds in m/cycle, accelerations in
m/cycle^2. The pymunk time unit is one cycle, so a body's pymunk velocity is
its speed in m/cycle and ``space.step(1 / n)`` n times advances one cycle.

One cycle, as the rcssserver does it:

1. commands change velocities: a dash accelerates a player by at most 1.0
   (speed capped at 1.05), a kick changes the ball's velocity by at most
   ``2.7 * kick_effectiveness`` (speed capped at 3.0);
2. pymunk moves every body by its velocity over the cycle in ``n`` sub-steps
   and resolves collisions (ball off posts, net and players; players off each other);
3. velocities decay: ball x0.94, players x0.4.

Bodies have no facing here. The kick model needs the angle between the
player's body direction and the ball (``dir_diff``); we use the player's
**heading = the direction of its last movement** (displacement of more than
1 cm in a cycle; attackers start facing the goal, the keeper facing the field).

Sub-steps are chosen per cycle, deterministically, from the bodies' speeds:
for every pair that could touch during the cycle (gap smaller than the sum of
their speeds) the relative displacement per sub-step is at most 0.1 m (ball v
post/net), 0.25 m (ball v player) or 0.3 m (player v player / net); pairs that
cannot touch impose nothing, so open play needs a single sub-step.
"""

from __future__ import annotations

import math

import pymunk

from hfo_sim.constants import (
    BALL_ACCEL_MAX, BALL_MASS, BALL_RADIUS, COLLISION_SLOP, ELASTICITY_BALL, ELASTICITY_NET,
    ELASTICITY_PLAYER, ELASTICITY_POST, GOAL_DEPTH, GOAL_HALF_WIDTH, KICKABLE_MARGIN, MAX_SUBSTEPS,
    NET_SEGMENT_RADIUS, PITCH_HALF_LENGTH, PLAYER_ACCEL_MAX, PLAYER_MASS, PLAYER_RADIUS,
    PLAYER_SPEED_MAX, POST_RADIUS, SUBSTEP_DISP_BALL_PLAYER, SUBSTEP_DISP_BALL_POST,
    SUBSTEP_DISP_PLAYER_PLAYER,
)

__all__ = ["Field", "kick_effectiveness", "kick_velocity_change", "dash_velocity", "substeps_for"]

_INV_PI = 1.0 / math.pi
_BP_RSUM = BALL_RADIUS + PLAYER_RADIUS          # 0.385: ball touching a player
_BPOST_RSUM = BALL_RADIUS + POST_RADIUS         # 0.145
_PP_RSUM = 2.0 * PLAYER_RADIUS                  # 0.6
_GX = PITCH_HALF_LENGTH
_GW = GOAL_HALF_WIDTH
_NET_X = PITCH_HALF_LENGTH + GOAL_DEPTH         # 54.94, back of the net


def kick_effectiveness(px: float, py: float, hx: float, hy: float, bx: float, by: float) -> float:
    """Fraction (0.5..1) of full kick power for a player at (px, py) with unit heading (hx, hy), ball at (bx, by).

    rcssserver: ``1 - 0.25 * dir_diff / pi - 0.25 * dist / kickable_margin``, dist the gap
    between the ball's and the player's edges (clipped at 0), dir_diff the angle (0..pi)
    between heading and the direction to the ball.
    """
    rx = bx - px
    ry = by - py
    rd = math.hypot(rx, ry)
    if rd > 1e-12:
        c = (rx * hx + ry * hy) / rd
        c = 1.0 if c > 1.0 else (-1.0 if c < -1.0 else c)
        dir_diff = math.acos(c)
    else:
        dir_diff = 0.0
    gap = rd - _BP_RSUM
    if gap < 0.0:
        gap = 0.0
    return 1.0 - 0.25 * dir_diff * _INV_PI - 0.25 * gap / KICKABLE_MARGIN


def kick_velocity_change(eff: float, bvx: float, bvy: float, bx: float, by: float,
                         tx: float, ty: float, speed: float) -> tuple[float, float]:
    """Velocity change (m/cycle) a kick gives the ball to send it toward (tx, ty) at ``speed``.

    The kicker asks for the velocity ``speed * unit(target - ball)``; the change needed
    from the ball's current velocity is scaled down to the largest a full-power kick can
    give, ``BALL_ACCEL_MAX * eff`` = 100 * 0.027 * eff. A target on the ball means "stop it".
    """
    dx = tx - bx
    dy = ty - by
    d = math.hypot(dx, dy)
    if d > 1e-9:
        s = speed / d
        ax = dx * s - bvx
        ay = dy * s - bvy
    else:
        ax = -bvx
        ay = -bvy
    a = math.hypot(ax, ay)
    amax = BALL_ACCEL_MAX * eff
    if a > amax:
        k = amax / a
        ax *= k
        ay *= k
    return ax, ay


def dash_velocity(px: float, py: float, vx: float, vy: float, tx: float, ty: float) -> tuple[float, float]:
    """A player's velocity (m/cycle) for this cycle when it runs toward (tx, ty).

    It wants ``unit(target - pos) * min(1.05, distance)`` (arriving without overshoot);
    the change from its current velocity is capped at 1.0 and the result at 1.05.
    """
    dx = tx - px
    dy = ty - py
    d = math.hypot(dx, dy)
    if d > 1e-9:
        s = (PLAYER_SPEED_MAX if d > PLAYER_SPEED_MAX else d) / d
        ax = dx * s - vx
        ay = dy * s - vy
    else:
        ax = -vx
        ay = -vy
    a = math.hypot(ax, ay)
    if a > PLAYER_ACCEL_MAX:
        k = PLAYER_ACCEL_MAX / a
        ax *= k
        ay *= k
    nvx = vx + ax
    nvy = vy + ay
    sp = math.hypot(nvx, nvy)
    if sp > PLAYER_SPEED_MAX:
        k = PLAYER_SPEED_MAX / sp
        nvx *= k
        nvy *= k
    return nvx, nvy


def substeps_for(bx: float, by: float, bs: float, px: list, py: list, ps: list) -> int:
    """Number of pymunk sub-steps (1..MAX_SUBSTEPS) for one cycle.

    bx, by, bs: ball position and speed (this cycle's velocity); px, py, ps: the
    players' positions and speeds. See the module docstring for the rule.
    """
    n = 1
    # ball v posts and net (the goal region), tightest limit
    if bx + bs > _GX - 0.25 and by < _GW + bs + 0.25 and by > -_GW - bs - 0.25:
        k = math.ceil(bs / SUBSTEP_DISP_BALL_POST)
        if k > n:
            n = k
    m = len(px)
    for j in range(m):
        pxj = px[j]
        pyj = py[j]
        psj = ps[j]
        # ball v player j
        reach = bs + psj + _BP_RSUM
        dx = pxj - bx
        dy = pyj - by
        if dx * dx + dy * dy < reach * reach:
            k = math.ceil((bs + psj) / SUBSTEP_DISP_BALL_PLAYER)
            if k > n:
                n = k
        # player j v the goal structure
        if pxj + psj > _GX - 0.4 and pyj < _GW + psj + 0.4 and pyj > -_GW - psj - 0.4:
            k = math.ceil(psj / SUBSTEP_DISP_PLAYER_PLAYER)
            if k > n:
                n = k
        for q in range(j + 1, m):
            reach = psj + ps[q] + _PP_RSUM
            dx = px[q] - pxj
            dy = py[q] - pyj
            if dx * dx + dy * dy < reach * reach:
                k = math.ceil((psj + ps[q]) / SUBSTEP_DISP_PLAYER_PLAYER)
                if k > n:
                    n = k
    return n if n < MAX_SUBSTEPS else MAX_SUBSTEPS


class Field:
    """The pymunk space of one trial: posts and net (static), the ball and the players (dynamic circles).

    ``bodies[0..n-1]`` are the attackers, ``bodies[n]`` the keeper. Collisions are
    frictionless; restitution ball-post 0.6, ball-net 0.2, ball-player 0.1,
    player-player 0.01 (pymunk multiplies the shapes' elasticities).
    """

    __slots__ = ("space", "ball", "bodies", "post_shapes", "net_shapes")

    def __init__(self, n_players: int):
        space = pymunk.Space()
        space.gravity = (0.0, 0.0)
        space.damping = 1.0
        space.collision_slop = COLLISION_SLOP
        static = space.static_body
        self.post_shapes = []
        for sy in (-_GW, _GW):
            c = pymunk.Circle(static, POST_RADIUS, (_GX, sy))
            c.elasticity = ELASTICITY_POST
            c.friction = 0.0
            self.post_shapes.append(c)
        self.net_shapes = []
        for a, b in (((_GX, _GW), (_NET_X, _GW)), ((_GX, -_GW), (_NET_X, -_GW)),
                     ((_NET_X, -_GW), (_NET_X, _GW))):
            s = pymunk.Segment(static, a, b, NET_SEGMENT_RADIUS)
            s.elasticity = ELASTICITY_NET
            s.friction = 0.0
            self.net_shapes.append(s)
        space.add(*self.post_shapes, *self.net_shapes)
        self.ball = pymunk.Body(BALL_MASS, pymunk.moment_for_circle(BALL_MASS, 0.0, BALL_RADIUS))
        bs = pymunk.Circle(self.ball, BALL_RADIUS)
        bs.elasticity = ELASTICITY_BALL
        bs.friction = 0.0
        space.add(self.ball, bs)
        self.bodies = []
        for _ in range(n_players):
            b = pymunk.Body(PLAYER_MASS, pymunk.moment_for_circle(PLAYER_MASS, 0.0, PLAYER_RADIUS))
            s = pymunk.Circle(b, PLAYER_RADIUS)
            s.elasticity = ELASTICITY_PLAYER
            s.friction = 0.0
            space.add(b, s)
            self.bodies.append(b)
        self.space = space
