"""A trained team in one ``.npz`` (no pickle): what ``train --save-agents`` writes and the keeper harness loads.

Layout (format ``hfo_sim.team/1``): ``team_meta`` (a JSON string: the run's meta — configuration,
run, seed — plus ``n_agents``), and ``agent_<i>`` (uint8): the bytes of agent i's own ``.npz``
as written by :func:`learners.persistence.save_agent`, so each agent keeps its exact format.
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

import numpy as np

from .results import atomic_write_bytes

FORMAT = "hfo_sim.team/1"


def save_team(path, agents, meta: dict) -> Path:
    """Write the team to ``path`` atomically; returns the path."""
    import io

    from learners.persistence import save_agent

    path = Path(path)
    payload = {"team_meta": np.array(json.dumps(dict(meta, n_agents=len(agents), format=FORMAT), sort_keys=True))}
    with tempfile.TemporaryDirectory() as tmp:
        for i, agent in enumerate(agents):
            written = save_agent(agent, os.path.join(tmp, f"agent_{i}.npz"))
            payload[f"agent_{i}"] = np.frombuffer(Path(written).read_bytes(), dtype=np.uint8)
    buf = io.BytesIO()
    np.savez(buf, **payload)
    atomic_write_bytes(path, buf.getvalue())
    return path


def load_team(path) -> tuple[list, dict]:
    """Read a team; raise ValueError naming the file and what is wrong."""
    from learners.persistence import load_agent, read_npz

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
    if not isinstance(meta, dict) or meta.get("format") != FORMAT:
        raise ValueError(f"{path}: team format {meta.get('format') if isinstance(meta, dict) else None!r}, "
                         f"expected {FORMAT!r}")
    agents = []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(n_agents):
            if f"agent_{i}" not in entries:
                raise ValueError(f"{path}: agent_{i} missing of {n_agents}")
            p = Path(tmp) / f"agent_{i}.npz"
            p.write_bytes(entries[f"agent_{i}"].tobytes())
            try:
                agents.append(load_agent(p))
            except ValueError as exc:     # name the team file, not the temporary one
                raise ValueError(f"{path}: agent_{i} is not a saved learner "
                                 f"({str(exc).replace(str(p) + ': ', '')})") from None
    return agents, meta
