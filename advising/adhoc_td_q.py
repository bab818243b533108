"""AdhocTD-Q, the paper's Q-value variant of AdhocTD (docs/advising.md).

Asking and giving as in :mod:`advising.adhoc_td`: agent i asks with
``P_ask(s) = (1 + v_a) ** -sqrt(n_visit_i(s))``; each other agent j with gives
left answers with ``P_give(s) = 1 - (1 + v_b) ** -(sqrt(n_visit_j(s)) * I_j(s))``,
but sends its greedy action a* *with its Q-value* ``Q_j(s, a*)``. Every value
sent spends one give of j; if anything arrived, i spends one ask and integrates
as PSAF does: Γ keeps one value per action (``selection="random"``, the paper's
choice, or ``"confident"``: the value whose giver updated ``(s, a*)`` most often,
``m_visit_j(s, a*)``, since AdhocTD-Q has no Ψ), replaces ``Q_i(s, a)`` via
``set_q`` and acts greedily (``greedy_action(state, training=True)``). Otherwise
it acts ε-greedily (``act(state, explore=True)``).

Draw order from the strategy rng per decision: [ask uniform] then, per giver in
index order, [give uniform, then tie draw when answering with tied maxima], then
per shared action in increasing order [Γ draw when several values for it].
Events are of kind ``"q_value"``.
"""

from __future__ import annotations

from .adhoc_td import AdhocTD
from .base import KIND_Q_VALUE, Strategy


class AdhocTDQ(AdhocTD):
    """AdhocTD asking/giving, PSAF integration; see the module docstring."""

    name = "adhoctd-q"
    _kind = KIND_Q_VALUE

    _use = Strategy._use            # integrate the Q-values as PSAF does, not AdhocTD's majority vote
