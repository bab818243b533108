"""Recordings (hfo_sim.recording) read back with rerun's own reader (hfo_sim.replay helpers over
rerun.chunk.RrdReader), the replay CLI without a viewer, and the runner's use of sweep_recorder."""

from __future__ import annotations

import subprocess
import sys
from types import SimpleNamespace

import numpy as np
import pytest
import rerun as rr

from hfo_sim.constants import (
    BALL_DECAY, GOAL_HALF_WIDTH, PENALTY_AREA_HALF_WIDTH, PENALTY_AREA_X, PITCH_HALF_LENGTH, PITCH_HALF_WIDTH,
    Action, Status,
)
from hfo_sim.game import HFOGame
from hfo_sim.grid.spread import SpreadCore
from hfo_sim.experiment.recordings import recording_path, sweep_recorder
from hfo_sim.recording import EPISODE_GAP, EpisodeRecorder, pitch_strips
from hfo_sim import replay
from hfo_sim.replay import RecordingError, read_entities, read_episodes, read_meta, read_rows

SHOOT = Action.SHOOT

# rerun drops data it cannot convert with only a warning: here that is a failure
pytestmark = pytest.mark.filterwarnings("error::rerun.error_utils.RerunWarning")


def _play_shoot(game: HFOGame, seed: int) -> None:
    """One always-SHOOT episode from reset(seed)."""
    game.reset(seed)
    while not game.done:
        game.step([SHOOT] * len(game.deciders()))


@pytest.fixture(scope="module")
def seeds():
    """The first seed whose always-SHOOT episode is a GOAL and the first two that are not."""
    game = HFOGame(offense=3, seed=0)
    goal, other = None, []
    for s in range(60):
        _play_shoot(game, s)
        if game.status is Status.GOAL and goal is None:
            goal = (s, game.episode_cycles)
        elif game.status is not Status.GOAL and len(other) < 2:
            other.append((s, game.status.name, game.episode_cycles))
        if goal and len(other) == 2:
            break
    assert goal is not None, "no always-SHOOT goal in 60 seeds"
    return goal, other


def _record(path, mode, seed_list, phases=None):
    """Record always-SHOOT episodes; return the per-episode (status name, cycles, final ball, final keeper)."""
    game = HFOGame(offense=3, seed=0)
    out = []
    with EpisodeRecorder(path, mode=mode, labels={"run": 7, "method": "shoot"}) as rec:
        for k, s in enumerate(seed_list):
            phase = phases[k] if phases else "train"
            rec.begin_episode(game, episode=k, phase=phase)
            _play_shoot(game, s)
            out.append((game.status.name, game.episode_cycles, (game.bx, game.by),
                        (game.px[3], game.py[3]), game.reward))
            rec.end_episode(game, game.status)
        recorded = list(rec.recorded)
    return out, recorded


@pytest.fixture(scope="module")
def all_file(tmp_path_factory, seeds):
    (gs, _), other = seeds
    path = tmp_path_factory.mktemp("rec") / "all.rrd"
    order = [other[0][0], gs, other[1][0]]
    out, recorded = _record(path, "all", order)
    return path, out, recorded


def test_all_mode_entities_cycles_and_goal_events(all_file):
    path, out, recorded = all_file
    ents = read_entities(path)
    for e in ("/world/pitch/lines", "/world/pitch/posts", "/world/pitch/goal", "/world/pitch/penalty_area",
              "/world/offense", "/world/keeper", "/world/ball", "/world/velocity", "/world/holder",
              "/world/kicks", "/reward", "/events", "/episodes", "/meta",
              "/features/offense_0", "/features/offense_2"):
        assert e in ents, e
    total = sum(c for _, c, *_ in out)
    assert ents["/world/ball"] == total
    assert ents["/world/offense"] == total
    assert ents["/features/offense_1"] == total
    eps = read_episodes(path)
    assert [e["outcome"] for e in eps] == [o[0] for o in out]
    assert [e["cycles"] for e in eps] == [o[1] for o in out]
    assert [e["index"] for e in eps] == [0, 1, 2]
    assert all(e["run"] == 7 and e["method"] == "shoot" and e["phase"] == "train" for e in eps)
    assert eps == recorded
    # every episode its own range on the cycle timeline, EPISODE_GAP apart
    for a, b in zip(eps, eps[1:]):
        assert b["start"] == a["end"] + EPISODE_GAP
    ball = read_rows(path, "/world/ball")
    for k, e in enumerate(eps):
        rows = [r for r in ball if r["episode"] == k]
        assert len(rows) == e["cycles"]
        assert [r["episode_cycle"] for r in rows] == list(range(1, e["cycles"] + 1))
        assert [r["cycle"] for r in rows] == [e["start"] + c for c in range(1, e["cycles"] + 1)]
        # the final ball position, y negated for rerun's y-down 2D view (float32 storage)
        bx, by = out[k][2]
        assert rows[-1]["Points2D:positions"][0] == pytest.approx([bx, -by], abs=1e-4)
    keeper = [r for r in read_rows(path, "/world/keeper") if r["episode"] == 1]
    kx, ky = out[1][3]
    assert keeper[-1]["Points2D:positions"][0] == pytest.approx([kx, -ky], abs=1e-4)
    # the goal episode's events: its start, a SHOOT decision, a kick, and GOAL at its last cycle
    goal = eps[1]
    assert goal["outcome"] == "GOAL"
    ev = [r for r in read_rows(path, "/events") if r["episode"] == 1]
    texts = [r["TextLog:text"][0] for r in ev]
    assert texts[0].startswith("episode 1 begins")
    assert any(t.endswith("chooses SHOOT") for t in texts)
    assert any("kicks (SHOOT)" in t for t in texts)
    assert texts[-1] == f"GOAL after {goal['cycles']} cycles (episode 1)"
    assert ev[-1]["cycle"] == goal["end"] and ev[-1]["TextLog:level"] == ["INFO"]
    # reward: 0 every cycle, +1 at the goal's last
    rew = [r["Scalars:scalars"][0] for r in read_rows(path, "/reward") if r["episode"] == 1]
    assert rew[-1] == 1.0 and all(v == 0.0 for v in rew[:-1])


def test_kick_arrows_follow_the_kicked_ball(all_file):
    path, _, _ = all_file
    events = [r for r in read_rows(path, "/events") if "kicks (" in r["TextLog:text"][0]]
    assert events, "an always-SHOOT episode kicks"
    kicks = {(r["episode"], r["cycle"]): r for r in read_rows(path, "/world/kicks")}
    vel = {(r["episode"], r["cycle"]): r for r in read_rows(path, "/world/velocity")}
    ball = {(r["episode"], r["cycle"]): r for r in read_rows(path, "/world/ball")}
    for ev in events:
        key = (ev["episode"], ev["cycle"])
        row = kicks[key]
        label = ev["TextLog:text"][0].split("kicks (")[1].split(")")[0]
        assert label in row["Arrows2D:labels"]
        j = len(row["Arrows2D:labels"]) - 1 - row["Arrows2D:labels"][::-1].index(label)   # the newest
        # from where the ball was before the kick's cycle ...
        prev = ball.get((ev["episode"], ev["cycle"] - 1), ball[key])
        assert row["Arrows2D:origins"][j] == pytest.approx(prev["Points2D:positions"][0], abs=1e-4)
        # ... along the ball's velocity in that cycle, as far as it rolls: v / 0.94 / (1 - 0.94)
        bv = np.array(vel[key]["Arrows2D:vectors"][-1])        # the ball's arrow is the last one
        assert row["Arrows2D:vectors"][j] == pytest.approx(bv / BALL_DECAY / (1 - BALL_DECAY), rel=1e-5, abs=1e-4)
        # shown for 5 cycles, then gone
        later = kicks.get((ev["episode"], ev["cycle"] + 5))
        if later is not None:
            assert all(o != row["Arrows2D:origins"][j] for o in later["Arrows2D:origins"])


def test_features_match_the_game_observation(tmp_path, seeds):
    (gs, _), _ = seeds
    game = HFOGame(offense=3, seed=0)
    path = tmp_path / "f.rrd"
    with EpisodeRecorder(path) as rec:
        rec.begin_episode(game, episode=0, phase="eval")
        _play_shoot(game, gs)
        final = [game.observation(i) for i in range(3)]
        rec.end_episode(game, game.status)
    for i in range(3):
        rows = read_rows(path, f"/features/offense_{i}")
        assert len(rows) == game.episode_cycles and all(len(r["Scalars:scalars"]) == 6 for r in rows)
        assert rows[-1]["Scalars:scalars"] == pytest.approx(final[i].tolist(), abs=1e-12)
        assert all(-1.0 <= v <= 1.0 for r in rows for v in r["Scalars:scalars"])


def test_goals_mode_records_only_goal_episodes(tmp_path, seeds):
    (gs, gcycles), other = seeds
    path = tmp_path / "goals.rrd"
    game = HFOGame(offense=3, seed=0)
    with EpisodeRecorder(path, mode="goals", labels={"run": 1}) as rec:
        for k, s in enumerate([other[0][0], gs, other[1][0], gs]):
            rec.begin_episode(game, episode=k, phase="train")
            assert game.cycle_hook is not None          # outcome unknown: buffered
            _play_shoot(game, s)
            assert rec.end_episode(game, game.status) is (game.status is Status.GOAL)
            assert game.cycle_hook is None
    eps = read_episodes(path)
    assert [e["outcome"] for e in eps] == ["GOAL", "GOAL"]
    assert [e["episode"] for e in eps] == [1, 3]
    assert [e["index"] for e in eps] == [0, 1]
    assert read_entities(path)["/world/ball"] == 2 * gcycles
    # the two recordings of the same seed are the same cycles, bit for bit (float32 storage)
    ball = read_rows(path, "/world/ball")
    a = [r["Points2D:positions"] for r in ball if r["episode"] == 0]
    b = [r["Points2D:positions"] for r in ball if r["episode"] == 1]
    assert a == b


def test_eval_mode_installs_nothing_in_training(tmp_path, seeds):
    (gs, _), other = seeds
    path = tmp_path / "eval.rrd"
    game = HFOGame(offense=3, seed=0)
    with EpisodeRecorder(path, mode="eval") as rec:
        rec.begin_episode(game, episode=0, phase="train")
        assert game.cycle_hook is None
        rec.log_event("dropped: not recorded")
        _play_shoot(game, other[0][0])
        assert rec.end_episode(game, game.status) is False
        rec.begin_episode(game, episode=20, phase="eval")
        assert game.cycle_hook is not None
        _play_shoot(game, gs)
        assert rec.end_episode(game, game.status) is True
    eps = read_episodes(path)
    assert [(e["episode"], e["phase"], e["outcome"]) for e in eps] == [(20, "eval", "GOAL")]
    assert all("dropped" not in r["TextLog:text"][0] for r in read_rows(path, "/events"))


def test_log_event_lands_at_the_current_cycle(tmp_path, seeds):
    (gs, _), _ = seeds
    game = HFOGame(offense=3, seed=0)
    path = tmp_path / "ev.rrd"
    with EpisodeRecorder(path) as rec:
        rec.begin_episode(game, episode=0, phase="train")
        game.reset(gs)
        at = game.episode_cycles
        rec.log_event("offense_1 shares Q(s, SHOOT) = 0.42 with offense_0")
        while not game.done:
            game.step([SHOOT] * len(game.deciders()))
        rec.end_episode(game, game.status)
    ev = [r for r in read_rows(path, "/events") if "shares" in r["TextLog:text"][0]]
    assert len(ev) == 1 and ev[0]["episode_cycle"] == at and ev[0]["TextLog:level"] == ["INFO"]


def test_existing_cycle_hook_is_chained_and_restored(tmp_path, seeds):
    (gs, gcycles), _ = seeds
    game = HFOGame(offense=3, seed=0)
    seen = []

    def mine(g):
        seen.append(g.episode_cycles)

    game.cycle_hook = mine
    with EpisodeRecorder(tmp_path / "c.rrd") as rec:
        rec.begin_episode(game, episode=0, phase="train")
        _play_shoot(game, gs)
        rec.end_episode(game, game.status)
    assert game.cycle_hook is mine
    assert seen == list(range(1, gcycles + 1))
    assert read_entities(tmp_path / "c.rrd")["/world/ball"] == gcycles


def test_pitch_geometry_to_scale(all_file):
    strips = pitch_strips()
    lines = strips["lines"][0]
    assert {tuple(p) for p in lines} == {(0.0, -PITCH_HALF_WIDTH), (PITCH_HALF_LENGTH, -PITCH_HALF_WIDTH),
                                         (PITCH_HALF_LENGTH, PITCH_HALF_WIDTH), (0.0, PITCH_HALF_WIDTH)}
    box = strips["penalty_area"][0]
    assert box[:, 0].min() == PENALTY_AREA_X and np.abs(box[:, 1]).max() == PENALTY_AREA_HALF_WIDTH
    arc = strips["penalty_area"][-1]          # the penalty arc meets the box line at x = 36
    assert arc[0, 0] == pytest.approx(PENALTY_AREA_X) and arc[-1, 0] == pytest.approx(PENALTY_AREA_X)
    for post, y in zip(strips["posts"], (-GOAL_HALF_WIDTH, GOAL_HALF_WIDTH)):
        r = np.hypot(post[:, 0] - PITCH_HALF_LENGTH, post[:, 1] - y)
        assert np.allclose(r, 0.06)
    # in the file: y negated
    path = all_file[0]
    chunk = next(c for c in rr.chunk.RrdReader(str(path)).stream() if c.entity_path == "/world/pitch/goal")
    goal = np.array(chunk.to_record_batch().to_pydict()["LineStrips2D:strips"][0][0])
    assert np.allclose(goal, strips["goal"][0] * [1, -1])


def test_file_has_default_blueprint_and_meta(all_file):
    path = all_file[0]
    reader = rr.chunk.RrdReader(str(path))
    assert reader.blueprints(), "default blueprint stored in the file"
    assert reader.recordings()[0].application_id == "hfo_sim"
    assert read_meta(path) == {"domain": "hfo", "n_agents": 3, "size": 0, "success": "GOAL"}


def test_goal_blueprint_selects_the_goal_range(tmp_path):
    bp = replay.goal_blueprint({"domain": "hfo", "n_agents": 3}, 41, 87)
    bp.save("hfo_sim", str(tmp_path / "g.rbl"))
    reader = rr.chunk.RrdReader(str(tmp_path / "g.rbl"))
    rows = [c.to_record_batch().to_pydict() for c in reader.stream(store=reader.blueprints()[0])
            if c.entity_path == "/time_panel"]
    sel = [r["TimePanelBlueprint:time_selection"] for r in rows if "TimePanelBlueprint:time_selection" in r]
    assert sel == [[[{"min": 41, "max": 87}]]]


def test_replay_list_and_goals_without_display(all_file, capsys, monkeypatch):
    path, out, _ = all_file
    assert replay.main([str(path), "--list"]) == 0
    text = capsys.readouterr().out
    assert "3 recorded episode(s)" in text
    lines = [ln for ln in text.splitlines() if ln.strip()[:1].isdigit()]
    assert len(lines) == 3
    for ln, (status, cycles, *_) in zip(lines, out):
        assert status in ln and f" {cycles} " in ln
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)

    def no_viewer(*a, **k):
        raise AssertionError("no viewer without a display")

    monkeypatch.setattr(replay.subprocess, "call", no_viewer)
    assert replay.main([str(path), "--goals"]) == 0
    text = capsys.readouterr().out
    assert "1 goal episode(s) of 3" in text and "--web-viewer" in text
    assert [ln for ln in text.splitlines() if "GOAL" in ln]


def test_replay_opens_viewer_with_goal_blueprint(all_file, monkeypatch):
    path = all_file[0]
    monkeypatch.setenv("DISPLAY", ":99")
    calls = []

    def fake_call(cmd):
        calls.append(cmd)
        reader = rr.chunk.RrdReader(cmd[4])       # the .rbl exists while the viewer runs
        assert reader.blueprints()
        return 0

    def no_client(*a, **k):
        raise ConnectionError("no viewer control here")

    monkeypatch.setattr(replay.subprocess, "call", fake_call)
    monkeypatch.setattr(replay, "spawn_viewer", no_client)
    assert replay.main([str(path), "--goals"]) == 0
    assert calls[0][1:4] == ["-m", "rerun", str(path)] and calls[0][4].endswith(".rbl")


class _FakeViewer:
    """Stands in for rerun.experimental.ViewerClient: records the calls replay makes."""

    def __init__(self):
        self.calls = []
        self.blueprint = {"/time_panel": {"TimePanelBlueprint": {"timeline": "cycle"}}}

    def open(self, urls, navigate=True):
        self.calls.append(("open", urls))

    def get_state(self):
        rec = SimpleNamespace(store_id="S", location="about:recording")
        return SimpleNamespace(active_recording="S", loading=[], recordings=[rec])

    def set_location(self, loc):
        self.calls.append(("location", loc))

    def get_blueprint(self, store_id=None):
        return SimpleNamespace(blueprint=self.blueprint)

    def set_blueprint(self, bp, store_id=None):
        self.calls.append(("blueprint", dict(bp["/time_panel"]["TimePanelBlueprint"])))

    def set_time(self, timeline, sequence, play_state=None, recording=None):
        self.calls.append(("time", timeline, sequence, play_state, recording))


def test_replay_goals_drives_the_viewer_to_each_goal(tmp_path, seeds, monkeypatch):
    (gs, gcycles), other = seeds
    path = tmp_path / "two_goals.rrd"
    _record(path, "all", [gs, other[0][0], gs])
    eps = read_episodes(path)
    viewer = _FakeViewer()
    monkeypatch.setenv("DISPLAY", ":99")
    monkeypatch.setattr(replay, "spawn_viewer", lambda headless=False: viewer)
    monkeypatch.setattr(replay.sys.stdin, "isatty", lambda: True, raising=False)
    monkeypatch.setattr("builtins.input", lambda prompt="": "")
    assert replay.main([str(path), "--goals"]) == 0
    times = [c for c in viewer.calls if c[0] == "time"]
    sels = [c[1] for c in viewer.calls if c[0] == "blueprint"]
    goals = [e for e in eps if e["outcome"] == "GOAL"]
    assert [t[2] for t in times] == [g["start"] for g in goals] == [eps[0]["start"], eps[2]["start"]]
    assert all(t[1] == "cycle" and t[4] == "S" for t in times)
    assert [s["time_selection"] for s in sels] == [{"min": g["start"], "max": g["end"]} for g in goals]
    assert all(s["loop_mode"] == "Selection" for s in sels)


def test_replay_bad_files_exit_2(tmp_path, capsys):
    assert replay.main([str(tmp_path / "missing.rrd"), "--list"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("hfo_sim.replay: error: no such recording file") and "\n" not in err
    bad = tmp_path / "bad.rrd"
    bad.write_bytes(b"not a recording at all" * 10)
    assert replay.main([str(bad), "--list"]) == 2
    err = capsys.readouterr().err.strip()
    assert "not a readable .rrd file" in err and "\n" not in err
    with pytest.raises(RecordingError):
        read_episodes(bad)


def test_grid_recording_spread_goals_mode(tmp_path):
    core = SpreadCore(seed=3)
    path = tmp_path / "spread.rrd"
    with EpisodeRecorder(path, mode="goals", labels={"run": 0}) as rec:
        # covered in one step: (1, 2) Down -> (1, 1), (4, 3) Up -> (4, 4)
        rec.begin_episode(core, episode=0, phase="train")
        core.set_positions([(1, 2), (4, 3)])
        assert core.step([2, 1]) == (1.0, True, 1)
        assert rec.end_episode(core, core.status) is True
        assert core.step_hook is None and "step" not in vars(core)   # observed through the hook, which is gone
        # never covered: both stay in a corner for the 20 steps
        rec.begin_episode(core, episode=1, phase="train")
        core.set_positions([(0, 0), (0, 0)])
        while not core.done:
            core.step([0, 0])
        assert rec.end_episode(core, core.status) is False
    assert read_meta(path) == {"domain": "spread", "n_agents": 2, "size": 6, "success": "COVERED"}
    eps = read_episodes(path)
    assert [(e["episode"], e["outcome"], e["cycles"]) for e in eps] == [(0, "COVERED", 1)]
    agents = read_rows(path, "/world/agents")
    assert len(agents) == 2                           # the start and the one step
    assert agents[0]["Points2D:positions"] == [[1.5, -2.5], [4.5, -3.5]]   # cell centres, y negated
    assert agents[1]["Points2D:positions"] == [[1.5, -1.5], [4.5, -4.5]]
    assert agents[1]["Points2D:labels"] == ["agent_0 Down", "agent_1 Up"]
    assert [r["Scalars:scalars"][0] for r in read_rows(path, "/reward")] == [0.0, 1.0]
    ents = read_entities(path)
    assert ents["/world/landmarks"] == 0 and "/world/pitch/cells" in ents
    chunk = next(c for c in rr.chunk.RrdReader(str(path)).stream() if c.entity_path == "/world/pitch/cells")
    assert len(chunk.to_record_batch().to_pydict()["LineStrips2D:strips"][0]) == 2 * 7   # 7 + 7 grid lines


def test_sweep_recorder_path_labels_and_runner(tmp_path, monkeypatch):
    from hfo_sim.experiment.config import RunConfig
    from hfo_sim.experiment.runner import Run

    monkeypatch.chdir(tmp_path)
    cfg = RunConfig(domain="spread", method="psaf", budget=150, episodes=20, eval_every=10, eval_episodes=3,
                    v_a=1.0, v_b=0.5)
    task = SimpleNamespace(config=cfg, run=3, seed=12345)
    root = tmp_path / "sweeps" / "spread_demo"
    rec = sweep_recorder(root, task, "eval")
    assert rec.path == recording_path(root, cfg.config_id, 3)
    assert rec.path == root / "recordings" / cfg.config_id / "run_0003.rrd"      # inside the sweep's folder
    try:
        Run(cfg, task.run, task.seed, recorder=rec).execute()
    finally:
        rec.close()
    eps = read_episodes(tmp_path / rec.path)
    assert len(eps) == 3 * 3                         # three evaluation points (0, 10, 20) of three episodes
    assert {e["phase"] for e in eps} == {"eval"} and {e["episode"] for e in eps} == {0, 10, 20}
    assert all(e["run"] == 3 and e["method"] == "psaf" and e["budget"] == "150" and e["seed"] == "12345"
               and e["config_id"] == cfg.config_id for e in eps)
    assert all(e["outcome"] in ("COVERED", "OUT_OF_TIME") for e in eps)
    # grid rows: the start cell and one per step
    assert read_entities(tmp_path / rec.path)["/world/agents"] == sum(e["cycles"] + 1 for e in eps)


def test_bad_input(tmp_path, seeds):
    with pytest.raises(ValueError, match="mode must be one of goals, eval, all"):
        EpisodeRecorder(tmp_path / "x.rrd", mode="goal")
    with pytest.raises(ValueError, match="reserved"):
        EpisodeRecorder(tmp_path / "x.rrd", labels={"outcome": 1})
    with pytest.raises(TypeError, match="path must be"):
        EpisodeRecorder(3)
    rec = EpisodeRecorder(tmp_path / "y.rrd")
    with pytest.raises(TypeError, match="can record an HFOGame"):
        rec.begin_episode(object(), episode=0)
    game = HFOGame(offense=3, seed=0)
    rec.begin_episode(game, episode=0, phase="train")
    _play_shoot(game, seeds[0][0])
    with pytest.raises(ValueError, match="different core"):
        rec.end_episode(HFOGame(offense=3, seed=0), game.status)
    with pytest.raises(TypeError, match="status must be"):
        rec.end_episode(game, 1.5)
    with pytest.raises(ValueError, match="records hfo episodes"):
        rec.begin_episode(SpreadCore(seed=0), episode=1)
    rec.close()
    assert game.cycle_hook is None
    with pytest.raises(ValueError, match="closed"):
        rec.begin_episode(game, episode=2)


def test_batch_features_equal_hfo_features_every_cycle():
    from hfo_sim.features import hfo_features
    from hfo_sim.features import hfo_features_batch as features_table

    rng = np.random.default_rng(5)
    for n in (1, 2, 3, 4):
        T = 40
        att = np.stack([rng.uniform(0, 52.5, (T, n)), rng.uniform(-34, 34, (T, n))], axis=2)
        att[::7, -1] = att[::7, 0]                # equal distances: the tie rules matter
        att[3, 0] = (52.5, 0.0)                   # on the goal mouth
        att[4, 0] = (52.5, 12.0)                  # on the goal line, beside the goal
        att[5, 0] = (54.0, -3.0)                  # behind the goal line
        att[6, 0] = (52.5, -7.01)                 # on a post
        opp = np.stack([rng.uniform(40, 52.5, (T, 1)), rng.uniform(-10, 10, (T, 1))], axis=2)
        opp[8, 0] = att[8, 0]                     # the keeper on top of the attacker
        opp[9, 0] = (53.5, 0.0)                   # the keeper inside the goal
        opp[10, 0] = att[10, 0] + (0.3, 0.0)      # the keeper right in front
        ko = rng.random((T, n)) < 0.3
        table = features_table(att, ko, opp)
        for t in range(T):
            for i in range(n):
                ref = hfo_features(i, att[t], bool(ko[t, i]), opp[t])
                assert np.array_equal(table[t, i], ref), (n, t, i)      # the same kernel: the same bits
    # two opponents
    att = rng.uniform(30, 52.5, (5, 3, 2))
    opp = np.concatenate([rng.uniform(45, 52.5, (5, 2, 1)), rng.uniform(-7, 7, (5, 2, 1))], axis=2)
    table = features_table(att, np.zeros((5, 3), bool), opp)
    for t in range(5):
        for i in range(3):
            assert np.array_equal(table[t, i], hfo_features(i, att[t], False, opp[t]))


def test_screenshot_failure_is_one_line_exit_1(all_file, capsys, monkeypatch):
    def no_adapter(headless=False):
        raise RuntimeError("No graphics adapter was found\nsecond line")

    monkeypatch.setattr(replay, "spawn_viewer", no_adapter)
    assert replay.main([str(all_file[0]), "--screenshot", "x.png"]) == 1
    err = capsys.readouterr().err.strip()
    assert err == ("hfo_sim.replay: error: screenshot failed: the headless viewer found no usable graphics adapter "
                   "(RuntimeError: No graphics adapter was found); " + replay.VULKAN_HINT)


def test_screenshot_drives_a_headless_viewer_to_the_goal(all_file, tmp_path, monkeypatch):
    viewer = _FakeViewer()
    saved = []
    viewer.save_screenshot = lambda p: saved.append(p)
    viewer.quit = lambda: viewer.calls.append(("quit",))
    headless = []

    def spawn(headless=False, _h=headless):
        _h.append(headless)
        return viewer

    monkeypatch.setattr(replay, "spawn_viewer", spawn)
    monkeypatch.setattr("time.sleep", lambda s: None)
    out = tmp_path / "shot.png"
    goal = [e for e in read_episodes(all_file[0]) if e["outcome"] == "GOAL"][0]
    assert replay.screenshot(all_file[0], out) == goal["end"] - 3
    assert headless == [True] and saved == [str(out.resolve())] and viewer.calls[-1] == ("quit",)
    times = [c for c in viewer.calls if c[0] == "time"]
    assert times == [("time", "cycle", goal["end"] - 3, "paused", "S")]


def test_screenshot_selects_the_episode_holding_the_cycle():
    eps = [{"start": 0, "end": 40, "outcome": "CAPTURED_BY_DEFENSE"}, {"start": 50, "end": 90, "outcome": "GOAL"},
           {"start": 100, "end": 160, "outcome": "GOAL"}]
    goals = eps[1:]
    assert replay.screenshot_target(eps, goals, 120) is eps[2]       # a later goal, by its cycle
    assert replay.screenshot_target(eps, goals, 10) is eps[0]
    assert replay.screenshot_target(eps, goals, 45) is eps[1]        # between episodes: the first goal
    assert replay.screenshot_target(eps, goals, None) is eps[1]
    assert replay.screenshot_target(eps[:1], [], None) is eps[0]
    assert replay.screenshot_target([], [], None) is None


def test_grid_recording_predator_prey_all_mode(tmp_path):
    from hfo_sim.grid.predator_prey import PredatorPreyCore

    core = PredatorPreyCore(size=5, max_steps=12, seed=4)
    rng = np.random.default_rng(0)
    path = tmp_path / "pp.rrd"
    finals = []
    with EpisodeRecorder(path, mode="all") as rec:
        for ep in range(2):
            rec.begin_episode(core, episode=ep, phase="train")
            core.reset(None)
            while not core.done:
                core.step([int(a) for a in rng.integers(5, size=4)])
            finals.append(core.positions())
            rec.end_episode(core, core.status)
    eps = read_episodes(path)
    assert read_meta(path) == {"domain": "predator-prey", "n_agents": 4, "size": 5, "success": "CAPTURED"}
    assert len(eps) == 2
    assert all((e["outcome"], e["cycles"]) == ("OUT_OF_TIME", 12) or e["outcome"] == "CAPTURED" for e in eps)
    agents = read_rows(path, "/world/agents")
    prey = read_rows(path, "/world/prey")
    for k, e in enumerate(eps):
        a = [r for r in agents if r["episode"] == k]
        p = [r for r in prey if r["episode"] == k]
        assert len(a) == len(p) == e["cycles"] + 1
        preds, (px, py) = finals[k]
        assert a[-1]["Points2D:positions"] == [[x + 0.5, -(y + 0.5)] for x, y in preds]
        assert p[-1]["Points2D:positions"] == [[px + 0.5, -(py + 0.5)]]
        assert [lab.split()[0] for lab in a[-1]["Points2D:labels"]] == [f"predator_{i}" for i in range(4)]


def test_episode_labels_keep_their_types(tmp_path, seeds):
    (gs, _), other = seeds
    game = HFOGame(offense=3, seed=0)
    path = tmp_path / "labels.rrd"
    with EpisodeRecorder(path, labels={"source": "test"}) as rec:
        for k, extra in enumerate([{"tag": 5}, {"tag": 6, "note": "late label"}]):
            rec.begin_episode(game, episode=k, flag=True, **extra)
            _play_shoot(game, other[0][0])
            rec.end_episode(game, game.status)
        with pytest.raises(ValueError, match="label 'tag' must keep its type int"):
            rec.begin_episode(game, episode=2, tag="five")
    eps = read_episodes(path)
    assert [e["tag"] for e in eps] == [5, 6]
    assert "note" not in eps[0] and eps[1]["note"] == "late label"
    assert all(e["flag"] == "True" and e["source"] == "test" for e in eps)
    assert [e["index"] for e in eps] == [0, 1]


def test_sweep_execute_task_writes_the_run_recording(tmp_path, monkeypatch):
    from hfo_sim.experiment.config import RunConfig
    from hfo_sim.experiment.sweep import Task, execute_task

    monkeypatch.chdir(tmp_path)
    cfg = RunConfig(domain="spread", method="multi-iql", budget=0, episodes=20, eval_every=10, eval_episodes=2,
                    v_a=1.0, v_b=0.5)
    root = tmp_path / "sweep_x"
    outcome = execute_task(Task(cfg, 0, 99), str(root), record="all")
    assert outcome.ok, outcome.error
    path = root / "recordings" / cfg.config_id / "run_0000.rrd"
    eps = read_episodes(path)
    phases = [e["phase"] for e in eps]
    assert phases.count("train") == 20 and phases.count("eval") == 3 * 2      # evaluations at 0, 10, 20
    assert [e["episode"] for e in eps if e["phase"] == "train"] == list(range(20))
    assert all(e["method"] == "multi-iql" and e["budget"] == "0" for e in eps)


def test_a_killed_writer_leaves_a_readable_file(tmp_path, seeds):
    """Episodes already flushed survive a writer that never reached close() (no footer in the file)."""
    import subprocess
    import sys

    (gs, _), _ = seeds
    path = tmp_path / "killed.rrd"
    code = (
        "import os\n"
        "from hfo_sim.game import HFOGame\n"
        "from hfo_sim.constants import Action\n"
        "from hfo_sim import recording\n"
        "recording.recorder.FLUSH_CYCLES = 1\n"
        "g = HFOGame(offense=3, seed=0)\n"
        f"rec = recording.EpisodeRecorder({str(path)!r})\n"
        "for k in range(2):\n"
        "    rec.begin_episode(g, episode=k)\n"
        f"    g.reset({gs})\n"
        "    while not g.done:\n"
        "        g.step([Action.SHOOT] * len(g.deciders()))\n"
        "    rec.end_episode(g, g.status)\n"
        "rec._rec.flush()\n"
        "os._exit(0)\n")
    subprocess.run([sys.executable, "-c", code], check=True)
    assert [e["episode"] for e in read_episodes(path)] == [0, 1]
    assert replay.main([str(path), "--list"]) == 0


def test_label_types_are_per_file_not_per_process(tmp_path, seeds):
    """rr.AnyValues infers a component's type once per process; labels are typed explicitly instead."""
    (gs, _), other = seeds
    game = HFOGame(offense=3, seed=0)
    for k, seed_label in enumerate([7, "7", 7.5]):
        path = tmp_path / f"f{k}.rrd"
        with EpisodeRecorder(path, labels={"seed": seed_label, "size": str(k)}) as rec:
            rec.begin_episode(game, episode=k)
            _play_shoot(game, other[0][0])
            rec.end_episode(game, game.status)
        assert read_episodes(path)[0]["seed"] == seed_label
        assert read_meta(path)["size"] == 0


def test_a_forgotten_close_still_writes_the_queued_episodes(tmp_path, seeds):
    import gc

    (gs, _), _ = seeds
    game = HFOGame(offense=3, seed=0)
    path = tmp_path / "forgotten.rrd"
    rec = EpisodeRecorder(path)
    rec.begin_episode(game, episode=0)
    _play_shoot(game, gs)
    rec.end_episode(game, game.status)
    del rec
    gc.collect()
    assert [e["outcome"] for e in read_episodes(path)] == ["GOAL"]


def test_gym_env_record_option(tmp_path):
    from hfo_sim.envs.gym_env import HFOEnv

    path = tmp_path / "gym.rrd"
    env = HFOEnv(offense=2, record=path)
    played = []
    for ep in range(3):
        env.reset(seed=ep)
        done = False
        while not done:
            _, _, term, trunc, info = env.step(0)
            done = term or trunc
        played.append((info["status"], env.game.episode_cycles))
    env.close()
    eps = read_episodes(path)
    assert [(e["outcome"], e["cycles"]) for e in eps] == played
    assert [e["episode"] for e in eps] == [0, 1, 2]
    assert all(e["env"] == "HFO-v0" and e["offense"] == 2 and e["teammate_policy"] == "scripted" for e in eps)
    assert read_entities(path)["/world/ball"] == sum(c for _, c in played)
    with pytest.raises(ValueError, match="record_mode must be 'all' or 'goals'"):
        HFOEnv(record=tmp_path / "x.rrd", record_mode="eval")
    assert env.game.cycle_hook is None
    unrecorded = HFOEnv(offense=2)
    unrecorded.reset(seed=0)
    assert unrecorded.game.cycle_hook is None
    unrecorded.close()


def test_parallel_env_record_goals(tmp_path):
    from hfo_sim.envs.parallel_env import parallel_env

    path = tmp_path / "pz.rrd"
    env = parallel_env(offense=3, record=path, record_mode="goals")
    goals = []
    for ep in range(400):
        obs, _ = env.reset(seed=ep)
        while env.agents:
            obs, _, _, _, infos = env.step({a: (0 if obs[a]["action_mask"][0] else 4) for a in env.agents})
        if infos["offense_0"]["status"] == "GOAL":
            goals.append((ep, env.game.episode_cycles))
            if len(goals) == 2:
                break
    env.close()
    assert goals, "no always-SHOOT goal in 400 trials"
    eps = read_episodes(path)
    assert [(e["episode"], e["cycles"], e["outcome"]) for e in eps] == [(ep, c, "GOAL") for ep, c in goals]
    assert all(e["env"] == "hfo_v0" and e["offense"] == 3 for e in eps)


# --- hardening: one-line usage errors, --at, a missing graphics adapter --------------------------------

@pytest.mark.parametrize("argv, needle", [
    ([], "the following arguments are required: file"),
    (["x.rrd", "--bogus"], "unrecognized arguments: --bogus"),
    (["x.rrd", "--at", "-3", "--screenshot", "s.png"], "--at must be an int >= 0, got -3"),
    (["x.rrd", "--at", "ten"], "--at must be an int >= 0, got 'ten'"),
])
def test_replay_bad_arguments_are_one_line_exit_2(capsys, argv, needle):
    assert replay.main(argv) == 2
    captured = capsys.readouterr()
    (line,) = captured.err.strip().splitlines()
    assert line.startswith("hfo_sim.replay: error: ") and needle in line and captured.out == ""


def test_replay_at_needs_screenshot_and_a_cycle_of_the_recording(all_file, capsys):
    path = str(all_file[0])
    last = max(e["end"] for e in read_episodes(path))
    assert replay.main([path, "--at", "5"]) == 2
    assert "give --screenshot PNG too" in capsys.readouterr().err
    assert replay.main([path, "--at", str(last + 1), "--screenshot", "s.png"]) == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert f"--at {last + 1} is past the recording's end: the 'cycle' timeline runs 0..{last}" in line


def test_screenshot_without_a_graphics_adapter_says_what_to_install(all_file, tmp_path):
    """The real headless viewer: either it renders (a Vulkan adapter is present) or one line says what to
    install, never its Rust panic."""
    shot = tmp_path / "shot.png"
    proc = subprocess.run([sys.executable, "-m", "hfo_sim.replay", str(all_file[0]), "--screenshot", str(shot)],
                          capture_output=True, text=True, timeout=300)
    if proc.returncode == 0:
        assert shot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        return
    assert proc.returncode == 1
    (line,) = proc.stderr.strip().splitlines()
    assert line.startswith("hfo_sim.replay: error: screenshot failed: ")
    assert "apt-get install mesa-vulkan-drivers" in line and "panicked" not in proc.stderr.replace(line, "")
    assert "stack backtrace" not in proc.stderr


def test_bench_bad_arguments_are_one_line_exit_2(tmp_path, capsys):
    from hfo_sim import bench

    blocker = tmp_path / "file"
    blocker.write_text("x")
    for argv, needle in ((["--bogus"], "unrecognized arguments: --bogus"),
                         (["--only", "nothing"], "invalid choice: 'nothing'"),
                         (["--json", str(blocker / "b.json")], "is not a folder, so the file cannot be written"),
                         (["--json", str(tmp_path)], "is a folder; give a file name")):
        assert bench.main(argv) == 2
        captured = capsys.readouterr()
        (line,) = captured.err.strip().splitlines()
        assert line.startswith("hfo_sim.bench: error: ") and needle in line
        assert captured.out == ""                                     # refused before any benchmark ran
