"""Scripted goalkeepers for HFO: the keeper interface, the shipped keepers and their loader.

- :mod:`scripted_keeper.base`: ``KeeperView``, the commands ``Move``/``Kick``/``Catch``/``Dash``/``Turn``,
  ``KeeperError``, ``check_command``;
- :class:`Agent2DKeeper`: the default keeper, HFO's agent2d "base" goalie;
- :class:`LineKeeper`, :class:`StaticKeeper`: plain keepers for comparisons;
- :func:`load_keeper`: ``"agent2d"``, ``"line"``, ``"static"`` or ``"package.module:ClassName"``.
"""

from scripted_keeper.agent2d import Agent2DKeeper
from scripted_keeper.base import (Catch, Command, Dash, KeeperError, KeeperView, Kick, Move, Turn, check_command,
                                  keeper_name)
from scripted_keeper.loading import KEEPERS, is_keeper, load_keeper
from scripted_keeper.simple import LineKeeper, StaticKeeper

__all__ = [
    "Agent2DKeeper", "Catch", "Command", "Dash", "KEEPERS", "KeeperError", "KeeperView", "Kick", "LineKeeper",
    "Move", "StaticKeeper", "Turn", "check_command", "is_keeper", "keeper_name", "load_keeper",
]
