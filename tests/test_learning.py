"""Learning checks on a deterministic 5-state chain MDP with values known by value iteration.

Chain: states 0..4, actions LEFT = 0 / RIGHT = 1; LEFT from 0 stays at 0; RIGHT from 4 ends
the episode with reward +1; every other reward is 0; gamma = 0.9.

* Watkins Q(lambda) is off-policy: with plenty of exploration it must reach Q* (the fixed
  point of the Bellman optimality operator) -- in a deterministic MDP with constant alpha the
  fixed point is exact, so the tolerance is tight.
* SARSA(lambda) with a fixed epsilon converges to the values of the epsilon-greedy policy it
  follows: the fixed point of T Q(s,a) = r + gamma * [(1 - eps) max_b Q(s',b) + eps * mean_b Q(s',b)]
  (the uniform random pick includes the greedy action).  Its estimates keep fluctuating with
  the policy's randomness, so it runs with a smaller alpha and a looser tolerance, and its
  greedy policy must be optimal (always RIGHT).
"""

import numpy as np
import pytest

from learners import QLambda, SarsaLambda, Tabular

N, GAMMA = 5, 0.9


def _step(s, a):
    """-> (next state or None when terminal, reward)."""
    if a == 1:
        return (None, 1.0) if s == N - 1 else (s + 1, 0.0)
    return max(s - 1, 0), 0.0


def _fixed_point(eps):
    """Value iteration of the eps-greedy Bellman operator (eps = 0: optimality operator)."""
    q = np.zeros((N, 2))
    for _ in range(2000):
        new = np.empty_like(q)
        for s in range(N):
            for a in range(2):
                s2, r = _step(s, a)
                v = 0.0 if s2 is None else (1 - eps) * q[s2].max() + eps * q[s2].mean()
                new[s, a] = r + GAMMA * v
        q = new
    return q


def _train(agent, episodes, seed):
    rep = Tabular()
    env_rng = np.random.default_rng(seed)
    for _ in range(episodes):
        agent.begin_episode()
        s = int(env_rng.integers(N))
        st = rep.encode(s)
        a = agent.act(st)
        for _ in range(60):
            s2, r = _step(s, a)
            if s2 is None:
                agent.update_terminal(st, a, r)
                break
            st2 = rep.encode(s2)
            a2 = agent.act(st2)
            agent.update(st, a, r, st2, a2)
            s, st, a = s2, st2, a2
    return np.array([agent.q_values(rep.encode(s)) for s in range(N)])


def test_optimal_values_by_hand():
    q = _fixed_point(0.0)
    assert q[:, 1] == pytest.approx([0.9 ** 4, 0.9 ** 3, 0.9 ** 2, 0.9, 1.0], abs=1e-12)
    assert q[0, 0] == pytest.approx(0.9 ** 5, abs=1e-12)  # LEFT at 0 stays, then the optimal path


@pytest.mark.parametrize("seed", [0, 1])
def test_q_lambda_reaches_q_star(seed):
    agent = QLambda(2, Tabular(), alpha=0.2, gamma=GAMMA, lam=0.9, epsilon=0.5, rng=np.random.default_rng(seed))
    q = _train(agent, 1500, seed + 100)
    np.testing.assert_allclose(q, _fixed_point(0.0), atol=1e-3)


@pytest.mark.parametrize("seed", [0, 1])
def test_sarsa_lambda_reaches_its_epsilon_greedy_values(seed):
    eps = 0.3
    agent = SarsaLambda(2, Tabular(), alpha=0.02, gamma=GAMMA, lam=0.5, epsilon=eps,
                        rng=np.random.default_rng(seed))
    q = _train(agent, 4000, seed + 200)
    target, q_star = _fixed_point(eps), _fixed_point(0.0)
    # constant-alpha SARSA keeps a residual noise of about 0.01-0.02 here; 0.04 leaves margin
    assert np.abs(q - target).max() < 0.04
    # the eps-greedy values differ from Q* by far more than that, and SARSA found them, not Q*
    assert np.abs(q_star - target).max() > 0.09
    assert np.abs(q - target).mean() < 0.3 * np.abs(q - q_star).mean()
    assert np.all(q[:, 1] > q[:, 0])  # greedy policy: always RIGHT
