"""End-to-end tests of ``python -m hfo_sim.train``: files, report numbers, resume, workers, bad input."""

from __future__ import annotations

import csv
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from hfo_sim import train
from hfo_sim.experiment import results

TINY = {
    "hfo": ["--episodes", "6", "--eval-every", "3", "--eval-episodes", "3"],
    "predator-prey": ["--episodes", "4", "--eval-every", "2", "--grid-size", "6", "--max-steps", "300"],
    "spread": ["--episodes", "40", "--eval-every", "20", "--eval-episodes", "5"],
}


def _train(*args) -> int:
    return train.main([*args, "--quiet"])


def _arrays_by_run(root: Path) -> dict:
    out = {}
    for meta, arrays in results.load_all(root):
        out[(meta["config_id"], meta["run"])] = (meta["seed"], arrays)
    return out


def _assert_same_results(a: Path, b: Path) -> None:
    ra, rb = _arrays_by_run(a), _arrays_by_run(b)
    assert sorted(ra) == sorted(rb)
    for key in ra:
        (sa, xa), (sb, xb) = ra[key], rb[key]
        assert sa == sb
        assert sorted(xa) == sorted(xb)
        for name in xa:
            np.testing.assert_array_equal(xa[name], xb[name], err_msg=f"{key} {name}")


@pytest.mark.parametrize("domain", ["hfo", "predator-prey", "spread"])
def test_tiny_sweep_files_and_report(tmp_path, domain):
    out = tmp_path / domain
    code = _train("--domain", domain, "--method", "psaf", "multi-iql", "--budget", "inf", "5",
                  "--runs", "2", "--workers", "1", "--seed", "3", "--out", str(out), *TINY[domain])
    assert code == 0
    manifest = json.loads((out / "manifest.json").read_text())
    assert [c["method"] for c in manifest["configs"]] == ["psaf", "psaf", "multi-iql", "multi-iql"]
    assert manifest["versions"]["numpy"] == np.__version__
    files = results.finished_runs(out)
    assert len(files) == 8 // 2 * 2          # 2 methods x 2 budgets x 2 runs
    metric = {"hfo": "gp", "predator-prey": "tg", "spread": "ars"}[domain]
    per_config: dict[str, list[np.ndarray]] = {}
    for meta, arrays in results.load_all(out):
        cfg = meta["config"]
        # an evaluation of the untrained team at episode 0, then every eval_every (none at 0 for Predator-Prey)
        first = [0] if cfg["eval_episodes"] > 0 else []
        expected = first + [cfg["eval_every"] * (p + 1) for p in range(cfg["episodes"] // cfg["eval_every"])]
        n_points = len(expected)
        assert arrays["eval_episode"].tolist() == expected
        curve = arrays[f"metric_{metric}"]
        assert curve.shape == (n_points,) and np.all(np.isfinite(curve))
        assert len(arrays["train_cycles"]) == cfg["episodes"]
        spent = arrays["spent_give"]
        assert np.all(np.diff(spent, axis=0) >= 0)                    # budget spent never falls
        if cfg["method"] == "multi-iql":
            assert spent.sum() == 0 and arrays["spent_ask"].sum() == 0
        if cfg["budget"] == "5":
            assert spent.max() <= 5 and arrays["spent_ask"].max() <= 5
        if domain == "hfo":
            assert np.all((curve >= 0) & (curve <= 100))
        per_config.setdefault(meta["config_id"], []).append(curve)
    # the report's numbers come from the run files
    summary = list(csv.DictReader(open(out / "report" / "summary.csv")))
    by_id = {row["config_id"]: row for row in summary}
    assert sorted(by_id) == sorted(per_config)
    for cid, curves in per_config.items():
        row = by_id[cid]
        assert row["primary_metric"] == metric and int(row["runs"]) == len(curves)
        auc = np.mean([np.trapezoid(c, dx=1.0) for c in curves])
        assert float(row[f"{metric}_auc_mean"]) == pytest.approx(auc, rel=1e-9, abs=1e-12)
        final = np.mean([c[-1] for c in curves])
        assert float(row[f"{metric}_final_mean"]) == pytest.approx(final, rel=1e-9, abs=1e-12)
    assert (out / "report" / "summary.md").is_file()
    assert list((out / "report").glob("*.png"))
    # tidy CSVs that pandas reads
    pd = pytest.importorskip("pandas")
    curves = pd.read_csv(out / "curves.csv")
    assert set(curves["metric"]) >= {metric}
    assert len(curves[curves["metric"] == metric]) == sum(len(c) for cs in per_config.values() for c in cs)


def test_one_and_two_workers_give_identical_results(tmp_path):
    args = ["--domain", "spread", "--method", "psaf", "adhoctd", "--budget", "inf", "--runs", "2",
            "--seed", "11", "--no-report", *TINY["spread"]]
    assert _train(*args, "--workers", "1", "--out", str(tmp_path / "w1")) == 0
    assert _train(*args, "--workers", "2", "--out", str(tmp_path / "w2")) == 0
    _assert_same_results(tmp_path / "w1", tmp_path / "w2")


#: ``python -m hfo_sim.train`` whose process gets a real SIGINT right after its second run file is written:
#: where the interrupt lands depends on no machine's speed.
TRAIN_INTERRUPTED_AFTER_2_RUNS = """
import os, signal, sys
signal.signal(signal.SIGINT, signal.default_int_handler)   # a background parent may have ignored SIGINT
from hfo_sim import train
from hfo_sim.cli import exit_process
from hfo_sim.experiment import results
write, written = results.write_run, []
def write_then_interrupt(*args, **kwargs):
    write(*args, **kwargs)
    written.append(args[0])
    if len(written) == 2:
        os.kill(os.getpid(), signal.SIGINT)
results.write_run = write_then_interrupt
exit_process(train.main(sys.argv[1:]))
"""


def test_interrupted_sweep_resumes_to_the_same_results(tmp_path):
    args = ["--domain", "spread", "--method", "psaf", "multi-iql", "--budget", "inf", "3", "--runs", "3",
            "--seed", "5", "--episodes", "300", "--eval-every", "100", "--eval-episodes", "20",
            "--workers", "1", "--no-report", "--quiet"]
    full = tmp_path / "full"
    assert train.main([*args, "--out", str(full)]) == 0
    part = tmp_path / "part"
    proc = subprocess.run([sys.executable, "-c", TRAIN_INTERRUPTED_AFTER_2_RUNS, *args, "--out", str(part)],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 130, proc.stderr[-500:]
    assert proc.stderr.strip().endswith(f"continue with --resume {part}")
    assert len(results.finished_runs(part)) == 2
    assert not list(part.rglob("*.tmp"))           # nothing half-written
    assert train.main([*args, "--resume", str(part)]) == 0
    _assert_same_results(full, part)


def test_resume_with_other_configuration_is_refused(tmp_path, capsys):
    out = tmp_path / "r"
    assert _train("--domain", "spread", "--runs", "1", "--out", str(out), "--no-report", *TINY["spread"]) == 0
    capsys.readouterr()
    code = _train("--domain", "spread", "--method", "adhoctd", "--resume", str(out), "--no-report", *TINY["spread"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and "another configuration" in err[0]


@pytest.mark.parametrize("argv, needle", [
    (["--method", "nope"], "--method"),
    (["--domain", "chess"], "--domain"),
    (["--budget", "-3"], "budget"),
    (["--episodes", "0"], "--episodes"),
    (["--alpha", "1.5"], "--alpha"),
    (["--domain", "spread", "--offense", "2"], "--offense"),
])
def test_bad_input_is_one_line_and_exit_2(argv, needle, capsys):
    assert train.main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and needle in err[0]


def test_unwritable_out_is_exit_2(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    assert train.main(["--domain", "spread", "--out", str(blocker / "sub"), *TINY["spread"]]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "not writable" in err[0]


def test_record_all_logs_sharing_events_into_the_replay(tmp_path, monkeypatch):
    from hfo_sim.replay import read_episodes, read_rows

    monkeypatch.chdir(tmp_path)
    out = tmp_path / "rec"
    assert _train("--domain", "spread", "--method", "psaf", "--runs", "1", "--out", str(out), "--no-report",
                  "--record", "all", "--episodes", "60", "--eval-every", "30", "--eval-episodes", "2") == 0
    (rrd,) = list((out / "recordings").rglob("*.rrd"))
    episodes = read_episodes(rrd)
    assert len(episodes) == 60 + 3 * 2                   # training and evaluation episodes (at 0, 30, 60)
    (meta, arrays), = results.load_all(out)
    shared = [t for r in read_rows(rrd, "/events") for t in r["TextLog:text"] if "-> agent" in t]
    assert len(shared) == len(arrays["event_episode"]) > 0
    assert [e["outcome"] for e in episodes if e["phase"] == "train"] == arrays["train_status"].tolist()


def test_ray_backend_gives_the_local_results(tmp_path):
    pytest.importorskip("ray", reason="the ray extra is not installed (pip install '.[ray]')")
    args = ["--domain", "spread", "--method", "psaf", "--runs", "2", "--seed", "4", "--no-report",
            "--workers", "2", *TINY["spread"]]
    assert _train(*args, "--out", str(tmp_path / "local")) == 0
    assert _train(*args, "--backend", "ray", "--out", str(tmp_path / "ray")) == 0
    _assert_same_results(tmp_path / "local", tmp_path / "ray")


def test_predator_prey_protocol_runs_on_a_5x5_torus_unless_told():
    parse = train.build_parser().parse_args
    (cfg,) = train.configs_from_args(parse(["--domain", "predator-prey"]))
    assert dict(cfg.domain_options) == {"size": 5} and cfg.episodes == 10_000 and cfg.learner == "q"
    (cfg,) = train.configs_from_args(parse(["--domain", "predator-prey", "--grid-size", "10"]))
    assert dict(cfg.domain_options) == {"size": 10}


# --- resume from the manifest, output folders ---------------------------------------------------

RESUMABLE = ["--domain", "spread", "--method", "psaf", "multi-iql", "--budget", "inf", "3", "--runs", "2",
             "--seed", "6", "--workers", "1", "--no-report", *TINY["spread"]]


def test_resume_needs_only_the_folder_and_given_flags_must_agree(tmp_path, capsys):
    full, part = tmp_path / "full", tmp_path / "part"
    assert _train(*RESUMABLE, "--out", str(full)) == 0
    assert _train(*RESUMABLE, "--out", str(part)) == 0
    for path in results.finished_runs(part)[1::2]:          # an interrupted sweep: half its runs missing
        path.unlink()
    capsys.readouterr()
    # flags that agree are accepted: methods and budgets as sets, in any order
    assert _train("--resume", str(part), "--method", "multi-iql", "psaf", "--budget", "3", "inf",
                  "--domain", "spread", "--runs", "2", "--no-report") == 0
    _assert_same_results(full, part)
    results.finished_runs(part)[0].unlink()
    assert _train("--resume", str(part), "--no-report") == 0          # the folder alone is enough
    _assert_same_results(full, part)
    capsys.readouterr()
    assert _train("--resume", str(part), "--episodes", "80", "--method", "psaf") == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert "--episodes 80 (the folder's: 40)" in line and "--method psaf (the folder's: psaf multi-iql)" in line


def test_resume_accepts_domain_settings_given_at_their_default(tmp_path, capsys):
    out = tmp_path / "pp"
    assert _train("--domain", "predator-prey", "--runs", "1", "--out", str(out), "--no-report",
                  "--episodes", "4", "--eval-every", "2", "--max-steps", "300") == 0
    results.finished_runs(out)[0].unlink()
    assert _train("--resume", str(out), "--grid-size", "5", "--max-steps", "300", "--no-report") == 0
    assert _train("--resume", str(out), "--grid-size", "6", "--no-report") == 2
    assert "--grid-size 6 (the folder's: 5)" in capsys.readouterr().err


def test_resume_and_out_together_are_refused(tmp_path, capsys):
    out = tmp_path / "r"
    assert _train(*TINY["spread"], "--domain", "spread", "--out", str(out), "--no-report") == 0
    capsys.readouterr()
    assert _train("--resume", str(out), "--out", str(tmp_path / "elsewhere")) == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert "--out cannot be combined with it" in line and not (tmp_path / "elsewhere").exists()


def test_out_into_a_folder_of_other_files_is_refused(tmp_path, capsys):
    other = tmp_path / "papers"
    other.mkdir()
    (other / "notes.txt").write_text("mine")
    assert _train("--domain", "spread", "--out", str(other), *TINY["spread"]) == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert "is a folder of other files" in line
    assert sorted(p.name for p in other.iterdir()) == ["notes.txt"]            # nothing was added
    empty = tmp_path / "empty"
    empty.mkdir()
    assert _train("--domain", "spread", "--out", str(empty), "--no-report", *TINY["spread"]) == 0


@pytest.mark.parametrize("content, needle", [
    ("[1, 2, 3]", "not a manifest of hfo_sim.train (a JSON list, expected an object)"),
    ('{"configs": [', "not a readable manifest (JSONDecodeError"),
    ('{"configs": 3, "runs": 1, "seed": 0}', "not a manifest of hfo_sim.train (TypeError"),
])
def test_a_bad_manifest_is_one_line_naming_the_file(tmp_path, capsys, content, needle):
    from hfo_sim import report

    out = tmp_path / "r"
    assert _train("--domain", "spread", "--out", str(out), "--no-report", *TINY["spread"]) == 0
    (out / "manifest.json").write_text(content)
    capsys.readouterr()
    assert _train("--resume", str(out)) == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert str(out / "manifest.json") in line and needle in line
    if "configs" not in content or content.startswith('{"configs": ['):
        assert report.main([str(out)]) == 2
        (line,) = capsys.readouterr().err.strip().splitlines()
        assert str(out / "manifest.json") in line and needle in line


# --- validation before anything is created ------------------------------------------------------

@pytest.mark.parametrize("argv, needle", [
    (["--attackers", "9"], "--attackers must be an int in [1, 4], got 9"),
    (["--domain", "predator-prey", "--grid-size", "1"], "--grid-size must be an int in [3, 100], got 1"),
    (["--domain", "predator-prey", "--grid-size", "2"], "--grid-size must be an int in [3, 100], got 2"),
    (["--domain", "predator-prey", "--grid-size", "100000"], "--grid-size must be an int in [3, 100]"),
    (["--domain", "spread", "--eval-episodes", "0"], "--eval-episodes 0 is only allowed for predator-prey"),
    (["--runs", "99999999999"], "--runs must be an int in [1, 10,000]"),
    (["--episodes", "999999999999"], "--episodes must be an int in [1, 1,000,000]"),
    (["--eval-episodes", "10000000"], "--eval-episodes must be an int in [0, 100,000]"),
    (["--max-steps", "10000000"], "--max-steps must be an int in [1, 100,000]"),
    (["--workers", "100000"], "--workers must be an int in [1, 256]"),
    (["--address", "127.0.0.1:6379"], "--address joins a Ray cluster and needs --backend ray"),
    (["--record-evals", "5"], "--record-evals selects evaluations to record"),
    (["--record", "eval", "--record-evals", "0"], "would record nothing"),
    (["--offense", "3"], "is --attackers"),
])
def test_bad_input_is_refused_at_parse_time_before_anything_is_created(tmp_path, capsys, argv, needle):
    out = tmp_path / "never"
    assert train.main([*argv, "--out", str(out)]) == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert line.startswith("hfo_sim.train: error: ") and needle in line, line
    assert not out.exists()


def test_help_states_the_upper_limits(capsys):
    assert train.main(["--help"]) == 0
    text = " ".join(capsys.readouterr().out.split())
    for limit in ("1 to 1,000,000", "1 to 10,000", "0 to 100,000", "3 to 100", "1 to 4", "1 to 256"):
        assert limit in text, limit


def test_ray_backend_without_the_extra_is_refused_before_anything_is_created(tmp_path, monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "ray", None)          # as if the ray extra were not installed
    out = tmp_path / "never"
    assert train.main(["--backend", "ray", "--out", str(out), *TINY["spread"], "--domain", "spread"]) == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert "--backend ray needs the ray extra: pip install 'hfo_sim[ray]'" in line and not out.exists()


# --- recordings ------------------------------------------------------------------------------------

def test_recordings_of_two_sweeps_never_share_a_path(tmp_path, monkeypatch, capsys):
    from hfo_sim.replay import read_episodes

    monkeypatch.chdir(tmp_path)
    roots = [tmp_path / "a" / "sweep", tmp_path / "b" / "sweep"]          # the same folder name
    for root, seed in zip(roots, ("1", "2")):
        assert _train("--domain", "spread", "--out", str(root), "--seed", seed, "--record", "all", "--no-report",
                      *TINY["spread"]) == 0
        assert f"recordings: 1 file in {root / 'recordings'}" in capsys.readouterr().out
    files = [root / "recordings" / "psaf_binf" / "run_0000.rrd" for root in roots]
    seeds = [{e["seed"] for e in read_episodes(f)} for f in files]
    assert len(seeds[0]) == len(seeds[1]) == 1 and seeds[0] != seeds[1]
    assert not (tmp_path / "recordings").exists()


def test_record_evals_selects_every_nth_evaluation_or_none(tmp_path):
    from hfo_sim.replay import read_episodes

    args = ["--domain", "spread", "--episodes", "80", "--eval-every", "20", "--eval-episodes", "2",
            "--record", "all", "--no-report"]
    for n, expected in (("2", [0, 40, 80]), ("0", [])):
        out = tmp_path / f"every{n}"
        assert _train(*args, "--record-evals", n, "--out", str(out)) == 0
        (rrd,) = (out / "recordings").rglob("*.rrd")
        eps = read_episodes(rrd)
        assert sorted({e["episode"] for e in eps if e["phase"] == "eval"}) == expected
        assert [e["episode"] for e in eps if e["phase"] == "train"] == list(range(80))


def test_record_goals_on_the_default_protocol_warns_of_its_size(capsys):
    parse = train.build_parser().parse_args
    configs = train.configs_from_args(parse([]))
    assert train.recorded_evaluations(configs, 1, 1) == 501 * 100     # HFO: 100 episodes at 0 and every 20 of 10,000
    train._warn_recording_size(parse(["--record", "goals"]), configs, 1)
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert "may record up to 50,100 evaluation episodes" in line and "--record-evals N" in line
    assert "--record-evals 0 only training episodes" in line and "MB" in line
    train._warn_recording_size(parse(["--record", "goals", "--record-evals", "50"]), configs, 1)
    assert capsys.readouterr().err == ""                                # 1,000 episodes: no warning


# --- files -----------------------------------------------------------------------------------------

def test_every_file_respects_the_umask(tmp_path):
    out = tmp_path / "u"
    old = os.umask(0o027)
    try:
        assert _train("--domain", "spread", "--out", str(out), "--save-agents", str(tmp_path / "team.npz"),
                      "--workers", "1", *TINY["spread"]) == 0
    finally:
        os.umask(old)
    files = [p for p in [*out.rglob("*"), tmp_path / "team.npz"] if p.is_file()]
    names = {p.name for p in files}
    assert {"manifest.json", "run_0000.npz", "team.npz", "curves.csv", "summary.md", "pairwise_tests.csv"} <= names
    assert any(p.suffix == ".png" for p in files)
    assert {p.name: oct(p.stat().st_mode & 0o777) for p in files} == {p.name: "0o640" for p in files}


def test_csvs_have_a_header_without_rows_and_lf_line_endings(tmp_path):
    pd = pytest.importorskip("pandas")
    out = tmp_path / "one"
    assert _train("--domain", "spread", "--out", str(out), *TINY["spread"]) == 0      # one method: no test
    tests = pd.read_csv(out / "report" / "pairwise_tests.csv")
    assert tests.empty and {"method_a", "method_b", "p", "verdict", "better"} <= set(tests.columns)
    events = pd.read_csv(out / "events.csv")                                          # psaf shared nothing yet?
    assert {"config_id", "method", "budget", "run"} <= set(events.columns)
    for csv_file in [*out.glob("*.csv"), *(out / "report").glob("*.csv")]:
        data = csv_file.read_bytes()
        assert b"\r" not in data and data.endswith(b"\n"), csv_file.name


def test_a_rerun_run_says_it_replaces_its_unfinished_recording(tmp_path, capsys):
    out = tmp_path / "r"
    args = ["--domain", "spread", "--record", "all", "--no-report", *TINY["spread"]]
    assert _train(*args, "--out", str(out)) == 0
    assert "replaced the recording" not in capsys.readouterr().out
    results.run_path(out, "psaf_binf", 0).unlink()           # as if interrupted after its recording began
    assert _train("--resume", str(out), "--record", "all", "--no-report") == 0
    text = capsys.readouterr().out
    rrd = out.resolve() / "recordings" / "psaf_binf" / "run_0000.rrd"
    assert f"replaced the recording of an earlier, unfinished attempt: {rrd}" in text
