"""What an agent knows and the body commands it sends, as librcsc's ``WorldModel`` and ``PlayerAgent`` give them.

HFO runs the players with ``fullstate`` on, so every agent knows every position,
velocity and body direction exactly; the world model here reads the field's arrays
directly. The command helpers follow librcsc's ``ActionEffector::setDash``,
``setTurn``, ``setKick`` and ``setCatch`` (``rcsc/player/action_effector.cpp``):
they normalise the arguments the way the agent library does before the server sees
them (a turn command asks for the body turn *after* inertia; a catch aims along the
diagonal of the catch area). A later command in the same cycle replaces an earlier
one, as in librcsc.

Units: metres, m/cycle, degrees; slot indices ``k`` into ``f.pl``.
"""

from __future__ import annotations

import math

from hfo_sim.engine import params as P
from hfo_sim.engine.geom import RAD2DEG, atan2_deg, normalize_angle
from hfo_sim.engine.jit import kernel
from hfo_sim.engine.player_type import dash_dir_rate, kick_rate, normalize_accel
from hfo_sim.engine.state import CMD_CATCH, CMD_DASH, CMD_KICK, CMD_TURN

_CATCH_DIAGONAL = math.atan2(0.5 * P.CATCH_AREA_WIDTH, P.CATCH_AREA_LENGTH) * RAD2DEG   # 22.6 deg


# --------------------------------------------------------------------------- queries

# check_player_kickable for opponents: buffer min(0.25, dist * 0.02) for the ball and the player
OPP_KICKABLE_ERROR_MAX = 0.25
OPP_KICKABLE_ERROR_RATE = 0.02


@kernel
def ball_dist_from(f, k):
    """Distance (m) from player k to the ball, centre to centre (WorldModel ball().distFromSelf())."""
    p = f.pl[k]
    return math.sqrt((f.ball.x - p.x) ** 2 + (f.ball.y - p.y) ** 2)


@kernel
def ball_angle_from(f, k):
    """Global direction (deg) from player k to the ball (ball().angleFromSelf())."""
    p = f.pl[k]
    return atan2_deg(f.ball.y - p.y, f.ball.x - p.x)


@kernel
def player_angle_from_self(f, k, j):
    """What librcsc's ``PlayerObject::angleFromSelf()`` returns for player j seen by k: always 0 degrees.

    ``PlayerObject`` (rcsc/player/player_object.h) declares its own ``M_angle_from_self``,
    which hides the member of the same name in ``AbstractPlayerObject``; ``updateSelfBallRelated``
    writes the hiding one, while ``angleFromSelf()``, defined only in AbstractPlayerObject,
    reads the hidden one, left at the 0.0 its constructor gives. (``distFromSelf()`` is not
    affected: PlayerObject declares no distance of its own.) Measured on HFO built from
    source: in 100 always-PASS trials its agents made direct passes to 1,345 receivers, every
    one behind the line (x < kicker + 5, 40 degrees or more off +x) where the back-pass test
    of ``Force_Pass::create_direct_pass`` would refuse them with the true angle.
    The ball's ``angleFromSelf`` (BallObject's own member) is the true direction:
    :func:`ball_angle_from`.
    """
    return 0.0


@kernel
def is_kickable(f, k):
    """SelfObject::isKickable under fullstate: the ball within kickable_area - 0.055 = 1.03 m."""
    return ball_dist_from(f, k) <= P.SELF_KICKABLE_AREA


@kernel
def self_kick_rate(f, k):
    """SelfObject::kickRate: the kick power rate of player k for the ball where it is (0 when out of reach)."""
    d = ball_dist_from(f, k)
    if d > P.KICKABLE_AREA:
        return 0.0
    return kick_rate(d, normalize_angle(ball_angle_from(f, k) - f.pl[k].body))


@kernel
def speed_of(p):
    """|velocity| of a player or ball record (m/cycle)."""
    return math.sqrt(p.vx * p.vx + p.vy * p.vy)


@kernel
def is_opponent(f, k, j):
    """Whether slot j plays against slot k."""
    return f.pl[j].enabled and f.pl[j].side != f.pl[k].side


@kernel
def is_teammate(f, k, j):
    """Whether slot j (not k itself) plays with slot k."""
    return j != k and f.pl[j].enabled and f.pl[j].side == f.pl[k].side


@kernel
def opponent_goalie(f, k):
    """Slot of the goalie of k's opponents (WorldModel::getOpponentGoalie), -1 if none."""
    for j in range(f.pl.shape[0]):
        if is_opponent(f, k, j) and f.pl[j].goalie:
            return j
    return -1


@kernel
def is_tackling(p):
    """PlayerObject::isTackling of a player other than the viewer, under fullstate.

    rcssserver's fullstate (protocol 13 and later, HFO's agents speak 14: librcsc
    PlayerConfig ``version``) marks a player ``t`` while its tackle freeze lasts
    (``SerializerPlayerStdv13::serializeFSPlayerState``: ``Player::isTackling``,
    tackle_cycles > 0). librcsc's PlayerObject::updateByFullstate starts tackleCount at
    0 on the first such cycle, PlayerObject::update adds one per cycle, and isTackling is
    tackleCount <= tackle_cycles - 2 = 8: the fullstates after a tackle show the freeze
    9, 8, ..., 1, so the flag holds exactly while ``tackle_cycles`` > 0 here (the engine
    counts the freeze down at the end of the cycle, as the server does before the next
    fullstate).
    """
    return p.tackle_cycles > 0


@kernel
def tackle_penalty(p):
    """max(0, tackle_cycles - tackleCount - 2) of librcsc PlayerIntercept (0 unless tackling).

    tackleCount = 9 - the freeze left (see :func:`is_tackling`), so the penalty is the
    freeze left less one: 8 in the first cycle after the tackle, 0 in the last.
    """
    if p.tackle_cycles > 0:
        return max(0, p.tackle_cycles - 1)
    return 0


@kernel
def nearest_to_ball(f, k, opponents, skip_tackling=False):
    """The slot of k's teammate (not k) or opponent nearest the ball (first of equals), -1 if none.

    ``skip_tackling`` leaves out the players :func:`is_tackling` flags (check_player_kickable's walk).
    """
    best = -1
    best_d2 = 0.0
    for j in range(f.pl.shape[0]):
        if not (is_opponent(f, k, j) if opponents else is_teammate(f, k, j)):
            continue
        if skip_tackling and is_tackling(f.pl[j]):
            continue
        d2 = (f.pl[j].x - f.ball.x) ** 2 + (f.pl[j].y - f.ball.y) ** 2
        if best < 0 or d2 < best_d2:
            best = j
            best_d2 = d2
    return best


@kernel
def exist_kickable_teammate(f, k):
    """WorldModel::existKickableTeammate (librcsc world_model.cpp check_player_kickable).

    The source walks teammatesFromBall, skips ghosts, tackling players (:func:`is_tackling`)
    and players not seen lately (never under fullstate), and answers for the first one
    left: distance to the ball < kickable_area (1.085 m, strict), no buffer. Kept in ``f.ic[k]``
    for the rest of a frozen phase (:func:`hfo_sim.engine.intercept.freeze_tables`).
    """
    t = f.ic[k]
    frozen = f.game.ic_frozen
    if frozen and t.kick_mate_phase == f.game.ic_phase:
        return t.kick_mate
    j = nearest_to_ball(f, k, False, True)
    ok = j >= 0 and math.sqrt((f.pl[j].x - f.ball.x) ** 2 + (f.pl[j].y - f.ball.y) ** 2) < P.KICKABLE_AREA
    if frozen:
        t.kick_mate = ok
        t.kick_mate_phase = f.game.ic_phase
    return ok


@kernel
def exist_kickable_opponent(f, k):
    """WorldModel::existKickableOpponent (check_player_kickable): the first non-tackling opponent from the ball.

    Kickable if its distance to the ball < kickable_area + min(0.25, 0.02 * ball distance
    from self) + min(0.25, 0.02 * its distance from self) (strict). Kept like
    :func:`exist_kickable_teammate`'s answer.
    """
    t = f.ic[k]
    frozen = f.game.ic_frozen
    if frozen and t.kick_opp_phase == f.game.ic_phase:
        return t.kick_opp
    j = nearest_to_ball(f, k, True, True)
    ok = False
    if j >= 0:
        p = f.pl[k]
        o = f.pl[j]
        d = math.sqrt((o.x - f.ball.x) ** 2 + (o.y - f.ball.y) ** 2)
        d_self = math.sqrt((o.x - p.x) ** 2 + (o.y - p.y) ** 2)
        buf = (min(OPP_KICKABLE_ERROR_MAX, ball_dist_from(f, k) * OPP_KICKABLE_ERROR_RATE)
               + min(OPP_KICKABLE_ERROR_MAX, d_self * OPP_KICKABLE_ERROR_RATE))
        ok = d < P.KICKABLE_AREA + buf
    if frozen:
        t.kick_opp = ok
        t.kick_opp_phase = f.game.ic_phase
    return ok


@kernel
def sorted_from(f, k, x, y, opponents, out):
    """Fill ``out`` with the slots of k's opponents (or teammates, not k) sorted by distance from (x, y).

    Returns how many were written (WorldModel opponentsFromSelf / teammatesFromBall ...:
    pass the player's or the ball's position).
    """
    n = 0
    for j in range(f.pl.shape[0]):
        if (is_opponent(f, k, j) if opponents else is_teammate(f, k, j)):
            d = (f.pl[j].x - x) ** 2 + (f.pl[j].y - y) ** 2
            i = n
            while i > 0 and (f.pl[out[i - 1]].x - x) ** 2 + (f.pl[out[i - 1]].y - y) ** 2 > d:
                out[i] = out[i - 1]
                i -= 1
            out[i] = j
            n += 1
    return n


# --------------------------------------------------------------------------- commands

@kernel
def command_dash(f, k, power, rel_dir):
    """PlayerAgent::doDash(power, dir) through ActionEffector::setDash (normalise, 45-degree steps, conserve)."""
    p = f.pl[k]
    power = min(max(power, P.MIN_DASH_POWER), P.MAX_DASH_POWER)
    rel_dir = min(max(rel_dir, P.MIN_DASH_ANGLE), P.MAX_DASH_ANGLE)
    rel_dir = P.DASH_ANGLE_STEP * round(rel_dir / P.DASH_ANGLE_STEP)
    # conserve_dash_power
    back = power < 0.0
    required = power * -2.0 if back else power
    available = p.stamina + P.AGENT_EXTRA_STAMINA
    if available < required:
        power = available * (-0.5 if back else 1.0)
    dir_rate = dash_dir_rate(rel_dir)
    rate = p.effort * P.DASH_POWER_RATE
    accel_mag = abs(power * dir_rate * rate)
    accel_angle = p.body + rel_dir + (180.0 if back else 0.0)
    accel_mag, _ = normalize_accel(p.vx, p.vy, accel_angle, accel_mag)
    power = accel_mag / rate / dir_rate
    if back:
        power = -power
    power = min(max(power, P.MIN_DASH_POWER), P.MAX_DASH_POWER)
    p.cmd = CMD_DASH
    p.cmd_a = round(power * 1000.0) * 0.001
    p.cmd_b = rel_dir


@kernel
def command_turn(f, k, moment):
    """PlayerAgent::doTurn(moment): ask for a body turn of ``moment`` deg after inertia (clipped to what one turn gives)."""
    p = f.pl[k]
    cm = normalize_angle(moment) * (1.0 + speed_of(p) * P.INERTIA_MOMENT)
    cm = min(max(cm, P.MIN_MOMENT), P.MAX_MOMENT)
    p.cmd = CMD_TURN
    p.cmd_a = round(cm * 1000.0) * 0.001
    p.cmd_b = 0.0


@kernel
def command_kick(f, k, power, rel_dir):
    """PlayerAgent::doKick(power, dir): power clipped to [0, 100], direction relative to the body (deg)."""
    p = f.pl[k]
    power = min(max(power, 0.0), P.MAX_POWER)
    p.cmd = CMD_KICK
    p.cmd_a = round(power * 1000.0) * 0.001
    p.cmd_b = normalize_angle(rel_dir)


@kernel
def command_catch(f, k):
    """PlayerAgent::doCatch(): catch along the diagonal of the catch area, toward the ball."""
    p = f.pl[k]
    p.cmd = CMD_CATCH
    p.cmd_a = normalize_angle(ball_angle_from(f, k) - p.body + _CATCH_DIAGONAL)
    p.cmd_b = 0.0


@kernel
def command_kick_accel(f, k, ax, ay):
    """A kick giving the ball the acceleration (ax, ay) (m/cycle^2): power = |a| / kick rate, toward a."""
    rate = self_kick_rate(f, k)
    if rate <= 0.0:
        return False
    command_kick(f, k, math.sqrt(ax * ax + ay * ay) / rate, atan2_deg(ay, ax) - f.pl[k].body)
    return True
