"""The keeper harness: statistics against hand-computed values, common seeded trials, keepers and
offenses (shipped, user, broken, saved teams), the printed tables and the CLI's bad-input handling."""

from __future__ import annotations

import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.stats import binomtest

import learners
from hfo_sim.constants import Status
from hfo_sim.experiment.team import save_team
from hfo_sim.game import HFOGame
from scripted_keeper.base import KeeperError
from scripted_keeper.evaluate import (OUTCOMES, PROG, compare_keepers, evaluate_keeper, main, mcnemar_exact,
                                      trial_seeds, wilson_interval)
from scripted_keeper.offense import OffenseError, PolicyOffense, TeamOffense, make_offense

ROOT = Path(__file__).resolve().parents[1]
NAMES = [s.name for s in OUTCOMES]


# --- statistics ------------------------------------------------------------------------------------

def test_wilson_interval_hand_values_and_scipy():
    # 5/10, z = 1.95996: centre 0.5, half-width z/(1 + z²/10) * sqrt(0.025 + z²/400) = 0.26340
    lo, hi = wilson_interval(5, 10)
    assert lo == pytest.approx(0.236593, abs=1e-6) and hi == pytest.approx(0.763407, abs=1e-6)
    # 0/20: lower bound 0, upper (z²/20) / (1 + z²/20) = 0.161125
    lo, hi = wilson_interval(0, 20)
    assert lo == 0.0 and hi == pytest.approx(0.161125, abs=1e-6)
    assert wilson_interval(20, 20) == pytest.approx((1 - 0.161125, 1.0), abs=1e-6)
    for k, n in [(3, 17), (50, 100), (999, 1000)]:
        ci = binomtest(k, n).proportion_ci(0.95, method="wilson")
        assert wilson_interval(k, n) == pytest.approx((ci.low, ci.high), abs=1e-12)


@pytest.mark.parametrize("k,n", [(-1, 10), (11, 10), (0, 0)])
def test_wilson_interval_rejects_impossible_counts(k, n):
    with pytest.raises(ValueError, match="0 <= k <= n"):
        wilson_interval(k, n)


def test_mcnemar_exact_hand_value():
    # 8 trials only A conceded, 2 only B, 5 both, 5 neither: p = 2 * P(X <= 2 | 10, 1/2) = 2 * 56 / 1024
    a = np.array([1] * 8 + [0] * 2 + [1] * 5 + [0] * 5, dtype=bool)
    b = np.array([0] * 8 + [1] * 2 + [1] * 5 + [0] * 5, dtype=bool)
    t = mcnemar_exact(a, b)
    assert (t["a_only"], t["b_only"]) == (8, 2)
    assert t["p_value"] == pytest.approx(112 / 1024, rel=1e-12)
    assert mcnemar_exact(b, a)["p_value"] == pytest.approx(112 / 1024, rel=1e-12)
    assert mcnemar_exact(a, a) == {"a_only": 0, "b_only": 0, "p_value": 1.0}
    with pytest.raises(ValueError, match="one length"):
        mcnemar_exact(a, b[:-1])


# --- seeded trials ---------------------------------------------------------------------------------

def test_trial_seeds_depend_only_on_root_seed_and_trial():
    assert trial_seeds(4, 7) == trial_seeds(4, 7)
    assert len({trial_seeds(4, i) for i in range(50)} | {trial_seeds(5, i) for i in range(50)}) == 100
    short = evaluate_keeper("line", "random", 6, seed=11)
    long = evaluate_keeper("line", "random", 12, seed=11)
    np.testing.assert_array_equal(short["statuses"], long["statuses"][:6])
    np.testing.assert_array_equal(short["cycles"], long["cycles"][:6])


def test_same_seed_same_results_and_keepers_share_the_starts():
    a = evaluate_keeper("agent2d", "random", 15, seed=3)
    b = evaluate_keeper("agent2d", "random", 15, seed=3)
    np.testing.assert_array_equal(a["statuses"], b["statuses"])
    np.testing.assert_array_equal(a["cycles"], b["cycles"])
    other = evaluate_keeper("agent2d", "random", 15, seed=4)
    assert not np.array_equal(a["cycles"], other["cycles"])
    # every keeper's trial i starts from the same field: the first view of each trial matches
    firsts = {}
    for spec in ("line", "static"):
        spy = FirstViewSpy(spec)
        evaluate_keeper(spy, "random", 5, seed=3)
        firsts[spec] = spy.first
    assert len(firsts["line"]) == 5 and len({f[0] for f in firsts["line"]}) == 5
    assert firsts["line"] == firsts["static"]


class FirstViewSpy:
    """Wraps a keeper and notes the ball and attacker positions it sees at cycle 0 of every trial."""

    def __init__(self, spec):
        from scripted_keeper.loading import load_keeper

        self.inner = load_keeper(spec)
        self.name = f"spy-{spec}"
        self.first = []

    def reset(self, rng):
        self.inner.reset(rng)

    def act(self, view):
        if view.cycle == 0:
            self.first.append((tuple(view.ball_position.tolist()), tuple(view.attackers.ravel().tolist())))
        return self.inner.act(view)


# --- keepers ---------------------------------------------------------------------------------------

def test_static_keeper_concedes_more_than_agent2d_against_shooters():
    out = compare_keepers(["agent2d", "static"], "shoot", 100, seed=2026)
    agent2d, static = out["results"]
    assert agent2d["keeper"] == "agent2d" and static["keeper"] == "static"
    assert static["counts"]["GOAL"] > agent2d["counts"]["GOAL"] + 30
    assert agent2d["counts"]["CAPTURED_BY_DEFENSE"] > static["counts"]["CAPTURED_BY_DEFENSE"] + 30  # static never catches
    (pair,) = out["pairs"]
    assert (pair["a"], pair["b"]) == ("agent2d", "static")
    goal = int(Status.GOAL)
    ga, gb = agent2d["statuses"] == goal, static["statuses"] == goal
    assert pair["a_only"] == int(np.sum(ga & ~gb)) and pair["b_only"] == int(np.sum(gb & ~ga))
    assert pair["goals_a"] - pair["goals_b"] == pair["a_only"] - pair["b_only"]
    assert pair["p_value"] < 1e-6 and pair["significant"] is True


def test_counts_rates_and_intervals_are_consistent():
    r = evaluate_keeper("line", "scripted", 40, seed=5)
    assert sum(r["counts"].values()) == 40 == r["episodes"]
    assert sum(r["rates"].values()) == pytest.approx(1.0, abs=1e-12)
    for name in NAMES:
        lo, hi = r["ci95"][name]
        assert 0.0 <= lo <= r["rates"][name] <= hi <= 1.0
        assert r["counts"][name] == int(np.sum(r["statuses"] == int(Status[name])))
    goal = r["statuses"] == int(Status.GOAL)
    assert r["mean_cycles_to_goal"] == pytest.approx(r["cycles"][goal].mean())
    assert r["total_cycles"] == int(r["cycles"].sum())
    assert np.all((r["cycles"] >= 1) & (r["cycles"] <= 200))


def test_user_keeper_by_module_path_runs():
    r = evaluate_keeper("tests.keeper_fixtures:CentreKeeper", "scripted", 10, seed=1)
    assert r["keeper"] == "tests.keeper_fixtures:CentreKeeper" and r["keeper_name"] == "centre"
    assert sum(r["counts"].values()) == 10
    # a keeper object works too and is labelled by its name
    from tests.keeper_fixtures import CentreKeeper

    same = evaluate_keeper(CentreKeeper(), "scripted", 10, seed=1)
    assert same["keeper"] == "centre"
    np.testing.assert_array_equal(same["statuses"], r["statuses"])


@pytest.mark.parametrize("cls,message", [
    ("RaisingKeeper", r"keeper 'raising-keeper' raised RuntimeError: the keeper's sensor model broke"),
    ("NaNKeeper", r"keeper 'nan-keeper' returned Move\(x=nan"),
    ("StringKeeper", r"keeper 'string-keeper' returned 'dive left'"),
])
def test_broken_keeper_error_names_it_and_the_trial(cls, message):
    spec = f"tests.evaluate_fixtures:{cls}"
    with pytest.raises(KeeperError, match=message) as info:
        evaluate_keeper(spec, "scripted", 3, seed=0)
    assert spec in str(info.value) and "trial 0 of 3" in str(info.value)


# --- offenses --------------------------------------------------------------------------------------

def test_make_offense_policies_and_bad_specs(tmp_path):
    off = make_offense("shoot")
    assert isinstance(off, PolicyOffense) and off.n_attackers == 3
    assert make_offense("random", 2).n_attackers == 2
    with pytest.raises(OffenseError, match="unknown offense 'goalhanger'; allowed: random, scripted, shoot"):
        make_offense("goalhanger")
    with pytest.raises(OffenseError, match="does not exist"):
        make_offense(str(tmp_path / "team.npz"))
    with pytest.raises(OffenseError, match=r"attackers must be an int in \[1, 4\], got 5"):
        make_offense("shoot", 5)
    bad = tmp_path / "bad.npz"
    bad.write_bytes(b"not a zip file")
    with pytest.raises(OffenseError, match="cannot be used"):
        make_offense(str(bad))


def _train_team(n_agents: int, episodes: int, seed: int):
    """SARSA(λ) learners on the reference 1-D tiles, trained a few HFO episodes against agent2d."""
    rep = learners.make_representation({"kind": "one_d_tiles"})
    rngs = [np.random.default_rng(s) for s in np.random.SeedSequence(seed).spawn(n_agents)]
    agents = [learners.SarsaLambda(4, rep, epsilon=0.3, tie_order=(0, 3, 2, 1), rng=r) for r in rngs]
    game = HFOGame(offense=n_agents, seed=seed)
    for _ in range(episodes):
        for ag in agents:
            ag.begin_episode()
        game.reset()
        prev = [None] * n_agents
        reward = 0.0
        while not game.done:
            actions = []
            for i in game.deciders():
                s = rep.encode(game.observation(i))
                a = agents[i].act(s, explore=True)
                if prev[i] is not None:
                    agents[i].update(prev[i][0], prev[i][1], 0.0, s, a)
                prev[i] = (s, a)
                actions.append(a)
            reward, _, _ = game.step(actions)
        for i in range(n_agents):
            if prev[i] is not None:
                agents[i].update_terminal(prev[i][0], prev[i][1], reward)
    return agents


def test_saved_team_loads_and_plays_identically(tmp_path):
    agents = _train_team(2, 60, seed=9)
    path = save_team(tmp_path / "team.npz", agents, {"config": {"domain": "hfo"}, "run": 0, "seed": 9})
    loaded = make_offense(str(path))
    assert isinstance(loaded, TeamOffense) and loaded.n_attackers == 2
    # the learned greedy policy is not trivial and survives the round trip
    game = HFOGame(offense=2, seed=1)
    greedy, observed = set(), 0
    for t in range(20):
        game.reset(t)
        while not game.done:
            dec = game.deciders()
            for i in dec:
                s = agents[i].rep.encode(game.observation(i))
                a = agents[i].act(s, explore=False)
                assert loaded.agents[i].act(loaded.agents[i].rep.encode(game.observation(i)), explore=False) == a
                greedy.add(a)
                observed += 1
            game.step([0] * len(dec))
    assert observed > 20 and len(greedy) >= 2
    original = evaluate_keeper("agent2d", TeamOffense(agents), 40, seed=13)
    again = evaluate_keeper("agent2d", str(path), 40, seed=13)
    assert again["attackers"] == 2 and again["offense"] == "team.npz"
    np.testing.assert_array_equal(original["statuses"], again["statuses"])
    np.testing.assert_array_equal(original["cycles"], again["cycles"])
    shooters = evaluate_keeper("agent2d", "shoot", 40, seed=13, attackers=2)
    assert not np.array_equal(original["cycles"], shooters["cycles"])
    # the team sets the attacker count: asking for another is an error
    with pytest.raises(OffenseError, match="has 2 attackers, but attackers=3"):
        make_offense(str(path), 3)
    assert main(["--offense", str(path), "--attackers", "3", "--episodes", "2"]) == 2


def test_team_of_another_domain_is_refused(tmp_path):
    agents = _train_team(1, 2, seed=1)
    path = save_team(tmp_path / "pp.npz", agents, {"config": {"domain": "spread"}})
    with pytest.raises(OffenseError, match="trained on 'spread'"):
        make_offense(str(path))


# --- the printed tables ----------------------------------------------------------------------------

CELL = re.compile(r"^(\d+) (\d\.\d{3}) \[(\d\.\d{3}), (\d\.\d{3})\]$")


def _rows(text: str, first_header: str) -> list[list[str]]:
    lines = text.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith(f"| {first_header} |"))
    assert re.fullmatch(r"\|(-+:?\|)+", lines[start + 1])
    rows = []
    for line in lines[start + 2:]:
        if not line.startswith("|"):
            break
        rows.append([c.strip() for c in line.strip("|").split("|")])
    return rows


def test_printed_table_parses_and_matches_the_api(capsys):
    argv = ["--keeper", "agent2d", "--compare", "line", "static", "--offense", "shoot",
            "--episodes", "30", "--seed", "8", "--attackers", "2"]
    assert main(argv) == 0
    out = capsys.readouterr().out
    api = compare_keepers(["agent2d", "line", "static"], "shoot", 30, seed=8, attackers=2)
    rows = _rows(out, "keeper")
    assert [r[0] for r in rows] == ["agent2d", "line", "static"]
    for row, res in zip(rows, api["results"]):
        assert len(row) == 7 and int(row[1]) == 30
        total = 0.0
        for cell, name in zip(row[2:6], NAMES):
            m = CELL.match(cell)
            assert m, cell
            k, rate, lo, hi = int(m[1]), float(m[2]), float(m[3]), float(m[4])
            assert k == res["counts"][name]
            assert rate == pytest.approx(res["rates"][name], abs=5e-4)
            assert (lo, hi) == pytest.approx(res["ci95"][name], abs=5e-4)
            total += rate
        assert total == pytest.approx(1.0, abs=2e-3)
        if row[6] == "n/a":
            assert math.isnan(res["mean_cycles_to_goal"])
        else:
            assert float(row[6]) == pytest.approx(res["mean_cycles_to_goal"], abs=0.05)
    pairs = _rows(out, "keeper A")
    assert [(p[0], p[1]) for p in pairs] == [("agent2d", "line"), ("agent2d", "static"), ("line", "static")]
    for p, q in zip(pairs, api["pairs"]):
        assert [int(v) for v in p[2:6]] == [q["goals_a"], q["goals_b"], q["a_only"], q["b_only"]]
        assert float(p[6]) == pytest.approx(q["p_value"], rel=1e-2)
        assert p[7] == ("yes" if q["p_value"] < 0.05 else "no")
    m = re.search(r"simulated (\d+) cycles in [\d.]+ s: (\d+) cycles/s", out)
    assert m and int(m[1]) == sum(r["total_cycles"] for r in api["results"])


# --- the CLI on bad input --------------------------------------------------------------------------

@pytest.mark.parametrize("argv,needle", [
    (["--keeper", "goalie9000"], "unknown keeper spec 'goalie9000'"),
    (["--keeper", "tests.keeper_fixtures:NoActKeeper"], "NoActKeeper is not a keeper"),
    (["--keeper", "no_such_module_xyz:Keeper"], "no module 'no_such_module_xyz' on the import path"),
    (["--keeper", "no/such/file.py:Keeper"], "no such file 'no/such/file.py'"),
    (["--offense", "goalhanger"], "unknown offense 'goalhanger'"),
    (["--offense", "missing/team.npz"], "offense team file 'missing/team.npz' does not exist"),
    (["--episodes", "0"], "--episodes must be an int >= 1, got 0"),
    (["--seed", "-1"], "--seed must be an int >= 0"),
    (["--attackers", "5"], "attackers must be an int in [1, 4], got 5"),
    (["--frames-per-trial", "0"], "--frames-per-trial must be an int >= 1"),
    (["--record", "everything"], "invalid choice: 'everything'"),
])
def test_cli_bad_input_one_line_exit_2(capsys, argv, needle):
    assert main([*argv, "--episodes", "2"] if "--episodes" not in argv else argv) == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0], captured.err
    assert lines[0].startswith("scripted_keeper.evaluate: error: ")
    assert captured.out == ""


def test_cli_keeper_that_raises_is_a_bug_in_its_code_exit_1_with_its_traceback():
    spec = "tests.evaluate_fixtures:RaisingKeeper"
    proc = subprocess.run([sys.executable, "-m", "scripted_keeper.evaluate", "--keeper", spec,
                           "--episodes", "3", "--offense", "shoot"], cwd=ROOT, capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode == 1
    assert proc.stderr.startswith("Traceback (most recent call last):")
    assert 'evaluate_fixtures.py", line' in proc.stderr and "in act" in proc.stderr   # the keeper's own frame
    assert "RuntimeError: the keeper's sensor model broke" in proc.stderr
    last = proc.stderr.strip().splitlines()[-1]
    assert last.startswith("scripted_keeper.evaluate: error: ") and "raised RuntimeError" in last and spec in last


def test_cli_keeper_returning_an_invalid_command_exits_1_naming_it(capsys):
    assert main(["--compare", "agent2d", "tests.evaluate_fixtures:StringKeeper", "--episodes", "2"]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "keeper 'string-keeper' returned 'dive left'" in err[0]


# --- recording ---------------------------------------------------------------------------------------

def test_record_goals_writes_one_file_per_keeper_with_its_goals(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    argv = ["--compare", "agent2d", "static", "--offense", "shoot", "--episodes", "8", "--seed", "4", "--record", "goals"]
    assert main(argv) == 0
    out = capsys.readouterr().out
    api = compare_keepers(["agent2d", "static"], "shoot", 8, seed=4)
    for res in api["results"]:
        path = Path("recordings") / "keepers" / "shoot_seed4" / f"{res['keeper']}.rrd"
        assert path.is_file() and path.stat().st_size > 0
        assert f"recorded {res['counts']['GOAL']} goals conceded by {res['keeper']} to {path}\n" in out
    assert api["results"][1]["counts"]["GOAL"] > 0
    assert main(argv) == 0                                    # the same files again: never overwritten silently
    assert capsys.readouterr().out.count("(replacing its earlier recording)") == 2


def test_recorder_gets_exactly_the_goal_trials(tmp_path):
    from hfo_sim.recording import EpisodeRecorder

    rec = EpisodeRecorder(tmp_path / "line.rrd", mode="goals", labels={"keeper": "line"})
    try:
        res = evaluate_keeper("line", "scripted", 10, seed=6, recorder=rec)
    finally:
        rec.close()
    goals = np.flatnonzero(res["statuses"] == int(Status.GOAL))
    assert len(goals) > 0
    assert [row["trial"] for row in rec.recorded] == goals.tolist()
    assert [row["cycles"] for row in rec.recorded] == res["cycles"][goals].tolist()
    assert all(row["outcome"] == "GOAL" and row["keeper"] == "line" for row in rec.recorded)


def test_team_saved_by_train_cli_plays(tmp_path, capsys):
    from hfo_sim import train

    team = tmp_path / "team.npz"
    assert train.main(["--domain", "hfo", "--method", "multi-iql", "--episodes", "4", "--eval-every", "2",
                       "--eval-episodes", "2", "--attackers", "2", "--runs", "1", "--workers", "1",
                       "--out", str(tmp_path / "run"), "--save-agents", str(team), "--quiet", "--no-report"]) == 0
    capsys.readouterr()
    assert main(["--offense", str(team), "--episodes", "5", "--seed", "2"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("keepers v 2 team.npz attackers: 5 trials each, seed 2")
    assert _rows(out, "keeper")[0][:2] == ["agent2d", "5"]


# --- hardening: files that are not teams, keeper plug-ins by path -----------------------------------

def _not_teams(folder: Path) -> dict[str, Path]:
    import pickle

    files = {}
    files["text"] = folder / "notes.npz"
    files["text"].write_text("just some text")
    files["pickle"] = folder / "pickled.npz"
    files["pickle"].write_bytes(pickle.dumps({"agents": [1, 2, 3]}))
    npy = folder / "objects.npy"
    np.save(npy, np.array([{"a": 1}], dtype=object), allow_pickle=True)
    files["object npy"] = npy.rename(folder / "objects.npz")
    files["object npz"] = folder / "object_entries.npz"
    np.savez(files["object npz"], team_meta=np.array([{"a": 1}], dtype=object))
    files["other npz"] = folder / "weights.npz"
    np.savez(files["other npz"], w=np.arange(3))
    return files


def test_an_offense_file_that_is_not_a_team_is_one_line_naming_it(tmp_path, capsys):
    for kind, path in _not_teams(tmp_path).items():
        assert main(["--offense", str(path), "--episodes", "2"]) == 2, kind
        (line,) = capsys.readouterr().err.strip().splitlines()
        assert line.startswith(f"{PROG}: error: offense team file {str(path)!r} cannot be used: "), line
        assert "not a team file saved by hfo_sim.train --save-agents" in line, line
        assert "allow_pickle" not in line and "pickle.load" not in line, line


KEEPER_FILE = '''
from scripted_keeper.base import Move


class PostKeeper:
    name = "post"

    def reset(self, rng):
        pass

    def act(self, view):
        return Move(52.0, 3.0)


class BrokenInit:
    name = "broken"

    def __init__(self):
        raise ValueError("no calibration file")

    def reset(self, rng):
        pass

    def act(self, view):
        return Move(52.0, 0.0)
'''


def test_a_keeper_plugin_loads_from_a_file_path(tmp_path, capsys, monkeypatch):
    plugin = tmp_path / "plugins" / "my_keeper.py"
    plugin.parent.mkdir()
    plugin.write_text(KEEPER_FILE)
    monkeypatch.chdir(tmp_path)
    spec = "plugins/my_keeper.py:PostKeeper"
    r = evaluate_keeper(spec, "scripted", 5, seed=1)
    assert r["keeper"] == spec and r["keeper_name"] == "post" and r["episodes"] == 5
    assert main(["--keeper", spec, "--episodes", "3"]) == 0
    assert "| plugins/my_keeper.py:PostKeeper | 3 |" in capsys.readouterr().out
    # the module name alone is not on the import path: say so, and how to give the file
    assert main(["--keeper", "plugins.nope:PostKeeper", "--episodes", "3"]) == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert "no module 'plugins.nope' on the import path" in line and "path/to/nope.py:PostKeeper" in line


def test_a_keeper_whose_constructor_raises_exits_1_with_its_traceback(tmp_path, capsys):
    plugin = tmp_path / "k.py"
    plugin.write_text(KEEPER_FILE)
    assert main(["--keeper", f"{plugin}:BrokenInit", "--episodes", "3"]) == 1
    err = capsys.readouterr().err
    assert err.startswith("Traceback (most recent call last):") and "ValueError: no calibration file" in err
    assert f'{plugin}", line' in err                                    # the plug-in's own frame
    assert err.strip().splitlines()[-1].startswith(f"{PROG}: error: keeper spec")
