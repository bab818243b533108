"""Advising strategies (PSAF, AdhocTD, AdhocTD-Q, Multi-IQL) on hand-built teams.

The fake team members below hold explicit Q-rows and visit counters, so every
outcome (who asks, who shares, what is integrated, what is executed) is known.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
import pytest

import advising
from advising import make_strategy, p_ask, p_give, xi

N_ACTIONS = 4
EXPLORE_ACTION = 3  # what FakeAgent.act returns, so the ε-greedy path is visible


class S(NamedTuple):
    key: tuple
    tiles: tuple


def st(k) -> S:
    return S(key=(k,), tiles=(k,))


class FakeAgent:
    """Dict-based learner with the advising interface; records which method chose the action."""

    def __init__(self, q=None, m=None, n=None, key=(0,)):
        self.q = {}
        self.m = {}
        self.n = {}
        self.calls = []
        if q is not None:
            self.q[key] = np.array(q, dtype=float)
        if m is not None:
            self.m[key] = np.array(m, dtype=np.int64)
        if n is not None:
            self.n[key] = n

    def q_values(self, state):
        return self.q.get(state.key, np.zeros(N_ACTIONS)).copy()

    def greedy_action(self, state, training=True):
        self.calls.append("greedy")
        return int(np.argmax(self.q_values(state)))

    def act(self, state, explore=True):
        self.calls.append("act")
        return EXPLORE_ACTION

    def n_visit(self, state):
        if state.key in self.n:
            return self.n[state.key]
        return int(self.m.get(state.key, np.zeros(N_ACTIONS, dtype=np.int64)).sum())

    def m_visit(self, state, a):
        return int(self.m.get(state.key, np.zeros(N_ACTIONS, dtype=np.int64))[a])

    def set_q(self, state, a, value):
        row = self.q.setdefault(state.key, np.zeros(N_ACTIONS))
        row[a] = value


S0 = st(0)
ALWAYS_ASK = dict(v_a=0.0)          # P_ask = 1 for every n_visit
ALWAYS_GIVE_N = 10**6               # with I >= 1: P_give = 1 - 2.5**-1000 == 1.0 in floating point


def rng(seed=0):
    return np.random.default_rng(seed)


# --------------------------------------------------------------------------- formulas
def test_p_ask_matches_hand_computed_values():
    assert p_ask(4, 0.5) == pytest.approx(1.5 ** -2, rel=1e-12)
    assert p_ask(4, 0.5) == pytest.approx(0.444444444444, rel=1e-9)
    assert p_ask(0, 0.5) == 1.0
    assert p_ask(9, 0.2) == pytest.approx(1.2 ** -3, rel=1e-12)
    assert p_ask(2, 1.0) == pytest.approx(2.0 ** -math.sqrt(2), rel=1e-12)
    assert p_ask(10**6, 0.5) < 1e-100


def test_p_give_matches_hand_computed_values():
    # v_b = 1.5, n = 4, I = 0.5 -> 1 - 2.5 ** -(2 * 0.5) = 0.6
    assert p_give(4, 0.5, 1.5) == pytest.approx(0.6, rel=1e-12)
    # v_b = 0.5, n = 9, I = 2 -> 1 - 1.5 ** -6
    assert p_give(9, 2.0, 0.5) == pytest.approx(1 - 1.5 ** -6, rel=1e-12)
    assert p_give(0, 5.0, 1.5) == 0.0
    assert p_give(100, 0.0, 1.5) == 0.0


def test_xi_is_zero_for_flat_rows_and_tends_to_one():
    assert xi(0.0) == 0.0
    assert xi(1.0) == 0.5
    assert xi(3.0) == 0.75
    assert 1.0 - xi(1e6) < 2e-6
    assert xi(1e6) < 1.0


# --------------------------------------------------------------------------- PSAF
def psaf_pair(sharer_q, sharer_m, partaker_m, partaker_q=(0, 0, 0, 0), **opts):
    partaker = FakeAgent(q=partaker_q, m=partaker_m)
    sharer = FakeAgent(q=sharer_q, m=sharer_m)
    s = make_strategy("psaf", [partaker, sharer], math.inf, math.inf, rng(), **{**ALWAYS_ASK, **opts})
    return s, partaker, sharer


@pytest.mark.parametrize("phi, shares", [(4, True), (5, False), (6, False)])
def test_psaf_shares_exactly_when_psi_exceeds_phi(phi, shares):
    # sharer: Q row [0, 1, 0, 0] -> a* = 1, R = 1, xi = 0.5, m_visit(s, 1) = 10 -> Psi = 5
    s, partaker, sharer = psaf_pair([0, 1, 0, 0], [0, 10, 0, 0], [0, phi, 0, 0])
    action = s.decide(0, S0, episode=0, step=0)
    assert s.asks.tolist() == [1, 0]
    if shares:
        assert len(s.events) == 1
        assert s.spent_ask.tolist() == [1, 0] and s.spent_give.tolist() == [0, 1]
        assert partaker.q[(0,)][1] == 1.0
        assert action == 1 and partaker.calls == ["greedy"]
    else:
        assert len(s.events) == 0
        assert s.spent_ask.tolist() == [0, 0] and s.spent_give.tolist() == [0, 0]
        assert partaker.q[(0,)].tolist() == [0, 0, 0, 0]
        assert action == EXPLORE_ACTION and partaker.calls == ["act"]


def test_psaf_flat_q_row_never_shares_whatever_the_visits():
    s, partaker, _ = psaf_pair([0.7, 0.7, 0.7, 0.7], [10**6] * 4, [0, 0, 0, 0])
    for step in range(20):
        assert s.decide(0, S0, 0, step) == EXPLORE_ACTION
    assert len(s.events) == 0 and s.spent_give.tolist() == [0, 0]


def test_psaf_large_q_range_lets_xi_approach_one():
    # Psi = 10 * R / (R + 1); partaker Phi = 9: shared only when R > 9
    s, _, _ = psaf_pair([0, 1000, 0, 0], [0, 10, 0, 0], [0, 9, 0, 0])
    s.decide(0, S0, 0, 0)
    assert len(s.events) == 1
    s, _, _ = psaf_pair([0, 8, 0, 0], [0, 10, 0, 0], [0, 9, 0, 0])
    s.decide(0, S0, 0, 0)
    assert len(s.events) == 0


def test_psaf_integration_replaces_q_and_acts_greedily():
    # partaker prefers action 0 (0.5); the sharer's a* = 2 with value 0.9 replaces Q_i(s, 2)
    s, partaker, sharer = psaf_pair([0, 0.1, 0.9, 0.2], [1, 1, 50, 1], [3, 0, 0, 0],
                                    partaker_q=[0.5, 0.0, 0.3, 0.0])
    action = s.decide(0, S0, 0, 0)
    assert partaker.q[(0,)].tolist() == [0.5, 0.0, 0.9, 0.0]
    assert action == 2 and partaker.calls == ["greedy"]
    assert sharer.q[(0,)].tolist() == [0, 0.1, 0.9, 0.2]   # the sharer is unchanged
    cols = s.events.to_columns()
    assert cols["value"].tolist() == [0.9] and cols["action"].tolist() == [2]
    assert cols["kind"].tolist() == ["q_value"] and cols["used"].tolist() == [True]


def test_psaf_replacement_may_lower_the_partakers_value():
    s, partaker, _ = psaf_pair([0, 0.4, 0, 0], [0, 30, 0, 0], [5, 1, 0, 0], partaker_q=[0.3, 2.0, 0, 0])
    action = s.decide(0, S0, 0, 0)
    assert partaker.q[(0,)][1] == 0.4
    assert action == 1     # 0.4 is still the partaker's best
    s, partaker, _ = psaf_pair([0, 0.2, 0, 0], [0, 30, 0, 0], [5, 1, 0, 0], partaker_q=[0.3, 2.0, 0, 0])
    assert s.decide(0, S0, 0, 0) == 0 and partaker.q[(0,)][1] == 0.2


def team(n_sharers, sharer_q, sharer_m, partaker_m=(0, 0, 0, 0), partaker_q=(0, 0, 0, 0)):
    return [FakeAgent(q=partaker_q, m=partaker_m)] + [FakeAgent(q=sharer_q, m=sharer_m) for _ in range(n_sharers)]


@pytest.mark.parametrize("name", ["psaf", "adhoctd", "adhoctd-q"])
def test_ask_budget_of_three_stops_the_fourth_request(name):
    agents = team(1, [0, 1, 0, 0], [0, ALWAYS_GIVE_N, 0, 0])
    s = make_strategy(name, agents, 3, math.inf, rng(), **ALWAYS_ASK)
    for step in range(3):
        assert s.decide(0, S0, 0, step) == 1
    assert s.spent_ask.tolist() == [3, 0] and s.asks.tolist() == [3, 0]
    assert s.spent_give.tolist() == [0, 3] and len(s.events) == 3
    state_before = s.rng.bit_generator.state
    assert s.decide(0, S0, 0, 3) == EXPLORE_ACTION
    assert s.spent_ask.tolist() == [3, 0] and s.asks.tolist() == [3, 0]      # not even asked
    assert s.spent_give.tolist() == [0, 3] and len(s.events) == 3           # not answered
    assert s.rng.bit_generator.state == state_before                        # no draw at all
    assert agents[0].calls[-1] == "act"


@pytest.mark.parametrize("name", ["psaf", "adhoctd", "adhoctd-q"])
def test_give_budget_of_three_stops_the_fourth_answer(name):
    agents = team(1, [0, 1, 0, 0], [0, ALWAYS_GIVE_N, 0, 0])
    s = make_strategy(name, agents, math.inf, 3, rng(), **ALWAYS_ASK)
    for step in range(3):
        assert s.decide(0, S0, 0, step) == 1
    assert s.decide(0, S0, 0, 3) == EXPLORE_ACTION
    assert s.asks.tolist() == [4, 0]              # the fourth request is made ...
    assert s.spent_give.tolist() == [0, 3]        # ... but not answered
    assert s.spent_ask.tolist() == [3, 0] and len(s.events) == 3
    assert agents[0].calls[-1] == "act"


def test_zero_budgets_never_communicate():
    for name in ["psaf", "adhoctd", "adhoctd-q"]:
        agents = team(2, [0, 1, 0, 0], [0, ALWAYS_GIVE_N, 0, 0])
        for b_ask, b_give in [(0, math.inf), (math.inf, 0)]:
            s = make_strategy(name, agents, b_ask, b_give, rng(), **ALWAYS_ASK)
            for step in range(10):
                assert s.decide(0, S0, 0, step) == EXPLORE_ACTION
            assert len(s.events) == 0 and s.spent_ask.sum() == 0 and s.spent_give.sum() == 0


def test_psaf_gamma_random_picks_among_values_for_the_same_action():
    # two sharers both share action 1 with values 0.6 and 0.8: "random" keeps either
    seen = set()
    for seed in range(40):
        agents = [FakeAgent(q=[0, 0, 0, 0], m=[0, 0, 0, 0]),
                  FakeAgent(q=[0, 0.6, 0, 0], m=[0, 100, 0, 0]),
                  FakeAgent(q=[0, 0.8, 0, 0], m=[0, 50, 0, 0])]
        s = make_strategy("psaf", agents, math.inf, math.inf, rng(seed), **ALWAYS_ASK)
        assert s.decide(0, S0, 0, 0) == 1
        seen.add(agents[0].q[(0,)][1])
        assert s.spent_give.tolist() == [0, 1, 1] and s.spent_ask.tolist() == [1, 0, 0]
        assert s.events.to_columns()["used"].sum() == 1
    assert seen == {0.6, 0.8}


def test_psaf_gamma_confident_keeps_the_highest_psi():
    # Psi(sharer 1) = 100 * 0.6 / 1.6 = 37.5 ; Psi(sharer 2) = 50 * 0.8 / 1.8 = 22.2
    for seed in range(10):
        agents = [FakeAgent(q=[0, 0, 0, 0], m=[0, 0, 0, 0]),
                  FakeAgent(q=[0, 0.6, 0, 0], m=[0, 100, 0, 0]),
                  FakeAgent(q=[0, 0.8, 0, 0], m=[0, 50, 0, 0])]
        s = make_strategy("psaf", agents, math.inf, math.inf, rng(seed), selection="confident", **ALWAYS_ASK)
        s.decide(0, S0, 0, 0)
        assert agents[0].q[(0,)][1] == 0.6
        assert s.events.to_columns()["used"].tolist() == [True, False]


def test_psaf_different_actions_from_two_sharers_are_both_integrated():
    agents = [FakeAgent(q=[0.1, 0, 0, 0], m=[1, 0, 0, 0]),
              FakeAgent(q=[0, 0.5, 0, 0], m=[0, 40, 0, 0]),
              FakeAgent(q=[0, 0, 0.7, 0], m=[0, 0, 40, 0])]
    s = make_strategy("psaf", agents, math.inf, math.inf, rng(), **ALWAYS_ASK)
    assert s.decide(0, S0, 0, 0) == 2
    assert agents[0].q[(0,)].tolist() == [0.1, 0.5, 0.7, 0]
    assert s.spent_ask.tolist() == [1, 0, 0] and s.spent_give.tolist() == [0, 1, 1]


def test_psaf_sharer_ties_broken_by_strategy_rng():
    # sharer's Q row has tied maxima at actions 1 and 2; both get shared over seeds
    shared = set()
    for seed in range(40):
        agents = [FakeAgent(q=[0, 0, 0, 0], m=[0, 0, 0, 0]), FakeAgent(q=[0, 1, 1, 0], m=[0, 10, 10, 0])]
        s = make_strategy("psaf", agents, math.inf, math.inf, rng(seed), **ALWAYS_ASK)
        s.decide(0, S0, 0, 0)
        shared.add(int(s.events.to_columns()["action"][0]))
    assert shared == {1, 2}


def test_event_log_holds_visit_counts_and_state_ids():
    partaker = FakeAgent(q=[0, 0, 0, 0], m=[2, 3, 0, 0], n=7)   # n given explicitly
    sharer = FakeAgent(q=[0, 0.5, 0.1, 0], m=[4, 20, 1, 0])
    other = FakeAgent()                                       # flat zero row: never shares
    s = make_strategy("psaf", [partaker, sharer, other], math.inf, math.inf, rng(), **ALWAYS_ASK)
    s.decide(0, S0, 5, 11)
    sharer.q[(9,)] = np.array([0.0, 0.0, 0.0, 2.0])
    sharer.m[(9,)] = np.array([0, 0, 0, 6])
    s.decide(0, st(9), 6, 2)
    s.decide(0, S0, 7, 3)
    cols = s.events.to_columns()
    assert len(s.events) == 3
    assert s.events.state_keys == [(0,), (9,)]
    assert cols["state_id"].tolist() == [0, 1, 0]
    assert cols["episode"].tolist() == [5, 6, 7] and cols["step"].tolist() == [11, 2, 3]
    assert cols["partaker"].tolist() == [0, 0, 0] and cols["sharer"].tolist() == [1, 1, 1]
    assert cols["action"].tolist() == [1, 3, 1]
    assert cols["partaker_n_visit"].tolist() == [7, 0, 7]
    assert cols["partaker_m_visit"].tolist() == [3, 0, 3]
    assert cols["sharer_n_visit"].tolist() == [25, 6, 25]
    assert cols["sharer_m_visit"].tolist() == [20, 6, 20]
    assert cols["value"].tolist() == [0.5, 2.0, 0.5]
    assert cols["kind"].tolist() == ["q_value"] * 3
    assert {k: v.dtype.kind for k, v in cols.items()}["partaker_m_visit"] == "i"


def test_empty_event_log_columns():
    s = make_strategy("psaf", [FakeAgent(), FakeAgent()], 1, 1, rng())
    cols = s.events.to_columns()
    assert len(s.events) == 0
    assert set(cols) == {"episode", "step", "partaker", "sharer", "state_id", "action", "value",
                         "partaker_n_visit", "partaker_m_visit", "sharer_n_visit", "sharer_m_visit",
                         "used", "kind"}
    assert all(v.shape == (0,) for v in cols.values())


# --------------------------------------------------------------------------- Multi-IQL
def test_multi_iql_never_communicates():
    agents = team(2, [0, 1, 0, 0], [0, ALWAYS_GIVE_N, 0, 0])
    s = make_strategy("multi-iql", agents, math.inf, math.inf, rng(), **ALWAYS_ASK)
    before = s.rng.bit_generator.state
    for episode in range(3):
        for step in range(50):
            assert s.decide(step % 3, S0, episode, step) == EXPLORE_ACTION
        s.end_episode(episode)
    assert len(s.events) == 0
    assert s.spent_ask.tolist() == [0, 0, 0] and s.spent_give.tolist() == [0, 0, 0] and s.asks.sum() == 0
    assert s.rng.bit_generator.state == before
    assert all(set(a.calls) == {"act"} for a in agents) and sum(len(a.calls) for a in agents) == 150
    assert agents[0].q[(0,)].tolist() == [0, 0, 0, 0]


# --------------------------------------------------------------------------- AdhocTD
def adhoc_team(advised_actions):
    givers = []
    for a in advised_actions:
        q = [0.0] * N_ACTIONS
        q[a] = 1.0
        givers.append(FakeAgent(q=q, m=[0, 0, 0, 0], n=ALWAYS_GIVE_N))
    return [FakeAgent(q=[0.9, 0, 0, 0], m=[0, 0, 0, 0])] + givers


def test_adhoctd_executes_the_majority_advice_without_changing_q():
    agents = adhoc_team([1, 2, 1])
    s = make_strategy("adhoctd", agents, math.inf, math.inf, rng(), **ALWAYS_ASK)
    assert s.decide(0, S0, 0, 0) == 1
    assert agents[0].q[(0,)].tolist() == [0.9, 0, 0, 0]     # advice is not a Q-value
    assert agents[0].calls == []                            # neither act nor greedy: the advice is executed
    assert s.spent_ask.tolist() == [1, 0, 0, 0] and s.spent_give.tolist() == [0, 1, 1, 1]
    cols = s.events.to_columns()
    assert cols["kind"].tolist() == ["advice"] * 3
    assert np.isnan(cols["value"]).all()
    assert cols["action"].tolist() == [1, 2, 1] and cols["sharer"].tolist() == [1, 2, 3]
    assert cols["used"].tolist() == [True, False, True]


def test_adhoctd_majority_ties_are_random():
    outcomes = []
    s = make_strategy("adhoctd", adhoc_team([1, 2]), math.inf, math.inf, rng(3), **ALWAYS_ASK)
    for step in range(400):
        outcomes.append(s.decide(0, S0, 0, step))
    counts = np.bincount(outcomes, minlength=N_ACTIONS)
    assert counts[0] == 0 and counts[3] == 0
    assert counts[1] > 0 and counts[2] > 0
    # fair coin over 400 trials: within 4 standard errors (sd = 10) of 200
    assert abs(counts[1] - 200) < 40


def test_adhoctd_giver_with_flat_q_or_no_visits_never_answers():
    flat = FakeAgent(q=[0.3] * 4, m=[0, 0, 0, 0], n=ALWAYS_GIVE_N)
    unseen = FakeAgent(q=[0, 5, 0, 0], m=[0, 0, 0, 0], n=0)
    s = make_strategy("adhoctd", [FakeAgent(), flat, unseen], math.inf, math.inf, rng(), **ALWAYS_ASK)
    for step in range(50):
        assert s.decide(0, S0, 0, step) == EXPLORE_ACTION
    assert len(s.events) == 0 and s.asks.tolist() == [50, 0, 0] and s.spent_ask.sum() == 0


def test_adhoctd_give_rate_matches_p_give():
    # giver n_visit = 4, I = 0.5, v_b = 1.5 -> P_give = 0.6
    giver = FakeAgent(q=[0, 0.5, 0, 0], m=[0, 0, 0, 0], n=4)
    s = make_strategy("adhoctd", [FakeAgent(), giver], math.inf, math.inf, rng(11), v_a=0.0, v_b=1.5)
    trials = 20_000
    for step in range(trials):
        s.decide(0, S0, 0, step)
    p = 0.6
    rate = s.spent_give[1] / trials
    assert abs(rate - p) < 4 * math.sqrt(p * (1 - p) / trials)
    assert s.spent_ask[0] == s.spent_give[1] == len(s.events)


# --------------------------------------------------------------------------- AdhocTD-Q
def test_adhoctd_q_integrates_shared_values_and_acts_greedily():
    agents = [FakeAgent(q=[0.2, 0, 0, 0], m=[9, 9, 9, 9]),
              FakeAgent(q=[0, 0.5, 0, 0], m=[0, 0, 0, 0], n=ALWAYS_GIVE_N),
              FakeAgent(q=[0, 0, 0, 0.4], m=[0, 0, 0, 2], n=ALWAYS_GIVE_N)]
    s = make_strategy("adhoctd-q", agents, math.inf, math.inf, rng(), **ALWAYS_ASK)
    # AdhocTD-Q has no confidence test: sharers with fewer updates than the asker still give
    assert s.decide(0, S0, 0, 0) == 1
    assert agents[0].q[(0,)].tolist() == [0.2, 0.5, 0, 0.4]
    assert agents[0].calls == ["greedy"]
    cols = s.events.to_columns()
    assert cols["kind"].tolist() == ["q_value"] * 2 and cols["value"].tolist() == [0.5, 0.4]
    assert cols["partaker_m_visit"].tolist() == [9, 9] and cols["sharer_m_visit"].tolist() == [0, 2]
    assert cols["sharer_n_visit"].tolist() == [ALWAYS_GIVE_N] * 2
    assert s.spent_ask.tolist() == [1, 0, 0] and s.spent_give.tolist() == [0, 1, 1]


def test_adhoctd_q_confident_uses_the_givers_update_count():
    agents = [FakeAgent(),
              FakeAgent(q=[0, 0.5, 0, 0], m=[0, 3, 0, 0], n=ALWAYS_GIVE_N),
              FakeAgent(q=[0, 0.9, 0, 0], m=[0, 8, 0, 0], n=ALWAYS_GIVE_N)]
    s = make_strategy("adhoctd-q", agents, math.inf, math.inf, rng(), selection="confident", **ALWAYS_ASK)
    s.decide(0, S0, 0, 0)
    assert agents[0].q[(0,)][1] == 0.9


# --------------------------------------------------------------------------- optional conditions
@pytest.mark.parametrize("name", ["psaf", "adhoctd", "adhoctd-q"])
def test_ask_once_per_state_per_episode(name):
    agents = team(1, [0, 1, 0, 0], [0, ALWAYS_GIVE_N, 0, 0])
    s = make_strategy(name, agents, math.inf, math.inf, rng(), ask_once_per_state=True, **ALWAYS_ASK)
    assert s.decide(0, S0, 0, 0) == 1
    assert s.decide(0, S0, 0, 1) == EXPLORE_ACTION        # same state, same episode: no second ask
    assert s.decide(0, st(1), 0, 2) == EXPLORE_ACTION     # a new state is asked (sharer knows nothing there)
    assert s.asks.tolist() == [2, 0]
    assert s.decide(1, S0, 0, 3) == EXPLORE_ACTION        # per agent: agent 1 may ask in S0
    assert s.asks.tolist() == [2, 1]
    s.end_episode(0)
    assert s.decide(0, S0, 1, 0) == 1                     # forgotten at the episode end
    assert s.asks.tolist() == [3, 1] and s.spent_ask.tolist() == [2, 0]


@pytest.mark.parametrize("name", ["psaf", "adhoctd", "adhoctd-q"])
def test_ask_after_first_episode(name):
    agents = team(1, [0, 1, 0, 0], [0, ALWAYS_GIVE_N, 0, 0])
    s = make_strategy(name, agents, math.inf, math.inf, rng(), ask_after_first_episode=True, **ALWAYS_ASK)
    for step in range(5):
        assert s.decide(0, S0, 0, step) == EXPLORE_ACTION
    assert s.asks.sum() == 0 and len(s.events) == 0
    s.end_episode(0)
    assert s.decide(0, S0, 1, 0) == 1
    assert s.asks.tolist() == [1, 0] and len(s.events) == 1


def test_once_per_state_off_allows_repeated_asks():
    agents = team(1, [0, 1, 0, 0], [0, ALWAYS_GIVE_N, 0, 0])
    s = make_strategy("psaf", agents, math.inf, math.inf, rng(), **ALWAYS_ASK)
    for step in range(5):
        s.decide(0, S0, 0, step)
    assert s.asks.tolist() == [5, 0] and s.spent_give.tolist() == [0, 5]


# --------------------------------------------------------------------------- statistics
@pytest.mark.parametrize("name", ["psaf", "adhoctd", "adhoctd-q"])
def test_empirical_ask_rate_matches_p_ask(name):
    # partaker n_visit fixed at 4, v_a = 0.5 -> P_ask = 1.5 ** -2 = 4/9; the other agent never answers
    agents = [FakeAgent(n=4), FakeAgent()]
    s = make_strategy(name, agents, math.inf, math.inf, rng(2024), v_a=0.5)
    trials = 20_000
    for step in range(trials):
        s.decide(0, S0, 0, step)
    p = 4 / 9
    rate = s.asks[0] / trials
    assert abs(rate - p) < 4 * math.sqrt(p * (1 - p) / trials)
    assert s.spent_ask.sum() == 0 and len(s.events) == 0


# --------------------------------------------------------------------------- determinism
@pytest.mark.parametrize("name", ["psaf", "adhoctd", "adhoctd-q"])
def test_same_seed_same_results(name):
    def run(seed):
        base = np.random.default_rng(99)        # the same hand-made team both times
        agents = []
        for _ in range(3):
            a = FakeAgent()
            for k in range(6):
                a.q[(k,)] = base.random(N_ACTIONS)
                a.m[(k,)] = base.integers(0, 6, N_ACTIONS)
            agents.append(a)
        s = make_strategy(name, agents, 40, 25, rng(seed), v_a=0.3, v_b=1.0)
        actions = [s.decide(t % 3, st(t % 6), t // 50, t) for t in range(600)]
        return actions, s.events.to_columns(), s.spent_ask, s.spent_give
    a1, c1, sa1, sg1 = run(5)
    a2, c2, sa2, sg2 = run(5)
    assert a1 == a2 and sa1.tolist() == sa2.tolist() and sg1.tolist() == sg2.tolist()
    assert all(np.array_equal(c1[k], c2[k], equal_nan=(c1[k].dtype.kind == "f")) for k in c1)
    assert len(c1["episode"]) > 0
    assert (sa1 <= 40).all() and (sg1 <= 25).all()
    a3, c3, _, _ = run(6)
    assert a3 != a1 or not np.array_equal(c3["step"], c1["step"])


# --------------------------------------------------------------------------- bad input
@pytest.mark.parametrize("bad", [-1, 2.5, "3", None, True, float("nan"), -math.inf, [3]])
def test_invalid_budgets_raise_value_error(bad):
    with pytest.raises(ValueError, match="b_ask"):
        make_strategy("psaf", [FakeAgent(), FakeAgent()], bad, 3, rng())
    with pytest.raises(ValueError, match="b_give"):
        make_strategy("adhoctd", [FakeAgent(), FakeAgent()], 3, bad, rng())


def test_valid_budgets_accept_ints_numpy_ints_and_inf():
    s = make_strategy("psaf", [FakeAgent(), FakeAgent()], np.int64(150), math.inf, rng())
    assert s.b_ask == 150 and type(s.b_ask) is int and s.b_give == math.inf
    s = make_strategy("psaf", [FakeAgent(), FakeAgent()], 0, float("inf"), rng())
    assert s.b_ask == 0


def test_bad_arguments_give_clear_errors():
    two = [FakeAgent(), FakeAgent()]
    with pytest.raises(ValueError, match="unknown strategy"):
        make_strategy("psaff", two, 1, 1, rng())
    with pytest.raises(TypeError, match="unknown option"):
        make_strategy("psaf", two, 1, 1, rng(), va=0.5)
    with pytest.raises(ValueError, match="v_a"):
        make_strategy("psaf", two, 1, 1, rng(), v_a=-0.1)
    with pytest.raises(ValueError, match="v_b"):
        make_strategy("adhoctd", two, 1, 1, rng(), v_b=math.inf)
    with pytest.raises(TypeError, match="v_a"):
        make_strategy("psaf", two, 1, 1, rng(), v_a="0.5")
    with pytest.raises(ValueError, match="selection"):
        make_strategy("psaf", two, 1, 1, rng(), selection="best")
    with pytest.raises(TypeError, match="ask_once_per_state"):
        make_strategy("psaf", two, 1, 1, rng(), ask_once_per_state=1)
    with pytest.raises(TypeError, match="Generator"):
        make_strategy("psaf", two, 1, 1, np.random.RandomState(0))
    with pytest.raises(TypeError, match="set_q"):
        make_strategy("psaf", [FakeAgent(), object()], 1, 1, rng())
    with pytest.raises(ValueError, match="at least one"):
        make_strategy("psaf", [], 1, 1, rng())
    s = make_strategy("psaf", two, 1, 1, rng())
    with pytest.raises(ValueError, match="agent index"):
        s.decide(2, S0, 0, 0)
    with pytest.raises(ValueError, match="agent index"):
        s.decide(-1, S0, 0, 0)


def test_spent_arrays_are_int_arrays_per_agent():
    s = make_strategy("adhoctd-q", [FakeAgent(), FakeAgent(), FakeAgent()], 5, 5, rng())
    for arr in (s.spent_ask, s.spent_give, s.asks):
        assert isinstance(arr, np.ndarray) and arr.dtype == np.int64 and arr.shape == (3,)
