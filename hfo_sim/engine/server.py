"""One server cycle of a field, as rcssserver computes it (numba kernels).

Ports of the rcssserver the HFO platform pins (github.com/mhauskn/rcssserver, ``src/``):

- the body commands, applied in slot order at the start of the cycle as the server
  parses them (``Player::dash``, ``Player::turn``, ``Player::kick``,
  ``Player::goalieCatch``, ``Player::tackle`` in ``player.cpp``): a turn changes the
  body direction at once, a dash, a kick and a tackle push an acceleration, a
  successful catch moves the goalie next to the ball; a player that tackled is frozen
  (its commands refused) for the next 9 cycles;
- the motion (``Stadium::incMovableObjects`` → ``MPObject::_inc`` in ``object.cpp``):
  each object's acceleration is capped (ball 2.7, players 1.0), added to its
  velocity, the speed capped (ball 3.0, players 1.05), **then** the noise is added,
  a path that meets a goal post reflects off it elastically, the object moves, and
  its velocity decays (ball 0.94, players 0.4);
- the collisions (``Stadium::collisions``): bodies that overlap at the end of the move
  are put apart around their midpoint and their velocities multiplied by -0.1, up
  to 10 passes (a fast ball can pass a player within a cycle, as in the server);
- after the referee: stamina (``Player::updateStamina``) and the catch ban
  (``Player::updateCapacity``).

Noise (``game.noise`` = 1): the ball's and players' motion noise is a vector of
length uniform in [0, rand * speed] and direction uniform, rand = 0.05 (ball) and
0.1 (players) (``MPObject::noise``); a turn is scaled by 1 + U(-0.1, 0.1); a kick's
acceleration gets a vector of length uniform in [0, kick_rand * power/100 *
(pos_rate + speed_rate)] (``Player::kick``). The server moves the objects in a fresh
random order each cycle; that order only decides which object gets which of the
(independent) noise draws, so the objects move here in a fixed order: ball, then the
slots in order.
"""

from __future__ import annotations

import math

from hfo_sim.engine import params as P
from hfo_sim.engine.geom import DEG2RAD, EPS, RAD2DEG, normalize_angle, rotate
from hfo_sim.engine.jit import kernel
from hfo_sim.engine.referee import analyse
from hfo_sim.engine.rng import drand
from hfo_sim.engine.state import CMD_CATCH, CMD_DASH, CMD_KICK, CMD_NONE, CMD_TACKLE, CMD_TURN

_KICKABLE2 = P.KICKABLE_AREA * P.KICKABLE_AREA
_TWO_PI = 2.0 * math.pi


# --------------------------------------------------------------------------- commands

@kernel
def _dash(f, k, power, direction):
    """Player::dash(power, dir): push the body's acceleration; stamina pays for it."""
    p = f.pl[k]
    power = min(max(power, P.MIN_DASH_POWER), P.MAX_DASH_POWER)
    direction = min(max(direction, P.MIN_DASH_ANGLE), P.MAX_DASH_ANGLE)
    direction = P.DASH_ANGLE_STEP * round(direction / P.DASH_ANGLE_STEP)
    back_dash = power < 0.0
    power_need = power * -2.0 if back_dash else power
    power_need = min(power_need, p.stamina + P.EXTRA_STAMINA)
    p.stamina = max(0.0, p.stamina - power_need)
    power = power_need / -2.0 if back_dash else power_need
    ad = abs(direction)
    if ad > 90.0:
        dir_rate = P.BACK_DASH_RATE - (P.BACK_DASH_RATE - P.SIDE_DASH_RATE) * (1.0 - (ad - 90.0) / 90.0)
    else:
        dir_rate = P.SIDE_DASH_RATE + (1.0 - P.SIDE_DASH_RATE) * (1.0 - ad / 90.0)
    dir_rate = min(max(dir_rate, 0.0), 1.0)
    eff = abs(p.effort * power * dir_rate * P.DASH_POWER_RATE)
    if back_dash:
        direction += 180.0
    a = (p.body + direction) * DEG2RAD
    p.ax += eff * math.cos(a)
    p.ay += eff * math.sin(a)


@kernel
def _turn(f, k, moment):
    """Player::turn(moment): the body turns by moment / (1 + 5 * speed), times 1 + U(-0.1, 0.1) with noise."""
    p = f.pl[k]
    moment = min(max(moment, P.MIN_MOMENT), P.MAX_MOMENT)
    r = P.PLAYER_RAND * f.game.noise
    scale = 1.0 + drand(f.game.rng, -r, r) if r > 0.0 else 1.0
    speed = math.sqrt(p.vx * p.vx + p.vy * p.vy)
    p.body = normalize_angle(p.body + scale * moment / (1.0 + P.INERTIA_MOMENT * speed))


@kernel
def _kick(f, k, power, direction):
    """Player::kick(power, dir): push the ball, weaker when it lies off the body's direction or far."""
    p = f.pl[k]
    b = f.ball
    power = min(max(power, P.MIN_POWER), P.MAX_POWER)
    direction = min(max(direction, P.MIN_MOMENT), P.MAX_MOMENT)
    rx = b.x - p.x
    ry = b.y - p.y
    if rx * rx + ry * ry > _KICKABLE2:
        return                                  # KICK_FAULT: ball not kickable
    dir_diff = abs(normalize_angle(math.atan2(ry, rx) * RAD2DEG - p.body)) * DEG2RAD \
        if (rx != 0.0 or ry != 0.0) else abs(normalize_angle(-p.body)) * DEG2RAD
    dist_ball = math.sqrt(rx * rx + ry * ry) - P.PLAYER_SIZE - P.BALL_SIZE
    eff_power = power * P.KICK_POWER_RATE * (1.0 - 0.25 * dir_diff / math.pi - 0.25 * dist_ball / P.KICKABLE_MARGIN)
    a = (direction + p.body) * DEG2RAD
    accx = eff_power * math.cos(a)
    accy = eff_power * math.sin(a)
    if f.game.noise > 0.0:
        pos_rate = 0.5 + 0.25 * (dir_diff / math.pi + dist_ball / P.KICKABLE_MARGIN)
        bspeed = math.sqrt(b.vx * b.vx + b.vy * b.vy)
        speed_rate = 0.5 + 0.5 * (bspeed / (P.BALL_SPEED_MAX * P.BALL_DECAY))
        max_rand = P.KICK_RAND * f.game.noise * (power / P.MAX_POWER) * (pos_rate + speed_rate)
        nr = drand(f.game.rng, 0.0, max_rand)
        na = drand(f.game.rng, -math.pi, math.pi)
        accx += nr * math.cos(na)
        accy += nr * math.sin(na)
    b.ax += accx
    b.ay += accy
    p.kick_ax = accx
    p.kick_ay = accy
    p.kicked = True
    f.game.kicks += 1


@kernel
def _catch(f, k, direction):
    """Player::goalieCatch(dir): a goalie catches a ball in the 1.2 x 1.0 m area ahead in ``dir``.

    Any attempt starts the 5-cycle ban. On success the goalie moves to touch the ball,
    faces it and stops; in HFO mode the referee awards nothing, so the ball keeps its
    velocity (CatchRef::ballCaught returns early) and the trial ends only if the goalie
    then has the ball within kickable distance (HFORef::analyse).
    """
    p = f.pl[k]
    b = f.ball
    if not p.goalie or p.catch_ban > 0:
        return
    p.catch_ban = P.CATCH_BAN_CYCLE
    catch_angle = p.body + min(max(direction, P.MIN_MOMENT), P.MAX_MOMENT)
    rx = b.x - p.x
    ry = b.y - p.y
    a = -catch_angle * DEG2RAD
    c = math.cos(a)
    s = math.sin(a)
    lx = c * rx - s * ry
    ly = s * rx + c * ry
    if not (0.0 <= lx <= P.CATCH_AREA_LENGTH and -0.5 * P.CATCH_AREA_WIDTH <= ly <= 0.5 * P.CATCH_AREA_WIDTH):
        return                                  # CATCH_FAULT (the default type has no stretch: success prob 1)
    mag = math.sqrt(rx * rx + ry * ry)
    nm = mag - P.BALL_SIZE - P.PLAYER_SIZE
    p.x += rx * nm / max(mag, EPS)
    p.y += ry * nm / max(mag, EPS)
    sc = nm / max(mag, EPS)
    p.body = math.atan2(ry * sc, rx * sc) * RAD2DEG if (rx * sc != 0.0 or ry * sc != 0.0) else 0.0
    p.vx = 0.0
    p.vy = 0.0
    collisions(f)                               # Stadium::ballCaught


@kernel
def _tackle(f, k, power_or_angle, foul):
    """rcssserver Player::tackle(power_or_angle, foul) (src/player.cpp), the version >= 12 model, PlayOn.

    Starts the freeze (``tackle_cycles`` = 10: the server then refuses the player's
    commands until it has counted down, Player::resetCommandFlags). A foul counts only if
    an opponent of the tackler has the ball within its kickable area; it uses the foul
    exponent (10) and a successful foul tackle does not freeze. The success draw is
    Bernoulli(1 - fail), fail = (|x|/2)^e + (|y|/1.25)^e of the ball in the body's frame
    (0 m behind: always a fault), from the field's stream whatever ``game.noise`` is.
    A success pushes the ball by tackle_power_rate * (max_back + (max - max_back) (1 -
    |dir|/180)) * (1 - 0.5 |ball angle| / 180) along body + dir, plus the tackle noise
    (kick_rand * tackle_rand_factor * (pos_rate + speed_rate), scaled by ``game.noise``).
    HFO's referee ignores tackles and fouls (FoulRef does nothing in HFO mode). Any tackle
    command marks the tackler ``kicked`` (librcsc's self().kicked() is true after a tackle
    command, and the others see its tackle flag: WorldModel::updateLastKicker counts it).

    Returns whether the tackle succeeded.
    """
    p = f.pl[k]
    b = f.ball
    p.tackle_cycles = P.TACKLE_CYCLES
    p.kicked = True
    rx, ry = rotate(b.x - p.x, b.y - p.y, -p.body)
    tackle_dist = P.TACKLE_DIST if rx > 0.0 else P.TACKLE_BACK_DIST
    if abs(tackle_dist) <= 1.0e-5:
        return False                                  # TACKLE_FAULT
    exponent = P.TACKLE_EXPONENT
    if foul:
        foul = False
        for j in range(f.pl.shape[0]):
            o = f.pl[j]
            if (o.enabled and o.side != p.side
                    and (o.x - b.x) ** 2 + (o.y - b.y) ** 2 <= P.KICKABLE_AREA * P.KICKABLE_AREA):
                foul = True
                exponent = P.FOUL_EXPONENT
                break
    prob = (abs(rx) / tackle_dist) ** exponent + (abs(ry) / P.TACKLE_WIDTH) ** exponent
    if prob >= 1.0:
        return False                                  # failedTackleTaken
    if not (drand(f.game.rng, 0.0, 1.0) < 1.0 - prob):
        return False                                  # failedTackleTaken
    if foul:
        p.tackle_cycles = 0
    power_rate = 1.0
    angle = min(max(power_or_angle, P.MIN_MOMENT), P.MAX_MOMENT) * DEG2RAD
    eff_power = ((P.MAX_BACK_TACKLE_POWER
                  + (P.MAX_TACKLE_POWER - P.MAX_BACK_TACKLE_POWER) * (1.0 - abs(angle) / math.pi))
                 * P.TACKLE_POWER_RATE)
    ball_th = math.atan2(ry, rx) if (rx != 0.0 or ry != 0.0) else 0.0
    eff_power *= 1.0 - 0.5 * (abs(ball_th) / math.pi)
    a = angle + p.body * DEG2RAD
    accx = eff_power * math.cos(a)
    accy = eff_power * math.sin(a)
    if f.game.noise > 0.0:
        pos_rate = 0.5 + 0.5 * (1.0 - prob)
        bspeed = math.sqrt(b.vx * b.vx + b.vy * b.vy)
        speed_rate = 0.5 + 0.5 * (bspeed / (P.BALL_SPEED_MAX * P.BALL_DECAY))
        max_rand = P.KICK_RAND * f.game.noise * P.TACKLE_RAND_FACTOR * power_rate * (pos_rate + speed_rate)
        nr = drand(f.game.rng, 0.0, max_rand)
        na = drand(f.game.rng, -math.pi, math.pi)
        accx += nr * math.cos(na)
        accy += nr * math.sin(na)
    b.ax += accx
    b.ay += accy
    return True


@kernel
def apply_commands(f):
    """Carry out every enabled player's body command for this cycle, in slot order, then clear it."""
    for k in range(f.pl.shape[0]):
        p = f.pl[k]
        p.kicked = False
        if not p.enabled:
            continue
        if p.tackle_cycles > 0:                 # frozen after a tackle: the server refuses every command
            p.cmd = CMD_NONE
            continue
        c = p.cmd
        if c == CMD_DASH:
            _dash(f, k, p.cmd_a, p.cmd_b)
        elif c == CMD_TURN:
            _turn(f, k, p.cmd_a)
        elif c == CMD_KICK:
            _kick(f, k, p.cmd_a, p.cmd_b)
        elif c == CMD_CATCH:
            _catch(f, k, p.cmd_a)
        elif c == CMD_TACKLE:
            _tackle(f, k, p.cmd_a, p.cmd_b > 0.5)
        p.cmd = CMD_NONE


# --------------------------------------------------------------------------- motion

@kernel
def _nearest_post(x, y, size):
    """object.cpp nearestPost: the centre of the goal post nearest (x, y) and the collision radius."""
    px = P.POST_X if x > 0.0 else -P.POST_X
    py = P.POST_Y if y > 0.0 else -P.POST_Y
    return px, py, P.GOAL_POST_RADIUS + size


@kernel
def _between(x, y, bx, by, ex, ey):
    """PVector::between: (x, y) inside the box spanned by begin and end."""
    if bx > ex:
        bx, ex = ex, bx
        by, ey = ey, by
    if bx <= x <= ex:
        if by < ey:
            return by <= y <= ey
        return by >= y >= ey
    return False


@kernel
def _intersect(bx, by, ex, ey, cx, cy, r):
    """object.cpp intersect(): first point where the segment begin->end enters the circle (cx, cy, r).

    Returns (hit, x, y). A segment that only touches the circle, starts outside it moving
    away, or stays short of it does not hit.
    """
    if bx == ex and by == ey:
        return False, 0.0, 0.0
    if math.sqrt((bx - ex) ** 2 + (by - ey) ** 2) < math.sqrt((bx - cx) ** 2 + (by - cy) ** 2) - r:
        return False, 0.0, 0.0
    # circle at the origin
    bx -= cx
    by -= cy
    ex -= cx
    ey -= cy
    dx = ex - bx
    dy = ey - by
    dr = math.sqrt(dx * dx + dy * dy)
    D = bx * ey - ex * by
    descrim = r * r * dr * dr - D * D
    if descrim <= 0.0:
        return False, 0.0, 0.0
    descrim = math.sqrt(descrim)
    x1 = (D * dy + dx * descrim) / (dr * dr)
    x2 = (D * dy - dx * descrim) / (dr * dr)
    y1 = (-D * dx + abs(dy) * descrim) / (dr * dr)
    y2 = (-D * dx - abs(dy) * descrim) / (dr * dr)
    if dy < 0:
        fx, fy, sx, sy = x2, y1, x1, y2
    else:
        fx, fy, sx, sy = x1, y1, x2, y2
    f_in = _between(fx, fy, bx, by, ex, ey)
    s_in = _between(sx, sy, bx, by, ex, ey)
    if not f_in and not s_in:
        return False, 0.0, 0.0
    if not f_in:
        ix, iy = sx, sy
        sx, sy = fx, fy
    elif not s_in:
        ix, iy = fx, fy
    else:
        if math.sqrt((bx - fx) ** 2 + (by - fy) ** 2) < math.sqrt((bx - sx) ** 2 + (by - sy) ** 2):
            ix, iy = fx, fy
        else:
            ix, iy = sx, sy
            sx, sy = fx, fy
    if ix == bx and iy == by and not _between(sx, sy, bx, by, ex, ey):
        return False, 0.0, 0.0                  # tangent and moving away
    return True, ix + cx, iy + cy


@kernel
def _inc(f, obj, size, decay, randp, max_accel, max_speed):
    """MPObject::_inc for the ball (``obj`` = f.ball) or a player record: accelerate, noise, posts, move, decay.

    Returns True when the object touched a post.
    """
    g = f.game
    ax = obj.ax
    ay = obj.ay
    if ax != 0.0 or ay != 0.0:
        tmp = math.sqrt(ax * ax + ay * ay)
        if tmp > max_accel:
            ax *= max_accel / tmp
            ay *= max_accel / tmp
        obj.vx += ax
        obj.vy += ay
        tmp = math.sqrt(obj.vx * obj.vx + obj.vy * obj.vy)
        if tmp > max_speed:
            obj.vx *= max_speed / tmp
            obj.vy *= max_speed / tmp
    if randp > 0.0:
        maxrnd = randp * math.sqrt(obj.vx * obj.vx + obj.vy * obj.vy)
        nr = drand(g.rng, 0.0, maxrnd)
        na = drand(g.rng, -math.pi, math.pi)
        obj.vx += nr * math.cos(na)
        obj.vy += nr * math.sin(na)
    hit_post = False
    cx, cy, cr = _nearest_post(obj.x, obj.y, size)
    # already inside a post (moved there): push out and reflect
    while math.sqrt((obj.x - cx) ** 2 + (obj.y - cy) ** 2) < cr:
        dx = obj.x - cx
        dy = obj.y - cy
        if dx == 0.0 and dy == 0.0:
            a = drand(g.rng, -math.pi, math.pi)
            dx = cr * math.cos(a)
            dy = cr * math.sin(a)
        else:
            d = max(math.sqrt(dx * dx + dy * dy), EPS)
            dx *= cr / d
            dy *= cr / d
        obj.x = cx + dx
        obj.y = cy + dy
        while math.sqrt((obj.x - cx) ** 2 + (obj.y - cy) ** 2) < cr:
            dx *= 1.01
            dy *= 1.01
            obj.x = cx + dx
            obj.y = cy + dy
        if obj.vx != 0.0 or obj.vy != 0.0:
            th = math.atan2(cy - obj.y, cx - obj.x) if (cy - obj.y != 0.0 or cx - obj.x != 0.0) else 0.0
            c = math.cos(-th)
            s = math.sin(-th)
            rvx = c * obj.vx - s * obj.vy
            rvy = s * obj.vx + c * obj.vy
            rvx = -rvx
            c = math.cos(th)
            s = math.sin(th)
            obj.vx = c * rvx - s * rvy
            obj.vy = s * rvx + c * rvy
        cx, cy, cr = _nearest_post(obj.x, obj.y, size)
        hit_post = True
    nx = obj.x + obj.vx
    ny = obj.y + obj.vy
    c2x, c2y, c2r = _nearest_post(nx, ny, size)
    for _ in range(100):                        # the server loops until no post is met
        if obj.x == nx and obj.y == ny:
            break
        hit, ix, iy = _intersect(obj.x, obj.y, nx, ny, cx, cy, cr)
        second = False
        if not hit and (c2x != cx or c2y != cy):
            hit, ix, iy = _intersect(obj.x, obj.y, nx, ny, c2x, c2y, c2r)
            second = hit
        if not hit:
            break
        obj.x = ix
        obj.y = iy
        remx = nx - obj.x
        remy = ny - obj.y
        if second:
            ccx = c2x - obj.x
            ccy = c2y - obj.y
        else:
            ccx = cx - obj.x
            ccy = cy - obj.y
        th = math.atan2(ccy, ccx) if (ccx != 0.0 or ccy != 0.0) else 0.0
        obj.x += EPS * math.cos(th + math.pi)
        obj.y += EPS * math.sin(th + math.pi)
        c = math.cos(-th)
        s = math.sin(-th)
        rx = c * remx - s * remy
        ry = s * remx + c * remy
        rx = -rx
        c = math.cos(th)
        s = math.sin(th)
        remx = c * rx - s * ry
        remy = s * rx + c * ry
        nx = obj.x + remx
        ny = obj.y + remy
        cx, cy, cr = _nearest_post(obj.x, obj.y, size)
        c2x, c2y, c2r = _nearest_post(nx, ny, size)
        speed = math.sqrt(obj.vx * obj.vx + obj.vy * obj.vy)
        th2 = math.atan2(remy, remx) if (remx != 0.0 or remy != 0.0) else 0.0
        obj.vx = speed * math.cos(th2)
        obj.vy = speed * math.sin(th2)
        hit_post = True
    obj.x = nx
    obj.y = ny
    obj.vx *= decay
    obj.vy *= decay
    obj.ax = 0.0
    obj.ay = 0.0
    return hit_post


@kernel
def _separate(ax_, ay_, asize, bx_, by_, bsize, rng):
    """Stadium::calcCollisionPos: positions of two overlapping bodies put apart around their midpoint."""
    mx = (ax_ + bx_) * 0.5
    my = (ay_ + by_) * 0.5
    m2ax = ax_ - mx
    m2ay = ay_ - my
    m2bx = bx_ - mx
    m2by = by_ - my
    half = (asize + bsize) * 0.5 + EPS
    if (ax_ == bx_ and ay_ == by_) or (math.sqrt(m2ax * m2ax + m2ay * m2ay) < EPS
                                       and math.sqrt(m2bx * m2bx + m2by * m2by) < EPS):
        a_ang = drand(rng, -math.pi, math.pi)
        b_ang = a_ang + math.pi
        if b_ang > math.pi:
            b_ang -= _TWO_PI
        m2ax = half * math.cos(a_ang)
        m2ay = half * math.sin(a_ang)
        m2bx = half * math.cos(b_ang)
        m2by = half * math.sin(b_ang)
    else:
        la = half / max(math.sqrt(m2ax * m2ax + m2ay * m2ay), EPS)
        lb = half / max(math.sqrt(m2bx * m2bx + m2by * m2by), EPS)
        m2ax *= la
        m2ay *= la
        m2bx *= lb
        m2by *= lb
    pax = mx + m2ax
    pay = my + m2ay
    pbx = mx + m2bx
    pby = my + m2by
    d2 = (asize + bsize) ** 2
    count = 0
    while (pax - pbx) ** 2 + (pay - pby) ** 2 < d2 and count < 10:
        m2ax *= 1.0001
        m2ay *= 1.0001
        m2bx *= 1.0001
        m2by *= 1.0001
        pax = mx + m2ax
        pay = my + m2ay
        pbx = mx + m2bx
        pby = my + m2by
        count += 1
    return pax, pay, pbx, pby


@kernel
def collisions(f):
    """Stadium::collisions: separate every overlapping pair (ball-player, player-player), up to 10 passes.

    Each pass averages the positions a body is given by all its overlaps
    (MPObject::collide / moveToCollisionPos); at the end every body that collided has
    its velocity multiplied by -0.1 (updateCollisionVel).
    """
    pl = f.pl
    b = f.ball
    n = pl.shape[0]
    rng = f.game.rng
    rb2 = (P.BALL_SIZE + P.PLAYER_SIZE) ** 2
    rp2 = (2.0 * P.PLAYER_SIZE) ** 2
    for _ in range(10):
        col = False
        b_count = 0
        bsum_x = 0.0
        bsum_y = 0.0
        for k in range(n):
            pl[k].col_x = 0.0
            pl[k].col_y = 0.0
            pl[k].col_n = 0
        for k in range(n):
            p = pl[k]
            if p.enabled and (b.x - p.x) ** 2 + (b.y - p.y) ** 2 < rb2:
                col = True
                p.collided_ball = True
                pax, pay, pbx, pby = _separate(b.x, b.y, P.BALL_SIZE, p.x, p.y, P.PLAYER_SIZE, rng)
                bsum_x += pax
                bsum_y += pay
                b_count += 1
                p.col_x += pbx
                p.col_y += pby
                p.col_n += 1
                b.collided = True
                p.collided = True
        for i in range(n - 1):
            pi = pl[i]
            if not pi.enabled:
                continue
            for j in range(i + 1, n):
                pj = pl[j]
                if pj.enabled and (pi.x - pj.x) ** 2 + (pi.y - pj.y) ** 2 < rp2:
                    col = True
                    pax, pay, pbx, pby = _separate(pi.x, pi.y, P.PLAYER_SIZE, pj.x, pj.y, P.PLAYER_SIZE, rng)
                    pi.col_x += pax
                    pi.col_y += pay
                    pi.col_n += 1
                    pj.col_x += pbx
                    pj.col_y += pby
                    pj.col_n += 1
                    pi.collided = True
                    pj.collided = True
        if not col:
            break
        if b_count > 0:
            b.x = bsum_x / b_count
            b.y = bsum_y / b_count
        for k in range(n):
            p = pl[k]
            if p.col_n > 0:
                p.x = p.col_x / p.col_n
                p.y = p.col_y / p.col_n
    if b.collided:
        b.vx *= -0.1
        b.vy *= -0.1
        b.collided = False
    for k in range(n):
        p = pl[k]
        if p.collided:
            p.vx *= -0.1
            p.vy *= -0.1
            p.collided = False


@kernel
def move_objects(f):
    """Stadium::incMovableObjects: every object's _inc, then the collisions."""
    g = f.game
    b = f.ball
    _inc(f, b, P.BALL_SIZE, P.BALL_DECAY, P.BALL_RAND * g.noise, P.BALL_ACCEL_MAX, P.BALL_SPEED_MAX)
    for k in range(f.pl.shape[0]):
        p = f.pl[k]
        p.collided_ball = False
        if not p.enabled:
            continue
        p.collided_post = _inc(f, p, P.PLAYER_SIZE, P.PLAYER_DECAY, P.PLAYER_RAND * g.noise,
                               P.PLAYER_ACCEL_MAX, P.PLAYER_SPEED_MAX)
    collisions(f)


@kernel
def update_stamina(f):
    """Player::updateStamina and updateCapacity (the catch ban counts down) for every enabled player."""
    for k in range(f.pl.shape[0]):
        p = f.pl[k]
        if not p.enabled:
            continue
        if p.stamina <= P.RECOVER_DEC_THR * P.STAMINA_MAX:
            if p.recovery > P.RECOVER_MIN:
                p.recovery -= P.RECOVER_DEC
            if p.recovery < P.RECOVER_MIN:
                p.recovery = P.RECOVER_MIN
        if p.stamina <= P.EFFORT_DEC_THR * P.STAMINA_MAX:
            if p.effort > P.EFFORT_MIN:
                p.effort -= P.EFFORT_DEC
            if p.effort < P.EFFORT_MIN:
                p.effort = P.EFFORT_MIN
        if p.stamina >= P.EFFORT_INC_THR * P.STAMINA_MAX:
            if p.effort < P.EFFORT_MAX:
                p.effort += P.EFFORT_INC
                if p.effort > P.EFFORT_MAX:
                    p.effort = P.EFFORT_MAX
        inc = min(p.recovery * P.STAMINA_INC_MAX, P.STAMINA_MAX - p.stamina)
        if inc > p.capacity:
            inc = p.capacity
        p.stamina += inc
        if p.stamina > P.STAMINA_MAX:
            p.stamina = P.STAMINA_MAX
        p.capacity -= inc
        if p.capacity < 0.0:
            p.capacity = 0.0
        if p.catch_ban > 0:
            p.catch_ban -= 1


@kernel
def recover_all(p):
    """Player::recoverAll: full stamina, recovery and effort (HFO does this at every trial reset)."""
    p.stamina = P.STAMINA_MAX
    p.recovery = 1.0
    p.effort = P.EFFORT_MAX
    p.capacity = P.STAMINA_CAPACITY


@kernel
def server_cycle(f):
    """One cycle after the commands were chosen: carry them out, move, referee, stamina (Stadium::step)."""
    apply_commands(f)
    move_objects(f)
    f.game.time += 1
    analyse(f)
    update_stamina(f)
    for k in range(f.pl.shape[0]):              # Player::resetCommandFlags: the tackle freeze counts down
        if f.pl[k].tackle_cycles > 0:
            f.pl[k].tackle_cycles -= 1
