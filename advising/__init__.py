"""Advising strategies for teams of Q-learners under ask/give budgets.

``make_strategy(name, agents, b_ask, b_give, rng, **options)`` with ``name`` one
of ``psaf`` (the paper's partaker-sharer framework), ``adhoctd`` (action
advising, Silva et al. 2017), ``adhoctd-q`` (AdhocTD asking/giving with
Q-values, the paper's variant) and ``multi-iql`` (no communication).

Budgets are per agent: non-negative ints or ``math.inf``. Options (all keyword,
accepted by every strategy): ``v_a=0.5``, ``v_b=1.5``,
``ask_after_first_episode=False``, ``ask_once_per_state=False``,
``selection="random"``; the paper's values per domain are in the domains' registry
entries of ``hfo_sim`` (docs/advising.md), which the experiment runner passes. The strategy exposes ``decide(i, state, episode, step) -> int``,
``end_episode(episode)``, ``spent_ask``, ``spent_give``, ``asks`` (int64 arrays,
one entry per agent) and ``events`` (:class:`EventLog`).
"""

from __future__ import annotations

from .adhoc_td import AdhocTD
from .adhoc_td_q import AdhocTDQ
from .base import SELECTIONS, EventLog, Strategy, p_ask, p_give, xi
from .multi_iql import MultiIQL
from .psaf import PSAF

STRATEGIES = {cls.name: cls for cls in (PSAF, AdhocTD, AdhocTDQ, MultiIQL)}

_OPTIONS = ("v_a", "v_b", "ask_after_first_episode", "ask_once_per_state", "selection")


def make_strategy(name: str, agents, b_ask, b_give, rng, **options) -> Strategy:
    """Build the advising strategy ``name`` for the team ``agents``.

    ``b_ask``/``b_give``: per-agent budgets (int >= 0 or ``math.inf``);
    ``rng``: ``numpy.random.Generator``; ``options``: see the package docstring.
    """
    cls = STRATEGIES.get(name) if isinstance(name, str) else None
    if cls is None:
        raise ValueError(f"unknown strategy {name!r}; choose one of {', '.join(STRATEGIES)}")
    unknown = sorted(set(options) - set(_OPTIONS))
    if unknown:
        raise TypeError(f"unknown option(s) {', '.join(unknown)} for {name}; allowed: {', '.join(_OPTIONS)}")
    return cls(agents, b_ask, b_give, rng, **options)


__all__ = ["make_strategy", "STRATEGIES", "SELECTIONS", "EventLog", "Strategy",
           "PSAF", "AdhocTD", "AdhocTDQ", "MultiIQL", "p_ask", "p_give", "xi"]
