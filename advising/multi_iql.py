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

    def _try_ask(self, i: int, state, episode: int) -> bool:
        return False                # never asks: decide is the agent's own ε-greedy choice

    def _gather(self, i: int, state, episode: int, step: int) -> list:
        return []
