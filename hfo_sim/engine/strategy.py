"""agent2d's Strategy as HFO runs it in PlayOn: which formation, which ball point, the home position, the dash power.

HFO's agent2d players (``sample_player`` NPCs and the API-controlled ``agent``) call
``Strategy::update`` every cycle (HFO ``src/strategy.cpp``):

1. ``updateSituation``: from the intercept table, Defense if the opponents reach the
   ball 2+ cycles before us, Offense if we reach it 2+ cycles before them, else Normal
   (:func:`update_situation`).
2. ``getFormation``: in PlayOn Defense -> defense-formation.conf, Offense ->
   offense-formation.conf, Normal -> normal-formation.conf (:func:`playon_formation`).
3. ``updatePosition``: the formation is read at the ball's inertia point after
   ``min(1000, teammateReachCycle, opponentReachCycle, selfReachCycle)`` cycles
   (:func:`strategy_ball_point`), then every home x is capped at the offside line or,
   if a teammate reaches the ball within 50 cycles and further up, its trap point, minus
   1 m (:func:`strategy_max_x`) (:func:`strategy_position`, :func:`strategy_home_position`).

``Strategy::getPosition(unum)`` reads the table by ``roleNumber(unum)``; the role
numbers start as the identity and only ``exchangeRole`` changes them, which nothing in
HFO calls: a player's formation row is its uniform number.

The intercept-table values are ARGUMENTS everywhere (``self_min`` = selfReachCycle,
``mate_min`` = teammateReachCycle (teammates without self), ``opp_min`` =
opponentReachCycle, all as ``InterceptTable`` gives them; librcsc uses 1000 when there
is nobody): another module ports the intercept table.

World-model pieces Strategy needs and :mod:`hfo_sim.engine.world` does not have are
here too (they belong to librcsc's ``WorldModel``; move them to world.py if wanted):
the kickable-teammate/opponent flags, the ball velocity the agent believes (zeroed when
an opponent controls the ball), and the defense-line estimates, which librcsc smooths
with last cycle's value: call :func:`update_lines` once per cycle for every agent2d
player before its decision (``WorldModel::updateJustBeforeDecision``); the values live
in the player record (``our_defense_line_x``, ``their_defense_line_x``) and, as in HFO
where each agent is a process, carry over from one trial to the next.

``Strategy::get_normal_dash_power`` keeps a static recover mode (one per agent process):
``recover_mode`` in the player record.

Units: metres, cycles, dash power units; positions in the acting player's own frame
(its goal at x = -52.5), as librcsc sees them.

Ported:
- HFO src/strategy.cpp: Strategy::updateSituation, getFormation (PlayOn branch),
  updatePosition, getPosition/roleNumber, get_normal_dash_power
- librcsc rcsc/player/world_model.cpp: updateOurDefenseLine, updateTheirDefenseLine, updateOffsideLine
  (PlayOn), the opponent control effect of updateJustBeforeDecision
  (BallObject::setOpponentControlEffect)
- librcsc rcsc/player/ball_object.cpp: BallObject::inertiaPoint
"""

from __future__ import annotations


from hfo_sim.engine import params as P
from hfo_sim.engine.formation import (FORMATION_DEFENSE, FORMATION_NORMAL, FORMATION_OFFENSE,
                                      formation_position)
from hfo_sim.engine.geom import bound, inertia_n_step_point
from hfo_sim.engine.jit import kernel
from hfo_sim.engine.world import (ball_dist_from, exist_kickable_opponent, exist_kickable_teammate, is_kickable,
                                 is_opponent, is_teammate, opponent_goalie)

# --------------------------------------------------------------------------- constants of the source

# SituationType (strategy.h); only the PlayOn ones occur
SITUATION_NORMAL = 0
SITUATION_OFFENSE = 1
SITUATION_DEFENSE = 2
SITUATION_MARGIN = 2              # updateSituation: reach the ball this many cycles earlier

BALL_STEP_MAX = 1000              # updatePosition: ball_step = min(1000, reach cycles)
TRAP_STEP_MAX = 50                # updatePosition: a teammate's trap point counts if mate_step < 50
OFFSIDE_BUFFER = 1.0              # updatePosition: max_x -= 1.0

# get_normal_dash_power
RECOVER_ON_RATE = 0.5             # recover mode on below stamina_max * 0.5
RECOVER_OFF_RATE = 0.7            # ... off above stamina_max * 0.7
RECOVER_DASH_OFFSET = 25.0        # recover mode: stamina_inc_max * recovery - 25
DEFENSE_LINE_BALL_MARGIN = 20.0   # keep max power if behind our defense line and ball < line + 20
KICKABLE_MATE_BALL_DIST = 20.0    # kickable teammate and ball within 20 m: inc * 1.1
KICKABLE_MATE_INC_RATE = 1.1
OUR_BALL_X = 25.0                 # "opponent ball" branch (sic): ball.x > 25 ...
OUR_BALL_AHEAD = 10.0             # ... and ball.x > self.x + 10 ...
OUR_BALL_MARGIN = 6               # ... and self_min, mate_min < opp_min - 6
OUR_BALL_MIN_RATE = 0.1           # bound(max_dash_power * 0.1, inc * 0.5, max_dash_power)
OUR_BALL_INC_RATE = 0.5
NORMAL_INC_RATE = 1.7             # normal: min(inc * 1.7, max_dash_power)
CAPACITY_EMPTY = 1.0e-5           # StaminaModel::capacityIsEmpty: 0 <= capacity <= 1e-5

# WorldModel line estimates
LINE_JUMP = 13.0                  # a change beyond 13 m is taken at once
LINE_SMOOTH = 5.0                 # a change of 5..13 m moves the line by 1 m per cycle
LINE_STEP = 1.0
OPP_VEL_LOOKAHEAD_MAX = 0.8       # updateTheirDefenseLine: x += min(0.8, vel.x / player_decay)
OPP_BODY_FORWARD = 100.0          # ... else if |body| < 100 deg: x -= speed_rate * min(10, posCount - 1.5)
OPP_POS_COUNT_OFFSET = 1.5
OPP_POS_COUNT_MAX = 10.0
BALL_FAST_BACK_VX = -1.0          # speed_rate = player_speed_max * (0.8 if ball.vel.x < -1 else 0.25)
SPEED_RATE_FAST = 0.8
SPEED_RATE_SLOW = 0.25
NO_GOALIE_BALL_X = 20.0           # no opponent goalie and 20 < ball.x < their penalty line: first defender
FULL_TEAM = 11                    # "size() >= 11": never in HFO

OUR_PENALTY_LINE_X = -P.PENALTY_AREA_X     # ServerParam::ourPenaltyAreaLineX() = -36
THEIR_PENALTY_LINE_X = P.PENALTY_AREA_X    # theirPenaltyAreaLineX() = 36


# --------------------------------------------------------------------------- world model

@kernel
def wm_ball_velocity(f, k):
    """The ball velocity in k's world model: zero when an opponent can kick it and k cannot.

    WorldModel::updateJustBeforeDecision (2008-04-18 block): if existKickableOpponent and
    not self().isKickable(), BallObject::setOpponentControlEffect sets the believed
    velocity to 0. Everything computed after it that cycle sees that velocity: the line
    estimates, the intercept table (WorldModel::updateInterceptTable runs at the end of
    updateJustBeforeDecision), Strategy and the behaviours.
    """
    if exist_kickable_opponent(f, k) and not is_kickable(f, k):
        return 0.0, 0.0
    return f.ball.vx, f.ball.vy


@kernel
def wm_ball_inertia_point(f, k, n_step):
    """BallObject::inertiaPoint(n_step) with k's believed ball velocity (:func:`wm_ball_velocity`)."""
    vx, vy = wm_ball_velocity(f, k)
    return inertia_n_step_point(f.ball.x, f.ball.y, vx, vy, n_step, P.BALL_DECAY)


@kernel
def _smooth_line(new_line, old_line, n_players, toward_goal):
    """The 'consider old line' step of updateOurDefenseLine (``toward_goal``) / updateTheirDefenseLine.

    Our defense line moving up (+x), or their defense line moving back (-x), by more than
    13 m is taken at once, by more than 5 m moves only 1 m from last cycle's value;
    other changes, and any change when the team has 11 players, are taken as they are.
    """
    if n_players >= FULL_TEAM:
        return new_line
    if toward_goal:   # our defense line: moving up (+x) is smoothed
        if new_line > old_line + LINE_JUMP:
            return new_line
        if new_line > old_line + LINE_SMOOTH:
            return old_line + LINE_STEP
        return new_line
    if new_line < old_line - LINE_JUMP:   # their defense line: moving back (-x) is smoothed
        return new_line
    if new_line < old_line - LINE_SMOOTH:
        return old_line - LINE_STEP
    return new_line


@kernel
def update_our_defense_line(f, k):
    """WorldModel::updateOurDefenseLine for player k; stores and returns ourDefenseLineX.

    The second-lowest x among k's team (k included) below 0 (0 when fewer than two are);
    without a goalie in the team, the lowest if it is beyond our penalty line (-36);
    smoothed with last cycle's value (:func:`_smooth_line`); the ball's x if the ball is
    behind. No heard defense line (no communication).
    """
    p = f.pl[k]
    first = 0.0
    second = 0.0
    n = 0
    goalie = False
    for j in range(f.pl.shape[0]):
        if j != k and not is_teammate(f, k, j):
            continue
        n += 1
        if f.pl[j].goalie:
            goalie = True
        x = f.pl[j].x
        if x < second:
            second = x
            if second < first:
                first, second = second, first
    new_line = second
    if not goalie and first > OUR_PENALTY_LINE_X:
        new_line = first
    new_line = _smooth_line(new_line, p.our_defense_line_x, n, True)
    if f.ball.x < new_line:
        new_line = f.ball.x
    p.our_defense_line_x = new_line
    return new_line


@kernel
def update_their_defense_line(f, k):
    """WorldModel::updateTheirDefenseLine + updateOffsideLine (PlayOn) for player k; stores and returns offsideLineX.

    Each opponent's x is pushed forward by min(0.8, vel.x / player_decay) if it moves
    forward (vel.x > 0), else -- fullstate: bodyCount 0, posCount 0 -- by
    1.5 * speed_rate if its body faces forward (|body| < 100 deg): the source subtracts
    speed_rate * min(10, posCount - 1.5) with posCount 0, a quirk kept. speed_rate is
    player_speed_max * 0.8 if the believed ball velocity x < -1, else * 0.25. The line is
    the second-highest of these above 0; without an opponent goalie and 20 < ball.x < 36,
    the highest if it is below 36; smoothed with last cycle's value; at least 0; at least
    the believed next ball x (ball + velocity). No heard offside line.
    """
    p = f.pl[k]
    bvx, bvy = wm_ball_velocity(f, k)
    speed_rate = P.PLAYER_SPEED_MAX * (SPEED_RATE_FAST if bvx < BALL_FAST_BACK_VX else SPEED_RATE_SLOW)
    first = 0.0
    second = 0.0
    n = 0
    for j in range(f.pl.shape[0]):
        if not is_opponent(f, k, j):
            continue
        n += 1
        o = f.pl[j]
        x = o.x
        if o.vx > 0.0:
            x += min(OPP_VEL_LOOKAHEAD_MAX, o.vx / P.PLAYER_DECAY)
        elif abs(o.body) < OPP_BODY_FORWARD:
            x -= speed_rate * min(OPP_POS_COUNT_MAX, 0.0 - OPP_POS_COUNT_OFFSET)
        # else: x -= speed_rate * min(10, posCount) = x
        if x > second:
            second = x
            if second > first:
                first, second = second, first
    new_line = second
    if opponent_goalie(f, k) < 0:
        if NO_GOALIE_BALL_X < f.ball.x < THEIR_PENALTY_LINE_X:
            if first < THEIR_PENALTY_LINE_X:
                new_line = first
    new_line = _smooth_line(new_line, p.their_defense_line_x, n, False)
    if new_line < 0.0:
        new_line = 0.0
    next_x = f.ball.x + bvx
    if next_x > new_line:
        new_line = next_x
    p.their_defense_line_x = new_line
    return new_line


@kernel
def update_lines(f, k):
    """The line updates of WorldModel::updateJustBeforeDecision for player k, once per cycle before its decision.

    Returns (ourDefenseLineX, offsideLineX) and stores them in the player record.
    """
    our = update_our_defense_line(f, k)
    off = update_their_defense_line(f, k)
    return our, off


# --------------------------------------------------------------------------- Strategy

@kernel
def update_situation(self_min, mate_min, opp_min):
    """Strategy::updateSituation in PlayOn: SITUATION_DEFENSE / OFFENSE / NORMAL from the reach cycles."""
    our_min = min(self_min, mate_min)
    if opp_min <= our_min - SITUATION_MARGIN:
        return SITUATION_DEFENSE
    if our_min <= opp_min - SITUATION_MARGIN:
        return SITUATION_OFFENSE
    return SITUATION_NORMAL


@kernel
def playon_formation(situation):
    """Strategy::getFormation in PlayOn: the formation id (hfo_sim.engine.formation FORMATION_*) of a situation."""
    if situation == SITUATION_DEFENSE:
        return FORMATION_DEFENSE
    if situation == SITUATION_OFFENSE:
        return FORMATION_OFFENSE
    return FORMATION_NORMAL


@kernel
def strategy_ball_step(self_min, mate_min, opp_min):
    """Strategy::updatePosition (PlayOn): ball_step = min(1000, teammateReachCycle, opponentReachCycle, selfReachCycle)."""
    return min(min(min(BALL_STEP_MAX, mate_min), opp_min), self_min)


@kernel
def strategy_ball_point(f, k, self_min, mate_min, opp_min):
    """Strategy::updatePosition: the ball point the formation is read at, wm.ball().inertiaPoint(ball_step).

    With k's believed ball velocity (zero if an opponent controls the ball and k cannot
    kick it, :func:`wm_ball_velocity`). No clamping of the point to the pitch: the source
    does none (the formation's triangulation covers the pitch, points beyond it take the
    nearest sample).
    """
    return wm_ball_inertia_point(f, k, strategy_ball_step(self_min, mate_min, opp_min))


@kernel
def strategy_max_x(f, k, mate_min):
    """Strategy::updatePosition's offside cap (use_offside is on in HFO): home x is at most this.

    max(offsideLineX, the ball's inertia point x after teammateReachCycle cycles when that
    is < 50) - 1. offsideLineX is the value :func:`update_lines` stored this cycle.
    """
    max_x = f.pl[k].their_defense_line_x
    if mate_min < TRAP_STEP_MAX:
        tx, ty = wm_ball_inertia_point(f, k, mate_min)
        if tx > max_x:
            max_x = tx
    return max_x - OFFSIDE_BUFFER


@kernel
def strategy_position(f, k, fid, ball_x, ball_y, max_x):
    """Strategy::getPosition(self unum) after updatePosition: the home position of player k.

    The formation ``fid`` read at (ball_x, ball_y) for the row roleNumber(unum) = unum,
    then x capped at ``max_x`` (:func:`strategy_max_x`).
    """
    x, y = formation_position(fid, f.pl[k].unum, ball_x, ball_y)
    if x > max_x:
        x = max_x
    return x, y


@kernel
def strategy_home_position(f, k, self_min, mate_min, opp_min):
    """Strategy::update then getPosition(unum) in PlayOn: (x, y, formation id) for player k.

    Needs this cycle's :func:`update_lines` (the offside line) already done.
    """
    fid = playon_formation(update_situation(self_min, mate_min, opp_min))
    bx, by = strategy_ball_point(f, k, self_min, mate_min, opp_min)
    x, y = strategy_position(f, k, fid, bx, by, strategy_max_x(f, k, mate_min))
    return x, y, fid


@kernel
def get_normal_dash_power(f, k, self_min, mate_min, opp_min):
    """Strategy::get_normal_dash_power (HFO src/strategy.cpp): the dash power of Bhv_BasicMove for player k.

    - stamina capacity empty (0 <= capacity <= 1e-5): min(100, stamina + extra_stamina),
      the recover mode untouched;
    - recover mode (kept in the record): on below stamina 4000, off above 5600;
    - inc = stamina_inc_max * recovery (45 * recovery); then the first that applies:
      behind our defense line (ourDefenseLineX > self.x) with the ball below the line
      + 20: 100; recover mode: max(0, inc - 25); a kickable teammate and the ball
      within 20 m: min(inc * 1.1, 100); beyond the offside line (self.x > offsideLineX):
      100; ball.x > 25, ball.x > self.x + 10, self_min < opp_min - 6 and
      mate_min < opp_min - 6: bound(10, inc * 0.5, 100); else min(inc * 1.7, 100).

    The lines are the record's values from this cycle's :func:`update_lines`.
    """
    p = f.pl[k]
    if 0.0 <= p.capacity <= CAPACITY_EMPTY:
        return min(P.MAX_DASH_POWER, p.stamina + P.EXTRA_STAMINA)
    if p.stamina < P.STAMINA_MAX * RECOVER_ON_RATE:
        p.recover_mode = True
    elif p.stamina > P.STAMINA_MAX * RECOVER_OFF_RATE:
        p.recover_mode = False
    my_inc = P.STAMINA_INC_MAX * p.recovery
    if p.our_defense_line_x > p.x and f.ball.x < p.our_defense_line_x + DEFENSE_LINE_BALL_MARGIN:
        return P.MAX_DASH_POWER
    if p.recover_mode:
        power = my_inc - RECOVER_DASH_OFFSET
        return 0.0 if power < 0.0 else power
    if exist_kickable_teammate(f, k) and ball_dist_from(f, k) < KICKABLE_MATE_BALL_DIST:
        return min(my_inc * KICKABLE_MATE_INC_RATE, P.MAX_DASH_POWER)
    if p.x > p.their_defense_line_x:
        return P.MAX_DASH_POWER
    if (f.ball.x > OUR_BALL_X and f.ball.x > p.x + OUR_BALL_AHEAD
            and self_min < opp_min - OUR_BALL_MARGIN and mate_min < opp_min - OUR_BALL_MARGIN):
        return bound(P.MAX_DASH_POWER * OUR_BALL_MIN_RATE, my_inc * OUR_BALL_INC_RATE, P.MAX_DASH_POWER)
    return min(my_inc * NORMAL_INC_RATE, P.MAX_DASH_POWER)
