"""The default goalkeeper: a Python rendering of the agent2d "base" goalie HFO ships.

The HFO platform (Hausknecht et al., 2016) defends with the goalie of the agent2d
base team (Akiyama): ``Bhv_GoalieChaseBall`` when the ball is dangerous, else
``Bhv_GoalieBasicMove``. :class:`Agent2DKeeper` follows SPEC section 2, every cycle
in this order:

1. **Catch** when ``view.catchable``.
2. **Clear** when the ball is kickable (and not catchable): kick at 3.0 m/cycle away
   from goal, toward the ball's touch line or upfield, along the course that
   passes farthest (in angle) from the attackers.
3. **Chase** when the ball is dangerous, with agent2d's rules:

   - *danger area*: the next ball position ``p + v`` lies within 8 m of the goal
     line (x > 44.5) with ``|y| < 7.01 + 3``. The keeper chases unless an
     attacker reaches the ball more than 3 cycles sooner and within 6 cycles
     (it always chases a ball within 3 m that it reaches within 3 cycles);
   - *shot*: the ball's ray crosses the goal line with ``|y| < 7.01 + 2``, the
     ball is within 12.5 m of the goal line and ``|y| < 15``, moves faster than
     0.5 m/cycle and would roll to within 2 m of the goal line, and no attacker
     can kick it. The keeper goes to its intercept point if it reaches the ball
     (catch reach 1.3 m) before the ball crosses the line and before every
     attacker; if it cannot, it slides across to block the ray at its own x
     (agent2d's "go to catch point" on the defend line).

   The chase target is the ball's inertia point ``p_k = p + v (1 - 0.94**k) / 0.06``
   at the keeper's earliest reach cycle ``k``: the first ``k`` with
   ``|p_k - keeper| <= 1.0 k + 1.3`` (keeper top speed about 1.0 m/cycle).
   An attacker reaches the ball at the first ``k`` with ``|p_k - attacker| <= 1.0 k + 1.085``.
4. **Position** (agent2d's basic move): predict the ball up to 5 cycles ahead (fewer
   if an attacker reaches it sooner), draw the line from that point to the base
   point (59.5, 0), 7 m behind the goal centre, and stand where it crosses
   x = 49.8 with ``|y| <= 6.51``. For a wide, dangerous ball (``|y| > 10`` and
   x > 42) stand at the near post, (51.5, +-7.01).

Units: metres, cycles, metres per cycle; global coordinates, the goal at x = 52.5.
The keeper is deterministic (its ``rng`` is kept but never drawn from) and its
``act`` does plain float arithmetic: no numpy calls beyond reading the view.
"""

from __future__ import annotations

import math

from hfo_sim.constants import (BALL_DECAY, CATCHABLE_AREA, GOAL_HALF_WIDTH, KICKABLE_DISTANCE,
                               PITCH_HALF_LENGTH)
from scripted_keeper.base import Catch, Kick, KeeperView, Move

#: Cycles the chase searches ahead (a 3.0 m/cycle kick has run 42 m after 30 cycles).
CHASE_HORIZON = 30
#: Cycles the positioning predicts ahead (SPEC section 2).
POSITION_HORIZON = 5
#: Keeper and attacker running speed assumed by the reach tests, m/cycle.
RUN_SPEED = 1.0
#: Base point of the positioning line, 7 m behind the goal centre.
BASE_POINT_X = PITCH_HALF_LENGTH + 7.0
#: The x the keeper positions on, and the largest |y| it stands at there.
POSITION_LINE_X = 49.8
POSITION_MAX_Y = GOAL_HALF_WIDTH - 0.5           # 6.51
#: Near-post stand for wide dangerous balls.
POST_STAND_X = 51.5
POST_STAND_Y = GOAL_HALF_WIDTH                   # 7.01
WIDE_BALL_Y = 10.0
WIDE_BALL_X = 42.0
#: Danger area: next ball position within this of the goal line, |y| below DANGER_Y.
DANGER_DEPTH = 8.0
DANGER_Y = GOAL_HALF_WIDTH + 3.0
#: Shot test (agent2d is_ball_shoot_moving).
SHOT_MOUTH_Y = GOAL_HALF_WIDTH + 2.0
SHOT_DEPTH = 12.5
SHOT_MAX_Y = 15.0
SHOT_MIN_SPEED = 0.5
SHOT_END_MARGIN = 2.0
#: Clearing kick speed (m/cycle) and the distance (m) to the point the kick aims at.
CLEAR_SPEED = 3.0
CLEAR_DISTANCE = 20.0

_GOAL_X = PITCH_HALF_LENGTH
_CATCH_REACH = CATCHABLE_AREA
_KICK_REACH = KICKABLE_DISTANCE
_DANGER_X = _GOAL_X - DANGER_DEPTH
_SHOT_X = _GOAL_X - SHOT_DEPTH
_SHOT_END_X = _GOAL_X - SHOT_END_MARGIN
_INV_1_MINUS_DECAY = 1.0 / (1.0 - BALL_DECAY)

#: TRAVEL[k] = (1 - 0.94**k) / 0.06: the ball's displacement after k cycles per unit velocity.
TRAVEL = tuple((1.0 - BALL_DECAY ** k) / (1.0 - BALL_DECAY) for k in range(CHASE_HORIZON + 1))

#: (RUN_SPEED k + reach)**2 for the attackers' kick reach and the keeper's catch reach.
_KICK_REACH2 = tuple((RUN_SPEED * k + _KICK_REACH) ** 2 for k in range(CHASE_HORIZON + 1))
_CATCH_REACH2 = tuple((RUN_SPEED * k + _CATCH_REACH) ** 2 for k in range(CHASE_HORIZON + 1))

_CATCH = Catch()
#: Clearing courses tried, radians from +x (100-180 degrees, mirrored to the other side).
_CLEAR_ANGLES = tuple(math.radians(a) for a in (100.0, 115.0, 130.0, 145.0, 160.0, 180.0))


def attacker_reach_cycle(attackers, bx: float, by: float, vx: float, vy: float, kmax: int) -> int:
    """Earliest cycle k in [0, kmax] at which some attacker can kick the ball, else kmax + 1.

    ``attackers`` is a sequence of (x, y) pairs; an attacker reaches the ball at the
    first k with ``|p_k - attacker| <= RUN_SPEED * k + KICKABLE_DISTANCE``.
    """
    # k = 0 for everyone first: the common case is an attacker with the ball at its feet
    for ax, ay in attackers:
        dx = bx - ax
        dy = by - ay
        if dx * dx + dy * dy <= _KICK_REACH2[0]:
            return 0
    best = kmax + 1
    speed = math.sqrt(vx * vx + vy * vy)
    for ax, ay in attackers:
        if best <= 1:
            break
        # farther than the ball and the attacker together can run before cycle `best`: cannot reach it
        dx = bx - ax
        dy = by - ay
        bound = RUN_SPEED * (best - 1) + _KICK_REACH + speed * TRAVEL[best - 1]
        if dx * dx + dy * dy > bound * bound:
            continue
        for k in range(1, best):
            t = TRAVEL[k]
            dx = bx + vx * t - ax
            dy = by + vy * t - ay
            if dx * dx + dy * dy <= _KICK_REACH2[k]:
                best = k
                break
    return best


def keeper_reach_cycle(kx: float, ky: float, bx: float, by: float, vx: float, vy: float,
                       kmax: int, stop_at_goal_line: bool) -> int:
    """Earliest cycle k in [1, kmax] at which the keeper at (kx, ky) can catch the ball, else kmax + 1.

    The keeper reaches the ball at the first k with ``|p_k - keeper| <= RUN_SPEED * k + 1.3``.
    With ``stop_at_goal_line`` the search ends once the ball has crossed x = 52.5.
    """
    for k in range(1, kmax + 1):
        t = TRAVEL[k]
        px = bx + vx * t
        if stop_at_goal_line and px > _GOAL_X:
            return kmax + 1
        dx = px - kx
        dy = by + vy * t - ky
        if dx * dx + dy * dy <= _CATCH_REACH2[k]:
            return k
    return kmax + 1


def is_shot(bx: float, by: float, vx: float, vy: float) -> bool:
    """True when a free ball at (bx, by) moving (vx, vy) is a shot into the goal mouth (agent2d's test)."""
    if vx <= 0.0 or bx < _SHOT_X or abs(by) > SHOT_MAX_Y:
        return False
    if vx * vx + vy * vy <= SHOT_MIN_SPEED * SHOT_MIN_SPEED:
        return False
    if bx + vx * _INV_1_MINUS_DECAY < _SHOT_END_X:       # rolls out before the goal
        return False
    y_at_line = by + vy * (_GOAL_X - bx) / vx
    return abs(y_at_line) < SHOT_MOUTH_Y


def clear_course(bx: float, by: float, attackers) -> float:
    """The clearing course (radians from +x) away from goal that passes farthest from the attackers.

    Courses run from 100 to 180 degrees toward the ball's touch line (the side of
    ``by``; +y when ``by == 0``) and mirrored to the other side; only courses that
    move the ball away from the goal centre (negative component toward it) count,
    so a clearance never crosses the goal mouth. Each course scores
    its smallest angular clearance from the attackers' bearings (seen from the
    ball, capped at 60 degrees); the ball's own side wins ties (+0.05 rad bonus).
    """
    side = -1.0 if by < 0.0 else 1.0
    best_course = math.pi
    best_score = -1.0
    cap = math.radians(60.0)
    gx = _GOAL_X - bx
    gy = -by
    for mirror, bonus in ((side, 0.05), (-side, 0.0)):
        for a in _CLEAR_ANGLES:
            course = mirror * a
            if gx * math.cos(course) + gy * math.sin(course) >= 0.0:
                continue                                    # would not move away from the goal centre
            clearance = cap
            for ax, ay in attackers:
                bearing = math.atan2(ay - by, ax - bx)
                diff = abs((course - bearing + math.pi) % (2.0 * math.pi) - math.pi)
                if diff < clearance:
                    clearance = diff
            score = clearance + bonus
            if score > best_score:
                best_score = score
                best_course = course
    return best_course


class Agent2DKeeper:
    """The agent2d "base" goalie of the HFO platform (catch, clear, chase, position); see the module docstring."""

    name = "agent2d"

    def __init__(self) -> None:
        self.rng = None

    def reset(self, rng) -> None:
        """Start a trial. The keeper is deterministic; ``rng`` is kept for interface symmetry only."""
        self.rng = rng

    def act(self, view: KeeperView):
        """The keeper's command for this cycle (Catch, Kick or Move)."""
        if view.catchable:
            return _CATCH
        bx, by = view.ball_position.tolist()
        attackers = view.attackers.tolist()
        if view.kickable:
            course = clear_course(bx, by, attackers)
            x = bx + CLEAR_DISTANCE * math.cos(course)
            y = by + CLEAR_DISTANCE * math.sin(course)
            return Kick(x, y, CLEAR_SPEED)
        vx, vy = view.ball_velocity.tolist()
        kx, ky = view.position.tolist()

        # 3. chase a dangerous ball (attackers are searched only as far as the decision needs)
        if bx + vx > _DANGER_X and abs(by + vy) < DANGER_Y:
            self_min = keeper_reach_cycle(kx, ky, bx, by, vx, vy, CHASE_HORIZON, True)
            if self_min <= CHASE_HORIZON:
                dx = bx - kx
                dy = by - ky
                if dx * dx + dy * dy < 9.0 and self_min <= 3:
                    t = TRAVEL[self_min]
                    return Move(bx + vx * t, by + vy * t)
                # give way only to an attacker more than 3 cycles sooner and within 6 cycles
                kmax = self_min - 4 if self_min < 11 else 6
                if kmax < 0 or attacker_reach_cycle(attackers, bx, by, vx, vy, kmax) > kmax:
                    t = TRAVEL[self_min]
                    return Move(bx + vx * t, by + vy * t)
            elif is_shot(bx, by, vx, vy) and attacker_reach_cycle(attackers, bx, by, vx, vy, 0) > 0:
                return self._slide(kx, ky, bx, by, vx, vy)
        elif is_shot(bx, by, vx, vy) and attacker_reach_cycle(attackers, bx, by, vx, vy, 0) > 0:
            self_min = keeper_reach_cycle(kx, ky, bx, by, vx, vy, CHASE_HORIZON, True)
            if self_min > CHASE_HORIZON:
                return self._slide(kx, ky, bx, by, vx, vy)
            if attacker_reach_cycle(attackers, bx, by, vx, vy, self_min) > self_min:
                t = TRAVEL[self_min]
                return Move(bx + vx * t, by + vy * t)

        # 4. position between the ball and the base point
        k = attacker_reach_cycle(attackers, bx, by, vx, vy, POSITION_HORIZON)
        if k > POSITION_HORIZON:
            k = POSITION_HORIZON
        t = TRAVEL[k]
        px = bx + vx * t
        py = by + vy * t
        return Move(*position_point(px, py))

    @staticmethod
    def _slide(kx: float, ky: float, bx: float, by: float, vx: float, vy: float) -> Move:
        """Block the ray of a shot the keeper cannot catch in time: go to where it crosses the keeper's x."""
        x = kx if kx < _GOAL_X - 0.3 else _GOAL_X - 0.3
        if vx > 1e-9 and bx < x:
            y = by + vy * (x - bx) / vx
        else:
            y = by
        lim = GOAL_HALF_WIDTH
        if y > lim:
            y = lim
        elif y < -lim:
            y = -lim
        return Move(x, y)


def position_point(px: float, py: float) -> tuple[float, float]:
    """Where the keeper stands for a (predicted) ball at (px, py): SPEC section 2, step 4.

    The crossing of the line from the ball to (59.5, 0) with x = 49.8, ``|y|``
    clamped to 6.51; (51.5, +-7.01) for a wide dangerous ball (``|py| > 10``, ``px > 42``).
    """
    if py > WIDE_BALL_Y or py < -WIDE_BALL_Y:
        if px > WIDE_BALL_X:
            return POST_STAND_X, (POST_STAND_Y if py > 0.0 else -POST_STAND_Y)
    dx = BASE_POINT_X - px
    if dx > 1e-9:
        y = py * (BASE_POINT_X - POSITION_LINE_X) / dx
    else:
        y = py
    if y > POSITION_MAX_Y:
        y = POSITION_MAX_Y
    elif y < -POSITION_MAX_Y:
        y = -POSITION_MAX_Y
    return POSITION_LINE_X, y


def benchmark_act(n_calls: int = 20000, game_trials: int = 100, seed: int = 0) -> dict:
    """Time the keepers' ``act`` (microseconds per call; target under 5 for Agent2DKeeper).

    ``agent2d_act_<situation>_us``: one hand-set view (positioning, free ball, shot,
    danger area) called ``n_calls`` times. ``<keeper>_act_game_us``: every view of
    ``game_trials`` HFOGame trials (3 attackers, random ball policy, seeded),
    recorded once and replayed to each keeper (Agent2DKeeper, LineKeeper, StaticKeeper).
    """
    import time

    import numpy as np

    from hfo_sim.game import HFOGame
    from hfo_sim.policies import random_ball_policy
    from scripted_keeper.simple import LineKeeper, StaticKeeper

    keeper = Agent2DKeeper()
    keeper.reset(np.random.default_rng(seed))
    situations = {
        "position": ((49.8, 0.0), (30.0, 10.0), (0.4, -0.2)),
        "free_ball": ((49.8, 2.0), (20.0, -8.0), (1.2, 0.5)),
        "shot": ((49.8, 0.0), (41.0, 5.0), (2.5, -0.3)),
        "danger": ((49.8, 0.0), (46.0, 3.0), (0.2, 0.0)),
    }
    attackers = np.array([[30.5, 10.0], [38.0, -6.0], [25.0, 0.0]])
    out = {}
    total = 0.0
    for label, (pos, ball, vel) in situations.items():
        view = KeeperView(position=np.array(pos), ball_position=np.array(ball),
                          ball_velocity=np.array(vel), attackers=attackers,
                          attacker_velocities=np.zeros((3, 2)))
        act = keeper.act
        start = time.perf_counter()
        for _ in range(n_calls):
            act(view)
        us = (time.perf_counter() - start) / n_calls * 1e6
        out[f"agent2d_act_{label}_us"] = us
        total += us
    out["agent2d_act_us"] = total / len(situations)

    # views of real trials, recorded once
    recorded = []

    class _Recorder(Agent2DKeeper):
        def act(self, v):
            recorded.append(KeeperView(v.cycle, v.position.copy(), v.velocity.copy(), v.ball_position.copy(),
                                       v.ball_velocity.copy(), v.attackers.copy(),
                                       v.attacker_velocities.copy(), v.kickable, v.catchable))
            return Agent2DKeeper.act(self, v)

    game = HFOGame(offense=3, keeper=_Recorder(), seed=seed)
    rng = np.random.default_rng(seed)
    for trial in range(game_trials):
        game.reset(seed + trial)
        while not game.done:
            dec = game.deciders()
            game.step([int(random_ball_policy(game.observation(i), rng)) for i in dec])
    out["game_views"] = len(recorded)
    for k in (Agent2DKeeper(), LineKeeper(), StaticKeeper()):
        k.reset(np.random.default_rng(seed))
        act = k.act
        start = time.perf_counter()
        for v in recorded:
            act(v)
        out[f"{k.name}_act_game_us"] = (time.perf_counter() - start) / max(len(recorded), 1) * 1e6
    return out
