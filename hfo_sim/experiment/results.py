"""Result files of a sweep: one ``.npz`` per finished (configuration, run), a manifest, tidy CSVs.

Layout of a sweep folder::

    manifest.json                       full configuration list, seeds, package versions, command
    runs/<config_id>/run_<r:04d>.npz    one per finished run, written atomically
    failed/<config_id>/run_<r:04d>.txt  the error of a failed run (removed when it later succeeds)
    curves.csv, budget.csv, events.csv  tidy tables rebuilt from the run files (pandas reads them)

A run file (``numpy.savez_compressed``, read with ``allow_pickle=False``) holds:

- ``meta``: a JSON string: ``config`` (RunConfig.to_dict()), ``config_id``, ``run``, ``seed``,
  ``n_agents``, ``metrics`` (names), ``elapsed_s``, ``format`` (= FORMAT).
- ``eval_episode`` (P,): training episodes finished at each evaluation point.
- ``metric_<name>`` (P,): the evaluation curve of each metric (HFO: ``gp`` in % and ``tg`` in cycles,
  NaN where no goal; Predator-Prey: ``tg`` steps; Spread: ``ars``).
- ``spent_ask``, ``spent_give`` (P, n_agents): budget spent by each agent at each evaluation point.
- ``train_cycles`` (E,), ``train_status`` (E,): length and end status of every training episode.
- ``event_<column>``: the sharing events (see ``advising`` EventLog columns).

Nothing is ever half-written: files go to a temporary name in the same folder and are renamed.
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

import numpy as np

FORMAT = "hfo_sim.run/1"


def run_path(root: Path, config_id: str, run: int) -> Path:
    return Path(root) / "runs" / config_id / f"run_{run:04d}.npz"


def failure_path(root: Path, config_id: str, run: int) -> Path:
    return Path(root) / "failed" / config_id / f"run_{run:04d}.txt"


def current_umask() -> int:
    """The process's file-mode creation mask (read without changing it, where the OS allows)."""
    try:
        with open("/proc/self/status") as f:          # Linux: no window in which the mask is changed
            for line in f:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except OSError:
        pass
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def atomic_write_bytes(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file and a rename (never half-written).

    The file gets the mode an ordinary ``open(path, "w")`` would give (0666 less the umask),
    not the 0600 of a private temporary file.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        os.fchmod(fd, 0o666 & ~current_umask())
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def atomic_write_text(path: Path, text: str) -> None:
    atomic_write_bytes(path, text.encode())


def write_csv(path: Path, header: list[str], rows) -> Path:
    """Write a CSV atomically: the header always (also without rows), LF line endings, UTF-8."""
    import csv
    import io

    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    w.writerows(rows)
    atomic_write_text(path, buf.getvalue())
    return Path(path)


def write_run(path: Path, meta: dict, arrays: dict[str, np.ndarray]) -> None:
    """Write one run file atomically. ``arrays`` must not contain object arrays."""
    import io

    buf = io.BytesIO()
    payload = {"meta": np.array(json.dumps(dict(meta, format=FORMAT), sort_keys=True))}
    for name, value in arrays.items():
        arr = np.asarray(value)
        if arr.dtype == object:
            raise TypeError(f"run file array {name!r} has dtype object; only numeric and string arrays are stored")
        payload[name] = arr
    np.savez_compressed(buf, **payload)
    atomic_write_bytes(path, buf.getvalue())


def read_run(path: Path) -> tuple[dict, dict[str, np.ndarray]]:
    """Read a run file; raise ValueError naming the file if it is not a complete run file of this format."""
    from learners.npz import read_npz

    path = Path(path)
    arrays = read_npz(path, "run file")
    if "meta" not in arrays:
        raise ValueError(f"{path}: not a run file (no 'meta' entry)")
    meta = json.loads(str(arrays.pop("meta")))
    if meta.get("format") != FORMAT:
        raise ValueError(f"{path}: run file format {meta.get('format')!r}, expected {FORMAT!r}")
    return meta, arrays


def finished_runs(root: Path) -> list[Path]:
    """All run files of a sweep folder, in a stable order."""
    return sorted((Path(root) / "runs").glob("*/run_*.npz"))


def remove_stale_temporaries(root: Path) -> int:
    """Delete temporary files an interrupted sweep left behind; return how many."""
    n = 0
    for tmp in Path(root).rglob(".*.tmp"):
        tmp.unlink()
        n += 1
    return n


def write_manifest(root: Path, manifest: dict) -> None:
    atomic_write_text(Path(root) / "manifest.json", json.dumps(manifest, indent=2, sort_keys=True) + "\n")


def read_manifest(root: Path) -> dict:
    p = Path(root) / "manifest.json"
    if not p.is_file():
        raise ValueError(f"{root}: no manifest.json; not a results folder of hfo_sim.train")
    try:
        manifest = json.loads(p.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ValueError(f"{p}: not a readable manifest ({type(exc).__name__}: {exc})") from None
    if not isinstance(manifest, dict):
        raise ValueError(f"{p}: not a manifest of hfo_sim.train (a JSON {type(manifest).__name__}, "
                         "expected an object)")
    return manifest


def load_all(root: Path) -> list[tuple[dict, dict[str, np.ndarray]]]:
    """Every finished run of a sweep folder as (meta, arrays)."""
    return [read_run(p) for p in finished_runs(root)]


def write_tidy_csvs(root: Path, dest: Path | None = None) -> dict[str, Path]:
    """Rebuild ``curves.csv``, ``budget.csv`` and ``events.csv`` from the run files (long format),
    into ``dest`` (default: the results folder ``root`` itself).

    curves.csv: config_id, method, budget, run, eval_point, episode, metric, value
    budget.csv: config_id, method, budget, run, eval_point, episode, agent, spent_ask, spent_give
    events.csv: config_id, method, budget, run, and the event columns
    """
    root = Path(root)
    runs = load_all(root)
    dest = root if dest is None else Path(dest)
    out = {name: dest / f"{name}.csv" for name in ("curves", "budget", "events")}
    tables: dict[str, list[list]] = {"curves": [], "budget": [], "events": []}
    event_cols: list[str] = []
    for meta, a in runs:
        cfg = meta["config"]
        head = [meta["config_id"], cfg["method"], cfg["budget"], meta["run"]]
        episodes = a["eval_episode"]
        eps = episodes.tolist()
        for m in meta["metrics"]:
            tables["curves"].extend(head + [p, ep, m, v] for p, (ep, v) in enumerate(zip(eps, a[f"metric_{m}"].tolist())))
        asks, gives = a["spent_ask"].tolist(), a["spent_give"].tolist()
        for p, ep in enumerate(eps):
            tables["budget"].extend(head + [p, ep, i, asks[p][i], gives[p][i]] for i in range(len(asks[p])))
        cols = sorted(k[len("event_"):] for k in a if k.startswith("event_"))
        if cols and not event_cols:
            event_cols = cols
        if cols:
            columns = [a[f"event_{c}"].tolist() for c in event_cols]
            tables["events"].extend(head + list(row) for row in zip(*columns))
    headers = {
        "curves": ["config_id", "method", "budget", "run", "eval_point", "episode", "metric", "value"],
        "budget": ["config_id", "method", "budget", "run", "eval_point", "episode", "agent", "spent_ask", "spent_give"],
        "events": ["config_id", "method", "budget", "run"] + event_cols,
    }
    for name, path in out.items():
        write_csv(path, headers[name], tables[name])
    return out
