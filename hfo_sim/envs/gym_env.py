"""Gymnasium environment: one learning attacker against the goalkeeper in Half Field Offense.

Registered as ``hfo_sim/HFO-v0`` (``gymnasium.make("hfo_sim/HFO-v0", offense=2)``).

| | |
|---|---|
| Action Space | `Discrete(4)`: 0 SHOOT, 1 PASS_NEAR, 2 PASS_FAR, 3 DRIBBLE |
| Observation Space | `Box(-1.0, 1.0, (6,), float64)`: the six HFO features of attacker 0 |
| Rewards | +1 GOAL, -1 CAPTURED_BY_DEFENSE or OUT_OF_BOUNDS, 0 otherwise (at the end) |
| import | `gymnasium.make("hfo_sim/HFO-v0")` (after `import hfo_sim`) |

## Description

Half Field Offense (Hausknecht et al., 2016) on the simulator of
:class:`hfo_sim.game.HFOGame`: ``offense`` attackers (1 to 4) try to score on
the goal at x = +52.5 m against a goalkeeper. Attacker 0 is the learner; the
other attackers (if any) play the scripted ball policy named by
``teammate_policy`` (a key of :data:`hfo_sim.policies.POLICIES`, default
``"scripted"``) whenever they can kick. Off the ball every attacker plays the
automatic MOVE behaviour. As in the HFO platform, the learner decides only when
it can kick: one ``step`` is one decision (a macro-action) followed by as many
100 ms cycles as it takes until attacker 0 can kick again or the trial ends.

## Action Space

``Discrete(4)``: the ball actions of :class:`hfo_sim.constants.Action`:

| num | action    |
|-----|-----------|
| 0   | SHOOT     |
| 1   | PASS_NEAR |
| 2   | PASS_FAR  |
| 3   | DRIBBLE   |

## Observation Space

``Box(-1, 1, (6,), float64)``: the six HFO features of attacker 0
(:mod:`hfo_sim.features`): able_to_kick, goal_centre_proximity,
goal_centre_angle, goal_opening_angle, teammate1 (nearest) and teammate2
(farthest) goal opening angle. A missing teammate's value is -1.

## Rewards

Shared by the team, given at the end of the trial: +1 GOAL, -1
CAPTURED_BY_DEFENSE, -1 OUT_OF_BOUNDS, 0 OUT_OF_TIME; 0 at every other step.

## Starting State

The HFO trial reset (docs/hfo.md, "A trial"): the ball uniform in x in [0, 10.5],
y in [-27.2, 27.2], the attackers spread around it, the keeper at the goal
centre; then MOVE cycles (and the teammates' decisions) run until attacker 0
can kick. If the trial ends before that (a teammate scores, loses the ball, or
time runs out), the environment silently resets again with the next trial seed
drawn from its generator (so ``reset`` always returns a state where attacker 0
can kick).

## Episode End

- Termination: GOAL, CAPTURED_BY_DEFENSE (the keeper catches or holds the ball),
  OUT_OF_BOUNDS (the ball leaves the attacking half anywhere but the goal).
- Truncation: OUT_OF_TIME (more than ``frames_per_trial`` cycles, or nobody
  touched the ball for ``untouched_time`` cycles).

## Info

``info["status"]``: the :class:`hfo_sim.constants.Status` name; ``info["cycles"]``:
cycles simulated by this ``step`` (by ``reset``: cycles run up to the first decision).

## Arguments

``offense`` (1-4, default 1), ``teammate_policy`` (default ``"scripted"``),
and, passed to :class:`HFOGame`: ``keeper`` (a keeper object, or a name or spec as on the command
line: ``"agent2d"``, ``"line"``, ``"static"``, ``"path/to/file.py:ClassName"``), ``frames_per_trial`` (200),
``untouched_time`` (100), ``noise`` (True: the server's noise, as HFO runs it),
``offense_on_ball`` (False). ``render_mode``: only ``None`` (no rendering).
``record``: a path; every episode (``record_mode="all"``) or only the goals
(``record_mode="goals"``) is written to that rerun ``.rrd`` file
(:class:`hfo_sim.recording.EpisodeRecorder`, labels ``env``, ``offense``,
``teammate_policy``, ``episode``); the file is complete after ``close()``.
Trials that end before attacker 0 can kick (skipped by ``reset``) are not recorded.

Determinism: ``reset(seed=s)`` seeds ``self.np_random``, which draws every trial
seed and every random choice of the scripted teammates.
"""

from __future__ import annotations

import numpy as np
import gymnasium as gym
from gymnasium import spaces

from hfo_sim.constants import FRAMES_PER_TRIAL, N_BALL_ACTIONS, UNTOUCHED_TIME, Status, status_name
from hfo_sim.features import N_FEATURES
from hfo_sim.policies import POLICIES

from hfo_sim.steps import drive

from .common import MAX_RESET_ATTEMPTS, action_names, as_action, check_render_mode, make_game, recorder_for, \
    reset_steps

__all__ = ["HFOEnv", "MAX_RESET_ATTEMPTS"]

_BALL_MASK = [True] * N_BALL_ACTIONS


class HFOEnv(gym.Env):
    """One learning attacker (attacker 0) with scripted teammates against the keeper; see the module docstring."""

    metadata = {"render_modes": [], "render_fps": 10}

    def __init__(self, offense: int = 1, keeper=None, teammate_policy: str = "scripted",
                 frames_per_trial: int = FRAMES_PER_TRIAL, untouched_time: int = UNTOUCHED_TIME, noise: bool = True,
                 offense_on_ball: bool = False, render_mode: str | None = None, record=None,
                 record_mode: str = "all", _game=None):
        if teammate_policy not in POLICIES:
            raise ValueError(f"teammate_policy must be one of {sorted(POLICIES)}, got {teammate_policy!r}")
        check_render_mode(render_mode, "HFOEnv does not render")
        self.render_mode = None
        self.game = (make_game(offense, keeper, frames_per_trial, untouched_time, noise, offense_on_ball)
                     if _game is None else _game)            # HFOVectorEnv gives each field's game
        self.offense = self.game.n_agents
        self.teammate_policy = teammate_policy
        self._policy = POLICIES[teammate_policy]
        self.observation_space = spaces.Box(-1.0, 1.0, (N_FEATURES,), np.float64)
        self.action_space = spaces.Discrete(N_BALL_ACTIONS)
        self._ready = False
        self._recorder = recorder_for(record, record_mode, {"env": "HFO-v0", "offense": self.offense,
                                                            "teammate_policy": teammate_policy})
        self._episode = 0

    # -- internals ---------------------------------------------------------------
    def _plays(self, first_action: int | None):
        """The steps up to attacker 0's next decision or the end: a steps generator (:mod:`hfo_sim.steps`).

        It yields each step's actions (attacker 0's is ``first_action``, the teammates' come from
        their policy) and returns (reward, cycles).
        :meth:`_advance` steps the game itself; :class:`hfo_sim.envs.vector_env.HFOVectorEnv`
        steps many fields' games together.
        """
        game = self.game
        policy = self._policy
        rng = self.np_random
        reward = 0.0
        cycles = 0
        while not game.done:
            deciders = game.deciders()
            if first_action is None and 0 in deciders:
                break
            actions = []
            for i in deciders:
                if i == 0:
                    actions.append(first_action)
                    first_action = None
                else:
                    actions.append(int(policy(game.observation(i), rng)))
            r, _, k = yield actions
            reward += r
            cycles += k
        return reward, cycles

    def _advance(self, first_action: int | None) -> tuple[float, int]:
        """Play the pending decisions (attacker 0's is first_action) until attacker 0 decides or the end."""
        return drive(self._plays(first_action), self.game.step)

    def _reset_steps(self, seed: int | None = None):
        """Seed (if given) and the steps of a reset up to attacker 0's first decision, as :meth:`_plays`."""
        super().reset(seed=seed)
        return reset_steps(self.game, self.np_random, self._recorder, self._episode, "attacker 0",
                           plays=lambda: self._plays(None))

    def _reset_result(self):
        """The reset's (observation, info) once its steps are played."""
        self._ready = True
        return self._obs(), {"status": Status.IN_GAME.name, "cycles": int(self.game.episode_cycles)}

    def _obs(self) -> np.ndarray:
        return np.array(self.game.observation(0), dtype=np.float64)

    # -- Gymnasium API -------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        drive(self._reset_steps(seed), self.game.step)
        return self._reset_result()

    def step(self, action):
        reward, cycles = self._advance(self._checked(action))
        return self._finish_step(reward, cycles)

    def _checked(self, action) -> int:
        """``action`` as a ball action of attacker 0, after checking that a step is due."""
        if not self._ready:
            raise RuntimeError("step() called before reset() or after the episode ended; call reset()")
        chosen = as_action(action, N_BALL_ACTIONS - 1)
        if chosen is None:
            raise ValueError(f"action must be a ball action in 0..{N_BALL_ACTIONS - 1} "
                             f"({action_names(_BALL_MASK)}), got {action!r}")
        return chosen

    def _finish_step(self, reward: float, cycles: int):
        """The step's (observation, reward, terminated, truncated, info) once its cycles are played."""
        status = self.game.status
        done = self.game.done
        self._ready = not done
        terminated = done and status != Status.OUT_OF_TIME
        truncated = done and status == Status.OUT_OF_TIME
        if done and self._recorder is not None:
            self._recorder.end_episode(self.game, status)
            self._episode += 1
        return self._obs(), float(reward), terminated, truncated, {"status": status_name(status), "cycles": cycles}

    def render(self):
        return None

    def close(self):
        """Close the recording, if any (the ``.rrd`` file is complete afterwards)."""
        if self._recorder is not None:
            self._recorder.close()
