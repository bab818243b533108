"""``python -m hfo_sim.train``: train teams with an advising method and report how they learn.

Defaults reproduce one run of the paper's protocol for the domain, as its registry entry
(:mod:`hfo_sim.domains`, docs/protocols.md) states it: HFO 10,000 training episodes with 100
greedy evaluation episodes every 20; Predator-Prey 10,000 episodes averaged in blocks of 100;
Spread 50,000 episodes with 100 evaluation episodes every 100. ``--runs`` repeats each
(method, budget) configuration; the runs go to worker processes (``--workers``,
default all cores, never more than the runs to do) or a Ray cluster (``--backend ray``).
Results go to ``--out`` (default a new folder under ``runs/``; an existing folder must be
empty), one file per finished run, and the report (``python -m hfo_sim.report``) is
written at the end. ``--resume DIR`` finishes a sweep from its manifest: no other flag is
needed, and the configuration flags that are given must agree with it.

Every input is checked before anything is created. Exit codes: 0 every run finished,
1 some run failed (or a file could not be written), 2 bad input, 130 interrupted.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import math
import platform
import sys
from importlib import metadata
from pathlib import Path

from .cli import EXIT_FAILED, EXIT_INTERRUPTED, Parser, UsageError, check_output_file, exit_process, int_in_range, \
    one_line, plural, run_main
from . import domains
from .experiment import results
from .experiment.config import (DEFAULT_DOMAIN, LEARNERS, METHODS, SELECTIONS, RunConfig, budget_str, parse_budget,
                                protocol_config)

PROG = "hfo_sim.train"
RECORD_CHOICES = ("none", "goals", "eval", "all")
#: Upper limits of the counts (a typo of a few digits must not hang or exhaust memory).
MAX_RUNS = 10_000
MAX_EPISODES = 1_000_000
MAX_EVAL_EPISODES = 100_000
MAX_EPISODE_LIMIT = 100_000
MAX_WORKERS = 256
#: Above this many evaluation episodes recorded in a sweep, ``--record goals``/``eval`` warns.
RECORD_WARN_EPISODES = 10_000

#: Flags that define the configurations, by argparse dest (checked against the manifest on --resume),
#: besides the domains' own settings (:func:`domain_settings`).
CONFIG_FLAGS = ("domain", "method", "budget", "runs", "seed", "episodes", "eval_every", "eval_episodes", "learner",
                "alpha", "gamma", "lam", "epsilon", "v_a", "v_b", "explore", "selection", "ask_conditions",
                "max_steps")
#: Defaults of the configuration flags that come from no domain's protocol.
FLAG_DEFAULTS = {"domain": DEFAULT_DOMAIN, "method": [METHODS[0]], "budget": [math.inf], "runs": 1, "seed": 0,
                 "selection": SELECTIONS[0]}


def domain_settings() -> dict:
    """The domains' own command-line settings by argparse dest: ``{dest: (Setting, [domain names])}``."""
    out: dict = {}
    for name in domains.names():
        for s in domains.get(name).settings:
            out.setdefault(s.dest, (s, []))[1].append(name)
    return out


def config_flags() -> tuple:
    """Every flag that defines the configurations (:data:`CONFIG_FLAGS` and the domains' settings)."""
    return CONFIG_FLAGS + tuple(domain_settings())


def _per_domain(what) -> str:
    """``"HFO 10000, Predator-Prey 10000, Spread 50000"``: a protocol value of every domain, for --help."""
    return ", ".join(f"{d.label} {what(d)}" for d in map(domains.get, domains.names()))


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


def _renamed_offense(text):
    raise argparse.ArgumentTypeError("train's number of HFO attackers is --attackers (as in scripted_keeper."
                                     "evaluate, where --offense names the attacking policy)")


def build_parser() -> argparse.ArgumentParser:
    names = domains.names()
    labels = [domains.get(n).label for n in names]
    blocks = [domains.get(n).label for n in names if domains.get(n).allows_block_evaluation()]
    p = Parser(prog=f"python -m {PROG}",
               description="Train teams of SARSA(λ)/Q(λ) learners with an advising method (PSAF, AdhocTD, "
                           f"AdhocTD-Q, Multi-IQL) on {', '.join(labels[:-1])} or {labels[-1]}, and report the "
                           "learning curves.")
    p.add_argument("--method", nargs="+", choices=METHODS, default=None, metavar="METHOD",
                   help=f"advising method(s), several allowed: {', '.join(METHODS)} (default: {METHODS[0]})")
    p.add_argument("--domain", choices=names, default=None, help=f"domain (default: {DEFAULT_DOMAIN})")
    p.add_argument("--budget", nargs="+", type=_budget, default=None, metavar="B",
                   help="b_ask = b_give per agent, non-negative integers or 'inf', several allowed (default: inf)")
    p.add_argument("--episodes", type=int_in_range("--episodes", 1, MAX_EPISODES), default=None,
                   help=f"training episodes per run, 1 to {MAX_EPISODES:,} (default: the paper's, "
                        f"{_per_domain(lambda d: d.protocol.episodes)})")
    p.add_argument("--eval-every", type=int_in_range("--eval-every", 1, MAX_EPISODES), default=None,
                   help="training episodes between evaluations, at most --episodes (default: "
                        f"{_per_domain(lambda d: d.protocol.eval_every)})")
    p.add_argument("--eval-episodes", type=int_in_range("--eval-episodes", 0, MAX_EVAL_EPISODES), default=None,
                   help=f"greedy evaluation episodes per evaluation, 0 to {MAX_EVAL_EPISODES:,}; 0 ({', '.join(blocks)} "
                        "only) averages the training episodes instead (default: "
                        f"{_per_domain(lambda d: d.protocol.eval_episodes)})")
    p.add_argument("--runs", type=int_in_range("--runs", 1, MAX_RUNS), default=None,
                   help=f"independent runs per configuration, 1 to {MAX_RUNS:,} (default: 1)")
    p.add_argument("--seed", type=int_in_range("--seed", 0), default=None,
                   help="root seed; each (configuration, run) derives its own (default: 0)")
    p.add_argument("--workers", type=int_in_range("--workers", 1, MAX_WORKERS), default=None,
                   help=f"worker processes, 1 to {MAX_WORKERS}, never more than the runs to do (default: all cores)")
    p.add_argument("--backend", choices=("local", "ray"), default="local",
                   help="local worker processes, or a Ray cluster (pip install 'hfo_sim[ray]') (default: local)")
    p.add_argument("--address", default=None,
                   help="with --backend ray: address of an existing cluster whose nodes see the results folder "
                        "(default: start one here)")
    p.add_argument("--out", type=Path, default=None,
                   help="results folder, new or empty (default: a new folder under runs/)")
    p.add_argument("--resume", type=Path, default=None, metavar="DIR",
                   help="finish the interrupted sweep in DIR from its manifest, without redoing finished runs; "
                        "configuration flags may be left out, those given must agree with it")
    learning = domains.get(DEFAULT_DOMAIN).learning
    p.add_argument("--learner", choices=tuple(LEARNERS), default=None,
                   help="sarsa: SARSA(λ); q: Watkins Q(λ) (default: the paper's, "
                        f"{_per_domain(lambda d: d.learner)})")
    p.add_argument("--alpha", type=_unit_float("--alpha", low_open=True), default=None,
                   help=f"learning rate α in (0, 1] (default: {learning['alpha']})")
    p.add_argument("--gamma", type=_unit_float("--gamma"), default=None,
                   help=f"discount γ in [0, 1] (default: {learning['gamma']})")
    p.add_argument("--lam", type=_unit_float("--lam"), default=None,
                   help=f"trace decay λ in [0, 1] (default: {learning['lam']})")
    p.add_argument("--epsilon", type=_unit_float("--epsilon"), default=None,
                   help=f"exploration ε in [0, 1] (default: {learning['epsilon']})")
    p.add_argument("--v-a", type=_positive_float("--v-a"), default=None,
                   help=f"asking parameter v_a of P_ask (default: {_per_domain(lambda d: d.v_a)})")
    p.add_argument("--v-b", type=_positive_float("--v-b"), default=None,
                   help=f"giving parameter v_b of P_give (default: {_per_domain(lambda d: d.v_b)})")
    explores = tuple(dict.fromkeys(e for n in names for e in domains.get(n).explore_probs))
    p.add_argument("--explore", choices=explores, default=None,
                   help="exploratory pick: uniform, or HFO's reference SHOOT/DRIBBLE 1/3, passes 1/6 (default: "
                        f"{_per_domain(lambda d: d.explore)})")
    p.add_argument("--selection", choices=SELECTIONS, default=None,
                   help="PSAF's Γ when several sharers send a value for one action (default: random, as in the paper)")
    p.add_argument("--ask-conditions", choices=domains.ASK_CONDITIONS, default=None,
                   help="reference: ask only after the first finished episode and once per state per episode, as the "
                        "reference HFO implementation does; none: ask at every decision (default: "
                        f"{_per_domain(lambda d: d.ask_conditions)})")
    for dest, (setting, _) in domain_settings().items():
        p.add_argument(setting.flag, type=int_in_range(setting.flag, setting.low, setting.high), default=None,
                       help=setting.help)
    p.add_argument("--offense", type=_renamed_offense, default=None, help=argparse.SUPPRESS)
    p.add_argument("--max-steps", type=int_in_range("--max-steps", 1, MAX_EPISODE_LIMIT), default=None,
                   help=f"episode limit, 1 to {MAX_EPISODE_LIMIT:,}: the option "
                        + ", ".join(f"{d.label} {d.episode_limit} (default {d.defaults[d.episode_limit]})"
                                    for d in map(domains.get, names)))
    p.add_argument("--record", choices=RECORD_CHOICES, default="none",
                   help="write rerun recordings (.rrd) of none, goal episodes, evaluation episodes or all episodes "
                        "to RESULTS_DIR/recordings/ (default: none)")
    p.add_argument("--record-evals", type=int_in_range("--record-evals", 0, MAX_EPISODES), default=None, metavar="N",
                   help="with --record: record the episodes of every N-th evaluation only; 0 records no evaluation "
                        "episode, only training ones (default: 1, every evaluation)")
    p.add_argument("--save-agents", type=Path, default=None, metavar="PATH",
                   help="save the final team of the first run of the first configuration to PATH (.npz, no pickle)")
    p.add_argument("--no-report", action="store_true", help="do not write the report at the end")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    return p


def _flag(dest: str) -> str:
    return "--" + dest.replace("_", "-")


def _value(args, dest: str):
    """The value of a configuration flag: given, else its default (domain-dependent ones: None)."""
    v = getattr(args, dest)
    return FLAG_DEFAULTS.get(dest) if v is None else v


def configs_from_args(args) -> list[RunConfig]:
    """The configurations of a new sweep (every method x budget); UsageError for flags that do not fit."""
    domain = _value(args, "domain")
    spec = domains.get(domain)
    proto = spec.protocol
    methods = _value(args, "method")
    budgets = _value(args, "budget")
    episodes = args.episodes or proto.episodes
    eval_every = args.eval_every or proto.eval_every
    eval_episodes = proto.eval_episodes if args.eval_episodes is None else args.eval_episodes
    if eval_every > episodes:
        raise UsageError(f"--eval-every {eval_every} is larger than --episodes {episodes}; it must be at most --episodes")
    if eval_episodes == 0 and not spec.allows_block_evaluation():
        allowed = [n for n in domains.names() if domains.get(n).allows_block_evaluation()]
        raise UsageError(f"--eval-episodes 0 is only allowed for {', '.join(allowed) or 'no domain'}; {domain} needs "
                         f"evaluation episodes (1 to {MAX_EVAL_EPISODES:,})")
    conditions = args.ask_conditions or spec.ask_conditions
    options = {}
    for dest, (setting, owners) in domain_settings().items():
        if getattr(args, dest) is not None:
            if domain not in owners:
                raise UsageError(f"{setting.flag} applies to --domain {' or '.join(owners)} only")
            options[setting.option] = getattr(args, dest)
    if args.max_steps is not None:
        options[spec.episode_limit] = args.max_steps
    if len(set(methods)) != len(methods) or len(set(map(budget_str, budgets))) != len(budgets):
        raise UsageError("each --method and --budget may be given once")
    given = {k: getattr(args, k) for k in ("learner", "alpha", "gamma", "lam", "epsilon", "v_a", "v_b", "explore")
             if getattr(args, k) is not None}
    return [protocol_config(domain, method=m, budget=b, episodes=episodes, eval_every=eval_every,
                            eval_episodes=eval_episodes, selection=_value(args, "selection"),
                            ask_after_first_episode=conditions == "reference",
                            ask_once_per_state=conditions == "reference", domain_options=options, **given)
            for m in methods for b in budgets]


def package_versions() -> dict:
    out = {"python": platform.python_version()}
    for name in ("hfo_sim", "numpy", "numba", "gymnasium", "pettingzoo", "rerun-sdk", "scipy", "matplotlib"):
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = None
    return out


# -- resume: the manifest holds the configuration ------------------------------------------------
def manifest_plan(root: Path, manifest: dict) -> tuple[list[RunConfig], int, int]:
    """(configurations, runs, root seed) of a results folder's manifest; UsageError naming the file if bad."""
    where = root / "manifest.json"
    try:
        configs = [RunConfig.from_dict(d) for d in manifest["configs"]]
        runs, seed = manifest["runs"], manifest["seed"]
    except (KeyError, TypeError, ValueError, AttributeError) as exc:
        raise UsageError(f"{where}: not a manifest of hfo_sim.train ({type(exc).__name__}: {one_line(exc)})") from None
    if not configs or not isinstance(runs, int) or runs < 1 or not isinstance(seed, int) or seed < 0 \
            or any(c.domain not in domains.names() for c in configs):
        raise UsageError(f"{where}: not a manifest of hfo_sim.train (no configurations, or bad runs, seed or domain)")
    return configs, runs, seed


def stored_flags(configs: list[RunConfig], runs: int, seed: int) -> dict:
    """What each configuration flag was in the sweep of ``configs`` (domain settings with their defaults)."""
    c = configs[0]
    d, opts = c.domain, c.domain_options
    spec = domains.get(d)
    own = {s.dest: spec.setting(opts, s.option) for s in spec.settings}
    return {
        "domain": d, "method": list(dict.fromkeys(x.method for x in configs)),
        "budget": list(dict.fromkeys(x.budget for x in configs)), "runs": runs, "seed": seed,
        "episodes": c.episodes, "eval_every": c.eval_every, "eval_episodes": c.eval_episodes, "learner": c.learner,
        "alpha": c.alpha, "gamma": c.gamma, "lam": c.lam, "epsilon": c.epsilon, "v_a": c.v_a, "v_b": c.v_b,
        "explore": c.explore, "selection": c.selection,
        "ask_conditions": "reference" if c.ask_after_first_episode else "none",
        "max_steps": spec.setting(opts, spec.episode_limit),
        **{dest: own.get(dest) for dest in domain_settings()},
    }


def _comparable(dest: str, value):
    if dest == "method":
        return frozenset(value)
    if dest == "budget":
        return frozenset(map(budget_str, value))
    return value


def _shown(dest: str, value) -> str:
    if value is None:
        return "not used"
    if dest == "budget":
        return " ".join(map(budget_str, value))
    return " ".join(map(str, value)) if isinstance(value, list) else str(value)


def check_resume_flags(args, stored: dict, root: Path) -> None:
    """UsageError listing every configuration flag given that disagrees with the sweep in ``root``
    (methods and budgets are compared as sets)."""
    wrong = [f"{_flag(d)} {_shown(d, getattr(args, d))} (the folder's: {_shown(d, stored[d])})"
             for d in config_flags()
             if getattr(args, d) is not None and _comparable(d, getattr(args, d)) != _comparable(d, stored[d])]
    if wrong:
        raise UsageError(f"--resume {root}: the folder holds another configuration: {'; '.join(wrong)}; "
                         "leave these flags out (the manifest holds the configuration) or give its values")


def _resume(args) -> tuple[Path, list[RunConfig], int, int]:
    root = args.resume
    if args.out is not None:
        raise UsageError(f"--resume {root} continues the sweep in its own folder; --out cannot be combined with it")
    if not root.is_dir():
        raise UsageError(f"--resume {root}: no such folder")
    try:
        manifest = results.read_manifest(root)
    except ValueError as exc:
        raise UsageError(f"--resume {exc}") from None
    configs, runs, seed = manifest_plan(root, manifest)
    check_resume_flags(args, stored_flags(configs, runs, seed), root)
    return root, configs, runs, seed


# -- checks before anything is created --------------------------------------------------------------
def _check_new_out(root: Path) -> None:
    """A new results folder must not exist, or be an empty folder."""
    if not root.exists():
        return
    if not root.is_dir():
        raise UsageError(f"--out {root} is a file; give a new or empty folder")
    if (root / "manifest.json").exists():
        raise UsageError(f"--out {root} already holds results; use --resume {root} or another --out")
    n = sum(1 for _ in root.iterdir())
    if n:
        raise UsageError(f"--out {root} is a folder of other files ({plural(n, 'entry', 'entries')}, no manifest.json); "
                         "results would mix with them: give a new or empty folder")


def _check_writable(folder: Path) -> None:
    try:
        folder.mkdir(parents=True, exist_ok=True)
        probe = folder / ".write-test"
        probe.write_text("")
        probe.unlink()
    except OSError as exc:
        raise UsageError(f"{folder} is not writable ({exc.strerror or exc})") from None


def _check_run_options(args) -> None:
    """Flags that do not change the configurations: backend, address, recording, saved team."""
    from .experiment.sweep import ray_installed

    if args.address is not None and args.backend != "ray":
        raise UsageError("--address joins a Ray cluster and needs --backend ray")
    if args.backend == "ray" and not ray_installed():
        raise UsageError("--backend ray needs the ray extra: pip install 'hfo_sim[ray]'")
    if args.record_evals is not None and args.record == "none":
        raise UsageError("--record-evals selects evaluations to record; give --record goals, eval or all")
    if args.record == "eval" and args.record_evals == 0:
        raise UsageError("--record eval with --record-evals 0 would record nothing; give --record-evals 1 or more")
    if args.save_agents is not None:
        check_output_file(args.save_agents, "--save-agents")


def _record_evals(args) -> int:
    """``--record-evals``, default 1 (every evaluation)."""
    return 1 if args.record_evals is None else args.record_evals


def recorded_evaluations(configs: list[RunConfig], runs: int, record_evals: int) -> int:
    """Evaluation episodes a sweep's recordings may hold (all of them are goals at worst)."""
    if record_evals == 0:
        return 0
    # evaluation points k = 0 (the untrained team), 1, ..., episodes // eval_every; every record_evals-th from 0
    return runs * sum((c.episodes // c.eval_every // record_evals + 1) * c.eval_episodes for c in configs)


def _warn_recording_size(args, configs, runs) -> None:
    if args.record not in ("goals", "eval"):
        return
    n = recorded_evaluations(configs, runs, _record_evals(args))
    if n <= RECORD_WARN_EPISODES:
        return
    spec = domains.get(configs[0].domain)
    size = (f" ({spec.label}: about {n * spec.recorded_episode_bytes / 1e6:,.0f} MB if they all were)"
            if spec.recorded_episode_bytes else "")
    print(f"{PROG}: warning: --record {args.record} may record up to {n:,} evaluation episodes{size}; "
          "--record-evals N records every N-th evaluation only, --record-evals 0 only training episodes",
          file=sys.stderr)


# -- the command ---------------------------------------------------------------------------------------
def main(argv=None) -> int:
    return run_main(PROG, _main, argv, interrupted="interrupted before any run started")


def _main(argv) -> int:
    args = build_parser().parse_args(argv)
    from .experiment import sweep

    if args.resume is not None:
        root, configs, runs, seed = _resume(args)
        _check_run_options(args)
        _check_writable(root)
    else:
        configs = configs_from_args(args)
        runs, seed = _value(args, "runs"), _value(args, "seed")
        _check_run_options(args)
        root = args.out or Path("runs") / _dt.datetime.now().strftime(f"{configs[0].domain}-%Y%m%d-%H%M%S")
        _check_new_out(root)
        _warn_recording_size(args, configs, runs)
        _check_writable(root)
        results.write_manifest(root, {
            "configs": [c.to_dict() for c in configs], "runs": runs, "seed": seed,
            "domain": configs[0].domain, "argv": ["python", "-m", PROG, *(argv if argv is not None else sys.argv[1:])],
            "versions": package_versions(), "created": _dt.datetime.now().isoformat(timespec="seconds"),
            "seeds": {c.config_id: [sweep.run_seed(seed, c, r) for r in range(runs)] for c in configs},
        })
    try:
        return _run(args, root, configs, runs, seed)
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted; finished runs are kept, continue with --resume {root}", file=sys.stderr)
        return EXIT_INTERRUPTED
    except OSError as exc:           # e.g. a full disk while writing the report
        print(f"{PROG}: error: {one_line(exc)}", file=sys.stderr)
        return EXIT_FAILED


def _run(args, root: Path, configs: list[RunConfig], runs: int, seed: int) -> int:
    from .experiment import sweep

    tasks = sweep.plan(configs, runs, seed)
    todo = sweep.unfinished(tasks, root)
    workers = sweep.worker_count(args.workers or sweep.default_workers(), len(todo))
    domain = configs[0].domain
    to_do = "" if len(todo) == len(tasks) else f" ({len(todo)} still to do)"
    print(f"{PROG}: {plural(len(configs), 'configuration')} x {plural(runs, 'run')}{to_do} on {domain}, "
          f"{configs[0].episodes:,} episodes each, {plural(workers, 'worker')}; results in {root}", flush=True)
    outcomes = sweep.run_sweep(tasks, root, workers, backend=args.backend, address=args.address,
                               metric=domains.get(domain).primary_metric, quiet=args.quiet, record=args.record,
                               save_agents=args.save_agents, record_evals=_record_evals(args))
    failed = [o for o in outcomes if not o.ok]
    if args.record != "none":
        files = sorted((root / "recordings").rglob("*.rrd"))
        print(f"recordings: {plural(len(files), 'file')} in {root / 'recordings'}")
    reported = args.no_report or not results.finished_runs(root) or _write_report(root)
    n_done = len(results.finished_runs(root))
    print(f"{PROG}: {n_done}/{plural(len(tasks), 'run')} finished" + (f", {len(failed)} failed" if failed else ""))
    return 0 if n_done == len(tasks) and not failed and reported else EXIT_FAILED


def _write_report(root: Path) -> bool:
    """The report of the sweep in ``root``; False (and one line) when the run files do not allow one."""
    from . import report

    try:
        print(f"report: {report.make_report(root)}")
    except ValueError as exc:
        print(f"{PROG}: the report could not be written: {one_line(exc)}", file=sys.stderr)
        return False
    return True


if __name__ == "__main__":
    exit_process(main())
