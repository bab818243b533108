"""Attacker behaviours (SPEC section 2): intercept, formation, and the ball macro-actions against the default keeper.

The bars are measured on 50 seeded scenes each, with generous but meaningful thresholds.
"""

import math

import numpy as np
import pytest

from hfo_sim.attackers import formation_slots, intercept
from hfo_sim.constants import Action, Status
from hfo_sim.game import HFOGame
from scripted_keeper.base import Move
from tests.keeper_fixtures import StillKeeper


def test_intercept_still_ball_hand_value():
    # still ball 5 m away: reach 0.885 + 1.0 t >= 5  ->  t = 5
    assert intercept(10.0, 0.0, 0.0, 0.0, 5.0, 0.0) == (5, 10.0, 0.0)
    assert intercept(10.0, 0.0, 0.0, 0.0, 9.5, 0.0)[0] == 0


def test_intercept_rolling_ball_uses_decay():
    # ball rolling away at 1.0 from a player 3 m behind: positions 1, 1.94, 2.8236, ... after t cycles
    t, x, y = intercept(13.0, 0.0, 1.0, 0.0, 10.0, 0.0)
    expected_x = 13.0 + (1 - 0.94 ** t) / 0.06
    assert x == pytest.approx(expected_x)
    assert abs(x - 10.0) <= 0.885 + t + 1e-9
    assert abs(13.0 + (1 - 0.94 ** (t - 1)) / 0.06 - 10.0) > 0.885 + (t - 1)


def test_formation_spread_and_clear_of_ball():
    rng = np.random.default_rng(0)
    balls = [(5.0, 0.0), (30.0, 25.0), (48.0, -10.0), (51.0, 0.0), (0.0, -34.0), (52.5, 34.0)]
    balls += [(rng.uniform(0, 52.5), rng.uniform(-34, 34)) for _ in range(300)]
    worst_ball = worst_pair = math.inf
    for ball in balls:
        slots = formation_slots(*ball)
        assert len(slots) == 3
        for sx, sy in slots:
            assert 0.0 <= sx <= 52.5 and abs(sy) <= 20.0 + 1e-9
            worst_ball = min(worst_ball, math.hypot(sx - min(ball[0], 52.5), sy - max(min(ball[1], 34), -34)))
        for a in range(3):
            for b in range(a + 1, 3):
                worst_pair = min(worst_pair, math.dist(slots[a], slots[b]))
    assert worst_ball >= 6.0 - 1e-9
    assert worst_pair >= 6.0 - 1e-9


def test_move_not_bunched():
    """While a teammate holds the ball, off-ball attackers stay apart."""
    g = HFOGame(offense=4, seed=0)
    rng = np.random.default_rng(1)
    close = total = 0
    for _ in range(20):
        g.reset()
        while not g.done:
            d = g.deciders()
            if d and g.episode_cycles > 10:
                s = g.state()["attackers_pos"]
                off = [i for i in range(4) if i not in d]
                for a in range(len(off)):
                    for b in range(a + 1, len(off)):
                        total += 1
                        close += math.dist(s[off[a]], s[off[b]]) < 3.0
            g.step([int(rng.integers(4)) for _ in d])
    assert total > 30
    assert close / total < 0.1


def test_free_ball_is_chased_by_the_nearest():
    g = HFOGame(offense=3, keeper=StillKeeper())
    g.set_scene((20.0, 0.0), attackers_pos=[(17.0, 0.0), (30.0, 10.0), (5.0, -20.0)])
    g._run_to_decision()        # MOVE cycles from this scene, as reset() runs them
    assert g.deciders() == [0] and g.episode_cycles <= 3


def shot_outcomes(dist_lo, dist_hi, n=50, seed=0):
    g = HFOGame(offense=1, seed=seed)
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        d = rng.uniform(dist_lo, dist_hi)
        a = rng.uniform(-0.6, 0.6)
        bx, by = 52.5 - d * math.cos(a), d * math.sin(a)
        g.set_scene((bx, by), attackers_pos=[(bx - 0.6, by)])
        g.step([Action.SHOOT])
        out.append(g.status if g.done else None)
    return out


def test_shots_beat_the_keeper_from_close_range():
    out = shot_outcomes(6.0, 12.0)
    assert sum(s is Status.GOAL for s in out) / len(out) >= 0.7


def test_shots_from_40m_mostly_fail():
    out = shot_outcomes(38.0, 42.0)
    assert sum(s is Status.GOAL for s in out) / len(out) <= 0.2


def pass_success(action, n=50, seed=0):
    g = HFOGame(offense=3, seed=seed)
    rng = np.random.default_rng(seed)
    ok = 0
    for _ in range(n):
        bx, by = rng.uniform(10, 30), rng.uniform(-15, 15)
        mates = [(bx + rng.uniform(-10, 10), by + rng.uniform(-15, 15)) for _ in range(2)]
        g.set_scene((bx, by), attackers_pos=[(bx - 0.6, by), *mates])
        d = [math.dist(m, (bx, by)) for m in mates]
        receiver = 1 + (int(np.argmin(d)) if action is Action.PASS_NEAR else int(np.argmax(d)))
        g.step([action])
        ok += (not g.done) and receiver in g.deciders()
    return ok / n


@pytest.mark.parametrize("action, bar", [(Action.PASS_NEAR, 0.8), (Action.PASS_FAR, 0.6)])
def test_passes_reach_the_teammate(action, bar):
    assert pass_success(action) >= bar


def test_dribble_advances_and_keeps_the_ball():
    g = HFOGame(offense=1, seed=0)
    rng = np.random.default_rng(3)
    kept = 0
    gains = []
    for _ in range(50):
        bx, by = rng.uniform(10, 35), rng.uniform(-20, 20)
        g.set_scene((bx, by), attackers_pos=[(bx - 0.6, by)])
        d0 = math.hypot(52.5 - bx, by)
        g.step([Action.DRIBBLE])
        if not g.done and g.deciders() == [0]:
            kept += 1
            s = g.state()["ball_pos"]
            gains.append(d0 - math.hypot(52.5 - s[0], s[1]))
    assert kept >= 45
    assert 1.5 <= np.median(gains) <= 6.0


def test_intercept_all_matches_intercept():
    rng = np.random.default_rng(5)
    from hfo_sim.attackers import intercept_all
    for _ in range(200):
        b = rng.uniform([0, -34, -3, -3], [52.5, 34, 3, 3])
        px = rng.uniform(0, 52.5, 4).tolist()
        py = rng.uniform(-34, 34, 4).tolist()
        got = intercept_all(*b, px, py, 4)
        assert got == [intercept(*b, px[i], py[i]) for i in range(4)]


def test_chaser_pruning_matches_the_full_rule():
    from hfo_sim.attackers import INTERCEPT_CLOSE, _chasers, intercept_lower_bound
    rng = np.random.default_rng(8)
    for k in range(2000):
        b = rng.uniform([0, -34, -3, -3], [52.5, 34, 3, 3])
        if k % 2:                                            # players near the ball too
            px = (b[0] + rng.uniform(-6, 6, 4)).tolist()
            py = (b[1] + rng.uniform(-6, 6, 4)).tolist()
        else:
            px = rng.uniform(0, 52.5, 4).tolist()
            py = rng.uniform(-34, 34, 4).tolist()
        full = [intercept(*b, px[i], py[i]) for i in range(4)]
        best = min(t[0] for t in full)
        want = [t[0] <= best or t[0] <= INTERCEPT_CLOSE for t in full]
        ts, chasers = _chasers(*b, px, py, 4)
        assert chasers == want
        for i in range(4):
            dx, dy = b[0] - px[i], b[1] - py[i]
            d = math.hypot(dx, dy)
            assert d <= 0.885 or intercept_lower_bound(d, (dx * b[2] + dy * b[3]) / d) <= full[i][0]
            if chasers[i]:
                assert ts[i] == full[i]
