"""One run of the paper's protocol: a team of learners, an advising strategy, a domain.

The loop, per training episode::

    domain.reset()
    while not done:
        for each agent i whose decision is due:
            s = representation.encode(domain.observation(i))
            a = strategy.decide(i, s, episode, step)        # may ask, share, set_q
            agent.update(s_prev, a_prev, R, s, a, k)          # SMDP: k cycles since i's last decision
        reward, done, cycles = domain.step(actions)
    every agent: agent.update_terminal(s_prev, a_prev, R)

SMDP credit: ``R`` is the reward collected since the agent's last decision,
each step's reward discounted by ``gamma`` per cycle elapsed before that step
(so the agent whose decision ended the episode gets the reward undiscounted,
a teammate that decided 30 cycles earlier gets ``gamma**30`` of it), and the
bootstrap is discounted by ``gamma**k`` (docs/learners.md, "SMDP discounting": the
reference HFO implementation discounts per cycle). In the grid domains every step is one
cycle, so this is ordinary SARSA(λ)/Q(λ).

Evaluation (before training, at episode 0: the untrained team, as the paper's curves
start there; then every ``eval_every`` training episodes, ``eval_episodes`` episodes):
greedy actions (``agent.act(s, explore=False)``), no learning, no sharing, on a
fixed list of episode seeds drawn once per run, so every evaluation point of a
run sees the same starts. A domain whose cores step together (HFO: ``HFOGame.many``,
``step_games``) plays a point's evaluation episodes at once, one core each, with the same
results as one after another (each depends only on its seed and the frozen team); a
point whose episodes are recorded plays them one at a time. An episode whose every decision
of its last play the team still makes is not played again: its outcome is reused; one the
team now plays differently from some decision on is played again from that step, on a core
put back where it was (``core.snapshot`` / ``core.restore``). Same results: a core's
reset(seed) starts the same episode, and restore(snap) goes on as from that point
(:meth:`Run.evaluate`). ``eval_episodes = 0`` (Predator-Prey) averages the
metric over the block of training episodes instead (no point at episode 0).

Metrics: every domain's registry entry lists its metrics and how each is measured
(docs/protocols.md, "Metrics"): HFO ``gp`` (% of evaluation episodes with a goal) and
``tg`` (mean cycles of the scoring episodes, NaN when none scored); Predator-Prey ``tg``
(steps to capture, the episode limit when not captured); Spread ``ars`` (per episode the
mean over steps of ``gamma**t * r_t``, averaged over episodes).
"""

from __future__ import annotations

import math
import time
from typing import Callable, NamedTuple

import numpy as np

from hfo_sim import domains
from hfo_sim.constants import status_name
from hfo_sim.steps import drive, drive_together

from .config import LEARNERS, RunConfig


class Stop(NamedTuple):
    """An evaluation episode just before one step's decisions: what :meth:`Run._eval_steps` goes on from."""

    snapshot: object          # core.snapshot() (None: the core cannot be put back here)
    disc: float               # the discounted reward so far
    steps: int                # the steps so far
    n_decisions: int          # the decisions made before this step


class EvalPlay(NamedTuple):
    """The last play of one evaluation seed."""

    decisions: list           # (agent, state, action) of every decision, in order
    outcome: tuple            # (status name, cycles, discounted mean reward)
    stops: list | None        # a Stop before each step (None: the core has no snapshot)


def make_team(config: RunConfig, n_agents: int, n_actions: int, rngs):
    """The learners of one run (SARSA(λ) or Q(λ)) and their shared representation, as the domain's
    registry entry describes them (representation, exploratory pick, evaluation tie order)."""
    import learners

    domain = domains.get(config.domain)
    rep = learners.make_representation(dict(domain.representation))
    cls = getattr(learners, LEARNERS[config.learner])
    explore = domain.explore_probs.get(config.explore)   # a pick the domain does not name is uniform
    agents = [cls(n_actions, rep, alpha=config.alpha, gamma=config.gamma, lam=config.lam,
                  epsilon=config.epsilon, explore_probs=explore, tie_order=domain.tie_order, rng=rngs[i])
              for i in range(n_agents)]
    return rep, agents


def make_strategy_for(config: RunConfig, agents, rng):
    """The run's advising strategy (every strategy takes every option; those that do not apply are ignored)."""
    import advising

    return advising.make_strategy(config.method, agents, config.budget, config.budget, rng,
                                  v_a=config.v_a, v_b=config.v_b, selection=config.selection,
                                  ask_after_first_episode=config.ask_after_first_episode,
                                  ask_once_per_state=config.ask_once_per_state)


def measure(metric, outcomes) -> float:
    """The value of ``metric`` (a :class:`hfo_sim.domains.Metric`) over ``outcomes``: (success, cycles,
    discounted mean reward) of each episode, in play order (docs/protocols.md, "Metrics")."""
    n = len(outcomes)
    if metric.measure == "success_percentage":
        return 100.0 * sum(1 for ok, _, _ in outcomes if ok) / n
    if metric.measure == "success_cycles":
        goals = goal_cycles = 0
        for ok, cycles, _ in outcomes:
            if ok:
                goals += 1
                goal_cycles += cycles
        return goal_cycles / goals if goals else math.nan
    if metric.measure == "episode_cycles":
        return float(np.mean([cycles for _, cycles, _ in outcomes]))
    total = 0.0                                     # discounted_reward
    for _, _, mean_disc in outcomes:
        total += mean_disc
    return total / n


class Run:
    """State of one run; :meth:`execute` plays the whole protocol and returns (meta, arrays)."""

    def __init__(self, config: RunConfig, run: int, seed: int, recorder=None):
        self.config = config
        self.run = run
        self.seed = seed
        self.recorder = recorder
        ss = np.random.SeedSequence(seed)
        dom_ss, eval_ss, strat_ss, agents_ss = ss.spawn(4)
        opts = dict(config.domain_options)
        spec = domains.get(config.domain)
        self.domain = spec.make_core(seed=int(dom_ss.generate_state(1)[0]), **opts)
        self.eval_domain = spec.make_core(seed=int(eval_ss.generate_state(1)[0]), **opts)
        self.eval_seeds = [int(x) for x in eval_ss.spawn(1)[0].generate_state(max(config.eval_episodes, 1))]
        # the evaluation episodes played together, one core each, when the domain can (not at recorded points)
        self.eval_cores = spec.make_cores(len(self.eval_seeds), **opts) if config.eval_episodes > 0 else None
        n = self.domain.n_agents
        agent_rngs = [np.random.default_rng(s) for s in agents_ss.spawn(n)]
        self.rep, self.agents = make_team(config, n, self.domain.n_actions, agent_rngs)
        self.strategy = make_strategy_for(config, self.agents, np.random.default_rng(strat_ss))
        self.metrics = spec.metrics
        self.metric_names = spec.metric_names
        self.success = spec.success
        self._eval_memo = None      # per evaluation seed, its last EvalPlay
        self.eval_reused = 0        # evaluation episodes whose outcome was reused, not played (Run.evaluate)
        self.eval_resumed = 0       # evaluation episodes played again from a later step than their start

    # -- one training episode -------------------------------------------------------------
    def train_episode(self, episode: int) -> None:
        dom, rep, agents, decide = self.domain, self.rep, self.agents, self.strategy.decide
        gamma = self.config.gamma
        n = len(agents)
        for ag in agents:
            ag.begin_episode()
        if self.recorder is not None:
            self.recorder.begin_episode(dom, episode=episode, phase="train")
        dom.reset(None)
        prev_s = [None] * n
        prev_a = [0] * n
        ret = [0.0] * n         # reward since the agent's last decision, discounted per cycle
        since = [0] * n         # cycles since the agent's last decision
        step = 0
        # a strategy that lets each agent choose alone (Multi-IQL): its act and its update in one call
        alone = getattr(self.strategy, "decides_alone", False) and self.recorder is None
        act_and_update = [getattr(ag, "act_and_update", None) for ag in agents]
        alone = alone and None not in act_and_update
        encode, observation, deciders_of = rep.encode, dom.observation, dom.deciders
        # a core that makes every agent's observation at once (Predator-Prey): row i is observation(i)
        observations = getattr(dom, "observations", None)
        while not dom.done:
            deciders = deciders_of()
            actions = []
            rows = observations() if observations is not None else None
            for i in deciders:
                s = encode(observation(i) if rows is None else rows[i])
                if alone and prev_s[i] is not None:
                    a = act_and_update[i](prev_s[i], prev_a[i], ret[i], s, since[i])
                else:
                    if self.recorder is None:
                        a = decide(i, s, episode, step)
                    else:
                        a = self._decide_logged(i, s, episode, step)
                    if prev_s[i] is not None:
                        agents[i].update(prev_s[i], prev_a[i], ret[i], s, a, since[i])
                prev_s[i] = s
                prev_a[i] = a
                ret[i] = 0.0
                since[i] = 0
                actions.append(a)
            reward, done, cycles = dom.step(actions)
            step += 1
            for i in range(n):
                if prev_s[i] is not None:
                    if reward:
                        ret[i] += reward * gamma ** since[i]
                    since[i] += cycles
        for i in range(n):
            if prev_s[i] is not None:
                agents[i].update_terminal(prev_s[i], prev_a[i], ret[i], since[i])
        self.strategy.end_episode(episode)
        if self.recorder is not None:
            self.recorder.end_episode(dom, status=status_name(dom.status))

    def _decide_logged(self, i, s, episode, step) -> int:
        """``strategy.decide``, logging each sharing event it adds to the recording."""
        events = self.strategy.events
        before = len(events)
        a = self.strategy.decide(i, s, episode, step)
        for row in range(before, len(events)):
            self.recorder.log_event(events.describe(row))
        return a

    # -- one greedy evaluation episode ----------------------------------------------------
    def _eval_steps(self, core, seed: int, decisions: list | None = None, stops: list | None = None,
                    resume=None):
        """A greedy evaluation episode from ``seed`` on ``core``, as a steps generator (:mod:`hfo_sim.steps`);
        returns (status name, cycles, discounted mean reward).

        ``decisions``: a list that receives every decision made, in order, as (agent, state, action).
        ``stops`` (with ``decisions``): a list that receives a :class:`Stop` before each step's decisions.
        ``resume``: a Stop of an earlier play of the same seed, to go on from (``core.restore``)
        instead of starting with ``reset(seed)``.
        """
        rep, agents = self.rep, self.agents
        gamma = self.config.gamma
        log = decisions.append if decisions is not None else None
        if resume is None:
            core.reset(seed)
            disc = 0.0
            steps = 0
        else:
            core.restore(resume.snapshot)
            disc, steps = resume.disc, resume.steps
        while not core.done:
            if stops is not None:
                stops.append(Stop(core.snapshot(), disc, steps, len(decisions)))
            actions = []
            for i in core.deciders():
                s = rep.encode(core.observation(i))
                a = agents[i].act(s, explore=False)
                actions.append(a)
                if log is not None:
                    log((i, s, a))
            reward, _, _ = yield actions
            disc += reward * gamma ** steps
            steps += 1
        return status_name(core.status), core.episode_cycles, disc / max(steps, 1)

    def eval_episode(self, seed: int, episode: int, decisions: list | None = None) -> tuple[str, int, float]:
        """Play greedily from ``seed``; return (status name, cycles, discounted mean reward)."""
        dom = self.eval_domain
        if self.recorder is not None:
            self.recorder.begin_episode(dom, episode=episode, phase="eval")
        result = drive(self._eval_steps(dom, seed, decisions), dom.step)
        if self.recorder is not None:
            self.recorder.end_episode(dom, status=status_name(dom.status))
        return result

    def eval_episodes_together(self, which=None, decisions=None, stops=None, resumes=None
                               ) -> list[tuple[str, int, float]]:
        """:meth:`eval_episode` of the evaluation seeds ``which`` (indices; default all), played at once on
        ``eval_cores`` (seed j on core j). ``decisions[j]``, ``stops[j]``, ``resumes[j]``: seed j's
        arguments of :meth:`_eval_steps`.

        Each episode depends only on its seed and the (frozen, greedy) team, so this gives
        exactly what playing them one after another gives; the cores' engine steps of every
        round of decisions run in one call (the core class's ``step_many``).
        """
        which = range(len(self.eval_seeds)) if which is None else which
        cores = {j: self.eval_cores[j] for j in which}
        if not cores:
            return []
        decisions, stops, resumes = decisions or {}, stops or {}, resumes or {}
        ends = drive_together({j: self._eval_steps(cores[j], self.eval_seeds[j], decisions.get(j), stops.get(j),
                                                   resumes.get(j)) for j in cores},
                              cores, type(self.eval_cores[0]).step_many)
        return [ends[j] for j in cores]

    def _first_change(self, j: int) -> int | None:
        """Where evaluation seed j's last play stops being what the team would play now: None when every
        decision of it stands, else the index of the first decision the team now makes differently
        (-1: not played yet). The states it met are the same up to there, since the actions are."""
        memo = self._eval_memo[j]
        if memo is None:
            return -1
        agents = self.agents
        for k, (i, s, a) in enumerate(memo.decisions):
            if agents[i].act(s, explore=False) != a:
                return k
        return None

    def evaluate(self, episode: int) -> dict[str, float]:
        """Every metric of the domain over the greedy evaluation episodes.

        An evaluation episode is a function of its seed and of the greedy actions taken in the
        states it meets. So the episode of a seed whose every decision the team still makes
        the same way is the one played last time, and its outcome is reused without playing
        it; an episode that the team now plays differently from some decision on is played
        again from the step of that decision, the core put back where it was then
        (``core.snapshot`` / ``core.restore``, when the core offers them), not from its start.
        At a recorded point every episode is played whole.
        """
        recorded = self.recorder is not None and self.recorder.selects(episode=episode, phase="eval")
        n = len(self.eval_seeds)
        if self._eval_memo is None:
            self._eval_memo = [None] * n
        together = self.eval_cores is not None and not recorded
        resumable = together and callable(getattr(self.eval_cores[0], "snapshot", None))
        todo, decisions, stops, resumes = [], {}, {}, {}
        for j in range(n):
            k = -1 if recorded else self._first_change(j)
            if k is None:
                continue
            todo.append(j)
            decisions[j], stops[j] = [], ([] if resumable else None)
            memo = self._eval_memo[j]
            if k >= 0 and resumable and memo.stops:
                t = max(t for t, stop in enumerate(memo.stops) if stop.n_decisions <= k)   # the step of decision k
                if memo.stops[t].snapshot is not None:
                    decisions[j] = memo.decisions[:memo.stops[t].n_decisions]
                    stops[j] = memo.stops[:t]
                    resumes[j] = memo.stops[t]
        if together:
            fresh = self.eval_episodes_together(todo, decisions, stops, resumes)
        else:
            fresh = [self.eval_episode(self.eval_seeds[j], episode, decisions[j]) for j in todo]
        for j, result in zip(todo, fresh):
            self._eval_memo[j] = EvalPlay(decisions[j], result, stops[j])
        self.eval_reused += n - len(todo)
        self.eval_resumed += len(resumes)
        played = [self._eval_memo[j].outcome for j in range(n)]
        outcomes = [(status == self.success, cycles, mean_disc) for status, cycles, mean_disc in played]
        return {m.name: measure(m, outcomes) for m in self.metrics}

    def evaluate_block(self, train_cycles: np.ndarray) -> dict[str, float]:
        """Every metric over a block of training episodes (protocols with ``eval_episodes = 0``):
        only episode lengths are kept of training episodes, so only ``episode_cycles`` applies."""
        return {m.name: float(train_cycles.mean()) for m in self.metrics}

    # -- the protocol ------------------------------------------------------------------------
    def execute(self, progress: Callable[[int, dict], None] | None = None) -> tuple[dict, dict]:
        cfg = self.config
        t0 = time.perf_counter()
        first = 1 if cfg.eval_episodes > 0 else 0          # the evaluation of the untrained team
        n_points = cfg.episodes // cfg.eval_every + first
        n = len(self.agents)
        eval_episode = np.zeros(n_points, dtype=np.int64)
        metrics = {m: np.full(n_points, np.nan) for m in self.metric_names}
        spent_ask = np.zeros((n_points, n), dtype=np.int64)
        spent_give = np.zeros((n_points, n), dtype=np.int64)
        train_cycles = np.zeros(cfg.episodes, dtype=np.int32)
        train_status = np.zeros(cfg.episodes, dtype="<U20")
        point = 0

        def record(episode, values):
            nonlocal point
            eval_episode[point] = episode
            for m, v in values.items():
                metrics[m][point] = v
            spent_ask[point] = self.strategy.spent_ask
            spent_give[point] = self.strategy.spent_give
            point += 1
            if progress is not None:
                progress(episode, values)

        if first:
            record(0, self.evaluate(0))
        for ep in range(cfg.episodes):
            self.train_episode(ep)
            train_cycles[ep] = self.domain.episode_cycles
            train_status[ep] = status_name(self.domain.status)
            if (ep + 1) % cfg.eval_every == 0:
                if cfg.eval_episodes > 0:
                    values = self.evaluate(ep + 1)
                else:   # Predator-Prey: the block of training episodes is the evaluation
                    values = self.evaluate_block(train_cycles[ep + 1 - cfg.eval_every: ep + 1])
                record(ep + 1, values)
        arrays = {"eval_episode": eval_episode, "spent_ask": spent_ask, "spent_give": spent_give,
                  "train_cycles": train_cycles, "train_status": train_status}
        for m, v in metrics.items():
            arrays[f"metric_{m}"] = v
        for col, values in self.strategy.events.to_columns().items():
            arrays[f"event_{col}"] = np.asarray(values)
        meta = {"config": cfg.to_dict(), "config_id": cfg.config_id, "run": self.run, "seed": self.seed,
                "n_agents": n, "metrics": list(self.metric_names),
                "elapsed_s": round(time.perf_counter() - t0, 3)}
        return meta, arrays


def run_seed(root_seed: int, config: RunConfig, run: int) -> int:
    """The seed of (configuration, run): a function of the root seed, the configuration and the run only."""
    ss = np.random.SeedSequence([root_seed, config.stable_hash(), run])
    return int(ss.generate_state(1, dtype=np.uint64)[0] >> np.uint64(1))
