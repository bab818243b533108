"""Spread on a 6 x 6 grid (docs/grid.md; the PSAF paper, section 5.3, after Ilhan et al. 2019).

Two agents must cover two landmarks at fixed cells.  Cells are ``(x, y)`` with
``x, y`` in ``[0, size)``; actions ``Stay=0, Up=1 (y+1), Down=2 (y-1),
Left=3 (x-1), Right=4 (x+1)``.  The grid is bounded: a move into a wall leaves
the agent where it is.  Agents may share a cell and ignore each other.

* **Landmarks** (*choice*, configurable): ``(1, 1)`` and ``(4, 4)`` by default,
  two distinct cells on the main diagonal, each one cell in from a corner, so
  neither agent nor landmark placement favours an axis.
* **Starts**: each agent at a uniformly random cell (overlap allowed); a start
  where both landmarks are already covered is redrawn (*choice*: such an
  episode would have no decision to learn from).
* **Reward per step**, shared by both agents, after both have moved:
  both landmarks covered -> +1 and the episode ends (status ``"COVERED"``);
  exactly one covered -> 0; none -> -1.  After ``max_steps`` (20) steps the
  episode ends with status ``"OUT_OF_TIME"`` (a cover on the last step counts
  as ``"COVERED"``).  In code: ``reward = covered - 1``.

Observation of agent ``i`` (6 values, float64): the relative ``(x, y)`` of the
other agent, of landmark 1 and of landmark 2, each divided by ``size``; offsets
lie in ``[-(size-1), size-1]`` so values lie in ``[-5/6, 5/6]`` for the default.
The rows come from a precomputed read-only table (safe to keep; no per-step
arithmetic).  The paper's tabular representation (the registry, ``hfo_sim/domains.py``) turns an
observation into a key by ``round(obs * 6)``, i.e. the integer offsets.

State count: with the landmarks fixed, agent ``i``'s observation is a
one-to-one function of (own cell, other's cell), so there are at most
36 * 36 = 1,296 distinct observations; the two configurations where the agents
sit on the two landmarks end the episode and are never a decision state, which
leaves **1,294** decision states per agent (every one is reachable by a random
walk; ``tests/test_spread.py`` measures it).  The paper quotes "roughly 1,230";
the gap (about 5%) is most likely the paper counting the states its runs
actually visited rather than the reachable set.

Randomness: one ``numpy.random.Generator`` (``rng`` argument, or
``default_rng(seed)`` at ``reset(seed)``), used only for the starts; uniforms
are drawn in blocks and consumed in a fixed order (same seed, same episodes).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from hfo_sim.checks import check_int
from hfo_sim.envs.grid_env import GridParallelEnv

from .base import ACTION_DELTAS, N_ACTIONS, GridCore, episode_rng

N_AGENTS = 2
DEFAULT_LANDMARKS = ((1, 1), (4, 4))
DEFAULT_SIZE = 6               # the paper's Spread grid
DEFAULT_MAX_STEPS = 20         # the paper's episode limit in steps
MIN_SIZE = 2                   # two distinct landmarks need two cells
MAX_SIZE = 24                  # the observation table has size**4 rows (24: 2.7 M floats)
#: The status of an episode that covers both landmarks: the episode's success.
SUCCESS = "COVERED"


class SpreadCore(GridCore):
    """Lean Spread core (domain contract of ``docs/architecture.md``).

    Parameters: ``size`` in [2, 24] (cells per side, default 6; the observation
    table holds size**4 rows), ``landmarks`` (two
    distinct ``(x, y)`` cells, default ``((1, 1), (4, 4))``), ``max_steps`` >= 1
    (default 20), ``rng`` (a ``numpy.random.Generator``) or ``seed`` (an int:
    ``default_rng(seed)``); with neither, ``default_rng()``.  ``reset(seed)`` reseeds.
    """

    name = "spread"
    agent_prefix = "agent"
    success_status = SUCCESS
    n_agents = N_AGENTS
    obs_dim = 6

    def __init__(self, size: int = DEFAULT_SIZE, landmarks: Sequence[tuple[int, int]] = DEFAULT_LANDMARKS,
                 max_steps: int = DEFAULT_MAX_STEPS, rng: np.random.Generator | None = None,
                 seed: int | None = None):
        check_int("size", size, MIN_SIZE, MAX_SIZE, type_error=ValueError, note=" (cells per side)")
        rng = episode_rng(max_steps, rng, seed)
        n = int(size)
        self.size = n
        self.max_steps = int(max_steps)
        try:
            n_landmarks = len(landmarks)
        except TypeError:
            raise TypeError(f"landmarks must be two (x, y) cells, got {landmarks!r}") from None
        if n_landmarks != 2:
            raise ValueError(f"landmarks must be exactly two (x, y) cells, got {n_landmarks}")
        l1 = self._cell(landmarks[0], "landmark 1")
        l2 = self._cell(landmarks[1], "landmark 2")
        if l1 == l2:
            raise ValueError(f"the two landmarks must be distinct cells, got {list(landmarks)}")
        self.landmarks = ((l1 % n, l1 // n), (l2 % n, l2 // n))
        self._l1, self._l2 = l1, l2
        self._rng = rng
        n_cells = n * n
        self._n_cells = n_cells
        move = []
        for c in range(n_cells):
            x0, y0 = c % n, c // n
            for dx, dy in ACTION_DELTAS:
                x, y = x0 + dx, y0 + dy
                if not (0 <= x < n and 0 <= y < n):
                    x, y = x0, y0                 # a wall: stay
                move.append(x + n * y)
        self._move = move                          # move[c * N_ACTIONS + a] -> cell
        me, other = np.divmod(np.arange(n_cells * n_cells), n_cells)
        x, y = me % n, me // n
        table = np.stack([other % n - x, other // n - y,
                          (l1 % n) - x, (l1 // n) - y, (l2 % n) - x, (l2 // n) - y], axis=1) / n
        table.flags.writeable = False
        self._table = table                        # row me * n_cells + other
        self._p0 = self._p1 = 0

    def _both_covered(self, p0: int, p1: int) -> bool:
        l1, l2 = self._l1, self._l2
        return (p0 == l1 and p1 == l2) or (p0 == l2 and p1 == l1)

    def reset(self, seed: int | None = None) -> None:
        """Start an episode at random cells (``seed`` reseeds the generator)."""
        self._reseed(seed)
        n_cells = self._n_cells
        while True:
            p0 = int(self._uniform() * n_cells)
            p1 = int(self._uniform() * n_cells)
            if not self._both_covered(p0, p1):
                break
        self._start(p0, p1)

    def set_positions(self, agents: Sequence[tuple[int, int]]) -> None:
        """Start an episode from two given ``(x, y)`` cells (for tests; overlap allowed)."""
        if len(agents) != N_AGENTS:
            raise ValueError(f"agents must hold {N_AGENTS} (x, y) cells, got {len(agents)}")
        self._start(self._cell(agents[0], "agent 0"), self._cell(agents[1], "agent 1"))

    def _start(self, p0: int, p1: int) -> None:
        self._p0, self._p1 = p0, p1
        self._started()

    def positions(self) -> list[tuple[int, int]]:
        """The two agents' current cells as ``(x, y)``."""
        n = self.size
        return [(self._p0 % n, self._p0 // n), (self._p1 % n, self._p1 // n)]

    def cells(self) -> tuple[int, ...]:
        """Flat cells (``x + size * y``) of the two agents."""
        return (self._p0, self._p1)

    def deciders(self) -> list[int]:
        """Both agents while the episode runs, else empty."""
        return [] if self.done else [0, 1]

    def observation(self, i: int) -> np.ndarray:
        """Agent ``i``'s 6 normalised relative coordinates (a read-only table row)."""
        if i == 0:
            return self._table[self._p0 * self._n_cells + self._p1]
        if i == 1:
            return self._table[self._p1 * self._n_cells + self._p0]
        raise ValueError(f"agent index must be 0 or 1, got {i!r}")

    def step(self, actions: Sequence[int]) -> tuple[float, bool, int]:
        """Move both agents; ``(reward, done, 1)`` with reward in {-1, 0, +1}."""
        if self.done:
            raise RuntimeError("step() called on a finished episode; call reset() first")
        if len(actions) != N_AGENTS:
            raise ValueError(f"actions must hold one action per agent ({N_AGENTS}), got {len(actions)}")
        a0, a1 = actions
        na = N_ACTIONS
        if not (0 <= a0 < na and 0 <= a1 < na):
            raise ValueError(f"actions must be ints in [0, {na}) (Stay, Up, Down, Left, Right), got {list(actions)}")
        move = self._move
        try:
            p0 = move[self._p0 * na + a0]
            p1 = move[self._p1 * na + a1]
        except TypeError:
            raise TypeError(f"actions must be ints in [0, {na}), got {list(actions)}") from None
        self._p0, self._p1 = p0, p1
        l1, l2 = self._l1, self._l2
        covered = (p0 == l1 or p1 == l1) + (p0 == l2 or p1 == l2)
        return self._end_step(actions, covered == 2, float(covered - 1))


class SpreadParallelEnv(GridParallelEnv):
    """PettingZoo parallel Spread; agents ``agent_0`` and ``agent_1``."""

    metadata = {"name": "spread_v0", "render_modes": [], "is_parallelizable": True}


def parallel_env(grid_size: int = DEFAULT_SIZE, landmarks: Sequence[tuple[int, int]] = DEFAULT_LANDMARKS,
                 max_steps: int = DEFAULT_MAX_STEPS, record=None, record_mode: str = "all") -> SpreadParallelEnv:
    """PettingZoo parallel Spread environment (see the module docstring) on a ``grid_size`` x ``grid_size``
    grid (default 6); ``record``: a ``.rrd`` path recording every episode (``record_mode="all"``) or the
    covered ones (``"goals"``)."""
    return SpreadParallelEnv(SpreadCore(grid_size, landmarks, max_steps), record=record, record_mode=record_mode)
