"""Timing of the advising strategies: microseconds per training decision (``python -m hfo_sim.bench --only advising``)."""

from __future__ import annotations

import time

import numpy as np

from advising import STRATEGIES, make_strategy
from learners.agents import SarsaLambda
from learners.representation import Tabular


def bench_advising(n_decisions: int = 30_000, seed: int = 0) -> dict:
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
