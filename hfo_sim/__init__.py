"""hfo_sim: a fast 2D simulator of RoboCup Half Field Offense and a MARL knowledge-sharing toolkit.

Exports ``Action``, ``Status`` (:mod:`hfo_sim.constants`), ``HFOGame``
(:mod:`hfo_sim.game`) and ``parallel_env`` (PettingZoo, :mod:`hfo_sim.envs.hfo_v0`);
the last two are imported on first use, so ``import hfo_sim`` stays light: it loads
neither the engine nor gymnasium nor pettingzoo.

The Gymnasium environment ``hfo_sim/HFO-v0`` (entry point ``hfo_sim.envs.gym_env:HFOEnv``, vector
entry point ``hfo_sim.envs.vector_env:HFOVectorEnv`` for ``gymnasium.make_vec``) is registered as soon as both this package and gymnasium are imported, in either order: now if
gymnasium is already loaded, else by a one-shot import hook the moment it is (so
``import hfo_sim; import gymnasium as gym; gym.make("hfo_sim/HFO-v0")`` works, and a program
that only uses the keepers or the grid cores never loads gymnasium).
"""

from __future__ import annotations

import importlib
import importlib.abc
import importlib.util
import sys

from hfo_sim.constants import Action, Status

__all__ = ["Action", "Status", "HFOGame", "parallel_env", "GYM_ENV_ID"]

#: The Gymnasium id of :class:`hfo_sim.envs.gym_env.HFOEnv`.
GYM_ENV_ID = "hfo_sim/HFO-v0"
_GYM_ENTRY_POINT = "hfo_sim.envs.gym_env:HFOEnv"
_GYM_VECTOR_ENTRY_POINT = "hfo_sim.envs.vector_env:HFOVectorEnv"


def _register_gym_env(gymnasium) -> None:
    if GYM_ENV_ID not in gymnasium.registry:
        gymnasium.register(id=GYM_ENV_ID, entry_point=_GYM_ENTRY_POINT, vector_entry_point=_GYM_VECTOR_ENTRY_POINT)


class _RegisterWhenGymnasiumLoads(importlib.abc.MetaPathFinder, importlib.abc.Loader):
    """Import hook: lets gymnasium load as usual, then registers the environment (once; removes itself)."""

    def find_spec(self, name, path=None, target=None):
        if name != "gymnasium":
            return None
        sys.meta_path.remove(self)
        spec = importlib.util.find_spec(name)
        if spec is None or spec.loader is None:
            return spec
        self._loader = spec.loader
        spec.loader = self
        return spec

    def create_module(self, spec):
        return self._loader.create_module(spec)

    def exec_module(self, module):
        module.__spec__.loader = self._loader
        self._loader.exec_module(module)
        _register_gym_env(module)


if "gymnasium" in sys.modules:
    _register_gym_env(sys.modules["gymnasium"])
elif not any(isinstance(f, _RegisterWhenGymnasiumLoads) for f in sys.meta_path):
    sys.meta_path.insert(0, _RegisterWhenGymnasiumLoads())

_LAZY = {"HFOGame": "hfo_sim.game", "parallel_env": "hfo_sim.envs.hfo_v0"}


def __getattr__(name: str):
    if name in _LAZY:
        value = getattr(importlib.import_module(_LAZY[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'hfo_sim' has no attribute {name!r}")


def __dir__():
    return sorted(list(globals()) + __all__)
