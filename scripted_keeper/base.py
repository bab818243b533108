"""The goalkeeper interface: what a keeper observes each cycle and what it may command.

A keeper is any object with a ``name`` (str), ``reset(rng)`` called at the start
of every trial with a ``numpy.random.Generator``, and ``act(view) -> command``
called once per cycle. ``view`` is a :class:`KeeperView` that the simulator
updates in place every cycle: read it, do not keep references to its arrays.

Commands (one per cycle; coordinates in metres, the offense attacks x = +52.5):

- :class:`Move` ``(x, y)``: run toward the point, accelerating at most 1.0 m/cycle^2
  up to the player top speed (about 1.0 m/cycle). ``Move`` to its own position stops it.
- :class:`Kick` ``(x, y, speed)``: kick the ball toward the point at ``speed``
  m/cycle (0 < speed <= 3.0); the kick-power model (weaker when the ball is off to
  the side or far) may give less. Ignored unless the ball is kickable.
- :class:`Catch` ``()``: catch the ball. Succeeds when the ball is within
  ``CATCHABLE_AREA`` of the keeper, the keeper is inside its penalty area and no
  catch was tried in the last ``CATCH_BAN_CYCLES`` cycles; a success ends the
  trial with ``CAPTURED_BY_DEFENSE``.

:func:`check_command` validates a command and raises :class:`KeeperError`
naming the keeper when it is not one of these with finite numbers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True, slots=True)
class Move:
    x: float
    y: float


@dataclass(frozen=True, slots=True)
class Kick:
    x: float
    y: float
    speed: float


@dataclass(frozen=True, slots=True)
class Catch:
    pass


Command = Move | Kick | Catch


@dataclass(slots=True)
class KeeperView:
    """What the keeper observes in one cycle (noise-free, global coordinates).

    position, velocity: the keeper's own (m, m/cycle); ball_position,
    ball_velocity: the ball's; attackers: (n, 2) attacker positions and
    attacker_velocities (n, 2); kickable: ball within the keeper's kickable
    distance (1.085 m); catchable: a Catch this cycle would succeed;
    cycle: cycles since the trial began.
    """

    cycle: int = 0
    position: np.ndarray = field(default_factory=lambda: np.zeros(2))
    velocity: np.ndarray = field(default_factory=lambda: np.zeros(2))
    ball_position: np.ndarray = field(default_factory=lambda: np.zeros(2))
    ball_velocity: np.ndarray = field(default_factory=lambda: np.zeros(2))
    attackers: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    attacker_velocities: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    kickable: bool = False
    catchable: bool = False


class KeeperError(RuntimeError):
    """A keeper raised, returned an invalid command, or could not be loaded."""


def keeper_name(keeper) -> str:
    """The keeper's ``name`` attribute, else its class name."""
    return str(getattr(keeper, "name", type(keeper).__name__))


def check_command(keeper, command) -> Command:
    """Return ``command`` if it is a valid keeper command, else raise KeeperError naming the keeper."""
    if isinstance(command, Move):
        values = (command.x, command.y)
    elif isinstance(command, Kick):
        values = (command.x, command.y, command.speed)
        if isinstance(command.speed, (int, float)) and not (0.0 < command.speed <= 3.0):
            raise KeeperError(
                f"keeper {keeper_name(keeper)!r} kicked at speed {command.speed!r}; allowed: 0 < speed <= 3.0")
    elif isinstance(command, Catch):
        return command
    else:
        raise KeeperError(
            f"keeper {keeper_name(keeper)!r} returned {command!r}; allowed: Move(x, y), Kick(x, y, speed) or Catch()")
    for v in values:
        if not isinstance(v, (int, float, np.floating, np.integer)) or isinstance(v, bool) or not math.isfinite(v):
            raise KeeperError(
                f"keeper {keeper_name(keeper)!r} returned {command!r}; coordinates and speed must be finite numbers")
    return command
