"""The PettingZoo parallel environment of a grid core (Predator-Prey, Spread; docs/grid.md).

Agents are named ``<core.agent_prefix>_<i>``. Observations are copies of the core's (the dicts
may be kept); every agent receives the shared team reward; on the core's success status
(``CAPTURED`` / ``COVERED``) all agents are terminated, on ``OUT_OF_TIME`` all are truncated,
after which ``agents`` is empty. ``infos[agent]["status"]`` is the core's status string.
``state()`` is the concatenation of every agent's observation (``state_space``).
``record=PATH``, ``record_mode="all"`` or ``"goals"``: episodes go to a rerun ``.rrd`` file
(:class:`hfo_sim.recording.EpisodeRecorder`).
"""

from __future__ import annotations

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

__all__ = ["GridParallelEnv"]


class GridParallelEnv(ParallelEnv):
    """PettingZoo parallel API over a grid core (see the module docstring)."""

    metadata = {"name": "grid_v0", "render_modes": [], "is_parallelizable": True}

    def __init__(self, core, record=None, record_mode: str = "all"):
        from hfo_sim.recording import env_recorder

        self.core = core
        self._recorder = env_recorder(record, record_mode, {"env": self.metadata["name"], "size": core.size})
        self._episode = 0
        self.possible_agents = [f"{core.agent_prefix}_{i}" for i in range(core.n_agents)]
        self.agents = []
        self.render_mode = None
        # One cached space object per agent (PettingZoo requires the same object
        # on every call so that seeding a space sticks).
        self._obs_spaces = {
            a: spaces.Box(-1.0, 1.0, shape=(core.obs_dim,), dtype=np.float64)
            for a in self.possible_agents
        }
        self._act_spaces = {a: spaces.Discrete(core.n_actions) for a in self.possible_agents}
        self.state_space = spaces.Box(-1.0, 1.0, shape=(core.n_agents * core.obs_dim,), dtype=np.float64)

    def observation_space(self, agent):
        try:
            return self._obs_spaces[agent]
        except KeyError:
            raise ValueError(f"unknown agent {agent!r}; allowed: {self.possible_agents}") from None

    def action_space(self, agent):
        try:
            return self._act_spaces[agent]
        except KeyError:
            raise ValueError(f"unknown agent {agent!r}; allowed: {self.possible_agents}") from None

    def _observations(self):
        core = self.core
        return {a: core.observation(i).copy() for i, a in enumerate(self.possible_agents)}

    def reset(self, seed=None, options=None):
        if self._recorder is not None:       # an episode left unfinished is dropped by the next begin
            self._recorder.begin_episode(self.core, episode=self._episode)
        self.core.reset(seed)
        self.agents = list(self.possible_agents)
        status = self.core.status
        return self._observations(), {a: {"status": status} for a in self.agents}

    def step(self, actions):
        if not self.agents:
            raise RuntimeError("step() called on a finished episode; call reset() first")
        missing = [a for a in self.agents if a not in actions]
        if missing:
            raise ValueError(f"actions missing for agents {missing}; every live agent must act")
        core = self.core
        reward, done, _ = core.step([int(actions[a]) for a in self.possible_agents])
        obs = self._observations()
        status = core.status
        success = done and status == core.success_status
        truncated = done and not success
        rewards = {a: float(reward) for a in self.agents}
        terminations = {a: success for a in self.agents}
        truncations = {a: truncated for a in self.agents}
        infos = {a: {"status": status} for a in self.agents}
        if done:
            self.agents = []
            if self._recorder is not None:
                self._recorder.end_episode(core, status)
                self._episode += 1
        return obs, rewards, terminations, truncations, infos

    def render(self):
        return None

    def close(self):
        """Close the recording, if any (the ``.rrd`` file is complete afterwards)."""
        if self._recorder is not None:
            self._recorder.close()

    def state(self) -> np.ndarray:
        """Global state: the concatenated observations of every agent (in ``state_space``)."""
        return np.concatenate([self.core.observation(i) for i in range(self.core.n_agents)])
