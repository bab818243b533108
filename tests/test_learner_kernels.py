"""learners.kernels against the numpy code they replace: equal bit for bit on random inputs."""

import numpy as np
import pytest

from learners import TileCoding
from learners import kernels


@pytest.mark.parametrize("n_dims, n_tilings, width, memory", [(8, 8, 0.5, 2 ** 16), (3, 6, 0.3, 1000),
                                                                (1, 4, 2.0, 64), (5, 16, 0.1, 2 ** 20)])
def test_tile_ids_equal_the_numpy_formula(n_dims, n_tilings, width, memory):
    rng = np.random.default_rng(n_dims * 100 + n_tilings)
    tc = TileCoding(n_dims, n_tilings=n_tilings, tile_width=width, memory_size=memory)
    obs = rng.uniform(-1.0, 1.0, size=(2000, n_dims))
    obs[:50] = rng.choice([-1.0, 1.0, 0.0], size=(50, n_dims))        # the range's ends and the centre
    for x in obs:
        s = tc.encode(x)
        assert s.tiles == tc.tile_ids_reference(x)
        assert all(0 <= t < memory for t in s.tiles) and s.key == s.tiles


def test_q_sum_adds_the_rows_as_numpy_does():
    rng = np.random.default_rng(1)
    w = rng.normal(size=(500, 5)) * 10.0 ** rng.integers(-8, 8, size=(500, 1))
    out = np.empty(5)
    for _ in range(2000):
        tiles = tuple(int(t) for t in rng.integers(0, 500 if rng.random() < 0.8 else 3, size=8))  # with collisions
        kernels.q_sum(w, tiles, out)
        assert out.tolist() == w.take(tiles, axis=0).sum(axis=0).tolist()


def test_trace_step_equals_add_at_decay_and_threshold():
    rng = np.random.default_rng(2)
    n_actions = 5
    for _ in range(500):
        n = int(rng.integers(0, 200))
        tiles = tuple(int(t) for t in rng.integers(0, 8, size=int(rng.integers(1, 9))))
        a = int(rng.integers(0, n_actions))
        cap = n + len(tiles) + int(rng.integers(0, 5))
        idx = np.zeros(cap, dtype=np.intp)
        idx[:n] = rng.integers(0, 40, size=n)
        coef = np.zeros(cap)
        coef[:n] = np.sort(rng.uniform(0.0, 1.0, size=n) ** 4)
        step, decay, thr = float(rng.normal()), float(rng.choice([0.0, 0.81, 0.5])), 1e-4
        t0 = int(rng.integers(0, n + 1))
        w_ref = rng.normal(size=40)
        w, i_ref, c_ref = w_ref.copy(), idx.copy(), coef.copy()
        end = n + len(tiles)
        i_ref[n:end] = np.array(tiles) * n_actions + a
        c_ref[n:end] = 1.0
        np.add.at(w_ref, i_ref[t0:end], step * c_ref[t0:end])
        dead = kernels.trace_step(w, idx, coef, t0, n, tiles, a, n_actions, step, decay, thr)
        assert w.tolist() == w_ref.tolist() and idx.tolist() == i_ref.tolist()
        if decay == 0.0:
            assert dead == 0
            continue
        c_ref[t0:end] *= decay
        assert coef.tolist() == c_ref.tolist()
        assert dead == int(np.searchsorted(c_ref[t0:end], thr))
