"""The engine's kernels without numba's reference counting (hfo_sim.engine.jit) keep every array balanced.

A :func:`hfo_sim.engine.jit.kernel` must neither create arrays nor return them; if one
did, arrays made inside a cycle would leak (nothing frees them) or be freed while still
in use. numba's allocation statistics show either: over whole trials of every ball
action, every allocation and every array record (MemInfo) made is freed again.
"""

import numpy as np
from numba.core.runtime import _nrt_python, rtsys

from hfo_sim.game import HFOGame


def test_trials_free_every_array_they_make():
    _nrt_python.memsys_enable_stats()
    games = [HFOGame(offense=n, seed=3) for n in (1, 3)]
    rng = np.random.default_rng(4)
    for g in games:                                  # compiles (or loads) the kernels
        g.reset()
    before = rtsys.get_allocation_stats()
    for g in games:
        for _ in range(15):
            g.reset()
            while not g.done:
                g.step([int(a) for a in rng.integers(0, 4, size=len(g.deciders()))])
    after = rtsys.get_allocation_stats()
    made = after.alloc - before.alloc
    assert made > 0                                  # the trials did allocate (the statistics are on)
    assert after.free - before.free == made
    assert after.mi_alloc - before.mi_alloc == after.mi_free - before.mi_free
