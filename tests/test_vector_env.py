"""The fields-together engine path: HFOGame.many / step_games and the Gymnasium vector env HFOVectorEnv."""

import gymnasium
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode, SyncVectorEnv
from gymnasium.wrappers.vector import RecordEpisodeStatistics

import hfo_sim  # noqa: F401  (registers hfo_sim/HFO-v0)
from hfo_sim.envs.vector_env import HFOVectorEnv
from hfo_sim.game import HFOGame, step_games


def _play_alone(seed, trials, offense=3, actions_seed=5):
    """(status, cycles, ball x at the end) of ``trials`` trials of one game played by itself."""
    g = HFOGame(offense=offense, seed=seed)
    rng = np.random.default_rng(actions_seed)
    out = []
    for _ in range(trials):
        g.reset()
        while not g.done:
            g.step([int(a) for a in rng.integers(0, 5, size=len(g.deciders()))])
        out.append((g.status, g.episode_cycles, g.bx))
    return out


def test_games_stepped_together_play_as_each_alone_with_its_seed():
    seeds = [3, 11, 12, 40]
    games = HFOGame.many(len(seeds), seeds=seeds, offense=3)
    rngs = [np.random.default_rng(5) for _ in seeds]
    results = [[] for _ in seeds]
    for g in games:
        g.reset()
    while any(len(r) < 4 for r in results):
        live = [j for j, g in enumerate(games) if len(results[j]) < 4]
        step_games([games[j] for j in live],
                   [[int(a) for a in rngs[j].integers(0, 5, size=len(games[j].deciders()))] for j in live])
        for j in live:
            g = games[j]
            if g.done:
                results[j].append((g.status, g.episode_cycles, g.bx))
                if len(results[j]) < 4:
                    g.reset()
    for j, s in enumerate(seeds):
        assert results[j] == _play_alone(s, 4), f"field {j} (seed {s}) differs from the same seed played alone"


def test_step_games_returns_what_step_returns_and_checks_its_input():
    a, b = HFOGame.many(2, seeds=[1, 2], offense=2)
    solo = HFOGame(offense=2, seed=2)
    for g in (a, b, solo):
        g.reset()
    other = HFOGame(offense=2, seed=9)            # a game of its own batch steps on its own
    other.reset()
    expected_other = HFOGame(offense=2, seed=9)
    expected_other.reset()
    r = step_games([b, other], [[0] * len(b.deciders()), [3] * len(other.deciders())])
    assert r[0] == solo.step([0] * len(solo.deciders()))
    assert r[1] == expected_other.step([3] * len(expected_other.deciders()))
    assert b.state()["ball_pos"].tolist() == solo.state()["ball_pos"].tolist()
    with pytest.raises(ValueError, match="same game twice"):
        step_games([a, a], [[0] * len(a.deciders())] * 2)
    with pytest.raises(ValueError, match="one entry per game"):
        step_games([a], [])
    with pytest.raises(ValueError, match="one entry per decider"):
        step_games([a], [[0] * (len(a.deciders()) + 1)])
    with pytest.raises(ValueError, match="keeper must be None"):
        HFOGame.many(2, keeper=object())
    with pytest.raises(ValueError, match="one entry per field"):
        HFOGame.many(2, seeds=[1])
    with pytest.raises(ValueError, match="seeds=\\[...\\], one per field"):
        HFOGame.many(2, seed=1)


def test_make_vec_gives_the_vector_env_and_sync_stays_available():
    env = gymnasium.make_vec("hfo_sim/HFO-v0", num_envs=2, vectorization_mode="vector_entry_point", offense=2)
    assert isinstance(env.unwrapped, HFOVectorEnv)
    assert env.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
    assert env.num_envs == 2
    assert env.single_action_space == gymnasium.spaces.Discrete(4)
    assert env.observation_space.shape == (2, 6)
    env.close()
    default = gymnasium.make_vec("hfo_sim/HFO-v0", num_envs=2)
    assert isinstance(default.unwrapped, HFOVectorEnv)
    default.close()
    sync = gymnasium.make_vec("hfo_sim/HFO-v0", num_envs=2, vectorization_mode="sync")
    assert isinstance(sync, SyncVectorEnv)
    sync.close()


def _rollout(env, steps, seed=7, action_seed=0):
    rng = np.random.default_rng(action_seed)
    obs, info = env.reset(seed=seed)
    trace = [(obs.copy(), list(info["status"]), list(info["cycles"]))]
    for _ in range(steps):
        obs, rew, term, trunc, info = env.step(rng.integers(0, 4, size=env.num_envs))
        assert env.observation_space.contains(obs)
        trace.append((obs.copy(), rew.tolist(), term.tolist(), trunc.tolist(), list(info["status"]),
                      list(info["cycles"])))
    return trace


@pytest.mark.parametrize("keeper", [None, "line"])
def test_vector_env_equals_gymnasiums_sync_vector_env_bit_for_bit(keeper):
    kw = dict(offense=2, keeper=keeper)
    vec = gymnasium.make_vec("hfo_sim/HFO-v0", num_envs=3, vectorization_mode="vector_entry_point", **kw)
    sync = gymnasium.make_vec("hfo_sim/HFO-v0", num_envs=3, vectorization_mode="sync", **kw)
    a, b = _rollout(vec, 150), _rollout(sync, 150)
    ends = sum(sum(t[2]) + sum(t[3]) for t in a[1:])
    assert ends >= 10                              # the rollout crossed many autoresets
    for i, (x, y) in enumerate(zip(a, b)):
        assert np.array_equal(x[0], y[0]), f"observations differ at step {i}"
        assert x[1:] == y[1:], f"rewards, ends or infos differ at step {i}"


def test_a_field_does_not_depend_on_how_many_fields_play_beside_it():
    one = HFOVectorEnv(num_envs=1, offense=3)
    four = HFOVectorEnv(num_envs=4, offense=3)
    rng = np.random.default_rng(1)
    o1, _ = one.reset(seed=[21])
    o4, _ = four.reset(seed=[8, 21, 5, 9])
    assert np.array_equal(o1[0], o4[1])
    for _ in range(120):
        acts = rng.integers(0, 4, size=4)
        r1 = one.step(acts[1:2])
        r4 = four.step(acts)
        assert np.array_equal(r1[0][0], r4[0][1])
        assert [x[0] for x in r1[1:4]] == [x[1] for x in r4[1:4]]


def test_vector_env_works_under_gymnasiums_episode_statistics_wrapper():
    env = RecordEpisodeStatistics(HFOVectorEnv(num_envs=2, offense=1))
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    episodes = 0
    for _ in range(200):
        _, _, term, trunc, info = env.step(rng.integers(0, 4, size=2))
        if "episode" in info:
            assert set(info["episode"]["r"][info["_episode"]]) <= {-1.0, 0.0, 1.0}
            episodes += int(info["_episode"].sum())
    assert episodes >= 5


def test_vector_env_bad_input_says_what_is_allowed():
    env = HFOVectorEnv(num_envs=2)
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"shape \(2,\)"):
        env.step([0, 1, 2])
    with pytest.raises(ValueError, match="ball action in 0..3"):
        env.step([0, 7])
    with pytest.raises(ValueError, match="2 seeds"):
        env.reset(seed=[1, 2, 3])
    with pytest.raises(ValueError, match="num_envs"):
        HFOVectorEnv(num_envs=0)
    from scripted_keeper.simple import LineKeeper
    with pytest.raises(ValueError, match="keeper must be None or a keeper name or spec"):
        HFOVectorEnv(num_envs=2, keeper=LineKeeper())


def _masked(rng, obs, agents, n):
    """Random masked actions per field: a ball action or MOVE for a decider, MOVE otherwise."""
    return {a: np.array([int(rng.integers(0, 5)) if obs[a]["action_mask"][i][0] else 4 for i in range(n)])
            for a in agents}


def test_parallel_vector_env_fields_equal_single_parallel_envs_step_by_step():
    from hfo_sim.envs.parallel_env import HFOParallelEnv
    from hfo_sim.envs.parallel_vector_env import HFOParallelVectorEnv

    n = 3
    vec = HFOParallelVectorEnv(num_envs=n, offense=2)
    singles = [HFOParallelEnv(offense=2) for _ in range(n)]
    obs, infos = vec.reset(seed=4)
    single_obs = [env.reset(seed=4 + i)[0] for i, env in enumerate(singles)]
    assert vec.observation_space("offense_0").contains(obs["offense_0"])
    rng = np.random.default_rng(2)
    ended = [False] * n
    ends = 0
    for _ in range(150):
        acts = _masked(rng, obs, vec.agents, n)
        obs, rew, term, trunc, infos = vec.step(acts)
        for i, env in enumerate(singles):
            if ended[i]:
                single_obs[i], info = env.reset()
                r, te, tr, st = 0.0, False, False, info["offense_0"]["status"]
            else:
                single_obs[i], rd, ted, trd, info = env.step({a: int(acts[a][i]) for a in env.agents})
                r, te, tr, st = rd["offense_0"], ted["offense_0"], trd["offense_0"], info["offense_0"]["status"]
            for a in vec.possible_agents:
                assert np.array_equal(obs[a]["observation"][i], single_obs[i][a]["observation"])
                assert np.array_equal(obs[a]["action_mask"][i], single_obs[i][a]["action_mask"])
            assert (rew["offense_1"][i], term["offense_1"][i], trunc["offense_1"][i]) == (r, te, tr)
            assert infos["offense_0"]["status"][i] == st
            ended[i] = bool(te or tr)
            ends += ended[i]
    assert ends >= 10
    assert vec.agents == vec.possible_agents


def test_parallel_vector_env_bad_input_says_what_is_allowed():
    from hfo_sim.envs.parallel_vector_env import HFOParallelVectorEnv

    env = HFOParallelVectorEnv(num_envs=2, offense=2)
    with pytest.raises(RuntimeError, match="before reset"):
        env.step({})
    obs, _ = env.reset(seed=0)
    with pytest.raises(ValueError, match=r"shape \(2,\)"):
        env.step({"offense_0": [4, 4, 4]})
    with pytest.raises(ValueError, match="unknown agent"):
        env.step({"offense_7": [4, 4]})
    deciding = [a for a in env.agents if obs[a]["action_mask"][0][0]]
    others = [a for a in env.agents if not obs[a]["action_mask"][0][0]]
    if others:
        acts = {a: np.array([0, 4]) if a in others else np.array([0, 0]) for a in env.agents}
        with pytest.raises(ValueError, match="not allowed now"):
            env.step(acts)
    assert deciding


def test_vector_env_reset_mask_resets_only_the_marked_fields():
    env = HFOVectorEnv(num_envs=2, offense=1)
    obs, _ = env.reset(seed=3)
    obs, *_ = env.step(np.array([3, 3]))
    again, infos = env.reset(seed=[None, 9], options={"reset_mask": np.array([False, True])})
    assert np.array_equal(again[0], obs[0])                   # field 0 untouched
    alone = HFOVectorEnv(num_envs=1, offense=1)
    assert np.array_equal(again[1], alone.reset(seed=9)[0][0])
    assert list(infos["_status"]) == [False, True]
    with pytest.raises(ValueError, match="reset_mask"):
        env.reset(options={"reset_mask": np.array([False, False])})
