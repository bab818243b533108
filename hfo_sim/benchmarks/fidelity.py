"""Fidelity benchmark: this simulator's outcome statistics beside the real HFO platform's (docs/calibration.md).

``python -m hfo_sim.bench --only fidelity`` plays the two reference policies of the
platform's measurements, 3 attackers v the agent2d goalie (frames_per_trial 200,
untouched_time 100, the server's noise on), at least 5,000 trials each, and prints them
beside the real platform's figures: the status mix with 95% Wilson intervals, the total
variation distance between the two mixes, cycles per trial, cycles of the scoring trials
(mean and median), kick decisions per trial (attacker-cycles in which an attacker could
kick: HFO's decision points) and possession starts per trial (the first cycle of each
run of cycles in which one attacker can kick). ``--quick`` plays fewer trials.

The policies, as HFO's example agents play them: ``random``, in every cycle an attacker
can kick, one of SHOOT, DRIBBLE, PASS to the nearest and PASS to the farthest teammate
(with one attacker: SHOOT or DRIBBLE), uniformly; ``shoot``, always SHOOT; ``dribble``,
always DRIBBLE; ``pass``, always PASS to the nearest teammate. Otherwise MOVE.

:data:`REFERENCE` holds the real platform's figures: LARG/HFO built from source with the
rcssserver and librcsc it pins, ``bin/HFO --offense-agents=N --defense-npcs=1 --fullstate
--headless --frames-per-trial=200 --untouched-time=100``, sync mode, Python agents with the
high-level feature set. The two 3v1 rows of the random and always-SHOOT policies are the
project's calibration targets; the other settings were measured the same way to check
the simulator where it was not calibrated.
"""

from __future__ import annotations

import math
import time

import numpy as np

from hfo_sim.constants import Action, Status
from hfo_sim.stats import wilson_interval

__all__ = ["REFERENCE", "STATUSES", "play_policy", "total_variation", "bench_fidelity", "fidelity_table"]

STATUSES = ("GOAL", "CAPTURED_BY_DEFENSE", "OUT_OF_BOUNDS", "OUT_OF_TIME")
POLICIES = ("random", "shoot", "dribble", "pass")

#: Real HFO. Keys (offense, policy): trials, status rates, cycles per trial, cycles of goal trials
#: (mean, median), kick decisions per trial, possession starts per trial (None: not measured).
REFERENCE = {
    (3, "random"): dict(trials=5000, GOAL=0.097, CAPTURED_BY_DEFENSE=0.639, OUT_OF_BOUNDS=0.242, OUT_OF_TIME=0.022,
                        cycles=80.0, goal_cycles=(113.0, 108.0), decisions=12.0, possessions=6.1),
    (3, "shoot"): dict(trials=5000, GOAL=0.035, CAPTURED_BY_DEFENSE=0.896, OUT_OF_BOUNDS=0.065, OUT_OF_TIME=0.004,
                       cycles=40.0, goal_cycles=(43.0, 41.0), decisions=4.0, possessions=1.2),
    (1, "random"): dict(trials=3000, GOAL=0.046, CAPTURED_BY_DEFENSE=0.921, OUT_OF_BOUNDS=0.033, OUT_OF_TIME=0.000,
                        cycles=57.5, goal_cycles=(93.6, 93.0), decisions=8.95, possessions=None),
    (1, "shoot"): dict(trials=2000, GOAL=0.001, CAPTURED_BY_DEFENSE=0.956, OUT_OF_BOUNDS=0.043, OUT_OF_TIME=0.001,
                       cycles=47.2, goal_cycles=(80.0, 80.0), decisions=2.85, possessions=None),
    (1, "dribble"): dict(trials=2000, GOAL=0.153, CAPTURED_BY_DEFENSE=0.550, OUT_OF_BOUNDS=0.170,
                         OUT_OF_TIME=0.127, cycles=120.8, goal_cycles=(107.8, 103.0), decisions=26.29,
                         possessions=None),
    (2, "random"): dict(trials=3000, GOAL=0.067, CAPTURED_BY_DEFENSE=0.549, OUT_OF_BOUNDS=0.321, OUT_OF_TIME=0.063,
                        cycles=85.1, goal_cycles=(115.6, 110.5), decisions=16.01, possessions=None),
    (3, "dribble"): dict(trials=2000, GOAL=0.199, CAPTURED_BY_DEFENSE=0.584, OUT_OF_BOUNDS=0.194,
                         OUT_OF_TIME=0.025, cycles=100.9, goal_cycles=(98.3, 93.0), decisions=23.96,
                         possessions=None),
    (3, "pass"): dict(trials=2000, GOAL=0.002, CAPTURED_BY_DEFENSE=0.312, OUT_OF_BOUNDS=0.483, OUT_OF_TIME=0.203,
                      cycles=110.9, goal_cycles=(145.5, 145.0), decisions=24.37, possessions=None),
    (4, "random"): dict(trials=2000, GOAL=0.115, CAPTURED_BY_DEFENSE=0.634, OUT_OF_BOUNDS=0.222, OUT_OF_TIME=0.029,
                        cycles=81.5, goal_cycles=(117.2, 112.0), decisions=12.03, possessions=None),
}
TARGET_ROWS = ((3, "random"), (3, "shoot"))


def _policy(name: str, offense: int, rng: np.random.Generator):
    if name == "random":
        choices = np.array([Action.SHOOT, Action.DRIBBLE, Action.PASS_NEAR, Action.PASS_FAR] if offense > 1
                           else [Action.SHOOT, Action.DRIBBLE])
        return lambda n: [int(a) for a in rng.choice(choices, size=n)]
    if name == "shoot":
        return lambda n: [int(Action.SHOOT)] * n
    if name == "dribble":
        return lambda n: [int(Action.DRIBBLE)] * n
    if name == "pass":
        return lambda n: [int(Action.PASS_NEAR if offense > 1 else Action.DRIBBLE)] * n
    raise ValueError(f"policy must be one of {POLICIES}, got {name!r}")


def play_policy(policy: str, trials: int, offense: int = 3, seed: int = 0) -> dict:
    """Play ``trials`` consecutive trials of a policy (one game, so the players' state carries over as in HFO).

    Returns counts per status, cycles per trial, the cycles of every goal trial, kick
    decisions and possession starts per trial, and the wall time.
    """
    from hfo_sim.game import HFOGame

    g = HFOGame(offense=offense, seed=seed)
    act = _policy(policy, offense, np.random.default_rng(seed + 1))
    counts = dict.fromkeys(STATUSES, 0)
    cycles = 0
    goal_cycles = []
    decisions = 0
    possessions = 0
    t0 = time.perf_counter()
    for _ in range(trials):
        g.reset()
        last = {}                                # attacker -> cycle of its last decision
        while not g.done:
            dec = g.deciders()
            c = g.episode_cycles
            decisions += len(dec)
            possessions += sum(1 for i in dec if last.get(i) != c - 1)
            for i in dec:
                last[i] = c
            g.step(act(len(dec)))
        counts[g.status.name] += 1
        cycles += g.episode_cycles
        if g.status is Status.GOAL:
            goal_cycles.append(g.episode_cycles)
    return {"counts": counts, "cycles": cycles / trials, "goal_cycles": goal_cycles,
            "decisions": decisions / trials, "possessions": possessions / trials, "trials": trials,
            "seconds": time.perf_counter() - t0}


def total_variation(p: dict, q: dict) -> float:
    """Half the L1 distance between two status mixes (rates keyed by status name)."""
    return 0.5 * sum(abs(p[s] - q[s]) for s in STATUSES)


def _rates(res: dict) -> dict:
    return {s: res["counts"][s] / res["trials"] for s in STATUSES}


def _cell(rate, n=None, k=None):
    if n is None:
        return f"{rate:.3f}"
    lo, hi = wilson_interval(k, n)
    return f"{rate:.3f} [{lo:.3f}, {hi:.3f}]"


def fidelity_table(results: dict) -> str:
    """Markdown: for each (offense, policy) of ``results``, the real platform's row and ours, with TV distance."""
    head = ("| setting | platform | trials | GOAL | CAPTURED | OUT_OF_BOUNDS | OUT_OF_TIME | TV distance | "
            "cycles/trial | cycles to goal (mean / median) | kick decisions/trial | possession starts/trial |")
    lines = [head, "|" + "---|" * 12]
    for key, res in results.items():
        ref = REFERENCE[key]
        rates = _rates(res)
        tv = total_variation(rates, ref)
        setting = f"{key[0]}v1 {key[1]}"
        refg = ref["goal_cycles"]
        lines.append(f"| {setting} | HFO | {ref['trials']:,} | " + " | ".join(_cell(ref[s]) for s in STATUSES)
                     + f" | | {ref['cycles']:.1f} | {refg[0]:.0f} / {refg[1]:.0f} | {ref['decisions']:.1f} | "
                     + (f"{ref['possessions']:.1f}" if ref["possessions"] is not None else "") + " |")
        g = res["goal_cycles"]
        gc = f"{np.mean(g):.0f} / {np.median(g):.0f}" if g else "n/a"
        lines.append(f"| {setting} | hfo_sim | {res['trials']:,} | "
                     + " | ".join(_cell(rates[s], res["trials"], res["counts"][s]) for s in STATUSES)
                     + f" | {tv:.3f} | {res['cycles']:.1f} | {gc} | {res['decisions']:.1f} | "
                       f"{res['possessions']:.1f} |")
    return "\n".join(lines)


def bench_fidelity(trials: int = 5000, seed: int = 0, settings: str = "targets") -> dict:
    """Play the reference policies (``settings``: "targets", the two 3v1 rows, or "all" of REFERENCE).

    Returns per-row numbers (``tv_<offense>v1_<policy>`` etc.) and the Markdown table (``markdown``).
    """
    keys = TARGET_ROWS if settings == "targets" else tuple(REFERENCE)
    results = {}
    out = {}
    t0 = time.perf_counter()
    for key in keys:
        res = play_policy(key[1], trials, offense=key[0], seed=seed)
        results[key] = res
        name = f"{key[0]}v1_{key[1]}"
        rates = _rates(res)
        ref = REFERENCE[key]
        out[f"tv_{name}"] = total_variation(rates, ref)
        out[f"cycles_ratio_{name}"] = res["cycles"] / ref["cycles"]
        out[f"goal_cycles_ratio_{name}"] = (np.mean(res["goal_cycles"]) / ref["goal_cycles"][0]
                                            if res["goal_cycles"] else math.nan)
        out[f"decisions_ratio_{name}"] = res["decisions"] / ref["decisions"]
        for s in STATUSES:
            out[f"{s.lower()}_{name}"] = rates[s]
    out["trials"] = trials
    out["seconds"] = round(time.perf_counter() - t0, 1)
    out["markdown"] = fidelity_table(results)
    return out
