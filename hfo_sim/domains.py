"""The registry of domains: one declarative entry per domain and its experiment protocol.

Every consumer reads a domain's facts here and nowhere else: the runner (core, representation,
learner, exploration, tie order, advising parameters, metrics), ``hfo_sim.train`` (the
protocol's defaults, the domain's command-line settings, the asking conditions), the report
(metric labels, units, ranges, statistics) and the recorder (the recording track and the
success status). Adding a domain is one file with its core plus one :func:`register` call
(``tests/chain_domain.py`` is a complete example).

The values are the PSAF paper's protocols (docs/protocols.md), its learners
(docs/learners.md) and advising parameters (docs/advising.md); for HFO also the reference
implementation's exploration, tie order and asking conditions; the domain facts are in
docs/hfo.md and docs/grid.md.

This module is data: it imports no learner or strategy, and names each core by its import path
(loaded by :meth:`Domain.core_class` on first use, so the HFO engine loads only when a game is
made); it reads the grid modules' own defaults (sizes, limits, success statuses, names) so that
each of those facts stays in its core.
"""

from __future__ import annotations

import importlib
import math
from dataclasses import dataclass, field
from types import MappingProxyType

from hfo_sim.constants import DEFAULT_ATTACKERS, FRAMES_PER_TRIAL, MAX_ATTACKERS, MIN_ATTACKERS, Action, Status
from hfo_sim.grid import predator_prey, spread

__all__ = ["Domain", "Metric", "Protocol", "Setting", "ASK_CONDITIONS", "MEASURES", "BLOCK_MEASURES", "PAPER_LEARNING",
           "register", "unregister", "get", "names", "make_domain", "representation_spec", "domain_setting",
           "metric_range", "HFO_REFERENCE_EXPLORE", "HFO_REFERENCE_TIE_ORDER"]

#: How a metric is measured over a set of episodes (docs/protocols.md, "Metrics").
MEASURES = ("success_percentage", "success_cycles", "episode_cycles", "discounted_reward")
#: The asking conditions a domain may have: the reference HFO implementation's, or none (docs/advising.md).
ASK_CONDITIONS = ("reference", "none")
#: The measures a protocol may take over blocks of training episodes (``eval_episodes = 0``).
BLOCK_MEASURES = frozenset({"episode_cycles"})
#: The paper's learning parameters, the same in its three domains (docs/learners.md).
PAPER_LEARNING = MappingProxyType({"alpha": 0.1, "gamma": 0.9, "lam": 0.9, "epsilon": 0.1})

#: The reference HFO agent's exploratory pick, in action order SHOOT, PASS_NEAR, PASS_FAR, DRIBBLE:
#: SHOOT 1/3, DRIBBLE 1/3, the passes 1/6 each (docs/learners.md, "Exploration and ties").
HFO_REFERENCE_EXPLORE = tuple({Action.SHOOT: 1 / 3, Action.PASS_NEAR: 1 / 6, Action.PASS_FAR: 1 / 6,
                               Action.DRIBBLE: 1 / 3}[a] for a in (Action.SHOOT, Action.PASS_NEAR,
                                                                    Action.PASS_FAR, Action.DRIBBLE))
#: The reference HFO agent's evaluation tie order: SHOOT, DRIBBLE, PASS_FAR, PASS_NEAR.
HFO_REFERENCE_TIE_ORDER = tuple(int(a) for a in (Action.SHOOT, Action.DRIBBLE, Action.PASS_FAR, Action.PASS_NEAR))


@dataclass(frozen=True)
class Metric:
    """One evaluation metric of a domain.

    ``measure`` (one of :data:`MEASURES`) says how it is computed; ``low``/``high`` are the
    values it can take (``high="episode_limit"``: the run's episode limit), the report clips
    confidence bands to them; ``statistic`` is the per-run summary of the report: ``"auc"``
    (trapezoid rule) or ``"pointmean"`` (the mean over the points that have a value, for a
    metric that is NaN where nothing succeeded).
    """

    name: str
    label: str
    unit: str
    measure: str
    higher_is_better: bool = True
    low: float = -math.inf
    high: float | str = math.inf
    statistic: str = "auc"

    def __post_init__(self):
        if self.measure not in MEASURES:
            raise ValueError(f"metric {self.name!r}: measure must be one of {', '.join(MEASURES)}, "
                             f"got {self.measure!r}")
        if self.statistic not in ("auc", "pointmean"):
            raise ValueError(f"metric {self.name!r}: statistic must be 'auc' or 'pointmean', got {self.statistic!r}")


@dataclass(frozen=True)
class Setting:
    """A core option that ``hfo_sim.train`` sets with a flag of its own (the episode limit has
    ``--max-steps`` for every domain): the flag, the option, the allowed range, the help text."""

    flag: str
    option: str
    low: int
    high: int
    help: str

    @property
    def dest(self) -> str:
        return self.flag.lstrip("-").replace("-", "_")


@dataclass(frozen=True)
class Protocol:
    """The paper's experiment protocol of a domain: training episodes, evaluation period and size
    (``eval_episodes = 0``: the metric over blocks of ``eval_every`` training episodes), runs,
    budgets, and the core options every run of the protocol states (stored in its configuration)."""

    episodes: int
    eval_every: int
    eval_episodes: int
    runs: int
    budgets: tuple
    domain_options: MappingProxyType = field(default_factory=lambda: MappingProxyType({}))


@dataclass(frozen=True)
class Domain:
    """Everything the toolkit knows of one domain (see the module docstring).

    core: the core class or its import path ``"module:Class"`` (the domain contract of
    docs/architecture.md); its constructor takes ``seed=`` and the options.
    label: the name in prose ("HFO"); description: one line for ``--help``.
    defaults: the core's defaults of the options a run may change (``domain_options`` store an
    option only when it differs, so no flag and a flag at its default are one configuration).
    episode_limit: the option holding the episode limit (``--max-steps``), in ``defaults``.
    settings: the domain's own command-line options (:class:`Setting`).
    representation: the learners' representation spec (``learners.make_representation``).
    learner: ``"sarsa"`` or ``"q"``; learning: alpha, gamma, lam, epsilon.
    explore: the default exploratory pick; explore_probs: the picks by name (None: uniform);
    tie_order: the evaluation tie order (None: action order).
    v_a, v_b: the advising parameters; ask_conditions: ``"reference"`` (ask only after the
    first finished episode and once per state per episode) or ``"none"``.
    metrics: the evaluation metrics, the protocol's primary one first; success: the status
    name of a successful episode (GP, TG, recordings in mode ``goals``).
    recording: the recording track (``"hfo"`` or ``"grid"``); recorded_episode_bytes: the
    measured size of one recorded successful episode, for ``train``'s size warning (None: unknown).
    """

    name: str
    core: object
    label: str
    description: str
    defaults: MappingProxyType
    episode_limit: str
    representation: MappingProxyType
    learner: str
    protocol: Protocol
    metrics: tuple
    success: str
    v_a: float
    v_b: float
    settings: tuple = ()
    learning: MappingProxyType = field(default_factory=lambda: PAPER_LEARNING)
    explore: str = "uniform"
    explore_probs: MappingProxyType = field(default_factory=lambda: MappingProxyType({"uniform": None}))
    tie_order: tuple | None = None
    ask_conditions: str = "none"
    recording: str = "grid"
    recorded_episode_bytes: int | None = None

    def __post_init__(self):
        for name in ("defaults", "representation", "learning", "explore_probs"):
            object.__setattr__(self, name, MappingProxyType(dict(getattr(self, name))))
        if not self.metrics:
            raise ValueError(f"domain {self.name!r} needs at least one metric")
        if self.episode_limit not in self.defaults:
            raise ValueError(f"domain {self.name!r}: the episode limit option {self.episode_limit!r} "
                             "must be one of its defaults")
        if self.explore not in self.explore_probs:
            raise ValueError(f"domain {self.name!r}: explore {self.explore!r} is not one of its explore_probs")
        if self.ask_conditions not in ASK_CONDITIONS:
            raise ValueError(f"domain {self.name!r}: ask_conditions must be one of {', '.join(ASK_CONDITIONS)}")

    # -- the core --------------------------------------------------------------------------------
    def core_class(self):
        """The core class (imported on first use when given as ``"module:Class"``)."""
        if isinstance(self.core, str):
            module, _, attr = self.core.partition(":")
            return getattr(importlib.import_module(module), attr)
        return self.core

    def make_core(self, seed: int | None = None, **options):
        """A fresh core; ``options`` go to its constructor (e.g. ``offense=3``, ``size=10``)."""
        return self.core_class()(seed=seed, **options)

    def make_cores(self, n: int, **options):
        """``n`` cores that step together (the core class's ``many(n, **options)`` and ``step_many``), or
        None when the core class has no such pair: then its episodes are played one at a time."""
        cls = self.core_class()
        if not (callable(getattr(cls, "many", None)) and callable(getattr(cls, "step_many", None))):
            return None
        return cls.many(n, **options)

    def setting(self, domain_options, name: str):
        """The value of core option ``name`` in a run: from its ``domain_options`` pairs, else the default."""
        return dict(domain_options).get(name, self.defaults.get(name))

    # -- metrics ---------------------------------------------------------------------------------
    @property
    def metric_names(self) -> tuple:
        return tuple(m.name for m in self.metrics)

    @property
    def primary_metric(self) -> str:
        return self.metrics[0].name

    def metric(self, name: str) -> Metric | None:
        return next((m for m in self.metrics if m.name == name), None)

    def allows_block_evaluation(self) -> bool:
        """Whether every metric can be measured over blocks of training episodes (``eval_episodes = 0``)."""
        return all(m.measure in BLOCK_MEASURES for m in self.metrics)

    def metric_range(self, name: str, domain_options=()) -> tuple[float, float]:
        """The values metric ``name`` can take in a run with ``domain_options``."""
        m = self.metric(name)
        if m is None:
            return -math.inf, math.inf
        high = self.setting(domain_options, self.episode_limit) if m.high == "episode_limit" else m.high
        return float(m.low), float(high)


_REGISTRY: dict[str, Domain] = {}


def register(domain: Domain) -> Domain:
    """Add ``domain`` to the registry (its name must be new); returns it."""
    if not isinstance(domain, Domain):
        raise TypeError(f"register() takes a Domain, got {type(domain).__name__}")
    if domain.name in _REGISTRY:
        raise ValueError(f"domain {domain.name!r} is already registered")
    _REGISTRY[domain.name] = domain
    return domain


def unregister(name: str) -> None:
    """Remove a registered domain (tests that add one)."""
    _REGISTRY.pop(name, None)


def names() -> tuple[str, ...]:
    """The registered domain names, in registration order."""
    return tuple(_REGISTRY)


def get(name: str) -> Domain:
    """The registered domain ``name``; ValueError naming the allowed ones otherwise."""
    try:
        return _REGISTRY[name]
    except (KeyError, TypeError):
        raise ValueError(f"unknown domain {name!r}; allowed: {', '.join(_REGISTRY)}") from None


def make_domain(name: str, seed: int | None = None, **options):
    """A fresh core of domain ``name``; ``options`` go to its constructor."""
    return get(name).make_core(seed, **options)


def representation_spec(name: str) -> dict:
    """The plain-dict representation spec of domain ``name`` (see ``learners.make_representation``)."""
    return dict(get(name).representation)


def domain_setting(domain: str, domain_options, name: str):
    """The value of core option ``name`` of a run of ``domain`` (see :meth:`Domain.setting`)."""
    return get(domain).setting(domain_options, name)


def metric_range(domain: str, metric: str, domain_options=()) -> tuple[float, float]:
    """The values ``metric`` can take (see :meth:`Domain.metric_range`); unbounded for an unknown domain."""
    if domain not in _REGISTRY:
        return -math.inf, math.inf
    return _REGISTRY[domain].metric_range(metric, domain_options)


# --------------------------------------------------------------------------- the paper's domains
_GOAL = Status.GOAL.name

register(Domain(
    name="hfo",
    core="hfo_sim.game:HFOGame",
    label="HFO",
    description="3 attackers v the keeper (docs/hfo.md)",
    defaults={"offense": DEFAULT_ATTACKERS, "frames_per_trial": FRAMES_PER_TRIAL},
    episode_limit="frames_per_trial",
    settings=(Setting("--attackers", "offense", MIN_ATTACKERS, MAX_ATTACKERS,
                      f"HFO: attackers against the keeper, {MIN_ATTACKERS} to {MAX_ATTACKERS} "
                      f"(default: {DEFAULT_ATTACKERS})"),),
    representation={"kind": "one_d_tiles"},
    learner="sarsa",
    protocol=Protocol(episodes=10_000, eval_every=20, eval_episodes=100, runs=50, budgets=(math.inf, 150, 50)),
    metrics=(Metric("gp", "GP: goal percentage (%)", "%", "success_percentage", low=0.0, high=100.0),
             Metric("tg", "TG: cycles to goal", "cycles", "success_cycles", higher_is_better=False, low=0.0,
                    high="episode_limit", statistic="pointmean")),
    success=_GOAL,
    v_a=0.5, v_b=1.5,
    explore="reference",
    explore_probs={"uniform": None, "reference": HFO_REFERENCE_EXPLORE},
    tie_order=HFO_REFERENCE_TIE_ORDER,
    ask_conditions="reference",
    recording="hfo",
    recorded_episode_bytes=27_000,       # measured: one recorded goal episode (about 63 cycles)
))

register(Domain(
    name=predator_prey.PredatorPreyCore.name,
    core="hfo_sim.grid.predator_prey:PredatorPreyCore",
    label="Predator-Prey",
    description="4 predators chase a prey on a torus (docs/grid.md)",
    defaults={"size": predator_prey.DEFAULT_SIZE, "max_steps": predator_prey.DEFAULT_MAX_STEPS},
    episode_limit="max_steps",
    settings=(Setting("--grid-size", "size", predator_prey.MIN_SIZE, predator_prey.MAX_SIZE,
                      f"Predator-Prey: N of the N x N torus, {predator_prey.MIN_SIZE} to {predator_prey.MAX_SIZE} "
                      f"(default: {predator_prey.DEFAULT_SIZE}; 10 gives the learners no capture to learn from, "
                      "docs/grid.md)"),),
    representation={"kind": "tile_coding", "n_tilings": 8, "tile_width": 0.5, "low": -1.0, "high": 1.0},
    learner="q",
    # the 5 x 5 torus is stated in every configuration: the paper does not give N (docs/grid.md)
    protocol=Protocol(episodes=10_000, eval_every=100, eval_episodes=0, runs=100, budgets=(math.inf, 2500, 1800),
                      domain_options=MappingProxyType({"size": predator_prey.DEFAULT_SIZE})),
    metrics=(Metric("tg", "TG: steps to capture", "steps", "episode_cycles", higher_is_better=False, low=0.0,
                    high="episode_limit"),),
    success=predator_prey.SUCCESS,
    v_a=0.2, v_b=1.0,
))

register(Domain(
    name=spread.SpreadCore.name,
    core="hfo_sim.grid.spread:SpreadCore",
    label="Spread",
    description="2 agents cover 2 landmarks (docs/grid.md)",
    defaults={"max_steps": spread.DEFAULT_MAX_STEPS},
    episode_limit="max_steps",
    representation={"kind": "tabular", "scale": spread.DEFAULT_SIZE},
    learner="sarsa",
    protocol=Protocol(episodes=50_000, eval_every=100, eval_episodes=100, runs=1000, budgets=(math.inf, 3000, 1500)),
    metrics=(Metric("ars", "ARS: average discounted reward per step", "reward", "discounted_reward", low=-1.0,
                    high=1.0),),
    success=spread.SUCCESS,
    v_a=1.0, v_b=0.5,
))
