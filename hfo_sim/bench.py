"""``python -m hfo_sim.bench``: every timing target of the project, measured on this machine.

Sections (``--only NAME`` runs one; ``--quick`` shortens each for a smoke check):

- ``sim``: simulated HFO cycles/s, 3 attackers (random ball policy) v the keeper, and bare
  pymunk stepping of the same bodies with the same sub-steps (target >= 20,000 cycles/s);
- ``features``, ``gym``, ``parallel``: µs per feature vector, decisions/s of the Gymnasium and
  PettingZoo environments;
- ``keepers``, ``keeper_harness``: µs per act of the default keeper; cycles/s of each shipped keeper
  against the scripted attackers;
- ``learners``: µs per agent decision (encode + act + update) (target < 20 µs for HFO);
- ``advising``: µs per training decision of each strategy (3 tabular learners);
- ``grid``: core steps/s and one protocol run of Spread (target < 10 s) and Predator-Prey (< 60 s),
  with the whole paper sweep extrapolated;
- ``recording``: cycles/s with and without rerun recording;
- ``report``: time to load a sweep's run files and write the report;
- ``train``: one HFO run of the paper protocol with PSAF, shortened, extrapolated to 10,000 episodes.

Prints one JSON object per section; ``--json FILE`` also writes them all to FILE.
"""

from __future__ import annotations

import argparse
import json
import sys
import time


def bench_train(episodes: int = 200, seed: int = 0) -> dict:
    """Time the HFO paper protocol with PSAF for ``episodes`` training episodes (evaluation every 20 with
    100 episodes, as the paper) and extrapolate linearly to the full 10,000."""
    import math

    from .experiment.config import PROTOCOLS, RunConfig
    from .experiment.runner import Run

    proto = PROTOCOLS["hfo"]
    cfg = RunConfig(domain="hfo", method="psaf", budget=math.inf, episodes=episodes, eval_every=20,
                    eval_episodes=100, learner="sarsa", v_a=proto["v_a"], v_b=proto["v_b"],
                    explore="reference", ask_after_first_episode=True, ask_once_per_state=True)
    run = Run(cfg, 0, seed)
    t0 = time.perf_counter()
    meta, arrays = run.execute()
    dt = time.perf_counter() - t0
    cycles = int(arrays["train_cycles"].sum())
    return {"episodes": episodes, "seconds": round(dt, 2),
            "train_cycles": cycles,
            "extrapolated_10000_episodes_s": round(dt * 10_000 / episodes, 1),
            "final_gp": float(arrays["metric_gp"][-1])}


SECTIONS = {
    "sim": ("hfo_sim.benchmarks.sim", "bench_sim", {"cycles": 5_000}),
    "features": ("hfo_sim.features", "benchmark", {}),
    "gym": ("hfo_sim.envs.gym_env", "benchmark", {}),
    "parallel": ("hfo_sim.envs.parallel_env", "benchmark", {}),
    "keepers": ("scripted_keeper.agent2d", "benchmark_act", {}),
    "keeper_harness": ("scripted_keeper.evaluate", "bench_evaluate", {"episodes": 30}),
    "learners": ("hfo_sim.benchmarks.learners", "bench_learners", {}),
    "advising": ("advising", "bench", {}),
    "grid": ("hfo_sim.benchmarks.grid", "bench_grid", {"core_steps": 20_000, "spread_episodes": 2_000,
                                                         "pp_episodes": 200, "pp10_episodes": 2}),
    "recording": ("hfo_sim.benchmarks.recording", "bench_recording", {"cycles": 2000, "repeats": 1}),
    "report": ("hfo_sim.report", "bench_report", {"n_runs": 4, "n_points": 100}),
    "train": (__name__, "bench_train", {"episodes": 40}),
}


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m hfo_sim.bench", description=__doc__.split("\n")[0])
    p.add_argument("--only", choices=sorted(SECTIONS), action="append", help="run only this section (repeatable)")
    p.add_argument("--quick", action="store_true", help="shorter runs, for a smoke check of the benchmark itself")
    p.add_argument("--json", default=None, help="also write the results to this file")
    args = p.parse_args(argv)
    import importlib

    out = {}
    for name in args.only or list(SECTIONS):
        module, func, quick_kw = SECTIONS[name]
        fn = getattr(importlib.import_module(module), func)
        t0 = time.perf_counter()
        res = fn(**(quick_kw if args.quick else {}))
        res["bench_wall_s"] = round(time.perf_counter() - t0, 2)
        out[name] = res
        print(json.dumps({name: res}), flush=True)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(out, f, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
