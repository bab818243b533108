"""Spread core and PettingZoo wrapper (docs/grid.md; module hfo_sim.grid.spread)."""

from __future__ import annotations

import numpy as np
import pytest
from pettingzoo.test import parallel_api_test, parallel_seed_test

from hfo_sim.grid import DOWN, LEFT, RIGHT, STAY, UP
from hfo_sim.grid import spread as sp
from hfo_sim.domains import representation_spec
from hfo_sim.grid.spread import DEFAULT_LANDMARKS, SpreadCore

REPRESENTATION = representation_spec("spread")


def test_defaults():
    core = SpreadCore()
    assert (core.size, core.max_steps, core.n_agents, core.n_actions, core.obs_dim) == (6, 20, 2, 5, 6)
    assert core.landmarks == DEFAULT_LANDMARKS == ((1, 1), (4, 4))


@pytest.mark.parametrize("agents,expected", [
    ([(0, 0), (5, 5)], -1.0),        # none covered
    ([(1, 1), (5, 5)], 0.0),         # one covered
    ([(5, 0), (4, 4)], 0.0),         # the other one covered
    ([(1, 1), (1, 1)], 0.0),         # both agents on the same landmark: one covered
])
def test_reward_for_zero_and_one_covered(agents, expected):
    core = SpreadCore(seed=0)
    core.set_positions(agents)
    reward, done, cycles = core.step([STAY, STAY])
    assert (reward, done, cycles) == (expected, False, 1)
    assert core.status == "IN_GAME"


def test_both_covered_rewards_one_and_ends_early():
    core = SpreadCore(seed=0)
    core.set_positions([(1, 0), (4, 5)])
    assert core.step([UP, STAY]) == (0.0, False, 1)       # (1,1) covered, (4,5) not
    assert core.step([STAY, DOWN]) == (1.0, True, 1)      # (4,4) now covered too
    assert core.status == "COVERED" and core.episode_cycles == 2 and core.deciders() == []
    with pytest.raises(RuntimeError, match="reset"):
        core.step([STAY, STAY])


def test_swapped_cover_counts_too():
    core = SpreadCore(seed=0)
    core.set_positions([(4, 3), (2, 1)])
    assert core.step([UP, LEFT]) == (1.0, True, 1)


def test_twenty_step_limit():
    core = SpreadCore(seed=0)
    core.set_positions([(0, 0), (5, 5)])
    total = 0.0
    for t in range(1, 21):
        reward, done, _ = core.step([STAY, STAY])
        total += reward
        assert done == (t == 20)
    assert total == -20.0 and core.status == "OUT_OF_TIME" and core.episode_cycles == 20


def test_cover_on_the_last_step_is_covered():
    core = SpreadCore(max_steps=1, seed=0)
    core.set_positions([(1, 2), (4, 4)])
    assert core.step([DOWN, STAY]) == (1.0, True, 1)
    assert core.status == "COVERED"


def test_walls_and_overlap():
    core = SpreadCore(seed=0)
    core.set_positions([(0, 0), (5, 5)])
    core.step([LEFT, UP])
    assert core.positions() == [(0, 0), (5, 5)]
    core.step([DOWN, RIGHT])
    assert core.positions() == [(0, 0), (5, 5)]
    core.step([RIGHT, DOWN])
    assert core.positions() == [(1, 0), (5, 4)]
    core.set_positions([(2, 2), (2, 3)])
    core.step([UP, STAY])
    assert core.positions() == [(2, 3), (2, 3)]           # agents may share a cell


def test_observation_hand_computed_and_read_only():
    core = SpreadCore()
    core.set_positions([(0, 0), (3, 2)])
    o0, o1 = core.observation(0), core.observation(1)
    assert o0.dtype == np.float64 and o0.shape == (6,)
    np.testing.assert_allclose(o0, np.array([3, 2, 1, 1, 4, 4]) / 6)
    np.testing.assert_allclose(o1, np.array([-3, -2, -2, -1, 1, 2]) / 6)
    with pytest.raises(ValueError):
        o0[0] = 0.5
    core.step([RIGHT, STAY])
    np.testing.assert_allclose(o0, np.array([3, 2, 1, 1, 4, 4]) / 6)   # a kept row does not change
    np.testing.assert_allclose(core.observation(0), np.array([2, 2, 0, 1, 3, 4]) / 6)


def random_walk_states(episodes, seed):
    """Distinct tabular keys (round(obs * 6)) seen at decision points; observation range."""
    core = SpreadCore(seed=seed)
    rng = np.random.default_rng(seed + 1)
    keys = set()
    lo, hi = 1.0, -1.0
    actions = rng.integers(0, 5, size=(episodes * 20, 2)).tolist()
    k = 0
    for _ in range(episodes):
        core.reset()
        while not core.done:
            for i in core.deciders():
                o = core.observation(i)
                lo, hi = min(lo, o.min()), max(hi, o.max())
                keys.add(tuple(np.rint(o * REPRESENTATION["scale"]).astype(int).tolist()))
            core.step(actions[k])
            k += 1
    return keys, lo, hi


def test_random_walk_reaches_1294_states_close_to_the_papers_1230():
    keys, lo, hi = random_walk_states(episodes=6000, seed=3)
    # (own cell, other's cell) = 36 * 36 = 1296, minus the 2 terminal "both covered" pairs
    assert len(keys) == 1294
    assert abs(len(keys) - 1230) / 1230 < 0.06
    assert -1.0 <= lo and hi <= 1.0
    assert lo == -5 / 6 and hi == 5 / 6
    terminal = {(3, 3, 0, 0, 3, 3), (-3, -3, -3, -3, 0, 0)}   # on (1,1) with the other on (4,4), and vice versa
    assert not keys & terminal


def test_tabular_representation_key_is_the_integer_offsets():
    import learners.representation as lr

    rep = lr.make_representation(REPRESENTATION)
    core = SpreadCore()
    core.set_positions([(0, 0), (3, 2)])
    s = rep.encode(core.observation(1))
    assert s.key == (-3, -2, -2, -1, 1, 2)


def test_random_starts_never_begin_covered_and_are_uniform():
    core = SpreadCore(seed=8)
    counts = np.zeros(36, dtype=int)
    for _ in range(7200):
        core.reset()
        (x0, y0), (x1, y1) = core.positions()
        assert {(x0, y0), (x1, y1)} != {(1, 1), (4, 4)}
        counts[x0 + 6 * y0] += 1
        assert core.episode_cycles == 0 and not core.done
    assert counts.min() > 120 and counts.max() < 280        # mean 200 per cell


def episode_log(core, seed, episodes=30):
    rng = np.random.default_rng(77)
    core.reset(seed)
    log = []
    for _ in range(episodes):
        while not core.done:
            log.append((tuple(core.positions()), core.step(rng.integers(0, 5, size=2).tolist())))
        log.append(core.status)
        core.reset()
    return log


def test_same_seed_same_episodes():
    a = episode_log(SpreadCore(), 5)
    assert a == episode_log(SpreadCore(seed=1234), 5)
    assert a != episode_log(SpreadCore(), 6)
    c = SpreadCore(seed=5)
    c.reset()
    d = SpreadCore(rng=np.random.default_rng(5))
    d.reset()
    assert c.positions() == d.positions()


def test_custom_landmarks_and_bad_input():
    core = SpreadCore(landmarks=((0, 0), (5, 0)))
    core.set_positions([(0, 1), (5, 1)])
    assert core.step([DOWN, DOWN]) == (1.0, True, 1)
    with pytest.raises(ValueError, match="distinct"):
        SpreadCore(landmarks=((2, 2), (2, 2)))
    with pytest.raises(ValueError, match="outside the grid"):
        SpreadCore(landmarks=((2, 2), (6, 2)))
    with pytest.raises(ValueError, match="exactly two"):
        SpreadCore(landmarks=((2, 2),))
    with pytest.raises(ValueError, match="size"):
        SpreadCore(size=1)
    with pytest.raises(ValueError, match="max_steps"):
        SpreadCore(max_steps=0)
    core = SpreadCore(seed=0)
    core.reset()
    with pytest.raises(ValueError, match=r"\[0, 5\)"):
        core.step([0, 7])
    with pytest.raises(ValueError, match="one action per agent"):
        core.step([0])
    with pytest.raises(TypeError, match="ints"):
        core.step([0.5, 1])
    assert core.episode_cycles == 0
    with pytest.raises(ValueError, match="agent index"):
        core.observation(2)
    with pytest.raises(TypeError, match="pair of ints"):
        core.set_positions([(1, 1), "ab"])


def test_pettingzoo_parallel_api_and_seed():
    env = sp.parallel_env()
    parallel_api_test(env, num_cycles=500)
    parallel_seed_test(sp.parallel_env, num_cycles=200)
    assert env.possible_agents == ["agent_0", "agent_1"]
    assert env.observation_space("agent_1") is env.observation_space("agent_1")
    assert env.action_space("agent_1") is env.action_space("agent_1")


def test_pettingzoo_statuses_rewards_and_observation_copies():
    env = sp.parallel_env()
    seen = set()
    rng = np.random.default_rng(0)                # seeded random actions: the test is deterministic
    for seed in range(2000):                      # random walkers cover both landmarks rarely
        if seen == {"COVERED", "OUT_OF_TIME"}:
            break
        obs, _ = env.reset(seed=seed)
        first = obs["agent_0"]
        while env.agents:
            obs, rew, term, trunc, infos = env.step({a: int(rng.integers(5)) for a in env.agents})
            assert rew["agent_0"] == rew["agent_1"] in (-1.0, 0.0, 1.0)
        first[0] = 0.0                          # wrapper hands out copies, not core rows
        status = infos["agent_0"]["status"]
        seen.add(status)
        if status == "COVERED":
            assert all(term.values()) and not any(trunc.values()) and rew["agent_0"] == 1.0
        else:
            assert status == "OUT_OF_TIME" and all(trunc.values()) and not any(term.values())
    assert seen == {"COVERED", "OUT_OF_TIME"}


def test_benchmark_learner_loop_runs_the_protocol_shape():
    """The benchmark's protocol run (the runner with Multi-IQL, hfo_sim.benchmarks.grid) on a short protocol."""
    from hfo_sim.benchmarks.grid import spread_run

    out = spread_run(episodes=300, eval_every=100, eval_episodes=10, seed=1)
    assert 300 <= out["spread_train_steps"] <= 300 * 20
    assert -1.0 <= out["spread_ars_first"] <= 1.0 and -1.0 <= out["spread_ars_last"] <= 1.0
    assert out == {**spread_run(episodes=300, eval_every=100, eval_episodes=10, seed=1),
                   "spread_run_s": out["spread_run_s"]}          # same seed, same learning


def test_step_hook_sees_the_start_and_every_step():
    core = SpreadCore(seed=1)
    seen = []
    core.step_hook = lambda c, actions, reward: seen.append((c.cells(), actions, reward, c.episode_cycles))
    core.set_positions([(0, 0), (5, 5)])
    core.step([4, 2])
    core.step([1, 3])
    n = core.size
    assert seen == [((0, 5 * n + 5), None, 0.0, 0), ((1, 4 * n + 5), [4, 2], -1.0, 1),
                    ((n + 1, 4 * n + 4), [1, 3], 1.0, 2)]
    assert core.status == "COVERED" and core.done


def test_a_reseeded_core_draws_its_seeds_stream_whatever_the_kept_prefix():
    """``reset(seed)`` keeps each seed's first uniforms (UniformStream.PREFIX); the stream a core
    consumes is still ``default_rng(seed).random()``'s, across the prefix's end and the blocks after it."""
    core = SpreadCore()
    n = core.PREFIX + core.BLOCK + 10
    for seed in (5, 7, 5, 5):                       # 5 again: from the kept prefix
        core._reseed(seed)
        got = [core._uniform() for _ in range(n)]
        assert got == np.random.default_rng(seed).random(n).tolist()
    core._reseed(7)
    assert [core._uniform() for _ in range(3)] == np.random.default_rng(7).random(3).tolist()
