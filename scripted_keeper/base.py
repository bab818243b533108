"""The goalkeeper interface: what a keeper observes each cycle and what it may command.

A keeper is any object with a ``name`` (str), ``reset(rng)`` called at the start
of every trial with a ``numpy.random.Generator``, and ``act(view) -> command``
called once per cycle. ``view`` is a :class:`KeeperView` that the simulator
updates in place every cycle: read it, do not keep references to its arrays.

Commands (one per cycle; coordinates in metres, the offense attacks x = +52.5). The
keeper has the body of every player (rcssserver's model): it turns or dashes along
its body direction, one command a cycle. The high-level commands are carried out as
HFO's own low-level actions are (LARG/HFO ``src/agent.cpp``):

- :class:`Move` ``(x, y)``: go to the point (HFO's MOVE_TO: librcsc ``Body_GoToPoint``
  with 0.25 m tolerance at full power: it turns first when the point is off its body
  direction, then dashes), and once there turn to face the ball.
- :class:`Kick` ``(x, y, speed)``: kick the ball toward the point at ``speed``
  m/cycle (0 < speed <= 3.0, the ball's top speed ``BALL_SPEED_MAX``), in up to 3 kicks (HFO's KICK_TO: ``Body_SmartKick``).
  Ignored unless the ball is kickable.
- :class:`Catch` ``()``: catch toward the ball (the server's 1.2 x 1.0 m catch area,
  aimed along its diagonal: the ball within 1.3 m). Any attempt starts a 5-cycle ban;
  a caught ball ends the trial only if the keeper then holds it within kickable distance.
- :class:`Dash` ``(power, direction)``: the server's dash, power -100..100, direction
  relative to the body in degrees (rounded to 45).
- :class:`Turn` ``(moment)``: turn the body by ``moment`` degrees (as far as one turn at
  the keeper's speed allows: the server divides by 1 + 5 x speed).

:func:`check_command` validates a command and raises :class:`KeeperError`
naming the keeper when it is not one of these with finite numbers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from hfo_sim.checks import is_int
from hfo_sim.constants import BALL_SPEED_MAX

#: The dash power range of the server (rcssserver ``minpower`` / ``maxpower``).
MIN_DASH_POWER, MAX_DASH_POWER = -100.0, 100.0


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


@dataclass(frozen=True, slots=True)
class Dash:
    power: float
    direction: float = 0.0


@dataclass(frozen=True, slots=True)
class Turn:
    moment: float


Command = Move | Kick | Catch | Dash | Turn


@dataclass(slots=True)
class KeeperView:
    """What the keeper observes in one cycle (noise-free, global coordinates).

    position, velocity, body: the keeper's own (m, m/cycle, degrees); ball_position,
    ball_velocity: the ball's; attackers: (n, 2) attacker positions and
    attacker_velocities (n, 2); kickable: ball within the keeper's kickable
    distance (1.085 m); catchable: the ball within catch reach (1.3 m) and no catch
    ban; cycle: cycles since the trial began.
    """

    cycle: int = 0
    position: np.ndarray = field(default_factory=lambda: np.zeros(2))
    velocity: np.ndarray = field(default_factory=lambda: np.zeros(2))
    body: float = 180.0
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


def _is_number(v) -> bool:
    return is_int(v) or isinstance(v, (float, np.floating))


def check_command(keeper, command) -> Command:
    """Return ``command`` if it is a valid keeper command, else raise KeeperError naming the keeper."""
    name = keeper_name(keeper)
    if isinstance(command, Move):
        values = (command.x, command.y)
    elif isinstance(command, Kick):
        values = (command.x, command.y, command.speed)
    elif isinstance(command, Catch):
        return command
    elif isinstance(command, Dash):
        values = (command.power, command.direction)
    elif isinstance(command, Turn):
        values = (command.moment,)
    else:
        raise KeeperError(f"keeper {name!r} returned {command!r}; allowed: Move(x, y), Kick(x, y, speed), Catch(), "
                          "Dash(power, direction) or Turn(moment)")
    for v in values:
        if not _is_number(v) or not math.isfinite(v):
            raise KeeperError(f"keeper {name!r} returned {command!r}; coordinates, speeds, powers and angles must "
                              "be finite numbers")
    if isinstance(command, Kick) and not 0.0 < command.speed <= BALL_SPEED_MAX:
        raise KeeperError(f"keeper {name!r} kicked at speed {command.speed!r}; allowed: 0 < speed <= {BALL_SPEED_MAX}")
    if isinstance(command, Dash) and not MIN_DASH_POWER <= command.power <= MAX_DASH_POWER:
        raise KeeperError(f"keeper {name!r} dashed with power {command.power!r}; allowed: "
                          f"{MIN_DASH_POWER:g} <= power <= {MAX_DASH_POWER:g}")
    return command
