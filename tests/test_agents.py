"""SARSA(lambda) / Q(lambda): hand-worked updates, traces, exploration, counters, set_q, persistence."""

import numpy as np
import pytest

from hfo_sim.domains import HFO_REFERENCE_EXPLORE, HFO_REFERENCE_TIE_ORDER
from learners import OneDTiles, QLambda, SarsaLambda, Tabular, TileCoding, load_agent

TAB = Tabular()


def S(i):
    return TAB.encode(i)


def _agent(cls=SarsaLambda, n_actions=2, seed=0, **kw):
    return cls(n_actions, TAB, rng=np.random.default_rng(seed), **kw)


def _prime(agent):
    """Q(0,0)=0.5, Q(1,1)=0.2, Q(2,0)=-0.4, Q(2,1)=-0.5, Q(3,1)=1.0, all else 0; three updates
    leave three traced pairs.

    alpha = 0.1, gamma = 0.9, lambda = 0.9 (gamma*lambda = 0.81)
    1) update(0,0 -> 1,1, r=0):  d1 = 0 + 0.9*0.2 - 0.5 = -0.32
       Q(0,0) = 0.5 + 0.1*(-0.32)*1 = 0.468                 ; e(0,0) = 0.81
    2) update(1,1 -> 2,0, r=0.5): d2 = 0.5 + 0.9*(-0.4) - 0.2 = -0.06
       Q(0,0) = 0.468 + 0.1*(-0.06)*0.81 = 0.46314 ; Q(1,1) = 0.2 - 0.006 = 0.194
       e(0,0) = 0.6561, e(1,1) = 0.81
    3) update(2,0 -> 3,1, r=0, k=2): gamma**2 = 0.81, d3 = 0 + 0.81*1.0 - (-0.4) = 1.21
       Q(0,0) = 0.46314 + 0.1*1.21*0.6561 = 0.5425281 ; Q(1,1) = 0.194 + 0.1*1.21*0.81 = 0.29201
       Q(2,0) = -0.4 + 0.121 = -0.279 ; decay gamma**2*lambda = 0.729:
       e(0,0) = 0.4782969, e(1,1) = 0.59049, e(2,0) = 0.729
    (Q(lambda) gives the same numbers: every next action here is greedy in its state, so the
    max-targets equal the SARSA targets and no trace is cut.)
    """
    for s, a, v in ((0, 0, 0.5), (1, 1, 0.2), (2, 0, -0.4), (2, 1, -0.5), (3, 1, 1.0)):
        agent.set_q(S(s), a, v)
    agent.begin_episode()
    agent.update(S(0), 0, 0.0, S(1), 1)
    agent.update(S(1), 1, 0.5, S(2), 0)
    agent.update(S(2), 0, 0.0, S(3), 1, k=2)


def test_prime_values_by_hand():
    for cls in (SarsaLambda, QLambda):
        ag = _agent(cls)
        _prime(ag)
        assert ag.q_values(S(0))[0] == pytest.approx(0.5425281, abs=1e-12)
        assert ag.q_values(S(1))[1] == pytest.approx(0.29201, abs=1e-12)
        assert ag.q_values(S(2))[0] == pytest.approx(-0.279, abs=1e-12)
        assert ag.trace(S(0), 0) == pytest.approx(0.4782969, abs=1e-12)
        assert ag.trace(S(1), 1) == pytest.approx(0.59049, abs=1e-12)
        assert ag.trace(S(2), 0) == pytest.approx(0.729, abs=1e-12)
        assert ag.n_traced == 3


def test_sarsa_step_with_three_traced_pairs():
    ag = _agent(SarsaLambda)
    _prime(ag)
    # 4) update(3,1 -> 0,1): SARSA target Q(0,1) = 0 (a' = 1 is not greedy; SARSA ignores that)
    #    with r = 1.5: d4 = 1.5 + 0.9*0 - 1.0 = 0.5
    ag.update(S(3), 1, 1.5, S(0), 1)
    d4 = 1.5 + 0.9 * 0.0 - 1.0
    assert ag.q_values(S(0))[0] == pytest.approx(0.5425281 + 0.1 * d4 * 0.4782969, abs=1e-12)  # 0.566442945
    assert ag.q_values(S(1))[1] == pytest.approx(0.29201 + 0.1 * d4 * 0.59049, abs=1e-12)      # 0.3215345
    assert ag.q_values(S(2))[0] == pytest.approx(-0.279 + 0.1 * d4 * 0.729, abs=1e-12)         # -0.24255
    assert ag.q_values(S(3))[1] == pytest.approx(1.0 + 0.1 * d4, abs=1e-12)                    # 1.05
    assert ag.q_values(S(0))[0] == pytest.approx(0.566442945, abs=1e-12)
    assert ag.trace(S(3), 1) == pytest.approx(0.81, abs=1e-12)
    assert ag.trace(S(0), 0) == pytest.approx(0.4782969 * 0.81, abs=1e-12)


def test_q_lambda_step_with_three_traced_pairs_and_cut():
    ag = _agent(QLambda)
    _prime(ag)
    # 4) update(3,1 -> 0,1, r=1.5): Q target max_b Q(0,b) = Q(0,0) = 0.5425281
    #    d4 = 1.5 + 0.9*0.5425281 - 1.0 = 0.98827529 ; a' = 1 is exploratory -> traces cut
    ag.update(S(3), 1, 1.5, S(0), 1)
    d4 = 1.5 + 0.9 * 0.5425281 - 1.0
    assert d4 == pytest.approx(0.98827529, abs=1e-12)
    assert ag.q_values(S(0))[0] == pytest.approx(0.5425281 + 0.1 * d4 * 0.4782969, abs=1e-12)
    assert ag.q_values(S(1))[1] == pytest.approx(0.29201 + 0.1 * d4 * 0.59049, abs=1e-12)
    assert ag.q_values(S(2))[0] == pytest.approx(-0.279 + 0.1 * d4 * 0.729, abs=1e-12)
    assert ag.q_values(S(3))[1] == pytest.approx(1.0 + 0.1 * d4, abs=1e-12)
    assert ag.n_traced == 0
    # the next update touches only its own pair: the cut pairs keep their values
    before = {s: ag.q_values(S(s)) for s in range(4)}
    ag.update(S(0), 1, 1.0, S(3), 1)  # d = 1 + 0.9*1.0988... - 0
    d5 = 1.0 + 0.9 * (1.0 + 0.1 * d4) - 0.0
    assert ag.q_values(S(0))[1] == pytest.approx(0.1 * d5, abs=1e-12)
    for s in (1, 2, 3):
        np.testing.assert_array_equal(ag.q_values(S(s)), before[s])


def test_q_lambda_keeps_traces_after_greedy_tie():
    ag = _agent(QLambda)
    ag.begin_episode()
    ag.update(S(0), 0, 0.0, S(1), 1)  # Q(1,.) = (0, 0): a' = 1 ties the max -> greedy, traces kept
    assert ag.trace(S(0), 0) == pytest.approx(0.81)


def test_accumulating_trace_and_terminal():
    ag = _agent(SarsaLambda)
    ag.begin_episode()
    ag.update(S(0), 0, 0.0, S(0), 0)
    ag.update(S(0), 0, 0.0, S(1), 0)
    assert ag.trace(S(0), 0) == pytest.approx((0.81 + 1.0) * 0.81, abs=1e-12)
    ag.set_q(S(1), 0, 0.3)
    ag.update_terminal(S(1), 0, -1.0, k=5)
    # d = -1 - 0.3 = -1.3 (k does not enter the terminal delta); e(1,0) = 1
    assert ag.q_values(S(1))[0] == pytest.approx(0.3 - 0.13, abs=1e-12)
    assert ag.n_traced == 0


def test_trace_threshold_drops_small_traces():
    ag = _agent(SarsaLambda, gamma=0.1, lam=0.1, trace_threshold=1e-3)
    ag.begin_episode()
    ag.update(S(0), 0, 0.0, S(1), 0)   # e(0,0) = 0.01
    ag.update(S(1), 0, 0.0, S(2), 0)   # e(0,0) = 1e-4 < 1e-3 -> dropped ; e(1,0) = 0.01
    assert ag.n_traced == 1 and ag.trace(S(0), 0) == 0.0


def test_linear_update_moves_q_by_alpha_delta():
    rep = TileCoding(3, n_tilings=8)
    ag = SarsaLambda(4, rep, rng=np.random.default_rng(1))
    s = rep.encode(np.array([0.2, -0.4, 0.9]))
    assert len(set(s.tiles)) == 8  # no collision here
    ag.begin_episode()
    ag.update_terminal(s, 2, 1.0)
    # step alpha / n_tilings per tile, 8 tiles: Q = 8 * (0.1 / 8) * 1 = 0.1
    np.testing.assert_allclose(ag.q_values(s), [0, 0, 0.1, 0], atol=1e-12)
    # a linear SARSA step with a trace: s2 shares no tile with s
    s2 = rep.encode(np.array([-0.9, 0.9, -0.9]))
    assert not set(s.tiles) & set(s2.tiles)
    ag.begin_episode()
    ag.update(s, 2, 0.0, s2, 1)   # d = 0 + 0.9*0 - 0.1 = -0.1 -> Q(s,2) = 0.1 - 0.01 = 0.09
    ag.update(s2, 1, 1.0, s, 2)   # d = 1 + 0.9*0.09 - 0 = 1.081 ; e on s's tiles = 0.81
    d = 1.0 + 0.9 * 0.09
    assert ag.q_values(s)[2] == pytest.approx(0.09 + 0.1 * d * 0.81, abs=1e-12)
    assert ag.q_values(s2)[1] == pytest.approx(0.1 * d, abs=1e-12)


def test_linear_q_lambda_trace_cut():
    rep = TileCoding(2, n_tilings=4)
    ag = QLambda(3, rep, rng=np.random.default_rng(0))
    s0, s1, s2 = (rep.encode(np.array(v)) for v in ([0.1, 0.1], [0.9, -0.9], [-0.9, 0.9]))
    ag.set_q(s1, 0, 1.0)
    ag.begin_episode()
    ag.update(s0, 2, 0.0, s1, 0)          # a' = 0 greedy in s1: 4 trace entries kept
    assert ag.n_traced == 4
    assert ag.trace(s0, 2) == pytest.approx(4 * 0.81)  # 4 tiles, each e = 0.81
    ag.update(s1, 0, 0.0, s2, 0)          # Q(s2,.) = 0 ties: greedy, kept
    assert ag.n_traced == 8
    ag.set_q(s2, 1, 0.5)
    w_s0 = ag.q_values(s0)
    ag.update(s2, 0, 0.0, s0, 1)          # a' = 1 not greedy in s0 (Q(s0,1) = 0 < Q(s0,2)): cut
    assert ag.n_traced == 0
    d = 0.0 + 0.9 * w_s0.max() - 0.0      # Q(s2,0) moves by alpha*d through its own tiles only
    assert ag.q_values(s2)[0] == pytest.approx(0.1 * d, abs=1e-12)


# ------------------------------------------------------------------ acting

def test_epsilon_greedy_and_explore_probs():
    ag = _agent(SarsaLambda, n_actions=4, epsilon=1.0, explore_probs=HFO_REFERENCE_EXPLORE)
    ag.set_q(S(0), 1, 5.0)
    counts = np.bincount([ag.act(S(0)) for _ in range(40_000)], minlength=4) / 40_000
    np.testing.assert_allclose(counts, HFO_REFERENCE_EXPLORE, atol=0.01)  # the greedy action 1 included
    ag = _agent(SarsaLambda, n_actions=4, epsilon=0.0)
    ag.set_q(S(0), 2, 0.1)
    assert all(ag.act(S(0)) == 2 for _ in range(200))
    ag = _agent(SarsaLambda, n_actions=4, epsilon=0.2, seed=5)
    ag.set_q(S(0), 3, 1.0)
    picks = np.bincount([ag.act(S(0)) for _ in range(40_000)], minlength=4) / 40_000
    np.testing.assert_allclose(picks, [0.05, 0.05, 0.05, 0.85], atol=0.01)  # uniform random pick


def test_ties_random_in_training_and_tie_order_in_evaluation():
    ag = _agent(SarsaLambda, n_actions=4, epsilon=0.0, tie_order=HFO_REFERENCE_TIE_ORDER)
    seen = {ag.act(S(9)) for _ in range(200)}
    assert seen == {0, 1, 2, 3}
    assert ag.act(S(9), explore=False) == 0          # SHOOT first
    ag.set_q(S(9), 0, -1.0)
    assert ag.act(S(9), explore=False) == 3          # then DRIBBLE
    assert ag.greedy_action(S(9), training=False) == 3
    ag.set_q(S(9), 3, -1.0)
    assert ag.act(S(9), explore=False) == 2          # then PASS_FAR
    plain = _agent(SarsaLambda, n_actions=4)
    plain.set_q(S(9), 0, -1.0)
    assert plain.act(S(9), explore=False) == 1       # default: lowest index


def test_same_seed_same_actions():
    a, b = _agent(n_actions=5, seed=11), _agent(n_actions=5, seed=11)
    assert [a.act(S(i % 3)) for i in range(300)] == [b.act(S(i % 3)) for i in range(300)]


# ------------------------------------------------------------------ counters, set_q

def test_counters():
    ag = _agent(SarsaLambda, n_actions=3)
    ag.begin_episode()
    ag.update(S(0), 2, 0.0, S(0), 1)
    ag.update(S(0), 1, 0.0, S(4), 2)
    ag.update_terminal(S(4), 2, 1.0)
    ag.set_q(S(7), 0, 3.0)
    ag.act(S(7), explore=False)
    assert [ag.m_visit(S(0), a) for a in range(3)] == [0, 1, 1]
    assert ag.n_visit(S(0)) == 2 and ag.n_visit(S(4)) == 1 and ag.m_visit(S(4), 2) == 1
    assert ag.n_visit(S(7)) == 0 and ag.m_visit(S(7), 0) == 0
    rep = OneDTiles()
    lin = SarsaLambda(4, rep, rng=np.random.default_rng(0))
    s = rep.encode(np.array([1, 0.5, -0.2, 0.1, 0.7, -0.9]))
    lin.update_terminal(s, 3, 1.0)
    lin.update_terminal(rep.encode(np.array([1, 0.5, -0.2, 0.1, 0.7, -0.9])), 3, 1.0)
    assert lin.n_visit(s) == 2 == sum(lin.m_visit(s, a) for a in range(4))


@pytest.mark.parametrize("rep", [Tabular(scale=6), OneDTiles(n_dims=3), TileCoding(3, n_tilings=8),
                                 TileCoding(3, n_tilings=8, memory_size=8)])  # the last one collides
def test_set_q_then_q_values(rep):
    ag = QLambda(4, rep, rng=np.random.default_rng(2))
    rng = np.random.default_rng(4)
    states = [rep.encode(rng.uniform(-1, 1, 3)) for _ in range(6)]
    for s in states:
        ag.begin_episode()
        ag.update_terminal(s, int(rng.integers(4)), float(rng.normal()))
    for s in states:
        for a in range(4):
            v = float(rng.normal())
            ag.set_q(s, a, v)
            assert abs(ag.q_values(s)[a] - v) <= 1e-12
    q = ag.q_values(states[0])
    q[:] = 99.0
    assert not np.any(ag.q_values(states[0]) == 99.0)  # a fresh array


# ------------------------------------------------------------------ bad input

@pytest.mark.parametrize("kw, msg", [
    ({"alpha": 0.0}, r"alpha must be in \(0, 1\]"), ({"alpha": 1.5}, r"alpha"),
    ({"epsilon": -0.1}, r"epsilon must be in \[0, 1\]"), ({"lam": 1.1}, r"lam must be in \[0, 1\]"),
    ({"gamma": -0.01}, r"gamma must be in \[0, 1\]"),
    ({"explore_probs": (0.5, 0.6)}, "explore_probs"), ({"explore_probs": (0.5, 0.25, 0.25)}, "explore_probs"),
    ({"tie_order": (0, 0)}, "tie_order"), ({"trace_threshold": 2.0}, "trace_threshold"),
])
def test_bad_parameters(kw, msg):
    with pytest.raises(ValueError, match=msg):
        _agent(**kw)


def test_bad_types_and_actions():
    with pytest.raises(TypeError, match="rng"):
        SarsaLambda(2, TAB, rng=None)
    with pytest.raises(TypeError, match="rep"):
        SarsaLambda(2, object(), rng=np.random.default_rng(0))
    with pytest.raises(ValueError, match="n_actions"):
        SarsaLambda(0, TAB, rng=np.random.default_rng(0))
    ag = _agent()
    with pytest.raises(ValueError, match=r"a must be an action in 0..1"):
        ag.update(S(0), 2, 0.0, S(1), 0)
    with pytest.raises(ValueError, match="a_next"):
        ag.update(S(0), 0, 0.0, S(1), -1)
    with pytest.raises(ValueError, match="k must be"):
        ag.update(S(0), 0, 0.0, S(1), 0, k=0)
    with pytest.raises(ValueError, match="value must be finite"):
        ag.set_q(S(0), 0, float("nan"))


# ------------------------------------------------------------------ persistence

def _train(agent, rep, obs_fn, rng, episodes=30, length=8):
    for _ in range(episodes):
        agent.begin_episode()
        s = rep.encode(obs_fn(rng))
        a = agent.act(s)
        for _ in range(length):
            s2 = rep.encode(obs_fn(rng))
            a2 = agent.act(s2)
            agent.update(s, a, float(rng.normal()), s2, a2, k=int(rng.integers(1, 4)))
            s, a = s2, a2
        agent.update_terminal(s, a, float(rng.choice([-1.0, 1.0])))


@pytest.mark.parametrize("cls, rep, obs_fn", [
    (SarsaLambda, OneDTiles(), lambda r: np.r_[1.0, r.uniform(-1, 1, 5)]),
    (QLambda, TileCoding(4, n_tilings=4, memory_size=512), lambda r: r.uniform(-1, 1, 4)),
    (SarsaLambda, Tabular(scale=6), lambda r: r.integers(-2, 3, 4) / 6.0),
    (QLambda, Tabular(), lambda r: int(r.integers(0, 6))),
])
def test_save_load_round_trip_acts_identically(tmp_path, cls, rep, obs_fn):
    rng = np.random.default_rng(8)
    ag = cls(4, rep, explore_probs=HFO_REFERENCE_EXPLORE, tie_order=HFO_REFERENCE_TIE_ORDER,
             rng=np.random.default_rng(9))
    _train(ag, rep, obs_fn, rng)
    path = ag.save(tmp_path / "agent")
    assert path.endswith(".npz")
    with np.load(path, allow_pickle=False) as z:
        assert str(z["algorithm"]) == cls.algorithm
    back = load_agent(path)
    assert type(back) is cls and back.params == ag.params and back.rep.spec == rep.spec
    probe = [rep.encode(obs_fn(rng)) for _ in range(40)]
    for s in probe:
        np.testing.assert_array_equal(back.q_values(s), ag.q_values(s))
        assert [back.m_visit(s, a) for a in range(4)] == [ag.m_visit(s, a) for a in range(4)]
        assert back.n_visit(s) == ag.n_visit(s)
    assert [back.act(s) for s in probe * 5] == [ag.act(s) for s in probe * 5]
    assert [back.act(s, explore=False) for s in probe] == [ag.act(s, explore=False) for s in probe]
    assert cls.load(path, rng=np.random.default_rng(1)).rng is not ag.rng


def test_load_errors(tmp_path):
    ag = _agent()
    path = ag.save(tmp_path / "a.npz")
    with np.load(path) as z:
        fields = {k: z[k] for k in z.files}
    bad = dict(fields, format=np.array("something.else"))
    np.savez(tmp_path / "f.npz", **bad)
    with pytest.raises(ValueError, match="format 'something.else'"):
        load_agent(tmp_path / "f.npz")
    np.savez(tmp_path / "v.npz", **dict(fields, version=np.int64(7)))
    with pytest.raises(ValueError, match="version 7"):
        load_agent(tmp_path / "v.npz")
    np.savez(tmp_path / "m.npz", **{k: v for k, v in fields.items() if k != "q_rows"})
    with pytest.raises(ValueError, match="missing field 'q_rows'"):
        load_agent(tmp_path / "m.npz")
    (tmp_path / "junk.npz").write_bytes(b"not a zip")
    with pytest.raises(ValueError, match="not an .npz archive") as err:
        load_agent(tmp_path / "junk.npz")
    assert "pickle" not in str(err.value)
    np.savez(tmp_path / "p.npz", **dict(fields, params=np.array('{"alpha": 7}')))
    with pytest.raises(ValueError, match="bad saved parameters"):
        load_agent(tmp_path / "p.npz")
    with pytest.raises(ValueError, match="not a QLambda"):
        QLambda.load(path)


@pytest.mark.parametrize("cls, rep, obs_fn", [
    (SarsaLambda, OneDTiles(), lambda r: np.r_[1.0, r.uniform(-1, 1, 5)]),
    (QLambda, TileCoding(4, n_tilings=4, memory_size=512), lambda r: r.uniform(-1, 1, 4)),
])
def test_state_dict_round_trips_without_a_file_and_is_a_snapshot(cls, rep, obs_fn):
    from learners import from_state_dict

    rng = np.random.default_rng(3)
    ag = cls(4, rep, rng=np.random.default_rng(4))
    _train(ag, rep, obs_fn, rng)
    state = ag.state_dict()
    probe = [rep.encode(obs_fn(rng)) for _ in range(30)]
    before = [ag.q_values(s).tolist() for s in probe]
    back = cls.from_state_dict(state)
    assert type(from_state_dict(state)) is cls
    _train(ag, rep, obs_fn, rng, episodes=5)                   # the original learns on; the snapshot does not
    assert [back.q_values(s).tolist() for s in probe] == before
    assert [back.n_visit(s) for s in probe] == [cls.from_state_dict(state).n_visit(s) for s in probe]
    other = QLambda if cls is SarsaLambda else SarsaLambda
    with pytest.raises(ValueError, match=f"not a {other.__name__}"):
        other.from_state_dict(state)
