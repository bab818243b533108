"""Throughput of the keeper harness (``scripted_keeper.evaluate``): cycles per second of each shipped keeper."""

from __future__ import annotations

from scripted_keeper.evaluate import evaluate_keeper


def bench_evaluate(episodes: int = 300, seed: int = 0) -> dict:
    """Cycles/s of the harness: the three shipped keepers against 3 ``scripted`` attackers."""
    out = {"episodes_per_keeper": episodes}
    total_c, total_t = 0, 0.0
    for k in ("agent2d", "line", "static"):
        r = evaluate_keeper(k, "scripted", episodes, seed)
        out[f"{k}_cycles_per_s"] = round(r["cycles_per_s"])
        total_c += r["total_cycles"]
        total_t += r["elapsed_s"]
    out["cycles"] = total_c
    out["seconds"] = round(total_t, 3)
    out["cycles_per_s"] = round(total_c / total_t)
    return out
