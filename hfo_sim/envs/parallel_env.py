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
``record``: a path; every episode (``record_mode="all"``) or only the goals
(``record_mode="goals"``) is written to that rerun ``.rrd`` file
(:class:`hfo_sim.recording.EpisodeRecorder`, labels ``env``, ``offense``, ``episode``);
complete after ``close()``. Trials that end during their opening MOVE cycles are not recorded.
"""

from __future__ import annotations

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from hfo_sim.constants import Action, Status
from hfo_sim.game import HFOGame
from hfo_sim.recording import env_recorder
from scripted_keeper.loading import as_keeper

__all__ = ["HFOParallelEnv", "parallel_env", "DECIDER_MASK", "MOVE_MASK"]

#: action mask of an attacker whose decision is due: the four ball actions and MOVE.
DECIDER_MASK = np.ones(5, dtype=np.int8)
#: action mask of every other attacker: MOVE only.
MOVE_MASK = np.array([0, 0, 0, 0, 1], dtype=np.int8)
_MOVE = int(Action.MOVE)
_MAX_RESET_ATTEMPTS = 1000
_SEED_HIGH = 2 ** 63 - 1


def _names(allowed: np.ndarray) -> str:
    return ", ".join(f"{a.value}={a.name}" for a in Action if allowed[a.value])


class HFOParallelEnv(ParallelEnv):
    """All attackers of an HFO trial as PettingZoo agents; see the module docstring."""

    metadata = {"render_modes": [], "name": "hfo_v0", "is_parallelizable": True}

    def __init__(self, offense: int = 3, keeper=None, frames_per_trial: int = 200, untouched_time: int = 100,
                 noise: bool = True, offense_on_ball: bool = False, illegal_action: str = "raise",
                 render_mode: str | None = None, record=None, record_mode: str = "all"):
        if not isinstance(offense, (int, np.integer)) or isinstance(offense, bool) or not 1 <= offense <= 4:
            raise ValueError(f"offense must be an int in 1..4, got {offense!r}")
        if illegal_action not in ("raise", "move"):
            raise ValueError(f"illegal_action must be 'raise' or 'move', got {illegal_action!r}")
        if render_mode is not None:
            raise ValueError(f"render_mode must be None (no rendering), got {render_mode!r}")
        self.render_mode = None
        self.illegal_action = illegal_action
        self.game = HFOGame(offense=int(offense), keeper=as_keeper(keeper), frames_per_trial=frames_per_trial,
                            untouched_time=untouched_time, noise=noise,
                            offense_on_ball=offense_on_ball)
        self.possible_agents = [f"offense_{i}" for i in range(int(offense))]
        self._index = {a: i for i, a in enumerate(self.possible_agents)}
        self.agents = []
        self._obs_space = spaces.Dict({"observation": spaces.Box(-1.0, 1.0, (6,), np.float64),
                                       "action_mask": spaces.MultiBinary(5)})
        self._act_space = spaces.Discrete(5)
        self.observation_spaces = {a: self._obs_space for a in self.possible_agents}
        self.action_spaces = {a: self._act_space for a in self.possible_agents}
        self._rng = np.random.default_rng()
        self._deciders: list[int] = []
        self._recorder = env_recorder(record, record_mode, {"env": "hfo_v0", "offense": int(offense)})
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

    def reset(self, seed: int | None = None, options: dict | None = None):
        if seed is not None:
            self._rng = np.random.default_rng(seed)
        for _ in range(_MAX_RESET_ATTEMPTS):
            if self._recorder is not None:       # a trial skipped below is dropped by the next begin
                self._recorder.begin_episode(self.game, episode=self._episode)
            self.game.reset(int(self._rng.integers(_SEED_HIGH)))
            if not self.game.done:
                break
        else:
            raise RuntimeError(f"{_MAX_RESET_ATTEMPTS} trials in a row ended before any attacker could kick")
        self.agents = list(self.possible_agents)
        self._deciders = list(self.game.deciders())
        info = {"status": Status.IN_GAME.name, "cycles": int(self.game.episode_cycles)}
        return self._observations(), {a: dict(info) for a in self.agents}

    def step(self, actions: dict):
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
                raise ValueError(f"agent {agent!r} must act now; allowed actions: {_names(DECIDER_MASK)}")
            chosen.append(self._check(agent, actions[agent], DECIDER_MASK))
        for agent, act in actions.items():
            if self._index[agent] not in self._deciders:
                self._check(agent, act, MOVE_MASK)
        reward, done, cycles = self.game.step(chosen)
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
        if isinstance(act, np.ndarray) and act.shape == ():
            act = act.item()
        if not isinstance(act, (int, np.integer)) or isinstance(act, bool) or not 0 <= act <= 4:
            raise ValueError(f"action of agent {agent!r} must be an int in 0..4, got {act!r}; "
                             f"allowed actions: {_names(mask)}")
        act = int(act)
        if not mask[act]:
            if self.illegal_action == "move":
                return _MOVE
            raise ValueError(f"action {act} ({Action(act).name}) of agent {agent!r} is not allowed now; "
                             f"allowed actions: {_names(mask)}")
        return act

    def render(self):
        return None

    def close(self):
        """Close the recording, if any (the ``.rrd`` file is complete afterwards)."""
        if self._recorder is not None:
            self._recorder.close()


def parallel_env(offense: int = 3, **kwargs) -> HFOParallelEnv:
    """A PettingZoo ``ParallelEnv`` of ``offense`` attackers (1-4) against the keeper; kwargs as HFOParallelEnv."""
    return HFOParallelEnv(offense=offense, **kwargs)


def benchmark(n_steps: int = 2000, offense: int = 3, seed: int = 0) -> dict:
    """Throughput of the PettingZoo env with masked random actions (for ``python -m hfo_sim.bench``)."""
    import time

    env = HFOParallelEnv(offense=offense)
    rng = np.random.default_rng(seed)
    obs, infos = env.reset(seed=seed)
    cycles = 0
    t0 = time.perf_counter()
    for _ in range(n_steps):
        actions = {a: (int(rng.integers(4)) if obs[a]["action_mask"][0] else _MOVE) for a in env.agents}
        obs, _, _, _, infos = env.step(actions)
        cycles += infos["offense_0"]["cycles"]
        if not env.agents:
            obs, infos = env.reset()
            cycles += infos["offense_0"]["cycles"]
    dt = time.perf_counter() - t0
    return {"parallel_steps_per_s": n_steps / dt, "parallel_cycles_per_s": cycles / dt}
