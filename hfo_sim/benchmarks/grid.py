"""Timing of the grid domains (Predator-Prey, Spread): core speed and one protocol run each.

Measured (wall-clock seconds via ``time.perf_counter`` on the calling process, one core):

* ``*_core_steps_per_s``: core steps per second under uniformly random actions, one
  ``observation(i)`` per agent per step included (the learners read them every step);
  ``*_core_bare_steps_per_s`` the same without observations.
* ``spread_run_s``: one run of the paper's Spread protocol (SPEC section 7): 50,000
  training episodes of two independent SARSA(lambda) learners (tabular, alpha 0.1,
  gamma 0.9, lambda 0.9, epsilon 0.1), and every 100 training episodes 100 greedy
  evaluation episodes (ARS).  Target: < 10 s.
* ``pp_run_s``: one Predator-Prey run: 10,000 training episodes of four independent
  Q(lambda) learners (tile coding, 8 tilings of width 0.5); the protocol's evaluation is
  the training episodes themselves.  Target: < 60 s.  ``pp_episodes`` < 10,000 times the
  first episodes and extrapolates linearly (an over-estimate: episodes shorten as the
  predators learn); ``pp_extrapolated`` says whether that happened.
* ``sweep_*_core_hours``: the paper's whole sweep on this machine, extrapolated from the
  single runs without advising: Spread 1,000 runs x 12 configurations, Predator-Prey
  100 x 12 (core-hours; divide by the cores used).

The learner loop here is a minimal independent-learners (Multi-IQL) loop, written for
the benchmark only (the project's runner is ``hfo_sim.experiment.runner``).
"""

from __future__ import annotations

import time

import numpy as np

from ..grid.predator_prey import REPRESENTATION as PP_REPRESENTATION
from ..grid.predator_prey import PredatorPreyCore
from ..grid.spread import REPRESENTATION as SPREAD_REPRESENTATION
from ..grid.spread import SpreadCore

SPREAD_RUNS, PP_RUNS, CONFIGS = 1000, 100, 12
GAMMA = 0.9


def core_steps_per_s(core, n_steps: int, seed: int = 0, observe: bool = True) -> float:
    """Steps per second of ``core`` under uniformly random actions (actions drawn before timing)."""
    rng = np.random.default_rng(seed)
    actions = rng.integers(0, core.n_actions, size=(n_steps, core.n_agents)).tolist()
    core.reset(seed)
    agents = range(core.n_agents)
    obs = core.observation
    step = core.step
    t0 = time.perf_counter()
    for a in actions:
        if core.done:
            core.reset()
        if observe:
            for i in agents:
                obs(i)
        step(a)
    return n_steps / (time.perf_counter() - t0)


def _team(learner_cls, n_agents: int, n_actions: int, rep, seed: int):
    rngs = [np.random.default_rng(s) for s in np.random.SeedSequence(seed).spawn(n_agents)]
    return [learner_cls(n_actions, rep, alpha=0.1, gamma=GAMMA, lam=0.9, epsilon=0.1, rng=r) for r in rngs]


def train_episode(core, rep, agents) -> int:
    """One training episode of independent learners; returns its steps."""
    n = len(agents)
    idx = range(n)
    obs, encode = core.observation, rep.encode
    for ag in agents:
        ag.begin_episode()
    core.reset()
    s = [encode(obs(i)) for i in idx]
    a = [agents[i].act(s[i]) for i in idx]
    while True:
        r, done, _ = core.step(a)
        if done:
            for i in idx:
                agents[i].update_terminal(s[i], a[i], r)
            return core.episode_cycles
        s2 = [encode(obs(i)) for i in idx]
        a2 = [agents[i].act(s2[i]) for i in idx]
        for i in idx:
            agents[i].update(s[i], a[i], r, s2[i], a2[i])
        s, a = s2, a2


def eval_episode(core, rep, agents, seed: int) -> float:
    """One greedy episode from ``seed``; returns the mean over steps of gamma**t r_t."""
    idx = range(len(agents))
    obs, encode = core.observation, rep.encode
    core.reset(seed)
    disc, g, steps = 0.0, 1.0, 0
    while not core.done:
        r, _, _ = core.step([agents[i].act(encode(obs(i)), explore=False) for i in idx])
        disc += g * r
        g *= GAMMA
        steps += 1
    return disc / steps


def spread_run(episodes: int = 50_000, eval_every: int = 100, eval_episodes: int = 100, seed: int = 0) -> dict:
    """The Spread protocol with two SARSA(lambda) learners; returns timing and the ARS curve."""
    from learners import SarsaLambda, make_representation

    rep = make_representation(SPREAD_REPRESENTATION)
    agents = _team(SarsaLambda, 2, 5, rep, seed)
    train, evaluation = SpreadCore(seed=seed), SpreadCore(seed=seed + 1)
    eval_seeds = np.random.SeedSequence(seed + 2).generate_state(eval_episodes).tolist()
    ars = []
    train_steps = eval_steps = 0
    t0 = time.perf_counter()
    for ep in range(1, episodes + 1):
        train_steps += train_episode(train, rep, agents)
        if ep % eval_every == 0:
            total = 0.0
            for s in eval_seeds:
                total += eval_episode(evaluation, rep, agents, s)
                eval_steps += evaluation.episode_cycles
            ars.append(total / eval_episodes)
    dt = time.perf_counter() - t0
    return {"spread_run_s": dt, "spread_train_steps": train_steps, "spread_eval_steps": eval_steps,
            "spread_ars_first": ars[0] if ars else float("nan"), "spread_ars_last": ars[-1] if ars else float("nan"),
            "spread_auc": float(np.trapezoid(ars)) if len(ars) > 1 else float("nan")}


def pp_run(episodes: int = 10_000, seed: int = 0) -> dict:
    """Predator-Prey training with four Q(lambda) learners; returns timing and steps to capture."""
    from learners import QLambda, make_representation

    rep = make_representation(PP_REPRESENTATION, n_dims=PredatorPreyCore.obs_dim)
    agents = _team(QLambda, 4, 5, rep, seed)
    core = PredatorPreyCore(seed=seed)
    lengths = []
    t0 = time.perf_counter()
    for _ in range(episodes):
        lengths.append(train_episode(core, rep, agents))
    dt = time.perf_counter() - t0
    blocks = [float(np.mean(lengths[i:i + 100])) for i in range(0, len(lengths), 100)]
    return {"pp_episodes": episodes, "pp_time_s": dt, "pp_steps": int(sum(lengths)),
            "pp_tg_first_block": blocks[0], "pp_tg_last_block": blocks[-1],
            "pp_steps_per_s_with_learners": sum(lengths) / dt}


def bench_grid(core_steps: int = 200_000, spread_episodes: int = 50_000, pp_episodes: int = 20,
               seed: int = 0) -> dict:
    """All grid timings (see the module docstring); about a minute on one core with the defaults.

    ``pp_episodes`` defaults to 20: untrained predators almost never capture on the
    10 x 10 torus, so early episodes run the full 2,500 steps and a full 10,000-episode
    run would take hours; the 20 are timed and extrapolated.
    """
    out: dict = {}
    out["pp_core_steps_per_s"] = core_steps_per_s(PredatorPreyCore(), core_steps, seed)
    out["pp_core_bare_steps_per_s"] = core_steps_per_s(PredatorPreyCore(), core_steps, seed, observe=False)
    out["spread_core_steps_per_s"] = core_steps_per_s(SpreadCore(), core_steps, seed)
    out["spread_core_bare_steps_per_s"] = core_steps_per_s(SpreadCore(), core_steps, seed, observe=False)

    sp = spread_run(spread_episodes, seed=seed)
    scale = 50_000 / spread_episodes
    out.update(sp)
    out["spread_run_full_s"] = sp["spread_run_s"] * scale
    out["spread_target_s"] = 10.0
    out["spread_steps_per_s_with_learners"] = (sp["spread_train_steps"] + sp["spread_eval_steps"]) / sp["spread_run_s"]

    pr = pp_run(pp_episodes, seed=seed)
    out.update(pr)
    out["pp_extrapolated"] = pp_episodes < 10_000
    out["pp_run_s"] = pr["pp_time_s"] * 10_000 / pp_episodes
    out["pp_target_s"] = 60.0

    out["sweep_spread_core_hours"] = out["spread_run_full_s"] * SPREAD_RUNS * CONFIGS / 3600
    out["sweep_pp_core_hours"] = out["pp_run_s"] * PP_RUNS * CONFIGS / 3600
    return out


if __name__ == "__main__":
    import json

    print(json.dumps(bench_grid(), indent=1))
