"""learners: state representations and SARSA(lambda) / Watkins Q(lambda) agents (docs/learners.md).

* :mod:`learners.representation` -- ``State``, ``Tabular``, ``OneDTiles`` (the reference HFO
  tile coder), ``TileCoding`` (hashed linear tile coding), ``make_representation(spec)``;
* :mod:`learners.agents` -- ``SarsaLambda``, ``QLambda`` with sparse accumulating traces,
  SMDP discounting, epsilon-greedy exploration, the visit counters the advising methods use,
  and ``state_dict()`` / ``from_state_dict()``;
* :mod:`learners.persistence` -- ``.npz`` files of agents and teams (``save_agent``, ``load_agent``);
  :mod:`learners.npz` the archive helpers underneath.

The package knows no domain: a domain's registry entry (``hfo_sim.domains``) names the
representation, exploration and tie order it uses.
"""

from .agents import DEFAULT_TRACE_THRESHOLD, QLambda, SarsaLambda, from_state_dict
from .persistence import load_agent, save_agent
from .representation import OneDTiles, State, Tabular, TileCoding, make_representation

__all__ = [
    "State", "Tabular", "OneDTiles", "TileCoding", "make_representation",
    "SarsaLambda", "QLambda", "DEFAULT_TRACE_THRESHOLD", "from_state_dict",
    "load_agent", "save_agent",
]
