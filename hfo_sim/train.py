"""``python -m hfo_sim.train``: train teams with an advising method and report how they learn.

Defaults reproduce one run of the paper's protocol for the domain (SPEC section 7):
HFO 10,000 training episodes with 100 greedy evaluation episodes every 20;
Predator-Prey 10,000 episodes averaged in blocks of 100; Spread 50,000
episodes with 100 evaluation episodes every 100. ``--runs`` repeats each
(method, budget) configuration; the runs go to worker processes (``--workers``,
default all cores) or a Ray cluster (``--backend ray``). Results go to ``--out``
(default a new folder under ``runs/``), one file per finished run, and the
report (``python -m hfo_sim.report``) is written at the end.

Exit codes: 0 every run finished, 1 some run failed, 2 bad input, 130 interrupted.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import json
import math
import os
import platform
import sys
from importlib import metadata
from pathlib import Path

from .cli import Parser, UsageError, int_at_least
from .experiment import results
from .experiment.config import DOMAINS, LEARNERS, METHODS, PROTOCOLS, RunConfig, budget_str, parse_budget

RECORD_CHOICES = ("none", "goals", "eval", "all")


def _unit_float(name, low_open=False):
    def parse(text):
        try:
            v = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a number, got {text!r}") from None
        ok = (0.0 < v <= 1.0) if low_open else (0.0 <= v <= 1.0)
        if not ok or math.isnan(v):
            rng = "(0, 1]" if low_open else "[0, 1]"
            raise argparse.ArgumentTypeError(f"{name} must be in {rng}, got {text!r}")
        return v
    return parse


def _positive_float(name):
    def parse(text):
        try:
            v = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a positive number, got {text!r}") from None
        if not v > 0 or math.isinf(v):
            raise argparse.ArgumentTypeError(f"{name} must be a positive number, got {text!r}")
        return v
    return parse


def _budget(text):
    try:
        return parse_budget(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def build_parser() -> argparse.ArgumentParser:
    p = Parser(prog="python -m hfo_sim.train",
                description="Train teams of SARSA(λ)/Q(λ) learners with an advising method (PSAF, AdhocTD, "
                            "AdhocTD-Q, Multi-IQL) on HFO, Predator-Prey or Spread, and report the learning curves.")
    p.add_argument("--method", nargs="+", choices=METHODS, default=None, metavar="METHOD",
                   help=f"advising method(s), several allowed: {', '.join(METHODS)} (default: psaf)")
    p.add_argument("--domain", choices=DOMAINS, default="hfo", help="domain (default: hfo)")
    p.add_argument("--budget", nargs="+", type=_budget, default=None, metavar="B",
                   help="b_ask = b_give per agent, non-negative integers or 'inf', several allowed (default: inf)")
    p.add_argument("--episodes", type=int_at_least("--episodes", 1), default=None,
                   help="training episodes per run (default: the paper's, HFO 10000, Predator-Prey 10000, Spread 50000)")
    p.add_argument("--eval-every", type=int_at_least("--eval-every", 1), default=None,
                   help="training episodes between evaluations (default: HFO 20, Predator-Prey 100, Spread 100)")
    p.add_argument("--eval-episodes", type=int_at_least("--eval-episodes", 0), default=None,
                   help="greedy evaluation episodes per evaluation; 0 averages the training episodes instead "
                        "(default: HFO 100, Predator-Prey 0, Spread 100)")
    p.add_argument("--runs", type=int_at_least("--runs", 1), default=1, help="independent runs per configuration (default: 1)")
    p.add_argument("--seed", type=int_at_least("--seed", 0), default=0, help="root seed; each (configuration, run) derives its own (default: 0)")
    p.add_argument("--workers", type=int_at_least("--workers", 1), default=None, help="worker processes (default: all cores)")
    p.add_argument("--backend", choices=("local", "ray"), default="local",
                   help="local worker processes, or a Ray cluster (pip install 'hfo_sim[ray]') (default: local)")
    p.add_argument("--address", default=None, help="with --backend ray: address of an existing cluster (default: start one here)")
    p.add_argument("--out", type=Path, default=None, help="results folder (default: a new folder under runs/)")
    p.add_argument("--resume", type=Path, default=None, metavar="DIR",
                   help="finish the interrupted sweep in DIR without redoing finished runs (same flags as the first call)")
    p.add_argument("--learner", choices=LEARNERS, default=None,
                   help="sarsa: SARSA(λ); q: Watkins Q(λ) (default: the paper's, HFO and Spread sarsa, Predator-Prey q)")
    p.add_argument("--alpha", type=_unit_float("--alpha", low_open=True), default=0.1, help="learning rate α in (0, 1] (default: 0.1)")
    p.add_argument("--gamma", type=_unit_float("--gamma"), default=0.9, help="discount γ in [0, 1] (default: 0.9)")
    p.add_argument("--lam", type=_unit_float("--lam"), default=0.9, help="trace decay λ in [0, 1] (default: 0.9)")
    p.add_argument("--epsilon", type=_unit_float("--epsilon"), default=0.1, help="exploration ε in [0, 1] (default: 0.1)")
    p.add_argument("--v-a", type=_positive_float("--v-a"), default=None,
                   help="asking parameter v_a of P_ask (default: HFO 0.5, Predator-Prey 0.2, Spread 1.0)")
    p.add_argument("--v-b", type=_positive_float("--v-b"), default=None,
                   help="giving parameter v_b of P_give (default: HFO 1.5, Predator-Prey 1.0, Spread 0.5)")
    p.add_argument("--explore", choices=("uniform", "reference"), default=None,
                   help="exploratory pick: uniform, or HFO's reference SHOOT/DRIBBLE 1/3, passes 1/6 (default: HFO reference)")
    p.add_argument("--selection", choices=("random", "confident"), default="random",
                   help="PSAF's Γ when several sharers send a value for one action (default: random, as in the paper)")
    p.add_argument("--ask-conditions", choices=("reference", "none"), default=None,
                   help="reference: ask only after the first finished episode and once per state per episode, as the "
                        "reference HFO implementation does; none: ask at every decision (default: HFO reference, grids none)")
    p.add_argument("--offense", type=int_at_least("--offense", 1), default=None, help="HFO: attackers (default: 3)")
    p.add_argument("--grid-size", type=int_at_least("--grid-size", 1), default=None, help="Predator-Prey: N of the N x N torus (default: 5; SPEC's 10 gives the learners no capture to learn from)")
    p.add_argument("--max-steps", type=int_at_least("--max-steps", 1), default=None,
                   help="episode limit: HFO frames_per_trial in cycles (default 200), Predator-Prey steps (default 2500), "
                        "Spread steps (default 20)")
    p.add_argument("--record", choices=RECORD_CHOICES, default="none",
                   help="write rerun recordings (.rrd) of none, goal episodes, evaluation episodes or all episodes "
                        "to recordings/ (default: none)")
    p.add_argument("--save-agents", type=Path, default=None, metavar="PATH",
                   help="save the final team of the first run of the first configuration to PATH (.npz, no pickle)")
    p.add_argument("--no-report", action="store_true", help="do not write the report at the end")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    return p


def configs_from_args(args) -> list[RunConfig]:
    proto = PROTOCOLS[args.domain]
    methods = args.method or ["psaf"]
    budgets = args.budget or [math.inf]
    episodes = args.episodes or proto["episodes"]
    eval_every = args.eval_every or proto["eval_every"]
    eval_episodes = proto["eval_episodes"] if args.eval_episodes is None else args.eval_episodes
    if eval_every > episodes:
        raise UsageError(f"--eval-every {eval_every} is larger than --episodes {episodes}; it must be at most --episodes")
    if args.domain == "hfo" and eval_episodes == 0:
        raise UsageError("--eval-episodes 0 is only allowed for predator-prey; HFO and Spread need evaluation episodes")
    conditions = args.ask_conditions or ("reference" if args.domain == "hfo" else "none")
    options = dict(proto.get("domain_options", {}))
    if args.offense is not None:
        if args.domain != "hfo":
            raise UsageError("--offense applies to --domain hfo only")
        options["offense"] = args.offense
    if args.grid_size is not None:
        if args.domain != "predator-prey":
            raise UsageError("--grid-size applies to --domain predator-prey only")
        options["size"] = args.grid_size
    if args.max_steps is not None:
        options["frames_per_trial" if args.domain == "hfo" else "max_steps"] = args.max_steps
    if len(set(methods)) != len(methods) or len(set(map(budget_str, budgets))) != len(budgets):
        raise UsageError("each --method and --budget may be given once")
    return [RunConfig(domain=args.domain, method=m, budget=b, episodes=episodes, eval_every=eval_every,
                      eval_episodes=eval_episodes, learner=args.learner or proto["learner"],
                      alpha=args.alpha, gamma=args.gamma, lam=args.lam, epsilon=args.epsilon,
                      v_a=args.v_a or proto["v_a"], v_b=args.v_b or proto["v_b"],
                      explore=args.explore or proto["explore"], selection=args.selection,
                      ask_after_first_episode=conditions == "reference",
                      ask_once_per_state=conditions == "reference",
                      domain_options=tuple(sorted(options.items())))
            for m in methods for b in budgets]


def package_versions() -> dict:
    out = {"python": platform.python_version()}
    for name in ("hfo_sim", "numpy", "pymunk", "gymnasium", "pettingzoo", "rerun-sdk", "scipy", "matplotlib"):
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = None
    return out


def _check_writable(folder: Path) -> None:
    try:
        folder.mkdir(parents=True, exist_ok=True)
        probe = folder / ".write-test"
        probe.write_text("")
        probe.unlink()
    except OSError as exc:
        raise UsageError(f"--out {folder} is not writable ({exc.strerror or exc})") from None


def main(argv=None) -> int:
    try:
        return _main(argv)
    except UsageError as exc:
        print(f"hfo_sim.train: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("hfo_sim.train: interrupted; finished runs are kept, continue with --resume", file=sys.stderr)
        return 130


def _main(argv) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:   # --help
        return int(exc.code or 0)
    configs = configs_from_args(args)
    from .experiment import sweep

    workers = args.workers or sweep.default_workers()
    if args.resume is not None:
        root = args.resume
        if not root.is_dir():
            raise UsageError(f"--resume {root}: no such folder")
        try:
            manifest = results.read_manifest(root)
        except ValueError as exc:
            raise UsageError(f"--resume {exc}") from None
        expected = [c.to_dict() for c in configs]
        if manifest.get("configs") != expected or manifest.get("runs") != args.runs or manifest.get("seed") != args.seed:
            raise UsageError(f"--resume {root}: the folder holds another configuration "
                             f"(its command: {' '.join(manifest.get('argv', []))}); give the same flags")
        _check_writable(root)
    else:
        root = args.out or Path("runs") / _dt.datetime.now().strftime(f"{args.domain}-%Y%m%d-%H%M%S")
        if root.exists() and (root / "manifest.json").exists():
            raise UsageError(f"--out {root} already holds results; use --resume {root} or another --out")
        _check_writable(root)
        results.write_manifest(root, {
            "configs": [c.to_dict() for c in configs], "runs": args.runs, "seed": args.seed,
            "domain": args.domain, "argv": ["python", "-m", "hfo_sim.train", *(argv if argv is not None else sys.argv[1:])],
            "versions": package_versions(), "created": _dt.datetime.now().isoformat(timespec="seconds"),
            "seeds": {c.config_id: [sweep.run_seed(args.seed, c, r) for r in range(args.runs)] for c in configs},
        })
    tasks = sweep.plan(configs, args.runs, args.seed)
    proto = PROTOCOLS[args.domain]
    print(f"hfo_sim.train: {len(configs)} configuration(s) x {args.runs} run(s) on {args.domain}, "
          f"{configs[0].episodes} episodes each, {workers} worker(s); results in {root}", flush=True)
    outcomes = sweep.run_sweep(tasks, root, workers, backend=args.backend, address=args.address,
                               metric=proto["metric"], quiet=args.quiet, record=args.record,
                               save_agents=args.save_agents)
    failed = [o for o in outcomes if not o.ok]
    if not args.no_report and results.finished_runs(root):
        from . import report

        summary = report.make_report(root)
        print(f"report: {summary}")
    n_done = len(results.finished_runs(root))
    print(f"hfo_sim.train: {n_done}/{len(tasks)} runs finished" + (f", {len(failed)} failed" if failed else ""))
    return 0 if n_done == len(tasks) and not failed else 1


if __name__ == "__main__":
    raise SystemExit(main())
