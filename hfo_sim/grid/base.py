"""What both grid domains share (docs/grid.md, "Conventions both share"): cells, actions, argument
checks, the block-drawn random stream and the observer hook.

* a cell is ``(x, y)`` with integer ``x`` (column) and ``y`` (row), both in ``[0, size)``; its
  flat index is ``x + size * y``;
* actions ``Stay=0, Up=1, Down=2, Left=3, Right=4`` with ``Up = y + 1``, ``Down = y - 1``,
  ``Left = x - 1``, ``Right = x + 1``;
* time is counted in steps (one step = every agent acts once).

Observers never reach into a core: :class:`GridCore` gives every core ``cells()`` (the flat
cell of every body, the agents first) and ``step_hook``, called as ``hook(core, None, 0.0)``
when an episode starts and ``hook(core, actions, reward)`` after every step, with the core's
self-description (``name``, ``agent_prefix``, ``extra_bodies``, ``success_status``,
``action_names``) as class attributes.
"""

from __future__ import annotations

import numpy as np

from hfo_sim.checks import check_int

__all__ = ["STAY", "UP", "DOWN", "LEFT", "RIGHT", "N_ACTIONS", "ACTION_NAMES", "ACTION_DELTAS", "GridCore",
           "UniformStream", "cell_index", "episode_rng"]

#: Action ids shared by both grid domains (``Up`` is ``y + 1``).
STAY, UP, DOWN, LEFT, RIGHT = 0, 1, 2, 3, 4
N_ACTIONS = 5
ACTION_NAMES = ("Stay", "Up", "Down", "Left", "Right")
#: Cell displacement ``(dx, dy)`` of each action, indexed by action id.
ACTION_DELTAS = ((0, 0), (0, 1), (0, -1), (-1, 0), (1, 0))
#: The shared reward of the step that ends an episode in success (both domains: 1).
SUCCESS_REWARD = 1.0
#: Uniforms drawn from a core's generator at a time.
UNIFORM_BLOCK = 4096


def episode_rng(max_steps, rng, seed) -> np.random.Generator:
    """Check the arguments both grid cores share and return their random generator.

    ``max_steps``: an int >= 1; ``rng``: a numpy Generator or None; ``seed``: an int or
    None (not both ``rng`` and ``seed``). Raises a one-line ValueError / TypeError.
    """
    check_int("max_steps", max_steps, 1, error=ValueError)
    if rng is not None and not isinstance(rng, np.random.Generator):
        raise TypeError(f"rng must be a numpy.random.Generator or None, got {type(rng).__name__}")
    if rng is not None and seed is not None:
        raise ValueError("give either rng or seed, not both")
    if seed is not None:
        check_int("seed", seed)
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
    """Uniforms in [0, 1) from ``self._rng``, drawn ``UNIFORM_BLOCK`` at a time (cheap per step), reseedable.

    Base of both grid cores; they set ``self._rng`` (from :func:`episode_rng`).

    The uniforms handed out are ``self._rng.random()``'s stream in order, whatever the block size
    (``rng.random(n)`` draws the same doubles as ``n`` calls of ``rng.random()``), so blocks change
    only when the generator is asked, not what a core sees. A reseed costs a new generator and a
    block, which is most of an evaluation episode of Spread; so the first ``PREFIX`` uniforms of
    each seed are kept (at most ``PREFIX_SEEDS`` seeds per core: the runner's evaluation reuses a
    fixed list of seeds) and a reseed to a kept seed starts from them, making the generator only
    if the episode consumes more (it then skips the kept prefix: the same stream).
    """

    BLOCK = UNIFORM_BLOCK
    PREFIX = 64
    PREFIX_SEEDS = 1024
    _u: list = []          # the current block (replaced, never mutated) and the next index in it
    _ui = 0
    _seed = None           # the seed of a kept prefix that is the current block, its generator not made yet
    _prefixes = None

    def _reseed(self, seed) -> None:
        """A new generator from ``seed`` and a fresh stream; ``None`` keeps the stream going.

        Raises TypeError for a seed that is not an int.
        """
        if seed is None:
            return
        seed = check_int("seed", seed)
        prefixes = self._prefixes
        if prefixes is None:
            prefixes = self._prefixes = {}     # this core's own: seed -> its first PREFIX uniforms
        prefix = prefixes.get(seed)
        if prefix is None:
            self._rng = np.random.default_rng(seed)
            prefix = self._rng.random(self.PREFIX).tolist()
            if len(prefixes) < self.PREFIX_SEEDS:
                prefixes[seed] = prefix
            self._seed = None
        else:
            self._seed = seed          # self._rng is made only when the prefix runs out
        self._u = prefix
        self._ui = 0

    def _uniform(self) -> float:
        i = self._ui
        if i >= len(self._u):
            if self._seed is not None:  # past a kept prefix: its generator, the prefix skipped
                self._rng = np.random.default_rng(self._seed)
                self._rng.random(len(self._u))
                self._seed = None
            self._u = self._rng.random(self.BLOCK).tolist()
            i = 0
        self._ui = i + 1
        return self._u[i]


class GridCore(UniformStream):
    """Base of the grid cores: the random stream, the episode counters and what observers see.

    Subclasses set the class attributes below, call :meth:`_started` when an episode starts
    and end every step with :meth:`_end_step`.
    """

    #: the domain's name (the registry's, docs/protocols.md) and its agents' names: ``<agent_prefix>_<i>``
    name = "grid"
    agent_prefix = "agent"
    #: the bodies after the agents in :meth:`cells` (Predator-Prey: the prey)
    extra_bodies: tuple = ()
    #: the status of a successful episode (``terminations`` of the environment; recordings' "goals")
    success_status = ""
    action_names = ACTION_NAMES
    n_actions = N_ACTIONS
    #: ``hook(core, actions, reward)``: called with ``(core, None, 0.0)`` when an episode starts and
    #: after every step; None (the default) costs nothing.
    step_hook = None
    done = True
    status = "IN_GAME"
    episode_cycles = 0

    def _cell(self, xy, what: str) -> int:
        return cell_index(xy, what, self.size)

    def _started(self) -> None:
        self.done = False
        self.status = "IN_GAME"
        self.episode_cycles = 0
        if self.step_hook is not None:
            self.step_hook(self, None, 0.0)

    def _end_step(self, actions, success: bool, reward: float) -> tuple[float, bool, int]:
        """Count the step; end the episode on success (reward ``SUCCESS_REWARD``) or at ``max_steps``
        (``OUT_OF_TIME``); tell the observer; the step's ``(reward, done, 1)``."""
        self.episode_cycles += 1
        if success:
            self.done = True
            self.status = self.success_status
            reward = SUCCESS_REWARD
        elif self.episode_cycles >= self.max_steps:
            self.done = True
            self.status = "OUT_OF_TIME"
        if self.step_hook is not None:
            self.step_hook(self, actions, reward)
        return reward, self.done, 1

    def cells(self) -> tuple[int, ...]:
        """The flat cell (``x + size * y``) of every body: the agents in index order, then ``extra_bodies``."""
        raise NotImplementedError
