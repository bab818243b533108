"""agent2d's FieldAnalyzer: the reach estimates the shoot (and pass) generators share (numba kernels).

Ports of static helpers of ``FieldAnalyzer`` (LARG/HFO ``src/chain_action/field_analyzer.cpp``
and the inline one in ``field_analyzer.h``) for the default player type every HFO player has.
Each function keeps the source function's name so that other ports (the dribble's) can share
this module; only what the shoot generator needs is ported here.

Units: metres, cycles, m/cycle, degrees (librcsc AngleDeg).

Ported:
- field_analyzer.h   FieldAnalyzer::estimate_min_reach_cycle   -> :func:`estimate_min_reach_cycle`
- field_analyzer.cpp FieldAnalyzer::predict_player_turn_cycle  -> :func:`predict_player_turn_cycle`
"""

from __future__ import annotations

import math

from hfo_sim.engine import params as P
from hfo_sim.engine.geom import RAD2DEG, angle_diff, rotate
from hfo_sim.engine.jit import kernel
from hfo_sim.engine.player_type import effective_turn

# predict_player_turn_cycle: a back dash is assumed only for targets closer than this (m)
BACK_DASH_DIST_THR = 5.0
# predict_player_turn_cycle: the smallest turn margin (deg)
MIN_TURN_MARGIN = 15.0
# ServerParam::minDashPower() < -maxDashPower() + 1: back dashes exist (true with rcssserver defaults)
BACK_DASH_ALLOWED = P.MIN_DASH_POWER < -P.MAX_DASH_POWER + 1.0


@kernel
def asin_deg(sine):
    """AngleDeg::asin_deg (librcsc rcsc/geom/angle_deg.h): asin in degrees, clamped to [-90, 90]."""
    if sine >= 1.0:
        return 90.0
    if sine <= -1.0:
        return -90.0
    return math.asin(sine) * RAD2DEG


@kernel
def estimate_min_reach_cycle(player_x, player_y, player_speed_max, target_x, target_y, target_move_angle):
    """FieldAnalyzer::estimate_min_reach_cycle (field_analyzer.h): a lower bound of the cycles a player needs.

    The player is expressed in the frame of a ball leaving (target_x, target_y) along
    ``target_move_angle``; a player more than 1 m behind the start never reaches (-1),
    otherwise the bound is floor(|lateral offset| / player_speed_max), at least 1.
    """
    rx, ry = rotate(player_x - target_x, player_y - target_y, -target_move_angle)
    if rx < -1.0:
        return -1
    return max(1, int(math.floor(abs(ry) / player_speed_max)))


@kernel
def predict_player_turn_cycle(player_body, player_speed, target_dist, target_angle, dist_thr, use_back_dash):
    """FieldAnalyzer::predict_player_turn_cycle (field_analyzer.cpp): full turns a player needs before dashing.

    The angle to turn is |target_angle - body|; for a target closer than 5 m more than 90
    degrees behind, a back dash is assumed (the angle becomes |diff - 180|). The player turns
    by effective_turn(max_moment, speed) per cycle, its speed decaying by player_decay,
    until the angle is within the margin max(15, asin(dist_thr / target_dist)) (180 when the
    target is within dist_thr).
    """
    n_turn = 0
    diff = angle_diff(target_angle, player_body)
    if use_back_dash and target_dist < BACK_DASH_DIST_THR and diff > 90.0 and BACK_DASH_ALLOWED:
        diff = abs(diff - 180.0)
    turn_margin = 180.0
    if dist_thr < target_dist:
        turn_margin = max(MIN_TURN_MARGIN, asin_deg(dist_thr / target_dist))
    speed = player_speed
    while diff > turn_margin:
        diff -= effective_turn(P.MAX_MOMENT, speed)
        speed *= P.PLAYER_DECAY
        n_turn += 1
    return n_turn
