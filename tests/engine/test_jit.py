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


# --- stack_array: working arrays in the kernel's stack frame --------------------------------------
from numba import njit                                       # noqa: E402

from hfo_sim.engine.jit import kernel, stack_array           # noqa: E402
from hfo_sim.engine.state import MAX_SLOTS, Batch            # noqa: E402

_ROWS, _COLS, _N = 7, 3, 5


@kernel
def _fill_and_sum(x):
    """Fills a (7, 3) float and a (5,) int stack array, hands them to another kernel, sums them."""
    a = stack_array((_ROWS, _COLS), np.float64)
    b = stack_array(_N, np.int64)
    for i in range(_ROWS):
        for j in range(_COLS):
            a[i, j] = i * x + j
    for i in range(_N):
        b[i] = 10 * i
    return _total(a, b[1:]) + a.shape[0] * 1000 + a.shape[1] * 100 + b.shape[0] * 10


@kernel
def _total(a, b):
    s = 0.0
    for i in range(a.shape[0]):
        for j in range(a.shape[1]):
            s += a[i, j]
    for i in range(b.shape[0]):
        s += b[i]
    return s


@njit(_nrt=False)
def _many_calls(n):
    s = 0.0
    for k in range(n):
        s += _fill_and_sum(float(k % 3))
    return s


def _expected(x):
    return (sum(i * x + j for i in range(_ROWS) for j in range(_COLS)) + sum(10 * i for i in range(1, _N))
            + _ROWS * 1000 + _COLS * 100 + _N * 10)


def test_a_stack_array_has_its_shape_and_holds_what_is_written():
    # hand computed: 3 * (0+1+...+6) * x + 7 * (0+1+2) = 63 x + 21; ints 10+20+30+40 = 100; shapes 7000+300+50
    assert _fill_and_sum(2.0) == 63 * 2 + 21 + 100 + 7350 == _expected(2.0)
    assert _fill_and_sum(0.5) == _expected(0.5)


def test_a_stack_array_in_a_loop_reuses_its_space():
    # a million calls would overflow the stack (8 MB) by far if each took 208 bytes more
    n = 1_000_000
    assert _many_calls(n) == sum(_expected(float(k)) * len(range(k, n, 3)) for k in range(3))


def test_a_batch_has_no_more_slots_than_the_kernels_working_arrays():
    assert MAX_SLOTS == 21                                  # HFO: 10 attackers and 11 defenders at most
    Batch(1, 10, 11)
    for n_off, n_def in ((11, 1), (3, 12), (-1, 1)):
        try:
            Batch(1, n_off, n_def)
        except ValueError as e:
            assert "attackers" in str(e) and f"got {n_off} and {n_def}" in str(e)
        else:
            raise AssertionError(f"Batch(1, {n_off}, {n_def}) was allowed")
