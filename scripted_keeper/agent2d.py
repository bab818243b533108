"""The default keeper: HFO's agent2d "base" goalie, compiled into the engine.

HFO plays its defense with agent2d's ``RoleGoalie`` (LARG/HFO ``src/role_goalie.cpp``:
catch, clear, chase the ball when it must, else stand on the line from the ball to its
base point). The whole behaviour is ported in :mod:`hfo_sim.engine.goalie` and runs
inside the engine's cycle; this class only names it. Passing ``Agent2DKeeper()`` (or
nothing) as ``keeper`` selects it; it has no Python ``act``: the engine runs it on every
field of a batch at compiled speed.
"""

from __future__ import annotations


class Agent2DKeeper:
    """Selects the engine's agent2d goalie (:func:`hfo_sim.engine.goalie.goalie_act`)."""

    name = "agent2d"
    #: HFOGame runs the compiled goalie for keepers that set this.
    engine_goalie = True

    def reset(self, rng) -> None:
        """The compiled goalie draws nothing from ``rng`` (agent2d's goalie is deterministic)."""
