"""Same seed, same trajectory bit for bit; different seeds differ (with and without server noise)."""

import numpy as np
import pytest

from hfo_sim.game import HFOGame

KEYS = ("ball_pos", "ball_vel", "attackers_pos", "attackers_vel", "attackers_body", "keeper_pos", "keeper_vel")


def trajectory(seed, trials=4, noise=True, warmup=0, policy_seed=99):
    """Concatenated state() arrays of every cycle of `trials` trials (default keeper, random ball actions)."""
    g = HFOGame(offense=3, seed=seed, noise=noise)
    rng = np.random.default_rng(policy_seed)
    for _ in range(warmup):           # other trials first: the reset(seed) below must not depend on them
        g.reset()
        while not g.done:
            g.step([int(rng.integers(4)) for _ in g.deciders()])
    rows = []
    g.cycle_hook = lambda game: rows.append(np.concatenate([game.state()[k].ravel() for k in KEYS]))
    statuses = []
    rng = np.random.default_rng(policy_seed)
    for t in range(trials):
        if t == 0:
            g.reset(seed)
        else:
            g.reset()
        while not g.done:
            g.step([int(rng.integers(4)) for _ in g.deciders()])
        statuses.append((g.status, g.episode_cycles))
    return np.array(rows), statuses


@pytest.mark.parametrize("noise", [True, False])
def test_same_seed_identical_bit_for_bit(noise):
    a, sa = trajectory(5, noise=noise)
    b, sb = trajectory(5, noise=noise, warmup=3)
    assert sa == sb
    assert a.shape == b.shape and a.shape[0] > 20
    assert a.tobytes() == b.tobytes()


@pytest.mark.parametrize("noise", [True, False])
def test_different_seeds_differ(noise):
    a, _ = trajectory(5, noise=noise)
    b, _ = trajectory(6, noise=noise)
    n = min(len(a), len(b))
    assert not np.array_equal(a[:n], b[:n])


def test_noise_changes_the_trajectory():
    a, _ = trajectory(5, noise=False)
    b, _ = trajectory(5, noise=True)
    n = min(len(a), len(b))
    assert not np.array_equal(a[:n], b[:n])
    # the reset itself draws the same positions: the first cycle starts from the same place
    assert np.allclose(a[0, :2], b[0, :2], atol=0.2)
