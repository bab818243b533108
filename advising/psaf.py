"""PSAF, the partaker-sharer advising framework (the paper's Algorithms 1 and 2; docs/advising.md).

At a training decision of agent i (the *partaker*) in state s:

1. Agent i is eligible to ask when its asks spent are below ``b_ask`` (and, if
   enabled, ``episode >= 1`` and s not yet asked this episode). If eligible, one
   uniform u is drawn; i asks when ``u < P_ask(s) = (1 + v_a) ** -sqrt(n_visit_i(s))``
   and broadcasts s with its confidences ``Φ_i(s, a) = m_visit_i(s, a)``.
2. Every other agent j, in increasing index order, with gives spent below
   ``b_give``: ``a* = argmax_a Q_j(s, a)`` (ties: one ``rng.integers`` draw among
   the tied actions), ``R = max_a Q_j(s, a) - min_a Q_j(s, a)``,
   ``ξ_j(s) = R / (R + 1)``, ``Ψ_j(s, a*) = m_visit_j(s, a*) * ξ_j(s)``. j shares
   ``(a*, Q_j(s, a*), Ψ)`` when ``Ψ > Φ_i(s, a*)`` (strictly), spending one give.
   A flat Q-row (R = 0) gives ξ = 0 and so never shares.
3. If anything arrived, i spends one ask; Γ keeps one value per action
   (``selection="random"``, the paper's choice, or ``"confident"``: the highest Ψ),
   each kept value replaces ``Q_i(s, a)`` (``set_q``) and i acts greedily
   (``greedy_action(state, training=True)``). Otherwise, and whenever i did not
   ask, i acts ε-greedily (``act(state, explore=True)``).

Draw order from the strategy rng per decision: [ask uniform] then, per sharer in
index order, [tie draw when Q_j(s,·) has tied maxima], then per shared action in
increasing order [Γ draw when several values for it]. The learners' own rngs are
used by ``greedy_action`` / ``act``.

The executed action then gets the runner's normal learning update; sharing does
not change any visit counter. Every shared Q-value is a row of ``events``
(kind ``"q_value"``), its ``used`` flag set when Γ kept it.
"""

from __future__ import annotations

from .base import KIND_Q_VALUE, Strategy, xi


class PSAF(Strategy):
    """Partaker-sharer advising; see the module docstring and :class:`advising.base.Strategy`."""

    name = "psaf"

    def _gather(self, i: int, state, episode: int, step: int) -> list:
        """Algorithm 2 for every other agent; returns ``(a*, Q, Ψ, event_row)`` tuples."""
        agents = self.agents
        partaker = agents[i]
        spent_give = self._spent_give
        b_give = self.b_give
        shared = []
        sid = -1
        partaker_n = -1
        for j in self._others[i]:
            if spent_give[j] >= b_give:
                continue
            sharer = agents[j]
            q = sharer.q_values(state).tolist()
            a_star = self._greedy(q)
            q_star = q[a_star]
            r = q_star - min(q)
            m_j = sharer.m_visit(state, a_star)
            psi = m_j * xi(r)
            m_i = partaker.m_visit(state, a_star)
            if psi > m_i:
                spent_give[j] += 1
                if sid < 0:
                    sid = self.events.state_id(state.key)
                    partaker_n = partaker.n_visit(state)
                row = self.events.record(episode, step, i, j, sid, a_star, q_star,
                                         partaker_n, m_i, sharer.n_visit(state), m_j, KIND_Q_VALUE)
                shared.append((a_star, q_star, psi, row))
        return shared
