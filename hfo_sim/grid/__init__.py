"""Grid domains of the PSAF paper (SPEC section 6): Predator-Prey and Spread.

Both domains share the grid conventions documented here:

* a cell is ``(x, y)`` with integer ``x`` (column) and ``y`` (row), both in
  ``[0, size)``; its flat index is ``x + size * y``;
* actions ``Stay=0, Up=1, Down=2, Left=3, Right=4`` with ``Up = y + 1``,
  ``Down = y - 1``, ``Left = x - 1``, ``Right = x + 1``;
* time is counted in steps (one step = every agent acts once).

Each module offers a lean core (``PredatorPreyCore``, ``SpreadCore``) honouring
the domain contract of ``docs/architecture.md`` and a PettingZoo
``parallel_env(...)`` built on it.  :class:`GridParallelEnv` below is that
shared PettingZoo wrapper (``record=PATH``, ``record_mode="all"`` or ``"goals"``: episodes go to a
rerun ``.rrd`` file, :class:`hfo_sim.recording.EpisodeRecorder`); it is defined before the domain modules are imported
because they subclass it.
"""

from __future__ import annotations

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

#: Action ids shared by both grid domains (``Up`` is ``y + 1``).
STAY, UP, DOWN, LEFT, RIGHT = 0, 1, 2, 3, 4
N_ACTIONS = 5
ACTION_NAMES = ("Stay", "Up", "Down", "Left", "Right")
#: Cell displacement ``(dx, dy)`` of each action, indexed by action id.
ACTION_DELTAS = ((0, 0), (0, 1), (0, -1), (-1, 0), (1, 0))

def episode_rng(max_steps, rng, seed) -> np.random.Generator:
    """Check the arguments both grid cores share and return their random generator.

    ``max_steps``: an int >= 1; ``rng``: a numpy Generator or None; ``seed``: an int or
    None (not both ``rng`` and ``seed``). Raises a one-line ValueError / TypeError.
    """
    if isinstance(max_steps, bool) or not isinstance(max_steps, (int, np.integer)) or max_steps < 1:
        raise ValueError(f"max_steps must be an int >= 1, got {max_steps!r}")
    if rng is not None and not isinstance(rng, np.random.Generator):
        raise TypeError(f"rng must be a numpy.random.Generator or None, got {type(rng).__name__}")
    if rng is not None and seed is not None:
        raise ValueError("give either rng or seed, not both")
    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, (int, np.integer))):
        raise TypeError(f"seed must be an int or None, got {type(seed).__name__}")
    return rng if rng is not None else np.random.default_rng(None if seed is None else int(seed))


def cell_index(xy, what: str, n: int) -> int:
    """The flat index ``x + n*y`` of cell ``xy`` on an ``n`` x ``n`` grid; a clear error naming ``what`` otherwise."""
    try:
        x, y = (int(v) for v in xy)
    except (TypeError, ValueError):
        raise TypeError(f"{what} position must be an (x, y) pair of ints, got {xy!r}") from None
    if not (0 <= x < n and 0 <= y < n):
        raise ValueError(f"{what} position {xy!r} is outside the grid; x and y must be in [0, {n})")
    return x + n * y


class UniformStream:
    """Uniforms in [0, 1) from ``self._rng``, drawn 4,096 at a time (cheap per step), reseedable.

    Base of both grid cores; they set ``self._rng`` (from :func:`episode_rng`).
    """

    BLOCK = 4096
    _u: list = []          # the current block (replaced, never mutated) and the next index in it
    _ui = 0

    def _reseed(self, seed) -> None:
        """A new generator from ``seed`` and a fresh stream; ``None`` keeps the stream going.

        Raises TypeError for a seed that is not an int.
        """
        if seed is None:
            return
        if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
            raise TypeError(f"seed must be an int or None, got {type(seed).__name__}")
        self._rng = np.random.default_rng(int(seed))
        self._u = []
        self._ui = 0

    def _uniform(self) -> float:
        i = self._ui
        if i >= len(self._u):
            self._u = self._rng.random(self.BLOCK).tolist()
            i = 0
        self._ui = i + 1
        return self._u[i]


#: Statuses that end an episode by success (``terminations``); ``OUT_OF_TIME``
#: ends it by truncation.
_SUCCESS = ("CAPTURED", "COVERED")


class GridParallelEnv(ParallelEnv):
    """PettingZoo parallel API over a grid core (agents named ``<prefix>_<i>``).

    Observations are copies of the core's (the dicts may be kept); every agent
    receives the shared team reward; on success (``CAPTURED`` / ``COVERED``)
    all agents are terminated, on ``OUT_OF_TIME`` all are truncated, after which
    ``agents`` is empty.  ``infos[agent]["status"]`` is the core status string.
    """

    metadata = {"name": "grid_v0", "render_modes": [], "is_parallelizable": True}
    agent_prefix = "agent"

    def __init__(self, core, record=None, record_mode: str = "all"):
        from hfo_sim.recording import env_recorder

        self.core = core
        self._recorder = env_recorder(record, record_mode, {"env": self.metadata["name"], "size": core.size})
        self._episode = 0
        self.possible_agents = [f"{self.agent_prefix}_{i}" for i in range(core.n_agents)]
        self.agents = []
        self.render_mode = None
        # One cached space object per agent (PettingZoo requires the same object
        # on every call so that seeding a space sticks).
        self._obs_spaces = {
            a: spaces.Box(-1.0, 1.0, shape=(core.obs_dim,), dtype=np.float64)
            for a in self.possible_agents
        }
        self._act_spaces = {a: spaces.Discrete(N_ACTIONS) for a in self.possible_agents}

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
        success = done and status in _SUCCESS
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

    def state(self):
        """Global state: the concatenated observations of every agent."""
        return np.concatenate([self.core.observation(i) for i in range(self.core.n_agents)])


from .predator_prey import PredatorPreyCore  # noqa: E402
from .spread import SpreadCore  # noqa: E402

__all__ = [
    "ACTION_DELTAS",
    "ACTION_NAMES",
    "N_ACTIONS",
    "GridParallelEnv",
    "PredatorPreyCore",
    "SpreadCore",
    "STAY",
    "UP",
    "DOWN",
    "LEFT",
    "RIGHT",
]
