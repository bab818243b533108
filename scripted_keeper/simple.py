"""Two plain goalkeepers for comparisons (docs/keepers.md): a line keeper and a static keeper.

- :class:`LineKeeper` stands on the line from the ball (its current position, no
  prediction) to the goal centre (52.5, 0), where that line crosses x = 49.8, with
  ``|y|`` clamped to 6.51 (the goal half width 7.01 less 0.5). It never chases and
  never kicks. It **does catch** when the ball is catchable: a keeper that only
  blocks would keep the ball in play after every save, so catching is what makes
  its saves count as saves (``CAPTURED_BY_DEFENSE``); its strength still comes from
  the positioning alone, since it only catches balls that come to it.
- :class:`StaticKeeper` never moves, catches or kicks: every cycle it commands
  ``Move`` to the spot it stood on at the first cycle of the trial (the goal centre,
  52.5, 0, under the HFO reset), which holds it there; a push off the spot is undone.

Units: metres, global coordinates, the goal at x = 52.5. Both are deterministic.
"""

from __future__ import annotations

from hfo_sim.constants import GOAL_HALF_WIDTH, PITCH_HALF_LENGTH
from scripted_keeper.base import Catch, KeeperView, Move

#: The keeper's line: x = 49.8 (agent2d's goalie stands there too, docs/keepers.md).
LINE_X = 49.8
#: How far inside a post the keeper may stand.
POST_INSET = 0.5
LINE_MAX_Y = GOAL_HALF_WIDTH - POST_INSET      # 6.51
#: Below this distance (m) to the goal line the line from the ball is vertical: the keeper mirrors the ball.
_MIN_DX = 1e-9

_CATCH = Catch()


def line_point(bx: float, by: float) -> tuple[float, float]:
    """The LineKeeper's stand for a ball at (bx, by): the ball-to-(52.5, 0) line at x = 49.8, |y| <= 6.51.

    A ball at or behind x = 49.8 gives y = by (clamped): the keeper mirrors it across the goal.
    """
    dx = PITCH_HALF_LENGTH - bx
    if bx < LINE_X and dx > _MIN_DX:
        y = by * (PITCH_HALF_LENGTH - LINE_X) / dx
    else:
        y = by
    if y > LINE_MAX_Y:
        y = LINE_MAX_Y
    elif y < -LINE_MAX_Y:
        y = -LINE_MAX_Y
    return LINE_X, y


class LineKeeper:
    """Stands on the ball-to-goal-centre line at x = 49.8; catches a catchable ball, never chases or kicks."""

    name = "line"

    def __init__(self) -> None:
        self.rng = None

    def reset(self, rng) -> None:
        """Start a trial (deterministic keeper: ``rng`` is kept, never drawn from)."""
        self.rng = rng

    def act(self, view: KeeperView):
        """Catch when catchable, else Move to :func:`line_point` of the current ball position."""
        if view.catchable:
            return _CATCH
        bx, by = view.ball_position.tolist()
        x, y = line_point(bx, by)
        return Move(x, y)


class StaticKeeper:
    """Never moves, catches or kicks: holds the spot it stood on at the trial's first cycle."""

    name = "static"

    def __init__(self) -> None:
        self.rng = None
        self._hold: Move | None = None

    def reset(self, rng) -> None:
        """Start a trial: forget the previous trial's spot."""
        self.rng = rng
        self._hold = None

    def act(self, view: KeeperView) -> Move:
        """Move to the spot of the first cycle (the same command object every cycle)."""
        hold = self._hold
        if hold is None:
            x, y = view.position.tolist()
            hold = self._hold = Move(x, y)
        return hold
