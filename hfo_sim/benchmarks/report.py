"""Timing of the report: loading a sweep's run files, its statistics, and the whole ``make_report``."""

from __future__ import annotations

import math
import tempfile
import time
from pathlib import Path

import numpy as np

from hfo_sim.experiment import results
from hfo_sim.experiment.config import METHODS, RunConfig
from hfo_sim.report import VISIT_COLUMNS, group_runs, make_report, pairwise_tests, summarise


def bench_report(n_runs: int = 10, n_points: int = 500, n_events: int = 1000, seed: int = 0) -> dict:
    """Time :func:`make_report` on a synthetic HFO sweep (3 budgets x 4 methods, ``n_runs`` runs of
    ``n_points`` evaluation points, ``n_events`` sharing events per sharing run) in a temporary folder.
    Returns seconds for loading + statistics, the whole report, and the figure count."""
    rng = np.random.default_rng(seed)
    episodes = np.arange(1, n_points + 1) * 20
    with tempfile.TemporaryDirectory(prefix="hfo_sim_bench_report_") as tmp:
        root = Path(tmp)
        for budget in (math.inf, 150, 50):
            for method in METHODS:
                cfg = RunConfig(domain="hfo", method=method, budget=budget)
                k = 0 if method == "multi-iql" else n_events
                for r in range(n_runs):
                    give = np.sort(rng.integers(0, 150, (n_points, 3)), axis=0)
                    arrays = {"eval_episode": episodes, "spent_give": give, "spent_ask": give,
                              "metric_gp": np.clip(np.linspace(5, 40, n_points) + rng.normal(0, 5, n_points), 0, 100),
                              "metric_tg": np.where(rng.random(n_points) < 0.1, np.nan,
                                                    120 + rng.normal(0, 10, n_points))}
                    for col in ("episode", "step", "partaker", "sharer", "state_id", "action") + VISIT_COLUMNS:
                        arrays[f"event_{col}"] = rng.integers(0, 1000, k)
                    meta = dict(config=cfg.to_dict(), config_id=cfg.config_id, run=r, seed=r, n_agents=3,
                                metrics=["gp", "tg"], elapsed_s=0.0)
                    results.write_run(results.run_path(root, cfg.config_id, r), meta, arrays)
        results.write_manifest(root, {"configs": []})
        t0 = time.perf_counter()
        configs = group_runs(results.load_all(root))
        [summarise(c) for c in configs]
        pairwise_tests(configs)
        t1 = time.perf_counter()
        out = make_report(root)
        t2 = time.perf_counter()
        n_png = len(list(out.glob("*.png")))
    return {"runs": n_runs * 12, "eval_points": n_points, "load_and_statistics_s": t1 - t0,
            "make_report_s": t2 - t1, "figures": n_png}
