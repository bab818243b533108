"""The keeper harness (docs/keepers.md): goalkeepers against attackers on common seeded trials.

``python -m scripted_keeper.evaluate --keeper K --offense O --episodes N --seed S
[--attackers 3] [--compare K1 K2 ...] [--record goals] [--frames-per-trial 200]``

- keepers ``K``: ``agent2d``, ``line``, ``static``, ``package.module:ClassName`` or
  ``path/to/file.py:ClassName``
  (:func:`scripted_keeper.loading.load_keeper`);
- offense ``O``: ``random``, ``shoot``, ``scripted`` (:mod:`hfo_sim.policies`) or a team
  ``.npz`` saved by ``python -m hfo_sim.train ... --save-agents PATH`` (its size sets the
  number of attackers; :mod:`scripted_keeper.offense`);
- the keepers run are ``--keeper`` (when given) then ``--compare`` in order, each once;
  with neither, ``agent2d``. Defaults: ``--offense scripted --episodes 1000 --seed 0``;
- ``--record goals``: every trial with a goal conceded goes to a rerun file per keeper,
  ``recordings/keepers/<offense>_seed<S>/<keeper>.rrd`` (:class:`hfo_sim.recording.EpisodeRecorder`,
  episodes labelled with keeper, offense, trial and seed). The cycles/s printed then
  include the recording cost.

Common random numbers: trial ``i`` of seed ``S`` draws its start (docs/hfo.md, "A trial") and
the offense's random stream from ``numpy.random.SeedSequence(S, spawn_key=(i,))``,
the same for every keeper, so keepers compared with ``--compare`` face the same
starts (and, with deterministic attackers, diverge only where the keepers differ).

Outcomes of a trial (the HFO statuses, docs/hfo.md): ``GOAL`` (a goal conceded),
``CAPTURED_BY_DEFENSE`` (caught, or held 2 cycles), ``OUT_OF_BOUNDS``, ``OUT_OF_TIME``
(timeout). Each is reported as a count and a rate with a 95% Wilson score interval
(Wilson, 1927); the four rates add up to 1. Mean cycles to goal is over the scoring
trials only (NaN when none). Keepers are compared pairwise on goals conceded with
McNemar's exact test (McNemar, 1947): over the trials where exactly one of the two
conceded, the count for the first is Binomial(b + c, 1/2) under the null, tested
two-sided with ``scipy.stats.binomtest``; significant when p < alpha (0.05).

Units and ranges: trials end within ``frames_per_trial`` cycles (1 cycle = 100 ms); counts
are ints in [0, episodes], rates and interval bounds in [0, 1], p-values in (0, 1].

Output: a Markdown table (one row per keeper), the pairwise table when several
keepers run, then the simulated cycles and cycles/s. Bad input: one line on stderr
naming what was wrong, exit code 2. A keeper that raises (in play, on import or in its
constructor) or returns an invalid command is a bug in its code: its traceback (when it
raised) and one line naming it, exit code 1. Ctrl-C: one line, exit code 130.
"""

from __future__ import annotations

import argparse
import math
import re
import sys
import time
import traceback
from itertools import combinations
from pathlib import Path

import numpy as np

from hfo_sim.checks import check_int
from hfo_sim.cli import EXIT_FAILED, Parser, UsageError, exit_process, int_at_least, one_line, run_main
from hfo_sim.constants import Status
from hfo_sim.stats import wilson_interval
from scripted_keeper.base import KeeperError, keeper_name
from scripted_keeper.loading import is_keeper, load_keeper, raised_by_keeper
from scripted_keeper.offense import OffenseError, make_offense

__all__ = ["OUTCOMES", "OUTCOME_LABELS", "trial_seeds", "wilson_interval", "mcnemar_exact", "evaluate_keeper",
           "compare_keepers", "pairwise_goal_tests", "recording_file", "format_results", "format_pairs",
           "main"]

#: The four trial outcomes, in table order; their rates add up to 1.
OUTCOMES = (Status.GOAL, Status.CAPTURED_BY_DEFENSE, Status.OUT_OF_BOUNDS, Status.OUT_OF_TIME)
#: Column headings of the outcomes.
OUTCOME_LABELS = {
    "GOAL": "goals conceded",
    "CAPTURED_BY_DEFENSE": "caught (CAPTURED_BY_DEFENSE)",
    "OUT_OF_BOUNDS": "out of bounds",
    "OUT_OF_TIME": "timeouts (OUT_OF_TIME)",
}
ALPHA = 0.05
PROG = "scripted_keeper.evaluate"


# ----------------------------------------------------------------------------- statistics
def mcnemar_exact(a, b) -> dict:
    """McNemar's exact test of paired binary outcomes ``a``, ``b`` (same trials, same order).

    Returns ``{"a_only": b01, "b_only": b10, "p_value": p}`` where ``a_only`` counts the
    trials true in ``a`` and false in ``b``; p is the two-sided binomial test of
    ``a_only`` out of the discordant pairs at 1/2 (1.0 when there are none).
    """
    from scipy.stats import binomtest

    a = np.asarray(a, dtype=bool)
    b = np.asarray(b, dtype=bool)
    if a.shape != b.shape or a.ndim != 1:
        raise ValueError(f"paired outcomes must be two 1-D arrays of one length, got shapes {a.shape} and {b.shape}")
    a_only = int(np.count_nonzero(a & ~b))
    b_only = int(np.count_nonzero(b & ~a))
    d = a_only + b_only
    p = 1.0 if d == 0 else float(binomtest(a_only, d, 0.5, alternative="two-sided").pvalue)
    return {"a_only": a_only, "b_only": b_only, "p_value": p}


# ----------------------------------------------------------------------------- trials
def trial_seeds(seed: int, trial: int) -> tuple[int, int]:
    """(game seed, offense seed) of trial ``trial`` under root ``seed``: the same for every keeper."""
    seed = check_int("seed", seed, 0)
    trial = check_int("trial", trial, 0)
    words = np.random.SeedSequence(seed, spawn_key=(trial,)).generate_state(2)
    return int(words[0]), int(words[1])


def _resolve_keeper(keeper):
    """(keeper object, label): a spec string is loaded and labelled by its spec, an object by its name."""
    if isinstance(keeper, str):
        return load_keeper(keeper), keeper.strip()
    if is_keeper(keeper):
        return keeper, keeper_name(keeper)
    raise TypeError(f"keeper must be a spec ('agent2d', 'line', 'static', 'package.module:ClassName') or an "
                    f"object with a str name, reset(rng) and act(view), got {type(keeper).__name__}")


def _summary(label, name, offense, n_att, statuses, cycles, elapsed, setup) -> dict:
    n = len(statuses)
    counts, rates, ci = {}, {}, {}
    for s in OUTCOMES:
        k = int(np.count_nonzero(statuses == int(s)))
        counts[s.name] = k
        rates[s.name] = k / n
        ci[s.name] = wilson_interval(k, n)
    goal = statuses == int(Status.GOAL)
    total = int(cycles.sum())
    return {
        "keeper": label, "keeper_name": name, "offense": offense.name, "attackers": n_att, "episodes": n,
        **setup,
        "counts": counts, "rates": rates, "ci95": ci,
        "mean_cycles_to_goal": float(cycles[goal].mean()) if goal.any() else math.nan,
        "mean_cycles": float(cycles.mean()),
        "statuses": statuses, "cycles": cycles,
        "total_cycles": total, "elapsed_s": elapsed, "cycles_per_s": total / elapsed if elapsed > 0 else math.inf,
    }


def evaluate_keeper(keeper, offense, episodes: int, seed: int, attackers: int | None = None,
                    frames_per_trial: int = 200, untouched_time: int = 100, noise: bool = True,
                    recorder=None) -> dict:
    """Play ``episodes`` seeded trials of ``keeper`` against ``offense``; return counts, rates and CIs.

    keeper: a spec string (:func:`load_keeper`) or a keeper object. offense: ``random``,
    ``shoot``, ``scripted``, a team ``.npz`` path, or an offense object
    (:func:`scripted_keeper.offense.make_offense`). attackers: for a policy offense (default
    3); a team sets its own (None, or its size). recorder: an object with
    ``begin_episode(game, **labels)`` and ``end_episode(game, status)`` (e.g.
    ``hfo_sim.recording.EpisodeRecorder``), called around every trial.

    Returns a dict: ``keeper`` (label: the spec, or the object's name), ``keeper_name``,
    ``offense``, ``attackers``, ``episodes``, ``seed``, ``frames_per_trial``,
    ``untouched_time``, ``noise``; ``counts``, ``rates``, ``ci95`` (low, high)
    keyed by outcome name (:data:`OUTCOMES`); ``mean_cycles_to_goal``, ``mean_cycles``;
    ``statuses`` (int8 Status per trial) and ``cycles`` (int32 per trial); ``total_cycles``,
    ``elapsed_s`` and ``cycles_per_s`` (wall-clock; the only entries that vary between runs).
    A keeper that raises or returns an invalid command raises KeeperError naming it and the trial.
    """
    episodes = check_int("episodes", episodes, 1)
    seed = check_int("seed", seed, 0)
    off = _resolve_offense(offense, attackers)
    k, label = _resolve_keeper(keeper)
    return _run(k, label, off, episodes, seed, frames_per_trial, untouched_time, noise, recorder)


def _resolve_offense(offense, attackers):
    if hasattr(offense, "actions") and hasattr(offense, "begin_trial") and hasattr(offense, "n_attackers"):
        if attackers is not None and attackers != offense.n_attackers:
            raise OffenseError(f"offense {offense.name!r} has {offense.n_attackers} attackers, but "
                               f"attackers={attackers} was asked")
        return offense
    return make_offense(offense, attackers)


def _run(k, label, off, episodes, seed, frames_per_trial, untouched_time, noise, recorder) -> dict:
    from hfo_sim.game import HFOGame

    game = HFOGame(offense=off.n_attackers, keeper=k, frames_per_trial=frames_per_trial,
                   untouched_time=untouched_time, noise=noise)
    statuses = np.zeros(episodes, dtype=np.int8)
    cycles = np.zeros(episodes, dtype=np.int32)
    name = game.keeper_name
    play = off.actions
    deciders, step = game.deciders, game.step
    t0 = time.perf_counter()
    for i in range(episodes):
        game_seed, off_seed = trial_seeds(seed, i)
        off.begin_trial(np.random.default_rng(off_seed))
        try:
            if recorder is not None:
                recorder.begin_episode(game, keeper=label, offense=off.name, trial=i, seed=seed)
            game.reset(game_seed)
            while not game.done:
                step(play(game, deciders()))
        except KeeperError as exc:
            where = f"trial {i} of {episodes}, seed {seed}"
            if label != name:
                where = f"keeper spec {label!r}, " + where
            raise KeeperError(f"{exc} ({where})") from exc
        if recorder is not None:
            recorder.end_episode(game, status=game.status.name)
        statuses[i] = int(game.status)
        cycles[i] = game.episode_cycles
    elapsed = time.perf_counter() - t0
    setup = {"seed": seed, "frames_per_trial": frames_per_trial, "untouched_time": untouched_time,
             "noise": noise}
    return _summary(label, name, off, off.n_attackers, statuses, cycles, elapsed, setup)


def compare_keepers(keepers, offense, episodes: int, seed: int, attackers: int | None = None,
                    alpha: float = ALPHA, **options) -> dict:
    """Evaluate every keeper on the same seeded trials and test each pair's goals conceded (McNemar exact).

    keepers: a sequence of specs / keeper objects (distinct labels). ``options`` go to
    :func:`evaluate_keeper`. Returns ``{"results": [one evaluate_keeper dict per keeper],
    "pairs": [{"a", "b", "goals_a", "goals_b", "a_only", "b_only", "p_value", "significant"}],
    "alpha": alpha}``; ``a_only`` counts the trials where ``a`` conceded and ``b`` did not.
    """
    if isinstance(keepers, (str, bytes)) or not hasattr(keepers, "__iter__"):
        raise TypeError(f"keepers must be a sequence of keeper specs or objects, got {type(keepers).__name__}")
    keepers = list(keepers)
    if not keepers:
        raise ValueError("compare_keepers needs at least one keeper")
    if not (isinstance(alpha, float) and 0.0 < alpha < 1.0):
        raise ValueError(f"alpha must be a float in (0, 1), got {alpha!r}")
    episodes = check_int("episodes", episodes, 1)
    seed = check_int("seed", seed, 0)
    off = _resolve_offense(offense, attackers)
    resolved = [_resolve_keeper(k) for k in keepers]     # every spec loads before any trial runs
    labels = [label for _, label in resolved]
    for label in labels:
        if labels.count(label) > 1:
            raise ValueError(f"keeper {label!r} given twice; compare distinct keepers")
    kw = {"frames_per_trial": 200, "untouched_time": 100, "noise": True, "recorder": None}
    unknown = set(options) - set(kw)
    if unknown:
        raise TypeError(f"compare_keepers got unknown options {sorted(unknown)}; allowed: {sorted(kw)}")
    kw.update(options)
    results = [_run(k, label, off, episodes, seed, **kw) for k, label in resolved]
    return {"results": results, "pairs": pairwise_goal_tests(results, alpha), "alpha": alpha}


def pairwise_goal_tests(results, alpha: float = ALPHA) -> list[dict]:
    """McNemar's exact test on goals conceded for every pair of results (same trials), in input order."""
    pairs = []
    goal = int(Status.GOAL)
    for ra, rb in combinations(results, 2):
        if ra["episodes"] != rb["episodes"] or ra["seed"] != rb["seed"]:
            raise ValueError(f"keepers {ra['keeper']!r} and {rb['keeper']!r} played different trials "
                             "(episodes or seed differ); pair only results of the same trials")
        t = mcnemar_exact(ra["statuses"] == goal, rb["statuses"] == goal)
        pairs.append({"a": ra["keeper"], "b": rb["keeper"], "goals_a": ra["counts"]["GOAL"],
                      "goals_b": rb["counts"]["GOAL"], **t, "significant": t["p_value"] < alpha})
    return pairs


def recording_file(keeper_label: str, offense_name: str, seed: int, base="recordings") -> Path:
    """Where ``--record goals`` writes a keeper's goals conceded:
    ``<base>/keepers/<offense>_seed<seed>/<keeper>.rrd`` (characters other than letters, digits, ``._-``
    replaced by ``_``)."""
    def safe(text):
        return re.sub(r"[^A-Za-z0-9._-]", "_", str(text))
    return Path(base) / "keepers" / f"{safe(Path(offense_name).stem or offense_name)}_seed{seed}" / \
        f"{safe(keeper_label)}.rrd"


# ----------------------------------------------------------------------------- tables
def _cell(res: dict, outcome: str) -> str:
    lo, hi = res["ci95"][outcome]
    return f"{res['counts'][outcome]} {res['rates'][outcome]:.3f} [{lo:.3f}, {hi:.3f}]"


def format_results(results) -> str:
    """A Markdown table, one row per result: each outcome as ``count rate [95% CI]``, then mean cycles to goal."""
    head = ["keeper", "trials", *(OUTCOME_LABELS[s.name] for s in OUTCOMES), "mean cycles to goal"]
    lines = ["| " + " | ".join(head) + " |", "|---|---:|" + "---|" * len(OUTCOMES) + "---:|"]
    for r in results:
        mc = r["mean_cycles_to_goal"]
        cells = [r["keeper"], str(r["episodes"]), *(_cell(r, s.name) for s in OUTCOMES),
                 "n/a" if math.isnan(mc) else f"{mc:.1f}"]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def format_pairs(pairs, alpha: float = ALPHA) -> str:
    """A Markdown table of the pairwise McNemar tests on goals conceded."""
    lines = [f"| keeper A | keeper B | goals A | goals B | A only | B only | p (McNemar exact) | "
             f"significant (α = {alpha:g}) |",
             "|---|---|---:|---:|---:|---:|---:|---|"]
    for p in pairs:
        lines.append(f"| {p['a']} | {p['b']} | {p['goals_a']} | {p['goals_b']} | {p['a_only']} | {p['b_only']} | "
                     f"{p['p_value']:.3g} | {'yes' if p['significant'] else 'no'} |")
    return "\n".join(lines)


# ----------------------------------------------------------------------------- CLI
def build_parser() -> argparse.ArgumentParser:
    p = Parser(prog=f"python -m {PROG}", description="Goalkeepers against attackers on common seeded HFO trials: "
                "goals conceded, catches, out of bounds and timeouts with 95% Wilson intervals; "
                "--compare tests each pair's goals conceded with McNemar's exact test.")
    p.add_argument("--keeper", default=None,
                   help="keeper spec: agent2d, line, static, package.module:ClassName or path/to/file.py:ClassName "
                        "(default: agent2d)")
    p.add_argument("--compare", nargs="+", default=None, metavar="K",
                   help="also run these keepers on the same trials (after --keeper, when given) and test each pair")
    p.add_argument("--offense", default="scripted",
                   help="random, shoot, scripted, or a team .npz saved by hfo_sim.train --save-agents "
                        "(default: scripted)")
    p.add_argument("--episodes", type=int_at_least("--episodes", 1), default=1000, help="episodes (trials) per keeper (default: 1000)")
    p.add_argument("--seed", type=int_at_least("--seed", 0), default=0, help="root seed of the trials (default: 0)")
    p.add_argument("--attackers", type=int_at_least("--attackers", 1), default=None,
                   help="attackers of a policy offense, 1-4 (default: 3; a team sets its own)")
    p.add_argument("--frames-per-trial", type=int_at_least("--frames-per-trial", 1), default=200,
                   help="cycles before a trial ends OUT_OF_TIME (default: 200)")
    p.add_argument("--record", choices=("goals",), default=None,
                   help="goals: write the trials with a goal conceded to recordings/ (rerun .rrd)")
    p.add_argument("--no-noise", action="store_true",
                   help="turn the server's noise off (HFO's --deterministic); by default it is on, as HFO runs")
    return p


def _main(argv) -> int:
    from hfo_sim.game import HFOGame

    args = build_parser().parse_args(argv)
    keepers = [args.keeper] if args.keeper is not None else []
    for k in args.compare or []:
        if k not in keepers:
            keepers.append(k)
    if not keepers:
        keepers = ["agent2d"]
    try:      # setup: every bad spec is reported before any trial runs
        offense = make_offense(args.offense, args.attackers)
        resolved = [_resolve_keeper(k) for k in keepers]
        HFOGame(offense=offense.n_attackers, frames_per_trial=args.frames_per_trial)   # validates the options
    except KeeperError as exc:
        if raised_by_keeper(exc) is not None:      # the plug-in's own code raised: not bad input
            raise
        raise UsageError(str(exc)) from None
    except (ValueError, TypeError) as exc:
        raise UsageError(str(exc)) from None
    results, recorded = [], []
    for keeper, label in resolved:
        recorder = None
        if args.record is not None:
            from hfo_sim.recording import EpisodeRecorder

            path = recording_file(label, offense.name, args.seed)
            try:
                recorder = EpisodeRecorder(path, mode=args.record, labels={
                    "source": PROG, "keeper": label, "offense": offense.name, "attackers": offense.n_attackers,
                    "seed": args.seed})
            except OSError as exc:
                raise UsageError(f"--record: cannot write {path} ({exc.strerror or exc})") from None
        try:
            results.append(_run(keeper, label, offense, args.episodes, args.seed, args.frames_per_trial, 100,
                                not args.no_noise, recorder))
        finally:
            if recorder is not None:
                recorder.close()
                recorded.append((label, len(recorder.recorded), recorder.path, recorder.replaced))
    out = {"results": results, "pairs": pairwise_goal_tests(results), "alpha": ALPHA}
    results = out["results"]
    print(f"keepers v {results[0]['attackers']} {offense.name} attackers: {args.episodes} trials each, seed "
          f"{args.seed}, frames_per_trial {args.frames_per_trial}, {'no noise' if args.no_noise else 'server noise'}; "
          "95% Wilson intervals")
    print()
    print(format_results(results))
    if out["pairs"]:
        print()
        print(format_pairs(out["pairs"], out["alpha"]))
    total = sum(r["total_cycles"] for r in results)
    secs = sum(r["elapsed_s"] for r in results)
    print()
    print(f"simulated {total} cycles in {secs:.2f} s: {total / secs:.0f} cycles/s")
    for label, n, path, replaced in recorded:
        print(f"recorded {n} goals conceded by {label} to {path}" + (" (replacing its earlier recording)"
                                                                      if replaced else ""))
    return 0


def _play(argv) -> int:
    """:func:`_main`, with a failing keeper reported as a bug in its code: its traceback (when it raised)
    and one line naming it, exit code 1."""
    try:
        return _main(argv)
    except KeeperError as exc:
        raised = raised_by_keeper(exc)
        if raised is not None:
            traceback.print_exception(raised)
        print(f"{PROG}: error: {one_line(exc)}", file=sys.stderr)
        return EXIT_FAILED


def main(argv=None) -> int:
    """The CLI; returns the exit code: 0; 1 when a keeper raises or returns an invalid command (its
    traceback, then one line); 2 on bad input (one line on stderr); 130 on Ctrl-C."""
    return run_main(PROG, _play, argv)


if __name__ == "__main__":
    exit_process(main())
