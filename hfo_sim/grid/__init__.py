"""Grid domains of the PSAF paper (docs/grid.md): Predator-Prey and Spread.

:mod:`hfo_sim.grid.base` holds what both share (cells, actions, the random stream, the observer
hook); each domain module offers a lean core (``PredatorPreyCore``, ``SpreadCore``) honouring
the domain contract of ``docs/architecture.md`` and a PettingZoo ``parallel_env(...)`` built on
it (:class:`hfo_sim.envs.grid_env.GridParallelEnv`; the versioned modules
:mod:`hfo_sim.envs.predator_prey_v0` and :mod:`hfo_sim.envs.spread_v0` add the AEC ``env()``).
"""

from __future__ import annotations

from hfo_sim.envs.grid_env import GridParallelEnv

from .base import ACTION_DELTAS, ACTION_NAMES, DOWN, LEFT, N_ACTIONS, RIGHT, STAY, UP
from .predator_prey import PredatorPreyCore
from .spread import SpreadCore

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
