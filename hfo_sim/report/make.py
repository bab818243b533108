"""``make_report``: every table and figure of a results folder (see :mod:`hfo_sim.report`)."""

from __future__ import annotations

import math
import os
import warnings
from dataclasses import fields
from pathlib import Path

from hfo_sim.experiment import results
from hfo_sim.experiment.config import budget_str

from .figures import plot_budget, plot_curves, plot_visits
from .markdown import _markdown, _write_csv
from .runs import ConfigRuns, group_runs
from .statistics import PairTest, pairwise_tests, summarise

#: When no ``--zoom-from`` is given the zoomed plots start at this fraction of the evaluation points.
DEFAULT_ZOOM_FRACTION = 0.75


def _zoom_start(group: list[ConfigRuns], zoom_from: float | None) -> float:
    episodes = group[0].eval_episode
    if zoom_from is not None:
        return float(zoom_from)
    return float(episodes[int(DEFAULT_ZOOM_FRACTION * (len(episodes) - 1))])


def make_report(root, out=None, zoom_from: float | None = None) -> Path:
    """Write the report of the results folder ``root`` into ``out`` (default ``root/report``); return ``out``.

    ``zoom_from``: first training episode of the zoomed learning-curve plots (default: the evaluation
    point at 75% of the curve). Raises ValueError naming the problem for a missing folder, a folder
    without manifest, no finished runs or an inconsistent run file."""
    if not isinstance(root, (str, os.PathLike)):
        raise TypeError(f"root must be a path (str or os.PathLike), not {type(root).__name__}")
    if out is not None and not isinstance(out, (str, os.PathLike)):
        raise TypeError(f"out must be a path (str or os.PathLike) or None, not {type(out).__name__}")
    if zoom_from is not None:
        if isinstance(zoom_from, bool) or not isinstance(zoom_from, (int, float)) or not math.isfinite(zoom_from) \
                or zoom_from < 0:
            raise ValueError(f"zoom_from {zoom_from!r} is not allowed; use a training episode >= 0")
    root = Path(root)
    if not root.is_dir():
        raise ValueError(f"{root}: no such folder")
    manifest = results.read_manifest(root)
    loaded = results.load_all(root)
    if not loaded:
        raise ValueError(f"{root}: no finished runs (no runs/<config_id>/run_*.npz)")
    configs = group_runs(loaded)
    if zoom_from is not None:
        for domain in dict.fromkeys(c.domain for c in configs):
            last = max(int(c.eval_episode[-1]) for c in configs if c.domain == domain)
            if zoom_from >= last:
                raise ValueError(f"zoom_from {zoom_from:g} is not allowed; the last evaluation episode of "
                                 f"{domain} is {last}, so use a training episode below it")
    out_given = out
    out = Path(out) if out is not None else root / "report"
    out.mkdir(parents=True, exist_ok=True)

    rows = [summarise(c) for c in configs]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        tests = pairwise_tests(configs)

    figures: dict[str, list[tuple[str, Path]]] = {}
    cells: dict[tuple[str, float], list[ConfigRuns]] = {}
    for c in configs:
        cells.setdefault((c.domain, c.budget), []).append(c)
    for (domain, budget), group in cells.items():
        figs = figures.setdefault(domain, [])
        stem = f"{domain}_b{budget_str(budget)}"
        primary = group[0].primary
        metrics = list(dict.fromkeys(m for c in group for m in c.metrics))
        for m in [primary] + [m for m in metrics if m != primary]:
            members = [c for c in group if m in c.metrics]
            figs.append((f"{m.upper()} learning curves, budget {budget_str(budget)}",
                         plot_curves(members, m, out / f"{stem}_{m}.png")))
            if m == primary:
                start = _zoom_start(members, zoom_from)
                figs.append((f"{m.upper()} learning curves from episode {start:g}, budget {budget_str(budget)}",
                             plot_curves(members, m, out / f"{stem}_{m}_zoom.png", zoom_from=start)))
        figs.append((f"budget spent over time, budget {budget_str(budget)}",
                     plot_budget(group, out / f"{stem}_budget.png")))
    for c in configs:
        if len(c.pooled_events("partaker_n_visit")) > 0:
            figures.setdefault(c.domain, []).append(
                (f"sharing events by visit counts, {c.config_id}",
                 plot_visits(c, out / f"{c.domain}_{c.config_id}_visits.png")))

    _write_csv(out / "summary.csv", rows)
    _write_csv(out / "pairwise_tests.csv", [vars(t) for t in tests], [f.name for f in fields(PairTest)])
    results.atomic_write_text(out / "summary.md", _markdown(root, manifest, configs, rows, tests, figures, out))
    results.write_tidy_csvs(root, dest=root if out_given is None else out)
    return out
