"""A sweep: every (configuration, run) of an experiment, spread over worker processes or Ray.

Each task is independent and deterministic: its seed is ``run_seed(root_seed,
config, run)``, so the results never depend on the number of workers or the
backend. A finished task writes its run file atomically (``results.write_run``);
a failed task writes its error to ``failed/`` and the others go on. ``resume``
skips tasks whose run file already exists and reads back.
"""

from __future__ import annotations

import os
import queue
import sys
import time
import traceback
from dataclasses import dataclass
from pathlib import Path

from . import results
from .config import RunConfig
from .runner import Run, run_seed


@dataclass(frozen=True)
class Task:
    config: RunConfig
    run: int
    seed: int

    @property
    def name(self) -> str:
        return f"{self.config.config_id}/run_{self.run:04d}"


@dataclass
class Outcome:
    task: Task
    ok: bool
    summary: str
    error: str = ""


def plan(configs: list[RunConfig], runs: int, root_seed: int) -> list[Task]:
    return [Task(c, r, run_seed(root_seed, c, r)) for c in configs for r in range(runs)]


def execute_task(task: Task, root: str, progress_queue=None, record: str = "none",
                 team_path: str | None = None, write: bool = True) -> Outcome:
    """Run one task in this process and write its file. Never raises for a failing run.

    ``team_path``: also save the trained team there (``hfo_sim.experiment.team``);
    ``write=False``: do not write the run file (used to rebuild a team of a finished run).
    """
    path = results.run_path(Path(root), task.config.config_id, task.run)
    fail = results.failure_path(Path(root), task.config.config_id, task.run)
    last = [0]

    def progress(episodes_done: int, values: dict) -> None:
        if progress_queue is not None:
            progress_queue.put((task.name, episodes_done - last[0], values))
        last[0] = episodes_done

    recorder = None
    try:
        if record != "none":
            from ..recording import sweep_recorder

            recorder = sweep_recorder(Path(root), task, record)
        run = Run(task.config, task.run, task.seed, recorder=recorder)
        meta, arrays = run.execute(progress)
        if team_path is not None:
            from .team import save_team

            save_team(team_path, run.agents, meta)
        if write:
            results.write_run(path, meta, arrays)
        if fail.exists():
            fail.unlink()
        final = {k[len("metric_"):]: float(v[-1]) for k, v in arrays.items() if k.startswith("metric_") and len(v)}
        shared = int(arrays["spent_give"][-1].sum()) if len(arrays["spent_give"]) else 0
        text = ", ".join(f"{k} {v:.3g}" for k, v in final.items())
        return Outcome(task, True, f"{task.name}: {text}, shared {shared}, {meta['elapsed_s']:.1f} s")
    except KeyboardInterrupt:
        raise
    except Exception as exc:
        err = "".join(traceback.format_exception(exc))
        results.atomic_write_text(fail, err)
        return Outcome(task, False, f"{task.name}: FAILED: {type(exc).__name__}: {exc}", err)
    finally:
        if recorder is not None:
            recorder.close()


def _execute_in_worker(task, root, progress_queue, record, team_path):
    # Worker processes ignore Ctrl-C: the parent decides, and a task finishes or is lost whole.
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    return execute_task(task, root, progress_queue, record, team_path)


class Progress:
    """A tqdm bar over all training episodes of the sweep, with the latest metric and time left."""

    def __init__(self, total_episodes: int, metric: str, quiet: bool = False):
        from tqdm import tqdm

        self.metric = metric
        self.bar = tqdm(total=total_episodes, unit="ep", dynamic_ncols=True, disable=quiet,
                        file=sys.stderr, smoothing=0.05)

    def advance(self, name: str, episodes: int, values: dict) -> None:
        self.bar.update(episodes)
        if self.metric in values:
            self.bar.set_postfix_str(f"{name} {self.metric}={values[self.metric]:.3g}", refresh=False)

    def line(self, text: str) -> None:
        self.bar.write(text, file=sys.stdout)

    def close(self) -> None:
        self.bar.close()


def run_sweep(tasks: list[Task], root: Path, workers: int, backend: str = "local", address: str | None = None,
              metric: str = "gp", quiet: bool = False, record: str = "none",
              save_agents: Path | None = None) -> list[Outcome]:
    """Run the tasks not yet finished; return the outcomes of those run now (finished ones are skipped).

    ``save_agents``: save the trained team of the first task there (rebuilt by re-running
    that task, deterministically, when it had already finished).
    """
    root = Path(root)
    results.remove_stale_temporaries(root)
    todo = [t for t in tasks if not _finished(root, t)]
    team = {tasks[0]: str(save_agents)} if save_agents is not None and tasks else {}
    total = sum(t.config.episodes for t in todo)
    bar = Progress(total, metric, quiet)
    outcomes: list[Outcome] = []
    try:
        if backend == "ray":
            outcomes = _run_ray(todo, root, workers, address, bar, record, team)
        elif workers <= 1 or len(todo) <= 1:
            q = _LocalQueue(bar)
            for t in todo:
                out = execute_task(t, str(root), q, record, team.get(t))
                outcomes.append(out)
                bar.line(out.summary)
        else:
            outcomes = _run_pool(todo, root, workers, bar, record, team)
        if team and tasks[0] not in todo:
            execute_task(tasks[0], str(root), None, "none", team[tasks[0]], write=False)
    finally:
        bar.close()
    return outcomes


def _finished(root: Path, task: Task) -> bool:
    path = results.run_path(root, task.config.config_id, task.run)
    if not path.is_file():
        return False
    try:
        meta, _ = results.read_run(path)
    except ValueError:
        path.unlink()          # unreadable: run it again
        return False
    return meta.get("seed") == task.seed and meta.get("config") == task.config.to_dict()


class _LocalQueue:
    """Progress sink for the in-process path: same interface as a multiprocessing queue's put."""

    def __init__(self, bar: Progress):
        self.bar = bar

    def put(self, item) -> None:
        self.bar.advance(*item)


def _run_pool(todo, root, workers, bar, record, team):
    import multiprocessing as mp
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
    from concurrent.futures.process import BrokenProcessPool

    ctx = mp.get_context("spawn" if sys.platform == "darwin" else "fork")
    manager = ctx.Manager()
    q = manager.Queue()
    outcomes = []
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=ctx)
    try:
        futures = {pool.submit(_execute_in_worker, t, str(root), q, record, team.get(t)): t for t in todo}
        pending = set(futures)
        while pending:
            done, pending = wait(pending, timeout=0.2, return_when=FIRST_COMPLETED)
            _drain(q, bar)
            for f in done:
                task = futures[f]
                try:
                    out = f.result()
                except BrokenProcessPool as exc:
                    out = Outcome(task, False, f"{task.name}: FAILED: worker process died ({exc})", str(exc))
                except Exception as exc:
                    out = Outcome(task, False, f"{task.name}: FAILED: {type(exc).__name__}: {exc}", str(exc))
                outcomes.append(out)
                bar.line(out.summary)
        _drain(q, bar)
    except KeyboardInterrupt:
        pool.shutdown(wait=False, cancel_futures=True)
        for p in list(getattr(pool, "_processes", {}).values()):
            p.terminate()
        raise
    finally:
        pool.shutdown(wait=True, cancel_futures=True)
        manager.shutdown()
    return outcomes


def _drain(q, bar) -> None:
    while True:
        try:
            bar.advance(*q.get_nowait())
        except queue.Empty:
            return
        except (EOFError, BrokenPipeError, ConnectionError):
            return


def _run_ray(todo, root, workers, address, bar, record, team):
    try:
        import ray
    except ImportError:
        raise SystemExit("--backend ray needs the ray extra: pip install 'hfo_sim[ray]'") from None
    if not ray.is_initialized():
        if address:
            ray.init(address=address, ignore_reinit_error=True, log_to_driver=False)
        else:
            ray.init(num_cpus=workers, ignore_reinit_error=True, log_to_driver=False)
    remote = ray.remote(num_cpus=1)(execute_task)
    refs = {remote.remote(t, str(root), None, record, team.get(t)): t for t in todo}
    outcomes = []
    pending = list(refs)
    while pending:
        done, pending = ray.wait(pending, num_returns=1, timeout=1.0)
        for ref in done:
            task = refs[ref]
            try:
                out = ray.get(ref)
            except Exception as exc:
                out = Outcome(task, False, f"{task.name}: FAILED: {type(exc).__name__}: {exc}", str(exc))
            if out.ok:
                bar.advance(task.name, task.config.episodes, {})
            outcomes.append(out)
            bar.line(out.summary)
    return outcomes


def default_workers() -> int:
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
