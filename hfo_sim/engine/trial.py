"""The start of an HFO trial on a field: ``HFORef::resetField`` (rcssserver ``src/referee.cpp``)."""

from __future__ import annotations


from hfo_sim.engine import params as P
from hfo_sim.engine.jit import alloc_kernel
from hfo_sim.engine.referee import IN_GAME
from hfo_sim.engine.rng import drand, randint
from hfo_sim.engine.server import recover_all
from hfo_sim.engine.state import CATCH_TIME_NEVER, CMD_NONE, SIDE_OFFENSE


@alloc_kernel
def reset_field(f):
    """HFORef::resetField: place the ball and players for a new trial from the field's random stream.

    Ball x uniform in [0, 10.5], y in [-27.2, 27.2]; attacker k takes the k-th of the
    shuffled offsets (ox, oy) and stands at ball + 10.5 * (U(0, 1) + o) per axis, clamped
    to x in [-0.1, 52.5], |y| <= 27.2; with offense-on-ball one attacker stands 0.1 m
    behind the ball instead; the goalie at (52.5, 0), other defenders uniform in
    x in [42, 52.5], |y| <= 27.2. Velocities are zero; stamina, effort and recovery full.
    Body directions are left as they are (the server keeps them across trials).
    """
    g = f.game
    b = f.ball
    pl = f.pl
    rng = g.rng
    bx = drand(rng, P.HFO_BALL_X[0] * P.PITCH_HALF_LENGTH, P.HFO_BALL_X[1] * P.PITCH_HALF_LENGTH)
    by = drand(rng, P.HFO_BALL_Y[0] * P.PITCH_HALF_WIDTH, P.HFO_BALL_Y[1] * P.PITCH_HALF_WIDTH)
    b.x = bx
    b.y = by
    b.vx = 0.0
    b.vy = 0.0
    b.ax = 0.0
    b.ay = 0.0
    g.prev_bx = bx
    g.prev_by = by
    # std::random_shuffle of the 10 offsets (Fisher-Yates)
    order = [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
    for i in range(9, 0, -1):
        j = randint(rng, i + 1)
        order[i], order[j] = order[j], order[i]
    n_off = g.n_off
    on_ball = -1
    if g.offense_on_ball > 0:
        on_ball = randint(rng, n_off) if g.offense_on_ball > n_off else g.offense_on_ball - 1
    elif g.offense_on_ball < 0:
        on_ball = randint(rng, n_off)
    k_off = 0
    for k in range(pl.shape[0]):
        p = pl[k]
        if not p.enabled:
            continue
        if p.side == SIDE_OFFENSE:
            if k_off == on_ball:
                x = bx - 0.1
                y = by
            else:
                ox, oy = P.HFO_OFFSETS[order[k_off]]
                x = bx + P.HFO_OFFSET_SCALE * (drand(rng, 0.0, 1.0) + ox)
                y = by + P.HFO_OFFSET_SCALE * (drand(rng, 0.0, 1.0) + oy)
                x = min(max(x, P.HFO_CLAMP_X[0]), P.HFO_CLAMP_X[1])
                y = min(max(y, -P.HFO_CLAMP_Y), P.HFO_CLAMP_Y)
            k_off += 1
        elif p.goalie:
            x = P.PITCH_HALF_LENGTH
            y = 0.0
        else:
            x = drand(rng, 0.8 * P.PITCH_HALF_LENGTH, P.PITCH_HALF_LENGTH)
            y = drand(rng, -P.HFO_CLAMP_Y, P.HFO_CLAMP_Y)
        p.x = x
        p.y = y
        p.vx = 0.0
        p.vy = 0.0
        p.ax = 0.0
        p.ay = 0.0
        p.cmd = CMD_NONE
        p.kicked = False
        p.catch_ban = 0
        p.tackle_cycles = 0
        p.catch_time = CATCH_TIME_NEVER     # game.time restarts at 0: forget the last trial's catch
        p.int_kind = 0
        recover_all(p)
    g.time = 0
    g.status = IN_GAME
    g.take_time = 0
    g.untouched = 0
    g.holder_side = 0
    g.holder_unum = -1
    g.kicks = 0
