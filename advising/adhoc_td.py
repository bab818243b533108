"""AdhocTD, action advising between simultaneously learning agents
(Silva et al. 2017, "Simultaneously Learning and Advising in Multiagent
Reinforcement Learning"; docs/advising.md).

At a training decision of agent i in state s:

1. Agent i is eligible to ask when its asks spent are below ``b_ask`` (and, if
   enabled, ``episode >= 1`` and s not yet asked this episode). If eligible, one
   uniform u is drawn; i asks when ``u < P_ask(s) = (1 + v_a) ** -sqrt(n_visit_i(s))``.
2. Every other agent j, in increasing index order, with gives spent below
   ``b_give`` draws one uniform u_j and answers when
   ``u_j < P_give(s) = 1 - (1 + v_b) ** -(sqrt(n_visit_j(s)) * I_j(s))``,
   ``I_j(s) = max_a Q_j(s, a) - min_a Q_j(s, a)``; it advises its greedy action
   ``argmax_a Q_j(s, a)`` (ties: one ``rng.integers`` draw among the tied
   actions, drawn only when it answers) and spends one give.
3. If at least one advice arrived, i spends one ask and executes the majority
   advice (ties between equally voted actions: one ``rng.integers`` draw).
   Otherwise, and whenever i did not ask, i acts ε-greedily (``act(state, explore=True)``).

Draw order from the strategy rng per decision: [ask uniform] then, per giver in
index order, [give uniform, then tie draw when answering with tied maxima], then
[majority tie draw].

Advice changes no Q-value: the executed (advised) action receives the runner's
normal learning update for the pair (s, advised action), exactly like an action
the agent chose itself. Every advice is a row of ``events`` (kind ``"advice"``,
value NaN), ``used`` when its action was the one executed.
"""

from __future__ import annotations

import math

from .base import KIND_ADVICE, KIND_Q_VALUE, Strategy, p_give


class AdhocTD(Strategy):
    """Action advising with P_ask / P_give; see the module docstring and :class:`advising.base.Strategy`."""

    name = "adhoctd"
    _kind = KIND_ADVICE

    def _gather(self, i: int, state, episode: int, step: int) -> list:
        """Ask every other agent; returns ``(action, Q-value, m_visit_j(s, a), event_row)`` tuples."""
        agents = self.agents
        partaker = agents[i]
        spent_give = self._spent_give
        b_give = self.b_give
        rng = self.rng
        v_b = self.v_b
        kind = self._kind
        events = self.events
        answers = []
        sid = -1
        partaker_n = -1
        for j in self._others[i]:
            if spent_give[j] >= b_give:
                continue
            giver = agents[j]
            q = giver.q_values(state).tolist()
            n_j = giver.n_visit(state)
            if rng.random() >= p_give(n_j, max(q) - min(q), v_b):
                continue
            a_star = self._greedy(q)
            spent_give[j] += 1
            value = q[a_star] if kind == KIND_Q_VALUE else math.nan
            m_j = giver.m_visit(state, a_star)
            if sid < 0:
                sid = events.state_id(state.key)
                partaker_n = partaker.n_visit(state)
            row = events.record(episode, step, i, j, sid, a_star, value, partaker_n,
                                partaker.m_visit(state, a_star), n_j, m_j, kind)
            answers.append((a_star, value, m_j, row))
        return answers

    def _use(self, i: int, state, answers: list) -> int:
        """Execute the majority advice (ties uniform)."""
        votes: dict[int, int] = {}
        for answer in answers:
            votes[answer[0]] = votes.get(answer[0], 0) + 1
        top = max(votes.values())
        best = sorted(a for a, c in votes.items() if c == top)
        action = best[0] if len(best) == 1 else best[int(self.rng.integers(len(best)))]
        for answer in answers:
            if answer[0] == action:
                self.events.mark_used(answer[3])
        return action
