"""A sweep: every (configuration, run) of an experiment, spread over worker processes or Ray.

Each task is independent and deterministic: its seed is ``run_seed(root_seed,
config, run)``, so the results never depend on the number of workers or the
backend. A finished task writes its run file atomically (``results.write_run``);
a failed task writes its error to ``failed/`` and the others go on. ``resume``
skips tasks whose run file already exists and reads back.

Local workers (never more than the tasks to run) ignore Ctrl-C: the parent stops them
and raises KeyboardInterrupt, so an interrupted run is neither finished nor failed. A
worker also ends as soon as its parent dies, even by SIGKILL (:func:`stop_with_parent`),
so no orphan goes on training behind a later ``--resume``.
"""

from __future__ import annotations

import os
import queue
import signal
import sys
import threading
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


def unfinished(tasks: list[Task], root: Path) -> list[Task]:
    """The tasks of ``tasks`` whose run file in ``root`` is missing or belongs to another run (in order)."""
    return [t for t in tasks if not _finished(Path(root), t)]


def worker_count(requested: int, n_tasks: int) -> int:
    """Worker processes to start: ``requested``, but never more than the tasks to run (and at least 1)."""
    return max(1, min(int(requested), int(n_tasks)))


def execute_task(task: Task, root: str, progress_queue=None, record: str = "none",
                 team_path: str | None = None, write: bool = True, record_evals: int = 1) -> Outcome:
    """Run one task in this process and write its file. Never raises for a failing run.

    The run file is written first, then (``team_path``) the trained team
    (``hfo_sim.experiment.team``), so a team that cannot be saved never costs the run.
    ``write=False``: do not write the run file (used to rebuild a team of a finished run).
    ``record``/``record_evals``: rerun recording of the run (:func:`hfo_sim.experiment.recordings.sweep_recorder`).
    A failed run's traceback goes to ``failed/``; if even that cannot be written (a full
    disk), the outcome says so instead of raising, so every backend reports the same.
    Progress reports are best-effort: a broken progress channel never fails a run.
    """
    path = results.run_path(Path(root), task.config.config_id, task.run)
    fail = results.failure_path(Path(root), task.config.config_id, task.run)
    last = [0]

    def progress(episodes_done: int, values: dict) -> None:
        if progress_queue is not None:
            try:
                progress_queue.put((task.name, episodes_done - last[0], values))
            except (OSError, EOFError, ValueError):   # the parent went away or closed the channel
                pass
        last[0] = episodes_done

    recorder = None
    notes = []
    try:
        if record != "none":
            from .recordings import sweep_recorder

            recorder = sweep_recorder(Path(root), task, record, record_evals=record_evals)
            if recorder.replaced:
                notes.append(f"replaced the recording of an earlier, unfinished attempt: {recorder.path}")
        run = Run(task.config, task.run, task.seed, recorder=recorder)
        meta, arrays = run.execute(progress)
        if recorder is not None:
            recorder.close()          # the recording is complete before the run counts as finished
        if write:
            results.write_run(path, meta, arrays)
        _remove(fail)
        final = {k[len("metric_"):]: float(v[-1]) for k, v in arrays.items() if k.startswith("metric_") and len(v)}
        shared = int(arrays["spent_give"][-1].sum()) if len(arrays["spent_give"]) else 0
        text = ", ".join(f"{k} {v:.3g}" for k, v in final.items())
        summary = f"{task.name}: {text}, shared {shared}, {meta['elapsed_s']:.1f} s"
    except KeyboardInterrupt:
        raise
    except Exception as exc:
        err = "".join(traceback.format_exception(exc))
        return Outcome(task, False, f"{task.name}: FAILED: {type(exc).__name__}: {exc}" + _record_failure(fail, err),
                       err)
    finally:
        if recorder is not None:
            recorder.close()
    if team_path is not None:
        try:
            from .team import save_team

            save_team(team_path, run.agents, meta)
        except Exception as exc:
            return Outcome(task, False, f"{summary}; but the team could not be saved to {team_path}: "
                                        f"{type(exc).__name__}: {exc}", "".join(traceback.format_exception(exc)))
        notes.append(f"team saved to {team_path}")
    return Outcome(task, True, "; ".join([summary, *notes]))


def _record_failure(fail: Path, text: str) -> str:
    """Write a failed run's traceback to ``fail``; returns "" or a note saying why it could not be written."""
    try:
        results.atomic_write_text(fail, text)
    except OSError as exc:
        return f" (its traceback could not be written to {fail}: {exc.strerror or exc})"
    return ""


def _remove(path: Path) -> None:
    """Delete a stale failure record; one that cannot be deleted is left (it is only a record)."""
    try:
        path.unlink(missing_ok=True)
    except OSError:
        pass


# -- worker processes ---------------------------------------------------------------------------
#: Linux prctl option: the signal this process gets when its parent thread dies.
PR_SET_PDEATHSIG = 1
#: Seconds between two checks of the worker's watchdog that its parent is still alive.
WATCHDOG_PERIOD = 0.5
_progress_queue = None      # a worker's channel to the parent's progress bar (set by _init_worker)


def stop_with_parent(parent_pid: int, period: float = WATCHDOG_PERIOD) -> None:
    """End this (worker) process as soon as the process ``parent_pid`` is gone, even if it was SIGKILLed.

    Two guards: on Linux ``prctl(PR_SET_PDEATHSIG, SIGKILL)`` (the kernel kills this process
    when its parent dies); everywhere a daemon thread that checks every ``period`` seconds
    that the parent is still ``parent_pid`` (an orphan is re-parented) and exits otherwise.
    A run killed this way leaves no run file, only temporaries that ``--resume`` removes.
    """
    if sys.platform.startswith("linux"):
        try:
            import ctypes

            ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
        except (OSError, AttributeError):
            pass
    if os.getppid() != parent_pid:          # the parent died before the guard was set
        os._exit(1)
    threading.Thread(target=_watch_parent, args=(parent_pid, period), name="parent-watchdog", daemon=True).start()


def _watch_parent(parent_pid: int, period: float) -> None:
    while os.getppid() == parent_pid:
        time.sleep(period)
    os._exit(1)


def _init_worker(progress_queue, parent_pid: int) -> None:
    """Set up a worker process: Ctrl-C is the parent's to handle, the worker dies with its parent."""
    global _progress_queue
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    stop_with_parent(parent_pid)
    _progress_queue = progress_queue


def _execute_in_worker(task, root, record, team_path, record_evals):
    return execute_task(task, root, _progress_queue, record, team_path, record_evals=record_evals)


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
              save_agents: Path | None = None, record_evals: int = 1) -> list[Outcome]:
    """Run the tasks not yet finished; return the outcomes of those run now (finished ones are skipped).

    ``workers`` is capped at the number of tasks to run. ``save_agents``: save the trained
    team of the first task there (rebuilt by re-running that task, deterministically, when
    it had already finished). Ctrl-C stops every worker and raises KeyboardInterrupt; the
    interrupted runs leave nothing behind but temporaries (removed at the next start).
    """
    root = Path(root).resolve()          # workers (Ray nodes too) may not share the current directory
    results.remove_stale_temporaries(root)
    todo = unfinished(tasks, root)
    workers = worker_count(workers, len(todo))
    team = {tasks[0]: str(Path(save_agents).resolve())} if save_agents is not None and tasks else {}
    total = sum(t.config.episodes for t in todo)
    bar = Progress(total, metric, quiet)
    outcomes: list[Outcome] = []
    options = dict(record=record, team=team, record_evals=record_evals)
    try:
        if backend == "ray":
            outcomes = _run_ray(todo, root, workers, address, bar, **options)
        elif workers <= 1:
            q = _LocalQueue(bar)
            for t in todo:
                out = execute_task(t, str(root), q, record, team.get(t), record_evals=record_evals)
                outcomes.append(out)
                bar.line(out.summary)
        else:
            outcomes = _run_pool(todo, root, workers, bar, **options)
        if team and tasks[0] not in todo:
            out = execute_task(tasks[0], str(root), None, "none", team[tasks[0]], write=False)
            if not out.ok:
                outcomes.append(out)
            bar.line(out.summary)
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


def _mp_context():
    import multiprocessing as mp

    return mp.get_context("spawn" if sys.platform == "darwin" else "fork")


def _run_pool(todo, root, workers, bar, record, team, record_evals):
    """The tasks on ``workers`` local processes (each stops with this one, see :func:`stop_with_parent`)."""
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
    from concurrent.futures.process import BrokenProcessPool

    ctx = _mp_context()
    progress = ctx.Queue()
    outcomes = []
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=ctx, initializer=_init_worker,
                               initargs=(progress, os.getpid()))
    try:
        futures = {pool.submit(_execute_in_worker, t, str(root), record, team.get(t), record_evals): t
                   for t in todo}
        pending = set(futures)
        while pending:
            done, pending = wait(pending, timeout=0.2, return_when=FIRST_COMPLETED)
            _drain(progress, bar)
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
        _drain(progress, bar)
    except BaseException:          # Ctrl-C (or a bug here): no worker may outlive the sweep
        _stop_workers(pool)
        raise
    finally:
        pool.shutdown(wait=True, cancel_futures=True)
        progress.close()
    return outcomes


def _stop_workers(pool) -> None:
    """Terminate every worker of ``pool`` now and wait for them; a second Ctrl-C meanwhile is ignored."""
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        # the executor offers no public way to stop running tasks (3.14 adds terminate_workers); its
        # process table must be read before shutdown(), which clears it
        processes = list((getattr(pool, "_processes", None) or {}).values())
        pool.shutdown(wait=False, cancel_futures=True)
        for p in processes:
            p.terminate()
        for p in processes:
            p.join(timeout=10)
    finally:
        signal.signal(signal.SIGINT, previous)


def _drain(q, bar) -> None:
    while True:
        try:
            bar.advance(*q.get_nowait())
        except queue.Empty:
            return
        except (EOFError, OSError, ValueError):
            return


def _run_ray(todo, root, workers, address, bar, record, team, record_evals):
    """The tasks as Ray tasks: on the cluster at ``address``, else on a local one of ``workers`` CPUs.

    A cluster started here is shut down at the end; Ctrl-C cancels the tasks still running.
    """
    import ray

    started = not ray.is_initialized()
    if started:
        if address:
            ray.init(address=address, log_to_driver=False)
        else:
            ray.init(num_cpus=workers, log_to_driver=False)
    remote = ray.remote(num_cpus=1)(execute_task)
    refs = {remote.remote(t, str(root), None, record, team.get(t), True, record_evals): t for t in todo}
    outcomes = []
    pending = list(refs)
    try:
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
    except BaseException:
        for ref in pending:
            ray.cancel(ref, force=True)
        raise
    finally:
        if started:
            ray.shutdown()
    return outcomes


def ray_installed() -> bool:
    """Whether the ray extra is importable (without importing it)."""
    import importlib.util

    try:
        return importlib.util.find_spec("ray") is not None
    except (ImportError, ValueError):       # a module masked in sys.modules
        return False


def default_workers() -> int:
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
