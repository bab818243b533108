"""One cycle of HFO on a field: every player's world model and choice, then the server (numba kernels).

What each player does in a cycle, in the order the platform's processes do it:

- every attacker counts the cycle and takes the see messages that arrive before its
  decision (:func:`hfo_sim.engine.vision.vision_sense`);
- every agent updates its world model (librcsc ``WorldModel::updateJustBeforeDecision``:
  the defense and offside lines, :func:`hfo_sim.engine.strategy.update_lines`, and who
  kicked last, :func:`hfo_sim.engine.intercept.update_last_kicker`; the intercept table
  is computed when a behaviour first asks for it);
- an attacker carries out its high-level action for this cycle, as HFO's
  ``Agent::actionImpl`` does (LARG/HFO ``src/agent.cpp``): SHOOT = ``doSmartKick``
  (:func:`hfo_sim.engine.shoot.do_smart_kick`), PASS = ``doPassTo`` to the nearest or
  farthest teammate (:func:`hfo_sim.engine.passing.do_pass_to`), DRIBBLE = ``doDribble``
  (:func:`hfo_sim.engine.dribble.do_dribble`), MOVE = ``doMove``
  (:func:`hfo_sim.engine.basic_move.bhv_basic_move`), NOOP = no body command; then its
  view and neck actions and the see after the decision
  (:func:`hfo_sim.engine.vision.vision_act`);
- the goalie plays agent2d's ``RoleGoalie`` (:func:`hfo_sim.engine.goalie.goalie_act`)
  on the field turned by 180 degrees (:mod:`hfo_sim.engine.frame`), as the server
  shows it to the right side;
- then the server carries out the commands and moves everything
  (:func:`hfo_sim.engine.server.server_cycle`).

Attackers choose only in cycles where they can kick (``is_kickable``); in every other
cycle they play MOVE. HFO's Python agents take three NOOP steps after a trial ends
(``HFOEnvironment::step``, ``src/HFO.cpp``), the last two of which fall in the next
trial's first cycles: attackers send no command in cycles 0 and 1 of a trial
(``STARTUP_NOOP_CYCLES``), while the goalie already moves.
"""

from __future__ import annotations

import numpy as np

from hfo_sim.engine import params as P
from hfo_sim.engine.basic_move import bhv_basic_move
from hfo_sim.engine.dribble import do_dribble
from hfo_sim.engine.frame import copy_back, mirror_into
from hfo_sim.engine.goalie import goalie_act
from hfo_sim.engine.intercept import freeze_tables, thaw_tables, update_last_kicker
from hfo_sim.engine.jit import alloc_kernel, kernel
from hfo_sim.engine.kicking import smart_kick
from hfo_sim.engine.movement import go_to_point, turn_to_ball
from hfo_sim.engine.passing import do_pass_to
from hfo_sim.engine.server import server_cycle
from hfo_sim.engine.shoot import do_smart_kick
from hfo_sim.engine.state import SIDE_OFFENSE, Field
from hfo_sim.engine.strategy import update_lines
from hfo_sim.engine.vision import set_default_actions, vision_act, vision_sense
from hfo_sim.engine.world import command_catch, command_dash, command_turn, is_kickable

# high-level actions (values of hfo_sim.constants.Action, plus NOOP)
SHOOT = 0
PASS_NEAR = 1
PASS_FAR = 2
DRIBBLE = 3
MOVE = 4
NOOP = 5

STARTUP_NOOP_CYCLES = 2       # HFOEnvironment::step's NOOPs after a terminal status that reach the next trial


@kernel
def pass_receiver(f, k, far):
    """The nearest (far=False) or farthest teammate of attacker k by distance from k, -1 if none.

    HFO's high-level features list teammates sorted by distance from the player
    (``teammatesFromSelf``), so PASS to the first or last of them.
    """
    best = -1
    best_d = 0.0
    p = f.pl[k]
    for j in range(f.pl.shape[0]):
        q = f.pl[j]
        if j == k or not q.enabled or q.side != p.side:
            continue
        d = (q.x - p.x) ** 2 + (q.y - p.y) ** 2
        if best < 0 or (d > best_d if far else d < best_d):
            best = j
            best_d = d
    return best


@kernel
def attacker_act(f, k, action):
    """Agent::actionImpl of HFO for attacker k and a high-level action; returns the action's status."""
    f.pl[k].action = action
    set_default_actions(f.pl[k])
    ok = False                                     # NOOP
    if action == SHOOT:
        ok = do_smart_kick(f, k)
    elif action == PASS_NEAR or action == PASS_FAR:
        r = pass_receiver(f, k, action == PASS_FAR)
        if r >= 0:
            ok = do_pass_to(f, k, r)
    elif action == DRIBBLE:
        ok = do_dribble(f, k)
    elif action == MOVE:
        ok = bhv_basic_move(f, k)
    vision_act(f, k)
    return ok


@kernel
def update_world_models(f, m):
    """Every agent's per-cycle world-model update; the defense's on the mirrored field ``m``, refreshed here."""
    vision_sense(f)
    n = f.pl.shape[0]
    for k in range(n):
        if f.pl[k].enabled and f.pl[k].side == SIDE_OFFENSE:
            update_lines(f, k)
            update_last_kicker(f, k)
    mirror_into(f, m)
    for k in range(n):
        if m.pl[k].enabled and m.pl[k].side != SIDE_OFFENSE:
            update_lines(m, k)
            update_last_kicker(m, k)


@kernel
def defense_act(f, m):
    """The defense's commands: the goalie's RoleGoalie on the mirrored field, copied back into ``f``."""
    for k in range(f.pl.shape[0]):
        q = m.pl[k]
        if q.enabled and q.side != SIDE_OFFENSE:
            if q.goalie:
                goalie_act(m, k)
            copy_back(m, f, k)


@kernel
def attacker_action(f, k, requested):
    """The action attacker k plays this cycle: NOOP at a trial's start, ``requested`` when it can kick, else MOVE."""
    if f.game.time < STARTUP_NOOP_CYCLES:
        return NOOP
    if is_kickable(f, k):
        return requested
    return MOVE


@kernel
def play_cycle(f, m, requested):
    """One cycle: world models, every player's command, the server. ``requested[k]``: attacker k's ball action."""
    update_world_models(f, m)
    n_off = f.game.n_off
    freeze_tables(f)
    for k in range(n_off):
        attacker_act(f, k, attacker_action(f, k, requested[k]))
    thaw_tables(f)
    freeze_tables(m)
    defense_act(f, m)
    thaw_tables(m)
    server_cycle(f)


@kernel
def deciders(f, out):
    """Fill ``out`` with the attackers that decide this cycle (they can kick, past the startup NOOPs); count."""
    n = 0
    if f.game.status != 0 or f.game.time < STARTUP_NOOP_CYCLES:
        return 0
    for k in range(f.game.n_off):
        if f.pl[k].enabled and is_kickable(f, k):
            out[n] = k
            n += 1
    return n


@alloc_kernel
def run_fields_to_decision(fields, mirrors, which, requested, max_cycles, dec_out):
    """Play each field ``b = which[j]`` to its next decision: one cycle with ``requested[j]``, then MOVE cycles.

    Field b stops when one of its attackers can decide, its trial ends or it has played
    ``max_cycles`` cycles. ``dec_out[j]`` (n_off + 1 ints) receives the deciders of the cycle
    reached (:func:`deciders`): their count, then the attackers. Fields are independent: field
    b's play depends only on field b's state. ``fields`` and ``mirrors`` are
    :attr:`hfo_sim.engine.state.Batch.arrays` (every field of a batch has the same attackers).
    """
    moves = np.full(requested.shape[1], MOVE, dtype=np.int64)
    for j in range(which.shape[0]):
        b = which[j]
        f = Field(fields[0][b], fields[1][b], fields[2][b], fields[3][b], fields[4][b], fields[5][b])
        m = Field(mirrors[0][b], mirrors[1][b], mirrors[2][b], mirrors[3][b], mirrors[4][b], mirrors[5][b])
        out = dec_out[j, 1:]
        play_cycle(f, m, requested[j])
        n = 1
        while f.game.status == 0 and n < max_cycles and deciders(f, out) == 0:
            play_cycle(f, m, moves)
            n += 1
        dec_out[j, 0] = deciders(f, out)


# --- a keeper written in Python (scripted_keeper interface) ---------------------------------------
KEEPER_NONE = 0
KEEPER_MOVE = 1      # a, b: the point (global)
KEEPER_KICK = 2      # a, b: the target (global); c: the first ball speed
KEEPER_CATCH = 3
KEEPER_DASH = 4      # a: power, b: direction relative to the body (deg)
KEEPER_TURN = 5      # a: the body turn wanted (deg)

MOVE_DIST_THR = 0.25      # HFO's MOVE_TO: Body_GoToPoint(point, 0.25, max dash power) (src/agent.cpp)
KICK_MAX_STEP = 3         # HFO's KICK_TO: Body_SmartKick(point, speed, speed * 0.99, 3)
KICK_SPEED_THR = 0.99


@kernel
def play_attackers(f, m, requested):
    """The world models and the attackers' commands of a cycle (the defense is chosen elsewhere)."""
    update_world_models(f, m)
    freeze_tables(f)
    for k in range(f.game.n_off):
        attacker_act(f, k, attacker_action(f, k, requested[k]))
    thaw_tables(f)


@kernel
def keeper_command(f, m, k, kind, a, b, c):
    """Carry out a Python keeper's command for slot k as HFO's low-level actions would (on the mirrored field).

    MOVE runs to the point (Body_GoToPoint, then Body_TurnToBall once there), KICK is
    HFO's KICK_TO (Body_SmartKick), CATCH the goalie's catch toward the ball, DASH and
    TURN the raw body commands. Coordinates are global; the mirrored field sees them turned.
    """
    if kind == KEEPER_MOVE:
        if not go_to_point(m, k, -a, -b, MOVE_DIST_THR, P.MAX_DASH_POWER):
            turn_to_ball(m, k, 1)
    elif kind == KEEPER_KICK:
        smart_kick(m, k, -a, -b, c, c * KICK_SPEED_THR, KICK_MAX_STEP)
    elif kind == KEEPER_CATCH:
        command_catch(m, k)
    elif kind == KEEPER_DASH:
        command_dash(m, k, a, b)
    elif kind == KEEPER_TURN:
        command_turn(m, k, a)
    copy_back(m, f, k)
