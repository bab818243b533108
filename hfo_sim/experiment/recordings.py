"""The recordings of a sweep's runs: where each goes, how it is labelled, which evaluations it keeps."""

from __future__ import annotations

from pathlib import Path

from hfo_sim import domains
from hfo_sim.checks import check_int
from hfo_sim.recording import EpisodeRecorder

from .config import budget_str

__all__ = ["recording_path", "every_nth_evaluation", "sweep_recorder"]


def recording_path(root, config_id: str, run: int) -> Path:
    """``<root>/recordings/<config_id>/run_<run:04d>.rrd``: inside the sweep's results folder ``root``,
    so recordings of different sweeps never share a path."""
    return Path(root) / "recordings" / str(config_id) / f"run_{int(run):04d}.rrd"


def every_nth_evaluation(eval_every: int, record_evals: int):
    """A ``select`` predicate for :class:`EpisodeRecorder`: training episodes, and the episodes of every
    ``record_evals``-th evaluation point (evaluation episodes are labelled with the training episodes
    done, a multiple of ``eval_every``); ``record_evals = 0`` selects no evaluation episode."""
    check_int("record_evals", record_evals, 0, type_error=ValueError)

    def select(labels) -> bool:
        if labels.get("phase") != "eval":
            return True
        return record_evals > 0 and (int(labels["episode"]) // eval_every) % record_evals == 0
    return select


def sweep_recorder(root, task, mode: str, record_evals: int = 1) -> EpisodeRecorder:
    """The recorder of one run of a sweep: ``task`` has ``.config`` (a RunConfig), ``.run`` and ``.seed``.

    Writes :func:`recording_path` of the results folder ``root`` with the domain's recording track
    (its registry entry); labels every episode with
    the run, seed, domain, method, budget and config_id; ``record_evals``: record only every
    n-th evaluation (0: none; see :func:`every_nth_evaluation`).
    """
    cfg = task.config
    root = Path(root).resolve()
    path = recording_path(root, cfg.config_id, task.run)
    # the seed as text: run seeds are 63-bit and AnyValues would store an int64 anyway
    labels = {"run": int(task.run), "seed": str(task.seed), "domain": cfg.domain, "method": cfg.method,
              "budget": budget_str(cfg.budget), "config_id": cfg.config_id}
    rid = f"{root.name}/{cfg.config_id}/run_{int(task.run):04d}"
    select = None if record_evals == 1 else every_nth_evaluation(cfg.eval_every, record_evals)
    return EpisodeRecorder(path, mode=mode, labels=labels, recording_id=rid, select=select,
                           track=domains.get(cfg.domain).recording)
