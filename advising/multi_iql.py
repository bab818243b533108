"""Multi-IQL: independent learners that never communicate (Claus and Boutilier
1998, "The Dynamics of Reinforcement Learning in Cooperative Multiagent Systems";
the paper's baseline).

``decide`` is the agent's own ε-greedy choice, ``act(state, explore=True)``; no
random draw from the strategy rng, no event, no budget spent. Options are
accepted (and validated) so the same option dict fits every strategy.
"""

from __future__ import annotations

from numbers import Integral

from .base import Strategy


class MultiIQL(Strategy):
    """No communication; see the module docstring."""

    name = "multi-iql"

    def decide(self, i: int, state, episode: int, step: int) -> int:
        if not (isinstance(i, Integral) and 0 <= i < self.n_agents):
            self._check_agent(i)
        return self.agents[i].act(state, explore=True)
