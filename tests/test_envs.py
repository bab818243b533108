"""Gymnasium HFOEnv and PettingZoo parallel_env: API checkers, seeding, masks, ends, errors."""

import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from pettingzoo.test import parallel_api_test, parallel_seed_test

import hfo_sim
from hfo_sim.constants import REWARD, Action, Status
from hfo_sim.envs.gym_env import HFOEnv
from hfo_sim.envs.parallel_env import DECIDER_MASK, MOVE_MASK, parallel_env
from scripted_keeper.simple import LineKeeper, StaticKeeper

END_STATUSES = {s.name for s in Status if s != Status.IN_GAME}


def run_gym(env, seed, n_episodes, action_seed=0):
    """Play random ball actions; return a flat transcript of everything the env returned."""
    rng = np.random.default_rng(action_seed)
    out = []
    obs, info = env.reset(seed=seed)
    out.append((obs.tobytes(), info))
    for _ in range(n_episodes):
        done = False
        while not done:
            obs, r, term, trunc, info = env.step(int(rng.integers(4)))
            out.append((obs.tobytes(), r, term, trunc, info))
            done = term or trunc
        obs, info = env.reset()
        out.append((obs.tobytes(), info))
    return out


# --- Gymnasium -----------------------------------------------------------------------

def test_registered_and_package_exports():
    assert "hfo_sim/HFO-v0" in gymnasium.registry
    assert hfo_sim.Action is Action and hfo_sim.Status is Status
    from hfo_sim.game import HFOGame
    assert hfo_sim.HFOGame is HFOGame
    assert hfo_sim.parallel_env is parallel_env


def test_check_env_direct():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(HFOEnv(offense=2), skip_render_check=True)


def test_check_env_through_make():
    env = gymnasium.make("hfo_sim/HFO-v0", offense=3, teammate_policy="random")
    assert isinstance(env.unwrapped, HFOEnv)
    assert env.unwrapped.offense == 3 and env.unwrapped.teammate_policy == "random"
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env, skip_render_check=True)
    # the only complaint allowed is the checker's note that make() wrapped the env
    assert all("different from the unwrapped version" in str(w.message) for w in caught)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env.unwrapped, skip_render_check=True)
    obs, info = env.reset(seed=1)
    assert env.observation_space.contains(obs)
    env.close()


def test_reset_redraws_trials_that_end_before_attacker_0_kicks():
    env = HFOEnv(offense=3, teammate_policy="shoot")
    calls = []
    game_reset = env.game.reset

    def counting_reset(seed=None):
        calls.append(seed)
        game_reset(seed)
    env.game.reset = counting_reset
    for s in range(40):
        obs, info = env.reset(seed=s)
        assert not env.game.done and 0 in env.game.deciders() and obs[0] == 1.0
    assert len(calls) > 40                        # some trials ended during the opening cycles
    assert len(set(calls)) == len(calls)          # every retry is a fresh trial seed


def test_teammates_play_the_named_policy():
    env = HFOEnv(offense=3, teammate_policy="shoot")
    sent = []
    game_step = env.game.step

    def spy(actions):
        sent.append((list(env.game.deciders()), list(actions)))
        return game_step(actions)
    env.game.step = spy
    env.reset(seed=4)
    rng = np.random.default_rng(0)
    for _ in range(30):
        a = int(rng.integers(1, 4))
        _, _, term, trunc, _ = env.step(a)
        if term or trunc:
            env.reset()
    assert any(0 not in dec for dec, _ in sent)   # teammates decided on their own
    for dec, acts in sent:
        for i, act in zip(dec, acts):
            if i == 0:
                assert act in (Action.PASS_NEAR, Action.PASS_FAR, Action.DRIBBLE)   # the learner's picks
            else:
                assert act == Action.SHOOT


def test_spaces():
    env = HFOEnv()
    assert env.action_space == gymnasium.spaces.Discrete(4)
    assert env.observation_space == gymnasium.spaces.Box(-1.0, 1.0, (6,), np.float64)


@pytest.mark.parametrize("offense", [1, 2, 3])
def test_gym_episodes_end_consistently(offense):
    env = HFOEnv(offense=offense, frames_per_trial=120)
    rng = np.random.default_rng(offense)
    obs, info = env.reset(seed=10 + offense)
    for _ in range(6):
        assert obs.dtype == np.float64 and env.observation_space.contains(obs)
        assert obs[0] == 1.0                      # attacker 0 can kick at every decision
        assert info["status"] == "IN_GAME"
        total = 0
        while True:
            obs, r, term, trunc, info = env.step(int(rng.integers(4)))
            assert env.observation_space.contains(obs)
            assert info["cycles"] >= 1
            total += info["cycles"]
            if term or trunc:
                break
            assert r == 0.0 and info["status"] == "IN_GAME" and obs[0] == 1.0
        assert info["status"] in END_STATUSES
        assert term != trunc
        assert trunc == (info["status"] == "OUT_OF_TIME")
        assert r == REWARD[Status[info["status"]]]
        assert env.game.episode_cycles <= 120 + 1
        with pytest.raises(RuntimeError, match="reset"):
            env.step(0)
        obs, info = env.reset()


def test_gym_seeded_reproducibility_bit_for_bit():
    a = run_gym(HFOEnv(offense=3, noise=True), seed=123, n_episodes=4)
    b = run_gym(HFOEnv(offense=3, noise=True), seed=123, n_episodes=4)
    assert a == b
    c = run_gym(HFOEnv(offense=3, noise=True), seed=124, n_episodes=4)
    assert a != c


def test_gym_passes_kwargs_to_the_game():
    keeper = StaticKeeper()
    env = gymnasium.make("hfo_sim/HFO-v0", offense=2, keeper=keeper, frames_per_trial=50, untouched_time=30,
                         noise=True, offense_on_ball=True).unwrapped
    g = env.game
    assert g.keeper is keeper and g.n_agents == 2
    assert g.frames_per_trial == 50 and g.untouched_time == 30
    assert g.noise is True and g.offense_on_ball is True
    env.reset(seed=0)
    while True:
        _, _, term, trunc, info = env.step(3)
        if term or trunc:
            break
    assert g.episode_cycles <= 51          # HFO ends a trial when it has run MORE than frames_per_trial cycles


def test_parallel_passes_kwargs_to_the_game():
    keeper = LineKeeper()
    env = parallel_env(offense=1, keeper=keeper, frames_per_trial=40, untouched_time=25, noise=True,
                       offense_on_ball=True)
    g = env.game
    assert g.keeper is keeper and g.n_agents == 1 and env.possible_agents == ["offense_0"]
    assert (g.frames_per_trial, g.untouched_time, g.noise, g.offense_on_ball) == (40, 25, True, True)


@pytest.mark.parametrize("kw, match", [
    (dict(offense=0), "offense"), (dict(offense=5), "offense"), (dict(offense=1.0), "offense"),
    (dict(teammate_policy="best"), "teammate_policy"), (dict(render_mode="human"), "render_mode"),
])
def test_gym_bad_arguments(kw, match):
    with pytest.raises(ValueError, match=match):
        HFOEnv(**kw)


@pytest.mark.parametrize("action", [4, -1, 1.5, "0", True])
def test_gym_bad_action(action):
    env = HFOEnv()
    env.reset(seed=0)
    with pytest.raises(ValueError, match="ball action"):
        env.step(action)


def test_gym_accepts_numpy_actions():
    env = HFOEnv()
    env.reset(seed=0)
    env.step(np.int64(3))
    if env._ready:
        env.step(np.array(3))


# --- PettingZoo ----------------------------------------------------------------------

def test_parallel_api():
    parallel_api_test(parallel_env(offense=3), num_cycles=300)
    parallel_api_test(parallel_env(offense=1), num_cycles=300)


def test_parallel_seed():
    parallel_seed_test(lambda: parallel_env(offense=3, illegal_action="move"))


def test_parallel_spaces_cached_and_shaped():
    env = parallel_env(offense=2)
    assert env.possible_agents == ["offense_0", "offense_1"]
    for a in env.possible_agents:
        assert env.observation_space(a) is env.observation_space(a)
        assert env.action_space(a) is env.action_space(a)
        assert env.action_space(a) == gymnasium.spaces.Discrete(5)
        space = env.observation_space(a)
        assert space["observation"] == gymnasium.spaces.Box(-1.0, 1.0, (6,), np.float64)
        assert space["action_mask"].n == 5


def play_parallel(env, seed, rng, policy="random"):
    """One episode with masked random actions; checks masks against the game at every step."""
    obs, infos = env.reset(seed=seed)
    steps = [(None, None, None, infos)]
    while env.agents:
        deciders = env.game.deciders()
        assert deciders, "a live episode always has a decider"
        actions = {}
        for i, a in enumerate(env.possible_agents):
            mask = obs[a]["action_mask"]
            assert mask.dtype == np.int8
            if i in deciders:
                assert np.array_equal(mask, DECIDER_MASK)
                assert obs[a]["observation"][0] == 1.0
                actions[a] = int(rng.integers(4)) if policy == "random" else int(Action.MOVE)
            else:
                assert np.array_equal(mask, MOVE_MASK)
                actions[a] = int(Action.MOVE)
        obs, rew, term, trunc, infos = env.step(actions)
        steps.append((rew, term, trunc, infos))
    return steps


def test_parallel_masks_shared_rewards_and_common_end():
    env = parallel_env(offense=3, frames_per_trial=150)
    rng = np.random.default_rng(5)
    for ep in range(4):
        steps = play_parallel(env, 100 + ep, rng)
        for rew, term, trunc, infos in steps[1:-1]:
            assert set(rew.values()) == {0.0}
            assert not any(term.values()) and not any(trunc.values())
            assert all(info["status"] == "IN_GAME" and info["cycles"] >= 1 for info in infos.values())
        rew, term, trunc, infos = steps[-1]
        assert len(set(rew.values())) == 1 and len(set(term.values())) == 1 and len(set(trunc.values())) == 1
        status = infos["offense_0"]["status"]
        assert status in END_STATUSES
        assert all(info["status"] == status for info in infos.values())
        assert rew["offense_0"] == REWARD[Status[status]]
        assert trunc["offense_0"] == (status == "OUT_OF_TIME") and term["offense_0"] != trunc["offense_0"]
        assert env.agents == []
        # reset cycles plus every step's cycles add up to the episode length
        assert sum(s[3]["offense_0"]["cycles"] for s in steps) == env.game.episode_cycles <= 151


def test_parallel_wasted_cycles_run_out_of_time():
    # everyone plays MOVE, the ball holder wastes its cycles: nobody kicks, the trial is truncated
    env = parallel_env(offense=2, frames_per_trial=30, untouched_time=20)
    steps = play_parallel(env, 7, np.random.default_rng(0), policy="move")
    rew, term, trunc, infos = steps[-1]
    assert infos["offense_0"]["status"] == "OUT_OF_TIME"
    assert all(trunc.values()) and not any(term.values()) and set(rew.values()) == {0.0}


def test_parallel_illegal_actions():
    env = parallel_env(offense=3)
    obs, _ = env.reset(seed=3)
    deciders = env.game.deciders()
    others = [a for i, a in enumerate(env.possible_agents) if i not in deciders]
    decider = env.possible_agents[deciders[0]]
    assert others
    bad = {a: int(Action.MOVE) for a in env.possible_agents}
    bad[decider] = 0
    bad[others[0]] = int(Action.SHOOT)
    with pytest.raises(ValueError, match=rf"{others[0]}.*allowed actions: 4=MOVE"):
        env.step(bad)
    missing = {a: int(Action.MOVE) for a in others}
    with pytest.raises(ValueError, match=rf"{decider}.*must act"):
        env.step(missing)
    with pytest.raises(ValueError, match="unknown agent"):
        env.step({**bad, "defense_0": 4})
    with pytest.raises(ValueError, match="0..4"):
        env.step({decider: 7})
    with pytest.raises(TypeError, match="dict"):
        env.step([0, 4, 4])
    # nothing was stepped by the failed calls; a legal step (non-deciders omitted) works
    assert env.game.episode_cycles == env.reset(seed=3)[1]["offense_0"]["cycles"]
    env.step({decider: int(Action.DRIBBLE)})
    # illegal_action="move" turns a non-decider's ball action into MOVE
    lenient = parallel_env(offense=3, illegal_action="move")
    lenient.reset(seed=3)
    lenient.step({a: 0 for a in lenient.possible_agents})


def test_parallel_seeded_reproducibility_bit_for_bit():
    def transcript(seed):
        env = parallel_env(offense=3, noise=True)
        rng = np.random.default_rng(0)
        out = []
        for ep in range(3):
            out.append(play_parallel(env, seed + ep, rng))
        return out
    assert transcript(9) == transcript(9)


@pytest.mark.parametrize("kw", [dict(offense=0), dict(offense=5), dict(illegal_action="ignore"),
                                dict(render_mode="human")])
def test_parallel_bad_arguments(kw):
    with pytest.raises(ValueError):
        parallel_env(**kw)


def test_gym_out_of_time_is_a_truncation():
    # far from goal, a static keeper, 15 cycles: dribbling runs out of time
    env = HFOEnv(offense=1, keeper=StaticKeeper(), frames_per_trial=15)
    ends = []
    env.reset(seed=2)
    for _ in range(5):
        while True:
            _, r, term, trunc, info = env.step(int(Action.DRIBBLE))
            if term or trunc:
                break
        ends.append((info["status"], term, trunc, r))
        env.reset()
    assert ("OUT_OF_TIME", False, True, 0.0) in ends
    assert all(trunc == (status == "OUT_OF_TIME") and term != trunc for status, term, trunc, _ in ends)


# --- hardening: grid defaults and keywords, record= on every env, keeper names ---------------------------

def test_grid_envs_share_the_train_default_and_take_grid_size():
    from hfo_sim import domains
    from hfo_sim.grid import predator_prey, spread

    protocol = domains.get("predator-prey").protocol
    assert predator_prey.parallel_env().core.size == protocol.domain_options["size"] == 5
    assert predator_prey.PredatorPreyCore().size == 5
    assert predator_prey.parallel_env(grid_size=7).core.size == 7
    assert spread.parallel_env(grid_size=4, landmarks=((0, 0), (3, 3))).core.size == 4
    with pytest.raises(TypeError):
        predator_prey.parallel_env(size=7)                       # one keyword name: grid_size
    with pytest.raises(ValueError, match=r"size must be an int in \[3, 100\]"):
        predator_prey.parallel_env(grid_size=100_000)            # refused at once, not a hang


@pytest.mark.parametrize("module, success", [("predator_prey", "CAPTURED"), ("spread", "COVERED")])
def test_grid_envs_record_episodes(tmp_path, module, success):
    import importlib

    from hfo_sim.replay import read_episodes

    mod = importlib.import_module(f"hfo_sim.grid.{module}")
    kw = {"grid_size": 3} if module == "predator_prey" else {}
    played = {}
    for mode in ("all", "goals"):
        env = mod.parallel_env(record=tmp_path / f"{mode}.rrd", record_mode=mode, max_steps=30, **kw)
        rng = np.random.default_rng(0)
        played[mode] = []
        for ep in range(40):
            env.reset(seed=ep)
            while env.agents:
                _, _, _, _, infos = env.step({a: int(rng.integers(5)) for a in env.agents})
            played[mode].append((ep, next(iter(infos.values()))["status"], env.core.episode_cycles))
        env.close()
    assert played["all"] == played["goals"]                      # recording changes nothing in play
    eps = read_episodes(tmp_path / "all.rrd")
    assert [(e["episode"], e["outcome"], e["cycles"]) for e in eps] == played["all"]
    assert all(e["env"] == mod.parallel_env().metadata["name"] for e in eps)
    goals = [(e["episode"], e["outcome"]) for e in read_episodes(tmp_path / "goals.rrd")]
    assert goals == [(ep, s) for ep, s, _ in played["all"] if s == success] and goals


def test_hfo_envs_accept_keeper_names_as_the_cli_does():
    env = gymnasium.make("hfo_sim/HFO-v0", offense=2, keeper="line")
    assert isinstance(env.unwrapped.game.keeper, LineKeeper)
    env.reset(seed=0)
    env.close()
    assert isinstance(parallel_env(offense=2, keeper="static").game.keeper, StaticKeeper)
    assert isinstance(HFOEnv(keeper=StaticKeeper()).game.keeper, StaticKeeper)
    from scripted_keeper.base import KeeperError

    with pytest.raises(KeeperError, match="unknown keeper spec 'goalie9000'"):
        HFOEnv(keeper="goalie9000")


def test_info_cycles_is_the_cycles_of_the_step_as_the_readme_says():
    from pathlib import Path

    readme = (Path(__file__).resolve().parents[1] / "README.md").read_text()
    (line,) = [ln for ln in readme.splitlines() if ln.startswith('info["status"], info["cycles"]')]
    assert "cycles simulated by this step" in line
    env = HFOEnv(offense=1)
    env.reset(seed=3)
    before = env.game.episode_cycles
    _, _, term, trunc, info = env.step(int(Action.DRIBBLE))
    assert info["cycles"] == env.game.episode_cycles - before > 0


# --- PettingZoo conventions: versioned modules, the AEC env, state() in state_space ------------------

@pytest.mark.parametrize("name", ["hfo_v0", "predator_prey_v0", "spread_v0"])
def test_versioned_modules_offer_the_aec_env_and_a_global_state(name):
    import importlib

    from pettingzoo.test import api_test

    mod = importlib.import_module(f"hfo_sim.envs.{name}")
    assert "| Observation Shape |" in mod.__doc__ and "| State Shape |" in mod.__doc__
    api_test(mod.env(), num_cycles=40)
    par = mod.parallel_env()
    obs, _ = par.reset(seed=0)
    state = par.state()
    assert par.state_space.contains(state)
    firsts = [o["observation"] if isinstance(o, dict) else o for o in obs.values()]
    np.testing.assert_array_equal(state, np.concatenate(firsts))      # the agents' observations, in order
