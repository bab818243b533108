"""Half Field Offense, every attacker an agent, against the goalkeeper (PettingZoo; docs/hfo.md).

| | |
|---|---|
| Import | `from hfo_sim.envs import hfo_v0` |
| Actions | Discrete, masked |
| Parallel API | Yes (`hfo_v0.parallel_env()`); AEC: `hfo_v0.env()` |
| Manual Control | No |
| Agents | `agents = ['offense_0', 'offense_1', 'offense_2']` (`offense`, 1 to 4; default 3) |
| Action Shape | (1,) |
| Action Values | Discrete(5): 0 SHOOT, 1 PASS_NEAR, 2 PASS_FAR, 3 DRIBBLE, 4 MOVE |
| Observation Shape | Dict: `observation` (6,), `action_mask` (5,) |
| Observation Values | `observation` [-1, 1] (the six HFO features), `action_mask` {0, 1} |
| State Shape | (6 x offense,): the attackers' observations concatenated |
| State Values | [-1, 1] |
| Rewards | shared: +1 GOAL, -1 CAPTURED_BY_DEFENSE or OUT_OF_BOUNDS, 0 otherwise |
| Episode end | termination at GOAL, CAPTURED_BY_DEFENSE, OUT_OF_BOUNDS; truncation at OUT_OF_TIME |

An attacker decides only when it can kick (mask: all five actions); every other one plays
MOVE (mask: MOVE only) and may be left out of a parallel step's actions. One step runs the
simulation until the next decision or the end of the trial. The arguments, masks and infos
are those of :class:`hfo_sim.envs.parallel_env.HFOParallelEnv`.
"""

from __future__ import annotations

from pettingzoo.utils.conversions import parallel_to_aec

from .parallel_env import HFOParallelEnv, parallel_env

__all__ = ["env", "parallel_env", "raw_env", "HFOParallelEnv"]


def env(**kwargs):
    """The AEC version (``pettingzoo.utils.conversions.parallel_to_aec`` of :func:`parallel_env`): the
    agents act in turn, every one of them, MOVE for those that cannot kick
    (``illegal_action="move"`` by default, so an unmasked MOVE-less pick is replaced by MOVE)."""
    kwargs.setdefault("illegal_action", "move")
    return parallel_to_aec(parallel_env(**kwargs))


raw_env = env
