"""SARSA(lambda) and Watkins Q(lambda) with accumulating, sparse eligibility traces.

Both follow Sutton & Barto (1998, section 7.5 / 7.6; 2018, section 12.7), as the PSAF paper
uses them (docs/learners.md; alpha = 0.1, gamma = 0.9, lambda = 0.9, epsilon = 0.1):

    delta = r + gamma**k * target - Q(s, a)     (terminal: delta = r - Q(s, a))
    e(s, a) += 1 ;  Q += alpha' * delta * e  for every traced pair ;  e *= gamma**k * lambda

* ``target``: SARSA(lambda) ``Q(s', a')``; Q(lambda) ``max_b Q(s', b)``, and Watkins' cut:
  when ``a'`` is not greedy in ``s'`` (``Q(s', a') < max_b Q(s', b)``, values before the
  update) all traces are cleared instead of decayed.
* SMDP (HFO): ``k`` >= 1 is the number of cycles since the previous decision; the caller
  passes ``r`` already discounted within the interval.  ``k`` of ``update_terminal`` is
  accepted for symmetry but does not enter ``delta``.  Traces decay by ``gamma**k * lambda``.
* Step size: tabular representations use ``alpha``; linear tile coding uses
  ``alpha / n_tilings`` per active tile (Sutton & Barto 2018, section 9.5.4), so one update
  moves ``Q(s, a)`` by ``alpha * delta`` when the tiles do not collide.
* Traces are sparse and an update costs O(number of traced entries).  Tabular: a dict
  ``(key, a) -> [row, a, e]`` (``row`` the Q row itself); a trace that decays below
  ``trace_threshold`` (default 1e-4; 0 keeps every trace until the episode ends) is
  dropped.  Linear: a buffer with one entry
  ``(tile * n_actions + a, coefficient)`` per visit and active tile (accumulating traces are
  the sum of these); an entry is dropped once its coefficient is below the threshold.
  The linear inner loops (``Q(s, .)`` and the trace update) run in :mod:`learners.kernels`,
  in numpy's own order, so the results are the numpy formulas' to the last bit.
* epsilon-greedy: with probability epsilon a random action drawn from ``explore_probs``
  (default uniform over **all** actions, the greedy one included -- the textbook rule);
  otherwise greedy.  Greedy ties: uniformly random in training; in evaluation
  (``act(state, explore=False)`` / ``greedy_action(state, training=False)``) the first
  maximal action in ``tie_order`` (default 0, 1, 2, ...).
* Every random draw is ``rng.random()`` on the Generator given at construction.
* Counters: ``update`` / ``update_terminal`` increment ``m_visit(s, a)`` and ``n_visit(s)``
  for the taken pair, keyed by ``State.key``; ``n_visit(s) == sum_a m_visit(s, a)``.
* Storage: tabular -- ``table``, a dict ``key -> list of n_actions floats`` that grows only on
  ``update`` / ``set_q`` (unseen states read as zeros); linear -- ``weights`` (n_features,
  n_actions) float64 (write it only through ``set_q`` / ``update``: Q(s, .) of the last state
  read is cached until the next write).
* ``state_dict()`` / ``from_state_dict(state)``: everything the agent learnt (Q, counters, the
  random generator's state) with its parameters and representation, as the plain arrays an
  ``.npz`` holds (the fields are listed in :mod:`learners.persistence`); ``save(path)`` /
  ``load(path)`` write and read that file.  A restored agent continues the saved random stream
  unless given another Generator; traces are not kept (it starts as after ``begin_episode()``).
"""

from __future__ import annotations

import math
import os
from bisect import bisect_right

import numpy as np

from .npz import from_json, npz_bytes, pack_keys, read_npz, to_json, unpack_keys
from .representation import _check_positive_int, _kernels, make_representation

__all__ = ["SarsaLambda", "QLambda", "ALGORITHMS", "DEFAULT_TRACE_THRESHOLD", "STATE_FORMAT", "STATE_VERSION",
           "from_state_dict"]

DEFAULT_TRACE_THRESHOLD = 1e-4
#: The layout of ``state_dict()`` (and so of a saved agent's ``.npz``), and its version.
STATE_FORMAT = "hfo_sim.learners.agent"
STATE_VERSION = 1


def _check_unit(name: str, value, low_open: bool) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise TypeError(f"{name} must be a number, got {type(value).__name__}")
    v = float(value)
    ok = (0.0 < v <= 1.0) if low_open else (0.0 <= v <= 1.0)
    if not ok:
        raise ValueError(f"{name} must be in {'(0, 1]' if low_open else '[0, 1]'}, got {value}")
    return v


class _TDLambda:
    """Shared machinery of :class:`SarsaLambda` and :class:`QLambda` (see the module docstring)."""

    algorithm = ""
    _watkins = False
    #: linear learners: ``act``, ``update`` and ``act_and_update`` in one kernel call each
    #: (:func:`learners.kernels.greedy`, ``td_update``, ``act_update``), equal bit for bit to the
    #: Python lines (False runs those; the tests compare them)
    _fused = True

    def __init__(self, n_actions: int, rep, alpha: float = 0.1, gamma: float = 0.9, lam: float = 0.9,
                 epsilon: float = 0.1, explore_probs=None, tie_order=None, rng: np.random.Generator | None = None,
                 trace_threshold: float = DEFAULT_TRACE_THRESHOLD):
        n = _check_positive_int("n_actions", n_actions)
        if not (hasattr(rep, "encode") and hasattr(rep, "n_features") and hasattr(rep, "spec")):
            raise TypeError(f"rep must be a learners representation (Tabular, OneDTiles, TileCoding), got {type(rep).__name__}")
        if isinstance(rng, (int, np.integer)) and not isinstance(rng, bool):
            rng = np.random.default_rng(int(rng))
        if not isinstance(rng, np.random.Generator):
            raise TypeError(f"rng must be a numpy.random.Generator (or an int seed), got {type(rng).__name__}")
        self.n_actions = n
        self.rep = rep
        self.alpha = _check_unit("alpha", alpha, low_open=True)
        self.gamma = _check_unit("gamma", gamma, low_open=False)
        self.lam = _check_unit("lam", lam, low_open=False)
        self.epsilon = _check_unit("epsilon", epsilon, low_open=False)
        thr = float(trace_threshold)
        if not (0.0 <= thr < 1.0):
            raise ValueError(f"trace_threshold must be in [0, 1), got {trace_threshold}")
        self.trace_threshold = thr
        self.rng = rng
        self._random = rng.random

        if explore_probs is None:
            self.explore_probs = None
            self._cum = None
        else:
            p = np.asarray(explore_probs, dtype=np.float64)
            if p.shape != (n,) or not np.all(np.isfinite(p)) or np.any(p < 0) or abs(p.sum() - 1.0) > 1e-9:
                raise ValueError(f"explore_probs must be {n} non-negative probabilities summing to 1, got {explore_probs}")
            self.explore_probs = tuple(float(v) for v in p)
            cum = np.cumsum(p).tolist()
            cum[-1] = 1.0
            self._cum = cum
        if tie_order is None:
            self.tie_order = tuple(range(n))
        else:
            order = tuple(int(a) for a in tie_order)
            if sorted(order) != list(range(n)):
                raise ValueError(f"tie_order must be a permutation of 0..{n - 1}, got {tuple(tie_order)}")
            self.tie_order = order

        self.linear = rep.n_features is not None
        self._zero = [0.0] * n
        if self.linear:
            n_active = getattr(rep, "n_active", None)
            if not n_active:
                raise ValueError("a linear representation must state n_active (tiles per state)")
            self.weights = np.zeros((int(rep.n_features), n), dtype=np.float64)
            self._wflat = self.weights.reshape(-1)
            self._step = self.alpha / n_active
            self._qc_state = self._qc_val = None  # cache of the last Q(state, .); cleared on writes
            self._qbuf = np.empty(n, dtype=np.float64)
            self._tied: dict = {}                 # -mask of kernels.greedy -> the tied actions
        else:
            self.table: dict = {}
            self._step = self.alpha
        self._traces: dict = {}
        self._tidx = np.empty(512, dtype=np.intp)
        self._tcoef = np.empty(512, dtype=np.float64)
        self._t0 = self._t1 = 0
        self._m: dict = {}                        # key -> m_visit of each action (n_visit: their sum)

    # ---------------------------------------------------------------- Q access
    def _qlist(self, state) -> list:
        """Q(state, .) as a list; for the tabular dict it is the stored row itself (do not mutate)."""
        if self.linear:
            if state is self._qc_state:  # act(s') then update(s, a, r, s', a'): computed once
                return self._qc_val
            _kernels().q_sum(self.weights, state.tiles, self._qbuf)   # = weights.take(tiles, axis=0).sum(axis=0)
            q = self._qbuf.tolist()
            self._qc_state, self._qc_val = state, q
            return q
        return self.table.get(state.key, self._zero)

    def q_values(self, state) -> np.ndarray:
        """Q(state, a) for every action, a fresh float64 array."""
        return np.array(self._qlist(state), dtype=np.float64)

    def set_q(self, state, a: int, value: float) -> None:
        """Make ``q_values(state)[a] == value``: tabular stores it; linear spreads the
        difference over the active tiles (a tile present c_j times gets ``d * c_j / sum c^2``)."""
        a = self._check_action(a, "a")
        v = float(value)
        if not math.isfinite(v):
            raise ValueError(f"value must be finite, got {value}")
        if self.linear:
            tiles, counts = np.unique(np.asarray(state.tiles, dtype=np.intp), return_counts=True)
            self._qc_state = None
            d = v - float(self.weights[list(state.tiles), a].sum())
            self.weights[tiles, a] += d * counts / float((counts * counts).sum())
        else:
            row = self.table.get(state.key)
            if row is None:
                row = self.table[state.key] = list(self._zero)
            row[a] = v

    # ---------------------------------------------------------------- acting
    def _greedy(self, q: list, training: bool) -> int:
        m = max(q)
        if q.count(m) == 1:
            return q.index(m)
        if training:
            best = [a for a, v in enumerate(q) if v == m]
            return best[int(self._random() * len(best))]
        for a in self.tie_order:
            if q[a] == m:
                return a
        raise ValueError("Q-values contain NaN")

    def greedy_action(self, state, training: bool = True) -> int:
        """argmax_a Q(state, a); ties random in training, by ``tie_order`` otherwise."""
        return self._greedy(self._qlist(state), training)

    def _random_action(self) -> int:
        u = self._random()
        if self._cum is None:
            return int(u * self.n_actions)
        return min(bisect_right(self._cum, u), self.n_actions - 1)

    def act(self, state, explore: bool = True) -> int:
        """epsilon-greedy action (training) or the greedy one with ``tie_order`` (``explore=False``)."""
        if explore:
            if self._random() < self.epsilon:
                return self._random_action()
            if self.linear and self._fused:
                return self._greedy_fused(state, True)
            return self._greedy(self._qlist(state), True)
        if self.linear and self._fused:
            return self._greedy_fused(state, False)
        return self._greedy(self._qlist(state), False)

    def _greedy_fused(self, state, training: bool) -> int:
        """:meth:`_greedy` of a linear learner by :func:`learners.kernels.greedy`: the same action and the
        same random draw (ties in training: ``tied[int(random() * len(tied))]``, tied in increasing order)."""
        a = _kernels().greedy(self.weights, state.tiles)
        if a >= 0:
            return a
        return self._break_tie(a, state, training)

    def _break_tie(self, a: int, state, training: bool) -> int:
        """The greedy action when :func:`learners.kernels.greedy` returned ``a < 0`` (tied, or NaN)."""
        if a == -1:                           # NaN, or too many actions for a mask
            return self._greedy(self._qlist(state), training)
        tied = self._tied.get(a)
        if tied is None:
            mask = -a
            tied = self._tied[a] = tuple(b for b in range(self.n_actions) if mask >> b & 1)
        if training:
            return tied[int(self._random() * len(tied))]
        for b in self.tie_order:
            if b in tied:
                return b

    # ---------------------------------------------------------------- counters
    def n_visit(self, state) -> int:
        """Training updates of any pair taken in ``state`` (the sum of its ``m_visit``)."""
        row = self._m.get(state.key)
        return 0 if row is None else sum(row)

    def m_visit(self, state, a: int) -> int:
        """Training updates of ``(state, a)`` as the pair taken."""
        row = self._m.get(state.key)
        return 0 if row is None else row[a]

    def _count(self, key, a: int) -> None:
        row = self._m.get(key)
        if row is None:
            row = self._m[key] = [0] * self.n_actions
        row[a] += 1

    # ---------------------------------------------------------------- learning
    def begin_episode(self) -> None:
        """Clear the eligibility traces (call at the start of every training episode)."""
        self._traces = {}
        self._t0 = self._t1 = 0

    @property
    def n_traced(self) -> int:
        """Tabular: number of traced (key, action) pairs; linear: live trace entries (one per
        visit and active tile, so a tile-action pair visited twice counts twice)."""
        if self.linear:
            return self._t1 - self._t0
        return len(self._traces)

    def trace(self, state, a: int) -> float:
        """Current eligibility e(s, a) (tabular) or the summed eligibility of the active
        tiles' weights for action a (linear)."""
        if self.linear:
            idx = self._tidx[self._t0:self._t1]
            c = self._tcoef[self._t0:self._t1]
            flat = np.asarray(state.tiles, dtype=np.intp) * self.n_actions + a
            return float(sum(c[idx == f].sum() for f in flat))
        entry = self._traces.get((state.key, a))
        return 0.0 if entry is None else entry[2]

    def _check_action(self, a, name: str) -> int:
        if not (0 <= a < self.n_actions) or a != int(a):
            raise ValueError(f"{name} must be an action in 0..{self.n_actions - 1}, got {a}")
        return int(a)

    def _reserve(self, n_new: int) -> tuple[int, int]:
        """Linear traces: make room for ``n_new`` entries after the live ones; their (t0, t1).

        The trace buffer holds one entry per (visit, active tile), oldest first, so the
        coefficients are non-decreasing and dropping below the threshold cuts a prefix.
        """
        t0, t1 = self._t0, self._t1
        if t1 + n_new > len(self._tidx):
            live = t1 - t0
            cap = max(2 * (live + n_new), self._tidx.shape[0])
            idx_buf = np.empty(cap, dtype=np.intp)
            coef_buf = np.empty(cap, dtype=np.float64)
            idx_buf[:live] = self._tidx[t0:t1]
            coef_buf[:live] = self._tcoef[t0:t1]
            self._tidx, self._tcoef = idx_buf, coef_buf
            self._t0, self._t1 = t0, t1 = 0, live
        return t0, t1

    def _advance(self, t0: int, t1: int, dead: int, decay: float) -> None:
        """Linear traces after a step that left entries ``t0 .. t1``: the ``dead`` oldest dropped,
        all of them when ``decay`` is 0 (the traces are cleared)."""
        if decay == 0.0:
            self._t0 = self._t1 = 0
            return
        t0 += dead
        if t0 == t1:
            t0 = t1 = 0
        self._t0, self._t1 = t0, t1

    def _learn(self, s, a: int, delta: float, decay: float) -> None:
        """e(s, a) += 1; Q += step * delta * e; e *= decay (drop below threshold)."""
        tr = self._traces
        thr = self.trace_threshold
        step = self._step * delta
        if self.linear:
            self._qc_state = None
            t0, t1 = self._reserve(len(s.tiles))
            # tidx[t1:t1 + n_new] = tiles * n_actions + a; coef[t1:t1 + n_new] = 1; t1 += n_new;
            # np.add.at(wflat, tidx[t0:t1], step * coef[t0:t1]); coef[t0:t1] *= decay; drop the prefix < thr
            dead = _kernels().trace_step(self._wflat, self._tidx, self._tcoef, t0, t1, s.tiles, a, self.n_actions,
                                         step, decay, thr)
            self._advance(t0, t1 + len(s.tiles), dead, decay)
            return
        # tabular traces: (key, a) -> [row, a, e], row = table[key] (rows are never replaced), so that
        # the loop below reads e(k, b) and adds to Q(k, b) without hashing a key:
        #   for every traced (k, b): Q(k, b) += step * e(k, b); e(k, b) *= decay; drop it if below thr
        p = (s.key, a)
        entry = tr.get(p)
        if entry is None:
            table = self.table
            row = table.get(s.key)
            if row is None:
                row = table[s.key] = list(self._zero)
            tr[p] = entry = [row, a, 0.0]
        entry[2] += 1.0
        if decay == 0.0:
            for row, b, e in tr.values():
                row[b] += step * e
            self._traces = {}
            return
        dead = None
        for p, entry in tr.items():
            row, b, e = entry
            row[b] += step * e
            e *= decay
            if e < thr:
                if dead is None:
                    dead = [p]
                else:
                    dead.append(p)
            else:
                entry[2] = e
        if dead is not None:
            for p in dead:
                del tr[p]

    def update(self, s, a: int, reward: float, s_next, a_next: int, k: int = 1) -> None:
        """One TD(lambda) step for the transition (s, a) -> (s_next, a_next), k cycles apart."""
        if not (0 <= a < self.n_actions):
            self._check_action(a, "a")
        if not (0 <= a_next < self.n_actions):
            self._check_action(a_next, "a_next")
        if k < 1:
            raise ValueError(f"k must be an int >= 1 (cycles since the previous decision), got {k}")
        gk = self.gamma if k == 1 else self.gamma ** k
        if self.linear and self._fused:
            # the lines below for a linear learner, in one kernel call (learners.kernels.td_update)
            self._count(s.key, a)
            self._qc_state = None
            t0, t1 = self._reserve(len(s.tiles))
            self._t0, self._t1 = _kernels().td_update(self.weights, self._wflat, self._tidx, self._tcoef, t0, t1,
                                                      s.tiles, a, s_next.tiles, a_next, reward, gk, self.lam,
                                                      self._watkins, self._step, self.trace_threshold)
            return
        q_next = self._qlist(s_next)
        decay = gk * self.lam
        if self._watkins:
            target = max(q_next)
            if q_next[a_next] != target:
                decay = 0.0
        else:
            target = q_next[a_next]
        delta = reward + gk * target - self._qlist(s)[a]
        self._count(s.key, a)
        self._learn(s, a, delta, decay)

    def act_and_update(self, s, a: int, reward: float, s_next, k: int = 1) -> int:
        """``a_next = act(s_next)``, then ``update(s, a, reward, s_next, a_next, k)``; returns ``a_next``.

        The same random draws, weights, traces and counters as the two calls (a strategy that lets
        the agent choose alone, Multi-IQL, lets the runner make them one); a linear learner does both
        in one kernel call (:func:`learners.kernels.act_update`), breaking a tie of greedy actions
        here as ``act`` does (only a tie of +0.0 with -0.0, or a NaN, goes through ``act``'s Python lines).
        """
        if not (self.linear and self._fused):
            a_next = self.act(s_next, explore=True)
            self.update(s, a, reward, s_next, a_next, k)
            return a_next
        a_next = self._random_action() if self._random() < self.epsilon else -1     # -1: greedy, in the kernel
        if not (0 <= a < self.n_actions):
            self._check_action(a, "a")
        if k < 1:
            raise ValueError(f"k must be an int >= 1 (cycles since the previous decision), got {k}")
        gk = self.gamma if k == 1 else self.gamma ** k
        row = self._m.get(s.key)                # self._count(s.key, a)
        if row is None:
            row = self._m[s.key] = [0] * self.n_actions
        row[a] += 1
        self._qc_state = None
        t0, t1 = self._t0, self._t1
        if t1 + len(s.tiles) > len(self._tidx):
            t0, t1 = self._reserve(len(s.tiles))
        kernels = _kernels()
        args = (reward, gk, self.lam, self._watkins, self._step, self.trace_threshold)
        a_next, self._t0, self._t1 = kernels.act_update(self.weights, self._wflat, self._tidx, self._tcoef, t0, t1,
                                                        s.tiles, a, s_next.tiles, a_next, *args)
        if a_next >= 0:
            return a_next
        if a_next != -1:                       # tied in s_next, the update made: the tie broken as act breaks it
            return self._break_tie(a_next, s_next, True)
        a_next = self._greedy(self._qlist(s_next), True)     # NaN or a signed-zero tie: act's Python lines,
        self._qc_state = None                                # then the update
        self._t0, self._t1 = kernels.td_update(self.weights, self._wflat, self._tidx, self._tcoef, t0, t1, s.tiles,
                                               a, s_next.tiles, a_next, *args)
        return a_next

    def update_terminal(self, s, a: int, reward: float, k: int = 1) -> None:
        """The last step of an episode: delta = reward - Q(s, a); traces are cleared."""
        if not (0 <= a < self.n_actions):
            self._check_action(a, "a")
        if k < 1:
            raise ValueError(f"k must be an int >= 1 (cycles since the previous decision), got {k}")
        delta = reward - self._qlist(s)[a]
        self._count(s.key, a)
        self._learn(s, a, delta, 0.0)

    # ---------------------------------------------------------------- persistence
    @property
    def params(self) -> dict:
        """Constructor parameters (without n_actions, rep, rng)."""
        return {"alpha": self.alpha, "gamma": self.gamma, "lam": self.lam, "epsilon": self.epsilon,
                "explore_probs": self.explore_probs, "tie_order": self.tie_order,
                "trace_threshold": self.trace_threshold}

    def state_dict(self) -> dict[str, np.ndarray]:
        """Everything needed to rebuild this agent, as plain arrays (see the module docstring).

        Traces are not included (take it between episodes).
        """
        state = {
            "format": np.array(STATE_FORMAT), "version": np.int64(STATE_VERSION),
            "algorithm": np.array(self.algorithm), "n_actions": np.int64(self.n_actions),
            "params": to_json(self.params), "representation": to_json(self.rep.spec),
            "rng_state": to_json(self.rng.bit_generator.state),
        }
        if self.linear:
            state["weights"] = self.weights.copy()
        else:
            keys = list(self.table)
            state.update({f"q_keys_{k}": v for k, v in pack_keys(keys).items()})
            state["q_rows"] = np.array([self.table[k] for k in keys],
                                       dtype=np.float64).reshape(len(keys), self.n_actions)
        mkeys = list(self._m)
        state.update({f"m_keys_{k}": v for k, v in pack_keys(mkeys).items()})
        state["m_rows"] = np.array([self._m[k] for k in mkeys], dtype=np.int64).reshape(len(mkeys), self.n_actions)
        return state

    @classmethod
    def from_state_dict(cls, state: dict, rng: np.random.Generator | None = None, where: str = "state"):
        """Rebuild an agent of this class from :meth:`state_dict` (see :func:`from_state_dict`)."""
        agent = from_state_dict(state, rng=rng, where=where)
        if not isinstance(agent, cls):
            raise ValueError(f"{where} holds a {type(agent).__name__}, not a {cls.__name__}")
        return agent

    def save(self, path) -> str:
        """Write :meth:`state_dict` to an ``.npz`` (``.npz`` appended when missing; read with
        allow_pickle=False); returns the path written."""
        path = os.fspath(path)
        if not path.endswith(".npz"):
            path += ".npz"
        with open(path, "wb") as f:
            f.write(npz_bytes(self.state_dict()))
        return path

    @classmethod
    def load(cls, path, rng: np.random.Generator | None = None):
        """Load an agent saved by :meth:`save`; it must be of this class."""
        path = os.fspath(path)
        return cls.from_state_dict(read_npz(path, f"{STATE_FORMAT} file"), rng=rng, where=path)


class SarsaLambda(_TDLambda):
    """On-policy SARSA(lambda): target Q(s', a') for the action actually chosen in s'."""

    algorithm = "sarsa_lambda"
    _watkins = False


class QLambda(_TDLambda):
    """Watkins' Q(lambda): target max_b Q(s', b); traces cut after a non-greedy a'."""

    algorithm = "q_lambda"
    _watkins = True


#: The learners by the ``algorithm`` their state names.
ALGORITHMS = {SarsaLambda.algorithm: SarsaLambda, QLambda.algorithm: QLambda}


def _field(state: dict, name: str, where: str):
    if name not in state:
        raise ValueError(f"{where}: missing field {name!r} (not a complete {STATE_FORMAT} v{STATE_VERSION} file)")
    return state[name]


def from_state_dict(state: dict, rng: np.random.Generator | None = None, where: str = "state"):
    """The agent (SarsaLambda or QLambda, by the state's ``algorithm``) that ``state_dict()`` described.

    ``rng=None`` restores the saved bit-generator state (the agent draws exactly what the
    original would have drawn next); a Generator given replaces it. ``where`` names the source
    in errors (a file's path). Raises ValueError for a state of another format or version,
    a missing field or parameters the learners refuse.
    """
    fmt = str(_field(state, "format", where))
    if fmt != STATE_FORMAT:
        raise ValueError(f"{where}: format {fmt!r} is not {STATE_FORMAT!r}")
    version = int(_field(state, "version", where))
    if version != STATE_VERSION:
        raise ValueError(f"{where}: version {version} is not supported (expected {STATE_VERSION})")
    algorithm = str(_field(state, "algorithm", where))
    if algorithm not in ALGORITHMS:
        raise ValueError(f"{where}: algorithm {algorithm!r} is not one of {sorted(ALGORITHMS)}")
    n_actions = int(_field(state, "n_actions", where))
    params = from_json(_field(state, "params", where))
    rep = make_representation(from_json(_field(state, "representation", where)))
    if rng is None:
        saved = from_json(_field(state, "rng_state", where))
        name = saved.get("bit_generator")
        bitgen_cls = getattr(np.random, str(name), None)
        if bitgen_cls is None or not isinstance(bitgen_cls, type) or not issubclass(bitgen_cls, np.random.BitGenerator):
            raise ValueError(f"{where}: unknown bit generator {name!r} in rng_state")
        bitgen = bitgen_cls()
        bitgen.state = saved
        rng = np.random.Generator(bitgen)
    try:
        agent = ALGORITHMS[algorithm](n_actions, rep, rng=rng, **params)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{where}: bad saved parameters ({exc})") from None
    if agent.linear:
        w = _field(state, "weights", where)
        if w.shape != agent.weights.shape:
            raise ValueError(f"{where}: weights shape {w.shape} does not match {agent.weights.shape}")
        agent.weights[...] = w
        agent._qc_state = None
    else:
        keys = unpack_keys(int(_field(state, "q_keys_kind", where)), _field(state, "q_keys_len", where),
                           _field(state, "q_keys_data", where))
        rows = _field(state, "q_rows", where)
        if rows.shape != (len(keys), n_actions):
            raise ValueError(f"{where}: q_rows shape {rows.shape} does not match ({len(keys)}, {n_actions})")
        agent.table.update(zip(keys, rows.tolist()))
    mkeys = unpack_keys(int(_field(state, "m_keys_kind", where)), _field(state, "m_keys_len", where),
                        _field(state, "m_keys_data", where))
    mrows = _field(state, "m_rows", where)
    if mrows.shape != (len(mkeys), n_actions):
        raise ValueError(f"{where}: m_rows shape {mrows.shape} does not match ({len(mkeys)}, {n_actions})")
    for k, row in zip(mkeys, mrows.tolist()):
        agent._m[k] = row
    return agent
