"""A domain added in one file plus one registry entry trains, reports and records with nothing else touched."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest

from hfo_sim import domains, replay, train
from hfo_sim.experiment import results
from tests.chain_domain import CHAIN, ChainCore


@pytest.fixture
def chain():
    domains.register(CHAIN)
    yield CHAIN
    domains.unregister(CHAIN.name)


def test_the_chain_core_honours_the_domain_contract():
    core = ChainCore(seed=0)
    core.reset(3)
    assert not core.done and core.deciders() == [0, 1] and core.episode_cycles == 0
    steps = 0
    while not core.done:
        reward, done, cycles = core.step([2, 2])
        steps += 1
        assert cycles == 1 and done == core.done
    assert core.status == "REACHED" and reward == 1.0 and core.episode_cycles == steps <= 5


def test_a_new_domain_trains_reports_and_records(tmp_path, chain, capsys):
    out = tmp_path / "chain"
    assert "chain" in train.build_parser().format_help()
    code = train.main(["--domain", "chain", "--method", "psaf", "multi-iql", "--budget", "inf", "10", "--runs", "2",
                       "--workers", "1", "--seed", "4", "--record", "all", "--out", str(out), "--quiet"])
    assert code == 0, capsys.readouterr().err
    manifest = json.loads((out / "manifest.json").read_text())
    assert {c["domain"] for c in manifest["configs"]} == {"chain"}
    assert manifest["configs"][0]["episodes"] == 60 and manifest["configs"][0]["eval_every"] == 20
    loaded = results.load_all(out)
    assert len(loaded) == 8
    for meta, arrays in loaded:
        assert meta["metrics"] == ["rp", "ts"]
        assert arrays["eval_episode"].tolist() == [0, 20, 40, 60]
        assert np.all((arrays["metric_rp"] >= 0) & (arrays["metric_rp"] <= 100))
        assert np.all((arrays["metric_ts"] >= 1) & (arrays["metric_ts"] <= 30))
        assert len(arrays["train_cycles"]) == 60
        assert set(arrays["train_status"].tolist()) <= {"REACHED", "OUT_OF_TIME"}
        if meta["config"]["method"] == "multi-iql":
            assert arrays["spent_give"].sum() == 0
        elif meta["config"]["budget"] == "10":
            assert arrays["spent_give"].max() <= 10
    # the report: the registry's labels and the primary metric
    rows = {r["config_id"]: r for r in csv.DictReader(open(out / "report" / "summary.csv"))}
    assert sorted(rows) == ["multi-iql_b10", "multi-iql_binf", "psaf_b10", "psaf_binf"]
    assert all(r["primary_metric"] == "rp" and r["domain"] == "chain" for r in rows.values())
    summary = (out / "report" / "summary.md").read_text()
    assert "## chain" in summary and "RP AUC (% x evaluation points)" in summary and "TS AUC (steps" in summary
    assert (out / "report" / "chain_binf_rp.png").is_file() and (out / "report" / "chain_b10_ts.png").is_file()
    # the recordings: the grid track through the core's step_hook
    rec = out / "recordings" / "psaf_binf" / "run_0000.rrd"
    meta = replay.read_meta(rec)
    assert meta == {"domain": "chain", "n_agents": 2, "size": 6, "success": "REACHED"}
    eps = replay.read_episodes(rec)
    train_eps = [e for e in eps if e["phase"] == "train"]
    (psaf_run0,) = [a for m, a in loaded if m["config_id"] == "psaf_binf" and m["run"] == 0]
    assert [e["cycles"] for e in train_eps] == psaf_run0["train_cycles"].tolist()
    assert [e["outcome"] for e in train_eps] == psaf_run0["train_status"].tolist()
    walkers = replay.read_rows(rec, "/world/agents")
    assert walkers[0]["Points2D:labels"] == ["walker_0", "walker_1"]
    assert len(walkers) == sum(e["cycles"] + 1 for e in eps)
    reached = replay.success_episodes(rec, eps)          # the file's own success status, not a fixed list
    assert reached == [e for e in eps if e["outcome"] == "REACHED"] and reached
    assert replay.main([str(rec), "--list"]) == 0
