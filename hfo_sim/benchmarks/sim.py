"""Simulator benchmark and calibration table (``python -m hfo_sim.bench --only sim``; docs/calibration.md).

:func:`bench_sim` measures simulated HFO cycles per second (3 attackers with a
uniformly random ball policy v the default keeper, no recording, one core) and,
in the same run, the cycles per second of bare pymunk stepping of the same
bodies with the same sub-step sequence. :func:`calibration_table` plays seeded
trials for two offense policies and returns the outcome rates as Markdown.
"""

from __future__ import annotations

import math
import time

import numpy as np

from hfo_sim.constants import Action, Status
from hfo_sim.game import HFOGame
from hfo_sim.physics import Field

__all__ = ["bench_sim", "calibration_table", "play_trials", "wilson_interval"]


def _random_policy(rng):
    def act(game, deciders):
        return [int(a) for a in rng.integers(0, 4, size=len(deciders))]
    return act


def _shoot_policy(game, deciders):
    return [Action.SHOOT] * len(deciders)


#: "dribble-shoot" reference policy: SHOOT within this distance (m) of the goal centre, else DRIBBLE.
DRIBBLE_SHOOT_RANGE = 14.0


def _dribble_shoot_policy(game, deciders):
    return [Action.SHOOT if math.hypot(52.5 - game.px[i], game.py[i]) < DRIBBLE_SHOOT_RANGE else Action.DRIBBLE
            for i in deciders]


POLICIES = ("random", "shoot", "dribble-shoot")


def play_trials(trials: int, policy: str = "random", seed: int = 0, offense: int = 3) -> dict:
    """Play ``trials`` seeded trials (default keeper) with a policy from POLICIES: 'random' (uniform ball
    actions), 'shoot' (always SHOOT) or 'dribble-shoot' (DRIBBLE until within 14 m of the goal centre, then SHOOT).

    Returns counts per Status name, total cycles and wall seconds.
    """
    if policy not in POLICIES:
        raise ValueError(f"policy must be one of {POLICIES}, got {policy!r}")
    g = HFOGame(offense=offense, seed=seed)
    if policy == "random":
        act = _random_policy(np.random.default_rng(seed + 1))
    elif policy == "shoot":
        act = _shoot_policy
    else:
        act = _dribble_shoot_policy
    counts = {s.name: 0 for s in Status if s is not Status.IN_GAME}
    cycles = 0
    t0 = time.perf_counter()
    for _ in range(trials):
        g.reset()
        while not g.done:
            d = g.deciders()
            g.step(act(g, d))
        counts[g.status.name] += 1
        cycles += g.episode_cycles
    return {"counts": counts, "cycles": cycles, "seconds": time.perf_counter() - t0}


def bench_sim(cycles: int = 50_000, seed: int = 0) -> dict:
    """Cycles/s of the full simulator (random ball policy v default keeper) and of bare pymunk stepping."""
    if isinstance(cycles, bool) or not isinstance(cycles, int) or cycles < 1:
        raise ValueError(f"cycles must be a positive int, got {cycles!r}")
    # pass 1 (untimed): the sub-step sequence of this seeded run
    subs: list[int] = []
    g = HFOGame(offense=3, seed=seed)
    g.cycle_hook = lambda game: subs.append(game.last_substeps)
    rng = np.random.default_rng(seed + 1)
    while len(subs) < cycles:
        g.reset()
        while not g.done:
            g.step([int(a) for a in rng.integers(0, 4, size=len(g.deciders()))])
    # pass 2 (timed): the same run without a hook
    g = HFOGame(offense=3, seed=seed)
    rng = np.random.default_rng(seed + 1)
    done_cycles = 0
    trials = 0
    t0 = time.perf_counter()
    while done_cycles < cycles:
        g.reset()
        while not g.done:
            g.step([int(a) for a in rng.integers(0, 4, size=len(g.deciders()))])
        done_cycles += g.episode_cycles
        trials += 1
    sim_s = time.perf_counter() - t0
    # bare pymunk: the same bodies (ball, 3 attackers, keeper), the same sub-steps per cycle
    f = Field(4)
    f.ball.position = (5.0, 0.0)
    f.ball.velocity = (1.0, 0.2)
    for j, b in enumerate(f.bodies):
        b.position = (10.0 + 8.0 * j, -10.0 + 5.0 * j)
        b.velocity = (0.5, 0.1)
    space = f.space
    seq = subs[:done_cycles]
    t0 = time.perf_counter()
    for n in seq:
        if n == 1:
            space.step(1.0)
        else:
            dt = 1.0 / n
            for _ in range(n):
                space.step(dt)
    bare_s = time.perf_counter() - t0
    return {
        "cycles": done_cycles,
        "trials": trials,
        "sim_cycles_per_s": round(done_cycles / sim_s, 1),
        "us_per_cycle": round(1e6 * sim_s / done_cycles, 2),
        "mean_substeps": round(float(np.mean(seq)), 3),
        "max_substeps": int(max(seq)),
        "bare_pymunk_cycles_per_s": round(len(seq) / bare_s, 1),
        "target_cycles_per_s": 20_000,
    }


def wilson_interval(k: int, n: int, z: float = 1.959964) -> tuple[float, float]:
    """95% Wilson score interval of a binomial proportion k/n."""
    if n <= 0:
        raise ValueError(f"n must be positive, got {n}")
    p = k / n
    den = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / den
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den
    return max(0.0, centre - half), min(1.0, centre + half)


def calibration_table(trials: int = 1000, seed: int = 0) -> str:
    """Markdown table: outcome rates (95% Wilson intervals), mean cycles per trial and cycles/s, 3 attackers
    v the default keeper, for (a) a uniformly random ball policy, (b) always SHOOT and, as a reference
    for what a learner can reach, (c) DRIBBLE until 14 m from goal, then SHOOT."""
    if isinstance(trials, bool) or not isinstance(trials, int) or trials < 1:
        raise ValueError(f"trials must be a positive int, got {trials!r}")
    names = [s.name for s in Status if s is not Status.IN_GAME]
    lines = ["| policy | " + " | ".join(names) + " | mean cycles/trial | cycles/s |",
             "|---|" + "---|" * (len(names) + 2)]
    for label, policy in (("(a) random ball action", "random"), ("(b) always SHOOT", "shoot"),
                          ("(c) DRIBBLE, SHOOT within 14 m", "dribble-shoot")):
        r = play_trials(trials, policy, seed)
        cells = []
        for nm in names:
            k = r["counts"][nm]
            lo, hi = wilson_interval(k, trials)
            cells.append(f"{k / trials:.3f} [{lo:.3f}, {hi:.3f}]")
        lines.append(f"| {label} | " + " | ".join(cells)
                     + f" | {r['cycles'] / trials:.1f} | {r['cycles'] / r['seconds']:.0f} |")
    return "\n".join(lines) + f"\n\n{trials} trials per policy, seed {seed}.\n"
