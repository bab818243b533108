"""Sweeps under faults: Ctrl-C, a SIGKILLed parent, a full disk, a team that cannot be saved, worker counts."""

from __future__ import annotations

import errno
import os
import signal
import sys
from pathlib import Path

import pytest

from hfo_sim import train
from hfo_sim.experiment import results
from tests.process_helpers import alive, children, ctrl_c, kill_all, output, start, wait_until

#: Spread runs long enough to be interrupted mid-way on any machine (a marker says when they run).
LONG_SPREAD = ["hfo_sim.train", "--domain", "spread", "--episodes", "500000", "--eval-every", "1000",
               "--eval-episodes", "4", "--quiet", "--no-report"]
TINY_SPREAD = ["--domain", "spread", "--episodes", "40", "--eval-every", "20", "--eval-episodes", "5", "--quiet",
               "--no-report"]


def _recordings(folder: Path) -> list[Path]:
    return list(folder.rglob("*.rrd"))


def _sweep_with_two_busy_workers(tmp_path: Path, runs: int):
    """A long sweep on 2 workers in ``tmp_path``/sweep, returned once both workers are inside a run
    (each has opened its run's recording): (process, log, worker pids)."""
    log = tmp_path / "train"
    proc = start([*LONG_SPREAD, "--runs", str(runs), "--workers", "2", "--record", "goals", "--out", "sweep"],
                 tmp_path, log)
    try:
        wait_until(lambda: len(_recordings(tmp_path)) >= 2, "both workers to start a run", proc=proc)
    except BaseException:
        kill_all([proc.pid, *children(proc.pid)])
        raise
    return proc, log, children(proc.pid)


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="watches the workers through /proc")
def test_ctrl_c_with_two_workers_is_one_line_exit_130_and_no_failed_entries(tmp_path):
    proc, log, workers = _sweep_with_two_busy_workers(tmp_path, runs=4)
    try:
        ctrl_c(proc)
        assert proc.wait(timeout=60) == 130
        out, err = output(log)
        assert err.strip().splitlines() == [
            "hfo_sim.train: interrupted; finished runs are kept, continue with --resume sweep"], err
        assert not list((tmp_path / "sweep").glob("failed/**/*.txt"))     # interrupted runs did not fail
        assert not results.finished_runs(tmp_path / "sweep")
        wait_until(lambda: not any(alive(w) for w in workers), "the workers to stop", timeout=30)
    finally:
        kill_all([proc.pid, *workers])


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="watches the workers through /proc")
def test_workers_stop_when_the_parent_is_sigkilled(tmp_path):
    proc, _, workers = _sweep_with_two_busy_workers(tmp_path, runs=2)
    try:
        assert len(workers) >= 2
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(timeout=30)
        # no orphan goes on training (and writing) behind a resume's back
        wait_until(lambda: not any(alive(w) for w in workers), "the orphaned workers to stop", timeout=30)
        assert not results.finished_runs(tmp_path / "sweep")
    finally:
        kill_all([proc.pid, *workers])


def test_ctrl_c_in_the_keeper_harness_is_one_line_exit_130(tmp_path):
    log = tmp_path / "evaluate"
    proc = start(["scripted_keeper.evaluate", "--episodes", "1000000", "--record", "goals"], tmp_path, log)
    try:
        wait_until(lambda: _recordings(tmp_path), "the harness to start its trials", proc=proc)
        ctrl_c(proc)
        assert proc.wait(timeout=60) == 130, output(log)
        assert output(log)[1].strip().splitlines() == ["scripted_keeper.evaluate: interrupted"]
    finally:
        kill_all([proc.pid])


def test_ctrl_c_in_the_benchmark_is_one_line_exit_130(tmp_path):
    log = tmp_path / "bench"
    proc = start(["hfo_sim.bench", "--only", "features", "--only", "report"], tmp_path, log)
    try:
        wait_until(lambda: "features" in output(log)[0], "the first section to finish", proc=proc)
        ctrl_c(proc)
        rc = proc.wait(timeout=60)
        assert rc == 130, (rc, output(log))
        assert output(log)[1].strip().splitlines() == ["hfo_sim.bench: interrupted"]
    finally:
        kill_all([proc.pid])


def test_workers_are_capped_at_the_runs_to_do(tmp_path, monkeypatch, capsys):
    import concurrent.futures

    started = []
    real = concurrent.futures.ProcessPoolExecutor

    def spy(*args, max_workers=None, **kwargs):
        started.append(max_workers)
        return real(*args, max_workers=max_workers, **kwargs)

    monkeypatch.setattr(concurrent.futures, "ProcessPoolExecutor", spy)
    out = tmp_path / "s"
    assert train.main([*TINY_SPREAD, "--runs", "2", "--workers", "4", "--out", str(out)]) == 0
    assert started == [2]
    assert "x 2 runs on spread, 40 episodes each, 2 workers;" in capsys.readouterr().out
    results.run_path(out, "psaf_binf", 1).unlink()                   # one run left to do
    assert train.main(["--resume", str(out), "--workers", "4", "--quiet", "--no-report"]) == 0
    assert started == [2]                                            # one run: no pool at all
    assert "(1 still to do) on spread, 40 episodes each, 1 worker;" in capsys.readouterr().out


def test_a_bad_save_agents_path_is_refused_before_anything_is_created(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    out = tmp_path / "s"
    assert train.main([*TINY_SPREAD, "--out", str(out), "--save-agents", str(blocker / "team.npz")]) == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert line.startswith("hfo_sim.train: error: --save-agents") and "is not a folder" in line
    assert not out.exists()
    assert train.main([*TINY_SPREAD, "--out", str(out), "--save-agents", str(tmp_path)]) == 2
    assert "is a folder" in capsys.readouterr().err and not out.exists()


def test_a_team_that_cannot_be_saved_keeps_the_finished_run(tmp_path, monkeypatch, capsys):
    from hfo_sim.experiment import team

    def full_disk(path, agents, meta):
        raise OSError(errno.ENOSPC, "No space left on device", str(path))

    monkeypatch.setattr(team, "save_team", full_disk)
    out = tmp_path / "s"
    assert train.main([*TINY_SPREAD, "--workers", "1", "--out", str(out), "--save-agents",
                       str(tmp_path / "team.npz")]) == 1
    assert len(results.finished_runs(out)) == 1                    # the run file was written first
    text = capsys.readouterr().out
    assert "but the team could not be saved to" in text and "No space left on device" in text


def _fill_the_disk(monkeypatch) -> None:
    """Every write under runs/ or failed/ fails as on a full disk (the manifest still goes through)."""
    real = results.atomic_write_bytes

    def write(path, data):
        if {"runs", "failed"} & set(Path(path).parts):
            raise OSError(errno.ENOSPC, "No space left on device")
        return real(path, data)

    monkeypatch.setattr(results, "atomic_write_bytes", write)


def test_a_full_disk_is_reported_the_same_with_one_and_two_workers(tmp_path, monkeypatch, capsys):
    _fill_the_disk(monkeypatch)
    reports = {}
    for workers in ("1", "2"):
        out = tmp_path / f"w{workers}"
        code = train.main([*TINY_SPREAD, "--runs", "2", "--workers", workers, "--out", str(out)])
        captured = capsys.readouterr()
        assert "Traceback" not in captured.err
        lines = sorted(ln.replace(str(out.resolve()), "ROOT") for ln in captured.out.splitlines()
                       if ln.startswith("psaf_binf/"))
        reports[workers] = (code, lines, captured.out.splitlines()[-1])
        assert not results.finished_runs(out)
    assert reports["1"] == reports["2"]
    code, lines, last = reports["1"]
    assert code == 1 and len(lines) == 2 and last == "hfo_sim.train: 0/2 runs finished, 2 failed"
    assert all("FAILED: OSError: [Errno 28] No space left on device (its traceback could not be written to "
               "ROOT/failed/psaf_binf/run_000" in ln for ln in lines)
