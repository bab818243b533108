"""The runner's view of every domain: build a domain core and its paper representation by name.

Names: ``hfo`` (3 attackers v the scripted keeper, :class:`hfo_sim.game.HFOGame`),
``predator-prey`` and ``spread`` (:mod:`hfo_sim.grid`). Every core honours the
domain contract of ``docs/architecture.md``. ``REPRESENTATIONS`` names the state
representation the paper uses for each (SPEC section 4); ``learners`` builds it.
"""

from __future__ import annotations

from .experiment.config import DOMAINS

#: HFO: the six features, each covered by 10 one-dimensional tiles (the reference implementation).
HFO_REPRESENTATION = {"kind": "one_d_tiles"}


def make_domain(name: str, seed: int | None = None, **options):
    """A fresh domain core; ``options`` go to its constructor (e.g. ``offense=3``, ``size=10``)."""
    if name == "hfo":
        from .game import HFOGame

        return HFOGame(seed=seed, **{"offense": 3, **options})
    if name == "predator-prey":
        from .grid.predator_prey import PredatorPreyCore

        return PredatorPreyCore(seed=seed, **options)
    if name == "spread":
        from .grid.spread import SpreadCore

        return SpreadCore(seed=seed, **options)
    raise ValueError(f"unknown domain {name!r}; allowed: {', '.join(DOMAINS)}")


def representation_spec(name: str) -> dict:
    """The plain-dict representation spec of the domain (see ``learners.make_representation``)."""
    if name == "hfo":
        return dict(HFO_REPRESENTATION)
    if name == "predator-prey":
        from .grid.predator_prey import REPRESENTATION
    elif name == "spread":
        from .grid.spread import REPRESENTATION
    else:
        raise ValueError(f"unknown domain {name!r}; allowed: {', '.join(DOMAINS)}")
    return dict(REPRESENTATION)
