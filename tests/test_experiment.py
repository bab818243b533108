"""End-to-end tests of ``python -m hfo_sim.train``: files, report numbers, resume, workers, bad input."""

from __future__ import annotations

import csv
import json
import math
import os
import signal
import subprocess
import sys
import time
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
        n_points = cfg["episodes"] // cfg["eval_every"]
        assert arrays["eval_episode"].tolist() == [cfg["eval_every"] * (p + 1) for p in range(n_points)]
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


def test_interrupted_sweep_resumes_to_the_same_results(tmp_path):
    args = ["--domain", "spread", "--method", "psaf", "multi-iql", "--budget", "inf", "3", "--runs", "3",
            "--seed", "5", "--episodes", "300", "--eval-every", "100", "--eval-episodes", "20",
            "--workers", "1", "--no-report", "--quiet"]
    full = tmp_path / "full"
    assert train.main([*args, "--out", str(full)]) == 0
    part = tmp_path / "part"
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    proc = subprocess.Popen([sys.executable, "-m", "hfo_sim.train", *args, "--out", str(part)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env)
    deadline = time.time() + 120
    while time.time() < deadline and len(results.finished_runs(part)) < 2 and proc.poll() is None:
        time.sleep(0.02)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    n_before = len(results.finished_runs(part))
    assert proc.returncode == 130, err.decode()[-500:]
    assert 2 <= n_before < 12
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
    (rrd,) = list((tmp_path / "recordings" / "rec").rglob("*.rrd"))
    episodes = read_episodes(rrd)
    assert len(episodes) == 60 + 2 * 2                   # training and evaluation episodes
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
