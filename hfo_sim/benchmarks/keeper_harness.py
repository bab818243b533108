"""Throughput of the keeper harness (``scripted_keeper.evaluate``): cycles per second of each shipped keeper."""

from __future__ import annotations

from scripted_keeper.evaluate import evaluate_keeper


def bench_evaluate(episodes: int = 300, seed: int = 0) -> dict:
    """Cycles/s of the harness: the three shipped keepers against 3 ``scripted`` attackers.

    Each keeper first plays 2 untimed episodes, so that numba's first-use compilation of the
    kernels its path calls is not counted.
    """
    out = {"episodes_per_keeper": episodes}
    total_c, total_t = 0, 0.0
    for k in ("agent2d", "line", "static"):
        evaluate_keeper(k, "scripted", 2, seed)            # warm-up: compile outside the timing
        r = evaluate_keeper(k, "scripted", episodes, seed)
        out[f"{k}_cycles_per_s"] = round(r["cycles_per_s"])
        total_c += r["total_cycles"]
        total_t += r["elapsed_s"]
    out["cycles"] = total_c
    out["seconds"] = round(total_t, 3)
    out["cycles_per_s"] = round(total_c / total_t)
    return out
