"""The run files of a results folder, grouped by configuration, and what the registry says of their metrics."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from hfo_sim import domains
from hfo_sim.experiment.config import METHODS, parse_budget

#: The event columns with the visit counts of partaker and sharer (the paper's visit-count figures).
VISIT_COLUMNS = ("partaker_n_visit", "sharer_n_visit", "partaker_m_visit", "sharer_m_visit")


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


def metric_spec(domain: str, metric: str):
    """The registry's :class:`hfo_sim.domains.Metric` of ``metric`` in ``domain``; None for a domain or
    metric the registry does not know (run files of another version are still reported)."""
    return domains.get(domain).metric(metric) if domain in domains.names() else None


def primary_metric(domain: str, metrics) -> str:
    """The protocol's primary metric of ``domain`` if the runs hold it, else their first metric."""
    proto = domains.get(domain).primary_metric if domain in domains.names() else None
    return proto if proto in metrics else metrics[0]


def statistic_kind(domain: str, metric: str) -> str:
    """``"auc"`` or ``"pointmean"``: the per-run statistic of a metric (the registry's ``Metric.statistic``)."""
    m = metric_spec(domain, metric)
    return m.statistic if m is not None else "auc"


def higher_is_better(domain: str, metric: str) -> bool:
    """Whether a larger value of the metric is better (for the tests' "better"); True when unknown."""
    m = metric_spec(domain, metric)
    return m.higher_is_better if m is not None else True


def metric_label(domain: str, metric: str) -> str:
    """The axis label of a metric (the registry's ``Metric.label``), else its name."""
    m = metric_spec(domain, metric)
    return m.label if m is not None else metric


def metric_unit(domain: str, metric: str) -> str:
    """The unit of a metric (the registry's ``Metric.unit``), else "metric units"."""
    m = metric_spec(domain, metric)
    return m.unit if m is not None else "metric units"


def _method_rank(method: str) -> tuple:
    return (METHODS.index(method), method) if method in METHODS else (len(METHODS), method)


def _budget_rank(budget: float) -> float:
    return -budget  # inf first, then decreasing, as the paper's cases 1, 2, 3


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
