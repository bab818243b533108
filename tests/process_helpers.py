"""Child processes for the interrupt and crash tests: started as a terminal would, watched through /proc.

A background job of a non-interactive shell ignores SIGINT, and children inherit that, so
:func:`start` resets SIGINT to the default in the child and puts it in a process group of
its own: :func:`ctrl_c` then signals the whole group, as a terminal's Ctrl-C does. The
tests wait for markers (files, output), never for a fixed time.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _as_terminal_job() -> None:
    os.setsid()
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def start(args: list[str], cwd: Path, log: Path) -> subprocess.Popen:
    """``python -m <args>`` in ``cwd`` with stdout and stderr to files ``log``.out / ``log``.err."""
    env = dict(os.environ, PYTHONUNBUFFERED="1", PYTHONPATH=str(ROOT))
    out = open(f"{log}.out", "w")
    err = open(f"{log}.err", "w")
    return subprocess.Popen([sys.executable, "-m", *args], cwd=cwd, stdout=out, stderr=err, env=env,
                            preexec_fn=_as_terminal_job)


def output(log: Path) -> tuple[str, str]:
    """(stdout, stderr) written so far by the process started with ``log``."""
    return Path(f"{log}.out").read_text(), Path(f"{log}.err").read_text()


def wait_until(predicate, what: str, timeout: float = 120.0, proc: subprocess.Popen | None = None) -> None:
    """Poll ``predicate`` until true; fail naming ``what`` after ``timeout`` s or if ``proc`` ended first."""
    deadline = time.monotonic() + timeout
    while not predicate():
        if proc is not None and proc.poll() is not None:
            pytest.fail(f"the process ended (exit {proc.returncode}) before {what}")
        if time.monotonic() > deadline:
            pytest.fail(f"timed out after {timeout:.0f} s waiting for {what}")
        time.sleep(0.05)


def ctrl_c(proc: subprocess.Popen) -> None:
    """SIGINT to the process group of ``proc``, as Ctrl-C in a terminal."""
    os.killpg(proc.pid, signal.SIGINT)


def children(pid: int) -> list[int]:
    """The direct children of process ``pid`` (Linux /proc), every thread's."""
    out = []
    for task in Path(f"/proc/{pid}/task").glob("*"):
        try:
            out += [int(c) for c in (task / "children").read_text().split()]
        except OSError:
            pass
    return out


def alive(pid: int) -> bool:
    """Whether process ``pid`` exists and is not a zombie."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return False
    return stat.rsplit(")", 1)[1].split()[0] != "Z"


def kill_all(pids) -> None:
    """SIGKILL the processes ``pids`` (started by the test) that are still alive."""
    for pid in pids:
        if alive(pid):
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
