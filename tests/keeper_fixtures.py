"""Keeper classes for the tests (also loaded by spec ``tests.keeper_fixtures:...``)."""

from scripted_keeper.base import Move


class CentreKeeper:
    """A tiny valid keeper: always stands at (51.0, 0.0)."""

    name = "centre"

    def reset(self, rng) -> None:
        self.rng = rng

    def act(self, view) -> Move:
        return Move(51.0, 0.0)


class StillKeeper:
    """Stands where it is (a Move to its own position) and never catches."""

    name = "still"

    def reset(self, rng):
        pass

    def act(self, view):
        return Move(float(view.position[0]), float(view.position[1]))


class NoActKeeper:
    """Not a keeper: it has a name and reset but no act."""

    name = "no-act"

    def reset(self, rng) -> None:
        pass


NOT_A_CLASS = 42


class RaisingInitKeeper:
    """Its constructor fails, as a keeper needing arguments would."""

    name = "raising-init"

    def __init__(self, depth: float) -> None:
        self.depth = depth

    def reset(self, rng) -> None:
        pass

    def act(self, view) -> Move:
        return Move(self.depth, 0.0)
