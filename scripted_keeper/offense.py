"""The attacking teams the keeper harness plays against (docs/keepers.md).

An offense chooses the ball action of every attacker at its decision point (docs/hfo.md,
"Decisions and actions": an attacker decides only when it can kick; between decisions the
simulator plays the automatic ``MOVE`` behaviour). Two kinds:

- :class:`PolicyOffense`: every attacker plays one of the scripted ball policies of
  :mod:`hfo_sim.policies` (``random``, ``shoot``, ``scripted``), drawing from one
  ``numpy.random.Generator`` that the harness re-seeds for every trial;
- :class:`TeamOffense`: a team of learners saved by ``python -m hfo_sim.train ...
  --save-agents PATH`` (:func:`learners.persistence.load_team`, no pickle), playing
  greedily as in the paper's evaluation episodes (``agent.act(state, explore=False)``,
  ties broken by the learner's ``tie_order``, no learning). The number of attackers is
  the team's.

Both offer ``name`` (str), ``n_attackers`` (int, 1-4), ``begin_trial(rng)`` and
``actions(game, deciders) -> list[int]`` (one Action value per decider, in order).
:func:`make_offense` builds one from the harness's ``--offense`` argument; bad input
raises :class:`OffenseError` (a ValueError) naming what was wrong and what is allowed.

Ranges: 1-4 attackers; observations are the six HFO features in [-1, 1] (docs/hfo.md, "The six features");
actions are ``hfo_sim.constants.Action`` values 0-3 (SHOOT, PASS_NEAR, PASS_FAR, DRIBBLE).
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from hfo_sim.checks import check_int
from hfo_sim.constants import DEFAULT_ATTACKERS, MAX_ATTACKERS, MIN_ATTACKERS, N_BALL_ACTIONS
from hfo_sim.policies import POLICIES

__all__ = ["OffenseError", "PolicyOffense", "TeamOffense", "make_offense", "MAX_ATTACKERS", "N_BALL_ACTIONS"]

_ALLOWED = f"allowed: {', '.join(sorted(POLICIES))} or the path of a team .npz saved by hfo_sim.train --save-agents"


class OffenseError(ValueError):
    """An offense spec that names no policy, a missing or unreadable team file, or a bad attacker count."""


def _check_attackers(attackers) -> int:
    return check_int("attackers", attackers, MIN_ATTACKERS, MAX_ATTACKERS, error=OffenseError)


class PolicyOffense:
    """Every attacker plays the scripted ball policy ``policy`` (a key of :data:`hfo_sim.policies.POLICIES`)."""

    kind = "policy"

    def __init__(self, policy: str, attackers: int = DEFAULT_ATTACKERS):
        if policy not in POLICIES:
            raise OffenseError(f"unknown offense policy {policy!r}; {_ALLOWED}")
        self.name = policy
        self.policy = POLICIES[policy]
        self.n_attackers = _check_attackers(attackers)
        self.rng = np.random.default_rng(0)

    def begin_trial(self, rng: np.random.Generator) -> None:
        """Use ``rng`` for this trial's draws (only the ``random`` policy draws)."""
        self.rng = rng

    def actions(self, game, deciders) -> list[int]:
        """The policy's action for each decider, from its six HFO features."""
        policy = self.policy
        rng = self.rng
        obs = game.observation
        return [int(policy(obs(i), rng)) for i in deciders]


class TeamOffense:
    """A team of learners playing greedily (no exploration, no learning): attacker i is ``agents[i]``."""

    kind = "team"

    def __init__(self, agents, name: str = "team", meta: dict | None = None):
        agents = list(agents)
        if not agents:
            raise OffenseError(f"team {name!r} has no agents; a team needs 1-{MAX_ATTACKERS}")
        self.n_attackers = _check_attackers(len(agents))
        for i, ag in enumerate(agents):
            if not (callable(getattr(ag, "act", None)) and callable(getattr(getattr(ag, "rep", None), "encode", None))):
                raise OffenseError(f"team {name!r}: agent {i} is not a learner (needs .rep.encode(obs) and "
                                   ".act(state, explore=False))")
            if getattr(ag, "n_actions", N_BALL_ACTIONS) != N_BALL_ACTIONS:
                raise OffenseError(f"team {name!r}: agent {i} has {ag.n_actions} actions; an HFO attacker has "
                                   f"{N_BALL_ACTIONS} (SHOOT, PASS_NEAR, PASS_FAR, DRIBBLE)")
        self.agents = agents
        self.name = name
        self.meta = dict(meta or {})
        self._encoders = [ag.rep.encode for ag in agents]
        self._acts = [ag.act for ag in agents]

    def begin_trial(self, rng: np.random.Generator) -> None:
        """Greedy learners draw nothing; ``rng`` is accepted for the common interface."""

    def actions(self, game, deciders) -> list[int]:
        """Each decider's greedy action (``act(state, explore=False)``) on its encoded features."""
        enc = self._encoders
        acts = self._acts
        obs = game.observation
        return [int(acts[i](enc[i](obs(i)), explore=False)) for i in deciders]


def load_team_offense(path) -> TeamOffense:
    """A :class:`TeamOffense` from a team ``.npz``; OffenseError naming the file when it cannot be used."""
    from learners.persistence import load_team

    path = Path(path)
    if not path.is_file():
        raise OffenseError(f"offense team file {str(path)!r} does not exist; {_ALLOWED}")
    try:
        agents, meta = load_team(path)
    except (ValueError, OSError, KeyError, TypeError) as exc:
        reason = str(exc).removeprefix(f"{path}: ")
        raise OffenseError(f"offense team file {str(path)!r} cannot be used: {reason}") from None
    domain = (meta.get("config") or {}).get("domain", "hfo") if isinstance(meta, dict) else "hfo"
    if domain != "hfo":
        raise OffenseError(f"offense team file {str(path)!r} was trained on {domain!r}; the keeper harness "
                           "needs a team trained on 'hfo'")
    return TeamOffense(agents, name=path.name, meta=meta)


def make_offense(spec, attackers: int | None = None):
    """The offense for ``spec``: a policy name, a team ``.npz`` path, or an offense object (returned as is).

    attackers: the number of attackers for a policy offense (default 3, ``DEFAULT_ATTACKERS``); for a team it
    must be None or equal to the team's size.
    """
    if hasattr(spec, "actions") and hasattr(spec, "begin_trial") and hasattr(spec, "n_attackers"):
        offense = spec
    elif isinstance(spec, (str, os.PathLike)):
        text = os.fspath(spec)
        if isinstance(spec, str) and text in POLICIES:
            return PolicyOffense(text, DEFAULT_ATTACKERS if attackers is None else attackers)
        if not (text.endswith(".npz") or os.sep in text or os.path.exists(text)):
            raise OffenseError(f"unknown offense {text!r}; {_ALLOWED}")
        offense = load_team_offense(text)
    else:
        raise TypeError(f"offense must be a policy name, a team .npz path or an offense object, "
                        f"got {type(spec).__name__}")
    if attackers is not None and _check_attackers(attackers) != offense.n_attackers:
        raise OffenseError(f"offense {offense.name!r} has {offense.n_attackers} attackers, but attackers={attackers} "
                           "was asked; leave it out for a team (the team sets it)")
    return offense
