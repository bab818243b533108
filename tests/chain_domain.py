"""A new domain in one file: two walkers on a 1-D chain must both reach its right end.

It is everything a domain needs (docs/protocols.md, "Adding a domain"): a core honouring the
domain contract of docs/architecture.md (the grid cores' observer hook comes with
:class:`hfo_sim.grid.base.GridCore`, so it can be recorded), and one registry entry, :data:`CHAIN`,
which ``tests/test_new_domain.py`` registers, trains, reports and records.
"""

from __future__ import annotations

import math

import numpy as np

from hfo_sim.domains import Domain, Metric, Protocol
from hfo_sim.grid.base import GridCore, episode_rng

STAY, LEFT, RIGHT = 0, 1, 2
DEFAULT_LENGTH = 6
DEFAULT_MAX_STEPS = 30


class ChainCore(GridCore):
    """Cells 0..length-1 in a row; the walkers start at random cells left of the end, move one cell a
    step (Stay, Left, Right; the ends are walls) and are rewarded 1 when both stand on the last cell."""

    name = "chain"
    agent_prefix = "walker"
    success_status = "REACHED"
    action_names = ("Stay", "Left", "Right")
    n_actions = 3
    n_agents = 2
    obs_dim = 2

    def __init__(self, length: int = DEFAULT_LENGTH, max_steps: int = DEFAULT_MAX_STEPS, seed: int | None = None):
        self.size = int(length)
        self.max_steps = int(max_steps)
        self._rng = episode_rng(max_steps, None, seed)
        self._pos = [0, 0]

    def reset(self, seed: int | None = None) -> None:
        self._reseed(seed)
        self._pos = [int(self._uniform() * (self.size - 1)) for _ in range(self.n_agents)]
        self._started()

    def cells(self) -> tuple[int, ...]:
        return tuple(self._pos)            # row 0 of a size x size drawing

    def deciders(self) -> list[int]:
        return [] if self.done else [0, 1]

    def observation(self, i: int) -> np.ndarray:
        """Own cell, then the other walker's, divided by length - 1 (in [0, 1])."""
        return np.array([self._pos[i], self._pos[1 - i]], dtype=np.float64) / (self.size - 1)

    def step(self, actions):
        if self.done:
            raise RuntimeError("step() called on a finished episode; call reset() first")
        for i, a in enumerate(actions):
            if a == LEFT:
                self._pos[i] = max(self._pos[i] - 1, 0)
            elif a == RIGHT:
                self._pos[i] = min(self._pos[i] + 1, self.size - 1)
        return self._end_step(actions, all(p == self.size - 1 for p in self._pos), 0.0)


#: The chain's registry entry (``hfo_sim.domains.register(CHAIN)`` adds it).
CHAIN = Domain(
    name=ChainCore.name,
    core=ChainCore,
    label="Chain",
    description="2 walkers reach the end of a 1-D chain",
    defaults={"length": DEFAULT_LENGTH, "max_steps": DEFAULT_MAX_STEPS},
    episode_limit="max_steps",
    representation={"kind": "tabular", "scale": DEFAULT_LENGTH - 1},
    learner="sarsa",
    protocol=Protocol(episodes=60, eval_every=20, eval_episodes=5, runs=2, budgets=(math.inf, 10)),
    metrics=(Metric("rp", "RP: episodes reaching the end (%)", "%", "success_percentage", low=0.0, high=100.0),
             Metric("ts", "TS: steps per episode", "steps", "episode_cycles", higher_is_better=False, low=0.0,
                    high="episode_limit")),
    success=ChainCore.success_status,
    v_a=0.5, v_b=1.0,
)
