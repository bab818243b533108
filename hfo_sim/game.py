"""HFOGame: Half Field Offense trials, one field of the engine (docs/architecture.md, docs/calibration.md).

Units: metres, cycles (1 cycle = 100 ms), speeds in m/cycle, angles in degrees. The
offense (1-4 attackers, indices 0..n-1) attacks the goal at x = +52.5 against a
goalkeeper: by default HFO's agent2d goalie, compiled (:mod:`hfo_sim.engine.goalie`), or
any object with the keeper interface of :mod:`scripted_keeper.base`.

Everything is the engine's (:mod:`hfo_sim.engine`): the server's physics and noise, HFO's
referee and reset, the attackers' high-level actions and MOVE. This class is a batch of
one field plus what a learner needs: who decides, the six features, the reward.

Decisions, as in HFO (``decisions="cycle"``, the default): every cycle in which an
attacker can kick the ball (the ball within 1.03 m: librcsc's kickable area less its
0.055 m buffer) is a decision of that attacker, and its action is played for that one
cycle; attackers that cannot kick play MOVE. HFO's Python agents take no action in the
first two cycles of a trial (``hfo_sim.engine.play.STARTUP_NOOP_CYCLES``).
``decisions="macro"`` commits an attacker to its action for its next kickable cycles
(SHOOT up to 3, a pass or DRIBBLE up to 2 kicks, ``MACRO_KICKS``) before it decides again:
one decision per macro-action, HFO's "committed" variant.

Noise (``noise=True``, the default, as HFO runs the server): the server's ball, player,
turn and kick noise, drawn from the field's own stream, which every trial seeds from the
game's ``numpy.random.Generator``: the same seed plays the same trials. ``noise=False``
is HFO's ``--deterministic`` (the agents then also reason without noise margins).

Across trials, as the server and HFO's agent processes do, ``reset()`` carries over the
players' body directions and what the agents remember (e.g. the course SHOOT falls back
on far from goal, :mod:`hfo_sim.engine.shoot`). ``reset(seed)`` with a seed instead
restarts from the game's warm start (:meth:`HFOGame.warm_start`), so the same seed always
plays the same trial: the attackers face the goal, the goalie faces the field (the most
common directions at the start of an HFO trial), and each attacker's fallback shot is the
one HFO's agents hold after their first shots: the first course of agent2d's
ShootGenerator from afar, to (52.5, -5.51) at 3.0 m/cycle. Their vision starts as a newly
connected agent's (:mod:`hfo_sim.engine.vision`): neck straight, normal view, no direction
seen yet, the server's see timer at its first call.

Trial length: ``episode_cycles`` is the server's cycles since the trial began, the
duration HFO logs; a trial that runs out of time lasts ``frames_per_trial + 1`` cycles
(HFO's test is "more than").
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from hfo_sim.checks import check_int
from hfo_sim.constants import (DEFAULT_ATTACKERS, FRAMES_PER_TRIAL, MAX_ATTACKERS, MIN_ATTACKERS, N_BALL_ACTIONS,
                               REWARD, UNTOUCHED_TIME, Action, Status)
from hfo_sim.engine import params as EP
from hfo_sim.engine import play as _play
from hfo_sim.engine.features import features_into
from hfo_sim.engine.rng import seed_stream
from hfo_sim.engine.server import server_cycle
from hfo_sim.engine.state import Batch
from hfo_sim.engine.trial import reset_field
from hfo_sim.features import N_FEATURES
from scripted_keeper.base import Catch, Dash, KeeperError, KeeperView, Kick, Move, check_command, keeper_name

__all__ = ["HFOGame", "KeeperError", "MACRO_KICKS", "step_games"]

#: decisions="macro": how many kickable cycles an attacker keeps its action (HFO's committed check run).
MACRO_KICKS = {Action.SHOOT: 3, Action.PASS_NEAR: 2, Action.PASS_FAR: 2, Action.DRIBBLE: 2}
_ACTIONS = tuple(Action)
_MOVE = int(Action.MOVE)
_DECISIONS = ("cycle", "macro")
_KICKABLE2 = EP.SELF_KICKABLE_AREA ** 2
MAX_RUN_CYCLES = 10_000          # cycles one step may run without a decision (a trial ends long before)


def _check_seed(seed):
    return None if seed is None else check_int("seed", seed, 0)


def is_compiled_goalie(keeper) -> bool:
    """Whether ``keeper`` is the engine's compiled agent2d goalie (None or ``Agent2DKeeper()``)."""
    return keeper is None or getattr(keeper, "engine_goalie", False) is True


class HFOGame:
    """Half Field Offense: ``offense`` attackers against one goalkeeper (the domain core of docs/architecture.md).

    Read-only mirrors of the current state (numpy views, index n is the keeper):
    ``bx, by, bvx, bvy`` (ball), ``px, py, vx, vy, body`` (players), ``kick_ok``
    (each player can kick the ball: within 1.03 m), ``current_action`` (each attacker's
    action in the last cycle), ``kicks`` (the kicks of the last cycle:
    ``(kicker, action, ax, ay)``, kicker -1 for the keeper). ``cycle_hook(game)``, if
    set, is called after every cycle.
    """

    #: the domain's self-description (as the grid cores give theirs)
    name = "hfo"
    success_status = Status.GOAL.name

    def __init__(self, offense: int = DEFAULT_ATTACKERS, keeper=None, frames_per_trial: int = FRAMES_PER_TRIAL,
                 untouched_time: int = UNTOUCHED_TIME, noise: bool = True, offense_on_ball: bool = False,
                 seed: int | None = None, decisions: str = "cycle", _field=None):
        self.n_agents = check_int("offense", offense, MIN_ATTACKERS, MAX_ATTACKERS)
        self.n_actions = N_BALL_ACTIONS
        self.frames_per_trial = check_int("frames_per_trial", frames_per_trial, 1)
        self.untouched_time = check_int("untouched_time", untouched_time, 1)
        for name, v in (("noise", noise), ("offense_on_ball", offense_on_ball)):
            if not isinstance(v, bool):
                raise TypeError(f"{name} must be a bool, got {type(v).__name__}")
        if decisions not in _DECISIONS:
            raise ValueError(f"decisions must be one of {_DECISIONS}, got {decisions!r}")
        self.noise = noise
        self.offense_on_ball = offense_on_ball
        self.decisions = decisions
        self._rng = np.random.default_rng(_check_seed(seed))
        if not is_compiled_goalie(keeper) and (not callable(getattr(keeper, "act", None))
                                             or not callable(getattr(keeper, "reset", None))):
            raise TypeError(f"keeper must have act(view) and reset(rng) methods, got {type(keeper).__name__}")
        if keeper is None:
            from scripted_keeper.agent2d import Agent2DKeeper
            keeper = Agent2DKeeper()
        self.keeper = keeper
        self.keeper_name = keeper_name(keeper)
        self._python_keeper = not is_compiled_goalie(keeper)
        n = self.n_agents
        kw = dict(frames_per_trial=self.frames_per_trial, untouched_time=self.untouched_time, noise=noise,
                  offense_on_ball=-1 if offense_on_ball else 0)
        if _field is None:                       # a batch of one field (HFOGame.many shares one batch)
            _field = (Batch(1, n, 1, **kw), Batch(1, n, 1, **kw), 0)
        self._batch, self._mirror, self._index = _field
        b = self._index
        self._pl = self._batch.players[b]
        self._px = self._pl["x"]                 # views of the players' coordinates (the features' input)
        self._py = self._pl["y"]
        self._gaps = np.empty((len(self._pl) - n + 1, 2))    # the features' scratch (hfo_sim.features)
        self._spare = np.empty((len(self._pl) - n + 1, 2))
        self._fresh = self._pl.copy()
        self.warm_start()
        self._ball = self._batch.ball[b:b + 1]
        self._bxv = self._ball["x"]
        self._byv = self._ball["y"]
        self._game = self._batch.game[b:b + 1]
        self._time = self._game["time"]          # views of the trial's cycle and status (read every step)
        self._status = self._game["status"]
        self._kicked = self._pl["kicked"]
        self._f = self._batch.field(b)
        self._m = self._mirror.field(b)
        self._fields = self._batch.arrays
        self._mirrors = self._mirror.arrays
        self._which = np.array([b], dtype=np.int64)       # a lone step's kernel arguments: this field,
        self._req1 = np.empty((1, n), dtype=np.int64)     # its requested actions and
        self._dec1 = np.empty((1, n + 1), dtype=np.int64)  # its deciders: count, then the attackers
        self._requested = self._req1[0]                   # what _requested_for fills
        self._dec_cache = None                   # the engine's deciders of cycle _dec_time (cleared by every change)
        self._dec_time = -1
        self._commit = [None] * n                # decisions="macro": (action, kicks left)
        self._view = KeeperView(attackers=np.zeros((n, 2)), attacker_velocities=np.zeros((n, 2)))
        self.cycle_hook = None
        self.done = True
        self.status = Status.IN_GAME
        self.reward = 0.0

    @classmethod
    def many(cls, n_fields: int, seeds=None, **kwargs) -> list["HFOGame"]:
        """``n_fields`` games whose fields live in one engine batch, so :func:`step_games` plays them together.

        Each game is a full :class:`HFOGame` (keyword arguments as for one; the keeper must be the
        compiled agent2d goalie, None or ``Agent2DKeeper()``: a Python keeper steps on its own). ``seeds``:
        None or one seed per game. A game plays exactly as it would alone with the same seed.
        """
        n_fields = check_int("n_fields", n_fields, 1)
        if "seed" in kwargs:
            raise ValueError("HFOGame.many takes seeds=[...], one per field, not seed=")
        if not is_compiled_goalie(kwargs.get("keeper")):
            raise ValueError("HFOGame.many plays the compiled agent2d goalie: keeper must be None or Agent2DKeeper()")
        if seeds is None:
            seeds = [None] * n_fields
        if len(seeds) != n_fields:
            raise ValueError(f"seeds must have one entry per field ({n_fields}), got {len(seeds)}")
        n = check_int("offense", kwargs.get("offense", DEFAULT_ATTACKERS), MIN_ATTACKERS, MAX_ATTACKERS)
        kw = dict(frames_per_trial=kwargs.get("frames_per_trial", FRAMES_PER_TRIAL),
                  untouched_time=kwargs.get("untouched_time", UNTOUCHED_TIME), noise=kwargs.get("noise", True),
                  offense_on_ball=-1 if kwargs.get("offense_on_ball", False) else 0)
        for name in ("frames_per_trial", "untouched_time"):
            check_int(name, kw[name], 1)
        batch, mirror = Batch(n_fields, n, 1, **kw), Batch(n_fields, n, 1, **kw)
        return [cls(**kwargs, seed=seeds[b], _field=(batch, mirror, b)) for b in range(n_fields)]

    @staticmethod
    def step_many(games, actions) -> list[tuple[float, bool, int]]:
        """The domain contract's batched stepping (:meth:`hfo_sim.domains.Domain.make_cores`): :func:`step_games`."""
        return step_games(games, actions)

    # ------------------------------------------------------------------ mirrors
    @property
    def bx(self) -> float:
        return float(self._ball["x"][0])

    @property
    def by(self) -> float:
        return float(self._ball["y"][0])

    @property
    def bvx(self) -> float:
        return float(self._ball["vx"][0])

    @property
    def bvy(self) -> float:
        return float(self._ball["vy"][0])

    @property
    def px(self) -> np.ndarray:
        return self._pl["x"]

    @property
    def py(self) -> np.ndarray:
        return self._pl["y"]

    @property
    def vx(self) -> np.ndarray:
        return self._pl["vx"]

    @property
    def vy(self) -> np.ndarray:
        return self._pl["vy"]

    @property
    def body(self) -> np.ndarray:
        return self._pl["body"]

    @property
    def kick_ok(self) -> np.ndarray:
        d2 = (self._pl["x"] - self.bx) ** 2 + (self._pl["y"] - self.by) ** 2
        return d2 <= _KICKABLE2

    @property
    def current_action(self) -> list:
        return [_ACTIONS[a] if 0 <= a < len(_ACTIONS) else Action.MOVE for a in self._pl["action"][:self.n_agents]]

    @property
    def kicks(self) -> list:
        out = []
        pl = self._pl
        n = self.n_agents
        for j in np.flatnonzero(pl["kicked"]):
            act = self.current_action[j] if j < n else None
            out.append((int(j) if j < n else -1, act, float(pl["kick_ax"][j]), float(pl["kick_ay"][j])))
        return out

    @property
    def commitments(self) -> tuple:
        """decisions="macro": each attacker's (Action, kicks left) it is committed to, or None (read-only)."""
        return tuple(None if c is None else (_ACTIONS[c[0]], c[1]) for c in self._commit)

    @property
    def episode_cycles(self) -> int:
        return int(self._time[0])

    # ------------------------------------------------------------------ setup
    #: warm start: the fallback shot of agent2d's ShootGenerator an HFO attacker holds after its first shots
    #: (course 0 of a generation from beyond 21.4 m: the left target, posts inset 1.5 m, at full speed)
    WARM_SHOT = (EP.PITCH_HALF_LENGTH, -EP.GOAL_HALF_WIDTH + 1.5, EP.BALL_SPEED_MAX)
    #: warm start: agent2d's FieldAnalyzer::can_shoot_from angle threshold once set by the agent's own first call
    WARM_CAN_SHOOT_ANGLE = 20.0

    def warm_start(self) -> None:
        """Forget what carries over between trials: a running platform's usual state (see the module docstring)."""
        n = self.n_agents
        pl = self._pl
        pl[:] = self._fresh
        pl["body"][:n] = 0.0
        pl["body"][n] = 180.0
        pl["shoot_mem_x"][:n], pl["shoot_mem_y"][:n], pl["shoot_mem_speed"][:n] = self.WARM_SHOT
        pl["csf_angle_thr"][:n] = self.WARM_CAN_SHOOT_ANGLE
        self._batch.game[self._index]["server_time"] = 0     # the see timer's phase (engine/vision.py)

    def _seed_field(self) -> None:
        seed_stream(self._batch.game[self._index]["rng"], int(self._rng.integers(0, 2 ** 63)))

    def _begin(self) -> None:
        self._dec_cache = None
        self.done = False
        self.status = Status.IN_GAME
        self.reward = 0.0
        self._commit = [None] * self.n_agents
        self._pl["action"] = -1
        self._pl["kicked"] = False
        if self._python_keeper:
            try:
                self.keeper.reset(self._rng.spawn(1)[0])
            except Exception as e:
                raise KeeperError(f"keeper {self.keeper_name!r} raised in reset: {type(e).__name__}: {e}") from e

    def reset(self, seed: int | None = None) -> None:
        """Start a trial (HFO's reset, :func:`hfo_sim.engine.trial.reset_field`) and play to the first decision.

        seed: None continues the game's Generator and carries over the body directions and the
        agents' memory; an int >= 0 re-seeds it and restarts from :meth:`warm_start`.
        """
        seed = _check_seed(seed)
        if seed is not None:
            self._rng = np.random.default_rng(seed)
            self.warm_start()
        self._seed_field()
        reset_field(self._f)
        self._begin()
        if self._no_decision():
            self._advance(None)

    def set_scene(self, ball_pos, ball_vel=(0.0, 0.0), attackers_pos=None, keeper_pos=(EP.PITCH_HALF_LENGTH, 0.0),
                  attackers_vel=None, keeper_vel=None, attackers_body=None, keeper_body=180.0) -> None:
        """Place the bodies exactly (for tests); the trial restarts IN_GAME at cycle 0 with no cycle played.

        Positions (m) on the field or within 5 m around it (|x| <= 57.5, |y| <= 39), not
        overlapping; speeds at most the server's caps (ball 3.0, players 1.05 m/cycle);
        body directions in degrees. Velocities are those of the next cycle's motion.
        """
        n = self.n_agents

        def vec(name, v, shape, speed_max=None, position=False):
            a = np.asarray(v, dtype=np.float64)
            if a.shape != shape or not np.all(np.isfinite(a)):
                raise ValueError(f"{name} must be finite numbers of shape {shape}, got {v!r}")
            if speed_max is not None and np.any(np.hypot(a[..., 0], a[..., 1]) > speed_max + 1e-9):
                raise ValueError(f"{name}: a speed above {speed_max} m/cycle is not allowed, got {v!r}")
            if position and (np.any(np.abs(a[..., 0]) > EP.PITCH_HALF_LENGTH + 5.0)
                             or np.any(np.abs(a[..., 1]) > EP.PITCH_HALF_WIDTH + 5.0)):
                raise ValueError(f"{name} must lie within 5 m of the field (|x| <= 57.5, |y| <= 39), got {v!r}")
            return a

        if attackers_pos is None:
            raise ValueError(f"attackers_pos must be given, shape ({n}, 2)")
        b = vec("ball_pos", ball_pos, (2,), position=True)
        bv = vec("ball_vel", ball_vel, (2,), EP.BALL_SPEED_MAX)
        a = vec("attackers_pos", attackers_pos, (n, 2), position=True)
        av = vec("attackers_vel", np.zeros((n, 2)) if attackers_vel is None else attackers_vel, (n, 2),
                 EP.PLAYER_SPEED_MAX)
        k = vec("keeper_pos", keeper_pos, (2,), position=True)
        kv = vec("keeper_vel", (0.0, 0.0) if keeper_vel is None else keeper_vel, (2,), EP.PLAYER_SPEED_MAX)
        ab = vec("attackers_body", np.zeros(n) if attackers_body is None else attackers_body, (n,))
        kb = float(vec("keeper_body", keeper_body, ()))
        pos = np.vstack([a, k[None, :]])
        for i in range(n + 1):
            for j in range(i + 1, n + 1):
                if math.dist(pos[i], pos[j]) < 2 * EP.PLAYER_SIZE:
                    raise ValueError(f"players {i} and {j} overlap (centres {math.dist(pos[i], pos[j]):.3f} m apart, "
                                     f"at least {2 * EP.PLAYER_SIZE} m allowed)")
        self.warm_start()
        self._seed_field()
        reset_field(self._f)                     # clears the trial's state; positions are overwritten below
        pl = self._pl
        pl["x"], pl["y"] = pos[:, 0], pos[:, 1]
        pl["vx"] = np.concatenate([av[:, 0], kv[:1]])
        pl["vy"] = np.concatenate([av[:, 1], kv[1:]])
        pl["body"] = np.concatenate([ab, [kb]])
        ball = self._batch.ball[self._index]
        ball["x"], ball["y"], ball["vx"], ball["vy"] = b[0], b[1], bv[0], bv[1]
        g = self._batch.game[self._index]
        g["prev_bx"], g["prev_by"] = b[0], b[1]
        self._begin()

    # ----------------------------------------------------------- decision points
    def snapshot(self):
        """What the trial continues from at this point, for :meth:`restore`; None when it cannot be kept.

        The field's records (players, ball, the trial with its random stream) and the macro
        commitments: from them the engine plays on exactly as from here, whatever the game
        plays in between (its caches are checked against the field and need nothing). A
        Python keeper keeps state of its own, so a game with one gives None.
        """
        if self.done:
            raise ValueError("snapshot() of a finished trial (or before reset()); call reset() first")
        if self._python_keeper:
            return None
        i = self._index
        players, ball, game = self._batch.record_bytes
        return players[i].copy(), ball[i].copy(), game[i].copy(), list(self._commit)

    def restore(self, snap) -> None:
        """Go back to a point :meth:`snapshot` took (of this game, in any trial); play goes on from there."""
        players, ball, game, commit = snap
        i = self._index
        g = self._batch.game
        phase = int(g[i]["ic_phase"])
        raw = self._batch.record_bytes
        raw[0][i] = players
        raw[1][i] = ball
        raw[2][i] = game
        g[i]["ic_phase"] = phase          # the engine's per-phase caches are numbered forward only
        g[i]["ic_frozen"] = False
        self._commit = list(commit)
        self._dec_cache = None
        self.done = False
        self.status = Status.IN_GAME
        self.reward = 0.0

    # --------------------------------------------------------------- queries
    def kickable(self, i: int) -> bool:
        """Whether attacker i can kick the ball (within 1.03 m, centre to centre): ``kick_ok[i]``."""
        if isinstance(i, bool) or not isinstance(i, (int, np.integer)) or not 0 <= i < self.n_agents:
            raise ValueError(f"attacker index must be an int in [0, {self.n_agents - 1}], got {i!r}")
        dx = float(self._px[i]) - float(self._bxv[0])
        dy = float(self._py[i]) - float(self._byv[0])
        return dx * dx + dy * dy <= _KICKABLE2

    def _engine_deciders(self) -> list[int]:
        t = int(self._time[0])
        if self._dec_cache is None or self._dec_time != t:
            row = self._dec1[0]
            row[0] = _play.deciders(self._f, row[1:])
            self._cache_deciders(row, t)
        return list(self._dec_cache)

    def _cache_deciders(self, row, t: int) -> None:
        """Keep the deciders of cycle ``t``; ``row``: their count, then the attackers."""
        self._dec_cache = row[1:1 + int(row[0])].tolist()
        self._dec_time = t

    def deciders(self) -> list[int]:
        """Attackers whose decision is due this cycle (empty when the trial is over).

        ``decisions="cycle"``: every attacker that can kick. ``"macro"``: those that can
        kick and are not committed to an earlier action.
        """
        if self.done:
            return []
        dec = self._engine_deciders()
        if self.decisions == "macro":
            dec = [i for i in dec if self._commit[i] is None]
        return dec

    def _no_decision(self) -> bool:
        return not self.done and not self.deciders()

    def observation(self, i: int) -> np.ndarray:
        """The six HFO features of attacker i (hfo_sim.features), float64 in [-1, 1], a fresh array."""
        kick = self.kickable(i)
        out = np.empty(N_FEATURES)
        features_into(i, self.n_agents, self._px, self._py, kick, out, self._gaps, self._spare)
        return out

    def state(self) -> dict:
        """Copies of the current state: positions (m), velocities (m/cycle), body directions (deg), cycle, status."""
        n = self.n_agents
        pl = self._pl
        return {
            "ball_pos": np.array([self.bx, self.by]),
            "ball_vel": np.array([self.bvx, self.bvy]),
            "attackers_pos": np.column_stack([pl["x"][:n], pl["y"][:n]]),
            "attackers_vel": np.column_stack([pl["vx"][:n], pl["vy"][:n]]),
            "attackers_body": pl["body"][:n].copy(),
            "keeper_pos": np.array([pl["x"][n], pl["y"][n]]),
            "keeper_vel": np.array([pl["vx"][n], pl["vy"][n]]),
            "keeper_body": float(pl["body"][n]),
            "cycle": self.episode_cycles,
            "status": self.status,
        }

    # ------------------------------------------------------------------ play
    def step(self, actions: Sequence[int]) -> tuple[float, bool, int]:
        """Play ``actions[j]`` (an Action 0..4) for ``deciders()[j]``, then cycles up to the next decision or the end.

        Returns (shared reward of this step, done, cycles simulated).
        """
        c0 = self.episode_cycles
        self._advance(self._chosen(actions))
        return self._step_result(c0)

    def _step_result(self, c0: int) -> tuple[float, bool, int]:
        return (self.reward if self.done else 0.0), self.done, self.episode_cycles - c0

    def _chosen(self, actions: Sequence[int]) -> dict:
        """Check ``actions`` against the deciders (and commit macro-actions): attacker -> action."""
        if self.done:
            raise ValueError("step() called on a finished trial (or before reset()); call reset() first")
        dec = self.deciders()
        try:
            na = len(actions)
        except TypeError:
            raise TypeError(f"actions must be a sequence of ints, got {type(actions).__name__}") from None
        if na != len(dec):
            raise ValueError(f"actions must have one entry per decider {dec}, got {na}")
        chosen = {}
        for j, i in enumerate(dec):
            a = actions[j]
            if isinstance(a, bool) or not isinstance(a, (int, np.integer)) or not 0 <= a <= 4:
                raise ValueError(f"action of attacker {i} must be an Action in 0..4, got {a!r}")
            chosen[i] = int(a)
            if self.decisions == "macro" and a != _MOVE:
                self._commit[i] = (int(a), MACRO_KICKS[_ACTIONS[int(a)]])
        return chosen

    def _requested_for(self, chosen) -> np.ndarray:
        req = self._requested
        req[:] = _MOVE
        if chosen:
            for i, a in chosen.items():
                req[i] = a
        if self.decisions == "macro":
            for i, c in enumerate(self._commit):
                if c is not None and (not chosen or i not in chosen):
                    req[i] = c[0]
        return req

    def _after_cycle(self) -> None:
        self._dec_cache = None
        if self.decisions == "macro":
            ko = self.kick_ok
            for i, c in enumerate(self._commit):
                if c is None:
                    continue
                left = c[1] - (1 if self._kicked[i] else 0)
                if left <= 0 or not self._kicked[i] or not ko[i]:
                    self._commit[i] = None
                else:
                    self._commit[i] = (c[0], left)
        status = int(self._status[0])
        if status != 0:
            self.status = Status(status)
            self.done = True
            self.reward = REWARD[self.status]
        if self.cycle_hook is not None:
            self.cycle_hook(self)

    @property
    def _compiled(self) -> bool:
        """Whether a step runs wholly in the engine's kernel (no Python keeper, cycle hook or macro commitments)."""
        return not self._python_keeper and self.cycle_hook is None and self.decisions != "macro"

    def _advance(self, chosen) -> None:
        """Play cycles: the first with the chosen actions, then until a decision is due or the trial ends."""
        if self._compiled:
            _advance_compiled([self], [chosen])
            return
        first = True
        for _ in range(MAX_RUN_CYCLES):
            self._cycle(self._requested_for(chosen if first else None))
            first = False
            if self.done or self.deciders():
                return
        raise RuntimeError(f"no decision and no end within {MAX_RUN_CYCLES} cycles")

    def _cycle(self, req) -> None:
        """One cycle played from Python (a Python keeper, a cycle hook or macro decisions)."""
        f, m = self._f, self._m
        if self._python_keeper:
            _play.play_attackers(f, m, req)
            self._keeper_cycle()
            server_cycle(f)
        else:
            _play.play_cycle(f, m, req)
        self._after_cycle()

    def simulate_cycle(self, actions=None) -> None:
        """Play exactly one cycle (for tests): attacker i plays ``actions[i]`` (an Action) or, if None, its default.

        Attackers that cannot kick play MOVE whatever they are given, as in HFO.
        """
        if self.done:
            raise ValueError("simulate_cycle() called on a finished trial (or before reset()); call reset() or set_scene()")
        n = self.n_agents
        req = np.full(n, _MOVE, dtype=np.int64)
        if actions is not None:
            if len(actions) != n:
                raise ValueError(f"actions must have {n} entries, got {len(actions)}")
            for i, a in enumerate(actions):
                if a is not None:
                    if isinstance(a, bool) or not isinstance(a, (int, np.integer)) or not 0 <= a <= 4:
                        raise ValueError(f"action {i} must be an Action in 0..4 or None, got {a!r}")
                    req[i] = int(a)
        self._cycle(req)

    # --------------------------------------------------------- Python keepers
    def _keeper_cycle(self) -> None:
        n = self.n_agents
        pl = self._pl
        v = self._view
        v.cycle = self.episode_cycles
        v.position[:] = (pl["x"][n], pl["y"][n])
        v.velocity[:] = (pl["vx"][n], pl["vy"][n])
        v.body = float(pl["body"][n])
        v.ball_position[:] = (self.bx, self.by)
        v.ball_velocity[:] = (self.bvx, self.bvy)
        v.attackers[:, 0] = pl["x"][:n]
        v.attackers[:, 1] = pl["y"][:n]
        v.attacker_velocities[:, 0] = pl["vx"][:n]
        v.attacker_velocities[:, 1] = pl["vy"][:n]
        d = math.hypot(self.bx - pl["x"][n], self.by - pl["y"][n])
        v.kickable = d <= EP.KICKABLE_AREA
        v.catchable = d <= EP.CATCHABLE_AREA and int(pl["catch_ban"][n]) == 0
        try:
            cmd = self.keeper.act(v)
        except Exception as e:
            raise KeeperError(f"keeper {self.keeper_name!r} raised {type(e).__name__}: {e}") from e
        cmd = check_command(self.keeper, cmd)
        cls = type(cmd)
        if cls is Move:
            kind, a, b, c = _play.KEEPER_MOVE, float(cmd.x), float(cmd.y), 0.0
        elif cls is Kick:
            kind, a, b, c = _play.KEEPER_KICK, float(cmd.x), float(cmd.y), float(cmd.speed)
        elif cls is Catch:
            kind, a, b, c = _play.KEEPER_CATCH, 0.0, 0.0, 0.0
        elif cls is Dash:
            kind, a, b, c = _play.KEEPER_DASH, float(cmd.power), float(cmd.direction), 0.0
        else:  # Turn (check_command allows nothing else)
            kind, a, b, c = _play.KEEPER_TURN, float(cmd.moment), 0.0, 0.0
        _play.keeper_command(self._f, self._m, n, kind, a, b, c)


def _advance_compiled(games, chosen) -> None:
    """Advance compiled games of one batch (distinct fields) to their next decision in one kernel call."""
    g0 = games[0]
    n = g0.n_agents
    k = len(games)
    if k == 1:                                   # a lone step: the game's own buffers
        which, req, dec = g0._which, g0._req1, g0._dec1
    else:
        which = np.fromiter((g._index for g in games), dtype=np.int64, count=k)
        req = np.empty((k, n), dtype=np.int64)
        dec = np.empty((k, n + 1), dtype=np.int64)
    for j, g in enumerate(games):
        req[j] = g._requested_for(chosen[j])
    _play.run_fields_to_decision(g0._fields, g0._mirrors, which, req, MAX_RUN_CYCLES, dec)
    for j, g in enumerate(games):
        g._after_cycle()
        g._cache_deciders(dec[j], int(g._time[0]))
        if not g.done and not g._dec_cache:
            raise RuntimeError(f"no decision and no end within {MAX_RUN_CYCLES} cycles")


def step_games(games: Sequence[HFOGame], actions: Sequence[Sequence[int]]) -> list[tuple[float, bool, int]]:
    """``games[j].step(actions[j])`` for every j, the engine's part of all of them in one kernel call.

    Games made together by :meth:`HFOGame.many` (distinct ones, each with a decision due) are
    played by one call of :func:`hfo_sim.engine.play.run_fields_to_decision`; any other game
    steps on its own. Each result is exactly what ``step`` would return, in the order given.
    """
    if len(games) != len(actions):
        raise ValueError(f"actions must have one entry per game ({len(games)}), got {len(actions)}")
    if len({id(g) for g in games}) != len(games):
        raise ValueError("step_games got the same game twice")
    c0 = [g.episode_cycles for g in games]
    chosen = [g._chosen(a) for g, a in zip(games, actions)]
    together = {}
    for j, g in enumerate(games):
        if g._compiled:
            together.setdefault(id(g._batch), []).append(j)
        else:
            g._advance(chosen[j])
    for idx in together.values():
        _advance_compiled([games[j] for j in idx], [chosen[j] for j in idx])
    return [g._step_result(c) for g, c in zip(games, c0)]

