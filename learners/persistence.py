"""Saved learners and teams: ``.npz`` files readable with ``allow_pickle=False`` (docs/learners.md).

An agent's file is its ``state_dict()`` (:mod:`learners.agents`), format
``hfo_sim.learners.agent``, version 1:

* ``format``, ``version``, ``algorithm`` (``sarsa_lambda`` | ``q_lambda``), ``n_actions``;
* ``params`` and ``representation``: JSON strings (the constructor parameters and ``rep.spec``);
* ``rng_state``: JSON of ``rng.bit_generator.state`` (128-bit ints fit JSON; arrays as lists)
  so a loaded agent continues the same random stream -- ``load_agent(path, rng=...)``
  replaces it with the Generator given;
* the Q function: linear -- ``weights`` (n_features, n_actions); tabular -- ``q_keys``
  (see :mod:`learners.npz`) and ``q_rows`` (N, n_actions) float64;
* the counters: ``m_keys`` and ``m_rows`` (N, n_actions) int64 (``n_visit`` is their row sum).

Traces are not saved: a loaded agent starts as after ``begin_episode()``.

A team (format ``hfo_sim.team/1``, what ``hfo_sim.train --save-agents`` writes and the keeper
harness plays) is one ``.npz``: ``team_meta`` (a JSON string: the run's meta, ``n_agents``,
``format``) and ``agent_<i>`` (uint8), the bytes of agent i's own file.
"""

from __future__ import annotations

import io
import json
import os
import zipfile
from pathlib import Path

import numpy as np

from .agents import STATE_FORMAT, STATE_VERSION, from_state_dict
from .npz import npz_bytes, read_npz

__all__ = ["save_agent", "load_agent", "read_npz", "team_bytes", "load_team", "FORMAT", "VERSION", "TEAM_FORMAT"]

FORMAT = STATE_FORMAT
VERSION = STATE_VERSION
TEAM_FORMAT = "hfo_sim.team/1"


def save_agent(agent, path) -> str:
    """Write ``agent`` to ``path`` (``.npz`` appended when missing); returns the path written."""
    return agent.save(path)


def load_agent(path, rng: np.random.Generator | None = None):
    """Read an agent written by :func:`save_agent`.

    ``rng=None`` restores the saved bit-generator state (the loaded agent draws exactly what
    the saved one would have drawn next); a Generator given replaces it.
    """
    path = os.fspath(path)
    return from_state_dict(read_npz(path, f"{FORMAT} file"), rng=rng, where=path)


def team_bytes(agents, meta: dict) -> bytes:
    """The bytes of a team file of ``agents`` with the run's ``meta``."""
    payload = {"team_meta": np.array(json.dumps(dict(meta, n_agents=len(agents), format=TEAM_FORMAT),
                                                sort_keys=True))}
    for i, agent in enumerate(agents):
        payload[f"agent_{i}"] = np.frombuffer(npz_bytes(agent.state_dict()), dtype=np.uint8)
    buf = io.BytesIO()
    np.savez(buf, **payload)
    return buf.getvalue()


def load_team(path) -> tuple[list, dict]:
    """Read a team file: (agents, meta); ValueError naming the file and what is wrong."""
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"{path}: no such team file")
    what = "team file saved by hfo_sim.train --save-agents"
    entries = read_npz(path, what)
    if "team_meta" not in entries:
        raise ValueError(f"{path}: not a {what} (no 'team_meta')")
    try:
        meta = json.loads(str(entries["team_meta"]))
        n_agents = int(meta["n_agents"])
    except (ValueError, TypeError, KeyError) as exc:
        raise ValueError(f"{path}: not a {what} (bad 'team_meta': {type(exc).__name__})") from None
    if not isinstance(meta, dict) or meta.get("format") != TEAM_FORMAT:
        raise ValueError(f"{path}: team format {meta.get('format') if isinstance(meta, dict) else None!r}, "
                         f"expected {TEAM_FORMAT!r}")
    agents = []
    for i in range(n_agents):
        if f"agent_{i}" not in entries:
            raise ValueError(f"{path}: agent_{i} missing of {n_agents}")
        try:
            with np.load(io.BytesIO(entries[f"agent_{i}"].tobytes()), allow_pickle=False) as z:
                state = {k: z[k] for k in z.files}
        except (ValueError, OSError, EOFError, KeyError, zipfile.BadZipFile):
            raise ValueError(f"{path}: agent_{i} is not a saved learner (not an .npz archive of arrays)") from None
        try:
            agents.append(from_state_dict(state, where=f"agent_{i}"))
        except ValueError as exc:     # name the team file
            raise ValueError(f"{path}: agent_{i} is not a saved learner "
                             f"({str(exc).replace(f'agent_{i}: ', '')})") from None
    return agents, meta
