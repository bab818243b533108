"""The default player type's kinematics as the agents predict them (librcsc, numba kernels).

Ports of ``rcsc/common/player_type.cpp`` / ``player_type.h`` (PlayerType) and
``rcsc/common/stamina_model.cpp`` (StaminaModel) for the one player type every HFO
player has, with the values the agents believe (``params.AGENT_*``: a top speed of
1.2 and no extra stamina, librcsc's compiled-in defaults). Units: metres, cycles,
m/cycle, degrees, dash power -100..100.
"""

from __future__ import annotations

import math

from hfo_sim.engine import params as P
from hfo_sim.engine.jit import kernel

_DDT = P.DASH_DISTANCE_TABLE
_N_DDT = len(P.DASH_DISTANCE_TABLE)


@kernel
def kick_rate(ball_dist, dir_diff):
    """PlayerType::kickRate: the kick power rate for a ball ``ball_dist`` m away (centres) at ``dir_diff`` deg."""
    return P.KICK_POWER_RATE * (1.0 - 0.25 * abs(dir_diff) / 180.0
                                - 0.25 * (ball_dist - P.BALL_SIZE - P.PLAYER_SIZE) / P.KICKABLE_MARGIN)


@kernel
def cycles_to_reach_distance(dash_dist):
    """PlayerType::cyclesToReachDistance: full-power dashes from rest needed to cover ``dash_dist`` m."""
    if dash_dist <= 0.001:
        return 0
    target = dash_dist - 0.001
    # lower_bound over the increasing table
    lo = 0
    hi = _N_DDT
    while lo < hi:
        mid = (lo + hi) // 2
        if _DDT[mid] < target:
            lo = mid + 1
        else:
            hi = mid
    if lo < _N_DDT:
        return lo + 1
    rest = dash_dist - _DDT[_N_DDT - 1]
    return _N_DDT + int(math.ceil(rest / P.REAL_SPEED_MAX))


@kernel
def effective_turn(moment, speed):
    """PlayerType::effectiveTurn: the body turn (deg) a turn command of ``moment`` gives at ``speed``."""
    return moment / (1.0 + P.INERTIA_MOMENT * speed)


@kernel
def dash_rate(effort):
    """PlayerType::dashRate: acceleration per unit of dash power."""
    return effort * P.DASH_POWER_RATE


@kernel
def discretize_dash_angle(direction):
    """ServerParam::discretizeDashAngle: the dash direction rounded to multiples of 45 degrees."""
    return P.DASH_ANGLE_STEP * round(direction / P.DASH_ANGLE_STEP)


@kernel
def dash_dir_rate(direction):
    """ServerParam::dashDirRate: power rate of a dash ``direction`` deg off the body (1 ahead, 0.4 sideways, 0.6 back)."""
    d = direction
    if d < P.MIN_DASH_ANGLE:
        d = P.MIN_DASH_ANGLE
    elif d > P.MAX_DASH_ANGLE:
        d = P.MAX_DASH_ANGLE
    d = discretize_dash_angle(d)
    if abs(d) > 90.0:
        r = P.BACK_DASH_RATE - (P.BACK_DASH_RATE - P.SIDE_DASH_RATE) * (1.0 - (abs(d) - 90.0) / 90.0)
    else:
        r = P.SIDE_DASH_RATE + (1.0 - P.SIDE_DASH_RATE) * (1.0 - abs(d) / 90.0)
    return min(max(1.0e-5, r), 1.0)


@kernel
def final_speed(dash_power, effort):
    """PlayerType::finalSpeed: the speed repeated dashes of ``dash_power`` converge to."""
    return min(P.AGENT_PLAYER_SPEED_MAX, abs(dash_power) * P.DASH_POWER_RATE * effort / (1.0 - P.PLAYER_DECAY))


@kernel
def dash_power_to_keep_max_speed(effort):
    """PlayerType::getDashPowerToKeepMaxSpeed."""
    required = P.AGENT_PLAYER_SPEED_MAX * (1.0 - P.PLAYER_DECAY) / (effort * P.DASH_POWER_RATE)
    return min(required, P.MAX_DASH_POWER)


@kernel
def dash_power_to_keep_speed(speed, effort):
    """PlayerType::getDashPowerToKeepSpeed (not normalised)."""
    return speed * (1.0 - P.PLAYER_DECAY) / (P.DASH_POWER_RATE * effort)


@kernel
def player_inertia_point(x, y, vx, vy, n_step):
    """PlayerType::inertiaPoint: where a coasting player is after n_step cycles."""
    k = (1.0 - P.PLAYER_DECAY ** n_step) / (1.0 - P.PLAYER_DECAY)
    return x + vx * k, y + vy * k


@kernel
def player_inertia_final_point(x, y, vx, vy):
    """PlayerType::inertiaFinalPoint."""
    k = 1.0 / (1.0 - P.PLAYER_DECAY)
    return x + vx * k, y + vy * k


@kernel
def normalize_accel(vx, vy, accel_angle, accel_mag):
    """PlayerType::normalizeAccel: the dash acceleration magnitude that keeps the speed within player_speed_max.

    Returns (accel_mag, normalised?).
    """
    a = accel_angle * math.pi / 180.0
    mx = vx + accel_mag * math.cos(a)
    my = vy + accel_mag * math.sin(a)
    if mx * mx + my * my > P.AGENT_PLAYER_SPEED_MAX * P.AGENT_PLAYER_SPEED_MAX + 0.0001:
        c = math.cos(-a)
        s = math.sin(-a)
        rx = c * vx - s * vy
        ry = s * vx + c * vy
        max_dash_x = math.sqrt(P.AGENT_PLAYER_SPEED_MAX * P.AGENT_PLAYER_SPEED_MAX - ry * ry)
        return max_dash_x - rx, True
    return accel_mag, False


@kernel
def cycles_to_reach_max_speed(dash_power):
    """PlayerType::cyclesToReachMaxSpeed(dash_power)."""
    accel = abs(dash_power) * P.DASH_POWER_RATE * P.EFFORT_MAX
    speed_max = accel / (1.0 - P.PLAYER_DECAY)
    if speed_max > P.AGENT_PLAYER_SPEED_MAX:
        speed_max = P.AGENT_PLAYER_SPEED_MAX
    decn = 1.0 - (speed_max - 0.01) * (1.0 - P.PLAYER_DECAY) / accel
    return int(math.ceil(math.log(decn) / math.log(P.PLAYER_DECAY)))


@kernel
def catch_probability(dist):
    """PlayerType::getCatchProbability for the default type (no catch-area stretch): 1 within 1.3 m, else 0."""
    return P.CATCH_PROBABILITY if dist <= P.CATCHABLE_AREA else 0.0


# --- StaminaModel (the agent's own prediction of its stamina) -------------------------------------

@kernel
def stamina_simulate_wait(stamina, effort, recovery, capacity):
    """StaminaModel::simulateWait: one cycle of recovery. Returns (stamina, effort, recovery, capacity)."""
    if stamina <= P.RECOVER_DEC_THR * P.STAMINA_MAX:
        if recovery > P.RECOVER_MIN:
            recovery = max(recovery - P.RECOVER_DEC, P.RECOVER_MIN)
    if stamina <= P.EFFORT_DEC_THR * P.STAMINA_MAX:
        if effort > P.EFFORT_MIN:
            effort = max(effort - P.EFFORT_DEC, P.EFFORT_MIN)
    elif stamina >= P.EFFORT_INC_THR * P.STAMINA_MAX:
        if effort < P.EFFORT_MAX:
            effort = min(effort + P.EFFORT_INC, P.EFFORT_MAX)
    inc = min(P.STAMINA_INC_MAX * recovery, P.STAMINA_MAX - stamina)
    stamina += min(inc, capacity)
    capacity = max(0.0, capacity - inc)
    stamina = min(stamina, P.STAMINA_MAX)
    return stamina, effort, recovery, capacity


@kernel
def stamina_simulate_dash(stamina, effort, recovery, capacity, dash_power):
    """StaminaModel::simulateDash: one dash of ``dash_power`` then a cycle of recovery."""
    stamina -= dash_power if dash_power >= 0.0 else dash_power * -2.0
    stamina = max(0.0, stamina)
    return stamina_simulate_wait(stamina, effort, recovery, capacity)


@kernel
def safety_dash_power(stamina, capacity, dash_power):
    """StaminaModel::getSafetyDashPower: ``dash_power`` reduced so stamina stays above the recovery threshold."""
    normalized = min(max(dash_power, P.MIN_DASH_POWER), P.MAX_DASH_POWER)
    required = normalized if normalized > 0.0 else normalized * -2.0
    threshold = -P.AGENT_EXTRA_STAMINA if capacity <= 1.0e-5 else P.RECOVER_DEC_THR * P.STAMINA_MAX + 1.0
    available = max(0.0, stamina - threshold)
    result = min(required, available)
    if normalized < 0.0:
        result *= -0.5
    if abs(result) > abs(normalized):
        return normalized
    return result


@kernel
def max_dash_cycles_saving_recovery(dash_power, stamina, recovery):
    """PlayerType::getMaxDashCyclesSavingRecovery."""
    available = stamina - P.RECOVER_DEC_THR * P.STAMINA_MAX - 1.0
    used = dash_power if dash_power > 0.0 else dash_power * -2.0
    available -= used
    if available < 0.0:
        return 0
    one_cycle = used - P.STAMINA_INC_MAX * recovery
    return int(math.floor(available / one_cycle))
