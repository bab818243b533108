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


@pytest.mark.parametrize("linear", [True, False, "signed zeros"])
@pytest.mark.parametrize("algorithm", ["q", "sarsa"])
def test_fused_linear_act_and_update_equal_the_python_lines(algorithm, linear):
    """``act`` and ``update`` of a linear learner run :func:`kernels.greedy` and :func:`kernels.td_update`,
    ``act_and_update`` :func:`kernels.act_update`; with ``_fused = False`` they run the Python formulas.
    Same actions, weights (or table), traces and counters, and the same random stream after."""
    from learners import QLambda, SarsaLambda, Tabular

    cls = QLambda if algorithm == "q" else SarsaLambda
    if linear:
        rep = TileCoding(4, n_tilings=8, tile_width=0.5, memory_size=512)      # small: tiles collide
    else:
        rep = Tabular(scale=2)
    fused, plain, both = (cls(5, rep, epsilon=0.2, rng=np.random.default_rng(7)) for _ in range(3))
    plain._fused = False
    agents = (fused, plain, both)
    if linear == "signed zeros":           # Q(s, 1) = -0.0 ties with Q(s, 0) = 0.0: act_update's Python way
        for ag in agents:
            ag.weights[:, 1] = -0.0

    def same():
        if linear:
            assert fused.weights.tobytes() == plain.weights.tobytes() == both.weights.tobytes()
            live = [ag._tcoef[ag._t0:ag._t1].tobytes() for ag in agents]
            assert live[0] == live[1] == live[2]
            idx = [ag._tidx[ag._t0:ag._t1].tolist() for ag in agents]
            assert idx[0] == idx[1] == idx[2]
        else:
            assert fused.table == plain.table == both.table and fused._traces == plain._traces == both._traces

    walk = np.random.default_rng(3)
    for episode in range(60):
        for ag in agents:
            ag.begin_episode()
        x = walk.uniform(-1, 1, 4)
        s = rep.encode(x)
        a = [ag.act(s) for ag in agents]
        assert a[0] == a[1] == a[2]
        for _ in range(int(walk.integers(1, 40))):
            x = np.clip(x + walk.choice([-0.5, 0.0, 0.5], size=4), -1, 1)
            s2 = rep.encode(x)
            explore = walk.random() < 0.8
            r, k = float(walk.choice([0.0, 0.0, 1.0, -0.5])), int(walk.choice([1, 1, 3]))
            a2 = [ag.act(s2, explore=explore) for ag in (fused, plain)]
            for ag, b, b2 in zip((fused, plain), a, a2):
                ag.update(s, b, r, s2, b2, k)
            if explore:
                a2.append(both.act_and_update(s, a[2], r, s2, k))
            else:
                a2.append(both.act(s2, explore=False))
                both.update(s, a[2], r, s2, a2[2], k)
            assert a2[0] == a2[1] == a2[2]
            same()
            s, a = s2, a2
        for ag, b in zip(agents, a):
            ag.update_terminal(s, b, 1.0)
        same()
    assert fused._m == plain._m == both._m
    assert fused.rng.random() == plain.rng.random() == both.rng.random()
