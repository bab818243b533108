"""Timing of the grid domains (Predator-Prey, Spread): core speed and one protocol run each.

Measured (wall-clock seconds via ``time.perf_counter`` on the calling process, one core):

* ``*_core_steps_per_s``: core steps per second (Predator-Prey on a 10 x 10 torus) under
  uniformly random actions, one
  ``observation(i)`` per agent per step included (the learners read them every step);
  ``*_core_bare_steps_per_s`` the same without observations.
* ``spread_run_s``: one run of the paper's Spread protocol (docs/protocols.md): 50,000
  training episodes of two independent SARSA(lambda) learners (tabular, alpha 0.1,
  gamma 0.9, lambda 0.9, epsilon 0.1), and every 100 training episodes 100 greedy
  evaluation episodes (ARS).  Target: < 10 s.  ``spread_run_full_s`` is the time of
  ``spread_episodes`` scaled to 50,000 (``spread_extrapolated`` when fewer were run).
* ``pp_run_s``: one Predator-Prey run of the protocol (5 x 5 torus): 10,000 training
  episodes of four independent Q(lambda) learners (tile coding, 8 tilings of width 0.5);
  the protocol's evaluation is the training episodes themselves.  Target: < 60 s.
  ``pp_episodes`` < 10,000 times the first episodes and extrapolates linearly (an
  over-estimate: episodes shorten as the predators learn); ``pp_extrapolated`` says whether
  that happened.  ``pp10_*``: the same on a 10 x 10 torus, where nothing is captured.
* ``sweep_*_core_hours``: the paper's whole sweep on this machine, extrapolated from the
  single runs without advising: Spread 1,000 runs x 12 configurations, Predator-Prey
  100 x 12 (core-hours; divide by the cores used).

The runs are the project's runner (``hfo_sim.experiment.runner.Run``) with Multi-IQL,
so they time exactly what ``python -m hfo_sim.train --method multi-iql`` does.
"""

from __future__ import annotations

import time

import numpy as np

from ..grid.predator_prey import PredatorPreyCore
from ..grid.spread import SpreadCore

SPREAD_RUNS, PP_RUNS, CONFIGS = 1000, 100, 12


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


def _protocol_run(domain: str, episodes: int, eval_every: int, eval_episodes: int, seed: int, **options):
    """One Multi-IQL run of the project's runner (no advising); returns (seconds, meta, arrays)."""
    from ..experiment.config import protocol_config
    from ..experiment.runner import Run

    cfg = protocol_config(domain, method="multi-iql", episodes=episodes, eval_every=eval_every,
                          eval_episodes=eval_episodes, domain_options=options)
    run = Run(cfg, 0, seed)
    t0 = time.perf_counter()
    meta, arrays = run.execute()
    return time.perf_counter() - t0, meta, arrays


def spread_run(episodes: int = 50_000, eval_every: int = 100, eval_episodes: int = 100, seed: int = 0) -> dict:
    """The Spread protocol with two SARSA(lambda) learners (the runner, Multi-IQL); timing and the ARS curve."""
    dt, _, arrays = _protocol_run("spread", episodes, eval_every, eval_episodes, seed)
    ars = arrays["metric_ars"]
    train_steps = int(arrays["train_cycles"].sum())
    return {"spread_run_s": dt, "spread_train_steps": train_steps,
            "spread_ars_first": float(ars[0]) if len(ars) else float("nan"),
            "spread_ars_last": float(ars[-1]) if len(ars) else float("nan"),
            "spread_auc": float(np.trapezoid(ars)) if len(ars) > 1 else float("nan")}


def pp_run(episodes: int = 10_000, seed: int = 0, size: int = 5) -> dict:
    """Predator-Prey training with four Q(lambda) learners (the runner, Multi-IQL) on a ``size`` torus;
    timing and steps to capture."""
    dt, _, arrays = _protocol_run("predator-prey", episodes, min(100, episodes), 0, seed, size=size)
    lengths = arrays["train_cycles"]
    return {"pp_episodes": episodes, "pp_time_s": dt, "pp_steps": int(lengths.sum()),
            "pp_tg_first_block": float(lengths[:100].mean()), "pp_tg_last_block": float(lengths[-100:].mean()),
            "pp_steps_per_s_with_learners": float(lengths.sum()) / dt}


def bench_grid(core_steps: int = 200_000, spread_episodes: int = 50_000, pp_episodes: int = 10_000,
               pp10_episodes: int = 20, seed: int = 0) -> dict:
    """All grid timings (see the module docstring); about five minutes on one core with the defaults.

    Predator-Prey: the protocol's 5 x 5 torus, ``pp_episodes`` timed (extrapolated to 10,000
    when fewer); the 10 x 10 torus, where untrained predators never capture and every episode runs
    the full 2,500 steps, ``pp10_episodes`` timed and extrapolated.
    """
    out: dict = {}
    out["pp_core_steps_per_s"] = core_steps_per_s(PredatorPreyCore(size=10), core_steps, seed)
    out["pp_core_bare_steps_per_s"] = core_steps_per_s(PredatorPreyCore(size=10), core_steps, seed, observe=False)
    out["spread_core_steps_per_s"] = core_steps_per_s(SpreadCore(), core_steps, seed)
    out["spread_core_bare_steps_per_s"] = core_steps_per_s(SpreadCore(), core_steps, seed, observe=False)

    sp = spread_run(spread_episodes, seed=seed)
    scale = 50_000 / spread_episodes
    out.update(sp)
    out["spread_episodes"] = spread_episodes
    out["spread_extrapolated"] = spread_episodes < 50_000
    out["spread_run_full_s"] = sp["spread_run_s"] * scale
    out["spread_target_s"] = 10.0

    pr = pp_run(pp_episodes, seed=seed, size=5)
    out.update(pr)
    out["pp_extrapolated"] = pp_episodes < 10_000
    out["pp_run_s"] = pr["pp_time_s"] * 10_000 / pp_episodes
    out["pp_target_s"] = 60.0
    p10 = pp_run(pp10_episodes, seed=seed, size=10)
    out["pp10_episodes"] = pp10_episodes
    out["pp10_steps_per_s_with_learners"] = p10["pp_steps_per_s_with_learners"]
    out["pp10_run_s_extrapolated"] = p10["pp_time_s"] * 10_000 / pp10_episodes

    out["sweep_spread_core_hours"] = out["spread_run_full_s"] * SPREAD_RUNS * CONFIGS / 3600
    out["sweep_pp_core_hours"] = out["pp_run_s"] * PP_RUNS * CONFIGS / 3600
    return out


if __name__ == "__main__":
    import json

    print(json.dumps(bench_grid(), indent=1))
