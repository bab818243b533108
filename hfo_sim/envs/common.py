"""What the Gymnasium and the PettingZoo HFO environments share: their arguments, the game, the reset loop."""

from __future__ import annotations

import numpy as np

from hfo_sim.checks import check_int, is_int
from hfo_sim.constants import FRAMES_PER_TRIAL, MAX_ATTACKERS, MIN_ATTACKERS, UNTOUCHED_TIME, Action
from hfo_sim.steps import drive

__all__ = ["MAX_RESET_ATTEMPTS", "SEED_HIGH", "action_names", "as_action", "check_render_mode", "field_seeds",
           "make_game", "make_games",
           "recorder_for", "reset_steps", "reset_until"]

#: reset gives up (RuntimeError) after this many trials that all ended before a decision.
MAX_RESET_ATTEMPTS = 1000
#: Trial seeds are drawn from [0, SEED_HIGH).
SEED_HIGH = 2 ** 63 - 1


def check_render_mode(render_mode, who: str) -> None:
    """The HFO environments draw nothing: ``render_mode`` must be None."""
    if render_mode is not None:
        raise ValueError(f"render_mode must be None ({who}), got {render_mode!r}")


def make_game(offense, keeper=None, frames_per_trial: int = FRAMES_PER_TRIAL, untouched_time: int = UNTOUCHED_TIME,
              noise: bool = True, offense_on_ball: bool = False):
    """The environment's :class:`hfo_sim.game.HFOGame`; ``keeper`` may be an object or a name or spec
    (``"line"``, ``"path/to/file.py:ClassName"``), as on the command line."""
    from hfo_sim.game import HFOGame
    from scripted_keeper.loading import as_keeper

    offense = check_int("offense", offense, MIN_ATTACKERS, MAX_ATTACKERS, type_error=ValueError)
    return HFOGame(offense=offense, keeper=as_keeper(keeper), frames_per_trial=frames_per_trial,
                   untouched_time=untouched_time, noise=noise, offense_on_ball=offense_on_ball)


def make_games(num_envs: int, offense, keeper=None, frames_per_trial: int = FRAMES_PER_TRIAL,
               untouched_time: int = UNTOUCHED_TIME, noise: bool = True, offense_on_ball: bool = False) -> list:
    """One game per field of a vector env: one engine batch (:meth:`hfo_sim.game.HFOGame.many`) with the
    compiled goalie, else separate games, each with its own keeper made from the name or spec ``keeper``."""
    from hfo_sim.game import HFOGame, is_compiled_goalie
    from scripted_keeper.loading import as_keeper

    if keeper is not None and not isinstance(keeper, str):
        raise ValueError("keeper must be None or a keeper name or spec (each field gets its own keeper "
                         f"made from it), got a {type(keeper).__name__} object")
    first = as_keeper(keeper)
    if is_compiled_goalie(first):
        offense = check_int("offense", offense, MIN_ATTACKERS, MAX_ATTACKERS, type_error=ValueError)
        return HFOGame.many(num_envs, offense=offense, keeper=first, frames_per_trial=frames_per_trial,
                            untouched_time=untouched_time, noise=noise, offense_on_ball=offense_on_ball)
    return [make_game(offense, first if i == 0 else as_keeper(keeper), frames_per_trial, untouched_time, noise,
                      offense_on_ball) for i in range(num_envs)]


def field_seeds(seed, num_envs: int) -> list:
    """A vector env's seeds per field, as Gymnasium's SyncVectorEnv: None, ``seed + i``, or a list of ``num_envs``."""
    if seed is None:
        return [None] * num_envs
    if is_int(seed):
        return [int(seed) + i for i in range(num_envs)]
    seeds = list(seed)
    if len(seeds) != num_envs:
        raise ValueError(f"seed must be None, an int or {num_envs} seeds, got {len(seeds)}")
    return seeds


def recorder_for(record, record_mode: str, labels: dict):
    """The environment's recorder (None without ``record``; :func:`hfo_sim.recording.env_recorder`)."""
    from hfo_sim.recording import env_recorder

    return env_recorder(record, record_mode, labels)


def as_action(value, high: int) -> int | None:
    """``value`` (an int or a 0-d integer array) as an action in 0..high, else None."""
    if isinstance(value, np.ndarray) and value.shape == ():
        value = value.item()
    if not is_int(value) or not 0 <= value <= high:
        return None
    return int(value)


def action_names(allowed) -> str:
    """``"0=SHOOT, 1=PASS_NEAR, ..."``: the actions whose entry of ``allowed`` is true."""
    return ", ".join(f"{a.value}={a.name}" for a in Action if a.value < len(allowed) and allowed[a.value])


def reset_steps(game, rng: np.random.Generator, recorder, episode: int, who: str, plays=None):
    """Reset ``game`` with trial seeds drawn from ``rng`` until a trial reaches a decision of ``who``: a generator.

    ``plays()`` (optional) is a generator of the game steps that play the trial on up to that
    decision (the Gymnasium env's teammates): this is a steps generator (:mod:`hfo_sim.steps`). Each trial is
    begun on ``recorder`` (if any); a trial skipped here is dropped by the next begin.
    """
    for _ in range(MAX_RESET_ATTEMPTS):
        if recorder is not None:
            recorder.begin_episode(game, episode=episode)
        game.reset(int(rng.integers(SEED_HIGH)))
        if plays is not None:
            yield from plays()
        if not game.done:
            return
    raise RuntimeError(f"{MAX_RESET_ATTEMPTS} trials in a row ended before {who} could kick")


def reset_until(game, rng: np.random.Generator, recorder, episode: int, who: str) -> None:
    """:func:`reset_steps` without plays: reset until some decision of ``who`` is due."""
    drive(reset_steps(game, rng, recorder, episode, who), game.step)
