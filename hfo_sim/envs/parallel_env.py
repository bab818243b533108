"""PettingZoo parallel environment: every attacker of Half Field Offense is an agent.

``parallel_env(offense=3, **kwargs)`` wraps :class:`hfo_sim.game.HFOGame` with
agents ``offense_0 .. offense_{n-1}`` against the goalkeeper.

- Observation of each agent: ``Dict({"observation": Box(-1, 1, (6,), float64),
  "action_mask": MultiBinary(5)})`` (the mask is int8): the six HFO features
  (:mod:`hfo_sim.features`) and the actions the agent may take now.
- Action of each agent: ``Discrete(5)``, :class:`hfo_sim.constants.Action`
  (0 SHOOT, 1 PASS_NEAR, 2 PASS_FAR, 3 DRIBBLE, 4 MOVE).
- Masks: an agent that is a decider (it can kick and its last macro-action has
  ended) may choose any of the five actions: the four ball actions or MOVE, which
  with the ball is a wasted cycle, as in the HFO platform's action set; mask
  ``[1, 1, 1, 1, 1]``. Every other agent plays the automatic MOVE behaviour:
  mask ``[0, 0, 0, 0, 1]``. Agents that are not deciders may be left out of the
  action dict (they MOVE). An action the mask does not allow raises ValueError
  naming the agent and its allowed actions; with ``illegal_action="move"`` it is
  replaced by MOVE instead (only non-deciders can have illegal actions), which is
  what unmasked samplers such as ``pettingzoo.test.parallel_seed_test`` need.
- One ``step`` runs the deciders' actions and then cycles until the next decision
  point (some attacker can kick again) or the end of the trial.
- Rewards are shared: every agent gets the team reward (+1 GOAL, -1
  CAPTURED_BY_DEFENSE / OUT_OF_BOUNDS, 0 OUT_OF_TIME, else 0).
- All agents end together: ``terminations`` at GOAL, CAPTURED_BY_DEFENSE,
  OUT_OF_BOUNDS; ``truncations`` at OUT_OF_TIME. ``infos[agent]``:
  ``{"status": Status name, "cycles": cycles simulated by this step}``.
- ``reset(seed)``: seeds the environment's generator, which draws each trial
  seed (``reset()`` continues it; before any seed it is seeded from OS entropy). If a trial ends during its opening MOVE cycles (before any attacker can
  kick), the next trial seed is drawn and the reset repeats.

Keyword arguments go to :class:`HFOGame`: ``keeper`` (an object, or a name or spec such as ``"line"``), ``frames_per_trial`` (200),
``untouched_time`` (100), ``noise`` (True), ``offense_on_ball`` (False).
``state()``: the concatenated observations (features) of every attacker, in ``state_space``
(``Box(-1, 1, (6 * offense,), float64)``).
``record``: a path; every episode (``record_mode="all"``) or only the goals
(``record_mode="goals"``) is written to that rerun ``.rrd`` file
(:class:`hfo_sim.recording.EpisodeRecorder`, labels ``env``, ``offense``, ``episode``);
complete after ``close()``. Trials that end during their opening MOVE cycles are not recorded.
"""

from __future__ import annotations

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from hfo_sim.constants import (BALL_ACTIONS, DEFAULT_ATTACKERS, FRAMES_PER_TRIAL, N_ACTIONS, UNTOUCHED_TIME, Action,
                               Status)
from hfo_sim.features import N_FEATURES

from .common import action_names, as_action, check_render_mode, make_game, recorder_for, reset_until

__all__ = ["HFOParallelEnv", "parallel_env", "DECIDER_MASK", "MOVE_MASK"]

#: action mask of an attacker whose decision is due: the four ball actions and MOVE.
DECIDER_MASK = np.ones(N_ACTIONS, dtype=np.int8)
#: action mask of every other attacker: MOVE only.
MOVE_MASK = np.array([0] * len(BALL_ACTIONS) + [1], dtype=np.int8)
_MOVE = int(Action.MOVE)
ILLEGAL_ACTIONS = ("raise", "move")


class HFOParallelEnv(ParallelEnv):
    """All attackers of an HFO trial as PettingZoo agents; see the module docstring."""

    metadata = {"render_modes": [], "name": "hfo_v0", "is_parallelizable": True}

    def __init__(self, offense: int = DEFAULT_ATTACKERS, keeper=None, frames_per_trial: int = FRAMES_PER_TRIAL,
                 untouched_time: int = UNTOUCHED_TIME, noise: bool = True, offense_on_ball: bool = False,
                 illegal_action: str = "raise", render_mode: str | None = None, record=None,
                 record_mode: str = "all", _game=None):
        if illegal_action not in ILLEGAL_ACTIONS:
            raise ValueError(f"illegal_action must be 'raise' or 'move', got {illegal_action!r}")
        check_render_mode(render_mode, "no rendering")
        self.render_mode = None
        self.illegal_action = illegal_action
        self.game = (make_game(offense, keeper, frames_per_trial, untouched_time, noise, offense_on_ball)
                     if _game is None else _game)            # HFOParallelVectorEnv gives each field's game
        n = self.game.n_agents
        self.possible_agents = [f"offense_{i}" for i in range(n)]
        self._index = {a: i for i, a in enumerate(self.possible_agents)}
        self.agents = []
        self._obs_space = spaces.Dict({"observation": spaces.Box(-1.0, 1.0, (N_FEATURES,), np.float64),
                                       "action_mask": spaces.MultiBinary(N_ACTIONS)})
        self._act_space = spaces.Discrete(N_ACTIONS)
        self.observation_spaces = {a: self._obs_space for a in self.possible_agents}
        self.action_spaces = {a: self._act_space for a in self.possible_agents}
        self.state_space = spaces.Box(-1.0, 1.0, (N_FEATURES * n,), np.float64)
        self._rng = np.random.default_rng()
        self._deciders: list[int] = []
        self._recorder = recorder_for(record, record_mode, {"env": "hfo_v0", "offense": n})
        self._episode = 0

    def observation_space(self, agent):
        return self.observation_spaces[agent]

    def action_space(self, agent):
        return self.action_spaces[agent]

    def _observations(self) -> dict:
        game = self.game
        deciders = self._deciders
        return {a: {"observation": np.array(game.observation(i), dtype=np.float64),
                    "action_mask": (DECIDER_MASK if i in deciders else MOVE_MASK).copy()}
                for i, a in enumerate(self.possible_agents)}

    def state(self) -> np.ndarray:
        """Global state: the concatenated six features of every attacker (in ``state_space``)."""
        game = self.game
        return np.concatenate([game.observation(i) for i in range(game.n_agents)])

    def reset(self, seed: int | None = None, options: dict | None = None):
        if seed is not None:
            self._rng = np.random.default_rng(seed)
        reset_until(self.game, self._rng, self._recorder, self._episode, "any attacker")
        return self._reset_result()

    def _reset_result(self):
        """The reset's (observations, infos) once the game is at its first decision."""
        self.agents = list(self.possible_agents)
        self._deciders = list(self.game.deciders())
        info = {"status": Status.IN_GAME.name, "cycles": int(self.game.episode_cycles)}
        return self._observations(), {a: dict(info) for a in self.agents}

    def step(self, actions: dict):
        reward, done, cycles = self.game.step(self._chosen(actions))
        return self._finish_step(reward, done, cycles)

    def _chosen(self, actions: dict) -> list[int]:
        """The deciders' actions for ``game.step``, after checking ``actions`` (see the module docstring)."""
        if not self.agents:
            raise RuntimeError("step() called before reset() or after the episode ended; call reset()")
        if not isinstance(actions, dict):
            raise TypeError(f"actions must be a dict agent -> action, got {type(actions).__name__}")
        for agent in actions:
            if agent not in self._index:
                raise ValueError(f"unknown agent {agent!r}; agents are {self.agents}")
        chosen = []
        for i in self._deciders:
            agent = self.possible_agents[i]
            if agent not in actions:
                raise ValueError(f"agent {agent!r} must act now; allowed actions: {action_names(DECIDER_MASK)}")
            chosen.append(self._check(agent, actions[agent], DECIDER_MASK))
        for agent, act in actions.items():
            if self._index[agent] not in self._deciders:
                self._check(agent, act, MOVE_MASK)
        return chosen

    def _finish_step(self, reward: float, done: bool, cycles: int):
        """The step's (observations, rewards, terminations, truncations, infos) once its cycles are played."""
        status = Status(self.game.status)
        self._deciders = [] if done else list(self.game.deciders())
        obs = self._observations()
        agents = self.agents
        term = done and status != Status.OUT_OF_TIME
        trunc = done and status == Status.OUT_OF_TIME
        rewards = {a: float(reward) for a in agents}
        terminations = {a: term for a in agents}
        truncations = {a: trunc for a in agents}
        infos = {a: {"status": status.name, "cycles": int(cycles)} for a in agents}
        if done:
            self.agents = []
            if self._recorder is not None:
                self._recorder.end_episode(self.game, status)
                self._episode += 1
        return obs, rewards, terminations, truncations, infos

    def _check(self, agent: str, act, mask: np.ndarray) -> int:
        a = as_action(act, N_ACTIONS - 1)
        if a is None:
            raise ValueError(f"action of agent {agent!r} must be an int in 0..{N_ACTIONS - 1}, got {act!r}; "
                             f"allowed actions: {action_names(mask)}")
        if not mask[a]:
            if self.illegal_action == "move":
                return _MOVE
            raise ValueError(f"action {a} ({Action(a).name}) of agent {agent!r} is not allowed now; "
                             f"allowed actions: {action_names(mask)}")
        return a

    def render(self):
        return None

    def close(self):
        """Close the recording, if any (the ``.rrd`` file is complete afterwards)."""
        if self._recorder is not None:
            self._recorder.close()


def parallel_env(offense: int = DEFAULT_ATTACKERS, **kwargs) -> HFOParallelEnv:
    """A PettingZoo ``ParallelEnv`` of ``offense`` attackers (1-4) against the keeper; kwargs as HFOParallelEnv."""
    return HFOParallelEnv(offense=offense, **kwargs)
