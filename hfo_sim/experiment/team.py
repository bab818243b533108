"""A trained team in one ``.npz`` (no pickle): what ``train --save-agents`` writes and the keeper harness loads.

The format (``hfo_sim.team/1``) is :mod:`learners.persistence`'s (``team_bytes``, ``load_team``);
this module writes it atomically, as every result file.
"""

from __future__ import annotations

from pathlib import Path

from learners.persistence import TEAM_FORMAT as FORMAT
from learners.persistence import load_team, team_bytes

from .results import atomic_write_bytes

__all__ = ["FORMAT", "save_team", "load_team"]


def save_team(path, agents, meta: dict) -> Path:
    """Write the team to ``path`` atomically; returns the path."""
    path = Path(path)
    atomic_write_bytes(path, team_bytes(agents, meta))
    return path
