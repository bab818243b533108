"""Broken keepers for the keeper-harness tests (spec ``tests.evaluate_fixtures:ClassName``).

Each plays like the static keeper (holds the goal centre, 52.5, 0) until it breaks.
"""

from scripted_keeper.base import Move

BREAK_CYCLE = 3


class RaisingKeeper:
    """Raises RuntimeError in act() at cycle BREAK_CYCLE of every trial."""

    name = "raising-keeper"

    def reset(self, rng) -> None:
        self.rng = rng

    def act(self, view) -> Move:
        if view.cycle >= BREAK_CYCLE:
            raise RuntimeError("the keeper's sensor model broke")
        return Move(52.5, 0.0)


class NaNKeeper:
    """Returns Move(nan, 0) at cycle BREAK_CYCLE: an invalid command."""

    name = "nan-keeper"

    def reset(self, rng) -> None:
        self.rng = rng

    def act(self, view) -> Move:
        if view.cycle >= BREAK_CYCLE:
            return Move(float("nan"), 0.0)
        return Move(52.5, 0.0)


class StringKeeper:
    """Returns a string instead of a command from the first cycle."""

    name = "string-keeper"

    def reset(self, rng) -> None:
        self.rng = rng

    def act(self, view):
        return "dive left"
