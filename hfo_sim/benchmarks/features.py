"""Timing of the feature code: microseconds per feature vector (``python -m hfo_sim.bench --only features``)."""

from __future__ import annotations

import time

import numpy as np

from hfo_sim.features import N_FEATURES, goal_opening_angle, hfo_features


def bench_features(n_calls: int = 20000, seed: int = 0) -> dict:
    """Timing of the feature code (for ``python -m hfo_sim.bench``): microseconds per call.

    Scenes: 3 attackers and 1 keeper at random positions of the attacking half,
    ``out`` buffer given; and ``HFOGame.observation`` (the simulator's decision-point path,
    on the game's own arrays) at a trial's start.
    """
    rng = np.random.default_rng(seed)
    scenes = [(np.column_stack([rng.uniform(0.0, 52.5, 3), rng.uniform(-34.0, 34.0, 3)]),
               np.array([[rng.uniform(40.0, 52.5), rng.uniform(-10.0, 10.0)]])) for _ in range(64)]
    out = np.empty(N_FEATURES)
    hfo_features(0, scenes[0][0], True, scenes[0][1], out)      # the kernels' first call (compilation) untimed
    goal_opening_angle(0.0, 0.0, scenes[0][1])
    t0 = time.perf_counter()
    for k in range(n_calls):
        att, opp = scenes[k & 63]
        hfo_features(k % 3, att, True, opp, out)
    t1 = time.perf_counter()
    for k in range(n_calls):
        att, opp = scenes[k & 63]
        goal_opening_angle(att[0, 0], att[0, 1], opp)
    t2 = time.perf_counter()
    from hfo_sim.game import HFOGame

    game = HFOGame(offense=3, seed=seed)
    game.reset()
    game.observation(0)
    t3 = time.perf_counter()
    for k in range(n_calls):
        game.observation(k % 3)
    t4 = time.perf_counter()
    return {"hfo_features_us": (t1 - t0) / n_calls * 1e6, "goal_opening_angle_us": (t2 - t1) / n_calls * 1e6,
            "observation_us": (t4 - t3) / n_calls * 1e6}
