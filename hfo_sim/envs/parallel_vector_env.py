"""Batched PettingZoo-style environment: ``num_envs`` fields of the parallel HFO env stepped together.

``HFOParallelVectorEnv(num_envs=N, offense=3)``: every field is an
:class:`hfo_sim.envs.parallel_env.HFOParallelEnv` (same agents ``offense_0 ..``, masks,
rewards, starts and ends: see that module's docstring), and one ``step`` steps every field.

Convention: the parallel API's dicts keyed by agent, each value with a leading field axis
of length N (the layout of vectorised multi-agent simulators such as VMAS and JaxMARL),
and Gymnasium's vector-env rules for the rest:

| | |
|---|---|
| `reset(seed=None)` | `(observations, infos)`; `seed`: None, an int (field i gets `seed + i`) or N seeds |
| `step(actions)` | `actions[agent]`: N actions (0 SHOOT, 1 PASS_NEAR, 2 PASS_FAR, 3 DRIBBLE, 4 MOVE) |
| observations | `observations[agent] = {"observation": (N, 6) float64, "action_mask": (N, 5) int8}` |
| rewards, terminations, truncations | `dict[agent] -> (N,)` float64 / bool / bool |
| infos | `infos[agent] = {"status": (N,) str, "cycles": (N,) int64}` |
| autoreset | next step, as `AutoresetMode.NEXT_STEP`: the step after a field's trial ends resets that field (its actions are ignored; reward 0, not terminated, status `IN_GAME`) |
| agents | `agents` is always every agent: fields restart on their own |
| spaces | `observation_space(agent)` / `action_space(agent)`: batched (N fields); `single_observation_space(agent)` / `single_action_space(agent)`: one field's |

In a field where an agent cannot decide, its entry must be MOVE (4), unless
``illegal_action="move"`` (then any entry there is taken as MOVE). Field i plays exactly
the trials that ``HFOParallelEnv`` seeded with the same seed plays, whatever the other fields do;
with the compiled agent2d goalie the fields' engine steps run in one kernel call
(:func:`hfo_sim.game.step_games`). Recording (``record``) is not offered here.
"""

from __future__ import annotations

import numpy as np
from gymnasium import spaces

from hfo_sim.checks import check_int
from hfo_sim.constants import DEFAULT_ATTACKERS, FRAMES_PER_TRIAL, N_ACTIONS, UNTOUCHED_TIME
from hfo_sim.features import N_FEATURES

from .common import check_render_mode, field_seeds, make_games
from .parallel_env import HFOParallelEnv

__all__ = ["HFOParallelVectorEnv"]


class HFOParallelVectorEnv:
    """``num_envs`` :class:`HFOParallelEnv` fields stepped together; see the module docstring."""

    metadata = {"render_modes": [], "name": "hfo_v0_vector", "autoreset_mode": "next_step"}

    def __init__(self, num_envs: int = 1, offense: int = DEFAULT_ATTACKERS, keeper=None,
                 frames_per_trial: int = FRAMES_PER_TRIAL, untouched_time: int = UNTOUCHED_TIME, noise: bool = True,
                 offense_on_ball: bool = False, illegal_action: str = "raise", render_mode: str | None = None):
        self.num_envs = check_int("num_envs", num_envs, 1, type_error=ValueError)
        check_render_mode(render_mode, "HFOParallelVectorEnv does not render")
        self.render_mode = None
        games = make_games(self.num_envs, offense, keeper, frames_per_trial, untouched_time, noise, offense_on_ball)
        self.envs = [HFOParallelEnv(offense=offense, frames_per_trial=frames_per_trial, untouched_time=untouched_time,
                                    noise=noise, offense_on_ball=offense_on_ball, illegal_action=illegal_action,
                                    _game=g) for g in games]
        first = self.envs[0]
        self.possible_agents = list(first.possible_agents)
        self.agents = []
        n = self.num_envs
        self._single_obs = first.observation_space(self.possible_agents[0])
        self._single_act = first.action_space(self.possible_agents[0])
        self._obs_space = spaces.Dict({"observation": spaces.Box(-1.0, 1.0, (n, N_FEATURES), np.float64),
                                       "action_mask": spaces.MultiBinary((n, N_ACTIONS))})
        self._act_space = spaces.MultiDiscrete([N_ACTIONS] * n)
        self._autoreset = np.zeros(n, dtype=np.bool_)

    def observation_space(self, agent):
        return self._obs_space

    def action_space(self, agent):
        return self._act_space

    def single_observation_space(self, agent):
        return self._single_obs

    def single_action_space(self, agent):
        return self._single_act

    def reset(self, seed=None, options: dict | None = None):
        seeds = field_seeds(seed, self.num_envs)
        per_field = [env.reset(seed=s, options=options) for env, s in zip(self.envs, seeds)]
        self._autoreset[:] = False
        self.agents = list(self.possible_agents)
        obs = [o for o, _ in per_field]
        return self._stack_obs(obs), self._stack_infos([i for _, i in per_field])

    def step(self, actions: dict):
        from hfo_sim.game import step_games

        if not self.agents:
            raise RuntimeError("step() called before reset(); call reset()")
        if not isinstance(actions, dict):
            raise TypeError(f"actions must be a dict agent -> {self.num_envs} actions, got {type(actions).__name__}")
        per_agent = {}
        for agent, acts in actions.items():
            if agent not in self.possible_agents:
                raise ValueError(f"unknown agent {agent!r}; agents are {self.possible_agents}")
            a = np.asarray(acts)
            if a.shape != (self.num_envs,):
                raise ValueError(f"actions[{agent!r}] must have shape ({self.num_envs},), one action per field, "
                                 f"got shape {a.shape}")
            per_agent[agent] = a
        n = self.num_envs
        playing = [i for i in range(n) if not self._autoreset[i]]
        chosen = [self.envs[i]._chosen({agent: a[i] for agent, a in per_agent.items()}) for i in playing]
        results = step_games([self.envs[i].game for i in playing], chosen)
        out = [None] * n
        for i, result in zip(playing, results):
            out[i] = self.envs[i]._finish_step(*result)
        for i in range(n):
            if self._autoreset[i]:
                o, info = self.envs[i].reset()
                zeros = {a: 0.0 for a in self.possible_agents}
                false = {a: False for a in self.possible_agents}
                out[i] = (o, zeros, false, dict(false), info)
        obs = [o[0] for o in out]
        self._autoreset[:] = [not env.agents for env in self.envs]   # a field whose trial ended resets next step
        rewards = {a: np.array([o[1][a] for o in out], dtype=np.float64) for a in self.possible_agents}
        terms = {a: np.array([o[2][a] for o in out], dtype=np.bool_) for a in self.possible_agents}
        truncs = {a: np.array([o[3][a] for o in out], dtype=np.bool_) for a in self.possible_agents}
        return self._stack_obs(obs), rewards, terms, truncs, self._stack_infos([o[4] for o in out])

    def _stack_obs(self, obs: list) -> dict:
        return {a: {"observation": np.stack([o[a]["observation"] for o in obs]),
                    "action_mask": np.stack([o[a]["action_mask"] for o in obs])} for a in self.possible_agents}

    def _stack_infos(self, infos: list) -> dict:
        return {a: {"status": np.array([i[a]["status"] for i in infos]),
                    "cycles": np.array([i[a]["cycles"] for i in infos], dtype=np.int64)} for a in self.possible_agents}

    def render(self):
        return None

    def close(self):
        for env in self.envs:
            env.close()
