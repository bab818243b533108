"""learners: state representations and SARSA(lambda) / Watkins Q(lambda) agents (SPEC section 4).

* :mod:`learners.representation` -- ``State``, ``Tabular``, ``OneDTiles`` (the reference HFO
  tile coder), ``TileCoding`` (hashed linear tile coding), ``make_representation(spec)``;
* :mod:`learners.agents` -- ``SarsaLambda``, ``QLambda`` with sparse accumulating traces,
  SMDP discounting, epsilon-greedy exploration and the visit counters the advising methods use;
* :mod:`learners.persistence` -- ``.npz`` save / ``load_agent``.
"""

from .agents import DEFAULT_TRACE_THRESHOLD, HFO_REFERENCE_EXPLORE, HFO_REFERENCE_TIE_ORDER, QLambda, SarsaLambda
from .persistence import load_agent, save_agent
from .representation import OneDTiles, State, Tabular, TileCoding, make_representation

__all__ = [
    "State", "Tabular", "OneDTiles", "TileCoding", "make_representation",
    "SarsaLambda", "QLambda", "HFO_REFERENCE_EXPLORE", "HFO_REFERENCE_TIE_ORDER", "DEFAULT_TRACE_THRESHOLD",
    "load_agent", "save_agent",
]
