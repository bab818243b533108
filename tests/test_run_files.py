"""Same seeds, same run files: grid-domain runs of every method give the run files the code gave before
the restructuring into a domain registry (digests recorded at commit 97a660c).

The grid domains do not depend on the HFO engine, so these digests hold while the engine changes;
HFO runs were compared the same way when the registry replaced the HFO branches (the digests of
a 3-domain sweep, run files, team file and CSVs, were identical).
"""

from __future__ import annotations

import hashlib
import json

import numpy as np
import pytest

from hfo_sim import train
from hfo_sim.experiment import sweep
from hfo_sim.experiment.runner import Run

CASES = {
    "spread": ["--domain", "spread", "--method", "psaf", "adhoctd", "adhoctd-q", "multi-iql", "--budget", "inf", "3",
               "--episodes", "200", "--eval-every", "100", "--eval-episodes", "10", "--seed", "2"],
    "predator-prey": ["--domain", "predator-prey", "--method", "psaf", "adhoctd", "adhoctd-q", "multi-iql",
                      "--budget", "inf", "3", "--episodes", "6", "--eval-every", "3", "--max-steps", "150",
                      "--seed", "2"],
}

#: sha256 (first 16 hex digits) of each run's meta (timings aside) and arrays, at commit 97a660c.
BEFORE = {
    "predator-prey/adhoctd-q_b3/run_0000": "3c6b0997264ed68c",
    "predator-prey/adhoctd-q_binf/run_0000": "4c95679d5d56a11e",
    "predator-prey/adhoctd_b3/run_0000": "0d83de2625a740d1",
    "predator-prey/adhoctd_binf/run_0000": "4a250a197825ccde",
    "predator-prey/multi-iql_b3/run_0000": "bd2c992d0ab48a60",
    "predator-prey/multi-iql_binf/run_0000": "8dda3a07b4a014d4",
    "predator-prey/psaf_b3/run_0000": "0022d0c9aa90dc3f",
    "predator-prey/psaf_binf/run_0000": "58fd88245b594ff9",
    "spread/adhoctd-q_b3/run_0000": "d0f72000c7da5d09",
    "spread/adhoctd-q_binf/run_0000": "eed812a6ff740c15",
    "spread/adhoctd_b3/run_0000": "dea6f6286b158ace",
    "spread/adhoctd_binf/run_0000": "db4e25dfb2c12048",
    "spread/multi-iql_b3/run_0000": "5da60e41bf2d5a94",
    "spread/multi-iql_binf/run_0000": "8d338bf94c56ac1e",
    "spread/psaf_b3/run_0000": "8f9bfb589e2b31aa",
    "spread/psaf_binf/run_0000": "256b7ea8770cf36d",
}


def digest(meta: dict, arrays: dict) -> str:
    meta = dict(meta)
    meta.pop("elapsed_s")
    h = hashlib.sha256(json.dumps(meta, sort_keys=True).encode())
    for k in sorted(arrays):
        a = np.asarray(arrays[k])
        h.update(k.encode())
        h.update(str(a.dtype).encode())
        h.update(str(a.shape).encode())
        h.update(a.tobytes())
    return h.hexdigest()[:16]


@pytest.mark.parametrize("domain", sorted(CASES))
def test_runs_give_the_run_files_they_gave_before(domain):
    configs = train.configs_from_args(train.build_parser().parse_args(CASES[domain]))
    got = {f"{domain}/{t.name}": digest(*Run(t.config, t.run, t.seed).execute()) for t in sweep.plan(configs, 1, 2)}
    assert got == {k: v for k, v in BEFORE.items() if k.startswith(f"{domain}/")}


HFO_CASE = ["--domain", "hfo", "--method", "psaf", "--budget", "50", "--episodes", "60", "--eval-every", "30",
            "--eval-episodes", "12", "--seed", "3"]


def test_hfo_evaluation_played_together_equals_one_episode_after_another():
    (task,) = sweep.plan(train.configs_from_args(train.build_parser().parse_args(HFO_CASE)), 1, 1)
    together = Run(task.config, task.run, task.seed)
    alone = Run(task.config, task.run, task.seed)
    assert together.eval_cores is not None and len(together.eval_cores) == 12
    alone.eval_cores = None                                   # the one-at-a-time path
    played_alone = [alone.eval_episode(s, 0) for s in alone.eval_seeds]
    assert together.eval_episodes_together() == played_alone
    for ep in range(40):                                      # a trained team, same for both runs
        together.train_episode(ep)
        alone.train_episode(ep)
    assert together.evaluate(40) == alone.evaluate(40)
    assert digest(*Run(task.config, task.run, task.seed).execute()) == HFO_BEFORE


#: the run file digest of HFO_CASE (first pinned at commit f9cfec7, before evaluations were played together;
#: re-pinned when the attackers' vision changed their passes, and again when their see synchronisation
#: (librcsc SeeState) and librcsc's angleFromSelf changed their views and passes, each time with the
#: together/alone equality above)
HFO_BEFORE = "27c6c2808a8b809e"


def test_a_recorded_hfo_run_plays_its_unrecorded_evaluations_together_and_gives_the_same_file(tmp_path):
    from hfo_sim.experiment.recordings import sweep_recorder
    from hfo_sim.replay import read_episodes

    (task,) = sweep.plan(train.configs_from_args(train.build_parser().parse_args(HFO_CASE)), 1, 1)
    rec = sweep_recorder(tmp_path, task, "eval", record_evals=2)          # points 0 and 60 of 0, 30, 60
    assert rec.selects(episode=0, phase="eval") and not rec.selects(episode=30, phase="eval")
    run = Run(task.config, task.run, task.seed, recorder=rec)
    assert digest(*run.execute()) == HFO_BEFORE
    rec.close()
    (rrd,) = tmp_path.rglob("*.rrd")
    eps = read_episodes(rrd)
    assert [e["episode"] for e in eps] == [0] * 12 + [60] * 12


def test_an_evaluation_episode_whose_decisions_all_stand_is_reused_and_gives_the_same_metrics():
    (task,) = sweep.plan(train.configs_from_args(train.build_parser().parse_args(HFO_CASE)), 1, 1)
    reusing = Run(task.config, task.run, task.seed)
    playing = Run(task.config, task.run, task.seed)
    playing._first_change = lambda j: -1                      # every episode played whole at every point
    for run in (reusing, playing):
        run.points = [run.evaluate(0)]
        for ep in range(30):
            run.train_episode(ep)
            if ep % 10 == 9:
                run.points.append(run.evaluate(ep + 1))
    assert reusing.points == playing.points
    assert playing.eval_reused == playing.eval_resumed == 0
    assert 0 < reusing.eval_reused < 3 * 12                 # some reused, not all
    assert reusing.eval_resumed > 0                           # some played again from a later step


def test_an_evaluation_episode_is_played_again_once_one_of_its_decisions_changes():
    (task,) = sweep.plan(train.configs_from_args(train.build_parser().parse_args(HFO_CASE)), 1, 1)
    run = Run(task.config, task.run, task.seed)
    run.evaluate(0)
    j = next(j for j, play in enumerate(run._eval_memo) if play.decisions)
    assert run._first_change(j) is None                      # the same team makes the same decisions
    i, s, a = run._eval_memo[j].decisions[-1]                 # its last decision
    run.agents[i].set_q(s, (a + 1) % run.domain.n_actions, 1.0)   # now another action is greedy there
    assert run._first_change(j) is not None
    before = run.eval_reused
    run.evaluate(0)
    assert run.eval_reused - before <= len(run.eval_seeds) - 1     # seed j was played again ...
    assert any(d[0] == i and d[1].key == s.key and d[2] != a for d in run._eval_memo[j].decisions)   # ... deciding anew
