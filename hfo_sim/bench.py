"""``python -m hfo_sim.bench``: every timing target of the project, measured on this machine.

Sections (``--only NAME`` runs one; ``--quick`` shortens each for a smoke check):

- ``sim``: simulated HFO cycles/s, 3 attackers (random ball policy) v the keeper, and the bare
  server cycle of the same field (target >= 20,000 cycles/s);
- ``profile``: where a cycle of the ``sim`` workload spends its time, part by part;
- ``fidelity``: the outcome statistics of the reference policies beside the real HFO platform's
  (target: total variation distance <= 0.05, cycles within 15%, kick decisions within 20%);
- ``features``, ``gym``, ``parallel``: µs per feature vector, decisions/s of the Gymnasium and
  PettingZoo environments;
- ``vector``: cycles/s of the Gymnasium vector env (64 fields stepped together) beside
  Gymnasium's SyncVectorEnv of the same fields, and of the batched PettingZoo-style env
  beside as many PettingZoo envs stepped in a loop;
- ``keeper_harness``: cycles/s of each shipped keeper against the scripted attackers;
- ``learners``: µs per agent decision (encode + act + update) (target < 20 µs for HFO);
- ``advising``: µs per training decision of each strategy (3 tabular learners);
- ``grid``: core steps/s and one protocol run of Spread (target < 10 s) and Predator-Prey (< 60 s),
  with the whole paper sweep extrapolated;
- ``recording``: cycles/s with and without rerun recording;
- ``report``: time to load a sweep's run files and write the report;
- ``train``: one HFO run of the paper protocol with PSAF, shortened, extrapolated to 10,000 episodes.

Prints a table (what, measured, target), section by section as each finishes; ``--json
FILE`` writes every number of every section to FILE (checked before anything runs).
Figures extrapolated from shorter runs are labelled so; with ``--quick`` they are
skipped (a quick run's extrapolation says nothing about the target).
"""

from __future__ import annotations

import argparse
import json
import time
from dataclasses import dataclass
from pathlib import Path

from .cli import Parser, check_output_file, exit_process, plural, run_main
from .benchmarks.cycle_profile import PARTS as PROFILE_PARTS


#: Section name -> (module of hfo_sim.benchmarks, function, its arguments under --quick).
SECTIONS = {
    "sim": ("hfo_sim.benchmarks.sim", "bench_sim", {"cycles": 5_000}),
    "fidelity": ("hfo_sim.benchmarks.fidelity", "bench_fidelity", {"trials": 300}),
    "features": ("hfo_sim.benchmarks.features", "bench_features", {}),
    "gym": ("hfo_sim.benchmarks.envs", "bench_gym", {}),
    "parallel": ("hfo_sim.benchmarks.envs", "bench_parallel", {}),
    "vector": ("hfo_sim.benchmarks.envs", "bench_vector", {"num_envs": 8, "n_steps": 30}),
    "profile": ("hfo_sim.benchmarks.cycle_profile", "bench_profile", {"trials": 20}),
    "keeper_harness": ("hfo_sim.benchmarks.keeper_harness", "bench_evaluate", {"episodes": 30}),
    "learners": ("hfo_sim.benchmarks.learners", "bench_learners", {}),
    "advising": ("hfo_sim.benchmarks.advising", "bench_advising", {}),
    "grid": ("hfo_sim.benchmarks.grid", "bench_grid", {"core_steps": 20_000, "spread_episodes": 2_000,
                                                         "pp_episodes": 200, "pp10_episodes": 2}),
    "recording": ("hfo_sim.benchmarks.recording", "bench_recording", {"cycles": 2000, "repeats": 1}),
    "report": ("hfo_sim.benchmarks.report", "bench_report", {"n_runs": 4, "n_points": 100}),
    "train": ("hfo_sim.benchmarks.train", "bench_train", {"episodes": 40}),
}


@dataclass(frozen=True)
class Row:
    """One line of the table: ``key`` of section ``section`` shown as ``what`` (formatted with the
    section's result), ``fmt`` and ``target``.

    ``extrapolated(result) -> str | None``: the source of the figure when it is extrapolated
    (e.g. "from 40 episodes"), else None.
    """

    section: str
    key: str
    what: str
    fmt: str
    target: str = ""
    extrapolated: object = None

    def source(self, result: dict) -> str | None:
        return self.extrapolated(result) if self.extrapolated is not None else None


def _from_episodes(key: str, flag: str | None = None, whole: int | None = None):
    """An ``extrapolated`` function: "from N episodes" (N = result[key]) when result[flag] (or always),
    unless N is ``whole`` (then the figure is measured, not extrapolated)."""
    def source(result: dict) -> str | None:
        if flag is not None and not result.get(flag):
            return None
        if whole is not None and result.get(key) == whole:
            return None
        return f"from {result.get(key, '?'):,} episodes"
    return source


def _from_single_runs(result: dict) -> str:
    return "from the single runs above"


ROWS = (
    Row("sim", "sim_cycles_per_s", "HFO, 3 attackers (random ball policy) v keeper", "{:,.0f} cycles/s", ">= 20,000"),
    Row("sim", "us_per_cycle", "  time per cycle", "{:.1f} µs"),
    Row("sim", "server_cycles_per_s", "the server cycle alone (physics, referee; no agent deciding)",
        "{:,.0f} cycles/s"),
    *(Row("profile", f"us_per_cycle_{key}", f"cycle profile: {what} ({{share_{key}:.0%}})", "{:.1f} µs/cycle")
      for key, what in PROFILE_PARTS),
    Row("profile", "us_per_cycle_counted", "  a cycle, all parts", "{:.1f} µs"),
    Row("fidelity", "tv_3v1_random", "fidelity, 3v1 random policy: TV distance of the status mix to HFO's",
        "{:.3f}", "<= 0.05"),
    Row("fidelity", "cycles_ratio_3v1_random", "  cycles per trial / HFO's", "{:.2f}", "0.85-1.15"),
    Row("fidelity", "goal_cycles_ratio_3v1_random", "  cycles to goal / HFO's", "{:.2f}", "0.85-1.15"),
    Row("fidelity", "decisions_ratio_3v1_random", "  kick decisions per trial / HFO's", "{:.2f}", "0.8-1.2"),
    Row("fidelity", "tv_3v1_shoot", "fidelity, 3v1 always SHOOT: TV distance to HFO's", "{:.3f}", "<= 0.05"),
    Row("fidelity", "cycles_ratio_3v1_shoot", "  cycles per trial / HFO's", "{:.2f}", "0.85-1.15"),
    Row("fidelity", "goal_cycles_ratio_3v1_shoot", "  cycles to goal / HFO's", "{:.2f}", "0.85-1.15"),
    Row("fidelity", "decisions_ratio_3v1_shoot", "  kick decisions per trial / HFO's", "{:.2f}", "0.8-1.2"),
    Row("features", "hfo_features_us", "the six HFO features of one attacker", "{:.1f} µs"),
    Row("features", "observation_us", "  the same through HFOGame.observation (the simulator's path)", "{:.1f} µs"),
    Row("gym", "gym_steps_per_s", "Gymnasium HFO-v0, decisions", "{:,.0f} steps/s"),
    Row("parallel", "parallel_steps_per_s", "PettingZoo parallel_env, decisions", "{:,.0f} steps/s"),
    Row("vector", "vector_cycles_per_s", "Gymnasium vector env (make_vec), {vector_num_envs} fields stepped together",
        "{:,.0f} cycles/s"),
    Row("vector", "sync_cycles_per_s", "  the same fields in Gymnasium's SyncVectorEnv, field by field",
        "{:,.0f} cycles/s"),
    Row("vector", "vector_speedup", "  decisions/s, together / field by field", "{:.2f}x"),
    Row("vector", "parallel_vector_cycles_per_s", "PettingZoo-style HFOParallelVectorEnv, {vector_num_envs} fields",
        "{:,.0f} cycles/s"),
    Row("vector", "parallel_loop_cycles_per_s", "  the same number of HFOParallelEnv stepped in a loop",
        "{:,.0f} cycles/s"),
    Row("keeper_harness", "cycles_per_s", "keeper harness, 3 keepers v scripted attackers", "{:,.0f} cycles/s"),
    Row("learners", "hfo_onedtiles_sarsa_us_per_decision",
        "learner decision (encode + act + update), HFO 1-D tiles, SARSA(λ)", "{:.1f} µs", "< 20 µs"),
    Row("learners", "predator_prey_tilecoding_qlambda_us_per_decision",
        "learner decision, Predator-Prey tile coding, Q(λ)", "{:.1f} µs"),
    Row("learners", "spread_tabular_sarsa_us_per_decision", "learner decision, Spread tabular, SARSA(λ)", "{:.1f} µs"),
    Row("advising", "us_per_decide_psaf", "advising decision, PSAF", "{:.1f} µs"),
    Row("advising", "us_per_decide_adhoctd", "advising decision, AdhocTD", "{:.1f} µs"),
    Row("advising", "us_per_decide_adhoctd-q", "advising decision, AdhocTD-Q", "{:.1f} µs"),
    Row("advising", "us_per_decide_multi-iql", "advising decision, Multi-IQL", "{:.1f} µs"),
    Row("grid", "pp_core_steps_per_s", "Predator-Prey core (10 x 10), random actions", "{:,.0f} steps/s"),
    Row("grid", "spread_core_steps_per_s", "Spread core, random actions", "{:,.0f} steps/s"),
    Row("grid", "spread_run_full_s", "one Spread protocol run (50,000 episodes + 500 evaluations of 100), "
        "Multi-IQL", "{:.1f} s", "< 10 s", _from_episodes("spread_episodes", "spread_extrapolated")),
    Row("grid", "pp_run_s", "one Predator-Prey run (10,000 episodes, 5 x 5 torus), Multi-IQL", "{:.0f} s",
        "< 60 s", _from_episodes("pp_episodes", "pp_extrapolated")),
    Row("grid", "pp10_run_s_extrapolated", "the same on a 10 x 10 torus", "{:,.0f} s", "",
        _from_episodes("pp10_episodes")),
    Row("grid", "sweep_spread_core_hours", "the paper's Spread sweep (1,000 runs x 12 configurations)",
        "{:,.0f} core-hours", "", _from_single_runs),
    Row("grid", "sweep_pp_core_hours", "the paper's Predator-Prey sweep (100 runs x 12 configurations)",
        "{:,.0f} core-hours", "", _from_single_runs),
    Row("recording", "none_cycles_per_s", "HFO without recording", "{:,.0f} cycles/s"),
    Row("recording", "goals_cycles_per_s", "recording with rerun, mode goals", "{:,.0f} cycles/s"),
    Row("recording", "all_cycles_per_s", "recording with rerun, mode all", "{:,.0f} cycles/s"),
    Row("report", "make_report_s", "the report of a synthetic sweep", "{:.1f} s"),
    Row("train", "seconds", "one HFO run of the paper protocol with PSAF, its first {episodes:,} episodes",
        "{:.1f} s"),
    Row("train", "eval_reused_share", "  of its evaluation episodes, reused whole (Run.evaluate)", "{:.1%}"),
    Row("train", "eval_resumed_share", "  of its evaluation episodes, played again from a changed decision",
        "{:.1%}"),
    Row("train", "extrapolated_10000_episodes_s", "the default python -m hfo_sim.train --method psaf (10,000 "
        "episodes)", "{:.0f} s", "≤ 30 s", _from_episodes("episodes", whole=10_000)),
)


def table_rows(section: str, result: dict, quick: bool) -> tuple[list[tuple[str, str, str]], int]:
    """The (what, measured, target) rows of one section's result, and how many extrapolated rows
    ``quick`` left out. Extrapolated figures are labelled with their source."""
    rows, skipped = [], 0
    for row in ROWS:
        if row.section != section or row.key not in result:
            continue
        source = row.source(result)
        if source is not None and quick:
            skipped += 1
            continue
        what = row.what.format(**result)
        what = what if source is None else f"{what} (extrapolated {source})"
        rows.append((what, row.fmt.format(result[row.key]), row.target))
    return rows, skipped


def _markdown_row(cells) -> str:
    return "| " + " | ".join(cells) + " |"


def build_parser() -> argparse.ArgumentParser:
    p = Parser(prog="python -m hfo_sim.bench", description=__doc__.split("\n")[0])
    p.add_argument("--only", choices=sorted(SECTIONS), action="append",
                   help="run only this section (repeatable)")
    p.add_argument("--quick", action="store_true",
                   help="shorter runs, for a smoke check of the benchmark itself (extrapolations are skipped)")
    p.add_argument("--json", default=None, metavar="FILE",
                   help="also write every number of every section to FILE as JSON")
    return p


def main(argv=None) -> int:
    """The CLI; returns the exit code (0; 2 on bad input, one line; 130 on Ctrl-C)."""
    return run_main("hfo_sim.bench", _main, argv)


def _main(argv) -> int:
    import importlib

    args = build_parser().parse_args(argv)
    if args.json is not None:
        check_output_file(args.json, "--json")
    print(_markdown_row(("what", "measured", "target")))
    print("|---|---|---|", flush=True)
    out, skipped = {}, 0
    tables = []                                  # sections' own tables, printed after the summary
    for name in args.only or list(SECTIONS):
        module, func, quick_kw = SECTIONS[name]
        fn = getattr(importlib.import_module(module), func)
        t0 = time.perf_counter()
        res = fn(**(quick_kw if args.quick else {}))
        res["bench_wall_s"] = round(time.perf_counter() - t0, 2)
        out[name] = res
        rows, n = table_rows(name, res, args.quick)
        skipped += n
        for row in rows:
            print(_markdown_row(row), flush=True)
        if "markdown" in res:
            tables.append(res.pop("markdown"))
    for table in tables:
        print()
        print(table)
    if skipped:
        print(f"\n--quick: {plural(skipped, 'extrapolated figure')} left out (a shortened run says nothing about "
              "the targets); run without --quick for them")
    if args.json:
        Path(args.json).parent.mkdir(parents=True, exist_ok=True)
        with open(args.json, "w") as f:
            json.dump(out, f, indent=2)
        print(f"all numbers: {args.json}")
    return 0


if __name__ == "__main__":
    exit_process(main())
