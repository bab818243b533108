"""The environments, imported on first use (``import hfo_sim.envs`` loads no simulator).

PettingZoo-style versioned modules, each with ``parallel_env()``, the AEC ``env()`` and a
summary table in its docstring: :mod:`hfo_sim.envs.hfo_v0`, :mod:`hfo_sim.envs.predator_prey_v0`,
:mod:`hfo_sim.envs.spread_v0`. The Gymnasium environment ``HFOEnv`` (one learning attacker;
registered as ``hfo_sim/HFO-v0``) is :mod:`hfo_sim.envs.gym_env`, its vector form ``HFOVectorEnv``
(``gymnasium.make_vec``) :mod:`hfo_sim.envs.vector_env`; the classes underneath are
``HFOParallelEnv`` (:mod:`hfo_sim.envs.parallel_env`; N fields of it stepped together:
``HFOParallelVectorEnv``, :mod:`hfo_sim.envs.parallel_vector_env`) and ``GridParallelEnv``
(:mod:`hfo_sim.envs.grid_env`); :mod:`hfo_sim.envs.common` is what the HFO wrappers share.
"""

from __future__ import annotations

import importlib

__all__ = ["HFOEnv", "HFOVectorEnv", "HFOParallelEnv", "HFOParallelVectorEnv", "GridParallelEnv", "parallel_env", "hfo_v0", "predator_prey_v0", "spread_v0"]

_WHERE = {"HFOEnv": "hfo_sim.envs.gym_env", "HFOVectorEnv": "hfo_sim.envs.vector_env",
          "HFOParallelVectorEnv": "hfo_sim.envs.parallel_vector_env", "HFOParallelEnv": "hfo_sim.envs.parallel_env",
          "GridParallelEnv": "hfo_sim.envs.grid_env", "parallel_env": "hfo_sim.envs.parallel_env"}
_MODULES = ("hfo_v0", "predator_prey_v0", "spread_v0")


def __getattr__(name: str):
    if name in _MODULES:
        return importlib.import_module(f"hfo_sim.envs.{name}")
    if name in _WHERE:
        return getattr(importlib.import_module(_WHERE[name]), name)
    raise AttributeError(f"module 'hfo_sim.envs' has no attribute {name!r}")


def __dir__():
    return sorted(list(globals()) + __all__)
