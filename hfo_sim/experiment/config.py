"""Experiment configurations and the paper's protocol defaults per domain.

A :class:`RunConfig` is everything one run depends on except its seed: the
domain, the advising method, the budget (``b_ask = b_give``), the protocol
(training episodes, evaluation period and size) and the learner and advising
parameters. ``PROTOCOLS`` holds the paper's defaults (SPEC section 7 and the
PSAF paper's experiment sections); the CLI starts from them.
"""

from __future__ import annotations

import dataclasses
import json
import math
import zlib
from dataclasses import dataclass, field

from hfo_sim.grid import predator_prey, spread

METHODS = ("psaf", "adhoctd", "adhoctd-q", "multi-iql")
DOMAINS = ("hfo", "predator-prey", "spread")
LEARNERS = ("sarsa", "q")

#: Per domain: the paper's protocol and learner. ``metric`` is the evaluation
#: metric the curves and AUCs use; ``eval_episodes = 0`` means the metric is
#: averaged over blocks of ``eval_every`` training episodes (Predator-Prey).
#: ``domain_options`` are the protocol's domain settings. Predator-Prey runs on a
#: 5 x 5 torus, not SPEC's 10 x 10 (the paper does not state N): on 10 x 10 untrained
#: predators never capture the fleeing prey (0 of 60 episodes), so Q(λ) never sees a
#: reward; on 5 x 5 they do, and learn (docs/predator_prey_study.md).
PROTOCOLS: dict[str, dict] = {
    "hfo": dict(episodes=10_000, eval_every=20, eval_episodes=100, runs=50,
                budgets=(math.inf, 150, 50), learner="sarsa", metric="gp",
                metrics=("gp", "tg"), v_a=0.5, v_b=1.5, explore="reference"),
    "predator-prey": dict(episodes=10_000, eval_every=100, eval_episodes=0, runs=100,
                          budgets=(math.inf, 2500, 1800), learner="q", metric="tg",
                          metrics=("tg",), v_a=0.2, v_b=1.0, explore="uniform",
                          domain_options={"size": predator_prey.DEFAULT_SIZE}),
    "spread": dict(episodes=50_000, eval_every=100, eval_episodes=100, runs=1000,
                   budgets=(math.inf, 3000, 1500), learner="sarsa", metric="ars",
                   metrics=("ars",), v_a=1.0, v_b=0.5, explore="uniform"),
}

#: Whether a larger value of the metric is better (for the report's wording).
HIGHER_IS_BETTER = {"gp": True, "tg": False, "ars": True}

#: Per domain, the settings a run uses when its ``domain_options`` do not name them (the domain
#: cores' defaults). ``hfo_sim.train`` stores an option only when it differs from these (or the
#: protocol names it), so ``--attackers 3`` and no flag are one configuration with one seed.
DOMAIN_DEFAULTS: dict[str, dict] = {
    "hfo": {"offense": 3, "frames_per_trial": 200},
    "predator-prey": {"size": predator_prey.DEFAULT_SIZE, "max_steps": predator_prey.DEFAULT_MAX_STEPS},
    "spread": {"max_steps": spread.DEFAULT_MAX_STEPS},
}
#: The option holding each domain's episode limit (HFO in cycles, the grids in steps).
EPISODE_LIMIT_OPTION = {"hfo": "frames_per_trial", "predator-prey": "max_steps", "spread": "max_steps"}


def domain_setting(domain: str, domain_options, name: str):
    """The value of domain setting ``name`` of a run: from its ``domain_options`` pairs, else the default."""
    return dict(domain_options).get(name, DOMAIN_DEFAULTS[domain].get(name))


def metric_range(domain: str, metric: str, domain_options=()) -> tuple[float, float]:
    """The values a metric can take: GP [0, 100] %, TG [0, the episode limit] cycles or steps,
    ARS [-1, 1] (a mean of discounted rewards in {-1, 0, 1}). Confidence bands are clipped to it."""
    if metric == "gp":
        return 0.0, 100.0
    if metric == "tg":
        return 0.0, float(domain_setting(domain, domain_options, EPISODE_LIMIT_OPTION[domain]))
    if metric == "ars":
        return -1.0, 1.0
    return -math.inf, math.inf


@dataclass(frozen=True)
class RunConfig:
    """One configuration of a sweep (a run adds only its seed and index).

    budget: ``b_ask = b_give`` per agent, an int >= 0 or ``math.inf``.
    alpha in (0, 1], gamma, lam, epsilon in [0, 1]; v_a, v_b > 0.
    """

    domain: str = "hfo"
    method: str = "psaf"
    budget: float = math.inf
    episodes: int = 10_000
    eval_every: int = 20
    eval_episodes: int = 100
    learner: str = "sarsa"
    alpha: float = 0.1
    gamma: float = 0.9
    lam: float = 0.9
    epsilon: float = 0.1
    v_a: float = 0.5
    v_b: float = 1.5
    explore: str = "uniform"            # "uniform" or "reference" (HFO's SHOOT/DRIBBLE-heavy pick)
    selection: str = "random"           # PSAF's Γ: "random" or "confident"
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
    return "inf" if budget == math.inf else str(int(budget))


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
