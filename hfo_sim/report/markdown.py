"""The report's tables: ``summary.md`` (Markdown) and the CSVs at full precision."""

from __future__ import annotations

import math
from pathlib import Path

from hfo_sim import domains
from hfo_sim.cli import plural
from hfo_sim.experiment import results

from .figures import statistic_unit
from .runs import ConfigRuns, statistic_kind
from .statistics import ALPHA, PairTest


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


def _domain_label(domain: str) -> str:
    return domains.get(domain).label if domain in domains.names() else domain


def _markdown(root: Path, manifest: dict, configs: list[ConfigRuns], rows: list[dict],
              tests: list[PairTest], figures: dict[str, list[tuple[str, Path]]], out: Path) -> str:
    pointmean = list(dict.fromkeys((c.domain, m) for c in configs for m in c.metrics
                                   if statistic_kind(c.domain, m) == "pointmean"))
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
              + "".join(f"; {_domain_label(d)} {m.upper()} (NaN where no episode succeeded) is summarised by the "
                        "mean over evaluation points with a value instead of an AUC" for d, m in pointmean)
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
