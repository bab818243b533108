"""Throughput of the HFO environments: decisions and cycles per second of the Gymnasium and the PettingZoo env."""

from __future__ import annotations

import time

import numpy as np

from hfo_sim.constants import Action
from hfo_sim.envs.gym_env import HFOEnv
from hfo_sim.envs.parallel_env import HFOParallelEnv

MOVE = int(Action.MOVE)


def bench_gym(n_steps: int = 2000, offense: int = 3, seed: int = 0) -> dict:
    """Throughput of HFOEnv with random ball actions (for ``python -m hfo_sim.bench``).

    Returns env steps (decisions) per second, simulated cycles per second and
    episodes run, over ``n_steps`` steps of ``offense`` attackers (scripted teammates).
    """
    env = HFOEnv(offense=offense)
    rng = np.random.default_rng(seed)
    env.reset(seed=seed)
    cycles = 0
    episodes = 0
    t0 = time.perf_counter()
    for _ in range(n_steps):
        _, _, term, trunc, info = env.step(int(rng.integers(4)))
        cycles += info["cycles"]
        if term or trunc:
            episodes += 1
            cycles += env.reset()[1]["cycles"]
    dt = time.perf_counter() - t0
    return {"gym_steps_per_s": n_steps / dt, "gym_cycles_per_s": cycles / dt, "gym_episodes": episodes}


def bench_parallel(n_steps: int = 2000, offense: int = 3, seed: int = 0) -> dict:
    """Throughput of the PettingZoo env with masked random actions (for ``python -m hfo_sim.bench``)."""
    env = HFOParallelEnv(offense=offense)
    rng = np.random.default_rng(seed)
    obs, infos = env.reset(seed=seed)
    cycles = 0
    t0 = time.perf_counter()
    for _ in range(n_steps):
        actions = {a: (int(rng.integers(4)) if obs[a]["action_mask"][0] else MOVE) for a in env.agents}
        obs, _, _, _, infos = env.step(actions)
        cycles += infos["offense_0"]["cycles"]
        if not env.agents:
            obs, infos = env.reset()
            cycles += infos["offense_0"]["cycles"]
    dt = time.perf_counter() - t0
    return {"parallel_steps_per_s": n_steps / dt, "parallel_cycles_per_s": cycles / dt}


def bench_vector(num_envs: int = 64, n_steps: int = 300, offense: int = 3, seed: int = 0) -> dict:
    """Fields-together against field-by-field: HFOVectorEnv beside Gymnasium's SyncVectorEnv of HFOEnv.

    Both play the same ``num_envs`` fields (seeds ``seed + i``) with the same random ball
    actions for ``n_steps`` vector steps and give the same episodes (tests/test_vector_env.py);
    the numbers are decisions (field steps) and simulated cycles per second of each.
    """
    import gymnasium

    import hfo_sim  # noqa: F401  (registers hfo_sim/HFO-v0)

    out = {"vector_num_envs": num_envs}
    for mode, name in (("vector_entry_point", "vector"), ("sync", "sync")):
        env = gymnasium.make_vec("hfo_sim/HFO-v0", num_envs=num_envs, vectorization_mode=mode, offense=offense)
        rng = np.random.default_rng(seed)
        _, info = env.reset(seed=seed)
        cycles = int(np.sum(info["cycles"]))
        t0 = time.perf_counter()
        for _ in range(n_steps):
            _, _, _, _, info = env.step(rng.integers(0, 4, size=num_envs))
            cycles += int(np.sum(info["cycles"]))
        dt = time.perf_counter() - t0
        env.close()
        out[f"{name}_steps_per_s"] = num_envs * n_steps / dt
        out[f"{name}_cycles_per_s"] = cycles / dt
    out["vector_speedup"] = out["vector_steps_per_s"] / out["sync_steps_per_s"]
    out.update(_bench_parallel_vector(num_envs, n_steps, offense, seed))
    return out


def _bench_parallel_vector(num_envs: int, n_steps: int, offense: int, seed: int) -> dict:
    """The batched PettingZoo-style env beside a loop over as many HFOParallelEnv, masked random actions."""
    from hfo_sim.envs.parallel_vector_env import HFOParallelVectorEnv

    out = {}
    batched = HFOParallelVectorEnv(num_envs=num_envs, offense=offense)
    rng = np.random.default_rng(seed)
    obs, infos = batched.reset(seed=seed)
    cycles = 0
    t0 = time.perf_counter()
    for _ in range(n_steps):
        acts = {a: np.where(obs[a]["action_mask"][:, 0] == 1, rng.integers(0, 4, size=num_envs), MOVE)
                for a in batched.agents}
        obs, _, _, _, infos = batched.step(acts)
        cycles += int(infos["offense_0"]["cycles"].sum())
    out["parallel_vector_cycles_per_s"] = cycles / (time.perf_counter() - t0)
    envs = [HFOParallelEnv(offense=offense) for _ in range(num_envs)]
    rng = np.random.default_rng(seed)
    obs = [env.reset(seed=seed + i)[0] for i, env in enumerate(envs)]
    cycles = 0
    t0 = time.perf_counter()
    for _ in range(n_steps):
        for i, env in enumerate(envs):
            if not env.agents:                   # as the batched env's next-step autoreset
                obs[i], infos = env.reset()
                cycles += infos["offense_0"]["cycles"]
                continue
            acts = {a: (int(rng.integers(4)) if obs[i][a]["action_mask"][0] else MOVE) for a in env.agents}
            obs[i], _, _, _, infos = env.step(acts)
            cycles += infos["offense_0"]["cycles"]
    out["parallel_loop_cycles_per_s"] = cycles / (time.perf_counter() - t0)
    return out
