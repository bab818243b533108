"""Tests of ``hfo_sim.report`` on synthetic sweep folders with known numbers.

Every number the report writes is checked against a hand computation from the literal curves below
(trapezoid sums written out, sample variances, Student-t quantiles from a t table, Welch's test
from its formula), not against the functions under test.
"""

from __future__ import annotations

import csv
import math
import struct
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy import stats

from hfo_sim import report
from hfo_sim.experiment import results
from hfo_sim.experiment.config import RunConfig

NAN = math.nan
EPISODES = np.array([20, 40, 60, 80, 100])
# Student-t 97.5% quantiles (t table): 1 and 2 degrees of freedom.
T975 = {1: 12.706204736174707, 2: 4.302652729749464}

GP = {  # HFO GP curves (%), per config, per run
    "psaf_b150": [[0, 10, 20, 30, 40], [0, 20, 30, 40, 50], [10, 20, 30, 40, 60]],
    "adhoctd_b150": [[0, 5, 10, 15, 20], [0, 5, 5, 10, 10], [5, 5, 10, 10, 15]],
    "multi-iql_b150": [[0, 0, 5, 5, 10]],
    "psaf_binf": [[10, 20, 30, 40, 50], [20, 30, 40, 50, 60]],
    "adhoctd_binf": [[10, 10, 20, 30, 40], [0, 10, 20, 30, 30]],
}
GP_AUC = {  # hand trapezoid sums: sum of (c[i] + c[i+1]) / 2
    "psaf_b150": [5 + 15 + 25 + 35, 10 + 25 + 35 + 45, 15 + 25 + 35 + 50],       # 80, 115, 125
    "adhoctd_b150": [2.5 + 7.5 + 12.5 + 17.5, 2.5 + 5 + 7.5 + 10, 5 + 7.5 + 10 + 12.5],  # 40, 25, 35
    "multi-iql_b150": [0 + 2.5 + 5 + 7.5],
    "psaf_binf": [15 + 25 + 35 + 45, 25 + 35 + 45 + 55],                      # 120, 160
    "adhoctd_binf": [10 + 15 + 25 + 35, 5 + 15 + 25 + 30],                    # 85, 75
}
TG = {  # HFO TG curves (cycles), NaN where no goal
    "psaf_b150": [[NAN, 150, 140, NAN, 120], [NAN, 160, 130, 120, 110], [150, 140, 130, 120, NAN]],
    "adhoctd_b150": [[NAN, 170, 160, 150, 150], [NAN, NAN, 170, 160, 160], [160, 160, 150, 150, 140]],
    "multi-iql_b150": [[NAN, NAN, 180, 170, 170]],
    "psaf_binf": [[160, 150, 140, 130, 120], [150, 140, 130, 120, 110]],
    "adhoctd_binf": [[170, 160, 150, 140, 130], [NAN, 160, 150, 140, 140]],
}
TG_POINTMEAN = {
    "psaf_b150": [(150 + 140 + 120) / 3, (160 + 130 + 120 + 110) / 4, (150 + 140 + 130 + 120) / 4],
    "adhoctd_b150": [(170 + 160 + 150 + 150) / 4, (170 + 160 + 160) / 3, (160 + 160 + 150 + 150 + 140) / 5],
}
FINAL_GIVE = {  # spent_give per agent at the last evaluation point, per run
    "psaf_b150": [[10, 20, 30], [12, 18, 30], [20, 20, 20]],                 # teams 60, 60, 60
    "adhoctd_b150": [[150, 150, 100], [150, 120, 150], [90, 150, 150]],      # teams 400, 420, 390
    "multi-iql_b150": [[0, 0, 0]],
    "psaf_binf": [[40, 50, 60], [30, 30, 30]],                                # teams 150, 90
    "adhoctd_binf": [[400, 500, 600], [300, 300, 300]],                      # teams 1500, 900
}
N_EVENTS = {"psaf_b150": [4, 2, 0], "adhoctd_b150": [3, 3, 3], "multi-iql_b150": [0],
            "psaf_binf": [5, 1], "adhoctd_binf": [2, 2]}
SPREAD_ARS = [[-0.9, -0.5, -0.2, 0.1, 0.3], [-0.8, -0.6, -0.1, 0.2, 0.2]]


def _events(n: int, rng: np.random.Generator, kind: str) -> dict[str, np.ndarray]:
    cols = {c: rng.integers(0, 500, n) for c in ("episode", "step", "state_id", "partaker_n_visit",
                                                 "partaker_m_visit", "sharer_n_visit", "sharer_m_visit")}
    cols["partaker"] = rng.integers(0, 3, n)
    cols["sharer"] = (cols["partaker"] + 1) % 3
    cols["action"] = rng.integers(0, 4, n)
    cols["value"] = np.full(n, NAN) if kind == "advice" else rng.normal(size=n)
    cols["kind"] = np.array([kind] * n, dtype="<U8")
    cols["used"] = np.arange(n) % 2 == 0  # rows 0, 2, 4, ... were used
    return {f"event_{k}": v for k, v in cols.items()}


def _write(root: Path, cfg: RunConfig, run: int, curves: dict[str, list], final_give, n_events: int,
           rng: np.random.Generator) -> None:
    final_give = np.asarray(final_give, dtype=np.int64)
    frac = np.linspace(0.2, 1.0, len(EPISODES))[:, None]
    give = np.floor(frac * final_give).astype(np.int64)
    give[-1] = final_give
    arrays = {"eval_episode": EPISODES, "spent_give": give, "spent_ask": give * 2,
              "train_cycles": np.full(100, 50), "train_status": np.full(100, "GOAL")}
    for m, c in curves.items():
        arrays[f"metric_{m}"] = np.asarray(c, dtype=np.float64)
    if cfg.method != "multi-iql":
        arrays.update(_events(n_events, rng, "advice" if cfg.method == "adhoctd" else "q_value"))
    meta = dict(config=cfg.to_dict(), config_id=cfg.config_id, run=run, seed=1000 + run,
                n_agents=final_give.shape[0], metrics=list(curves), elapsed_s=1.0)
    results.write_run(results.run_path(root, cfg.config_id, run), meta, arrays)


def build_sweep(root: Path) -> Path:
    rng = np.random.default_rng(7)
    configs = []
    for cid in GP:
        method, b = cid.rsplit("_b", 1)
        cfg = RunConfig(domain="hfo", method=method, budget=math.inf if b == "inf" else int(b), episodes=100)
        configs.append(cfg)
        for r in range(len(GP[cid])):
            _write(root, cfg, r, {"gp": GP[cid][r], "tg": TG[cid][r]}, FINAL_GIVE[cid][r], N_EVENTS[cid][r], rng)
    results.write_manifest(root, {"configs": [c.to_dict() for c in configs], "command": ["hfo_sim.train", "x"]})
    return root


def build_spread(root: Path) -> Path:
    rng = np.random.default_rng(3)
    cfg = RunConfig(domain="spread", method="psaf", budget=math.inf, episodes=500)
    for r, c in enumerate(SPREAD_ARS):
        _write(root, cfg, r, {"ars": c}, [5 + r, 7], 6, rng)
    results.write_manifest(root, {"configs": [cfg.to_dict()]})
    return root


def hand_ci(values) -> tuple[float, float]:
    v = [x for x in values if not math.isnan(x)]
    n = len(v)
    mean = sum(v) / n
    if n < 2:
        return mean, NAN
    var = sum((x - mean) ** 2 for x in v) / (n - 1)
    return mean, T975[n - 1] * math.sqrt(var / n)


def hand_welch(a, b) -> tuple[float, float]:
    na, nb = len(a), len(b)
    ma, mb = sum(a) / na, sum(b) / nb
    va = sum((x - ma) ** 2 for x in a) / (na - 1)
    vb = sum((x - mb) ** 2 for x in b) / (nb - 1)
    se2 = va / na + vb / nb
    t = (ma - mb) / math.sqrt(se2)
    df = se2 ** 2 / ((va / na) ** 2 / (na - 1) + (vb / nb) ** 2 / (nb - 1))
    return t, 2 * stats.t.sf(abs(t), df)


def read_csv(path: Path) -> list[dict]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def assert_png(path: Path, min_bytes: int = 5000) -> tuple[int, int]:
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", f"{path} is not a PNG"
    assert data[12:16] == b"IHDR"
    assert len(data) > min_bytes, f"{path} is only {len(data)} bytes"
    return struct.unpack(">II", data[16:24])


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    root = build_sweep(tmp_path_factory.mktemp("sweep"))
    out = report.make_report(root)
    rows = {r["config_id"]: r for r in read_csv(out / "summary.csv")}
    tests = read_csv(out / "pairwise_tests.csv")
    return root, out, rows, tests, (out / "summary.md").read_text()


# ---------------------------------------------------------------- statistics

def test_auc_is_the_unit_spacing_trapezoid_and_undefined_with_nan():
    assert report.run_auc([0, 10, 20, 30, 40]) == 80.0
    assert report.run_auc([3.0]) == 0.0
    assert math.isnan(report.run_auc([1, NAN, 2]))
    assert report.run_pointmean([NAN, 150, 140, NAN, 120]) == pytest.approx((150 + 140 + 120) / 3)
    assert math.isnan(report.run_pointmean([NAN, NAN]))


def test_mean_ci_matches_t_table():
    m, h, n = report.mean_ci([80, 115, 125])
    em, eh = hand_ci([80, 115, 125])
    assert (n, m) == (3, pytest.approx(em)) and h == pytest.approx(eh, rel=1e-9)
    m, h, n = report.mean_ci([5.0, NAN])
    assert (m, n) == (5.0, 1) and math.isnan(h)
    m, h, n = report.mean_ci([NAN])
    assert n == 0 and math.isnan(m) and math.isnan(h)


def test_curve_band_ignores_nan_and_gives_no_band_for_one_run():
    c = np.array(TG["psaf_b150"])
    mean, half, n = report.curve_band(c)
    assert n.tolist() == [1, 3, 3, 2, 2]
    assert mean[0] == 150 and math.isnan(half[0])
    em, eh = hand_ci([150, 160, 140])
    assert mean[1] == pytest.approx(em) and half[1] == pytest.approx(eh, rel=1e-9)
    em, eh = hand_ci([120, 110])
    assert mean[4] == pytest.approx(em) and half[4] == pytest.approx(eh, rel=1e-9)
    mean, half, n = report.curve_band(np.array([[1.0, 2.0]]))
    assert mean.tolist() == [1.0, 2.0] and np.isnan(half).all()


def test_welch_test_against_formula_and_na_cases():
    a, b = GP_AUC["psaf_b150"], GP_AUC["adhoctd_b150"]
    t, p = report.welch_test(a, b)
    et, ep = hand_welch(a, b)
    assert t == pytest.approx(et, rel=1e-9) and p == pytest.approx(ep, rel=1e-7)
    assert report.welch_test([1.0], [2.0, 3.0]) is None
    assert report.welch_test([1.0, NAN], [2.0, 3.0]) is None
    assert report.welch_test([2.0, 2.0], [3.0, 3.0]) is None


def test_visit_bins_hold_whole_counts_and_the_largest():
    counts = np.array([0, 1, 2, 3, 7, 499, 500])
    edges = report._visit_edges(counts)
    bounds = np.rint(10 ** edges - 1).astype(int)
    assert bounds[:4].tolist() == [0, 1, 2, 3] and bounds[-1] == 501
    assert np.all(np.diff(edges) > 0)
    hist, _ = np.histogram(np.log10(1.0 + counts), bins=edges)
    assert hist.sum() == len(counts) and hist[:3].tolist() == [1, 1, 1]


# ---------------------------------------------------------------- the report's numbers

def test_summary_rows_auc_final_budget_events(sweep):
    _, _, rows, _, _ = sweep
    assert list(rows) == ["psaf_binf", "adhoctd_binf", "psaf_b150", "adhoctd_b150", "multi-iql_b150"]
    for cid in GP:
        r = rows[cid]
        assert int(r["runs"]) == len(GP[cid]) and r["domain"] == "hfo" and r["primary_metric"] == "gp"
        em, eh = hand_ci(GP_AUC[cid])
        assert float(r["gp_auc_mean"]) == pytest.approx(em, rel=1e-12)
        if len(GP[cid]) > 1:
            assert float(r["gp_auc_ci95"]) == pytest.approx(eh, rel=1e-9)
        else:
            assert math.isnan(float(r["gp_auc_ci95"]))
        em, eh = hand_ci([c[-1] for c in GP[cid]])
        assert float(r["gp_final_mean"]) == pytest.approx(em)
        finals = [c[-1] for c in TG[cid] if not math.isnan(c[-1])]
        assert int(r["tg_final_n"]) == len(finals)
        assert float(r["tg_final_mean"]) == pytest.approx(sum(finals) / len(finals))
        teams = [sum(g) for g in FINAL_GIVE[cid]]
        assert float(r["spent_give_team_mean"]) == pytest.approx(sum(teams) / len(teams))
        assert float(r["spent_give_per_agent_mean"]) == pytest.approx(sum(teams) / len(teams) / 3)
        for i in range(3):
            col = [g[i] for g in FINAL_GIVE[cid]]
            assert float(r[f"spent_give_agent{i}_mean"]) == pytest.approx(sum(col) / len(col))
        assert float(r["spent_ask_team_mean"]) == pytest.approx(2 * sum(teams) / len(teams))
        assert int(r["events_total"]) == sum(N_EVENTS[cid])
        assert float(r["events_mean"]) == pytest.approx(sum(N_EVENTS[cid]) / len(N_EVENTS[cid]))
        used = [(k + 1) // 2 for k in N_EVENTS[cid]]
        assert float(r["events_used_mean"]) == pytest.approx(sum(used) / len(used))
    # psaf_b150: every team spent exactly 60, so the interval has zero width
    assert float(rows["psaf_b150"]["spent_give_team_ci95"]) == 0.0
    for cid, pm in TG_POINTMEAN.items():
        em, eh = hand_ci(pm)
        assert float(rows[cid]["tg_pointmean_mean"]) == pytest.approx(em)
        assert float(rows[cid]["tg_pointmean_ci95"]) == pytest.approx(eh, rel=1e-9)
        assert "tg_auc_mean" not in rows[cid]


def test_pairwise_tests_welch_p_verdict_and_better(sweep):
    _, _, _, tests, _ = sweep
    by = {(t["budget"], t["metric"], t["method_a"], t["method_b"]): t for t in tests}
    assert len(tests) == 2 * (3 + 1)  # (3 pairs at 150 + 1 at inf) x (gp, tg)
    assert [t["metric"] for t in tests] == ["gp", "tg"] + ["gp"] * 3 + ["tg"] * 3  # primary metric first
    t = by[("150", "gp", "psaf", "adhoctd")]
    et, ep = hand_welch(GP_AUC["psaf_b150"], GP_AUC["adhoctd_b150"])
    assert float(t["t"]) == pytest.approx(et, rel=1e-9) and float(t["p"]) == pytest.approx(ep, rel=1e-7)
    assert t["verdict"] == ("significant" if ep < 0.05 else "not significant")
    assert t["better"] == ("psaf" if ep < 0.05 else "")          # named only when significant
    t = by[("inf", "gp", "psaf", "adhoctd")]
    et, ep = hand_welch(GP_AUC["psaf_binf"], GP_AUC["adhoctd_binf"])
    assert float(t["p"]) == pytest.approx(ep, rel=1e-7)
    assert t["verdict"] == ("significant" if ep < 0.05 else "not significant")
    # TG: lower is better, tested on the per-run mean over points
    t = by[("150", "tg", "psaf", "adhoctd")]
    et, ep = hand_welch(TG_POINTMEAN["psaf_b150"], TG_POINTMEAN["adhoctd_b150"])
    assert t["statistic"] == "pointmean" and float(t["p"]) == pytest.approx(ep, rel=1e-7)
    assert t["better"] == ("psaf" if ep < 0.05 else "")  # its TG mean is lower
    # one Multi-IQL run: no test, so no better method
    t = by[("150", "gp", "psaf", "multi-iql")]
    assert t["verdict"] == "n/a" and math.isnan(float(t["p"])) and t["n_b"] == "1" and t["better"] == ""


def test_summary_markdown_tables_and_links(sweep):
    _, out, _, _, md = sweep
    assert "## hfo" in md and "### Pairwise tests (hfo)" in md
    em, eh = hand_ci(GP_AUC["psaf_b150"])
    assert f"| `psaf_b150` | psaf | 150 | 3 | {em:,.3f} ± {eh:,.3f} |" in md
    assert f"| `multi-iql_b150` | multi-iql | 150 | 1 | {15:,.3f} |" in md
    et, ep = hand_welch(GP_AUC["psaf_b150"], GP_AUC["adhoctd_b150"])
    assert f"| 150 | GP | auc | psaf | adhoctd | 3 | 3 |" in md and f"| {et:.3f} | {ep:.4f} |" in md
    assert "| n/a | n/a | n/a |  |" in md
    assert "`hfo_sim.train x`" in md
    links = [line.split("](")[1].rstrip(")") for line in md.splitlines() if line.startswith("- [")]
    assert len(links) == 2 * 4 + 4  # per budget: gp, gp zoom, tg, budget; visits of 4 sharing configs
    for link in links:
        assert (out / link).is_file()


def test_figures_are_valid_pngs(sweep):
    _, out, _, _, _ = sweep
    names = {p.name for p in out.glob("*.png")}
    for b in ("inf", "150"):
        for kind in ("gp", "gp_zoom", "tg", "budget"):
            assert f"hfo_b{b}_{kind}.png" in names
    assert "hfo_psaf_b150_visits.png" in names and "hfo_adhoctd_binf_visits.png" in names
    assert not any("multi-iql" in n and "visits" in n for n in names)  # no events, no figure
    for p in out.glob("*.png"):
        w, h = assert_png(p)
        assert (w, h) in {(700, 450), (1000, 800)}


def test_tidy_csvs_are_rebuilt_in_the_results_folder(sweep):
    root, _, _, _, _ = sweep
    curves = read_csv(root / "curves.csv")
    assert len(curves) == sum(len(v) for v in GP.values()) * 2 * len(EPISODES)
    events = read_csv(root / "events.csv")
    assert len(events) == sum(sum(v) for v in N_EVENTS.values())


# ---------------------------------------------------------------- CLI and bad input

def test_cli_zoom_out_and_second_domain(tmp_path, capsys):
    root = build_spread(tmp_path / "spread")
    out = tmp_path / "rep"
    assert report.main([str(root), "--out", str(out), "--zoom-from", "60"]) == 0
    assert capsys.readouterr().out.strip() == str(out / "summary.md")
    md = (out / "summary.md").read_text()
    assert "## spread" in md and "from episode 60" in md and "HFO TG" not in md
    row = read_csv(out / "summary.csv")[0]
    em, eh = hand_ci([-0.7 - 0.35 - 0.05 + 0.2, -0.7 - 0.35 + 0.05 + 0.2])  # -0.9, -0.8
    assert float(row["ars_auc_mean"]) == pytest.approx(em) and float(row["ars_auc_ci95"]) == pytest.approx(eh)
    assert float(row["spent_give_team_mean"]) == pytest.approx((12 + 13) / 2)
    assert read_csv(out / "pairwise_tests.csv") == [] and "nothing to test" in md
    for name in ("spread_binf_ars.png", "spread_binf_ars_zoom.png", "spread_binf_budget.png",
                 "spread_psaf_binf_visits.png"):
        assert_png(out / name)
    first = {p.name: p.read_bytes() for p in out.iterdir()}
    assert report.main([str(root), "--out", str(out), "--zoom-from", "60"]) == 0
    assert {p.name: p.read_bytes() for p in out.iterdir()} == first  # same input, same bytes


def _fails(argv, capsys, needle: str) -> None:
    assert report.main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("hfo_sim.report: error:") and needle in err, err
    assert "Traceback" not in err


def test_bad_input_exits_2_with_one_line(tmp_path, capsys):
    _fails([str(tmp_path / "nope")], capsys, "no such folder")
    _fails([str(tmp_path)], capsys, "no manifest.json")
    results.write_manifest(tmp_path, {"configs": []})
    _fails([str(tmp_path)], capsys, "no finished runs")
    bad = results.run_path(tmp_path, "psaf_binf", 0)
    bad.parent.mkdir(parents=True)
    bad.write_bytes(b"not a zip")
    _fails([str(tmp_path)], capsys, "not a run file")
    _fails([str(tmp_path), "--zoom-from", "-5"], capsys, "training episode >= 0")
    _fails([], capsys, "results_dir")
    build_spread(tmp_path / "ok")
    _fails([str(tmp_path / "ok"), "--zoom-from", "100"], capsys, "last evaluation episode of spread is 100")
    with pytest.raises(TypeError, match="root must be a path"):
        report.make_report(42)
    with pytest.raises(ValueError, match="zoom_from"):
        report.make_report(tmp_path, zoom_from=math.inf)


def test_inconsistent_runs_of_a_config_are_refused(tmp_path, capsys):
    rng = np.random.default_rng(0)
    cfg = RunConfig(domain="spread", method="psaf", budget=math.inf)
    _write(tmp_path, cfg, 0, {"ars": [0, 1, 2, 3, 4]}, [1, 1], 1, rng)
    meta, arrays = results.read_run(results.run_path(tmp_path, cfg.config_id, 0))
    arrays["eval_episode"] = arrays["eval_episode"] * 2
    results.write_run(results.run_path(tmp_path, cfg.config_id, 1), dict(meta, run=1), arrays)
    results.write_manifest(tmp_path, {})
    _fails([str(tmp_path)], capsys, "differ from the other runs")


def test_module_entry_point_exit_code(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "hfo_sim.report", str(tmp_path / "missing")],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1 and "Traceback" not in proc.stderr


# ---------------------------------------------------------------- hardening: output, wording, bands

def _snapshot(root: Path) -> dict:
    return {str(p.relative_to(root)): (p.is_dir(), p.stat().st_size if p.is_file() else 0, p.stat().st_mtime_ns)
            for p in root.rglob("*")}


def test_report_out_writes_nothing_into_the_results_folder(tmp_path, capsys):
    root = build_spread(tmp_path / "archived")
    before = _snapshot(root)
    out = tmp_path / "elsewhere"
    assert report.main([str(root), "--out", str(out)]) == 0
    assert _snapshot(root) == before                       # an archived, read-only folder can be reported
    for name in ("curves.csv", "budget.csv", "events.csv", "summary.md", "summary.csv"):
        assert (out / name).is_file(), name
    assert len(read_csv(out / "curves.csv")) == 2 * len(EPISODES)


def test_report_wording_plurals_auc_unit_and_better_only_when_significant(tmp_path, sweep):
    root = tmp_path / "one"
    cfg = RunConfig(domain="spread", method="psaf", budget=math.inf, episodes=500)
    _write(root, cfg, 0, {"ars": SPREAD_ARS[0]}, [5, 7], 2, np.random.default_rng(0))
    results.write_manifest(root, {"configs": [cfg.to_dict()]})
    md = (report.make_report(root) / "summary.md").read_text()
    assert "1 configuration, 1 finished run." in md
    assert "| ARS AUC (reward x evaluation points) |" in md
    _, _, _, tests, md = sweep
    assert "5 configurations, 11 finished runs." in md and "GP AUC (% x evaluation points)" in md
    assert "TG mean over points (cycles)" in md
    assert {t["better"] for t in tests if t["verdict"] != "significant"} == {""}
    assert all(t["better"] in (t["method_a"], t["method_b"]) for t in tests if t["verdict"] == "significant")


def _band_limits(fig) -> tuple[float, float]:
    ys = np.concatenate([path.vertices[:, 1] for coll in fig.axes[0].collections for path in coll.get_paths()])
    return float(ys.min()), float(ys.max())


def test_bands_are_clipped_to_the_metric_range_and_labelled_95_t():
    gp = report.ConfigRuns("hfo", "psaf_binf", "psaf", math.inf, ("gp",), EPISODES)
    gp.runs = [0, 1, 2]
    gp.curves = {"gp": np.array([[0, 0, 0, 90, 100], [0, 30, 0, 100, 100], [0, 0, 60, 100, 80]], float)}
    _, half, _ = report.curve_band(gp.curves["gp"])
    assert (report.curve_band(gp.curves["gp"])[0] - half).min() < 0       # the unclipped band leaves [0, 100]
    fig = report.curves_figure([gp], "gp")
    low, high = _band_limits(fig)
    assert low == 0.0 and high == 100.0
    assert any("95% t" in t.get_text() for t in fig.axes[0].get_legend().get_texts())
    tg = report.ConfigRuns("predator-prey", "psaf_binf", "psaf", math.inf, ("tg",), EPISODES,
                           domain_options=(("max_steps", 300), ("size", 5)))
    tg.runs = [0, 1]
    tg.curves = {"tg": np.array([[300, 300, 300, 10, 5], [20, 300, 100, 300, 300]], float)}
    low, high = _band_limits(report.curves_figure([tg], "tg"))
    assert low == 0.0 and high == 300.0                                   # steps to capture: [0, max_steps]
