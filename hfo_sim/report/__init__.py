"""The report of a sweep: ``python -m hfo_sim.report RESULTS_DIR [--out DIR] [--zoom-from EPISODE]``.

Modules: :mod:`~hfo_sim.report.runs` (loading and grouping the run files; the registry's
metric facts), :mod:`~hfo_sim.report.statistics`, :mod:`~hfo_sim.report.figures`,
:mod:`~hfo_sim.report.markdown` (the tables), :mod:`~hfo_sim.report.make`
(:func:`make_report`) and :mod:`~hfo_sim.report.cli`. The definitions below are those of
docs/protocols.md, "The report".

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

Definitions (units, labels and ranges are each metric's in the domain registry,
:mod:`hfo_sim.domains`: HFO GP in %, HFO TG in cycles, Predator-Prey TG in steps, Spread ARS
unitless; episodes are training episodes):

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
  evaluation points that have a value (``pointmean``: the registry's ``Metric.statistic``).
  Runs whose statistic is NaN are left out of its mean, interval and tests.
- Final value: the mean over runs of the last evaluation point, with its 95% interval.
- Budget spent: ``spent_give`` at the last evaluation point, summed over the agents
  of a run (the team) and per agent, averaged over runs.
- Sharing events: rows of a run's event log (0 for Multi-IQL), averaged over runs.
- Pairwise tests: at each budget, for each pair of methods and each metric, Welch's
  t-test (``scipy.stats.ttest_ind(equal_var=False)``) on the runs' per-run statistic
  at alpha = 0.05, as the PSAF paper's "significant" (a t-test on the areas). Fewer
  than 2 runs on a side, or no variance on both, gives "n/a". "better" names the
  method with the better mean (the metric's ``higher_is_better``) only when the
  difference is significant; it is empty otherwise.
"""

from __future__ import annotations

from .cli import build_parser, main
from .figures import BAND_LABEL, _visit_edges, clipped_band  # noqa: F401 (_visit_edges: tests)
from .figures import curves_figure, plot_budget, plot_curves, plot_visits, \
    statistic_unit
from .make import DEFAULT_ZOOM_FRACTION, make_report
from .runs import VISIT_COLUMNS, ConfigRuns, group_runs, higher_is_better, metric_label, metric_unit, primary_metric, \
    statistic_kind
from .statistics import ALPHA, CI_LEVEL, PairTest, curve_band, mean_ci, pairwise_tests, run_auc, run_pointmean, \
    run_statistics, summarise, welch_test

__all__ = ["ALPHA", "BAND_LABEL", "CI_LEVEL", "DEFAULT_ZOOM_FRACTION", "VISIT_COLUMNS", "ConfigRuns", "PairTest",
           "build_parser", "clipped_band", "curve_band", "curves_figure", "group_runs", "higher_is_better", "main",
           "make_report", "mean_ci", "metric_label", "metric_unit", "pairwise_tests", "plot_budget", "plot_curves",
           "plot_visits", "primary_metric", "run_auc", "run_pointmean", "run_statistics", "statistic_kind",
           "statistic_unit", "summarise", "welch_test"]
