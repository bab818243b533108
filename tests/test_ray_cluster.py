"""``--backend ray --address`` on a real two-node Ray cluster started on this machine with ``ray start``.

The head (``ray start --head``) and a second node (``ray start --address``) each offer one
CPU; the sweep joins them from a subprocess whose current directory differs from the
workers', with a relative ``--out``. Its results must equal the local backend's bit for
bit. Skipped when the ray extra is not installed. Each ``ray start --block`` runs in a
process group of its own, stopped with SIGINT at the end (no ``ray stop``, which would
stop every Ray process of the machine).
"""

from __future__ import annotations

import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

from tests.process_helpers import ROOT, alive, kill_all, wait_until
from tests.test_experiment import TINY, _assert_same_results, _train

pytest.importorskip("ray", reason="the ray extra is not installed (pip install '.[ray]')")

RAY = str(Path(sys.executable).with_name("ray"))


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _descendants(pid: int) -> list[int]:
    from tests.process_helpers import children

    out, todo = [], [pid]
    while todo:
        kids = children(todo.pop())
        out += kids
        todo += kids
    return out


class Node:
    """One ``ray start --block`` process (head or worker node), its log in a file."""

    def __init__(self, args: list[str], log: Path):
        env = dict(os.environ, RAY_USAGE_STATS_ENABLED="0", PYTHONPATH=str(ROOT))
        self.log = log
        self.proc = subprocess.Popen([RAY, "start", "--block", "--num-cpus=1", "--disable-usage-stats",
                                      "--node-ip-address=127.0.0.1", *args],
                                     stdout=open(log, "w"), stderr=subprocess.STDOUT, env=env,
                                     start_new_session=True, cwd=log.parent)
        self.pids: list[int] = []

    def wait_started(self) -> None:
        wait_until(lambda: "Ray runtime started" in self.log.read_text(), f"ray start ({self.log.name})",
                   timeout=180, proc=self.proc)
        self.pids = _descendants(self.proc.pid)

    def stop(self) -> None:
        pids = [self.proc.pid, *self.pids, *_descendants(self.proc.pid)]
        if self.proc.poll() is None:
            os.killpg(self.proc.pid, signal.SIGINT)          # as Ctrl-C: ray start --block stops its node
            try:
                self.proc.wait(timeout=60)
            except subprocess.TimeoutExpired:
                pass
        deadline = time.monotonic() + 30
        while any(alive(p) for p in pids) and time.monotonic() < deadline:
            time.sleep(0.1)
        kill_all(pids)


@pytest.fixture
def cluster(tmp_path):
    """The address of a two-node cluster (head + one worker node, one CPU each)."""
    port = _free_port()
    temp = tempfile.mkdtemp(prefix="ray", dir="/tmp")        # short: Ray's socket paths are length-limited
    head = Node(["--head", f"--port={port}", "--include-dashboard=false", f"--temp-dir={temp}"],
                tmp_path / "head.log")
    nodes = [head]
    try:
        head.wait_started()
        address = f"127.0.0.1:{port}"
        nodes.append(Node([f"--address={address}"], tmp_path / "worker.log"))
        nodes[1].wait_started()
        yield address
    finally:
        for node in reversed(nodes):
            node.stop()
        shutil.rmtree(temp, ignore_errors=True)


def test_a_two_node_ray_cluster_gives_the_local_results(tmp_path, cluster):
    count = subprocess.run([sys.executable, "-c", "import ray; ray.init(address=%r, log_to_driver=False); "
                            "print(sum(n['Alive'] for n in ray.nodes()))" % cluster],
                           capture_output=True, text=True, timeout=120)
    assert count.stdout.strip() == "2", count.stderr[-2000:]
    args = ["--domain", "spread", "--method", "psaf", "multi-iql", "--runs", "2", "--seed", "8", "--no-report",
            "--quiet", *TINY["spread"]]
    assert _train(*args, "--workers", "2", "--out", str(tmp_path / "local")) == 0
    driver = tmp_path / "driver"
    driver.mkdir()
    proc = subprocess.run([sys.executable, "-m", "hfo_sim.train", *args, "--backend", "ray", "--address", cluster,
                           "--out", "ray_out"], cwd=driver, capture_output=True, text=True, timeout=600,
                          env=dict(os.environ, PYTHONPATH=str(ROOT)))
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    assert "hfo_sim.train: 4/4 runs finished" in proc.stdout
    _assert_same_results(tmp_path / "local", driver / "ray_out")
