"""Simulator speed (``python -m hfo_sim.bench --only sim``; docs/calibration.md).

:func:`bench_sim` measures, on one core, simulated HFO cycles per second of
:class:`hfo_sim.game.HFOGame` (3 attackers with the uniformly random ball policy v the
agent2d goalie, noise on) and, in the same run, of the server alone (the same fields
stepped with no agent deciding: the engine's physics floor). numba's first-call compile
(or cache load) happens before the timed loop.
"""

from __future__ import annotations

import time

import numpy as np

from hfo_sim.checks import check_int

__all__ = ["bench_sim"]


def bench_sim(cycles: int = 50_000, seed: int = 0) -> dict:
    """Cycles/s of the full simulator and of the bare server cycle; ``cycles`` simulated cycles each."""
    from hfo_sim.engine import server
    from hfo_sim.engine.rng import seed_stream
    from hfo_sim.engine.state import Batch
    from hfo_sim.engine.trial import reset_field
    from hfo_sim.game import HFOGame

    check_int("cycles", cycles, 1, type_error=ValueError)
    g = HFOGame(offense=3, seed=seed)
    rng = np.random.default_rng(seed + 1)
    g.reset()                                     # compiles (or loads) every kernel
    done_cycles = 0
    trials = 0
    t0 = time.perf_counter()
    while done_cycles < cycles:
        g.reset()
        while not g.done:
            g.step([int(a) for a in rng.integers(0, 4, size=len(g.deciders()))])
        done_cycles += g.episode_cycles
        trials += 1
    dt = time.perf_counter() - t0
    # the server alone: a field reset and stepped with no commands (ball and players coast)
    b = Batch(1, 3, 1)
    f = b.field(0)
    seed_stream(b.game[0]["rng"], seed)
    reset_field(f)
    server.server_cycle(f)
    t1 = time.perf_counter()
    for i in range(cycles):
        if b.game[0]["status"] != 0 or i % 200 == 0:
            reset_field(f)
        server.server_cycle(f)
    bare = time.perf_counter() - t1
    return {"cycles": done_cycles, "trials": trials, "sim_cycles_per_s": round(done_cycles / dt, 1),
            "us_per_cycle": round(dt / done_cycles * 1e6, 2),
            "server_cycles_per_s": round(cycles / bare, 1)}
