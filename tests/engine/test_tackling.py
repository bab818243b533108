"""A tackling player as the other agents' world models see it (hfo_sim.engine.world.is_tackling).

rcssserver's fullstate (protocol 13+) flags a player ``t`` while its tackle freeze lasts, and
librcsc's PlayerObject::isTackling holds for those cycles. Every librcsc / agent2d rule that
reads it is checked here on hand-made scenes: existKickableOpponent skips the player, the
intercept table adds librcsc's tackle penalty, the shoot generator skips it (and is 5 steps
more lenient in opponentCanReach), the dribble generator gives it a bonus of -5, the kick
table lets it interfere only by collision, and Body_HoldBall2008 ignores it.
"""

import numpy as np
import pytest

from hfo_sim.engine import dribble_generator as DG
from hfo_sim.engine import intercept as I
from hfo_sim.engine import kick_table as KT
from hfo_sim.engine import kicking as KK
from hfo_sim.engine import params as P
from hfo_sim.engine import server
from hfo_sim.engine import shoot as SH
from hfo_sim.engine import world
from hfo_sim.engine.player_type import cycles_to_reach_distance
from hfo_sim.engine.state import CMD_TACKLE, Batch


def field(n_off, n_def, players, ball, ball_vel=(0.0, 0.0)):
    """Players (x, y, body) in slot order (attackers, then the goalie and defenders), noise off."""
    b = Batch(1, n_off, n_def, noise=False)
    pl = b.players[0]
    for k, (x, y, body) in enumerate(players):
        pl[k]["x"], pl[k]["y"], pl[k]["body"] = x, y, body
    b.ball[0]["x"], b.ball[0]["y"] = ball
    b.ball[0]["vx"], b.ball[0]["vy"] = ball_vel
    b.game[0]["prev_bx"], b.game[0]["prev_by"] = ball
    return b, b.field(0)


def freeze(b, k, left=P.TACKLE_CYCLES - 1):
    """Player k as the cycle after its tackle shows it: ``left`` cycles of the freeze to go."""
    b.players[0, k]["tackle_cycles"] = left


def test_the_flag_lasts_the_freeze_and_the_penalty_counts_down():
    # the goalie tackles (the ball far away: the tackle fails, the freeze starts all the same)
    b, f = field(1, 1, [(10.0, -20.0, 0.0), (40.0, 0.0, 180.0)], (20.0, 10.0))
    g = b.players[0, 1]
    g["cmd"], g["cmd_a"], g["cmd_b"] = CMD_TACKLE, 0.0, 0.0
    seen = []
    for _ in range(P.TACKLE_CYCLES + 1):
        server.server_cycle(f)
        q = f.pl[1]
        seen.append((world.is_tackling(q), world.tackle_penalty(q)))
    # librcsc: tackleCount 0, 1, ..., 8 while the fullstate shows the flag (freeze 9 .. 1),
    # penalty max(0, tackle_cycles(10) - tackleCount - 2) = 8 .. 0; then the flag is gone
    assert seen == [(True, 8 - c) for c in range(9)] + [(False, 0), (False, 0)]


def test_a_tackling_opponent_is_not_a_kickable_opponent():
    # the goalie 0.8 m from the ball; a second defender 2 m from it
    players = [(5.0, 0.0, 0.0), (10.0, 0.0, 180.0), (11.2, 1.6, 180.0)]
    b, f = field(1, 2, players, (10.8, 0.0))
    assert world.exist_kickable_opponent(f, 0)
    freeze(b, 1)
    # check_player_kickable skips it and answers for the next one from the ball (2 m away)
    assert not world.exist_kickable_opponent(f, 0)
    b.players[0, 2]["x"], b.players[0, 2]["y"] = 11.5, 0.0         # now 0.7 m from the ball
    assert world.exist_kickable_opponent(f, 0)
    # the same rule for teammates
    b, f = field(2, 1, [(5.0, 0.0, 0.0), (10.0, 0.0, 0.0), (40.0, 0.0, 180.0)], (10.8, 0.0))
    assert world.exist_kickable_teammate(f, 0)
    freeze(b, 1)
    assert not world.exist_kickable_teammate(f, 0)


def test_intercept_table_adds_the_tackle_penalty():
    # the goalie faces a ball rolling at it along its body line: no turn; at cycle c the ball
    # is d_c away and the goalie needs cyclesToReachDistance(d_c - 1.085) dashes, plus the
    # penalty p, and cannot reach before cycle p (PlayerIntercept::predict, canReachAfterDash)
    b, f = field(1, 1, [(0.0, -20.0, 90.0), (25.0, 0.0, 180.0)], (20.0, 0.0), (0.3, 0.0))

    def expected(p):
        for c in range(p, 30):
            d = 5.0 - 0.3 * (1.0 - P.BALL_DECAY ** c) / (1.0 - P.BALL_DECAY)
            if cycles_to_reach_distance(d - P.KICKABLE_AREA) + p <= c:
                return c
        raise AssertionError("no reach within the ball cache")

    r0 = I.opponent_reach_cycle(f, 0)
    assert r0 == expected(0) == 4      # at cycle 4 the ball is 3.90 m away: 2.82 m to run, 4 dashes (3.35 m)
    for left in (9, 5, 1):
        freeze(b, 1, left)
        assert I.opponent_reach_cycle(f, 0) == expected(max(0, left - 1))
    assert expected(8) > expected(4) > r0
    freeze(b, 1, 0)
    assert I.opponent_reach_cycle(f, 0) == r0


def test_shoot_generator_skips_a_tackling_goalie():
    def n_courses(tackling, goalie=True):
        b, f = field(1, 1 if goalie else 0, [(40.0, 0.0, 0.0)] + ([(51.0, 0.0, 180.0)] if goalie else []),
                     (40.6, 0.0))
        if tackling:
            freeze(b, 1)
        buf = SH.new_course_buffer()
        return SH.shoot_courses(f, 0, False, buf)
    blocked = n_courses(False)
    assert n_courses(True) == n_courses(False, goalie=False) > blocked


def test_opponent_can_reach_is_five_steps_more_lenient_for_a_tackling_opponent():
    # a shot along +x from (30.6, 0) at 2.5 m/cycle passes (37.66, 0) at cycle 3; a field
    # defender at (38, 2) facing the line is 2.03 m from it: 2.03 - 0.8 x 1.085 = 1.16 m is
    # 2 dashes, no turn, and 2 <= 3 - 1 reaches. Tackling, it needs 2 <= 3 - 6, and later
    # cycles only take the ball farther away.
    b, f = field(1, 2, [(30.0, 0.0, 0.0), (52.0, 30.0, 180.0), (38.0, 2.0, -90.0)], (30.6, 0.0))
    courses = SH.new_course_buffer()
    assert SH.create_shoot(f, 0, 30.6, 0.0, 52.5, 0.0, 2.5, 0.0, 21.9, courses, 0, np.array([2]), 0)
    assert SH.opponent_can_reach(f, 0, 2, 30.6, 0.0, courses, 0)
    freeze(b, 2)
    assert not SH.opponent_can_reach(f, 0, 2, 30.6, 0.0, courses, 0)


def test_dribble_generator_gives_a_tackling_opponent_minus_five():
    # the goalie 3 m from a trap point 6 cycles away, facing it: it reaches in time
    b, f = field(1, 1, [(40.0, 0.0, 0.0), (47.0, 3.0, -90.0)], (40.6, 0.0))
    opp = np.array([1])
    assert not DG.check_opponent(f, 0, 40.6, 0.0, 47.0, 0.0, 6, opp, 1)
    freeze(b, 1)
    assert DG.check_opponent(f, 0, 40.6, 0.0, 47.0, 0.0, 6, opp, 1)
    # a trap point within its control area still fails (it need not move)
    assert not DG.check_opponent(f, 0, 40.6, 0.0, 47.0, 2.0, 6, opp, 1)


def test_kick_table_tackling_opponent_interferes_only_by_collision():
    b, f = field(1, 1, [(0.0, 0.0, 0.0), (1.5, 0.0, 180.0)], (0.5, 0.0))
    opp = np.array([1])
    assert KT._check_interfere_at(f, opp, 1, 0.8, 0.0) & KT.KICKABLE       # 0.7 m from its next position
    freeze(b, 1)
    assert not KT._check_interfere_at(f, opp, 1, 0.8, 0.0) & KT.KICKABLE
    assert KT._check_interfere_at(f, opp, 1, 1.2, 0.0) & KT.KICKABLE       # 0.3 < 0.385 m: a collision


def test_hold_ball_ignores_a_tackling_opponent():
    b, f = field(1, 1, [(0.0, 0.0, 0.0), (1.6, 0.0, 180.0)], (0.5, 0.0))
    opp = np.array([1])
    near = KK._evaluate_keep_point(f, 0, opp, 1, 0.7, 0.0)
    assert near < KK.HOLD_DEFAULT_SCORE
    freeze(b, 1)
    assert KK._evaluate_keep_point(f, 0, opp, 1, 0.7, 0.0) == pytest.approx(KK.HOLD_DEFAULT_SCORE)
