"""The shared enums of Half Field Offense and the field facts the code outside the engine uses.

``Action``, ``Status`` and ``REWARD`` are defined here. The field, ball and player values are
the RoboCup 2D server's defaults as the HFO platform runs them (docs/hfo.md, "The field");
the engine's :mod:`hfo_sim.engine.params` holds every server parameter once, and this module
names the ones the features, the keepers, the policies and the recorder read. Units:
metres, cycles (1 cycle = 100 ms), speeds in metres per cycle. The offense attacks the goal
at ``x = +52.5``.
"""

from __future__ import annotations

import math
from enum import IntEnum

from hfo_sim.engine import params as _server


class Action(IntEnum):
    """The attackers' actions, shared by every environment and learner (docs/hfo.md, "Decisions and actions").

    The four ball actions (0-3) are the learners' choices when they can kick;
    MOVE (4) is the automatic off-ball behaviour (with the ball: a wasted cycle).
    """

    SHOOT = 0
    PASS_NEAR = 1
    PASS_FAR = 2
    DRIBBLE = 3
    MOVE = 4


class Status(IntEnum):
    """Trial status; ``Status.name`` is the string reported in ``info["status"]`` (docs/hfo.md, "A trial")."""

    IN_GAME = 0
    GOAL = 1
    CAPTURED_BY_DEFENSE = 2
    OUT_OF_BOUNDS = 3
    OUT_OF_TIME = 4


#: Shared reward of every attacker for a trial that ends with this status.
REWARD = {
    Status.IN_GAME: 0.0,
    Status.GOAL: 1.0,
    Status.CAPTURED_BY_DEFENSE: -1.0,
    Status.OUT_OF_BOUNDS: -1.0,
    Status.OUT_OF_TIME: 0.0,
}


def status_name(status) -> str:
    """The name of an episode's status, as environments, recordings and result files write it: a
    :class:`Status` gives its ``name``, a grid core's status string (``"CAPTURED"``, ...) is itself.
    Anything else raises TypeError."""
    if isinstance(status, Status):
        return status.name
    if isinstance(status, str) and status:
        return status
    raise TypeError(f"status must be a Status or a non-empty status string, got {status!r}")


# --- the offense ----------------------------------------------------------------------------
MIN_ATTACKERS = 1
MAX_ATTACKERS = 4                 # the attackers a trial may have (HFO: up to 4 against the keeper)
DEFAULT_ATTACKERS = 3             # the PSAF paper's 3 attackers v the keeper
BALL_ACTIONS = (Action.SHOOT, Action.PASS_NEAR, Action.PASS_FAR, Action.DRIBBLE)
N_BALL_ACTIONS = len(BALL_ACTIONS)    # the learners' choices
N_ACTIONS = len(Action)           # with MOVE: the PettingZoo environment's action space

# --- field (rcssserver pitch, goal and penalty area) ----------------------------------------
PITCH_HALF_LENGTH = _server.PITCH_HALF_LENGTH     # goal line at x = +52.5
PITCH_HALF_WIDTH = _server.PITCH_HALF_WIDTH       # touch lines at |y| = 34
GOAL_HALF_WIDTH = _server.GOAL_HALF_WIDTH         # posts at (52.5, +-7.01); mouth 14.02 m wide
GOAL_DEPTH = _server.GOAL_DEPTH
POST_RADIUS = _server.GOAL_POST_RADIUS
PENALTY_AREA_X = _server.PENALTY_AREA_X           # penalty area: x in [36, 52.5], |y| <= 20.16
PENALTY_AREA_HALF_WIDTH = _server.PENALTY_AREA_HALF_WIDTH
GOAL_AREA_LENGTH = _server.GOAL_AREA_LENGTH       # goal area: 5.5 m x 18.32 m
GOAL_AREA_HALF_WIDTH = _server.GOAL_AREA_HALF_WIDTH
MAX_R = math.hypot(PITCH_HALF_LENGTH, 2.0 * PITCH_HALF_WIDTH)    # 85.91..., the features' normaliser

# --- ball and players -------------------------------------------------------------------------
BALL_RADIUS = _server.BALL_SIZE
BALL_DECAY = _server.BALL_DECAY                   # speed multiplier per cycle
BALL_SPEED_MAX = _server.BALL_SPEED_MAX
BALL_RAND = _server.BALL_RAND                     # server noise on ball motion
PLAYER_RADIUS = _server.PLAYER_SIZE
PLAYER_DECAY = _server.PLAYER_DECAY
PLAYER_SPEED_MAX = _server.PLAYER_SPEED_MAX
PLAYER_RAND = _server.PLAYER_RAND                 # server noise on player motion
KICKABLE_DISTANCE = _server.KICKABLE_AREA         # 1.085, centre to centre
#: the features' goal opening angle: half the width (m) an opponent blocks across the line of sight
OPPONENT_BLOCK_HALF_WIDTH = 0.5 * KICKABLE_DISTANCE   # 0.5425
KICK_POWER_RATE = _server.KICK_POWER_RATE
KICK_RAND = _server.KICK_RAND                     # server noise on kicks
CATCHABLE_AREA = _server.CATCHABLE_AREA           # catch reach from the keeper's centre (1.3)

# --- trial ------------------------------------------------------------------------------------
FRAMES_PER_TRIAL = 200            # the reference experiments' trial limit (cycles)
UNTOUCHED_TIME = 100              # cycles without an attacker's touch that end a trial
