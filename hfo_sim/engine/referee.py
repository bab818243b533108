"""The HFO referee of a field (numba kernels).

Ports of ``HFORef::analyse`` and ``Referee::crossGoalLine``
(rcssserver ``src/referee.cpp``, the HFO fork github.com/mhauskn/rcssserver). After
every cycle's motion, in this order:

1. GOAL: the ball's path from its position at the previous check to now crosses the
   line x = 52.5 + ball radius within the posts (|y| <= 7.01 + 0.06 where it crosses),
   coming from the field (a ball already behind the line, or behind it beside the
   goal, never scores).
2. OUT_OF_BOUNDS: the ball's position **at the previous check** lies outside the
   attacking half (x in [0, 52.5], |y| <= 34); the referee looks one cycle late.
3. CAPTURED_BY_DEFENSE: a defender has held the ball (within kickable distance,
   1.085 m) for ``TURNOVER_TIME`` = 2 checks since an attacker last had it.
4. OUT_OF_TIME: no player had the ball within kickable distance for more than
   ``untouched_time`` cycles, or the trial has run more than ``frames_per_trial``.
5. Otherwise possession is updated (players in slot order, offense first, as the
   server lists them); the goalie within kickable distance captures the ball at once.
"""

from __future__ import annotations

import math

from hfo_sim.engine import params as P
from hfo_sim.engine.jit import kernel
from hfo_sim.engine.state import SIDE_OFFENSE

IN_GAME = 0        # hfo_sim.constants.Status values
GOAL = 1
CAPTURED_BY_DEFENSE = 2
OUT_OF_BOUNDS = 3
OUT_OF_TIME = 4

_GOAL_LINE = P.PITCH_HALF_LENGTH + P.BALL_SIZE          # 52.585
_MOUTH = P.GOAL_HALF_WIDTH + P.GOAL_POST_RADIUS          # 7.07
_KICKABLE2 = P.KICKABLE_AREA * P.KICKABLE_AREA


@kernel
def cross_goal_line(prev_x, prev_y, x, y):
    """Referee::crossGoalLine(RIGHT, prev): the ball went from (prev_x, prev_y) into the goal at x = +52.5."""
    if prev_x == x:
        return False
    if abs(x) <= _GOAL_LINE:
        return False
    if abs(prev_x) > _GOAL_LINE:
        return False
    if -x >= 0.0:                   # side * x >= 0 with side RIGHT = -1: the wrong half
        return False
    if abs(prev_y) > _MOUTH and abs(prev_x) > P.PITCH_HALF_LENGTH:
        return False
    gradient = (y - prev_y) / (x - prev_x)
    offset = prev_y - gradient * prev_x
    return abs(gradient * _GOAL_LINE + offset) <= _MOUTH


@kernel
def in_hfo_area(x, y):
    """HFORef::inHFOArea: the attacking half, lines included."""
    return x >= 0.0 and x <= P.PITCH_HALF_LENGTH and abs(y) <= P.PITCH_HALF_WIDTH


@kernel
def analyse(f):
    """HFORef::analyse after one cycle: sets ``game.status`` when the trial ends."""
    g = f.game
    b = f.ball
    if g.status != IN_GAME:
        return
    if cross_goal_line(g.prev_bx, g.prev_by, b.x, b.y):
        g.status = GOAL
    elif not in_hfo_area(g.prev_bx, g.prev_by):
        g.status = OUT_OF_BOUNDS
    elif g.take_time >= P.TURNOVER_TIME:
        g.status = CAPTURED_BY_DEFENSE
    elif g.untouched > g.untouched_time or g.time > g.frames_per_trial:
        g.status = OUT_OF_TIME
    else:
        g.untouched += 1
        offense_poss = False
        pl = f.pl
        for k in range(pl.shape[0]):
            p = pl[k]
            if not p.enabled:
                continue
            if (p.x - b.x) ** 2 + (p.y - b.y) ** 2 < _KICKABLE2:
                g.holder_unum = p.unum
                g.untouched = 0
                if p.side == SIDE_OFFENSE:
                    offense_poss = True
                    g.holder_side = 1
                else:
                    offense_poss = False
                    g.holder_side = -1
                    g.take_time += 1
                    break
        if offense_poss:
            g.take_time = 0
        if g.holder_side == -1 and g.holder_unum == 1:
            g.status = CAPTURED_BY_DEFENSE
    g.prev_bx = b.x
    g.prev_by = b.y
