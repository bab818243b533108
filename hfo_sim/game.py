"""HFOGame: Half Field Offense trials on a pymunk field (SPEC sections 1-2; docs/architecture.md).

Units: metres, cycles (1 cycle = 100 ms), speeds in m/cycle. The offense
(1-4 attackers, indices 0..n-1) attacks the goal at x = +52.5 against one
goalkeeper (a ``scripted_keeper`` object, by default ``Agent2DKeeper``).

A trial (SPEC section 1): the reset distribution of the HFO platform
(Hausknecht et al., 2016), then cycles of physics (:mod:`hfo_sim.physics`);
after every cycle the end checks run in the order GOAL, OUT_OF_BOUNDS,
CAPTURED_BY_DEFENSE, OUT_OF_TIME. Learners decide only when they can kick and
their ball macro-action has ended (:meth:`HFOGame.deciders`); between
decisions the attackers play the automatic behaviours of :mod:`hfo_sim.attackers`.

Choices where the reference platform is silent or differs (documented here):

- ``untouched_time``: the count restarts in every cycle where an attacker kicks
  or ends the cycle with the ball within its kickable distance.
- A trial ends OUT_OF_TIME when ``episode_cycles`` reaches ``frames_per_trial``,
  so it never runs longer than ``frames_per_trial`` cycles.
- GOAL: at the end of a cycle the ball centre is beyond x = 52.5 with
  ``|y| < 7.01`` (inside the goal). The net is 2.44 m deep and a ball moves at
  most 3.0 m in a cycle, so it cannot enter and bounce back out within one cycle.
- Catch: a ``Catch`` succeeds when the ball centre is within CATCHABLE_AREA
  (1.3 m) of the keeper's centre, the keeper's centre is inside its penalty area
  and no Catch was tried in the previous CATCH_BAN_CYCLES (5) cycles
  (``scripted_keeper.base``). A caught ball stops; the trial ends CAPTURED_BY_DEFENSE.
- "Offense on ball": a random attacker starts behind the ball (smaller x) with
  0.1 m between the surfaces (centres 0.485 m apart), so the bodies do not overlap.
- Commands are applied in index order, the keeper's last; kicks of several
  players in one cycle add up (as in the rcssserver), then the ball speed is capped.
- ``kicks`` holds ``(kicker, action, dvx, dvy)``: the velocity change (m/cycle)
  each kick of the last cycle gave the ball (action: the attacker's current
  macro-action, MOVE for raw ``simulate_cycle`` kicks; None for the keeper).
- After the pymunk sub-steps, speeds are capped again (ball 3.0, players 1.05;
  a ball squeezed between bodies can leave a contact faster; ``speed_clips``
  counts it), and a ball left more than 1 cm inside a player is moved out along
  the centre line to touching (discrete contacts leave some overlap; the
  rcssserver also moves colliding bodies apart; ``overlap_fixes`` counts it).
- Noise (``deterministic=False``): per cycle, uniform per axis, of half-width
  0.05*|v| on the ball velocity, 0.1*|v| on each player's velocity and
  0.1*|dv| on each kick's velocity change (rcssserver's ball_rand, player_rand,
  kick_rand), drawn from the game's Generator.

Determinism: every draw comes from the game's ``numpy.random.Generator``
(seeded by ``seed`` and re-seeded by ``reset(seed)``); the keeper receives a
Generator spawned from it at every reset. The pymunk space is rebuilt at each
reset so no contact cache survives between trials.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from pymunk._chipmunk import lib as _cp

from hfo_sim import attackers as _att
from hfo_sim.constants import (
    BALL_DECAY, BALL_RADIUS, BALL_RAND, BALL_SPEED_MAX, CAPTURE_HOLD_CYCLES, CATCH_BAN_CYCLES,
    CATCHABLE_AREA, FIELD_X_MIN, GOAL_HALF_WIDTH, KICK_RAND, KICKABLE_DISTANCE,
    OFFENSE_ON_BALL_GAP, PENALTY_AREA_HALF_WIDTH, PENALTY_AREA_X, PITCH_HALF_LENGTH,
    PITCH_HALF_WIDTH, PLAYER_DECAY, PLAYER_RADIUS, PLAYER_SPEED_MAX, PLAYER_RAND, RESET_BALL_X, RESET_BALL_Y,
    RESET_CLAMP_X, RESET_CLAMP_Y, RESET_OFFSETS, RESET_SCALE, REWARD, Action, Status,
)
from hfo_sim.features import hfo_features
from hfo_sim.physics import Field, dash_velocity, kick_effectiveness, kick_velocity_change, substeps_for
from scripted_keeper.base import Kick, KeeperError, KeeperView, Move, check_command, keeper_name

__all__ = ["HFOGame", "KeeperError"]

_KICK2 = KICKABLE_DISTANCE * KICKABLE_DISTANCE
_CATCH2 = CATCHABLE_AREA * CATCHABLE_AREA
_BSPEED2 = BALL_SPEED_MAX * BALL_SPEED_MAX
_TOUCH = BALL_RADIUS + PLAYER_RADIUS              # ball centre to player centre when touching
_TOUCH2 = (_TOUCH - 0.01) ** 2                    # deeper than 1 cm counts as overlapping
_PSPEED2 = PLAYER_SPEED_MAX * PLAYER_SPEED_MAX
_GX = PITCH_HALF_LENGTH
_GW = GOAL_HALF_WIDTH
_HW = PITCH_HALF_WIDTH
_MOVE = Action.MOVE
_ACTIONS = tuple(Action)


def _check_int(name: str, v, lo: int, hi: int | None = None) -> int:
    if isinstance(v, bool) or not isinstance(v, (int, np.integer)):
        raise TypeError(f"{name} must be an int, got {type(v).__name__}")
    v = int(v)
    if v < lo or (hi is not None and v > hi):
        allowed = f">= {lo}" if hi is None else f"in [{lo}, {hi}]"
        raise ValueError(f"{name} must be {allowed}, got {v}")
    return v


def _check_seed(seed):
    if seed is None:
        return None
    return _check_int("seed", seed, 0)


class HFOGame:
    """Half Field Offense: ``offense`` attackers against one keeper (the domain core of docs/architecture.md).

    Read-only state mirrors (plain floats/lists, updated every cycle, used by
    :mod:`hfo_sim.attackers`): ``bx, by, bvx, bvy`` (ball), ``px, py, vx, vy, hx, hy``
    (players' positions, velocities, unit headings; index n is the keeper) and
    ``kick_ok`` (ball within kickable distance of player j at the end of the last cycle).
    Velocities are those of the next cycle's motion (already decayed).
    """

    def __init__(self, offense: int = 3, keeper=None, frames_per_trial: int = 200, untouched_time: int = 100,
                 deterministic: bool = True, offense_on_ball: bool = False, seed: int | None = None):
        self.n_agents = _check_int("offense", offense, 1, 4)
        self.n_actions = 4
        self.frames_per_trial = _check_int("frames_per_trial", frames_per_trial, 1)
        self.untouched_time = _check_int("untouched_time", untouched_time, 1)
        if not isinstance(deterministic, bool):
            raise TypeError(f"deterministic must be a bool, got {type(deterministic).__name__}")
        if not isinstance(offense_on_ball, bool):
            raise TypeError(f"offense_on_ball must be a bool, got {type(offense_on_ball).__name__}")
        self.deterministic = deterministic
        self.offense_on_ball = offense_on_ball
        self._rng = np.random.default_rng(_check_seed(seed))
        if keeper is None:
            from scripted_keeper.agent2d import Agent2DKeeper
            keeper = Agent2DKeeper()
        if not callable(getattr(keeper, "act", None)) or not callable(getattr(keeper, "reset", None)):
            raise TypeError(f"keeper must have act(view) and reset(rng) methods, got {type(keeper).__name__}")
        self.keeper = keeper
        self.keeper_name = keeper_name(keeper)
        n = self.n_agents
        self._view = KeeperView(attackers=np.zeros((n, 2)), attacker_velocities=np.zeros((n, 2)))
        self.cycle_hook = None
        self.kicks: list = []
        self.current_action: list = [_MOVE] * n
        self._kicks_done = [0] * n
        self._waste = [False] * n
        self._kicked = [False] * n
        self._cmds: list = [None] * n
        self._att_xy = np.zeros((n, 2))
        self._opp_xy = np.zeros((1, 2))
        self._obs_stamp = -1
        self._stamp = 0
        m = n + 1
        self.px = [0.0] * m
        self.py = [0.0] * m
        self.vx = [0.0] * m
        self.vy = [0.0] * m
        self.hx = [1.0] * m
        self.hy = [0.0] * m
        self.kick_ok = [False] * m
        self.bx = self.by = self.bvx = self.bvy = 0.0
        self.field: Field | None = None
        self.done = True
        self.status = Status.IN_GAME
        self.reward = 0.0
        self.episode_cycles = 0
        self.last_substeps = 0
        self.speed_clips = 0       # cycles in which a collision pushed the ball past 3.0 (then capped)
        self.overlap_fixes = 0     # times a ball left inside a player was moved out to touching
        self._untouched = 0
        self._hold = 0
        self._last_catch_try = -10 ** 9
        self._caught = False

    # ------------------------------------------------------------------ setup
    def _place(self, ball, ball_vel, att, keeper_pos, att_vel, keeper_vel) -> None:
        n = self.n_agents
        self.field = Field(n + 1)
        self.bx, self.by = float(ball[0]), float(ball[1])
        self.bvx, self.bvy = float(ball_vel[0]), float(ball_vel[1])
        self.field.ball.position = (self.bx, self.by)
        for j in range(n + 1):
            if j < n:
                x, y = att[j]
                vx, vy = att_vel[j]
                self.hx[j], self.hy[j] = 1.0, 0.0           # attackers face the goal
            else:
                x, y = keeper_pos
                vx, vy = keeper_vel
                self.hx[j], self.hy[j] = -1.0, 0.0          # the keeper faces the field
            self.px[j], self.py[j] = float(x), float(y)
            self.vx[j], self.vy[j] = float(vx), float(vy)
            self.field.bodies[j].position = (self.px[j], self.py[j])
        self.done = False
        self.status = Status.IN_GAME
        self.reward = 0.0
        self.episode_cycles = 0
        self._untouched = 0
        self._hold = 0
        self._last_catch_try = -10 ** 9
        self._caught = False
        self.kicks.clear()
        for i in range(n):
            self.current_action[i] = _MOVE
            self._kicks_done[i] = 0
            self._waste[i] = False
        self._stamp += 1
        self._update_kickable()
        try:
            self.keeper.reset(self._rng.spawn(1)[0])
        except Exception as e:
            raise KeeperError(f"keeper {self.keeper_name!r} raised in reset: {type(e).__name__}: {e}") from e

    def reset(self, seed: int | None = None) -> None:
        """Start a trial (SPEC section 1 reset distribution) and run MOVE cycles to the first decision or the end.

        seed: None continues the game's Generator; an int >= 0 re-seeds it.
        """
        seed = _check_seed(seed)
        if seed is not None:
            self._rng = np.random.default_rng(seed)
        rng = self._rng
        n = self.n_agents
        bx = rng.uniform(*RESET_BALL_X)
        by = rng.uniform(*RESET_BALL_Y)
        offs = rng.choice(len(RESET_OFFSETS), size=n, replace=False)
        u = rng.uniform(0.0, 1.0, size=(n, 2))
        att = []
        for i in range(n):
            ox, oy = RESET_OFFSETS[offs[i]]
            x = bx + RESET_SCALE * (u[i, 0] + ox)
            y = by + RESET_SCALE * (u[i, 1] + oy)
            x = min(max(x, RESET_CLAMP_X[0]), RESET_CLAMP_X[1])
            y = min(max(y, -RESET_CLAMP_Y), RESET_CLAMP_Y)
            att.append((x, y))
        if self.offense_on_ball:
            k = int(rng.integers(n))
            att[k] = (bx - (BALL_RADIUS + PLAYER_RADIUS + OFFENSE_ON_BALL_GAP), by)
        zeros = [(0.0, 0.0)] * n
        self._place((bx, by), (0.0, 0.0), att, (_GX, 0.0), zeros, (0.0, 0.0))
        self._run_to_decision()

    def set_scene(self, ball_pos, ball_vel=(0.0, 0.0), attackers_pos=None, keeper_pos=(_GX, 0.0),
                  attackers_vel=None, keeper_vel=None) -> None:
        """Place the bodies exactly (for tests); the trial restarts IN_GAME at cycle 0 without any MOVE cycle.

        ball_pos, ball_vel: (2,); attackers_pos, attackers_vel: (n, 2); keeper_pos, keeper_vel: (2,).
        Velocities in m/cycle (the next cycle's motion). The keeper is reset with a spawned Generator.
        Headings: attackers face +x, the keeper -x. A ball placed inside a player is moved out to touching.
        """
        n = self.n_agents

        def vec(name, v, shape):
            a = np.asarray(v, dtype=np.float64)
            if a.shape != shape or not np.all(np.isfinite(a)):
                raise ValueError(f"{name} must be finite numbers of shape {shape}, got {v!r}")
            return a

        if attackers_pos is None:
            raise ValueError(f"attackers_pos must be given, shape ({n}, 2)")
        b = vec("ball_pos", ball_pos, (2,))
        bv = vec("ball_vel", ball_vel, (2,))
        a = vec("attackers_pos", attackers_pos, (n, 2))
        av = vec("attackers_vel", np.zeros((n, 2)) if attackers_vel is None else attackers_vel, (n, 2))
        k = vec("keeper_pos", keeper_pos, (2,))
        kv = vec("keeper_vel", (0.0, 0.0) if keeper_vel is None else keeper_vel, (2,))
        self._place(b.tolist(), bv.tolist(), a.tolist(), k.tolist(), av.tolist(), kv.tolist())

    # --------------------------------------------------------------- queries
    def kickable(self, i: int) -> bool:
        """Whether attacker i has the ball within its kickable distance (1.085 m, centre to centre)."""
        if isinstance(i, bool) or not isinstance(i, (int, np.integer)) or not 0 <= i < self.n_agents:
            raise ValueError(f"attacker index must be an int in [0, {self.n_agents - 1}], got {i!r}")
        return self.kick_ok[i]

    def deciders(self) -> list[int]:
        """Attackers that can kick and whose ball macro-action has ended (empty when the trial is over)."""
        if self.done:
            return []
        ko = self.kick_ok
        ca = self.current_action
        return [i for i in range(self.n_agents) if ko[i] and ca[i] is _MOVE]

    def observation(self, i: int) -> np.ndarray:
        """The six HFO features of attacker i (SPEC section 3), float64 in [-1, 1], a fresh array."""
        kick = self.kickable(i)
        if self._obs_stamp != self._stamp:
            a = self._att_xy
            for j in range(self.n_agents):
                a[j, 0] = self.px[j]
                a[j, 1] = self.py[j]
            self._opp_xy[0, 0] = self.px[-1]
            self._opp_xy[0, 1] = self.py[-1]
            self._obs_stamp = self._stamp
        return hfo_features(i, self._att_xy, kick, self._opp_xy)

    def state(self) -> dict:
        """Copies of the current state: positions (m), velocities (m/cycle), cycle and status."""
        n = self.n_agents
        return {
            "ball_pos": np.array([self.bx, self.by]),
            "ball_vel": np.array([self.bvx, self.bvy]),
            "attackers_pos": np.array([self.px[:n], self.py[:n]]).T.copy(),
            "attackers_vel": np.array([self.vx[:n], self.vy[:n]]).T.copy(),
            "keeper_pos": np.array([self.px[n], self.py[n]]),
            "keeper_vel": np.array([self.vx[n], self.vy[n]]),
            "cycle": self.episode_cycles,
            "status": self.status,
        }

    # ------------------------------------------------------------------ play
    def step(self, actions: Sequence[int]) -> tuple[float, bool, int]:
        """Apply ``actions[j]`` (an Action 0..4) to ``deciders()[j]`` and run to the next decision or the end.

        Returns (shared reward of this step, done, cycles simulated). MOVE with the
        ball is one wasted cycle (the attacker stands still).
        """
        if self.done:
            raise ValueError("step() called on a finished trial (or before reset()); call reset() first")
        dec = self.deciders()
        try:
            na = len(actions)
        except TypeError:
            raise TypeError(f"actions must be a sequence of ints, got {type(actions).__name__}") from None
        if na != len(dec):
            raise ValueError(f"actions must have one entry per decider {dec}, got {na}")
        for j, i in enumerate(dec):
            a = actions[j]
            if isinstance(a, bool) or not isinstance(a, (int, np.integer)) or not 0 <= a <= 4:
                raise ValueError(f"action of attacker {i} must be an Action in 0..4, got {a!r}")
            a = _ACTIONS[int(a)]
            if a is _MOVE:
                self._waste[i] = True
            else:
                self.current_action[i] = a
                self._kicks_done[i] = 0
        c0 = self.episode_cycles
        self._play_cycle()
        self._run_to_decision()
        return (self.reward if self.done else 0.0), self.done, self.episode_cycles - c0

    def _run_to_decision(self) -> None:
        ko = self.kick_ok
        ca = self.current_action
        n = self.n_agents
        while not self.done:
            for i in range(n):
                if ko[i] and ca[i] is _MOVE:
                    return
            self._play_cycle()

    def _play_cycle(self) -> None:
        """One cycle with the attackers' automatic behaviour and macro-actions."""
        cmds = self._cmds
        _att.plan(self, cmds)
        kicked = self._cycle(cmds)
        n = self.n_agents
        ko = self.kick_ok
        for i in range(n):
            self._waste[i] = False
            a = self.current_action[i]
            if a is not _MOVE:
                if kicked[i]:
                    self._kicks_done[i] += 1
                if not kicked[i] or not ko[i] or self._kicks_done[i] >= _att.MAX_KICKS[a]:
                    self.current_action[i] = _MOVE
                    self._kicks_done[i] = 0

    def simulate_cycle(self, attacker_commands=None) -> None:
        """Simulate one raw cycle (for tests), bypassing the attackers' behaviours and macro-actions.

        attacker_commands: None (no attacker acts: they only decay) or a sequence of n
        entries, each None, ``Move(x, y)`` or ``Kick(x, y, speed)`` from
        ``scripted_keeper.base`` (same meaning as the keeper's). The keeper acts as usual
        and the end checks run.
        """
        if self.done:
            raise ValueError("simulate_cycle() called on a finished trial (or before reset()); call reset() or set_scene()")
        n = self.n_agents
        cmds = [None] * n
        if attacker_commands is not None:
            if len(attacker_commands) != n:
                raise ValueError(f"attacker_commands must have {n} entries, got {len(attacker_commands)}")
            for i, c in enumerate(attacker_commands):
                if c is None:
                    continue
                if isinstance(c, Move):
                    cmds[i] = (float(c.x), float(c.y))
                elif isinstance(c, Kick):
                    cmds[i] = (float(c.x), float(c.y), float(c.speed))
                else:
                    raise TypeError(f"attacker command {i} must be None, Move or Kick, got {type(c).__name__}")
                if not all(math.isfinite(v) for v in cmds[i]):
                    raise ValueError(f"attacker command {i} must have finite numbers, got {c!r}")
                if len(cmds[i]) == 3 and not 0.0 < cmds[i][2] <= BALL_SPEED_MAX:
                    raise ValueError(f"attacker command {i}: kick speed must be in (0, 3.0], got {cmds[i][2]}")
        self._cycle(cmds)

    # --------------------------------------------------------------- physics
    def _update_kickable(self) -> None:
        """Refresh kick_ok. A ball left overlapping a player is first moved out along the centre line
        to touching, as the rcssserver does (at most 3 passes, for a ball squeezed between players)."""
        px = self.px
        py = self.py
        ko = self.kick_ok
        m = self.n_agents + 1
        for _ in range(3):
            bx = self.bx
            by = self.by
            moved = False
            for j in range(m):
                dx = bx - px[j]
                dy = by - py[j]
                d2 = dx * dx + dy * dy
                if d2 < _TOUCH2:
                    d = math.sqrt(d2)
                    if d > 1e-9:
                        k = _TOUCH / d
                        bx = px[j] + dx * k
                        by = py[j] + dy * k
                    else:                          # dead centre: out in front of the player
                        bx = px[j] + _TOUCH * self.hx[j]
                        by = py[j] + _TOUCH * self.hy[j]
                    moved = True
            if not moved:
                break
            self.bx = bx
            self.by = by
            _cp.cpBodySetPosition(self.field.cp_ball, (bx, by))
            self.overlap_fixes += 1
        bx = self.bx
        by = self.by
        for j in range(m):
            dx = px[j] - bx
            dy = py[j] - by
            ko[j] = dx * dx + dy * dy <= _KICK2

    def _keeper_command(self):
        v = self._view
        n = self.n_agents
        px = self.px
        py = self.py
        v.cycle = self.episode_cycles
        v.position[0] = px[n]
        v.position[1] = py[n]
        v.velocity[0] = self.vx[n]
        v.velocity[1] = self.vy[n]
        v.ball_position[0] = self.bx
        v.ball_position[1] = self.by
        v.ball_velocity[0] = self.bvx
        v.ball_velocity[1] = self.bvy
        a = v.attackers
        av = v.attacker_velocities
        for j in range(n):
            a[j, 0] = px[j]
            a[j, 1] = py[j]
            av[j, 0] = self.vx[j]
            av[j, 1] = self.vy[j]
        v.kickable = self.kick_ok[n]
        v.catchable = self._catch_allowed()
        try:
            cmd = self.keeper.act(v)
        except Exception as e:
            raise KeeperError(f"keeper {self.keeper_name!r} raised {type(e).__name__}: {e}") from e
        return check_command(self.keeper, cmd)

    def _catch_allowed(self) -> bool:
        n = self.n_agents
        kx = self.px[n]
        ky = self.py[n]
        if self.episode_cycles - self._last_catch_try <= CATCH_BAN_CYCLES:
            return False
        if not (PENALTY_AREA_X <= kx <= _GX and -PENALTY_AREA_HALF_WIDTH <= ky <= PENALTY_AREA_HALF_WIDTH):
            return False
        dx = self.bx - kx
        dy = self.by - ky
        return dx * dx + dy * dy <= _CATCH2

    def _kick(self, j: int, tx: float, ty: float, speed: float) -> tuple[float, float]:
        eff = kick_effectiveness(self.px[j], self.py[j], self.hx[j], self.hy[j], self.bx, self.by)
        return kick_velocity_change(eff, self.bvx, self.bvy, self.bx, self.by, tx, ty, speed)

    def _cycle(self, cmds) -> list:
        """One cycle: commands, pymunk motion, decay, end checks. Returns the per-attacker 'kicked' flags."""
        n = self.n_agents
        px = self.px
        py = self.py
        vx = self.vx
        vy = self.vy
        ko = self.kick_ok
        kicks = self.kicks
        kicks.clear()
        kicked = self._kicked
        for i in range(n):
            kicked[i] = False
        kcmd = self._keeper_command()
        dbx = 0.0
        dby = 0.0
        touched = False
        noisy = not self.deterministic
        # attackers
        for i in range(n):
            c = cmds[i]
            if c is None:
                continue
            if len(c) == 2:
                vx[i], vy[i] = dash_velocity(px[i], py[i], vx[i], vy[i], c[0], c[1])
            elif ko[i]:
                ax, ay = self._kick(i, c[0], c[1], c[2])
                if noisy:
                    ax, ay = self._kick_noise(ax, ay)
                dbx += ax
                dby += ay
                kicked[i] = True
                touched = True
                kicks.append((i, self.current_action[i], ax, ay))
        # keeper
        cls = type(kcmd)
        if cls is Move:
            vx[n], vy[n] = dash_velocity(px[n], py[n], vx[n], vy[n], float(kcmd.x), float(kcmd.y))
        elif cls is Kick:
            if ko[n]:
                ax, ay = self._kick(n, float(kcmd.x), float(kcmd.y), float(kcmd.speed))
                if noisy:
                    ax, ay = self._kick_noise(ax, ay)
                dbx += ax
                dby += ay
                kicks.append((-1, None, ax, ay))
        else:  # Catch (check_command allows nothing else)
            if self._catch_allowed():
                self._caught = True
            self._last_catch_try = self.episode_cycles
        bvx = self.bvx + dbx
        bvy = self.bvy + dby
        if self._caught:
            bvx = bvy = 0.0
        bs = math.hypot(bvx, bvy)
        if bs > BALL_SPEED_MAX:
            k = BALL_SPEED_MAX / bs
            bvx *= k
            bvy *= k
            bs = BALL_SPEED_MAX
        if noisy:
            bvx, bvy = self._motion_noise(bvx, bvy, bs)
        # motion: straight to chipmunk through pymunk's cffi library (no per-call wrapper work)
        f = self.field
        cpb = f.cp_bodies
        setv = _cp.cpBodySetVelocity
        for j in range(n + 1):
            if noisy:
                vx[j], vy[j] = self._motion_noise(vx[j], vy[j], math.hypot(vx[j], vy[j]), PLAYER_RAND)
            setv(cpb[j], (vx[j], vy[j]))
        setv(f.cp_ball, (bvx, bvy))
        nsub = substeps_for(self.bx, self.by, bvx, bvy, px, py, vx, vy)
        self.last_substeps = nsub
        step = f.cp_step
        cps = f.cp_space
        if nsub == 1:
            step(cps, 1.0)
        else:
            dt = 1.0 / nsub
            for _ in range(nsub):
                step(cps, dt)
        getp = _cp.cpBodyGetPosition
        getv = _cp.cpBodyGetVelocity
        hx = self.hx
        hy = self.hy
        for j in range(n + 1):
            b = cpb[j]
            p = getp(b)
            x = p.x
            y = p.y
            dx = x - px[j]
            dy = y - py[j]
            d2 = dx * dx + dy * dy
            if d2 > 1e-4:
                d = math.sqrt(d2)
                hx[j] = dx / d
                hy[j] = dy / d
            px[j] = x
            py[j] = y
            v = getv(b)
            u = v.x
            w = v.y
            sp = u * u + w * w
            if sp > _PSPEED2:                  # collisions may not push a player past its top speed
                k = PLAYER_SPEED_MAX / math.sqrt(sp)
                u *= k
                w *= k
            vx[j] = u * PLAYER_DECAY
            vy[j] = w * PLAYER_DECAY
        p = getp(f.cp_ball)
        self.bx = p.x
        self.by = p.y
        v = getv(f.cp_ball)
        u = v.x
        w = v.y
        sp = u * u + w * w
        if sp > _BSPEED2:                      # nor the ball past 3.0 (a ball squeezed between bodies)
            self.speed_clips += 1
            k = BALL_SPEED_MAX / math.sqrt(sp)
            u *= k
            w *= k
        self.bvx = u * BALL_DECAY
        self.bvy = w * BALL_DECAY
        self.episode_cycles += 1
        self._stamp += 1
        self._update_kickable()
        if not touched:
            for i in range(n):
                if ko[i]:
                    touched = True
                    break
        self._untouched = 0 if touched else self._untouched + 1
        self._end_checks(touched)
        if self.cycle_hook is not None:
            self.cycle_hook(self)
        return kicked

    def _kick_noise(self, ax: float, ay: float) -> tuple[float, float]:
        r = KICK_RAND * math.hypot(ax, ay)
        u = self._rng.uniform(-r, r, size=2) if r > 0.0 else (0.0, 0.0)
        return ax + float(u[0]), ay + float(u[1])

    def _motion_noise(self, vx: float, vy: float, speed: float, rate: float = BALL_RAND) -> tuple[float, float]:
        r = rate * speed
        if r <= 0.0:
            return vx, vy
        u = self._rng.uniform(-r, r, size=2)
        return vx + float(u[0]), vy + float(u[1])

    def _end_checks(self, attacker_has_ball: bool) -> None:
        bx = self.bx
        by = self.by
        n = self.n_agents
        status = Status.IN_GAME
        if bx > _GX and -_GW < by < _GW:
            status = Status.GOAL
        elif bx < FIELD_X_MIN or bx > _GX or by > _HW or by < -_HW:
            status = Status.OUT_OF_BOUNDS
        else:
            ko = self.kick_ok
            if ko[n] and not any(ko[:n]):
                self._hold += 1
            else:
                self._hold = 0
            if self._caught or self._hold >= CAPTURE_HOLD_CYCLES:
                status = Status.CAPTURED_BY_DEFENSE
            elif self.episode_cycles >= self.frames_per_trial or self._untouched >= self.untouched_time:
                status = Status.OUT_OF_TIME
        if status is not Status.IN_GAME:
            self.status = status
            self.done = True
            self.reward = REWARD[status]
