"""Predator-Prey: four predators learn to surround a prey on a torus (PettingZoo; docs/grid.md).

| | |
|---|---|
| Import | `from hfo_sim.envs import predator_prey_v0` |
| Actions | Discrete |
| Parallel API | Yes (`predator_prey_v0.parallel_env()`); AEC: `predator_prey_v0.env()` |
| Manual Control | No |
| Agents | `agents = ['predator_0', 'predator_1', 'predator_2', 'predator_3']` |
| Agents | 4 |
| Action Shape | (1,) |
| Action Values | Discrete(5): 0 Stay, 1 Up (y + 1), 2 Down, 3 Left (x - 1), 4 Right |
| Observation Shape | (8,): relative (x, y) of the other three predators and of the prey, divided by N |
| Observation Values | [-0.5, 0.5) on the torus, [-1, 1] on a bounded grid |
| State Shape | (32,): the four observations concatenated |
| State Values | [-1, 1] |
| Rewards | shared: 1 on capture, else 0 |
| Episode end | termination at CAPTURED; truncation at OUT_OF_TIME (`max_steps`, 2,500) |

Arguments: ``grid_size`` (N, default 5), ``wrap`` (torus, default True), ``max_steps``,
``prey_random`` (0.2), ``record`` / ``record_mode``; see :mod:`hfo_sim.grid.predator_prey`.
"""

from __future__ import annotations

from pettingzoo.utils.conversions import parallel_to_aec

from hfo_sim.grid.predator_prey import PredatorPreyParallelEnv, parallel_env

__all__ = ["env", "parallel_env", "raw_env", "PredatorPreyParallelEnv"]


def env(**kwargs):
    """The AEC version (``pettingzoo.utils.conversions.parallel_to_aec`` of :func:`parallel_env`)."""
    return parallel_to_aec(parallel_env(**kwargs))


raw_env = env
