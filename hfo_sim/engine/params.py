"""The soccer server's parameters as the HFO platform runs it: one place for every number of the field.

Values are the defaults of rcssserver (``src/serverparam.cpp``, the version LARG/HFO
pins: github.com/mhauskn/rcssserver) and of its default player type (type 0: every
HFO player, since HFO starts no online coach that could change types), as librcsc
derives them (``rcsc/common/player_type.cpp``, ``PlayerType::initAdditionalParams``).

Units: metres, cycles (1 cycle = 100 ms), speeds in m/cycle, angles in degrees
(the protocol's unit; librcsc's ``AngleDeg``), powers in the server's units
(dash -100..100, kick 0..100). The offense (the server's LEFT side) attacks the
goal at x = +52.5.

These are module-level constants so that numba compiles them into the kernels.
"""

from __future__ import annotations

import math

import numpy as np

# --- field (rcssserver ServerParam PITCH_*, GOAL_*, PENALTY_*) ---------------------------------
PITCH_HALF_LENGTH = 52.5          # goal line at x = +52.5
PITCH_HALF_WIDTH = 34.0           # touch lines at |y| = 34
GOAL_HALF_WIDTH = 7.01            # goal_width 14.02
GOAL_DEPTH = 2.44
GOAL_POST_RADIUS = 0.06
PENALTY_AREA_LENGTH = 16.5
PENALTY_AREA_HALF_WIDTH = 20.16   # penalty_area_width 40.32
PENALTY_AREA_X = PITCH_HALF_LENGTH - PENALTY_AREA_LENGTH   # 36.0
GOAL_AREA_LENGTH = 5.5
GOAL_AREA_HALF_WIDTH = 9.16
# post centres as rcssserver models them (object.cpp nearestPost): just outside the mouth
POST_X = PITCH_HALF_LENGTH - GOAL_POST_RADIUS                # 52.44
POST_Y = GOAL_HALF_WIDTH + GOAL_POST_RADIUS                  # 7.07

# --- ball (ball_size, ball_decay, ball_rand, ball_speed_max, ball_accel_max) --------------------
BALL_SIZE = 0.085
BALL_DECAY = 0.94
BALL_RAND = 0.05
BALL_SPEED_MAX = 3.0
BALL_ACCEL_MAX = 2.7

# --- players (the default player type) --------------------------------------------------------
PLAYER_SIZE = 0.3
PLAYER_DECAY = 0.4
PLAYER_RAND = 0.1
PLAYER_SPEED_MAX = 1.05
PLAYER_ACCEL_MAX = 1.0
INERTIA_MOMENT = 5.0
DASH_POWER_RATE = 0.006
KICK_POWER_RATE = 0.027
KICKABLE_MARGIN = 0.7
KICK_RAND = 0.1
EXTRA_STAMINA = 50.0
EFFORT_MAX = 1.0
EFFORT_MIN = 0.6
KICKABLE_AREA = PLAYER_SIZE + KICKABLE_MARGIN + BALL_SIZE    # 1.085, centre to centre

# --- commands -----------------------------------------------------------------------------------
MAX_DASH_POWER = 100.0
MIN_DASH_POWER = -100.0
MAX_DASH_ANGLE = 180.0
MIN_DASH_ANGLE = -180.0
DASH_ANGLE_STEP = 45.0            # dash directions are rounded to multiples of this
SIDE_DASH_RATE = 0.4
BACK_DASH_RATE = 0.6
MAX_POWER = 100.0                 # kick power
MIN_POWER = 0.0
MAX_MOMENT = 180.0
MIN_MOMENT = -180.0
# the neck and the view (engine/vision.py: what the agents have seen lately, which Force_Pass reads)
MAX_NECK_ANGLE = 90.0
MIN_NECK_ANGLE = -90.0
MAX_NECK_MOMENT = 180.0
MIN_NECK_MOMENT = -180.0
VISIBLE_ANGLE = 90.0              # server visible_angle: librcsc ViewWidth::width(NORMAL) without synch_see
VISIBLE_DISTANCE = 3.0           # server visible_distance

# --- stamina (stamina_max, stamina_inc_max, recover_*, effort_*, stamina_capacity) ----------------
STAMINA_MAX = 8000.0
STAMINA_INC_MAX = 45.0
RECOVER_DEC_THR = 0.3
RECOVER_DEC = 0.002
RECOVER_MIN = 0.5
EFFORT_DEC_THR = 0.3
EFFORT_DEC = 0.005
EFFORT_INC_THR = 0.6
EFFORT_INC = 0.01
STAMINA_CAPACITY = 130600.0

# --- tackle (tackle_dist, tackle_back_dist, tackle_width, tackle_exponent) ------------------------
# the server's tackle (server.py) and the agents' judgement of whether an opponent could
# tackle (librcsc's kick and hold actions; tackle success probability 1 - (|x|/dist)**6 - (|y|/width)**6)
TACKLE_DIST = 2.0
TACKLE_BACK_DIST = 0.0            # [12.0.0] 0.5 -> 0.0: no tackle behind the body
TACKLE_WIDTH = 1.25
TACKLE_EXPONENT = 6.0

# --- goalie (catchable_area_l/w, catch_probability, catch_ban_cycle) -----------------------------
CATCH_AREA_LENGTH = 1.2
CATCH_AREA_WIDTH = 1.0
CATCH_PROBABILITY = 1.0
CATCH_BAN_CYCLE = 5
# librcsc ServerParam::catchableArea(): the catch rectangle's far corner
CATCHABLE_AREA = math.sqrt(CATCH_AREA_LENGTH ** 2 + (CATCH_AREA_WIDTH * 0.5) ** 2)   # 1.3

# --- the tackle command (tackle_cycles, tackle_power_rate, max_tackle_power, max_back_tackle_power,
#     tackle_rand_factor, foul_exponent); the tackle area is above ----------------------------------
TACKLE_CYCLES = 10                # a tackling player is frozen this long (commands refused)
TACKLE_POWER_RATE = 0.027
MAX_TACKLE_POWER = 100.0
MAX_BACK_TACKLE_POWER = 0.0       # [13.0.0] 50.0 -> 0.0
TACKLE_RAND_FACTOR = 2.0
FOUL_EXPONENT = 10.0

# --- HFO (rcssserver referee.cpp HFORef) ----------------------------------------------------------
TURNOVER_TIME = 2                 # a defender holding the ball this long captures it
HFO_BALL_X = (0.0, 0.2)           # reset: ball x in [min, max] * pitch half length
HFO_BALL_Y = (-0.8, 0.8)          # reset: ball y in [min, max] * pitch half width
HFO_OFFSETS = ((-1, -1), (-1, 1), (1, 1), (1, -1), (0, 2), (0, -2), (-2, -2), (-2, 2), (2, 2), (2, -2))
HFO_OFFSET_SCALE = 0.1 * 2.0 * PITCH_HALF_LENGTH      # .1 * pitch_length = 10.5
HFO_CLAMP_X = (-0.1, PITCH_HALF_LENGTH)
HFO_CLAMP_Y = 0.4 * 2.0 * PITCH_HALF_WIDTH            # .4 * pitch_width = 27.2
# bin/Trainer.py: offenseOrder = [1] + [11, 7, 8, 9, 10, 6, 3, 2, 4, 5]; n agents take sorted(order[1:n+1])
HFO_OFFENSE_ORDER = (11, 7, 8, 9, 10, 6, 3, 2, 4, 5)
HFO_DEFENSE_ORDER = (1, 2, 3, 4, 5, 6, 7, 8, 11, 9, 10)   # the goalie is unum 1; defense takes sorted(order[:n])


def offense_unums(n: int) -> tuple:
    """Uniform numbers of n HFO attackers, in slot order: 1 -> (11,), 3 -> (7, 8, 11)."""
    return tuple(sorted(HFO_OFFENSE_ORDER[:n]))


def defense_unums(n: int) -> tuple:
    """Uniform numbers of n HFO defenders, in slot order, the goalie (1) first."""
    return tuple(sorted(HFO_DEFENSE_ORDER[:n]))

# --- librcsc world model ---------------------------------------------------------------------------
# SelfObject::updateBallInfo: kickable when the ball is within kickable_area - 0.055 (ball seen
# this cycle, as under fullstate)
KICKABLE_BUFFER = 0.055
SELF_KICKABLE_AREA = KICKABLE_AREA - KICKABLE_BUFFER  # 1.03

# --- the agents' own model of the default player type ----------------------------------------------
# librcsc builds player type 0 from its compiled-in defaults when the agent starts (SelfObject's
# constructor calls PlayerTypeSet::i(), rcsc/player/self_object.cpp); the server's player_type 0 message
# later cannot replace it (PlayerTypeSet::insert is std::map::insert, rcsc/common/player_type.cpp). So
# every HFO agent predicts every player with librcsc's defaults (rcsc/common/server_param.cpp), which
# differ from the server's in three values:
AGENT_PLAYER_SPEED_MAX = 1.2      # ServerParam::DEFAULT_PLAYER_SPEED_MAX (the server: 1.05)
AGENT_EXTRA_STAMINA = 0.0         # DEFAULT_EXTRA_STAMINA (the server: 50)
AGENT_KICK_RAND = 0.0             # DEFAULT_KICK_RAND (the server: 0.1)

# --- the default player type's derived values (librcsc PlayerType::initAdditionalParams) -----------
REAL_SPEED_MAX = min(MAX_DASH_POWER * DASH_POWER_RATE * EFFORT_MAX / (1.0 - PLAYER_DECAY), AGENT_PLAYER_SPEED_MAX)


def _dash_distance_table():
    """Distance run after 1..50 full-power dashes from rest (PlayerType::initAdditionalParams).

    The stamina model only matters if stamina runs out within 50 dashes, which it never
    does from a full 8,000, so it is not simulated here.
    """
    out = []
    speed = 0.0
    reach = 0.0
    accel = MAX_DASH_POWER * DASH_POWER_RATE * EFFORT_MAX
    cycles_to_max = -1
    for counter in range(1, 51):
        if speed + accel > AGENT_PLAYER_SPEED_MAX:
            accel = AGENT_PLAYER_SPEED_MAX - speed
        speed += accel
        reach += speed
        out.append(reach)
        if cycles_to_max < 0 and speed >= REAL_SPEED_MAX - 0.01:
            cycles_to_max = counter
        speed *= PLAYER_DECAY
    return np.array(out), cycles_to_max


DASH_DISTANCE_TABLE, CYCLES_TO_REACH_MAX_SPEED = _dash_distance_table()
DASH_DISTANCE_TABLE.setflags(write=False)
