"""Predator-Prey pursuit on an N x N grid (docs/grid.md; the PSAF paper, section 5.1).

Four predators (the learning agents, indices 0-3) chase one prey.  Cells are
``(x, y)`` with ``x, y`` in ``[0, N)``; actions ``Stay=0, Up=1 (y+1), Down=2
(y-1), Left=3 (x-1), Right=4 (x+1)``.  One step = every agent acts once.

Rules (the choices the paper leaves open are marked *choice*):

* **Topology.** ``wrap=True`` (default) makes the grid a torus, the classic
  pursuit setting: on a bounded grid a prey in a corner (or on an edge) lacks
  four neighbouring cells and can never be surrounded by four predators, so the
  capture rule of the paper would be unreachable there.  ``wrap=False`` gives a
  bounded grid where a move into a wall leaves the agent where it is.
* **One agent per cell; conflicts** (*choice*): every step the five movers
  (the four predators and the prey) are resolved one after another in a
  uniformly random order drawn from the core's generator; a mover whose target
  cell is occupied at its turn (by an agent that has not moved away yet, or
  that moved in earlier) stays put.  So of two predators heading for the same
  free cell the earlier one gets it, and following an agent that moves away
  succeeds only if the leader is resolved first.
* **Prey** (*choice* of distance and timing): it decides from the positions at
  the start of the step, like the predators.  With probability
  ``prey_random`` (0.2) it takes a uniformly random action among the five;
  otherwise it takes the action (Stay included; moves into walls or
  predator-occupied cells excluded) whose target cell maximises the **sum** of
  Manhattan distances to the four predators (toroidal when wrapping:
  per axis ``min(|d|, N - |d|)``); ties are broken uniformly at random.
* **Capture**: after all moves, when the four cardinal neighbours of the prey
  (wrapped on the torus) are all predators.  Every predator then receives 1
  and the episode ends with status ``"CAPTURED"``; otherwise the reward is 0.
  After ``max_steps`` (2,500) steps without capture the status is
  ``"OUT_OF_TIME"``.  A capture on the last step counts as a capture.
* **Starts**: the five agents occupy distinct uniformly random cells; a start
  that is already a capture is redrawn (*choice*).

Observation of predator ``i`` (8 values, float64): the relative ``(x, y)`` of
the other three predators in index order, then of the prey, each divided by
``N``.  On the torus the offset per axis is wrapped to ``[-N/2, N/2)``
(``[-(N//2), N - 1 - N//2]`` for odd N), so the values lie in ``[-0.5, 0.5)``;
on the bounded grid they lie in ``[-(N-1)/N, (N-1)/N]``.  Both are in [-1, 1].

Randomness: one ``numpy.random.Generator`` (``rng`` argument, or
``default_rng(seed)`` at ``reset(seed)``); uniforms are drawn in blocks and
consumed in a fixed order, so a seed fixes every episode bit for bit.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence

import numpy as np

from hfo_sim.checks import check_int
from hfo_sim.envs.grid_env import GridParallelEnv

from .base import ACTION_DELTAS, N_ACTIONS, GridCore, episode_rng

#: Cells per side used by default everywhere (this core, ``parallel_env``, ``hfo_sim.train``): 5, not
#: 10, on which untrained predators never capture, so nothing is learnt (docs/grid.md,
#: docs/predator_prey_study.md); ``grid_size=10`` gives the larger grid.
DEFAULT_SIZE = 5
#: The smallest grid (cells per side): a prey needs four distinct neighbours.
MIN_SIZE = 3
#: The largest grid accepted (cells per side); the core's tables grow with size**2.
MAX_SIZE = 100
#: Episode limit in steps (the paper's protocol, docs/protocols.md).
DEFAULT_MAX_STEPS = 2500
#: Probability that the prey takes a uniformly random action (the paper, section 5.1).
DEFAULT_PREY_RANDOM = 0.2
#: The status of a capture: the episode's success.
SUCCESS = "CAPTURED"
N_PREDATORS = 4
_PREY = N_PREDATORS            # mover index of the prey in the resolution order
_N_MOVERS = N_PREDATORS + 1
_PERMUTATIONS = tuple(itertools.permutations(range(_N_MOVERS)))   # 120 orders
_N_PERMS = len(_PERMUTATIONS)
#: Grids up to this many cells per side keep per-cell-pair tables of the observation and the prey's distances.
TABLE_SIZE = 10
#: Mover indices seen by predator i, in observation order (other predators, then the prey).
_OTHERS = tuple(tuple(j for j in range(_N_MOVERS) if j != i) for i in range(N_PREDATORS))


class _CellPairDistance:
    """The prey's distance term of a cell pair, ``d[me * n_cells + other]``: the toroidal (or plain)
    Manhattan distance between the two cells, computed at each lookup (what the table holds on
    grids up to TABLE_SIZE cells per side)."""

    def __init__(self, core):
        self._core = core

    def __getitem__(self, key: int) -> int:
        core = self._core
        c, o = divmod(key, core._n_cells)
        xs, ys, absd, n = core._xs, core._ys, core._absd, core.size
        return absd[xs[o] + n - xs[c]] + absd[ys[o] + n - ys[c]]


class PredatorPreyCore(GridCore):
    """Lean Predator-Prey core (domain contract of ``docs/architecture.md``).

    Parameters: ``size`` N in [3, 100] (cells per side, default 5), ``wrap`` (torus,
    default True), ``max_steps`` >= 1 (default 2,500), ``prey_random`` in
    [0, 1] (probability of a random prey action, default 0.2), ``rng`` (a
    ``numpy.random.Generator``) or ``seed`` (an int: ``default_rng(seed)``);
    with neither, ``default_rng()``.  ``reset(seed)`` reseeds.
    """

    name = "predator-prey"
    agent_prefix = "predator"
    extra_bodies = ("prey",)
    success_status = SUCCESS
    n_agents = N_PREDATORS
    obs_dim = 2 * N_PREDATORS

    def __init__(self, size: int = DEFAULT_SIZE, wrap: bool = True, max_steps: int = DEFAULT_MAX_STEPS,
                 prey_random: float = DEFAULT_PREY_RANDOM, rng: np.random.Generator | None = None,
                 seed: int | None = None):
        check_int("size", size, MIN_SIZE, MAX_SIZE, type_error=ValueError, note=" (cells per side)")
        if not isinstance(wrap, (bool, np.bool_)):
            raise TypeError(f"wrap must be a bool, got {type(wrap).__name__}")
        rng = episode_rng(max_steps, rng, seed)
        if not isinstance(prey_random, (int, float, np.floating, np.integer)) or not 0.0 <= prey_random <= 1.0:
            raise ValueError(f"prey_random must be a probability in [0, 1], got {prey_random!r}")
        n = int(size)
        self.size = n
        self.wrap = bool(wrap)
        self.max_steps = int(max_steps)
        self.prey_random = float(prey_random)
        self._rng = rng
        n_cells = n * n
        self._n_cells = n_cells
        # Precomputed tables (plain Python lists: fastest for scalar lookups).
        xs = [c % n for c in range(n_cells)]
        ys = [c // n for c in range(n_cells)]
        self._xs, self._ys = xs, ys
        move = []
        for c in range(n_cells):
            for dx, dy in ACTION_DELTAS:
                x, y = xs[c] + dx, ys[c] + dy
                if self.wrap:
                    x, y = x % n, y % n
                elif not (0 <= x < n and 0 <= y < n):
                    x, y = xs[c], ys[c]          # a wall: stay
                move.append(x + n * y)
        self._move = move                         # move[c * N_ACTIONS + a] -> cell
        # Offsets d = b - a in [-(n-1), n-1], indexed by d + n.
        half = n // 2
        if self.wrap:
            wrapped = [((d + half) % n) - half for d in range(-n, n)]
            self._absd = [min(abs(d) % n, n - abs(d) % n) for d in range(-n, n)]
        else:
            wrapped = list(range(-n, n))
            self._absd = [abs(d) for d in range(-n, n)]
        self._rel = [w / n for w in wrapped]      # normalised observation offset
        # The per-pair terms by cell pair (me * n_cells + other): the observation's (x, y) offsets
        # (tabled on grids up to TABLE_SIZE cells per side, else None: observation()'s formula runs)
        # and the prey's distance term (a table, or on larger grids the same formula per lookup).
        self._pair_rel = None
        self._pair_dist = _CellPairDistance(self)
        if n <= TABLE_SIZE:
            absd, rel = self._absd, self._rel
            pairs = [(c, o) for c in range(n_cells) for o in range(n_cells)]
            self._pair_rel = [(rel[xs[o] - xs[c] + n], rel[ys[o] - ys[c] + n]) for c, o in pairs]
            self._pair_dist = [self._pair_dist[c * n_cells + o] for c, o in pairs]
        self._pos = [0] * _N_MOVERS               # cells of predators 0-3, prey at 4
        self._occ = bytearray(n_cells)            # 1 where an agent stands

    # --- randomness -------------------------------------------------------
    # --- episode ----------------------------------------------------------
    def reset(self, seed: int | None = None) -> None:
        """Start an episode at distinct random cells (``seed`` reseeds the generator)."""
        self._reseed(seed)
        n_cells = self._n_cells
        while True:
            cells: list[int] = []
            while len(cells) < _N_MOVERS:
                c = int(self._uniform() * n_cells)
                if c not in cells:
                    cells.append(c)
            self._place(cells)
            if not self._captured():
                self._started()
                return

    def set_positions(self, predators: Sequence[tuple[int, int]], prey: tuple[int, int]) -> None:
        """Start an episode from given cells (for tests and demonstrations).

        ``predators``: four ``(x, y)``; ``prey``: one ``(x, y)``; all distinct, in the grid.
        """
        if len(predators) != N_PREDATORS:
            raise ValueError(f"predators must hold {N_PREDATORS} (x, y) cells, got {len(predators)}")
        cells = [self._cell(p, f"predator {i}") for i, p in enumerate(predators)]
        cells.append(self._cell(prey, "prey"))
        if len(set(cells)) != _N_MOVERS:
            raise ValueError(f"agents must stand in distinct cells, got predators={list(predators)}, prey={prey}")
        self._place(cells)
        self._started()

    def _place(self, cells: list[int]) -> None:
        occ = self._occ
        for c in self._pos:
            occ[c] = 0
        self._pos[:] = cells
        for c in cells:
            occ[c] = 1

    def positions(self) -> tuple[list[tuple[int, int]], tuple[int, int]]:
        """Current ``(predator cells, prey cell)`` as ``(x, y)`` pairs."""
        xs, ys = self._xs, self._ys
        cells = [(xs[c], ys[c]) for c in self._pos]
        return cells[:N_PREDATORS], cells[_PREY]

    def cells(self) -> tuple[int, ...]:
        """Flat cells (``x + size * y``) of the four predators, then the prey."""
        return tuple(self._pos)

    def deciders(self) -> list[int]:
        """All four predators while the episode runs, else empty."""
        return [] if self.done else [0, 1, 2, 3]

    def observation(self, i: int) -> np.ndarray:
        """Predator ``i``'s 8 normalised relative coordinates (fresh float64 array)."""
        pos = self._pos
        try:
            if not 0 <= i < N_PREDATORS:
                raise IndexError
            me = pos[i]
        except (IndexError, TypeError):
            raise ValueError(f"agent index must be an int in [0, {N_PREDATORS}), got {i!r}") from None
        a, b, c, d = _OTHERS[i]
        a, b, c, d = pos[a], pos[b], pos[c], pos[d]
        pair = self._pair_rel
        if pair is not None:
            me *= self._n_cells
            return np.array(pair[me + a] + pair[me + b] + pair[me + c] + pair[me + d])
        xs, ys, rel, n = self._xs, self._ys, self._rel, self.size
        mx, my = xs[me] - n, ys[me] - n
        return np.array((rel[xs[a] - mx], rel[ys[a] - my], rel[xs[b] - mx], rel[ys[b] - my],
                         rel[xs[c] - mx], rel[ys[c] - my], rel[xs[d] - mx], rel[ys[d] - my]))

    def observations(self) -> np.ndarray:
        """Every predator's :meth:`observation` at once: a fresh (4, 8) float64 array, row ``i`` predator
        ``i``'s (the runner reads the rows; one array instead of four)."""
        pair = self._pair_rel
        if pair is None:
            return np.stack([self.observation(i) for i in range(N_PREDATORS)])
        p0, p1, p2, p3, p4 = self._pos
        n_cells = self._n_cells
        b0, b1, b2, b3 = p0 * n_cells, p1 * n_cells, p2 * n_cells, p3 * n_cells
        return np.array((pair[b0 + p1] + pair[b0 + p2] + pair[b0 + p3] + pair[b0 + p4],
                         pair[b1 + p0] + pair[b1 + p2] + pair[b1 + p3] + pair[b1 + p4],
                         pair[b2 + p0] + pair[b2 + p1] + pair[b2 + p3] + pair[b2 + p4],
                         pair[b3 + p0] + pair[b3 + p1] + pair[b3 + p2] + pair[b3 + p4]))

    def _captured(self) -> bool:
        p = self._pos[_PREY]
        move, occ = self._move, self._occ
        b = p * N_ACTIONS
        for a in range(1, N_ACTIONS):            # the four moves: every neighbouring cell
            c = move[b + a]
            if c == p or not occ[c]:     # a wall (bounded) or an empty cell
                return False
        return True

    def _prey_action(self) -> int:
        """The prey's intended action from the start-of-step positions."""
        u = self._uniform
        if self.prey_random > 0.0 and u() < self.prey_random:
            return int(u() * N_ACTIONS)
        pos, move, occ, dist = self._pos, self._move, self._occ, self._pair_dist
        p = pos[_PREY]
        n_cells = self._n_cells
        p0, p1, p2, p3 = pos[0], pos[1], pos[2], pos[3]
        best = -1
        ties = 0
        choice = 0
        b = p * N_ACTIONS
        for a in range(N_ACTIONS):
            c = move[b + a]
            if a and (c == p or occ[c]):
                continue                 # a wall or a predator: not a candidate
            c *= n_cells
            d = dist[c + p0] + dist[c + p1] + dist[c + p2] + dist[c + p3]
            if d > best:
                best, ties, choice = d, 1, a
            elif d == best:
                ties += 1
                # reservoir choice: each tied action ends up chosen with prob 1/ties
                if u() * ties < 1.0:
                    choice = a
        return choice

    def step(self, actions: Sequence[int]) -> tuple[float, bool, int]:
        """Move everyone (random resolution order), check capture; ``(reward, done, 1)``."""
        if self.done:
            raise RuntimeError("step() called on a finished episode; call reset() first")
        if len(actions) != N_PREDATORS:
            raise ValueError(f"actions must hold one action per predator ({N_PREDATORS}), got {len(actions)}")
        a0, a1, a2, a3 = actions
        na = N_ACTIONS
        if not (0 <= a0 < na and 0 <= a1 < na and 0 <= a2 < na and 0 <= a3 < na):
            raise ValueError(f"actions must be ints in [0, {na}) (Stay, Up, Down, Left, Right), got {list(actions)}")
        intent = (a0, a1, a2, a3, self._prey_action())
        order = _PERMUTATIONS[int(self._uniform() * _N_PERMS)]
        pos, move, occ = self._pos, self._move, self._occ
        try:
            for j in order:
                c = pos[j]
                t = move[c * na + intent[j]]
                if not occ[t]:
                    occ[c] = 0
                    occ[t] = 1
                    pos[j] = t
        except TypeError:
            raise TypeError(f"actions must be ints in [0, {na}), got {list(actions)}") from None
        return self._end_step(actions, self._captured(), 0.0)


class PredatorPreyParallelEnv(GridParallelEnv):
    """PettingZoo parallel Predator-Prey; agents ``predator_0`` .. ``predator_3``."""

    metadata = {"name": "predator_prey_v0", "render_modes": [], "is_parallelizable": True}


def parallel_env(grid_size: int = DEFAULT_SIZE, wrap: bool = True, max_steps: int = DEFAULT_MAX_STEPS,
                 prey_random: float = DEFAULT_PREY_RANDOM, record=None, record_mode: str = "all") -> PredatorPreyParallelEnv:
    """PettingZoo parallel Predator-Prey environment (see the module docstring) on a ``grid_size`` x
    ``grid_size`` grid (default 5, as ``hfo_sim.train --grid-size``); ``record``: a ``.rrd`` path
    recording every episode (``record_mode="all"``) or the captures (``"goals"``)."""
    return PredatorPreyParallelEnv(PredatorPreyCore(grid_size, wrap, max_steps, prey_random),
                                   record=record, record_mode=record_mode)
