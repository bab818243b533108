"""The report's statistics (docs/protocols.md, "The report"): means with 95% Student-t intervals,
per-run AUCs or point means, the summary row of a configuration and Welch's pairwise tests.
scipy is imported where a statistic needs it."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hfo_sim.experiment.config import budget_str

from .runs import ConfigRuns, _n_events, higher_is_better, statistic_kind

CI_LEVEL = 0.95
ALPHA = 0.05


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
    from scipy import stats

    half = float(stats.t.ppf(0.5 + CI_LEVEL / 2, n - 1) * v.std(ddof=1) / math.sqrt(n))
    return mean, half, n


def curve_band(curves: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per evaluation point of an (R, P) array: mean, 95% half-width (NaN where n < 2), n; NaN ignored."""
    c = np.asarray(curves, dtype=np.float64)
    ok = ~np.isnan(c)
    n = ok.sum(axis=0)
    filled = np.where(ok, c, 0.0)
    from scipy import stats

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
    row = dict(domain=cr.domain, config_id=cr.config_id, method=cr.method, budget=budget_str(cr.budget),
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
    from scipy import stats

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
                        a_better = (ma > mb) == higher_is_better(domain, m)
                        better = ca.method if a_better else cb.method
                    out.append(PairTest(domain, budget_str(budget), m, statistic_kind(domain, m),
                                        ca.method, cb.method, na, nb, ma, mb, t, p, verdict, better))
    return out
