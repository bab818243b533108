"""hfo_sim: a fast 2D simulator of RoboCup Half Field Offense and a MARL knowledge-sharing toolkit.

Exports ``Action``, ``Status`` (:mod:`hfo_sim.constants`), ``HFOGame``
(:mod:`hfo_sim.game`) and ``parallel_env`` (PettingZoo, :mod:`hfo_sim.envs.parallel_env`);
the last two are imported on first use, so ``import hfo_sim`` stays light (it does
not load pymunk or pettingzoo). Importing the package registers the Gymnasium
environment ``hfo_sim/HFO-v0`` (entry point ``hfo_sim.envs.gym_env:HFOEnv``).
"""

from __future__ import annotations

import importlib

import gymnasium

from hfo_sim.constants import Action, Status

__all__ = ["Action", "Status", "HFOGame", "parallel_env"]

if "hfo_sim/HFO-v0" not in gymnasium.registry:
    gymnasium.register(id="hfo_sim/HFO-v0", entry_point="hfo_sim.envs.gym_env:HFOEnv")

_LAZY = {"HFOGame": "hfo_sim.game", "parallel_env": "hfo_sim.envs.parallel_env"}


def __getattr__(name: str):
    if name in _LAZY:
        value = getattr(importlib.import_module(_LAZY[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'hfo_sim' has no attribute {name!r}")


def __dir__():
    return sorted(list(globals()) + __all__)
