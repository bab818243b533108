"""Field, physics and protocol constants of Half Field Offense, and the shared enums.

Values are the RoboCup 2D soccer server defaults as used by the HFO platform
(see ``SPEC.md`` section 1). Units: metres, cycles (1 cycle = 100 ms), speeds
in metres per cycle. The offense attacks the goal at ``x = +52.5``.
"""

from __future__ import annotations

import math
from enum import IntEnum


class Action(IntEnum):
    """The attackers' actions, shared by every environment and learner.

    The four ball actions (0-3) are the learners' choices when they can kick;
    MOVE (4) is the automatic off-ball behaviour (with the ball: a wasted cycle).
    """

    SHOOT = 0
    PASS_NEAR = 1
    PASS_FAR = 2
    DRIBBLE = 3
    MOVE = 4


class Status(IntEnum):
    """Trial status; ``Status.name`` is the string reported in ``info["status"]``."""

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

# --- field -----------------------------------------------------------------
PITCH_HALF_LENGTH = 52.5          # goal line at x = +52.5
PITCH_HALF_WIDTH = 34.0           # touch lines at |y| = 34
FIELD_X_MIN = 0.0                 # the attacking half: x in [0, 52.5]
GOAL_HALF_WIDTH = 7.01            # posts at (52.5, +-7.01); mouth 14.02 m wide
GOAL_DEPTH = 2.44
POST_RADIUS = 0.06
PENALTY_AREA_X = 36.0             # penalty area: x in [36, 52.5], |y| <= 20.16
PENALTY_AREA_HALF_WIDTH = 20.16
GOAL_CENTRE = (52.5, 0.0)
MAX_R = math.hypot(52.5, 68.0)    # 85.91..., feature normaliser

# --- ball --------------------------------------------------------------------
BALL_RADIUS = 0.085
BALL_DECAY = 0.94                 # speed multiplier per cycle
BALL_SPEED_MAX = 3.0
BALL_ACCEL_MAX = 2.7              # largest velocity change one kick can give
BALL_RAND = 0.05                  # server noise on ball motion

# --- players -----------------------------------------------------------------
PLAYER_RADIUS = 0.3
PLAYER_DECAY = 0.4
PLAYER_SPEED_MAX = 1.05
PLAYER_ACCEL_MAX = 1.0
PLAYER_RAND = 0.1                 # server noise on player motion
KICKABLE_MARGIN = 0.7
KICKABLE_DISTANCE = PLAYER_RADIUS + KICKABLE_MARGIN + BALL_RADIUS   # 1.085, centre to centre
KICK_POWER_RATE = 0.027
KICK_POWER_MAX = 100.0
KICK_RAND = 0.1                   # server noise on kicks

# --- goalkeeper ----------------------------------------------------------------
CATCHABLE_AREA = 1.3              # catch reach from the keeper's centre
CATCH_BAN_CYCLES = 5

# --- trial ---------------------------------------------------------------------
FRAMES_PER_TRIAL = 200
UNTOUCHED_TIME = 100
CAPTURE_HOLD_CYCLES = 2           # a defender keeps the ball this long -> CAPTURED_BY_DEFENSE
RESET_BALL_X = (0.0, 10.5)
RESET_BALL_Y = (-27.2, 27.2)
RESET_OFFSETS = ((-1, -1), (-1, 1), (1, 1), (1, -1), (0, 2), (0, -2),
                 (-2, -2), (-2, 2), (2, 2), (2, -2))
RESET_SCALE = 10.5
RESET_CLAMP_X = (-0.1, 52.5)
RESET_CLAMP_Y = 27.2

# --- simulator model choices (not server parameters; see hfo_sim/physics.py) ----
NET_SEGMENT_RADIUS = 0.02         # thickness (half) of the static goal-net segments
BALL_MASS = 0.45                  # kg; only the ball/player mass ratio matters for collisions
PLAYER_MASS = 70.0
ELASTICITY_BALL = 1.0             # pymunk multiplies the two shapes' elasticities
ELASTICITY_POST = 0.6             # ball off a post: restitution 0.6
ELASTICITY_NET = 0.2              # ball into the net: restitution 0.2
ELASTICITY_PLAYER = 0.1           # ball off a player: restitution 0.1 (rcssserver reverses at -0.1)
COLLISION_SLOP = 0.005            # m of overlap pymunk tolerates (its default 0.1 is a ball's size)
SUBSTEP_DISP_BALL_POST = 0.1      # max relative displacement per sub-step, ball v post / net
SUBSTEP_DISP_BALL_PLAYER = 0.25   # ball v player (radius sum 0.385)
SUBSTEP_DISP_PLAYER_PLAYER = 0.3  # player v player (radius sum 0.6) and player v net
MAX_SUBSTEPS = 64
OFFENSE_ON_BALL_GAP = 0.1         # m between the surfaces of the ball and the player placed behind it
