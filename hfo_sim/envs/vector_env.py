"""Gymnasium vector environment: ``num_envs`` fields of ``hfo_sim/HFO-v0`` stepped together by the engine.

``gymnasium.make_vec("hfo_sim/HFO-v0", num_envs=N)`` (after ``import hfo_sim``; the
registration's ``vector_entry_point``, so ``vectorization_mode="vector_entry_point"`` or no
mode gives this class; ``"sync"`` gives Gymnasium's ``SyncVectorEnv`` of :class:`HFOEnv`).

| | |
|---|---|
| Action Space | `MultiDiscrete([4] * N)`: one ball action of attacker 0 per field (0 SHOOT, 1 PASS_NEAR, 2 PASS_FAR, 3 DRIBBLE) |
| Observation Space | `Box(-1.0, 1.0, (N, 6), float64)`: each field's six HFO features of attacker 0 |
| Rewards | per field, as :class:`hfo_sim.envs.gym_env.HFOEnv`: +1 GOAL, -1 CAPTURED_BY_DEFENSE or OUT_OF_BOUNDS, 0 otherwise |
| Autoreset | `AutoresetMode.NEXT_STEP`, as Gymnasium's `SyncVectorEnv`: the step after a field's episode ends resets that field (its action is ignored, reward 0) |

Field i is an :class:`HFOEnv` (same arguments, same spaces, rewards, starts and ends: see
that module's docstring). With the compiled agent2d goalie (``keeper=None`` or
``"agent2d"``) the fields' games live in one engine batch (:meth:`hfo_sim.game.HFOGame.many`)
and every round of decisions is one kernel call for all fields that play
(:func:`hfo_sim.game.step_games`), resets included. A keeper written in Python
(a name or spec such as ``"line"``, one instance made per field) makes each field step on
its own.

Determinism, as ``SyncVectorEnv``: ``reset(seed=s)`` seeds field i with ``s + i`` (or
``seed`` may be a list of N seeds), and field i then plays exactly the episodes that
``HFOEnv`` seeded with the same seed plays, whatever the other fields do.

``infos``: Gymnasium's vector convention, ``infos["status"]`` and ``infos["cycles"]``
arrays with the masks ``infos["_status"]``, ``infos["_cycles"]``. Recording (``record``)
is not offered here: record with a single :class:`HFOEnv`.
"""

from __future__ import annotations

import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from hfo_sim.checks import check_int
from hfo_sim.constants import FRAMES_PER_TRIAL, N_BALL_ACTIONS, UNTOUCHED_TIME
from hfo_sim.features import N_FEATURES

from hfo_sim.steps import drive_together

from .common import check_render_mode, field_seeds, make_games
from .gym_env import HFOEnv

__all__ = ["HFOVectorEnv"]


class HFOVectorEnv(VectorEnv):
    """``num_envs`` :class:`HFOEnv` fields whose engine steps run together; see the module docstring."""

    metadata = {"render_modes": [], "render_fps": 10, "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(self, num_envs: int = 1, offense: int = 1, keeper=None, teammate_policy: str = "scripted",
                 frames_per_trial: int = FRAMES_PER_TRIAL, untouched_time: int = UNTOUCHED_TIME, noise: bool = True,
                 offense_on_ball: bool = False, render_mode: str | None = None):
        self.num_envs = check_int("num_envs", num_envs, 1, type_error=ValueError)
        check_render_mode(render_mode, "HFOVectorEnv does not render")
        self.render_mode = None
        games = make_games(self.num_envs, offense, keeper, frames_per_trial, untouched_time, noise, offense_on_ball)
        self.envs = [HFOEnv(offense=offense, teammate_policy=teammate_policy, frames_per_trial=frames_per_trial,
                            untouched_time=untouched_time, noise=noise, offense_on_ball=offense_on_ball, _game=g)
                     for g in games]
        self.single_observation_space = spaces.Box(-1.0, 1.0, (N_FEATURES,), np.float64)
        self.single_action_space = spaces.Discrete(N_BALL_ACTIONS)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self._autoreset = np.zeros(self.num_envs, dtype=np.bool_)
        self._obs = np.zeros((self.num_envs, N_FEATURES), dtype=np.float64)

    def reset(self, *, seed=None, options: dict | None = None):
        """Reset every field, or with ``options={"reset_mask": mask}`` (a bool array of N) those marked."""
        seeds = field_seeds(seed, self.num_envs)
        options = dict(options or {})
        mask = options.pop("reset_mask", None)
        if mask is None:
            mask = np.ones(self.num_envs, dtype=np.bool_)
        elif not (isinstance(mask, np.ndarray) and mask.dtype == np.bool_ and mask.shape == (self.num_envs,)
                  and mask.any()):
            raise ValueError(f"options['reset_mask'] must be a bool numpy array of shape ({self.num_envs},) with a "
                             f"True entry, got {mask!r}")
        infos = {}
        fields = [i for i in range(self.num_envs) if mask[i]]
        self._play({i: self.envs[i]._reset_steps(seeds[i]) for i in fields})
        for i in fields:
            self._obs[i], info = self.envs[i]._reset_result()
            infos = self._add_info(infos, info, i)
        self._autoreset[mask] = False
        return self._obs.copy(), infos

    def step(self, actions):
        actions = np.asarray(actions)
        if actions.shape != (self.num_envs,):
            raise ValueError(f"actions must have shape ({self.num_envs},), one ball action per field, "
                             f"got shape {actions.shape}")
        n = self.num_envs
        obs = np.empty((n, N_FEATURES), dtype=np.float64)
        rewards = np.zeros(n, dtype=np.float64)
        terminations = np.zeros(n, dtype=np.bool_)
        truncations = np.zeros(n, dtype=np.bool_)
        env_infos = [None] * n
        resetting = [i for i in range(n) if self._autoreset[i]]
        playing = [i for i in range(n) if not self._autoreset[i]]
        steps = {i: self.envs[i]._plays(self.envs[i]._checked(actions[i])) for i in playing}
        steps.update({i: self.envs[i]._reset_steps() for i in resetting})
        ends = self._play(steps)
        for i in resetting:
            obs[i], env_infos[i] = self.envs[i]._reset_result()
        for i in playing:
            obs[i], rewards[i], terminations[i], truncations[i], env_infos[i] = \
                self.envs[i]._finish_step(*ends[i])
        infos = {}
        for i in range(n):
            infos = self._add_info(infos, env_infos[i], i)
        self._autoreset = np.logical_or(terminations, truncations)
        self._obs[:] = obs
        return obs, rewards, terminations, truncations, infos

    def _play(self, steps: dict) -> dict:
        """Run each field's steps generator (HFOEnv._plays, _reset_steps) to its end, every round of
        their engine steps in one call (:func:`hfo_sim.game.step_games`); field -> its return."""
        from hfo_sim.game import step_games

        return drive_together(steps, {i: self.envs[i].game for i in steps}, step_games)

    def render(self):
        return None

    def close_extras(self, **kwargs):
        for env in self.envs:
            env.close()
