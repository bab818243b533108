"""Advising strategies driving a real team of learners (SARSA(λ), tabular) on a small chain task.

The chain: positions 0..5, start at 0; action 1 steps right, the others stay; reaching 5
ends the episode with reward 1; at most 30 steps. Each agent plays its own copy, the
loop mirrors the experiment runner (decide, then update the executed pair).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import advising

try:
    from learners import SarsaLambda, Tabular
except ImportError:
    learners_agents = pytest.importorskip("learners.agents")
    learners_rep = pytest.importorskip("learners.representation")
    SarsaLambda, Tabular = learners_agents.SarsaLambda, learners_rep.Tabular

GOAL = 5
N_ACTIONS = 3


def run_team(method, b, seed, episodes=60, checks=None):
    root = np.random.SeedSequence(seed)
    agent_ss, strat_ss = root.spawn(2)
    rep = Tabular()
    agents = [SarsaLambda(N_ACTIONS, rep, rng=np.random.default_rng(ss)) for ss in agent_ss.spawn(3)]
    strategy = advising.make_strategy(method, agents, b, b, np.random.default_rng(strat_ss), v_a=0.5, v_b=1.5)
    events = strategy.events
    for episode in range(episodes):
        for i, agent in enumerate(agents):
            agent.begin_episode()
            pos, step = 0, 0
            s = rep.encode(pos)
            before = len(events)
            a = strategy.decide(i, s, episode, step)
            if checks is not None:
                checks(strategy, agents, i, s, a, before)
            while True:
                pos = min(pos + 1, GOAL) if a == 1 else pos
                step += 1
                if pos == GOAL:
                    agent.update_terminal(s, a, 1.0)
                    break
                if step >= 30:
                    agent.update_terminal(s, a, 0.0)
                    break
                s_next = rep.encode(pos)
                before = len(events)
                a_next = strategy.decide(i, s_next, episode, step)
                if checks is not None:
                    checks(strategy, agents, i, s_next, a_next, before)
                agent.update(s, a, 0.0, s_next, a_next)
                s, a = s_next, a_next
        strategy.end_episode(episode)
    return strategy, agents


def integration_check(strategy, agents, i, s, a, before):
    """Right after a decision: every used shared value sits in the partaker's Q-table, and the action is greedy."""
    cols = strategy.events.to_columns()
    new = range(before, len(strategy.events))
    if not new:
        return
    q = agents[i].q_values(s)
    for r in new:
        assert cols["partaker"][r] == i
        if cols["used"][r]:
            assert q[cols["action"][r]] == cols["value"][r]
    assert q[a] == q.max()


def test_psaf_with_real_learners_shares_and_integrates():
    strategy, agents = run_team("psaf", math.inf, seed=1, checks=integration_check)
    cols = strategy.events.to_columns()
    n_events = len(strategy.events)
    assert n_events > 0
    assert strategy.spent_give.sum() == n_events
    assert (strategy.spent_ask <= strategy.asks).all() and strategy.spent_ask.sum() > 0
    # Ψ = m_j ξ with ξ < 1, so Ψ > Φ = m_i implies the sharer updated the pair strictly more often
    assert (cols["sharer_m_visit"] > cols["partaker_m_visit"]).all()
    assert (cols["sharer_n_visit"] >= cols["sharer_m_visit"]).all()
    assert (cols["partaker_n_visit"] >= cols["partaker_m_visit"]).all()
    assert (cols["partaker"] != cols["sharer"]).all()
    assert set(cols["kind"].tolist()) == {"q_value"}
    # the team learns the chain: every agent prefers stepping right at the start
    assert all(int(np.argmax(ag.q_values(ag.rep.encode(0)))) == 1 for ag in agents)


@pytest.mark.parametrize("method", ["psaf", "adhoctd", "adhoctd-q"])
def test_budget_five_is_never_exceeded_with_real_learners(method):
    strategy, _ = run_team(method, 5, seed=2, episodes=40)
    assert (strategy.spent_ask <= 5).all() and (strategy.spent_give <= 5).all()
    assert strategy.spent_give.sum() == len(strategy.events) > 0


def test_same_seed_same_run_with_real_learners():
    s1, a1 = run_team("adhoctd-q", math.inf, seed=7, episodes=30)
    s2, a2 = run_team("adhoctd-q", math.inf, seed=7, episodes=30)
    c1, c2 = s1.events.to_columns(), s2.events.to_columns()
    assert len(s1.events) > 0
    for k in c1:
        assert np.array_equal(c1[k], c2[k], equal_nan=c1[k].dtype.kind == "f"), k
    for x, y in zip(a1, a2):
        for pos in range(GOAL):
            st = x.rep.encode(pos)
            assert np.array_equal(x.q_values(st), y.q_values(st))


def test_multi_iql_with_real_learners_shares_nothing():
    strategy, _ = run_team("multi-iql", math.inf, seed=3, episodes=20)
    assert len(strategy.events) == 0 and strategy.spent_give.sum() == 0 and strategy.asks.sum() == 0
