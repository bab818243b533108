"""Shared machinery of the advising strategies: budgets, the asking / giving /
confidence functions, the sharing-event log and the strategy base class.

Formulas (docs/advising.md; AdhocTD from Silva et al. 2017, "Simultaneously Learning and
Advising in Multiagent Reinforcement Learning"; PSAF from the paper's
Algorithms 1 and 2); the strategies call these functions:

- ``p_ask(n, v_a) = (1 + v_a) ** -sqrt(n)``                       in (0, 1]
- ``p_give(n, I, v_b) = 1 - (1 + v_b) ** -(sqrt(n) * I)``          in [0, 1)
  with ``I = max_a Q(s, a) - min_a Q(s, a)`` (>= 0)
- ``xi(R) = R / (R + 1)``                                          in [0, 1)
  with ``R = max_a Q(s, a) - min_a Q(s, a)``

``n`` is a visit count (``agent.n_visit(state)``, an int >= 0); ``v_a`` and
``v_b`` are finite and >= 0 (the paper: HFO 0.5 / 1.5, Predator-Prey 0.2 / 1,
Spread 1 / 0.5; the experiment runner passes each domain's from its registry entry).

Budgets ``b_ask`` and ``b_give`` hold for each agent separately: a non-negative
int or ``math.inf`` (unlimited). An agent asks only while its spent asks are
below ``b_ask`` and gives only while its spent gives are below ``b_give``.

Every strategy sees the learners only through ``q_values(state)``,
``greedy_action(state, training=True)``, ``act(state, explore=True)``,
``n_visit(state)``, ``m_visit(state, a)`` and ``set_q(state, a, value)``; a
``state`` is opaque except for ``state.key`` (hashable).

The conditions "ask only in training" and "ask only when a decision is due"
hold by construction: the experiment runner calls ``decide`` only at training
decisions (in HFO, when the attacker can kick), and evaluation never goes
through a strategy (the runner calls ``agent.act(state, explore=False)``).
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from numbers import Integral, Real

import numpy as np

SELECTIONS = ("random", "confident")

_AGENT_METHODS = ("q_values", "greedy_action", "act", "n_visit", "m_visit", "set_q")

KIND_ADVICE = 0
KIND_Q_VALUE = 1
KIND_NAMES = ("advice", "q_value")


# --------------------------------------------------------------------------- #
# validation
# --------------------------------------------------------------------------- #
def validate_budget(name: str, value) -> int | float:
    """Return ``value`` as a budget (int >= 0, or ``math.inf``); ValueError otherwise (any type)."""
    if isinstance(value, bool):
        raise ValueError(f"{name} must be a non-negative int or math.inf, got bool {value!r}")
    if isinstance(value, Integral):
        if value < 0:
            raise ValueError(f"{name} must be a non-negative int or math.inf, got {value!r}")
        return int(value)
    if isinstance(value, Real) and value == math.inf:
        return math.inf
    if isinstance(value, Real):
        raise ValueError(f"{name} must be a non-negative int or math.inf, got {value!r}")
    raise ValueError(f"{name} must be a non-negative int or math.inf, got {type(value).__name__} {value!r}")


def validate_v(name: str, value) -> float:
    """Return ``value`` as a float if it is a finite real >= 0 (a P_ask/P_give base offset)."""
    if isinstance(value, bool) or not isinstance(value, Real):
        raise TypeError(f"{name} must be a finite real >= 0, got {type(value).__name__} {value!r}")
    v = float(value)
    if not math.isfinite(v) or v < 0.0:
        raise ValueError(f"{name} must be a finite real >= 0, got {value!r}")
    return v


def _validate_flag(name: str, value) -> bool:
    if not isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name} must be a bool, got {type(value).__name__} {value!r}")
    return bool(value)


# --------------------------------------------------------------------------- #
# asking / giving / confidence functions
# --------------------------------------------------------------------------- #
def p_ask(n_visit: int, v_a: float) -> float:
    """AdhocTD asking probability ``(1 + v_a) ** -sqrt(n_visit)``; 1 for an unseen state."""
    return math.exp(-math.sqrt(n_visit) * math.log1p(v_a))


def p_give(n_visit: int, q_range: float, v_b: float) -> float:
    """AdhocTD giving probability ``1 - (1 + v_b) ** -(sqrt(n_visit) * q_range)``.

    ``q_range`` is ``I(s) = max_a Q(s, a) - min_a Q(s, a)``; 0 visits or a flat
    Q-row give probability 0.
    """
    return -math.expm1(-math.sqrt(n_visit) * q_range * math.log1p(v_b))


def xi(q_range: float) -> float:
    """PSAF's sharer scale ``xi = R / (R + 1)``, R = max_a Q - min_a Q (>= 0); in [0, 1)."""
    return q_range / (q_range + 1.0)


# --------------------------------------------------------------------------- #
# event log
# --------------------------------------------------------------------------- #
class EventLog:
    """Columnar record of every sharing event (one row per advice or Q-value given).

    Columns (``to_columns()``; one entry per row):

    ``episode``, ``step`` (as passed to ``decide``), ``partaker`` (the asking
    agent), ``sharer`` (the giving agent), ``state_id`` (index into
    :attr:`state_keys`, the distinct ``state.key`` values in first-seen order),
    ``action`` (advised / shared action), ``value`` (the shared Q-value; NaN for
    AdhocTD action advice), ``partaker_n_visit``, ``partaker_m_visit``,
    ``sharer_n_visit``, ``sharer_m_visit`` (visit counts for that state and that
    action at the time of sharing), ``used`` (True when the asker used the row:
    the Q-value chosen by Γ for its action, or an AdhocTD advice whose action was
    executed) and ``kind`` (``"advice"`` or ``"q_value"``).

    Rows are appended to Python lists (cheap) and turned into numpy arrays only
    by :meth:`to_columns`.
    """

    _INT_COLUMNS = ("episode", "step", "partaker", "sharer", "state_id", "action",
                    "partaker_n_visit", "partaker_m_visit", "sharer_n_visit", "sharer_m_visit")

    def __init__(self) -> None:
        self.state_keys: list = []
        self._state_index: dict = {}
        self._ints: list[list[int]] = [[] for _ in self._INT_COLUMNS]
        self._value: list[float] = []
        self._used: list[bool] = []
        self._kind: list[int] = []

    def __len__(self) -> int:
        return len(self._kind)

    def state_id(self, key) -> int:
        """Index of ``key`` in :attr:`state_keys`, adding it if new."""
        sid = self._state_index.get(key)
        if sid is None:
            sid = len(self.state_keys)
            self._state_index[key] = sid
            self.state_keys.append(key)
        return sid

    def record(self, episode: int, step: int, partaker: int, sharer: int, state_id: int,
               action: int, value: float, partaker_n_visit: int, partaker_m_visit: int,
               sharer_n_visit: int, sharer_m_visit: int, kind: int, used: bool = False) -> int:
        """Append one row and return its index (so ``used`` can be set later via :meth:`mark_used`)."""
        (ep, st, pa, sh, si, ac, pn, pm, sn, sm) = self._ints
        ep.append(episode)
        st.append(step)
        pa.append(partaker)
        sh.append(sharer)
        si.append(state_id)
        ac.append(action)
        pn.append(partaker_n_visit)
        pm.append(partaker_m_visit)
        sn.append(sharer_n_visit)
        sm.append(sharer_m_visit)
        self._value.append(value)
        self._used.append(used)
        self._kind.append(kind)
        return len(self._kind) - 1

    def describe(self, row: int) -> str:
        """One line for a replay log: who shared what with whom, and the visit counts behind it."""
        (_, _, pa, sh, _, ac, pn, pm, sn, sm) = (col[row] for col in self._ints)
        what = "advice" if KIND_NAMES[self._kind[row]] == "advice" else f"Q-value {self._value[row]:.4g} of"
        return (f"agent {sh} -> agent {pa}: {what} action {ac} "
                f"(sharer n_visit {sn}, m_visit {sm}; partaker n_visit {pn}, m_visit {pm})")

    def mark_used(self, row: int) -> None:
        """Flag row ``row`` as used by its partaker."""
        self._used[row] = True

    def to_columns(self) -> dict[str, np.ndarray]:
        """All columns as fresh numpy arrays (int64, value float64, used bool, kind str)."""
        cols = {name: np.array(col, dtype=np.int64) for name, col in zip(self._INT_COLUMNS, self._ints)}
        cols["value"] = np.array(self._value, dtype=np.float64)
        cols["used"] = np.array(self._used, dtype=bool)
        cols["kind"] = np.array([KIND_NAMES[k] for k in self._kind], dtype="<U7")
        return cols


# --------------------------------------------------------------------------- #
# strategy base
# --------------------------------------------------------------------------- #
class Strategy(ABC):
    """Base of every advising strategy.

    Parameters
    ----------
    agents : sequence of learners (the team); agent ``i`` is ``agents[i]``.
    b_ask, b_give : per-agent budgets, non-negative int or ``math.inf``.
    rng : ``numpy.random.Generator``; the only source of the strategy's randomness.
    v_a : float >= 0, asking parameter of ``P_ask`` (default 0.5, the paper's HFO value).
    v_b : float >= 0, giving parameter of ``P_give`` (default 1.5, the paper's HFO value).
    ask_after_first_episode : bool (default False); ask only when ``episode >= 1``
        (0-based training episodes), i.e. once the agent finished its first episode.
    ask_once_per_state : bool (default False); each agent asks at most once per
        ``state.key`` per episode (the record is cleared by :meth:`end_episode`).
        A state counts as asked when the request is made, answered or not.
    selection : ``"random"`` (default, the paper's Γ) or ``"confident"``; how the
        Q-value sharing strategies pick one of several values shared for the same action.

    Every strategy accepts every option so one option dict (the runner's, from a
    domain's registry entry) fits all; options that do not apply to a strategy are
    validated and then ignored.

    Attributes: :attr:`spent_ask`, :attr:`spent_give`, :attr:`asks` (int64
    arrays of shape ``(n_agents,)``, fresh copies) and :attr:`events` (an
    :class:`EventLog`).
    """

    name = "base"
    #: True for a strategy whose ``decide`` is the agent's own ``act(state, explore=True)`` (Multi-IQL)
    decides_alone = False

    def __init__(self, agents, b_ask, b_give, rng, *, v_a: float = 0.5, v_b: float = 1.5,
                 ask_after_first_episode: bool = False, ask_once_per_state: bool = False,
                 selection: str = "random") -> None:
        try:
            agents = list(agents)
        except TypeError:
            raise TypeError(f"agents must be a sequence of learners, got {type(agents).__name__}") from None
        if not agents:
            raise ValueError("agents must hold at least one learner, got an empty sequence")
        for k, agent in enumerate(agents):
            missing = [m for m in _AGENT_METHODS if not callable(getattr(agent, m, None))]
            if missing:
                raise TypeError(f"agents[{k}] ({type(agent).__name__}) lacks {', '.join(missing)}; "
                                f"a learner needs {', '.join(_AGENT_METHODS)}")
        if not isinstance(rng, np.random.Generator):
            raise TypeError(f"rng must be a numpy.random.Generator, got {type(rng).__name__}")
        if selection not in SELECTIONS:
            raise ValueError(f"selection must be one of {', '.join(SELECTIONS)}, got {selection!r}")
        self.agents = agents
        self.n_agents = len(agents)
        self.b_ask = validate_budget("b_ask", b_ask)
        self.b_give = validate_budget("b_give", b_give)
        self.rng = rng
        self.v_a = validate_v("v_a", v_a)
        self.v_b = validate_v("v_b", v_b)
        self.ask_after_first_episode = _validate_flag("ask_after_first_episode", ask_after_first_episode)
        self.ask_once_per_state = _validate_flag("ask_once_per_state", ask_once_per_state)
        self.selection = selection
        self.events = EventLog()
        # hot-path state: plain Python lists of ints (numpy scalars are slower to bump)
        self._spent_ask = [0] * self.n_agents
        self._spent_give = [0] * self.n_agents
        self._asks = [0] * self.n_agents
        self._asked_states: list[set] = [set() for _ in range(self.n_agents)]
        # the others of agent i, in increasing index order (the order they answer)
        self._others = [tuple(j for j in range(self.n_agents) if j != i) for i in range(self.n_agents)]

    # ---------------- contract attributes ----------------
    @property
    def spent_ask(self) -> np.ndarray:
        """Requests that received at least one answer, per agent (int64, fresh copy)."""
        return np.array(self._spent_ask, dtype=np.int64)

    @property
    def spent_give(self) -> np.ndarray:
        """Advices / Q-values given, per agent (int64, fresh copy)."""
        return np.array(self._spent_give, dtype=np.int64)

    @property
    def asks(self) -> np.ndarray:
        """Requests made (answered or not), per agent (int64, fresh copy)."""
        return np.array(self._asks, dtype=np.int64)

    # ---------------- contract methods ----------------
    def decide(self, i: int, state, episode: int, step: int) -> int:
        """Training decision of agent ``i`` in ``state``; may change Q-values via ``set_q``.

        The skeleton every advising method shares: if ``i`` asks (:meth:`_try_ask`) and
        anything arrives (:meth:`_gather`), one ask is spent and :meth:`_use` decides;
        otherwise ``i`` acts ε-greedily.
        """
        if not (type(i) is int and 0 <= i < self.n_agents):    # the fast check; numpy ints are checked below
            self._check_agent(i)
        agent = self.agents[i]
        if not self._try_ask(i, state, episode):
            return agent.act(state, explore=True)
        received = self._gather(i, state, episode, step)
        if not received:
            return agent.act(state, explore=True)
        self._spent_ask[i] += 1
        return self._use(i, state, received)

    @abstractmethod
    def _gather(self, i: int, state, episode: int, step: int) -> list:
        """Ask every other agent for state ``state`` of partaker ``i``; the answers (possibly none)."""


    def end_episode(self, episode: int) -> None:
        """Close training episode ``episode``: forget the states asked in it."""
        if self.ask_once_per_state:
            for asked in self._asked_states:
                asked.clear()

    # ---------------- helpers for subclasses ----------------
    def _check_agent(self, i) -> None:
        if not (isinstance(i, Integral) and 0 <= i < self.n_agents):
            raise ValueError(f"agent index must be an int in [0, {self.n_agents - 1}], got {i!r}")

    def _try_ask(self, i: int, state, episode: int) -> bool:
        """Whether agent ``i`` asks now (Algorithm 1, lines 3-5, plus the optional conditions).

        Draws exactly one uniform from ``rng`` when agent ``i`` is eligible
        (budget left, episode condition met, state not yet asked this episode),
        none otherwise. Counts the request in :attr:`asks` and marks the state asked.
        """
        if self._spent_ask[i] >= self.b_ask:
            return False
        if self.ask_after_first_episode and episode < 1:
            return False
        if self.ask_once_per_state:
            asked = self._asked_states[i]
            key = state.key
            if key in asked:
                return False
        if self.rng.random() >= p_ask(self.agents[i].n_visit(state), self.v_a):
            return False
        self._asks[i] += 1
        if self.ask_once_per_state:
            asked.add(key)
        return True

    def _greedy(self, q: list) -> int:
        """argmax of the Q-row ``q`` (a list); ties broken uniformly with one
        ``rng.integers`` draw (only when tied). Lists beat numpy on rows this short."""
        top = max(q)
        if q.count(top) == 1:
            return q.index(top)
        ties = [a for a, v in enumerate(q) if v == top]
        return ties[int(self.rng.integers(len(ties)))]

    def _use(self, i: int, state, shared: list) -> int:
        """The partaker's action given the non-empty answers: by default the Q-value
        integration of PSAF and AdhocTD-Q, Γ and replace (Algorithm 1, lines 10-15).

        ``shared`` holds ``(action, value, confidence, event_row)`` tuples in the
        sharers' answering order. For each action, in increasing action order, one
        value is kept: ``selection="random"`` picks uniformly among that action's
        values (one ``rng.integers`` draw when there are several);
        ``"confident"`` keeps the highest confidence (ties: uniform, one draw
        when tied). Each kept value replaces ``Q_i(s, a)`` via ``set_q``; the
        partaker then acts greedily, ``agent.greedy_action(state, training=True)``.
        """
        agent = self.agents[i]
        by_action: dict[int, list] = {}
        for item in shared:
            by_action.setdefault(item[0], []).append(item)
        rng = self.rng
        for action in sorted(by_action):
            items = by_action[action]
            if len(items) == 1:
                chosen = items[0]
            elif self.selection == "random":
                chosen = items[int(rng.integers(len(items)))]
            else:
                top = max(it[2] for it in items)
                best = [it for it in items if it[2] == top]
                chosen = best[0] if len(best) == 1 else best[int(rng.integers(len(best)))]
            agent.set_q(state, action, chosen[1])
            self.events.mark_used(chosen[3])
        return agent.greedy_action(state, training=True)
