"""Multi-IQL: independent learners that never communicate (Claus and Boutilier
1998, "The Dynamics of Reinforcement Learning in Cooperative Multiagent Systems";
the paper's baseline).

``decide`` is the agent's own ε-greedy choice, ``act(state, explore=True)``; no
random draw from the strategy rng, no event, no budget spent. Options are
accepted (and validated) so the same option dict fits every strategy.
"""

from __future__ import annotations

from .base import Strategy


class MultiIQL(Strategy):
    """No communication; see the module docstring."""

    name = "multi-iql"
    #: ``decide(i, s, ...)`` is ``agents[i].act(s, explore=True)``, nothing else: the runner may make it and
    #: the agent's update one call (``act_and_update``)
    decides_alone = True

    def decide(self, i: int, state, episode: int, step: int) -> int:
        """The agent's own ε-greedy action, ``act(state, explore=True)``: :meth:`Strategy.decide`
        when nobody asks, without its calls."""
        if not (type(i) is int and 0 <= i < self.n_agents):
            self._check_agent(i)
        return self.agents[i].act(state, explore=True)

    def _try_ask(self, i: int, state, episode: int) -> bool:
        return False                # never asks: decide is the agent's own ε-greedy choice

    def _gather(self, i: int, state, episode: int, step: int) -> list:
        return []
