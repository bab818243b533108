"""The attackers' vision: see timing, librcsc's direction counts and the neck (hfo_sim.engine.vision)."""

import numpy as np

from hfo_sim.engine import passing as PS
from hfo_sim.engine import vision as V
from hfo_sim.engine.state import (DIR_DIVS, NARROW, NORMAL, SEE_0_00, SEE_22_5, SEE_50_0, SEE_NOSYNCH, VA_NONE,
                                  VA_SYNCH, WIDE, Batch)

from tests.engine.test_passing import routes_of, scene


def field(x=0.0, y=0.0, body=0.0):
    """One attacker at (x, y) at rest, a goalie at (52, 0), the ball 0.6 m ahead of the attacker."""
    B = Batch(1, 1, 1, noise=False)
    pl = B.players[0]
    pl[0]["x"], pl[0]["y"], pl[0]["body"] = x, y, body
    pl[1]["x"], pl[1]["y"], pl[1]["body"] = 52.0, 0.0, 180.0
    B.ball[0]["x"], B.ball[0]["y"] = x + 0.6, y
    return B


def test_a_new_agent_has_seen_nothing_and_is_see_synchronised():
    """Before the first trial an HFO agent synchronises its sees (librcsc adjustSeeSynchSynchMode): a new
    field's agents start from the state that leaves at a cycle with server_time % 3 == 0."""
    B = field()
    p = B.players[0, 0]
    assert (p["dir_count"] == 10).all() and p["neck"] == 0.0
    assert p["view_width"] == NARROW and p["see_calls"] == 1 and p["see_timing"] == SEE_22_5 and p["see_till"] == 1


def test_next_see_timing_is_the_source_table():
    # SeeState::getNextTiming: 0_00 -> normal 50_0, wide 0_00, narrow lost; 50_0 -> normal 0_00, narrow 22_5;
    # 22_5 -> narrow 0_00, normal lost; not synchronised stays so
    T = V.next_see_timing
    assert (T(SEE_0_00, NORMAL), T(SEE_0_00, WIDE), T(SEE_0_00, NARROW)) == (SEE_50_0, SEE_0_00, SEE_NOSYNCH)
    assert (T(SEE_50_0, NORMAL), T(SEE_50_0, WIDE), T(SEE_50_0, NARROW)) == (SEE_0_00, SEE_50_0, SEE_22_5)
    assert (T(SEE_22_5, NORMAL), T(SEE_22_5, WIDE), T(SEE_22_5, NARROW)) == (SEE_NOSYNCH, SEE_22_5, SEE_0_00)
    assert T(SEE_NOSYNCH, NARROW) == SEE_NOSYNCH


def test_queued_next_see_cycles_is_the_source_table():
    # ActionEffector::queuedNextSeeCycles once cyclesTillNextSee is 0, every timing and width
    want = {(SEE_0_00, WIDE): 3, (SEE_0_00, NORMAL): 1, (SEE_0_00, NARROW): 3,
            (SEE_50_0, WIDE): 3, (SEE_50_0, NORMAL): 2, (SEE_50_0, NARROW): 1,
            (SEE_22_5, WIDE): 3, (SEE_22_5, NORMAL): 3, (SEE_22_5, NARROW): 1,
            (SEE_NOSYNCH, WIDE): 3, (SEE_NOSYNCH, NORMAL): 2, (SEE_NOSYNCH, NARROW): 1}
    assert {k: V._queued_next_see_cycles(*k) for k in want} == want


def test_a_synchronised_agent_changes_its_view_only_as_canChangeViewTo_allows():
    B = field()
    p = B.players[0, 0]
    p["seen_now"] = False                       # no see this cycle: no change at all
    assert V.change_view(p, WIDE, NARROW) == NARROW
    p["seen_now"] = True
    p["see_timing"] = SEE_0_00                  # narrow is illegal after a see timed 0_00
    assert V.change_view(p, NARROW, NORMAL) == NORMAL and V.change_view(p, WIDE, NORMAL) == WIDE
    p["see_timing"] = SEE_22_5                  # normal is illegal after 22_5
    assert V.change_view(p, NORMAL, NARROW) == NARROW and V.change_view(p, WIDE, NARROW) == WIDE
    p["see_timing"] = SEE_50_0
    assert V.change_view(p, NORMAL, NARROW) == NORMAL and V.change_view(p, NARROW, NORMAL) == NARROW
    p["see_timing"] = SEE_NOSYNCH               # out of synchronisation, in PlayOn: always
    p["seen_now"] = False
    assert V.change_view(p, NORMAL, NARROW) == NORMAL


def test_view_synch_keeps_one_see_a_cycle_normal_every_third():
    """From the start state, View_Synch every cycle (hand-traced through the server's counter):
    server_time 0: call 2 of 2 sees before the decision (timing 22_5 -> 0_00), so normal (interval 4);
    1: calls 3, 4: the see at 4 (0_00 -> 50_0), narrow; 2: call 2 sees (50_0 -> 22_5), narrow; and so
    on: one see per cycle, always before the decision, widths normal, narrow, narrow at the decisions,
    the face direction seen at every decision."""
    B = field()
    p = B.players[0, 0]
    widths, seen, counts = [], [], []
    for _ in range(9):
        f = B.field(0)
        V.vision_sense(f)
        seen.append(bool(p["seen_now"]))
        counts.append(int(p["dir_count"][35]))
        p["view_act"] = VA_SYNCH
        p["neck_act"] = 0
        V.vision_act(f, 0)
        widths.append(int(p["view_width"]))
    assert widths == [NORMAL, NARROW, NARROW] * 3
    assert seen == [True] * 9 and counts == [0] * 9
    assert p["see_timing"] == SEE_22_5


def test_a_second_see_in_a_cycle_or_a_missed_one_breaks_the_synchronisation():
    B = field()
    p = B.players[0, 0]
    f = B.field(0)
    V.see_arrives(f, 0, True)
    assert p["see_timing"] == SEE_0_00          # 22_5 + a narrow see
    V.see_arrives(f, 0, False)                  # SeeState::updateBySee: same cycle, again
    assert p["see_timing"] == SEE_NOSYNCH
    B = field()
    p = B.players[0, 0]
    p["see_till"] = 0
    p["see_calls"] = -100                       # no see before this decision
    V.vision_sense(B.field(0))
    assert not p["seen_now"] and p["see_timing"] == SEE_NOSYNCH   # PlayerAgent::preAction: missed see synch


def test_dir_index_is_the_source_formula():
    # WorldModel::dirCount: idx = int((deg - 0.5 + 180) / 5), truncated toward zero
    assert V.dir_index(-180.0) == 0
    assert V.dir_index(-175.4) == 0        # 4.1 / 5
    assert V.dir_index(-174.5) == 1        # 5.0 / 5
    assert V.dir_index(0.0) == 35          # 179.5 / 5 = 35.9
    assert V.dir_index(179.9) == 71
    assert V.dir_index(360.0) == 35        # normalised first


def zeroed(B):
    return list(np.flatnonzero(B.players[0, 0]["dir_count"] == 0))


def test_update_dir_count_zeroes_the_cone_hand_computed():
    """Face 0, 90-degree cone, at rest: buffer 2.5, limits -42.5 .. 42.5; the grid starts at -50
    (the slot of -45) and moves right of -42.5 to -40; the directions -40 .. 40 are zeroed, slots 27..43."""
    B = field()
    V.update_dir_count(B.field(0), 0, 0.0, 90.0)
    assert zeroed(B) == list(range(27, 44))


def test_update_dir_count_buffer_grows_after_a_move():
    """Face 0, 45-degree cone: at rest the limits are -20 .. 20 and the grid directions -20 .. 15 are
    zeroed; after a move of more than 0.5 m (speed / player_decay = 0.3 / 0.4 = 0.75) the buffer is one
    degree wider, -19 .. 19, and -20 is left out. A ball collision makes the last move invalid."""
    still = field()
    V.update_dir_count(still.field(0), 0, 0.0, 45.0)
    assert zeroed(still) == [V.dir_index(d) for d in range(-20, 16, 5)]
    moved = field()
    moved.players[0, 0]["vx"] = 0.3
    V.update_dir_count(moved.field(0), 0, 0.0, 45.0)
    assert zeroed(moved) == [V.dir_index(d) for d in range(-15, 16, 5)]
    bumped = field()
    bumped.players[0, 0]["vx"] = 0.3
    bumped.players[0, 0]["collided_ball"] = True
    V.update_dir_count(bumped.field(0), 0, 0.0, 45.0)
    assert zeroed(bumped) == zeroed(still)


def test_dir_range_count_max_sum_and_integer_mean():
    B = field()
    c = B.players[0, 0]["dir_count"]
    c[:] = 0
    # 20 degrees around 0: directions -10, -5, 0, 5 (slots 33, 34, 35, 36)
    c[33], c[34], c[35], c[36] = 1, 2, 3, 8
    assert V.dir_range_count(B.field(0), 0, 0.0, 20.0) == (8, 14, 3)


def cycle(B, act=True):
    """One cycle of the vision alone: the see messages before the decision, then no view or neck action."""
    f = B.field(0)
    V.vision_sense(f)
    seen = bool(B.players[0, 0]["seen_now"])
    count = int(B.players[0, 0]["dir_count"][35])      # the face direction 0 at the decision
    B.players[0, 0]["view_act"] = VA_NONE
    B.players[0, 0]["neck_act"] = 0
    if act:
        V.vision_act(f, 0)
    return seen, count


def test_see_timing_follows_the_server_timer_by_view_width():
    """sendVisuals is called 2, 2, 1 times before the agents think (server_time % 3 = 0, 1, 2) and once
    after; a see goes out every 2nd (narrow), 4th (normal) or 8th (wide) call. Narrow: calls 2, 4, 10,
    12 fall before a decision (cycles 0, 1, 3, 4). Normal: calls 4 and 12 (cycles 1, 4); 8 and 16 come
    after the decisions of cycles 2 and 5. Wide: only calls 8, 16 and 24, each after a decision, so the
    face direction counts 10, 10, 10, then 1, 2, 3, 1, 2, 3."""
    def unsynchronised():
        B = field()
        B.players[0, 0]["see_timing"] = SEE_NOSYNCH
        B.players[0, 0]["see_calls"] = 0
        return B
    for width, expect in ((NARROW, [True, True, False, True, True, False]),
                          (NORMAL, [False, True, False, False, True, False])):
        B = unsynchronised()
        B.players[0, 0]["view_width"] = width
        assert [cycle(B)[0] for _ in range(6)] == expect
    B = unsynchronised()
    B.players[0, 0]["view_width"] = WIDE
    out = [cycle(B) for _ in range(9)]
    assert [s for s, _ in out] == [False] * 9
    assert [c for _, c in out] == [10, 10, 10, 1, 2, 3, 1, 2, 3]
    assert B.game[0]["server_time"] == 9


def test_counts_grow_one_per_cycle_up_to_ten():
    B = field()
    B.players[0, 0]["dir_count"] = 3
    B.players[0, 0]["see_calls"] = -100               # no see for a while
    for n in range(1, 12):
        cycle(B, act=False)
        assert (B.players[0, 0]["dir_count"] == min(10, 3 + n)).all()


def test_turn_neck_is_rounded_and_clamped():
    assert V.turned_neck(0.0, 30.4) == 30.0
    assert V.turned_neck(80.0, 30.0) == 90.0
    assert V.turned_neck(-80.0, -30.0) == -90.0
    assert V.turned_neck(10.0, -25.6) == -16.0
    # the predicted neck is an AngleDeg: 90 + 176 = 266 -> -94, below -90: the moment becomes -180
    assert V.turned_neck(90.0, 176.25) == -90.0
    assert V.turned_neck(-90.0, -176.0) == 90.0


def test_scan_field_looks_where_it_has_not_looked():
    """At the centre spot, body 0, normal view: counts 0 on the left half (directions < 0), 10 on the
    right: Neck_ScanField turns the neck to the right (a face direction > 0), within the neck's reach."""
    B = field(x=0.0, y=0.0)
    p = B.players[0, 0]
    for i in range(DIR_DIVS):
        p["dir_count"][i] = 0 if i < 36 else 10
    f = B.field(0)
    moment = V.scan_field(f, 0, NORMAL, 0.0, 0.0, 0.0)
    assert moment > 0.0 and V.turned_neck(0.0, moment) > 0.0
    for i in range(DIR_DIVS):
        p["dir_count"][i] = 10 if i < 36 else 0
    moment = V.scan_field(f, 0, NORMAL, 0.0, 0.0, 0.0)
    # the first window of the largest sum: 16 directions from -135, centred at -55 - 41.25
    assert moment == -96.25 and V.turned_neck(0.0, moment) == -90.0


def test_scan_field_keeps_its_face_point_on_the_pitch():
    """On the touch line y = -34 facing +x, the unseen directions all point off the pitch (y < -34):
    the scan does not look there (its face point 20 m away must be on the pitch)."""
    B = field(x=0.0, y=-33.0)
    p = B.players[0, 0]
    for i in range(DIR_DIVS):
        p["dir_count"][i] = 10 if i < 36 else 0       # unseen: directions < 0 (toward y < 0)
    moment = V.scan_field(B.field(0), 0, NORMAL, 0.0, -33.0, 0.0)
    assert moment >= 0.0


def test_force_pass_drops_lead_passes_toward_unseen_directions():
    """agent2d's Force_Pass reads the passer's counts: with every direction seen this cycle the scene
    has lead passes; with nothing seen for 10 cycles (max count > 9) no lead or through pass is left,
    and the direct passes score 0.95 ** 10 of what they scored."""
    B = scene()
    B.players[0, 0]["dir_count"] = 0
    seen = routes_of(B)
    assert (seen[:, PS.R_TYPE] == PS.LEAD).any()
    B = scene()
    B.players[0, 0]["dir_count"] = 10
    unseen = routes_of(B)
    assert not (unseen[:, PS.R_TYPE] == PS.LEAD).any()
    assert not (unseen[:, PS.R_TYPE] == PS.THROUGH).any()
    direct_seen = seen[seen[:, PS.R_TYPE] == PS.DIRECT]
    direct_unseen = unseen[unseen[:, PS.R_TYPE] == PS.DIRECT]
    assert len(direct_seen) == len(direct_unseen) > 0
    np.testing.assert_allclose(direct_unseen[:, PS.R_SCORE], direct_seen[:, PS.R_SCORE] * 0.95 ** 10)


def test_in_play_the_attackers_scan():
    """3v1, every attacker playing MOVE when it cannot kick and PASS when it can: the necks turn, the view
    width changes, and the counts mix seen and unseen directions."""
    from hfo_sim.engine import play
    from hfo_sim.engine.rng import seed_stream
    from hfo_sim.engine.trial import reset_field
    B, M = Batch(1, 3, 1), Batch(1, 3, 1)
    seed_stream(B.game[0]["rng"], 7)
    f, m = B.field(0), M.field(0)
    reset_field(f)
    requested = np.full(3, play.PASS_NEAR, dtype=np.int64)
    necks, widths, mixed = set(), set(), 0
    for _ in range(40):
        if B.game[0]["status"] != 0:
            break
        play.play_cycle(f, m, requested)
        for k in range(3):
            p = B.players[0, k]
            necks.add(float(p["neck"]))
            widths.add(int(p["view_width"]))
            c = p["dir_count"]
            mixed += int((c == 0).any() and (c > 0).any())
    assert len(necks) > 3 and len(widths) >= 2 and mixed > 0
