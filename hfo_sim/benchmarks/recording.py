"""Cost of rerun recording: simulated HFO cycles/s with and without an EpisodeRecorder.

Workload: 3 attackers choosing uniformly random ball actions (SHOOT, PASS_NEAR,
PASS_FAR, DRIBBLE from a seeded Generator) against the default keeper, episodes
from seeds 0, 1, 2, ... until ``cycles`` cycles are simulated. The same episodes
are played under each setting (recording never changes the game):

- ``none``: no recorder (``cycle_hook`` is None);
- ``eval_skipped``: mode ``eval`` with training episodes, i.e. nothing installed;
- ``goals``: every episode buffered by the cycle hook, only the GOAL episodes sent;
- ``all``: every episode buffered and sent.

Reported: cycles per CPU second of each (``time.process_time``: this process, all
threads, so rerun's background encoder/writer thread is included and other programs
on the shared machine are not), the slow-down of each against ``none`` in %, goals /
episodes, the bytes written per recorded cycle, and the fixed cost of one file
(create, static pitch and blueprint, close; included in the times above).
Grid: Predator-Prey steps/s of random predators without recording and in mode
``goals`` (every episode buffered through the core's ``step_hook``).
"""

from __future__ import annotations

import math
import tempfile
import time
from pathlib import Path

import numpy as np

from hfo_sim.constants import Action
from hfo_sim.game import HFOGame
from hfo_sim.recording import EpisodeRecorder

_BALL = (Action.SHOOT, Action.PASS_NEAR, Action.PASS_FAR, Action.DRIBBLE)


def _play(cycles: int, recorder: EpisodeRecorder | None, phase: str, seed: int) -> tuple[float, int, int, int]:
    """Play episodes until ``cycles`` cycles, then close the recorder; return (seconds, cycles, episodes, goals)."""
    game = HFOGame(offense=3, seed=seed)
    rng = np.random.default_rng(seed)
    done_cycles = episodes = goals = 0
    t0 = time.process_time()
    while done_cycles < cycles:
        if recorder is not None:
            recorder.begin_episode(game, episode=episodes, phase=phase)
        game.reset(seed + episodes)
        while not game.done:
            dec = game.deciders()
            game.step([_BALL[int(rng.integers(4))] for _ in dec])
        if recorder is not None:
            recorder.end_episode(game, game.status)
        done_cycles += game.episode_cycles
        episodes += 1
        goals += game.status.name == "GOAL"
    if recorder is not None:
        recorder.close()
    return time.process_time() - t0, done_cycles, episodes, goals


SETTINGS = (("none", None), ("eval_skipped", "eval"), ("goals", "goals"), ("all", "all"))


def bench_recording(cycles: int = 8_000, seed: int = 0, repeats: int = 5) -> dict:
    """Cycles/s without recording and with the recorder in modes eval (skipped), goals and all.

    Each setting is played ``repeats`` times, interleaved, and the fastest is kept; the
    time includes ``close()`` (the final flush of the file).
    """
    out: dict = {"cycles_target": cycles, "repeats": repeats}
    _play(300, None, "train", seed)                     # warm-up: imports, keeper tables
    best: dict = {}
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(repeats):
            for name, mode in SETTINGS:
                path = Path(tmp) / f"{name}_{r}.rrd"
                rec = None if mode is None else EpisodeRecorder(path, mode=mode, labels={"bench": name})
                dt, n, eps, goals = _play(cycles, rec, "train", seed)
                size = path.stat().st_size if path.exists() else 0
                if name not in best or dt < best[name][0]:
                    best[name] = (dt, n, eps, goals, size, rec)
        base_dt, base_n = best["none"][0], best["none"][1]
        for name, (dt, n, eps, goals, size, rec) in best.items():
            if n != base_n:
                raise RuntimeError(f"recording changed the game: {n} cycles with {name}, {base_n} without")
            out[f"{name}_cycles_per_s"] = round(n / dt, 1)
            if name != "none":
                out[f"{name}_slowdown_pct"] = round(100.0 * (dt / base_dt - 1.0), 1)
            if rec is not None and rec.recorded:
                rec_cycles = sum(row["cycles"] for row in rec.recorded)
                out[f"{name}_recorded_episodes"] = len(rec.recorded)
                out[f"{name}_bytes_per_recorded_cycle"] = round(size / max(rec_cycles, 1), 1)
        out["cycles"] = base_n
        out["episodes"] = best["none"][2]
        out["goals"] = best["none"][3]
        # the fixed cost of one file (create, static pitch + blueprint, close), included above
        fixed = []
        game = HFOGame(offense=3, seed=seed)
        for r in range(repeats):
            t0 = time.process_time()
            rec = EpisodeRecorder(Path(tmp) / f"empty_{r}.rrd", mode="eval")
            rec.begin_episode(game, episode=0, phase="train")
            rec.end_episode(game, "OUT_OF_TIME")
            rec.close()
            fixed.append(time.process_time() - t0)
        out["file_fixed_cost_ms"] = round(1000 * min(fixed), 1)
        out["hook_us_per_cycle"] = _bench_hook(seed)
        out.update(_bench_grid(Path(tmp), repeats, seed))
    return out


def _bench_hook(seed: int, calls: int = 20_000) -> float:
    """Microseconds per call of the HFO buffering hook alone (on a live game's state)."""
    from hfo_sim.recording import HFOTrack

    game = HFOGame(offense=3, seed=seed)
    game.reset(seed)
    track = HFOTrack(game)
    hook = track.hook
    best = math.inf
    for _ in range(5):
        track.clear()
        t0 = time.perf_counter()
        for _ in range(calls):
            hook(game)
        best = min(best, time.perf_counter() - t0)
    return round(1e6 * best / calls, 3)


def _bench_grid(tmp: Path, repeats: int, seed: int, steps: int = 20_000) -> dict:
    """Predator-Prey steps/s (random predators) without recording and in mode goals (every episode buffered)."""
    from hfo_sim.grid.predator_prey import PredatorPreyCore

    def play(rec) -> tuple[float, int]:
        core = PredatorPreyCore(seed=seed, max_steps=500)
        rng = np.random.default_rng(seed)
        acts = rng.integers(core.n_actions, size=(steps, core.n_agents)).tolist()
        done = ep = 0
        t0 = time.process_time()
        while done < steps:
            if rec is not None:
                rec.begin_episode(core, episode=ep, phase="train")
            core.reset(None)
            while not core.done and done < steps:
                core.step(acts[done])
                done += 1
            if rec is not None:
                rec.end_episode(core, core.status if core.done else "OUT_OF_TIME")
            ep += 1
        if rec is not None:
            rec.close()
        return time.process_time() - t0, done

    best = {"none": math.inf, "goals": math.inf}
    for r in range(repeats):
        best["none"] = min(best["none"], play(None)[0])
        best["goals"] = min(best["goals"], play(EpisodeRecorder(tmp / f"grid_{r}.rrd", mode="goals"))[0])
    return {"grid_steps": steps, "grid_none_steps_per_s": round(steps / best["none"], 1),
            "grid_goals_steps_per_s": round(steps / best["goals"], 1),
            "grid_goals_slowdown_pct": round(100.0 * (best["goals"] / best["none"] - 1.0), 1)}


if __name__ == "__main__":
    import json

    print(json.dumps(bench_recording()))
