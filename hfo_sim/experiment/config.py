"""Experiment configurations: what one run depends on except its seed.

A :class:`RunConfig` is the domain, the advising method, the budget (``b_ask = b_give``), the
protocol (training episodes, evaluation period and size) and the learner and advising
parameters. :func:`protocol_config` fills one from the domain's registry entry
(:mod:`hfo_sim.domains`, docs/protocols.md), which holds every default; ``hfo_sim.train``
starts from it.
"""

from __future__ import annotations

import dataclasses
import json
import math
import zlib
from dataclasses import dataclass, field

from advising import SELECTIONS, STRATEGIES
from hfo_sim import domains

#: The advising methods, in the report's order (advising's own names).
METHODS = tuple(STRATEGIES)
#: The learners a configuration may name, by the ``learners`` class each stands for.
LEARNERS = {"sarsa": "SarsaLambda", "q": "QLambda"}
#: The domain a configuration has when none is named.
DEFAULT_DOMAIN = "hfo"
_DEFAULT = domains.get(DEFAULT_DOMAIN)


@dataclass(frozen=True)
class RunConfig:
    """One configuration of a sweep (a run adds only its seed and index).

    budget: ``b_ask = b_give`` per agent, an int >= 0 or ``math.inf``.
    alpha in (0, 1], gamma, lam, epsilon in [0, 1]; v_a, v_b > 0.
    """

    domain: str = DEFAULT_DOMAIN
    method: str = METHODS[0]
    budget: float = math.inf
    episodes: int = _DEFAULT.protocol.episodes
    eval_every: int = _DEFAULT.protocol.eval_every
    eval_episodes: int = _DEFAULT.protocol.eval_episodes
    learner: str = _DEFAULT.learner
    alpha: float = _DEFAULT.learning["alpha"]
    gamma: float = _DEFAULT.learning["gamma"]
    lam: float = _DEFAULT.learning["lam"]
    epsilon: float = _DEFAULT.learning["epsilon"]
    v_a: float = _DEFAULT.v_a
    v_b: float = _DEFAULT.v_b
    explore: str = "uniform"            # a key of the domain's explore_probs (HFO: also "reference")
    selection: str = SELECTIONS[0]      # PSAF's Γ: "random" (the paper's) or "confident"
    ask_after_first_episode: bool = False
    ask_once_per_state: bool = False
    domain_options: tuple = field(default=())   # sorted (name, value) pairs passed to the domain

    @property
    def config_id(self) -> str:
        """A readable, file-system-safe name, unique within a sweep: ``psaf_b150``, ``multi-iql_binf``."""
        return f"{self.method}_b{budget_str(self.budget)}"

    def to_dict(self) -> dict:
        d = dataclasses.asdict(self)
        d["budget"] = budget_str(self.budget)
        d["domain_options"] = [list(p) for p in self.domain_options]
        return d

    @classmethod
    def from_dict(cls, d: dict) -> "RunConfig":
        d = dict(d)
        d["budget"] = parse_budget(d["budget"])
        d["domain_options"] = tuple(tuple(p) for p in d.get("domain_options", ()))
        return cls(**d)

    def stable_hash(self) -> int:
        """A 32-bit hash of the configuration that is the same in every process and on every run."""
        return zlib.crc32(json.dumps(self.to_dict(), sort_keys=True).encode())


def budget_str(budget: float) -> str:
    """A budget as configurations, file names and labels write it: ``"inf"`` or the integer."""
    return "inf" if budget == math.inf else str(int(budget))


def protocol_config(domain: str, **overrides) -> RunConfig:
    """The configuration of the paper's protocol for ``domain`` (its registry entry), with ``overrides``.

    ``domain_options`` in ``overrides`` (a mapping) add to the protocol's own.
    """
    d = domains.get(domain)
    p = d.protocol
    reference = d.ask_conditions == "reference"
    values = dict(domain=domain, episodes=p.episodes, eval_every=p.eval_every, eval_episodes=p.eval_episodes,
                  learner=d.learner, **d.learning, v_a=d.v_a, v_b=d.v_b, explore=d.explore,
                  ask_after_first_episode=reference, ask_once_per_state=reference)
    options = {**p.domain_options, **dict(overrides.pop("domain_options", {}))}
    values.update(overrides)
    return RunConfig(**values, domain_options=tuple(sorted(options.items())))


def parse_budget(text) -> float:
    """``"inf"`` or a non-negative integer; anything else raises ValueError saying what is allowed."""
    if isinstance(text, (int, float)) and not isinstance(text, bool):
        value = float(text)
    else:
        s = str(text).strip().lower()
        if s in ("inf", "infinity", "unlimited"):
            return math.inf
        try:
            value = float(int(s))
        except ValueError:
            raise ValueError(f"budget {text!r} is not allowed; use a non-negative integer or 'inf'") from None
    if value == math.inf:
        return math.inf
    if value < 0 or value != int(value):
        raise ValueError(f"budget {text!r} is not allowed; use a non-negative integer or 'inf'")
    return int(value)
