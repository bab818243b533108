"""The report's figures (matplotlib's Agg renderer, no display; matplotlib is imported where a figure is drawn):
learning curves with clipped 95% bands, budget spent over time, sharing events by visit counts."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from hfo_sim.domains import metric_range

from .runs import VISIT_COLUMNS, ConfigRuns, metric_label, metric_unit, statistic_kind
from .statistics import curve_band

#: How the figures name the shaded band around a mean curve.
BAND_LABEL = "band: 95% t interval of the mean"


def _figure(width: float = 7.0, height: float = 4.5):
    from matplotlib.figure import Figure

    return Figure(figsize=(width, height), dpi=100, layout="constrained")


def _save(fig, path: Path) -> Path:
    fig.savefig(path, format="png", metadata={"Software": None})
    return path


def _budget_title(budget: float) -> str:
    return "b_ask = b_give = " + ("∞" if budget == math.inf else f"{int(budget):,}")


def statistic_unit(domain: str, metric: str) -> str:
    """The unit of a metric's per-run statistic: an AUC's is the metric's unit x evaluation points."""
    unit = metric_unit(domain, metric)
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
    ax.set_ylabel(metric_label(dom, metric))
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
