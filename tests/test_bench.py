"""``python -m hfo_sim.bench``: a readable table, JSON only on request, extrapolations labelled or skipped."""

from __future__ import annotations

import json
import subprocess
import sys

from hfo_sim import bench
from tests.process_helpers import ROOT

#: A quick run's grid section (numbers of the shape bench_grid returns).
GRID_QUICK = {"pp_core_steps_per_s": 155_000.0, "spread_core_steps_per_s": 1_300_000.0, "spread_episodes": 2000,
              "spread_extrapolated": True, "spread_run_full_s": 43.6, "pp_episodes": 200, "pp_extrapolated": True,
              "pp_run_s": 6616.4, "pp10_episodes": 2, "pp10_run_s_extrapolated": 4863.9,
              "sweep_spread_core_hours": 145.4, "sweep_pp_core_hours": 2205.5}


def test_bench_prints_a_table_and_writes_json_only_with_json(tmp_path):
    out = tmp_path / "numbers.json"
    proc = subprocess.run([sys.executable, "-m", "hfo_sim.bench", "--only", "features", "--only", "train",
                           "--quick", "--json", str(out)], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.splitlines()
    assert lines[:2] == ["| what | measured | target |", "|---|---|---|"]
    assert not any(line.lstrip().startswith("{") for line in lines)                 # no JSON on stdout
    rows = [line.split(" | ") for line in lines if line.startswith("| ") and "---" not in line][1:]
    whats = [r[0].lstrip("| ") for r in rows]
    assert "the six HFO features of one attacker" in whats
    assert "one HFO run of the paper protocol with PSAF, its first 40 episodes" in whats
    assert not any("extrapolated" in w for w in whats)                               # --quick skips them
    assert "--quick: 1 extrapolated figure left out" in proc.stdout
    numbers = json.loads(out.read_text())
    assert set(numbers) == {"features", "train"} and numbers["train"]["episodes"] == 40
    assert "extrapolated_10000_episodes_s" in numbers["train"]


def test_extrapolated_figures_are_labelled_and_skipped_in_quick_mode():
    full, skipped = bench.table_rows("grid", GRID_QUICK, quick=False)
    assert skipped == 0
    by_what = {what: (value, target) for what, value, target in full}
    assert by_what["one Predator-Prey run (10,000 episodes, 5 x 5 torus), Multi-IQL (extrapolated from 200 "
                   "episodes)"] == ("6616 s", "< 60 s")
    assert by_what["the same on a 10 x 10 torus (extrapolated from 2 episodes)"] == ("4,864 s", "")
    quick, skipped = bench.table_rows("grid", GRID_QUICK, quick=True)
    assert skipped == 5 and [w for w, _, _ in quick] == ["Predator-Prey core (10 x 10), random actions",
                                                         "Spread core, random actions"]
    measured = dict(GRID_QUICK, spread_extrapolated=False, pp_extrapolated=False, pp_episodes=10_000)
    rows, _ = bench.table_rows("grid", measured, quick=False)
    assert ("one Predator-Prey run (10,000 episodes, 5 x 5 torus), Multi-IQL", "6616 s", "< 60 s") in rows


def test_vector_section_measures_both_ways_of_stepping_the_same_fields():
    from hfo_sim.benchmarks.envs import bench_vector

    r = bench_vector(num_envs=2, n_steps=5, offense=2)
    assert r["vector_num_envs"] == 2
    assert r["vector_steps_per_s"] > 0 and r["sync_steps_per_s"] > 0
    assert r["vector_speedup"] == r["vector_steps_per_s"] / r["sync_steps_per_s"]
    rows, _ = bench.table_rows("vector", r, quick=False)
    assert rows[0][0] == "Gymnasium vector env (make_vec), 2 fields stepped together"


def test_profile_rows_name_every_part_with_its_share():
    from hfo_sim.benchmarks.cycle_profile import PARTS

    result = {"us_per_cycle_counted": 45.0}
    for key, _ in PARTS:
        result[f"us_per_cycle_{key}"] = 1.5
        result[f"share_{key}"] = 0.25
    rows, _ = bench.table_rows("profile", result, quick=False)
    assert len(rows) == len(PARTS) + 1
    assert rows[0] == ("cycle profile: the attackers' world models (see messages, lines, last kicker) (25%)", "1.5 µs/cycle", "")
    assert rows[-1] == ("  a cycle, all parts", "45.0 µs", "")
