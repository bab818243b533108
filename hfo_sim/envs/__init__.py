"""Gymnasium and PettingZoo wrappers of :class:`hfo_sim.game.HFOGame`.

``HFOEnv`` (Gymnasium, one learning attacker; registered as ``hfo_sim/HFO-v0``)
and ``parallel_env`` / ``HFOParallelEnv`` (PettingZoo, every attacker an agent).
Imported lazily, so ``import hfo_sim.envs`` does not load the simulator.
"""

from __future__ import annotations

import importlib

__all__ = ["HFOEnv", "HFOParallelEnv", "parallel_env"]

_WHERE = {"HFOEnv": "hfo_sim.envs.gym_env", "HFOParallelEnv": "hfo_sim.envs.parallel_env",
          "parallel_env": "hfo_sim.envs.parallel_env"}


def __getattr__(name: str):
    if name in _WHERE:
        return getattr(importlib.import_module(_WHERE[name]), name)
    raise AttributeError(f"module 'hfo_sim.envs' has no attribute {name!r}")


def __dir__():
    return sorted(list(globals()) + __all__)
