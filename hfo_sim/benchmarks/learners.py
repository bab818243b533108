"""Timing of the learners: microseconds per agent decision (encode + act + update).

Three workloads, each on synthetic observations drawn from a seeded Generator:

* ``hfo``: OneDTiles (6 features) + SARSA(lambda), HFO reference exploration, episodes of
  10 decisions (k = 3 cycles apart), observations uniform in [-1, 1] with "Able to Kick" = +1.
  Target: < 20 us per decision.
* ``predator_prey``: TileCoding (8 dims, 8 tilings, 2**16 tiles) + Q(lambda), 5 actions,
  episodes of 50 steps of a random walk in [-1, 1]**8.
* ``spread``: Tabular(scale=6) + SARSA(lambda), 5 actions, episodes of 20 steps on
  relative coordinates k/6.
"""

from __future__ import annotations

import time

import numpy as np

from learners import HFO_REFERENCE_EXPLORE, HFO_REFERENCE_TIE_ORDER, OneDTiles, QLambda, SarsaLambda, Tabular, TileCoding


def _run(agent, rep, observations: np.ndarray, episode_len: int, k: int, rewards: np.ndarray) -> float:
    """Play the observation stream as episodes; return seconds spent."""
    n = observations.shape[0]
    obs = list(observations)  # row views, made before timing
    t0 = time.perf_counter()
    i = 0
    while i + episode_len <= n:
        agent.begin_episode()
        s = rep.encode(obs[i])
        a = agent.act(s)
        for j in range(1, episode_len):
            s2 = rep.encode(obs[i + j])
            a2 = agent.act(s2)
            agent.update(s, a, 0.0, s2, a2, k)
            s, a = s2, a2
        agent.update_terminal(s, a, float(rewards[i]), k)
        i += episode_len
    return time.perf_counter() - t0


def bench_learners(n_decisions: int = 60_000, seed: int = 0) -> dict:
    """Measured microseconds per decision for the three workloads, plus table sizes."""
    rng = np.random.default_rng(seed)
    out: dict = {}

    obs = rng.uniform(-1.0, 1.0, size=(n_decisions, 6))
    obs[:, 0] = 1.0
    rewards = rng.choice([-1.0, 0.0, 1.0], size=n_decisions)
    rep = OneDTiles()
    agent = SarsaLambda(4, rep, explore_probs=HFO_REFERENCE_EXPLORE, tie_order=HFO_REFERENCE_TIE_ORDER,
                        rng=np.random.default_rng(seed + 1))
    dt = _run(agent, rep, obs, 10, 3, rewards)
    out["hfo_onedtiles_sarsa_us_per_decision"] = dt / n_decisions * 1e6
    out["hfo_table_states"] = len(agent.table)

    n_pp = max(n_decisions // 4, 1000)
    steps = rng.choice([-0.1, 0.0, 0.1], size=(n_pp, 8))
    walk = np.clip(np.cumsum(steps, axis=0) % 2.0 - 1.0, -1.0, 1.0)
    rep = TileCoding(8, n_tilings=8, tile_width=0.5, memory_size=2 ** 16)
    agent = QLambda(5, rep, rng=np.random.default_rng(seed + 2))
    dt = _run(agent, rep, walk, 50, 1, rng.choice([0.0, 1.0], size=n_pp))
    out["predator_prey_tilecoding_qlambda_us_per_decision"] = dt / n_pp * 1e6

    rel = rng.integers(-5, 6, size=(n_decisions, 6)) / 6.0
    rep = Tabular(scale=6)
    agent = SarsaLambda(5, rep, rng=np.random.default_rng(seed + 3))
    dt = _run(agent, rep, rel, 20, 1, rng.choice([-1.0, 0.0, 1.0], size=n_decisions))
    out["spread_tabular_sarsa_us_per_decision"] = dt / n_decisions * 1e6
    out["spread_table_states"] = len(agent.table)
    return out


if __name__ == "__main__":
    for name, value in bench_learners().items():
        print(f"{name}: {value:.3f}" if isinstance(value, float) else f"{name}: {value}")
