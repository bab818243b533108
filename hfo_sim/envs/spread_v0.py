"""Spread: two agents learn to cover two landmarks on a 6 x 6 grid (PettingZoo; docs/grid.md).

| | |
|---|---|
| Import | `from hfo_sim.envs import spread_v0` |
| Actions | Discrete |
| Parallel API | Yes (`spread_v0.parallel_env()`); AEC: `spread_v0.env()` |
| Manual Control | No |
| Agents | `agents = ['agent_0', 'agent_1']` |
| Agents | 2 |
| Action Shape | (1,) |
| Action Values | Discrete(5): 0 Stay, 1 Up (y + 1), 2 Down, 3 Left (x - 1), 4 Right |
| Observation Shape | (6,): relative (x, y) of the other agent and of both landmarks, divided by the grid size |
| Observation Values | [-5/6, 5/6] on the default grid |
| State Shape | (12,): the two observations concatenated |
| State Values | [-1, 1] |
| Rewards | shared, per step: +1 both landmarks covered, 0 one, -1 none |
| Episode end | termination at COVERED; truncation at OUT_OF_TIME (`max_steps`, 20) |

Arguments: ``grid_size`` (default 6), ``landmarks`` (default (1, 1) and (4, 4)), ``max_steps``,
``record`` / ``record_mode``; see :mod:`hfo_sim.grid.spread`.
"""

from __future__ import annotations

from pettingzoo.utils.conversions import parallel_to_aec

from hfo_sim.grid.spread import SpreadParallelEnv, parallel_env

__all__ = ["env", "parallel_env", "raw_env", "SpreadParallelEnv"]


def env(**kwargs):
    """The AEC version (``pettingzoo.utils.conversions.parallel_to_aec`` of :func:`parallel_env`)."""
    return parallel_to_aec(parallel_env(**kwargs))


raw_env = env
