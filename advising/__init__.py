"""Advising strategies for teams of Q-learners under ask/give budgets.

``make_strategy(name, agents, b_ask, b_give, rng, **options)`` with ``name`` one
of ``psaf`` (the paper's partaker-sharer framework), ``adhoctd`` (action
advising, Silva et al. 2017), ``adhoctd-q`` (AdhocTD asking/giving with
Q-values, the paper's variant) and ``multi-iql`` (no communication).

Budgets are per agent: non-negative ints or ``math.inf``. Options (all keyword,
accepted by every strategy): ``v_a=0.5``, ``v_b=1.5``,
``ask_after_first_episode=False``, ``ask_once_per_state=False``,
``selection="random"``; :data:`DOMAIN_DEFAULTS` holds the paper's values per
domain. The strategy exposes ``decide(i, state, episode, step) -> int``,
``end_episode(episode)``, ``spent_ask``, ``spent_give``, ``asks`` (int64 arrays,
one entry per agent) and ``events`` (:class:`EventLog`).
"""

from __future__ import annotations

from .adhoc_td import AdhocTD
from .adhoc_td_q import AdhocTDQ
from .base import DOMAIN_DEFAULTS, SELECTIONS, EventLog, Strategy, p_ask, p_give, xi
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


def bench(n_decisions: int = 30_000, seed: int = 0) -> dict:
    """Time ``decide`` for every strategy on a team of 3 tabular SARSA(λ) learners.

    For each case a fresh team is built: each learner makes 3,000 random
    terminal updates over 200 states (about 15 visits per state); then the
    strategy takes ``n_decisions`` training decisions (agents in turn, states
    uniform over the 200) with unlimited budgets, once with the paper's HFO
    ``v_a = 0.5`` and once with ``v_a = 0`` (every decision asks). Returns
    microseconds per decision (``us_per_decide_<name>`` and
    ``us_per_decide_<name>_always_ask``) and the sharing events logged
    (``events_<name>...``). ``multi-iql`` is the learner's own ``act``; the
    strategy's overhead is the difference.
    """
    import time

    import numpy as np

    from learners.agents import SarsaLambda
    from learners.representation import Tabular

    rep = Tabular()
    states = [rep.encode(k) for k in range(200)]
    order = np.random.default_rng(seed).integers(200, size=n_decisions).tolist()

    def fresh_team():
        rng = np.random.default_rng(seed + 1)
        agents = [SarsaLambda(4, rep, rng=np.random.default_rng(seed + 2 + k)) for k in range(3)]
        for agent in agents:
            for _ in range(3000):
                agent.update_terminal(states[int(rng.integers(200))], int(rng.integers(4)), float(rng.random()))
        return agents

    out: dict = {"n_decisions": n_decisions}
    for name in STRATEGIES:
        for suffix, v_a in (("", 0.5), ("_always_ask", 0.0)):
            strategy = make_strategy(name, fresh_team(), float("inf"), float("inf"),
                                     np.random.default_rng(seed + 7), v_a=v_a, v_b=1.5)
            decide = strategy.decide
            t0 = time.perf_counter()
            for k, j in enumerate(order):
                decide(k % 3, states[j], 1, k)
            elapsed = time.perf_counter() - t0
            out[f"us_per_decide_{name}{suffix}"] = elapsed / n_decisions * 1e6
            out[f"events_{name}{suffix}"] = len(strategy.events)
    return out


__all__ = ["bench", "make_strategy", "STRATEGIES", "DOMAIN_DEFAULTS", "SELECTIONS", "EventLog", "Strategy",
           "PSAF", "AdhocTD", "AdhocTDQ", "MultiIQL", "p_ask", "p_give", "xi"]
