"""The report of a sweep: ``python -m hfo_sim.report RESULTS_DIR [--out DIR] [--zoom-from EPISODE]``.

Reads only the run files of a results folder (through
:func:`hfo_sim.experiment.results.load_all`) and never re-runs anything. It writes,
into ``RESULTS_DIR/report`` unless ``--out`` says otherwise:

- ``summary.md``: per domain a table of every configuration (``config_id`` =
  method and budget), the pairwise test table and links to the figures;
- ``summary.csv``: one row per configuration with every number of the table at
  full precision; ``pairwise_tests.csv``: one row per test;
- PNG figures (matplotlib's Agg renderer, no display): per domain and budget the
  learning curves of every metric (the primary metric also zoomed on the final
  part), the budget spent over time, and per configuration the distribution of
  its sharing events over the visit counts of partaker and sharer (the PSAF
  paper's visit-count figures);

and rebuilds the sweep's tidy CSVs (``results.write_tidy_csvs``) in ``RESULTS_DIR``, or in
``--out`` when it is given: then nothing is written into ``RESULTS_DIR`` (an archived,
read-only results folder can be reported). Every CSV has its header, also without rows,
and LF line endings.

Definitions (units are those of the metric: HFO GP in %, HFO TG in cycles,
Predator-Prey TG in steps, Spread ARS unitless; episodes are training episodes):

- Mean curve: at every evaluation point the mean over runs, ignoring NaN (HFO TG
  is NaN at a point where no evaluation episode scored). Band (labelled "95% t" in the
  figures, clipped to the values the metric can take: GP [0, 100], TG [0, the episode
  limit], ARS [-1, 1]; budget spent [0, budget]): the 95% Student-t
  confidence interval of that mean, half-width ``t_{0.975, n-1} * s / sqrt(n)``
  with ``s`` the sample standard deviation (n-1 degrees of freedom) and ``n`` the
  runs with a value there; fewer than 2 runs give no band. (The reference HFO
  code draws 90% bands; this report uses 95% for every interval.)
- AUC of a run: the trapezoid rule over its evaluation points at unit spacing,
  ``np.trapezoid(curve, dx=1)`` (the PSAF paper's area under the curve). A curve
  that holds NaN has no AUC; for the metrics that are NaN by definition where no
  episode succeeded (HFO TG) the per-run statistic is instead the mean over the
  evaluation points that have a value (``pointmean``), see :data:`POINTMEAN_METRICS`.
  Runs whose statistic is NaN are left out of its mean, interval and tests.
- Final value: the mean over runs of the last evaluation point, with its 95% interval.
- Budget spent: ``spent_give`` at the last evaluation point, summed over the agents
  of a run (the team) and per agent, averaged over runs.
- Sharing events: rows of a run's event log (0 for Multi-IQL), averaged over runs.
- Pairwise tests: at each budget, for each pair of methods and each metric, Welch's
  t-test (``scipy.stats.ttest_ind(equal_var=False)``) on the runs' per-run statistic
  at alpha = 0.05, as the PSAF paper's "significant" (a t-test on the areas). Fewer
  than 2 runs on a side, or no variance on both, gives "n/a". "better" names the
  method with the better mean (``HIGHER_IS_BETTER`` of the metric) only when the
  difference is significant; it is empty otherwise.
"""

from __future__ import annotations

import argparse
import math
import os
import warnings
from dataclasses import dataclass, field, fields
from pathlib import Path

import numpy as np
from scipy import stats

from hfo_sim.cli import Parser, UsageError, exit_process, plural, run_main
from hfo_sim.experiment import results
from hfo_sim.experiment.config import HIGHER_IS_BETTER, METHODS, PROTOCOLS, metric_range, parse_budget

CI_LEVEL = 0.95
ALPHA = 0.05
#: (domain, metric) pairs whose curves are NaN where no episode succeeded; their per-run
#: statistic is the mean over evaluation points ignoring NaN instead of the AUC.
POINTMEAN_METRICS = frozenset({("hfo", "tg")})
#: When no ``--zoom-from`` is given the zoomed plots start at this fraction of the evaluation points.
DEFAULT_ZOOM_FRACTION = 0.75
VISIT_COLUMNS = ("partaker_n_visit", "sharer_n_visit", "partaker_m_visit", "sharer_m_visit")
#: The unit of each metric; an AUC (unit spacing per evaluation point) is in this unit x evaluation points.
METRIC_UNITS = {("hfo", "gp"): "%", ("hfo", "tg"): "cycles", ("predator-prey", "tg"): "steps",
                ("spread", "ars"): "reward"}
#: How the figures name the shaded band around a mean curve.
BAND_LABEL = "band: 95% t interval of the mean"
METRIC_LABELS = {
    ("hfo", "gp"): "GP: goal percentage (%)",
    ("hfo", "tg"): "TG: cycles to goal",
    ("predator-prey", "tg"): "TG: steps to capture",
    ("spread", "ars"): "ARS: average discounted reward per step",
}


# --------------------------------------------------------------------------- data

@dataclass
class ConfigRuns:
    """All finished runs of one configuration, stacked.

    curves[m]: (R, P) float64; spent_give, spent_ask: (R, P, n_agents) float64;
    events[r]: the event columns of run r (names without the ``event_`` prefix).
    """

    domain: str
    config_id: str
    method: str
    budget: float
    metrics: tuple[str, ...]
    eval_episode: np.ndarray
    domain_options: tuple = ()
    runs: list[int] = field(default_factory=list)
    curves: dict[str, np.ndarray] = field(default_factory=dict)
    spent_give: np.ndarray | None = None
    spent_ask: np.ndarray | None = None
    events: list[dict[str, np.ndarray]] = field(default_factory=list)

    @property
    def n_runs(self) -> int:
        return len(self.runs)

    @property
    def n_agents(self) -> int:
        return int(self.spent_give.shape[2])

    @property
    def primary(self) -> str:
        return primary_metric(self.domain, self.metrics)

    def event_counts(self) -> np.ndarray:
        """Number of sharing events of every run, (R,)."""
        return np.array([_n_events(ev) for ev in self.events], dtype=np.float64)

    def pooled_events(self, column: str) -> np.ndarray:
        parts = [ev[column] for ev in self.events if column in ev and len(ev[column])]
        return np.concatenate(parts) if parts else np.zeros(0)


def _n_events(ev: dict[str, np.ndarray]) -> int:
    return len(next(iter(ev.values()))) if ev else 0


def primary_metric(domain: str, metrics) -> str:
    """The protocol's metric of ``domain`` if the runs hold it, else their first metric."""
    proto = PROTOCOLS.get(domain, {}).get("metric")
    return proto if proto in metrics else metrics[0]


def statistic_kind(domain: str, metric: str) -> str:
    """``"auc"`` or ``"pointmean"``: the per-run statistic of a metric (see module docstring)."""
    return "pointmean" if (domain, metric) in POINTMEAN_METRICS else "auc"


def _method_rank(method: str) -> tuple:
    return (METHODS.index(method), method) if method in METHODS else (len(METHODS), method)


def _budget_rank(budget: float) -> float:
    return -budget  # inf first, then decreasing, as the paper's cases 1, 2, 3


def budget_label(budget: float) -> str:
    return "inf" if budget == math.inf else str(int(budget))


def group_runs(loaded: list[tuple[dict, dict[str, np.ndarray]]]) -> list[ConfigRuns]:
    """Stack the runs of every (domain, config_id); sorted by domain, budget (inf first), method."""
    groups: dict[tuple[str, str], ConfigRuns] = {}
    for meta, arrays in loaded:
        where = f"run {meta.get('run')!r} of {meta.get('config_id')!r}"
        try:
            cfg = meta["config"]
            domain, method, budget = cfg["domain"], cfg["method"], parse_budget(cfg["budget"])
            metrics = tuple(meta["metrics"])
            eval_episode = np.asarray(arrays["eval_episode"])
            curves = {m: np.asarray(arrays[f"metric_{m}"], dtype=np.float64) for m in metrics}
            give = np.asarray(arrays["spent_give"], dtype=np.float64)
            ask = np.asarray(arrays["spent_ask"], dtype=np.float64)
        except KeyError as exc:
            raise ValueError(f"{where}: run file lacks {exc.args[0]!r}") from None
        if not metrics:
            raise ValueError(f"{where}: run file names no metrics")
        n_points = len(eval_episode)
        if n_points == 0:
            raise ValueError(f"{where}: run file has no evaluation points")
        if any(c.shape != (n_points,) for c in curves.values()) or give.ndim != 2 or give.shape[0] != n_points \
                or ask.shape != give.shape:
            raise ValueError(f"{where}: metric or budget arrays do not match its {n_points} evaluation points")
        key = (domain, meta["config_id"])
        g = groups.get(key)
        if g is None:
            options = tuple(tuple(p) for p in cfg.get("domain_options", ()))
            g = groups[key] = ConfigRuns(domain, meta["config_id"], method, budget, metrics, eval_episode, options)
            g.curves = {m: [] for m in metrics}
            g.spent_give, g.spent_ask = [], []
        elif metrics != g.metrics or not np.array_equal(eval_episode, g.eval_episode) \
                or give.shape[1] != g.spent_give[0].shape[1]:
            raise ValueError(f"{where}: evaluation episodes, metrics or agents differ from the other runs "
                             f"of {meta['config_id']!r}")
        g.runs.append(int(meta["run"]))
        for m in metrics:
            g.curves[m].append(curves[m])
        g.spent_give.append(give)
        g.spent_ask.append(ask)
        g.events.append({k[len("event_"):]: v for k, v in arrays.items() if k.startswith("event_")})
    out = []
    for g in groups.values():
        g.curves = {m: np.stack(v) for m, v in g.curves.items()}
        g.spent_give, g.spent_ask = np.stack(g.spent_give), np.stack(g.spent_ask)
        out.append(g)
    out.sort(key=lambda g: (g.domain, _budget_rank(g.budget), _method_rank(g.method), g.config_id))
    return out


# --------------------------------------------------------------------------- statistics

def mean_ci(values) -> tuple[float, float, int]:
    """(mean, 95% Student-t half-width, n) of the non-NaN values; half-width NaN when n < 2."""
    v = np.asarray(values, dtype=np.float64).ravel()
    v = v[~np.isnan(v)]
    n = len(v)
    if n == 0:
        return math.nan, math.nan, 0
    mean = float(v.mean())
    if n < 2:
        return mean, math.nan, 1
    half = float(stats.t.ppf(0.5 + CI_LEVEL / 2, n - 1) * v.std(ddof=1) / math.sqrt(n))
    return mean, half, n


def curve_band(curves: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per evaluation point of an (R, P) array: mean, 95% half-width (NaN where n < 2), n; NaN ignored."""
    c = np.asarray(curves, dtype=np.float64)
    ok = ~np.isnan(c)
    n = ok.sum(axis=0)
    filled = np.where(ok, c, 0.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = filled.sum(axis=0) / n
        dev = np.where(ok, c - mean, 0.0)
        sd = np.sqrt((dev * dev).sum(axis=0) / (n - 1))
        tq = stats.t.ppf(0.5 + CI_LEVEL / 2, np.maximum(n - 1, 1))
        half = np.where(n >= 2, tq * sd / np.sqrt(n), np.nan)
    mean = np.where(n > 0, mean, np.nan)
    return mean, half, n


def run_auc(curve) -> float:
    """Trapezoid rule over the evaluation points at unit spacing; NaN if the curve holds NaN."""
    c = np.asarray(curve, dtype=np.float64)
    return math.nan if np.isnan(c).any() else float(np.trapezoid(c, dx=1.0))


def run_pointmean(curve) -> float:
    """Mean over the evaluation points that have a value; NaN if none has."""
    c = np.asarray(curve, dtype=np.float64)
    c = c[~np.isnan(c)]
    return float(c.mean()) if len(c) else math.nan


def run_statistics(cr: ConfigRuns, metric: str) -> np.ndarray:
    """The per-run statistic (AUC or point mean, see :func:`statistic_kind`) of every run, (R,)."""
    f = run_pointmean if statistic_kind(cr.domain, metric) == "pointmean" else run_auc
    return np.array([f(c) for c in cr.curves[metric]], dtype=np.float64)


def summarise(cr: ConfigRuns) -> dict:
    """One summary row of a configuration (the numbers of ``summary.csv``)."""
    row = dict(domain=cr.domain, config_id=cr.config_id, method=cr.method, budget=budget_label(cr.budget),
               runs=cr.n_runs, n_agents=cr.n_agents, eval_points=len(cr.eval_episode),
               last_episode=int(cr.eval_episode[-1]), primary_metric=cr.primary)
    for m in cr.metrics:
        kind = statistic_kind(cr.domain, m)
        row[f"{m}_{kind}_mean"], row[f"{m}_{kind}_ci95"], row[f"{m}_{kind}_n"] = mean_ci(run_statistics(cr, m))
        row[f"{m}_final_mean"], row[f"{m}_final_ci95"], row[f"{m}_final_n"] = mean_ci(cr.curves[m][:, -1])
    team_give = cr.spent_give[:, -1, :].sum(axis=1)
    row["spent_give_team_mean"], row["spent_give_team_ci95"], _ = mean_ci(team_give)
    row["spent_give_per_agent_mean"] = row["spent_give_team_mean"] / cr.n_agents
    for i in range(cr.n_agents):
        row[f"spent_give_agent{i}_mean"] = float(cr.spent_give[:, -1, i].mean())
    row["spent_ask_team_mean"] = float(cr.spent_ask[:, -1, :].sum(axis=1).mean())
    counts = cr.event_counts()
    row["events_mean"], row["events_ci95"], _ = mean_ci(counts)
    row["events_total"] = int(counts.sum())
    if cr.events and all("used" in ev or _n_events(ev) == 0 for ev in cr.events):
        used = [int(np.count_nonzero(ev["used"])) if "used" in ev else 0 for ev in cr.events]
        row["events_used_mean"] = sum(used) / len(used)
    return row


@dataclass(frozen=True)
class PairTest:
    domain: str
    budget: str
    metric: str
    statistic: str
    method_a: str
    method_b: str
    n_a: int
    n_b: int
    mean_a: float
    mean_b: float
    t: float
    p: float
    verdict: str     # "significant", "not significant" or "n/a"
    better: str      # the method with the better mean when the difference is significant, else ""


def welch_test(a, b) -> tuple[float, float] | None:
    """Welch's t-test of two samples (NaN dropped): (t, p), or None when fewer than 2 values on a
    side or both samples have no variance (the statistic is undefined)."""
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    a, b = a[~np.isnan(a)], b[~np.isnan(b)]
    if len(a) < 2 or len(b) < 2:
        return None
    if np.ptp(a) == 0 and np.ptp(b) == 0:
        return None
    res = stats.ttest_ind(a, b, equal_var=False)
    return float(res.statistic), float(res.pvalue)


def pairwise_tests(configs: list[ConfigRuns]) -> list[PairTest]:
    """Every pair of methods at every (domain, budget), for every metric, on the per-run statistic."""
    out = []
    cells: dict[tuple[str, float], list[ConfigRuns]] = {}
    for cr in configs:
        cells.setdefault((cr.domain, cr.budget), []).append(cr)
    for (domain, budget), group in cells.items():
        primary = group[0].primary
        metrics = [primary] + [m for m in dict.fromkeys(m for c in group for m in c.metrics) if m != primary]
        for m in metrics:
            for i, ca in enumerate(group):
                for cb in group[i + 1:]:
                    if m not in ca.metrics or m not in cb.metrics:
                        continue
                    sa, sb = run_statistics(ca, m), run_statistics(cb, m)
                    ma, _, na = mean_ci(sa)
                    mb, _, nb = mean_ci(sb)
                    res = welch_test(sa, sb)
                    if res is None:
                        t = p = math.nan
                        verdict = "n/a"
                    else:
                        t, p = res
                        verdict = "significant" if p < ALPHA else "not significant"
                    better = ""
                    if verdict == "significant":
                        a_better = (ma > mb) == HIGHER_IS_BETTER.get(m, True)
                        better = ca.method if a_better else cb.method
                    out.append(PairTest(domain, budget_label(budget), m, statistic_kind(domain, m),
                                        ca.method, cb.method, na, nb, ma, mb, t, p, verdict, better))
    return out


# --------------------------------------------------------------------------- figures

def _figure(width: float = 7.0, height: float = 4.5):
    from matplotlib.figure import Figure

    return Figure(figsize=(width, height), dpi=100, layout="constrained")


def _save(fig, path: Path) -> Path:
    fig.savefig(path, format="png", metadata={"Software": None})
    return path


def _metric_label(domain: str, metric: str) -> str:
    return METRIC_LABELS.get((domain, metric), metric)


def _budget_title(budget: float) -> str:
    return "b_ask = b_give = " + ("∞" if budget == math.inf else f"{int(budget):,}")


def statistic_unit(domain: str, metric: str) -> str:
    """The unit of a metric's per-run statistic: an AUC's is the metric's unit x evaluation points."""
    unit = METRIC_UNITS.get((domain, metric), "metric units")
    return unit if statistic_kind(domain, metric) == "pointmean" else f"{unit} x evaluation points"


def clipped_band(mean: np.ndarray, half: np.ndarray, low: float, high: float) -> tuple[np.ndarray, np.ndarray]:
    """The interval ``mean ± half`` clipped to the values the metric can take, [low, high]."""
    return np.clip(mean - half, low, high), np.clip(mean + half, low, high)


def _draw_mean_and_band(ax, x, runs_curves: np.ndarray, label: str, low: float, high: float):
    """One mean curve over runs and its clipped 95% band; returns (mean, band low, band high)."""
    mean, half, _ = curve_band(runs_curves)
    (line,) = ax.plot(x, mean, label=label, linewidth=1.4)
    lo, hi = clipped_band(mean, half, low, high)
    if np.isfinite(half).any():
        ax.fill_between(x, lo, hi, color=line.get_color(), alpha=0.2, linewidth=0)
    return mean, lo, hi


def _legend_with_band(ax) -> None:
    from matplotlib.patches import Patch

    handles, labels = ax.get_legend_handles_labels()
    handles.append(Patch(color="grey", alpha=0.3, linewidth=0))
    labels.append(BAND_LABEL)
    ax.legend(handles, labels, loc="best", fontsize="small")


def curves_figure(group: list[ConfigRuns], metric: str, zoom_from: float | None = None):
    """The figure of :func:`plot_curves` (matplotlib Figure, not saved)."""
    fig = _figure()
    ax = fig.add_subplot()
    lo, hi = math.inf, -math.inf
    dom = group[0].domain
    for cr in group:
        x = cr.eval_episode
        low, high = metric_range(dom, metric, cr.domain_options)
        mean, band_lo, band_hi = _draw_mean_and_band(ax, x, cr.curves[metric], f"{cr.method} (n={cr.n_runs})",
                                                     low, high)
        if zoom_from is not None:
            sel = x >= zoom_from
            band = np.concatenate([mean[sel], band_lo[sel], band_hi[sel]])
            band = band[np.isfinite(band)]
            if len(band):
                lo, hi = min(lo, band.min()), max(hi, band.max())
    ax.set_xlabel("training episodes")
    ax.set_ylabel(_metric_label(dom, metric))
    title = f"{dom}: {metric.upper()}, {_budget_title(group[0].budget)}"
    if zoom_from is not None:
        last = max(float(cr.eval_episode[-1]) for cr in group)
        ax.set_xlim(zoom_from, last if last > zoom_from else zoom_from + 1)
        if hi >= lo:
            pad = 0.05 * (hi - lo) if hi > lo else max(abs(hi) * 0.05, 1.0)
            ax.set_ylim(lo - pad, hi + pad)
        title += f" (from episode {zoom_from:g})"
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    _legend_with_band(ax)
    return fig


def plot_curves(group: list[ConfigRuns], metric: str, path: Path, zoom_from: float | None = None) -> Path:
    """Mean learning curves with 95% Student-t bands (clipped to the metric's range) of every method
    of one (domain, budget).

    With ``zoom_from`` (an episode) the x-range starts there and the y-range is fitted to the
    curves and bands from that episode on."""
    return _save(curves_figure(group, metric, zoom_from), path)


def plot_budget(group: list[ConfigRuns], path: Path) -> Path:
    """Mean ``spent_give`` per agent over training episodes, one line per method of one (domain, budget),
    with 95% bands clipped to [0, budget]."""
    fig = _figure()
    ax = fig.add_subplot()
    budget = group[0].budget
    for cr in group:
        _draw_mean_and_band(ax, cr.eval_episode, cr.spent_give.mean(axis=2), f"{cr.method} (n={cr.n_runs})",
                            0.0, budget)
    if budget != math.inf:
        ax.axhline(budget, color="grey", linestyle="--", linewidth=1, label="budget")
    ax.set_xlabel("training episodes")
    ax.set_ylabel("b_give spent per agent")
    ax.set_title(f"{group[0].domain}: budget spent, {_budget_title(budget)}")
    ax.grid(True, alpha=0.3)
    _legend_with_band(ax)
    return _save(fig, path)


def _visit_edges(counts: np.ndarray, n_bins: int = 30) -> np.ndarray:
    """Bin edges in log10(1 + count) coordinates: about ``n_bins`` log-spaced bins whose bounds are
    whole counts (the first bins hold single counts 0, 1, 2, ...), the last one above the largest count."""
    top = float(counts.max()) if len(counts) else 1.0
    bounds = np.unique(np.floor(np.geomspace(1.0, top + 2.0, n_bins + 1))) - 1.0
    return np.log10(1.0 + bounds)


def _visit_axis(axis, top: float) -> None:
    """Ticks of a log10(1 + count) axis labelled with the counts 0, 1, 10, 100, ..."""
    counts = [0] + [10 ** k for k in range(int(math.floor(top)) + 1)]
    axis.set_ticks([math.log10(1 + c) for c in counts], labels=[f"{c:,}" for c in counts])


def plot_visits(cr: ConfigRuns, path: Path) -> Path:
    """Sharing events of one configuration (all runs pooled) by the visit counts of partaker and sharer:
    histograms (top) and 2-D histograms partaker vs sharer (bottom), for the state (n_visit) and the
    state-action pair (m_visit), as the PSAF paper's visit-count figures. Counts are binned on
    log10(1 + count) (linear axes with count labels; log axes cost seconds of tick layout)."""
    from matplotlib.colors import LogNorm

    fig = _figure(10.0, 8.0)
    axes = fig.subplots(2, 2)
    for col, (what, name) in enumerate((("n", "state visits n_visit"), ("m", "state-action visits m_visit"))):
        pa_counts = cr.pooled_events(f"partaker_{what}_visit").astype(np.float64)
        sh_counts = cr.pooled_events(f"sharer_{what}_visit").astype(np.float64)
        edges = _visit_edges(np.concatenate([pa_counts, sh_counts]))
        pa, sh = np.log10(1.0 + pa_counts), np.log10(1.0 + sh_counts)
        ax = axes[0, col]
        ax.hist(pa, bins=edges, alpha=0.6, histtype="stepfilled", label="partaker")
        ax.hist(sh, bins=edges, alpha=0.6, histtype="stepfilled", label="sharer")
        _visit_axis(ax.xaxis, edges[-1])
        ax.set_xlabel(name + " (log scale)")
        ax.set_ylabel("sharing events")
        ax.legend(fontsize="small")
        ax = axes[1, col]
        if len(pa) and len(pa) == len(sh):
            h = ax.hist2d(pa, sh, bins=[edges, edges], norm=LogNorm(), cmap="viridis")
            fig.colorbar(h[3], ax=ax, label="sharing events")
        ax.set_xlim(edges[0], edges[-1])
        ax.set_ylim(edges[0], edges[-1])
        _visit_axis(ax.xaxis, edges[-1])
        _visit_axis(ax.yaxis, edges[-1])
        ax.set_xlabel(f"partaker {name}")
        ax.set_ylabel(f"sharer {name}")
    fig.suptitle(f"{cr.domain}: {cr.config_id}, {len(cr.pooled_events(VISIT_COLUMNS[0]))} sharing events "
                 f"over {cr.n_runs} runs")
    return _save(fig, path)


# --------------------------------------------------------------------------- writing

def _fmt(x: float, digits: int = 3) -> str:
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "—"
    return f"{x:.{digits}g}" if abs(x) < 1e-3 and x != 0 else f"{x:,.{digits}f}"


def _pm(mean: float, half: float, digits: int = 3) -> str:
    if math.isnan(mean):
        return "—"
    return _fmt(mean, digits) if math.isnan(half) else f"{_fmt(mean, digits)} ± {_fmt(half, digits)}"


def _write_csv(path: Path, rows: list[dict], columns: list[str] | None = None) -> None:
    """One row per dict; the header is ``columns`` (default: every key in order of appearance), written
    also when there are no rows. Floats at full precision (``repr``)."""
    cols: list[str] = list(columns or [])
    for r in rows:
        cols.extend(k for k in r if k not in cols)
    body = [[(repr(r[k]) if isinstance(r[k], float) else r[k]) if k in r else "" for k in cols] for r in rows]
    results.write_csv(path, cols, body)


def _p_text(p: float) -> str:
    if math.isnan(p):
        return "n/a"
    return f"{p:.2e}" if p < 1e-3 else f"{p:.4f}"


def _markdown(root: Path, manifest: dict, configs: list[ConfigRuns], rows: list[dict],
              tests: list[PairTest], figures: dict[str, list[tuple[str, Path]]], out: Path) -> str:
    lines = [f"# Report of `{root}`", ""]
    if manifest.get("command"):
        cmd = manifest["command"]
        lines += [f"Command: `{' '.join(cmd) if isinstance(cmd, list) else cmd}`", ""]
    lines += [f"{plural(len(configs), 'configuration')}, "
              f"{plural(sum(c.n_runs for c in configs), 'finished run')}. "
              "Intervals are 95% Student-t (n-1 dof) over runs; AUC is the trapezoid rule over the "
              "evaluation points at unit spacing, so its unit is the metric's times evaluation points "
              "(e.g. GP AUC in % x evaluation points); `better` names a method only where the difference "
              f"is significant (alpha = {ALPHA})"
              + ("; HFO TG (NaN where no goal) is summarised by the mean over evaluation points with a "
                 "value instead of an AUC" if any(c.domain == "hfo" and "tg" in c.metrics for c in configs) else "")
              + ". Budget spent is `spent_give` at the end of training; events are sharing events per run.", ""]
    for domain in dict.fromkeys(c.domain for c in configs):
        drows = [r for r, c in zip(rows, configs) if c.domain == domain]
        metrics = configs[[c.domain for c in configs].index(domain)].metrics
        head = ["config", "method", "budget", "runs"]
        for m in metrics:
            kind = statistic_kind(domain, m)
            head += [f"{m.upper()} {'AUC' if kind == 'auc' else 'mean over points'} ({statistic_unit(domain, m)})",
                     f"{m.upper()} final"]
        head += ["b_give spent (team)", "b_give spent per agent", "events / run"]
        lines += [f"## {domain}", "", "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        for r in drows:
            cells = [f"`{r['config_id']}`", r["method"], r["budget"], str(r["runs"])]
            for m in metrics:
                kind = statistic_kind(domain, m)
                cells += [_pm(r.get(f"{m}_{kind}_mean", math.nan), r.get(f"{m}_{kind}_ci95", math.nan)),
                          _pm(r.get(f"{m}_final_mean", math.nan), r.get(f"{m}_final_ci95", math.nan))]
            per_agent = " / ".join(_fmt(r[f"spent_give_agent{i}_mean"], 1) for i in range(r["n_agents"]))
            cells += [_pm(r["spent_give_team_mean"], r["spent_give_team_ci95"], 1), per_agent,
                      _pm(r["events_mean"], r["events_ci95"], 1)]
            lines.append("| " + " | ".join(cells) + " |")
        lines.append("")
        dtests = [t for t in tests if t.domain == domain]
        lines += [f"### Pairwise tests ({domain}): Welch t-test, alpha = {ALPHA}", ""]
        if dtests:
            lines += ["| budget | metric | statistic | A | B | n A | n B | mean A | mean B | t | p | result | better |",
                      "|" + "---|" * 13]
            for t in dtests:
                lines.append(f"| {t.budget} | {t.metric.upper()} | {t.statistic} | {t.method_a} | {t.method_b} | "
                             f"{t.n_a} | {t.n_b} | {_fmt(t.mean_a)} | {_fmt(t.mean_b)} | "
                             f"{'n/a' if math.isnan(t.t) else f'{t.t:.3f}'} | {_p_text(t.p)} | {t.verdict} | "
                             f"{t.better} |")
        else:
            lines.append("No two methods share a budget; nothing to test.")
        lines += ["", f"### Figures ({domain})", ""]
        for caption, path in figures.get(domain, []):
            lines.append(f"- [{caption}]({path.relative_to(out).as_posix()})")
        lines.append("")
    lines += ["Tables: [summary.csv](summary.csv), [pairwise_tests.csv](pairwise_tests.csv).", ""]
    return "\n".join(lines)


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
        stem = f"{domain}_b{budget_label(budget)}"
        primary = group[0].primary
        metrics = list(dict.fromkeys(m for c in group for m in c.metrics))
        for m in [primary] + [m for m in metrics if m != primary]:
            members = [c for c in group if m in c.metrics]
            figs.append((f"{m.upper()} learning curves, budget {budget_label(budget)}",
                         plot_curves(members, m, out / f"{stem}_{m}.png")))
            if m == primary:
                start = _zoom_start(members, zoom_from)
                figs.append((f"{m.upper()} learning curves from episode {start:g}, budget {budget_label(budget)}",
                             plot_curves(members, m, out / f"{stem}_{m}_zoom.png", zoom_from=start)))
        figs.append((f"budget spent over time, budget {budget_label(budget)}",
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


# --------------------------------------------------------------------------- benchmark

def bench_report(n_runs: int = 10, n_points: int = 500, n_events: int = 1000, seed: int = 0) -> dict:
    """Time :func:`make_report` on a synthetic HFO sweep (3 budgets x 4 methods, ``n_runs`` runs of
    ``n_points`` evaluation points, ``n_events`` sharing events per sharing run) in a temporary folder.
    Returns seconds for loading + statistics, the whole report, and the figure count."""
    import tempfile
    import time

    from hfo_sim.experiment.config import RunConfig

    rng = np.random.default_rng(seed)
    episodes = np.arange(1, n_points + 1) * 20
    with tempfile.TemporaryDirectory(prefix="hfo_sim_bench_report_") as tmp:
        root = Path(tmp)
        for budget in (math.inf, 150, 50):
            for method in METHODS:
                cfg = RunConfig(domain="hfo", method=method, budget=budget)
                k = 0 if method == "multi-iql" else n_events
                for r in range(n_runs):
                    give = np.sort(rng.integers(0, 150, (n_points, 3)), axis=0)
                    arrays = {"eval_episode": episodes, "spent_give": give, "spent_ask": give,
                              "metric_gp": np.clip(np.linspace(5, 40, n_points) + rng.normal(0, 5, n_points), 0, 100),
                              "metric_tg": np.where(rng.random(n_points) < 0.1, np.nan,
                                                    120 + rng.normal(0, 10, n_points))}
                    for col in ("episode", "step", "partaker", "sharer", "state_id", "action") + VISIT_COLUMNS:
                        arrays[f"event_{col}"] = rng.integers(0, 1000, k)
                    meta = dict(config=cfg.to_dict(), config_id=cfg.config_id, run=r, seed=r, n_agents=3,
                                metrics=["gp", "tg"], elapsed_s=0.0)
                    results.write_run(results.run_path(root, cfg.config_id, r), meta, arrays)
        results.write_manifest(root, {"configs": []})
        t0 = time.perf_counter()
        configs = group_runs(results.load_all(root))
        [summarise(c) for c in configs]
        pairwise_tests(configs)
        t1 = time.perf_counter()
        out = make_report(root)
        t2 = time.perf_counter()
        n_png = len(list(out.glob("*.png")))
    return {"runs": n_runs * 12, "eval_points": n_points, "load_and_statistics_s": t1 - t0,
            "make_report_s": t2 - t1, "figures": n_png}


# --------------------------------------------------------------------------- CLI

def _episode(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number; use a training episode >= 0") from None
    if not math.isfinite(v) or v < 0:
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed; use a training episode >= 0")
    return v


def main(argv=None) -> int:
    """``python -m hfo_sim.report RESULTS_DIR [--out DIR] [--zoom-from EPISODE]``; 0 on success, 2 on bad input."""
    return run_main("hfo_sim.report", _main, argv)


def build_parser() -> Parser:
    parser = Parser(prog="python -m hfo_sim.report",
                    description="Tables, tests and figures of a results folder of hfo_sim.train.")
    parser.add_argument("results_dir", help="the results folder (holds manifest.json and runs/)")
    parser.add_argument("--out", default=None,
                        help="output folder for the report and the tidy CSVs; nothing is then written into "
                             "RESULTS_DIR (default: RESULTS_DIR/report, the tidy CSVs into RESULTS_DIR)")
    parser.add_argument("--zoom-from", type=_episode, default=None, metavar="EPISODE",
                        help="first training episode of the zoomed learning-curve plots")
    return parser


def _main(argv) -> int:
    args = build_parser().parse_args(argv)
    try:
        out = make_report(args.results_dir, args.out, zoom_from=args.zoom_from)
    except (ValueError, TypeError, OSError) as exc:
        raise UsageError(str(exc)) from None
    print(out / "summary.md")
    return 0


if __name__ == "__main__":
    exit_process(main())
