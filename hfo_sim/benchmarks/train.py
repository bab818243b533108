"""Timing of one HFO run of the paper's protocol with PSAF: the whole run by default, or its first episodes
extrapolated to the full 10,000 (an upper bound: the later evaluation points reuse more of their episodes,
:meth:`hfo_sim.experiment.runner.Run.evaluate`)."""

from __future__ import annotations

import time

from hfo_sim.experiment.config import protocol_config
from hfo_sim.experiment.runner import Run


def bench_train(episodes: int = 10_000, seed: int = 0) -> dict:
    """Time the HFO paper protocol with PSAF for ``episodes`` training episodes (evaluation every 20 with
    100 episodes, as the paper) and extrapolate linearly to the full 10,000 (exact for 10,000)."""
    run = Run(protocol_config("hfo", method="psaf", episodes=episodes), 0, seed)
    t0 = time.perf_counter()
    meta, arrays = run.execute()
    dt = time.perf_counter() - t0
    cycles = int(arrays["train_cycles"].sum())
    n_eval = len(arrays["eval_episode"]) * len(run.eval_seeds)
    return {"episodes": episodes, "seconds": round(dt, 2),
            "train_cycles": cycles,
            "eval_reused_share": run.eval_reused / n_eval, "eval_resumed_share": run.eval_resumed / n_eval,
            "extrapolated_10000_episodes_s": round(dt * 10_000 / episodes, 1),
            "final_gp": float(arrays["metric_gp"][-1])}
