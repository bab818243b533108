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

Sub-steps are chosen per cycle, deterministically, from the bodies' motions
(:func:`substeps_for`): for every pair whose straight-line motions come within
touching distance during the cycle, the relative displacement per sub-step is
at most 0.1 m (ball v post/net), 0.25 m (ball v player) or 0.3 m (player v
player / net); pairs that cannot touch impose nothing, so open play needs a
single sub-step. A 3.0 m/cycle ball at a post therefore moves 0.1 m per
sub-step, less than the 0.145 m radius sum: it cannot pass through.

:class:`Field` exposes chipmunk handles (``cp_space``, ``cp_ball``, ``cp_bodies``,
``cp_step``) so the game's hot loop calls pymunk's cffi library directly.
"""

from __future__ import annotations

import math

import pymunk
from pymunk._chipmunk import lib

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


def _min_gap2(rx: float, ry: float, dx: float, dy: float) -> float:
    """Smallest squared length of r + s d over s in [0, 1] (closest approach of two straight motions)."""
    dd = dx * dx + dy * dy
    if dd > 0.0:
        s = -(rx * dx + ry * dy) / dd
        if s > 0.0:
            if s > 1.0:
                s = 1.0
            rx += s * dx
            ry += s * dy
    return rx * rx + ry * ry


def _goal_box_hit(x: float, y: float, dx: float, dy: float, margin: float) -> bool:
    """Whether the straight motion (x, y) -> (x + dx, y + dy) comes within ``margin`` of the goal structure's box."""
    lo_x = x if dx >= 0.0 else x + dx
    hi_x = x + dx if dx >= 0.0 else x
    lo_y = y if dy >= 0.0 else y + dy
    hi_y = y + dy if dy >= 0.0 else y
    return (hi_x > _GX - POST_RADIUS - margin and lo_x < _NET_X + margin
            and hi_y > -_GW - POST_RADIUS - margin and lo_y < _GW + POST_RADIUS + margin)


_CONTACT_MARGIN = 0.05    # m added to every radius sum: touching, or nearly, counts
_RB2 = (_BP_RSUM + _CONTACT_MARGIN) ** 2
_RP2 = (_PP_RSUM + _CONTACT_MARGIN) ** 2
# quick per-axis rejections (players move at most PLAYER_SPEED_MAX; +0.1 for the speed cap slack)
_REACH_BP = _BP_RSUM + _CONTACT_MARGIN + PLAYER_SPEED_MAX + 0.1
_REACH_PP = _PP_RSUM + _CONTACT_MARGIN + 2.0 * PLAYER_SPEED_MAX + 0.2
_PLAYER_GOAL_X = _GX - POST_RADIUS - PLAYER_RADIUS - _CONTACT_MARGIN - PLAYER_SPEED_MAX - 0.1


def substeps_for(bx: float, by: float, bvx: float, bvy: float, px: list, py: list, vx: list, vy: list) -> int:
    """Number of pymunk sub-steps (1..MAX_SUBSTEPS) for one cycle.

    bx, by, bvx, bvy: the ball's position and this cycle's velocity (m, m/cycle); px, py,
    vx, vy: the players'. Absent contact every body moves in a straight line during the
    cycle, so a pair can touch only if the closest approach of the two straight motions
    is below its radius sum (+5 cm). Each such pair asks for enough sub-steps that its
    relative displacement per sub-step stays under its limit (module docstring); the ball
    or a player whose bounding path meets the goal structure's box (posts and net) asks
    likewise. No contact possible: 1 sub-step.
    """
    n = 1
    bs = math.hypot(bvx, bvy)
    if _goal_box_hit(bx, by, bvx, bvy, BALL_RADIUS + _CONTACT_MARGIN):
        k = math.ceil(bs / SUBSTEP_DISP_BALL_POST)
        if k > n:
            n = k
    rb2 = _RB2
    rp2 = _RP2
    m = len(px)
    reach_b = bs + _REACH_BP        # beyond this (per axis) the ball cannot touch any player this cycle
    for j in range(m):
        pxj = px[j]
        pyj = py[j]
        vxj = vx[j]
        vyj = vy[j]
        rx = bx - pxj
        ry = by - pyj
        if -reach_b < rx < reach_b and -reach_b < ry < reach_b:
            rvx = bvx - vxj
            rvy = bvy - vyj
            if _min_gap2(rx, ry, rvx, rvy) < rb2:
                k = math.ceil(math.hypot(rvx, rvy) / SUBSTEP_DISP_BALL_PLAYER)
                if k > n:
                    n = k
        if pxj > _PLAYER_GOAL_X and _goal_box_hit(pxj, pyj, vxj, vyj, PLAYER_RADIUS + _CONTACT_MARGIN):
            k = math.ceil(math.hypot(vxj, vyj) / SUBSTEP_DISP_PLAYER_PLAYER)
            if k > n:
                n = k
        for q in range(j + 1, m):
            rx = px[q] - pxj
            ry = py[q] - pyj
            if -_REACH_PP < rx < _REACH_PP and -_REACH_PP < ry < _REACH_PP:
                rvx = vx[q] - vxj
                rvy = vy[q] - vyj
                if _min_gap2(rx, ry, rvx, rvy) < rp2:
                    k = math.ceil(math.hypot(rvx, rvy) / SUBSTEP_DISP_PLAYER_PLAYER)
                    if k > n:
                        n = k
    return n if n < MAX_SUBSTEPS else MAX_SUBSTEPS


class Field:
    """The pymunk space of one trial: posts and net (static), the ball and the players (dynamic circles).

    ``bodies[0..n-1]`` are the attackers, ``bodies[n]`` the keeper. Collisions are
    frictionless; restitution ball-post 0.6, ball-net 0.2, ball-player 0.1,
    player-player 0.01 (pymunk multiplies the shapes' elasticities).
    """

    __slots__ = ("space", "ball", "bodies", "post_shapes", "net_shapes", "cp_space", "cp_ball", "cp_bodies",
                 "cp_step")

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
        # the hot loop calls chipmunk through pymunk's cffi library: Space.step only adds
        # mass checks (our bodies all have mass) and deferred add/remove (none happen)
        self.cp_space = space._space
        self.cp_ball = self.ball._body
        self.cp_bodies = [b._body for b in self.bodies]
        self.cp_step = lib.cpSpaceStep
