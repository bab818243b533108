"""Predator-Prey core and PettingZoo wrapper (docs/grid.md; module hfo_sim.grid.predator_prey)."""

from __future__ import annotations

import numpy as np
import pytest
from pettingzoo.test import parallel_api_test, parallel_seed_test

from hfo_sim.grid import DOWN, LEFT, RIGHT, STAY, UP
from hfo_sim.grid import predator_prey as pp
from hfo_sim.domains import representation_spec
from hfo_sim.grid.predator_prey import PredatorPreyCore

REPRESENTATION = representation_spec("predator-prey")

STAY4 = [STAY] * 4
FAR = [(7, 7), (8, 8)]          # two predators parked away from the action (10 x 10)


def four_neighbours(xy, n, wrap):
    """Cells next to xy (up, down, left, right); off-grid ones omitted when bounded."""
    x, y = xy
    out = []
    for dx, dy in ((0, 1), (0, -1), (-1, 0), (1, 0)):
        cx, cy = x + dx, y + dy
        if wrap:
            out.append((cx % n, cy % n))
        elif 0 <= cx < n and 0 <= cy < n:
            out.append((cx, cy))
    return out


def is_capture(predators, prey, n, wrap):
    nb = four_neighbours(prey, n, wrap)
    return len(nb) == 4 and set(nb) <= set(predators)


# --- capture ----------------------------------------------------------------

def test_four_cardinal_predators_capture_and_reward_one():
    core = PredatorPreyCore(size=10, prey_random=0.2, seed=0)
    core.set_positions([(5, 6), (5, 4), (4, 5), (6, 5)], (5, 5))
    assert core.deciders() == [0, 1, 2, 3]
    reward, done, cycles = core.step(STAY4)
    assert (reward, done, cycles) == (1.0, True, 1)
    assert core.status == "CAPTURED" and core.episode_cycles == 1
    assert core.deciders() == []
    with pytest.raises(RuntimeError, match="reset"):
        core.step(STAY4)


def test_three_neighbours_do_not_capture():
    for seed in range(30):
        core = PredatorPreyCore(size=10, prey_random=0.2, seed=seed)
        core.set_positions([(5, 6), (5, 4), (4, 5), (0, 0)], (5, 5))
        reward, done, _ = core.step(STAY4)
        assert (reward, done, core.status) == (0.0, False, "IN_GAME")


def test_diagonal_predators_do_not_capture():
    core = PredatorPreyCore(size=10, prey_random=0.0, seed=1)
    core.set_positions([(4, 4), (6, 6), (4, 6), (6, 4)], (5, 5))
    # fleeing prey: every neighbour is at distance 1+1+3+3 = 8 = Stay's 2+2+2+2; it may move or stay
    reward, done, _ = core.step(STAY4)
    assert reward == 0.0 and not done


@pytest.mark.parametrize("prey", [(0, 5), (0, 0), (9, 9)])
def test_capture_across_wrapped_edge(prey):
    core = PredatorPreyCore(size=10, wrap=True, seed=2)
    core.set_positions(four_neighbours(prey, 10, True), prey)
    assert core.step(STAY4)[:2] == (1.0, True)
    assert core.status == "CAPTURED"


def test_bounded_edge_prey_cannot_be_captured_and_stays_when_boxed_in():
    # On the bounded grid the prey at (0, 5) has only three neighbours; with all
    # three taken by predators it has no move and no capture is possible.
    for seed in range(20):
        core = PredatorPreyCore(size=10, wrap=False, prey_random=0.2, seed=seed)
        core.set_positions([(1, 5), (0, 6), (0, 4), (9, 5)], (0, 5))
        reward, done, _ = core.step(STAY4)
        assert (reward, done) == (0.0, False)
        assert core.positions()[1] == (0, 5)


@pytest.mark.parametrize("size,wrap,prey_random,episodes",
                         [(3, True, 0.2, 150), (4, True, 1.0, 400), (3, False, 1.0, 300), (4, False, 1.0, 600)])
def test_capture_flag_matches_the_rule_in_random_play(size, wrap, prey_random, episodes):
    """Over many random steps the core reports capture exactly when the rule holds.

    Small grids (and a random prey) so that random predators do capture now and then.
    """
    rng = np.random.default_rng(7)
    core = PredatorPreyCore(size=size, wrap=wrap, max_steps=50, prey_random=prey_random, seed=11)
    captures = 0
    for _ in range(episodes):
        core.reset()
        while not core.done:
            reward, done, _ = core.step(rng.integers(0, 5, size=4).tolist())
            preds, prey = core.positions()
            assert len(set(preds) | {prey}) == 5, "two agents share a cell"
            expected = is_capture(preds, prey, size, wrap)
            assert (core.status == "CAPTURED") == expected
            assert reward == (1.0 if expected else 0.0)
            if not expected and done:
                assert core.status == "OUT_OF_TIME" and core.episode_cycles == 50
            captures += expected
    assert captures > 0            # the check was exercised on real captures


# --- the prey -------------------------------------------------------------

def prey_destinations(predators, prey, size, wrap, seeds=range(60)):
    seen = set()
    for seed in seeds:
        core = PredatorPreyCore(size=size, wrap=wrap, prey_random=0.0, seed=seed)
        core.set_positions(predators, prey)
        core.step(STAY4)
        seen.add(core.positions()[1])
    return seen


def test_cornered_prey_bounded_flees_up_the_free_side():
    # predators in a row along the bottom; sums of Manhattan distances:
    # Stay (0,0): 1+2+3+4 = 10; Up (0,1): 2+3+4+5 = 14; Right is a predator, Left/Down walls.
    assert prey_destinations([(1, 0), (2, 0), (3, 0), (4, 0)], (0, 0), 10, False) == {(0, 1)}


def test_cornered_prey_bounded_with_no_free_neighbour_stays():
    assert prey_destinations([(1, 0), (0, 1), (5, 5), (6, 6)], (0, 0), 10, False) == {(0, 0)}


def test_cornered_prey_bounded_prefers_staying_when_it_is_farthest():
    # Stay (0,0): 1 + 2 + 18 + 17 = 38; Up (0,1): 2 + 1 + 17 + 16 = 36.
    assert prey_destinations([(1, 0), (1, 1), (9, 9), (9, 8)], (0, 0), 10, False) == {(0, 0)}


def test_prey_on_torus_breaks_distance_ties_at_random():
    # On the torus from (0,0): Stay 10; Up (0,1), Down (0,9), Left (9,0) all 14.
    assert prey_destinations([(1, 0), (2, 0), (3, 0), (4, 0)], (0, 0), 10, True) == {(0, 1), (0, 9), (9, 0)}


def test_prey_random_moves_happen_at_the_configured_rate():
    # Prey in the open, predators far: fleeing from (5,5) goes Down or Left (away from
    # the predators at the top right); random moves also reach Up and Right.
    preds = [(9, 9), (8, 9), (9, 8), (8, 8)]
    moved_towards = 0
    trials = 2000
    core = PredatorPreyCore(size=20, wrap=False, prey_random=0.2, seed=5)
    for _ in range(trials):
        core.set_positions(preds, (5, 5))
        core.step(STAY4)
        if core.positions()[1] in ((5, 6), (6, 5)):
            moved_towards += 1
    # random pick of Up or Right: 0.2 * 2/5 = 0.08 of the steps
    assert 0.05 < moved_towards / trials < 0.11


# --- moves, walls and conflicts -------------------------------------------------

def test_wall_bounded_and_wrap_on_torus():
    bounded = PredatorPreyCore(size=10, wrap=False, prey_random=0.0, seed=3)
    bounded.set_positions([(0, 5), (9, 9), (3, 0), (9, 2)], (5, 5))
    bounded.step([LEFT, UP, DOWN, RIGHT])
    assert bounded.positions()[0] == [(0, 5), (9, 9), (3, 0), (9, 2)]
    torus = PredatorPreyCore(size=10, wrap=True, prey_random=0.0, seed=3)
    torus.set_positions([(0, 5), (9, 9), (3, 0), (9, 2)], (5, 5))
    torus.step([LEFT, UP, DOWN, RIGHT])
    assert torus.positions()[0] == [(9, 5), (9, 0), (3, 9), (0, 2)]


def test_two_predators_into_one_cell_the_earlier_one_wins():
    outcomes = {}
    for seed in range(400):
        core = PredatorPreyCore(size=10, prey_random=0.0, seed=seed)
        core.set_positions([(2, 5), (4, 5)] + FAR, (0, 0))
        core.step([RIGHT, LEFT, STAY, STAY])
        p = tuple(core.positions()[0][:2])
        outcomes[p] = outcomes.get(p, 0) + 1
    assert set(outcomes) == {((3, 5), (4, 5)), ((2, 5), (3, 5))}
    assert 0.4 < outcomes[((3, 5), (4, 5))] / 400 < 0.6     # uniform order: 1/2 each


def test_following_succeeds_only_if_the_leader_moves_first():
    outcomes = set()
    for seed in range(100):
        core = PredatorPreyCore(size=10, prey_random=0.0, seed=seed)
        core.set_positions([(2, 2), (3, 2)] + FAR, (0, 9))
        core.step([RIGHT, RIGHT, STAY, STAY])
        outcomes.add(tuple(core.positions()[0][:2]))
    assert outcomes == {((3, 2), (4, 2)), ((2, 2), (4, 2))}


def test_swapping_places_is_blocked():
    for seed in range(50):
        core = PredatorPreyCore(size=10, prey_random=0.0, seed=seed)
        core.set_positions([(2, 7), (3, 7)] + FAR, (0, 0))
        core.step([RIGHT, LEFT, STAY, STAY])
        assert core.positions()[0][:2] == [(2, 7), (3, 7)]


def test_predator_cannot_enter_the_prey_cell():
    for seed in range(50):
        core = PredatorPreyCore(size=10, prey_random=0.0, seed=seed)
        core.set_positions([(4, 5), (0, 0), (9, 0), (0, 9)], (5, 5))
        core.step([RIGHT, STAY, STAY, STAY])
        preds, prey = core.positions()
        assert prey != (5, 5) or preds[0] == (4, 5)
        assert preds[0] != prey


# --- episode limit, starts, observations, seeding ----------------------------

def test_out_of_time_after_max_steps():
    assert PredatorPreyCore().max_steps == 2500
    core = PredatorPreyCore(size=10, wrap=False, max_steps=5, seed=4)
    core.set_positions([(1, 5), (0, 6), (0, 4), (9, 5)], (0, 5))   # uncapturable, prey boxed
    for t in range(1, 6):
        reward, done, cycles = core.step(STAY4)
        assert (reward, cycles, core.episode_cycles) == (0.0, 1, t)
        assert done == (t == 5)
    assert core.status == "OUT_OF_TIME" and core.deciders() == []


def test_random_starts_distinct_and_not_already_captured():
    core = PredatorPreyCore(size=3, seed=9)      # 5 agents on 9 cells: captures are common
    for _ in range(300):
        core.reset()
        preds, prey = core.positions()
        assert len(set(preds) | {prey}) == 5
        assert not is_capture(preds, prey, 3, True)
        assert core.episode_cycles == 0 and not core.done and core.status == "IN_GAME"


def test_observation_hand_computed_on_torus_and_bounded():
    torus = PredatorPreyCore(size=10, wrap=True)
    torus.set_positions([(8, 0), (3, 2), (0, 8), (8, 5)], (9, 0))
    o = torus.observation(0)
    assert o.dtype == np.float64 and o.shape == (8,)
    # offsets wrapped to [-5, 5): (3,2)-(8,0) = (-5, 2); (0,8)-(8,0) = (-8, 8) -> (2, -2);
    # (8,5)-(8,0) = (0, 5) -> (0, -5); prey (9,0)-(8,0) = (1, 0)
    np.testing.assert_array_equal(o * 10, [-5, 2, 2, -2, 0, -5, 1, 0])
    # predator 2 sees predators 0, 1, 3 then the prey
    np.testing.assert_array_equal(torus.observation(2) * 10, [-2, 2, 3, 4, -2, -3, -1, 2])
    bounded = PredatorPreyCore(size=10, wrap=False)
    bounded.set_positions([(8, 0), (3, 2), (0, 8), (8, 5)], (9, 0))
    np.testing.assert_allclose(bounded.observation(0), np.array([-5, 2, -8, 8, 0, 5, 1, 0]) / 10)


@pytest.mark.parametrize("wrap", [True, False])
def test_observations_in_range_during_random_play(wrap):
    rng = np.random.default_rng(1)
    core = PredatorPreyCore(size=7, wrap=wrap, max_steps=100, seed=1)
    lo, hi = 1.0, -1.0
    for _ in range(20):
        core.reset()
        while not core.done:
            for i in core.deciders():
                o = core.observation(i)
                lo, hi = min(lo, o.min()), max(hi, o.max())
            core.step(rng.integers(0, 5, size=4).tolist())
    assert -1.0 <= lo and hi <= 1.0
    if wrap:   # odd N = 7: offsets in [-3, 3]
        assert lo == -3 / 7 and hi == 3 / 7
    else:
        assert lo == -6 / 7 and hi == 6 / 7


def trajectory(core, seed, steps=300):
    rng = np.random.default_rng(123)
    core.reset(seed)
    out = [core.positions()]
    for _ in range(steps):
        if core.done:
            core.reset()
        core.step(rng.integers(0, 5, size=4).tolist())
        out.append(core.positions())
    return out


def test_same_seed_same_episode_bit_for_bit():
    a = trajectory(PredatorPreyCore(size=5), 42)
    b = trajectory(PredatorPreyCore(size=5, seed=999), 42)
    assert a == b
    assert a != trajectory(PredatorPreyCore(size=5), 43)
    c = PredatorPreyCore(size=5, seed=42)
    c.reset()
    d = PredatorPreyCore(size=5, rng=np.random.default_rng(42))
    d.reset()
    e = PredatorPreyCore(size=5)
    e.reset(42)
    assert c.positions() == d.positions() == e.positions()


# --- errors, representation, PettingZoo ---------------------------------------

def test_bad_input_is_rejected_with_clear_errors():
    with pytest.raises(ValueError, match="size"):
        PredatorPreyCore(size=2)
    with pytest.raises(ValueError, match="prey_random"):
        PredatorPreyCore(prey_random=1.5)
    with pytest.raises(ValueError, match="max_steps"):
        PredatorPreyCore(max_steps=0)
    with pytest.raises(TypeError, match="rng"):
        PredatorPreyCore(rng=42)
    with pytest.raises(ValueError, match="rng or seed"):
        PredatorPreyCore(rng=np.random.default_rng(), seed=1)
    core = PredatorPreyCore(size=10, seed=0)
    core.reset()
    with pytest.raises(ValueError, match=r"\[0, 5\)"):
        core.step([0, 1, 2, 5])
    with pytest.raises(ValueError, match=r"\[0, 5\)"):
        core.step([0, 1, 2, -1])
    with pytest.raises(ValueError, match="one action per predator"):
        core.step([0, 1, 2])
    with pytest.raises(TypeError, match="ints"):
        core.step([0, 1, 2, 1.5])
    assert core.episode_cycles == 0
    with pytest.raises(ValueError, match="distinct"):
        core.set_positions([(1, 1), (1, 1), (2, 2), (3, 3)], (4, 4))
    with pytest.raises(ValueError, match="outside the grid"):
        core.set_positions([(1, 1), (10, 1), (2, 2), (3, 3)], (4, 4))
    with pytest.raises(ValueError, match="agent index"):
        core.observation(4)
    with pytest.raises(TypeError, match="seed"):
        core.reset(seed=1.5)


def test_the_registry_representation_tile_codes_observations():
    import learners.representation as lr

    rep = lr.make_representation(REPRESENTATION, n_dims=PredatorPreyCore.obs_dim)
    core = PredatorPreyCore(size=10, seed=3)
    core.reset()
    s = rep.encode(core.observation(0))
    assert len(s.tiles) == 8


def test_pettingzoo_parallel_api_and_seed():
    env = pp.parallel_env()
    parallel_api_test(env, num_cycles=300)
    parallel_seed_test(pp.parallel_env, num_cycles=200)
    small = pp.parallel_env(grid_size=3)        # captures happen: terminations are exercised
    parallel_api_test(small, num_cycles=300)
    assert env.observation_space("predator_0") is env.observation_space("predator_0")
    assert env.possible_agents == ["predator_0", "predator_1", "predator_2", "predator_3"]


def test_pettingzoo_capture_terminates_all_predators():
    env = pp.parallel_env(grid_size=3)
    statuses = set()
    rng = np.random.default_rng(0)                # seeded random actions: the test is deterministic
    for seed in range(40):
        obs, infos = env.reset(seed=seed)
        while env.agents:
            acts = {a: int(rng.integers(5)) for a in env.agents}
            obs, rew, term, trunc, infos = env.step(acts)
        status = infos["predator_0"]["status"]
        statuses.add(status)
        if status == "CAPTURED":
            assert all(term.values()) and not any(trunc.values()) and set(rew.values()) == {1.0}
        else:
            assert all(trunc.values()) and not any(term.values())
        for o in obs.values():
            assert env.observation_space("predator_0").contains(o)
    assert "CAPTURED" in statuses


@pytest.mark.parametrize("wrap", [True, False])
def test_the_cell_pair_tables_give_the_formulas_observations_and_prey_moves(wrap):
    """Grids up to TABLE_SIZE use per-cell-pair tables in observation() and _prey_action(); without
    them (the formulas of larger grids) a core plays the same episodes."""
    from hfo_sim.grid.predator_prey import PredatorPreyCore, _CellPairDistance

    tabled, plain = PredatorPreyCore(size=6, wrap=wrap, seed=3), PredatorPreyCore(size=6, wrap=wrap, seed=3)
    assert tabled._pair_rel is not None
    plain._pair_rel, plain._pair_dist = None, _CellPairDistance(plain)     # what a grid above TABLE_SIZE runs
    acts = np.random.default_rng(0).integers(0, 5, size=(3000, 4)).tolist()
    for core in (tabled, plain):
        core.reset()
    for a in acts:
        for core in (tabled, plain):
            if core.done:
                core.reset()
        assert [tabled.observation(i).tobytes() for i in range(4)] == [plain.observation(i).tobytes() for i in range(4)]
        for core in (tabled, plain):
            rows = core.observations()
            assert rows.shape == (4, 8) and rows.dtype == np.float64
            assert [r.tobytes() for r in rows] == [core.observation(i).tobytes() for i in range(4)]
        assert tabled.step(a) == plain.step(a)
        assert tabled.cells() == plain.cells()
