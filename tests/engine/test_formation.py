"""Tests of hfo_sim.engine.formation (librcsc FormationDT) and hfo_sim.engine.strategy (agent2d Strategy)."""

import math
import os

import numpy as np
import pytest

import hfo_sim.engine.formation as F
from hfo_sim.engine import params as P
from hfo_sim.engine import strategy as S
from hfo_sim.engine import world
from hfo_sim.engine.state import Batch

REF = np.load(os.path.join(os.path.dirname(__file__), "data", "formation_librcsc_reference.npz"))


def positions(fid, bx, by):
    return np.array([F.formation_position(fid, u, bx, by) for u in range(1, 12)])


# --------------------------------------------------------------------------- parsing

def test_parser_reads_every_formation_file_strategy_loads():
    roles = ("Goalie", "CenterBack", "CenterBack", "SideBack", "SideBack", "DefensiveHalf",
             "OffensiveHalf", "OffensiveHalf", "SideForward", "SideForward", "CenterForward")
    sizes = {"normal-formation.conf": 115, "offense-formation.conf": 115, "defense-formation.conf": 115,
             "kickin-our-formation.conf": 21, "setplay-opp-formation.conf": 45,
             "setplay-our-formation.conf": 46, "indirect-freekick-opp-formation.conf": 21,
             "indirect-freekick-our-formation.conf": 25}
    assert set(sizes) == set(F.DT_FILES)
    for name, d in zip(F.DT_FILES, F.DT_FORMATIONS):
        assert d.method == "DelaunayTriangulation" and d.version == 2
        assert d.role_names == roles
        assert d.symmetry == (0, -1, 2, -1, 4, 0, -1, 7, -1, 9, 0)
        assert d.balls.shape == (sizes[name], 2) and d.players.shape == (sizes[name], 11, 2)
        # SampleData::PRECISION: every coordinate is on the 0.01 grid
        assert np.allclose(np.rint(d.players * 100) / 100, d.players, atol=1e-12)
    assert len(F.STATIC_FORMATIONS) == 5
    for d in F.STATIC_FORMATIONS.values():
        assert d.method == "Static" and d.players.shape == (11, 2)
    # values read from the files
    off = F.DT_FORMATIONS[F.FORMATION_OFFENSE]
    assert tuple(off.balls[2]) == (0.0, 0.0)
    assert tuple(off.players[2, 10]) == (9.41, -3.12)        # sample 2, unum 11
    assert tuple(off.balls[0]) == (54.5, -36.0)
    assert tuple(off.players[0, 8]) == (44.22, -30.85)       # sample 0, unum 9
    assert tuple(F.STATIC_FORMATIONS["before-kick-off.conf"].players[10]) == (-15.0, 0.0)
    # symmetry types (Formation::isSideType / isSymmetryType) as Strategy's position types use them
    assert F.formation_is_side_type(F.FORMATION_OFFENSE, 7) and not F.formation_is_symmetry_type(F.FORMATION_OFFENSE, 7)
    assert F.formation_is_symmetry_type(F.FORMATION_OFFENSE, 8)
    assert not F.formation_is_side_type(F.FORMATION_OFFENSE, 11) and not F.formation_is_symmetry_type(F.FORMATION_OFFENSE, 11)


def _write(path, text):
    path.write_text(text)
    return str(path)


def test_written_formations_read_back_as_shipped(tmp_path):
    for name, d in [*zip(F.DT_FILES, F.DT_FORMATIONS), *F.STATIC_FORMATIONS.items()]:
        back = F.parse_formation(_write(tmp_path / name, F.format_formation(d)))
        assert back.method == d.method and back.role_names == d.role_names and back.symmetry == d.symmetry
        assert np.array_equal(back.players, d.players) and back.constraints == d.constraints, name
        if d.balls is not None:
            assert np.array_equal(back.balls, d.balls), name
    with pytest.raises(KeyError, match="no formation"):
        F.load_formation("goalie-formation.conf")


def test_parser_rejects_what_librcsc_rejects(tmp_path):
    src = F.format_formation(F.DT_FORMATIONS[F.FORMATION_KICKIN_OUR])
    assert np.array_equal(F.parse_formation(_write(tmp_path / "same.conf", src)).players,
                          F.DT_FORMATIONS[F.FORMATION_KICKIN_OUR].players)
    bad = {
        "no_end_samples": src.replace("End Samples", "End Sample"),
        "wrong_index": src.replace("----- 3 -----", "----- 4 -----", 1),
        "wrong_unum": src.replace("\n5 SideBack 4\n", "\n6 SideBack 4\n"),
        "bad_end": src.replace("End Samples\nEnd", "End Samples\nEnd Formation"),
        "bad_ball": src.replace("Ball ", "Bal ", 1),
    }
    for name, text in bad.items():
        assert text != src, name
        p = tmp_path / f"{name}.conf"
        p.write_text(text)
        with pytest.raises(ValueError):
            F.parse_formation(str(p))
    # a file ending without the "End" tag is accepted (FormationDT::readV2 stops at EOF)
    p = tmp_path / "eof.conf"
    p.write_text(src.replace("End Samples\nEnd", "End Samples\n"))
    assert np.array_equal(F.parse_formation(str(p)).balls, F.DT_FORMATIONS[F.FORMATION_KICKIN_OUR].balls)
    # comments between samples are skipped, as librcsc's readers do
    p = tmp_path / "comments.conf"
    p.write_text(src.replace("----- 3 -----", "# a comment\n\n// another\n----- 3 -----"))
    d = F.parse_formation(str(p))
    assert np.array_equal(d.players, F.DT_FORMATIONS[F.FORMATION_KICKIN_OUR].players)


# --------------------------------------------------------------------------- triangulation and lookup vs librcsc

def test_triangulation_matches_librcsc_on_every_file():
    """The ported incremental triangulation gives librcsc's triangles: ids (search order) and vertex order."""
    for fid in range(F.N_FORMATIONS):
        ref = REF[f"tri_{fid}"]
        mine = np.array([[t.id] + [v.id for v in t.v] for t in F.TRIANGULATIONS[fid].triangles.values()])
        assert np.array_equal(mine, ref), F.DT_FILES[fid]
        n = F.N_TRI[fid]
        assert np.array_equal(F.TRI_VERTEX[fid, :n], ref[:, 1:])
        # a triangulation of the sample points: every triangle has positive area, no vertex
        # strictly inside another's circumcircle (up to rounding), areas sum to the hull's
        pts = F.VERTEX_POS[fid, :F.N_VERTEX[fid]]
        a, b, c = pts[ref[:, 1]], pts[ref[:, 2]], pts[ref[:, 3]]
        area2 = np.abs((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0]))
        assert np.all(area2 > 1e-9)
        for t in range(n):
            d2 = ((pts - F.TRI_CENTER[fid, t]) ** 2).sum(axis=1)
            assert np.all(d2 >= F.TRI_RADIUS[fid, t] ** 2 * (1 - 1e-9))


def test_scipy_delaunay_agrees_on_the_playon_files():
    """Qhull finds the same triangle sets for the three PlayOn formations (the order and vertex order differ)."""
    from scipy.spatial import Delaunay
    for fid in (F.FORMATION_NORMAL, F.FORMATION_OFFENSE, F.FORMATION_DEFENSE):
        pts = F.VERTEX_POS[fid, :F.N_VERTEX[fid]]
        qhull = {frozenset(map(int, s)) for s in Delaunay(pts).simplices}
        mine = {frozenset(map(int, t)) for t in F.TRI_VERTEX[fid, :F.N_TRI[fid]]}
        assert qhull == mine


def test_positions_bit_identical_to_librcsc():
    """formation_position answers exactly what librcsc's FormationDT::getPosition printed (17 digits)."""
    for fid in range(F.N_FORMATIONS):
        q, ref = REF[f"q_{fid}"], REF[f"pos_{fid}"]
        got = np.array([positions(fid, x, y) for x, y in q])
        assert np.array_equal(got, ref), F.DT_FILES[fid]


# --------------------------------------------------------------------------- interpolation properties

def test_sample_ball_positions_give_the_sample_positions():
    """At a sample's ball point the formation returns that sample (librcsc's own arithmetic: within 1e-13 m)."""
    for fid in range(F.N_FORMATIONS):
        d = F.DT_FORMATIONS[fid]
        for i, (bx, by) in enumerate(d.balls):
            assert np.abs(positions(fid, bx, by) - d.players[i]).max() < 1e-12


def test_centroid_of_a_triangle_by_hand():
    """Offense formation, triangle of samples 56 (6.19,-10.32), 52 (9.58,0), 2 (0,0): the centroid gets the mean."""
    fid = F.FORMATION_OFFENSE
    row = [t for t in range(F.N_TRI[fid]) if list(F.TRI_VERTEX[fid, t]) == [56, 52, 2]]
    assert len(row) == 1
    off = F.DT_FORMATIONS[fid]
    assert tuple(off.balls[56]) == (6.19, -10.32) and tuple(off.balls[52]) == (9.58, 0.0)
    cx, cy = (6.19 + 9.58 + 0.0) / 3.0, (-10.32 + 0.0 + 0.0) / 3.0
    assert F.find_triangle_contains(fid, cx, cy) == row[0]
    # unum 11 (CenterForward) in the three samples, as written in offense-formation.conf
    s56, s52, s2 = off.players[56, 10], off.players[52, 10], off.players[2, 10]
    assert tuple(s2) == (9.41, -3.12)
    want = (s56 + s52 + s2) / 3.0
    got = F.formation_position(fid, 11, cx, cy)
    assert abs(got[0] - want[0]) < 1e-9 and abs(got[1] - want[1]) < 1e-9


def test_linear_inside_a_triangle_and_continuous_across_edges():
    rng = np.random.default_rng(3)
    for fid in (F.FORMATION_NORMAL, F.FORMATION_OFFENSE, F.FORMATION_DEFENSE):
        for t in rng.choice(F.N_TRI[fid], size=25, replace=False):
            ids = F.TRI_VERTEX[fid, t]
            vp = F.VERTEX_POS[fid, ids]
            for _ in range(4):
                lam = rng.dirichlet((1.0, 1.0, 1.0)) * 0.96 + 0.01 * np.ones(3) + np.array([0.01, 0, 0])
                lam /= lam.sum()
                x, y = lam @ vp
                want = np.einsum("i,ijk->jk", lam, F.SAMPLE_POS[fid, ids])
                assert np.abs(positions(fid, x, y) - want).max() < 1e-9
            # either side of edge 1-2, 1e-7 m away: nearly the same positions (no jump)
            mx, my = (vp[1] + vp[2]) / 2.0
            nx, ny = vp[2, 1] - vp[1, 1], -(vp[2, 0] - vp[1, 0])
            nrm = math.hypot(nx, ny)
            nx, ny = nx / nrm * 1e-7, ny / nrm * 1e-7
            a = positions(fid, mx + nx, my + ny)
            b = positions(fid, mx - nx, my - ny)
            assert np.abs(a - b).max() < 1e-4


def test_outside_the_hull_takes_the_nearest_sample():
    """No triangle holds the point: FormationDT::interpolate uses the nearest vertex's sample, not the nearest edge."""
    fid = F.FORMATION_OFFENSE
    balls = F.DT_FORMATIONS[fid].balls
    players = F.DT_FORMATIONS[fid].players
    # the samples' hull is the rectangle |x| <= 54.5, |y| <= 36
    for x, y in ((100.0, 0.0), (-80.0, 50.0), (0.3, 36.5), (54.6, 1.0), (-60.0, -40.0)):
        assert F.find_triangle_contains(fid, x, y) == -1
        j = int(np.argmin(((balls - (x, y)) ** 2).sum(axis=1)))
        assert np.array_equal(positions(fid, x, y), players[j])
    # just outside a hull edge between two samples: a step, not the edge's interpolation
    inside = positions(fid, 0.3, 36.0 - 1e-9)
    outside = positions(fid, 0.3, 36.0 + 1e-9)
    j = int(np.argmin(((balls - (0.3, 36.0)) ** 2).sum(axis=1)))
    assert np.array_equal(outside, players[j])
    assert np.abs(inside - outside).max() > 0.01
    assert np.all(np.isnan(F.formation_position(fid, 12, 0.0, 0.0)))


# --------------------------------------------------------------------------- Strategy

def scene(n_off=4, n_def=2):
    B = Batch(1, n_off, n_def, noise=False)
    pl = B.players[0]
    pl["x"] = -40.0
    pl["y"] = np.linspace(-30, 30, n_off + n_def)
    return B, B.field(0)


def test_situation_and_formation_choice():
    # Defense if opp_min <= our_min - 2, Offense if our_min <= opp_min - 2, our_min = min(self, mate)
    assert S.update_situation(5, 9, 3) == S.SITUATION_DEFENSE
    assert S.update_situation(5, 9, 4) == S.SITUATION_NORMAL
    assert S.update_situation(9, 5, 6) == S.SITUATION_NORMAL
    assert S.update_situation(9, 5, 7) == S.SITUATION_OFFENSE
    assert S.update_situation(0, 1000, 1000) == S.SITUATION_OFFENSE
    assert S.playon_formation(S.SITUATION_DEFENSE) == F.FORMATION_DEFENSE
    assert S.playon_formation(S.SITUATION_OFFENSE) == F.FORMATION_OFFENSE
    assert S.playon_formation(S.SITUATION_NORMAL) == F.FORMATION_NORMAL


def test_ball_point_is_the_inertia_point_at_the_first_reach_cycle():
    B, f = scene()
    ball = B.ball[0]
    ball["x"], ball["y"], ball["vx"], ball["vy"] = 10.0, 5.0, 1.5, -0.5
    assert S.strategy_ball_step(4, 7, 9) == 4
    assert S.strategy_ball_step(4000, 2000, 3000) == 1000
    k = (1.0 - 0.94 ** 4) / (1.0 - 0.94)
    bx, by = S.strategy_ball_point(f, 0, 4, 7, 9)
    assert abs(bx - (10.0 + 1.5 * k)) < 1e-12 and abs(by - (5.0 - 0.5 * k)) < 1e-12
    # an opponent within its kickable area (and k out of reach): the agent believes the ball stopped
    B.players[0, 4]["x"], B.players[0, 4]["y"] = 10.0 + 1.2, 5.0
    assert world.exist_kickable_opponent(f, 0)
    assert S.wm_ball_velocity(f, 0) == (0.0, 0.0)
    assert S.strategy_ball_point(f, 0, 4, 7, 9) == (10.0, 5.0)
    # ... unless k can kick it too
    B.players[0, 0]["x"], B.players[0, 0]["y"] = 10.0 - 1.0, 5.0
    assert S.wm_ball_velocity(f, 0) == (1.5, -0.5)


def test_kickable_flags():
    B, f = scene()
    ball = B.ball[0]
    ball["x"], ball["y"] = 0.0, 0.0
    pl = B.players[0]
    pl[1]["x"], pl[1]["y"] = P.KICKABLE_AREA - 1e-6, 0.0        # teammate of slot 0
    assert world.exist_kickable_teammate(f, 0)
    assert not world.exist_kickable_teammate(f, 1)                  # itself does not count
    pl[1]["x"] = P.KICKABLE_AREA + 1e-6
    assert not world.exist_kickable_teammate(f, 0)
    # opponent: kickable_area + min(0.25, 0.02 * ball dist from self) + min(0.25, 0.02 * its dist from self)
    pl[0]["x"], pl[0]["y"] = -5.0, 0.0
    buf = 0.02 * 5.0 + 0.02 * math.hypot(-5.0, 1.15)
    pl[4]["x"], pl[4]["y"] = 0.0, 1.15
    assert P.KICKABLE_AREA < 1.15 < P.KICKABLE_AREA + buf
    assert world.exist_kickable_opponent(f, 0)
    pl[0]["x"] = -1.0     # closer self: smaller buffer
    assert not world.exist_kickable_opponent(f, 0)


def test_their_defense_line_by_hand():
    B, f = scene(4, 3)
    pl = B.players[0]
    ball = B.ball[0]
    ball["x"], ball["y"], ball["vx"] = 10.0, 0.0, 0.0
    # goalie at 50 facing back (body 180, vx 0), defenders: vx 0.2 (-> +min(0.8, 0.2/0.4)), body 0 (-> +1.5*0.2625)
    pl[4]["x"], pl[4]["body"] = 50.0, 180.0
    pl[5]["x"], pl[5]["vx"] = 30.0, 0.2
    pl[6]["x"], pl[6]["body"] = 31.0, 0.0
    line = S.update_their_defense_line(f, 0)
    assert abs(line - (31.0 + 1.5 * 0.25 * P.PLAYER_SPEED_MAX)) < 1e-12
    assert pl[0]["their_defense_line_x"] == line
    # the defenders fall back 8 m: the line moves back 1 m per cycle
    pl[5]["x"], pl[6]["x"] = 22.0, 23.0
    line2 = S.update_their_defense_line(f, 0)
    assert abs(line2 - (line - 1.0)) < 1e-12
    # 20 m: taken at once
    ball["x"] = 1.0
    pl[5]["x"], pl[6]["x"] = 2.0, 3.0
    line3 = S.update_their_defense_line(f, 0)
    assert abs(line3 - (3.0 + 1.5 * 0.25 * P.PLAYER_SPEED_MAX)) < 1e-12
    # the ball's next position ahead of the line
    ball["x"], ball["vx"] = 20.0, 1.0
    assert S.update_their_defense_line(f, 0) == 21.0
    # a ball coming back fast (vx < -1): speed_rate 0.8 * speed max; never below 0
    pl[5]["x"], pl[6]["x"] = -30.0, -31.0
    ball["x"], ball["vx"] = -40.0, -1.5
    pl[0]["their_defense_line_x"] = 0.0
    assert S.update_their_defense_line(f, 0) == 0.0


def test_our_defense_line_by_hand():
    B, f = scene(4, 2)
    pl = B.players[0]
    ball = B.ball[0]
    ball["x"] = 10.0
    for k, x in enumerate((5.0, 8.0, 12.0, 20.0)):
        pl[k]["x"] = x
    assert S.update_our_defense_line(f, 0) == 0.0            # nobody below 0 (no goalie: first = 0)
    pl[1]["x"], pl[2]["x"] = -10.0, -4.0
    pl[0]["our_defense_line_x"] = 0.0
    assert S.update_our_defense_line(f, 0) == -10.0          # no goalie: the deepest one
    # moving up by 6 m: 1 m per cycle
    pl[1]["x"], pl[2]["x"] = -4.0, -3.0
    assert S.update_our_defense_line(f, 0) == -9.0
    # the ball behind the line
    ball["x"] = -20.0
    assert S.update_our_defense_line(f, 0) == -20.0


def test_home_position_and_offside_cap():
    B, f = scene(4, 2)
    pl = B.players[0]
    ball = B.ball[0]
    ball["x"], ball["y"], ball["vx"], ball["vy"] = 20.0, 10.0, 0.5, 0.0
    pl[4]["x"], pl[4]["goalie"] = 50.0, True
    pl[5]["x"] = 18.0
    pl[5]["body"] = 180.0
    k = 3                                   # unum P.HFO_OFFENSE_UNUMS[3]
    unum = int(pl[k]["unum"])
    S.update_lines(f, k)
    off_line = pl[k]["their_defense_line_x"]
    assert off_line == 20.5                 # the ball's next x is ahead of the defender at 18
    self_min, mate_min, opp_min = 6, 2, 9   # Offense
    bx, by = S.strategy_ball_point(f, k, self_min, mate_min, opp_min)
    raw = F.formation_position(F.FORMATION_OFFENSE, unum, bx, by)
    trap_x = 20.0 + 0.5 * (1 - 0.94 ** 2) / 0.06
    max_x = max(off_line, trap_x) - 1.0
    assert S.strategy_max_x(f, k, mate_min) == pytest.approx(max_x, abs=1e-12)
    x, y, fid = S.strategy_home_position(f, k, self_min, mate_min, opp_min)
    assert fid == F.FORMATION_OFFENSE
    assert raw[0] > max_x                   # this attacker's home is beyond the cap ...
    assert (x, y) == (max_x, raw[1])        # ... and is pulled back to it
    # a trap point beyond the offside line raises the cap; none counts when mate_min >= 50
    ball["x"], ball["vx"] = 27.0, 1.0
    assert S.strategy_max_x(f, k, 3) == pytest.approx(27.0 + (1 - 0.94 ** 3) / 0.06 - 1.0, abs=1e-12)
    assert S.strategy_max_x(f, k, 50) == off_line - 1.0
    # Normal and Defense situations read the other formations
    assert S.strategy_home_position(f, k, 5, 5, 5)[2] == F.FORMATION_NORMAL
    assert S.strategy_home_position(f, k, 5, 5, 2)[2] == F.FORMATION_DEFENSE


def test_normal_dash_power_thresholds():
    B, f = scene(4, 2)
    pl = B.players[0]
    ball = B.ball[0]
    p = pl[0]
    p["x"], p["y"] = 10.0, 0.0
    ball["x"], ball["y"] = 15.0, 10.0
    p["our_defense_line_x"], p["their_defense_line_x"] = 0.0, 30.0
    gp = lambda s=3, m=3, o=3: S.get_normal_dash_power(f, 0, s, m, o)
    assert gp() == pytest.approx(45.0 * 1.7)                   # normal: min(inc * 1.7, 100)
    p["recovery"] = 0.8
    assert gp() == pytest.approx(45.0 * 0.8 * 1.7)
    p["recovery"] = 1.0
    # recover mode: on below 4000, kept until above 5600
    p["stamina"] = 3999.0
    assert gp() == pytest.approx(20.0) and p["recover_mode"]
    p["stamina"] = 5600.0
    assert gp() == pytest.approx(20.0) and p["recover_mode"]
    p["recovery"] = 0.5
    assert gp() == 0.0                                          # max(0, 22.5 - 25)
    p["recovery"] = 1.0
    p["stamina"] = 5601.0
    assert gp() == pytest.approx(76.5) and not p["recover_mode"]
    # empty capacity: min(100, stamina + extra_stamina), the mode untouched
    p["capacity"], p["stamina"] = 0.0, 30.0
    assert gp() == 80.0
    p["capacity"], p["stamina"] = P.STAMINA_CAPACITY, P.STAMINA_MAX
    # behind our defense line with the ball below line + 20: 100
    p["our_defense_line_x"] = 12.0
    assert gp() == 100.0
    ball["x"] = 32.0
    assert gp() != 100.0
    ball["x"] = 15.0
    p["our_defense_line_x"] = 0.0
    # a kickable teammate and the ball within 20 m: min(inc * 1.1, 100)
    pl[1]["x"], pl[1]["y"] = 15.5, 10.0
    assert gp() == pytest.approx(49.5)
    pl[1]["x"], pl[1]["y"] = -40.0, -20.0
    # beyond the offside line: 100
    p["their_defense_line_x"] = 9.0
    assert gp() == 100.0
    p["their_defense_line_x"] = 30.0
    # our ball far ahead: ball.x > 25, > self.x + 10, self_min and mate_min < opp_min - 6
    ball["x"] = 30.0
    assert gp(2, 3, 10) == pytest.approx(22.5)                  # bound(10, inc * 0.5, 100)
    assert gp(2, 4, 10) == pytest.approx(76.5)                  # mate_min 4 is not < 4
    p["x"] = 20.0
    assert gp(2, 3, 10) == pytest.approx(76.5)                  # ball only 10 m ahead
