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

from hfo_sim.domains import HFO_REFERENCE_EXPLORE, HFO_REFERENCE_TIE_ORDER
from learners import OneDTiles, QLambda, SarsaLambda, Tabular, TileCoding


def _run(agent, rep, observations: np.ndarray, episode_len: int, k: int, rewards: np.ndarray) -> tuple[float, float]:
    """Play the observation stream as episodes; return (wall seconds, process CPU seconds)."""
    n = observations.shape[0]
    obs = list(observations)  # row views, made before timing
    t0, c0 = time.perf_counter(), time.process_time()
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
    return time.perf_counter() - t0, time.process_time() - c0


def bench_learners(n_decisions: int = 30_000, repeats: int = 3, seed: int = 0) -> dict:
    """Measured microseconds per decision for the three workloads (best of ``repeats`` runs,
    each with a fresh agent, as timeit does -- other load on the machine only adds time):
    ``*_us_per_decision`` wall clock, ``*_cpu_us_per_decision`` this process's CPU time."""
    rng = np.random.default_rng(seed)
    out: dict = {}

    def best(make, rep, observations, episode_len, k, rewards):
        wall, cpu, agent = [], [], None
        for r in range(repeats):
            agent = make(r)
            w, c = _run(agent, rep, observations, episode_len, k, rewards)
            wall.append(w)
            cpu.append(c)
        n = observations.shape[0]
        return (min(wall) / n * 1e6, min(cpu) / n * 1e6), agent

    obs = rng.uniform(-1.0, 1.0, size=(n_decisions, 6))
    obs[:, 0] = 1.0
    rewards = rng.choice([-1.0, 0.0, 1.0], size=n_decisions)
    rep = OneDTiles()
    us, agent = best(lambda r: SarsaLambda(4, rep, explore_probs=HFO_REFERENCE_EXPLORE,
                                           tie_order=HFO_REFERENCE_TIE_ORDER, rng=np.random.default_rng(seed + r)),
                     rep, obs, 10, 3, rewards)
    out["hfo_onedtiles_sarsa_us_per_decision"], out["hfo_onedtiles_sarsa_cpu_us_per_decision"] = us
    out["hfo_table_states"] = len(agent.table)

    n_pp = max(n_decisions // 3, 1000)
    steps = rng.choice([-0.1, 0.0, 0.1], size=(n_pp, 8))
    walk = np.clip(np.cumsum(steps, axis=0) % 2.0 - 1.0, -1.0, 1.0)
    rep = TileCoding(8, n_tilings=8, tile_width=0.5, memory_size=2 ** 16)
    us, _ = best(lambda r: QLambda(5, rep, rng=np.random.default_rng(seed + r)),
                 rep, walk, 50, 1, rng.choice([0.0, 1.0], size=n_pp))
    out["predator_prey_tilecoding_qlambda_us_per_decision"], out["predator_prey_tilecoding_qlambda_cpu_us_per_decision"] = us

    rel = rng.integers(-5, 6, size=(n_decisions, 6)) / 6.0
    rep = Tabular(scale=6)
    us, agent = best(lambda r: SarsaLambda(5, rep, rng=np.random.default_rng(seed + r)),
                     rep, rel, 20, 1, rng.choice([-1.0, 0.0, 1.0], size=n_decisions))
    out["spread_tabular_sarsa_us_per_decision"], out["spread_tabular_sarsa_cpu_us_per_decision"] = us
    out["spread_table_states"] = len(agent.table)
    return out


if __name__ == "__main__":
    for name, value in bench_learners().items():
        print(f"{name}: {value:.3f}" if isinstance(value, float) else f"{name}: {value}")
