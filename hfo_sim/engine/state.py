"""The state of a batch of HFO fields: numpy record arrays that the kernels read and write in place.

A batch holds ``B`` independent fields. Every field has ``n_slots`` player slots,
offense first (the server's LEFT side, attacking x = +52.5), then defense (RIGHT;
the goalie, if any, is the first defense slot), one ball and one game record.

- ``players[b, k]`` (:data:`PLAYER`): position (m), velocity (m/cycle), the
  acceleration pushed by this cycle's commands (m/cycle^2), body direction (degrees,
  [-180, 180)), stamina, effort, recovery, stamina capacity, identity (side +1/-1,
  uniform number, goalie), the catch ban (cycles), the tackle freeze (cycles),
  this cycle's collision flags, an attacker's vision (neck, view width, librcsc's
  per-direction counts: :mod:`hfo_sim.engine.vision`),
  the body command chosen for this cycle (``cmd``, ``cmd_a``, ``cmd_b``: see
  :mod:`hfo_sim.engine.server`) and what the behaviours remember between cycles
  (e.g. the goalie's last catch time, ``catch_time``).
- ``ball[b]`` (:data:`BALL`): position, velocity, pushed acceleration, collision flag.
- ``game[b]`` (:data:`GAME`): the trial (server time since the trial began, status,
  the referee's memory), the server cycles since the field was made (``server_time``),
  the settings (frames per trial, untouched time, noise on or off) and the field's own
  random stream (xoshiro256** state, :mod:`hfo_sim.engine.rng`).
- ``intercept[b, k]`` (:data:`INTERCEPT`), ``intercept_info[b, k, :]``
  (:data:`INTERCEPT_INFO`) and ``intercept_snap[b]``: the librcsc InterceptTable of the
  agent in slot k for the current cycle and the input snapshot it was computed from
  (:mod:`hfo_sim.engine.intercept`).

Inside numba kernels one field is a :data:`Field` (views into the batch arrays), so
a behaviour reads ``f.pl[k].x`` and writes ``f.pl[k].cmd``.
"""

from __future__ import annotations

from collections import namedtuple

import numpy as np

from hfo_sim.engine import params as P

# body commands (one per player per cycle, as the server allows)
CMD_NONE = 0
CMD_DASH = 1      # cmd_a: power (-100..100), cmd_b: direction relative to the body (deg)
CMD_TURN = 2      # cmd_a: moment (deg, -180..180)
CMD_KICK = 3      # cmd_a: power (0..100), cmd_b: direction relative to the body (deg)
CMD_CATCH = 4     # cmd_a: direction relative to the body (deg)
CMD_TACKLE = 5    # cmd_a: direction relative to the body (deg), cmd_b: 1.0 asks for a foul, 0.0 not

#: ``catch_time`` of a player that has not caught in this trial: every catch is allowed
CATCH_TIME_NEVER = -1000

# view widths (librcsc ViewWidth; cones of 45, 90, 180 deg without synch_see, engine/vision.py)
NARROW = 0
NORMAL = 1
WIDE = 2
# librcsc SeeState::Timing in a synch-mode server without synch_see (engine/vision.py): no synchronisation,
# or the phase the agent believes its last see had (0 ms, 50 ms, 22.5 ms after the sense_body)
SEE_NOSYNCH = 0
SEE_0_00 = 1
SEE_50_0 = 2
SEE_22_5 = 3
SEE_SYNCHED_START = SEE_22_5
# a view action a behaviour sets for this cycle (PlayerAgent::setViewAction)
VA_NONE = 0          # none: the width stays
VA_TACTICAL = 1      # agent2d View_Tactical
VA_SYNCH = 2         # librcsc View_Synch (normal after a see timed 0_00, else narrow)
VA_NORMAL = 3        # View_Normal
VA_WIDE = 4          # View_Wide
# a neck action a behaviour sets for this cycle (PlayerAgent::setNeckAction)
NA_NONE = 0          # no turn_neck
NA_SCAN = 1          # Neck_ScanField
NA_BALL_OR_SCAN = 2  # Neck_TurnToBallOrScan(neck_thr)
NA_TURN_TO_BALL = 3  # Neck_TurnToBall
NA_OFF_INTERCEPT = 4  # agent2d Neck_OffensiveInterceptNeck
NA_GOALIE_OR_SCAN = 5  # Neck_TurnToGoalieOrScan(neck_thr)
NA_RECEIVER = 6      # agent2d Neck_TurnToReceiver (a dribble chain)
NA_POINT = 7         # Neck_TurnToPoint(neck_px, neck_py)
DIR_DIVS = 72        # librcsc WorldModel::DIR_CONF_DIVS: directions of 5 degrees

SIDE_OFFENSE = 1  # rcssserver LEFT
SIDE_DEFENSE = -1  # rcssserver RIGHT

PLAYER = np.dtype([
    ("x", "f8"), ("y", "f8"), ("vx", "f8"), ("vy", "f8"), ("ax", "f8"), ("ay", "f8"),
    ("body", "f8"),
    ("stamina", "f8"), ("effort", "f8"), ("recovery", "f8"), ("capacity", "f8"),
    ("side", "i1"), ("unum", "i1"), ("goalie", "b1"), ("enabled", "b1"),
    ("catch_ban", "i2"),
    ("tackle_cycles", "i2"),    # rcssserver Player::tackleCycles(): > 0 frozen after a tackle
    ("collided", "b1"), ("collided_ball", "b1"), ("collided_post", "b1"),
    ("col_x", "f8"), ("col_y", "f8"), ("col_n", "i2"),   # scratch of Stadium::collisions
    ("cmd", "i1"), ("cmd_a", "f8"), ("cmd_b", "f8"),
    ("kicked", "b1"),           # a kick command of this player took effect this cycle
    ("kick_ax", "f8"), ("kick_ay", "f8"),   # the acceleration that kick gave the ball (m/cycle^2)
    ("action", "i1"),           # the high-level action played this cycle (hfo_sim Action), -1 none
    # --- what behaviours keep between cycles -------------------------------------------------
    # agent2d's ShootGenerator keeps its course list between calls; Agent::doSmartKick reads its
    # first element even when a call found no course (see hfo_sim/engine/shoot.py)
    ("shoot_mem_x", "f8"), ("shoot_mem_y", "f8"), ("shoot_mem_speed", "f8"),
    # a queued intention (librcsc SoccerIntention), e.g. agent2d's IntentionNormalDribble
    ("int_kind", "i1"), ("int_i", "i4", (4,)), ("int_f", "f8", (8,)),
    # librcsc WorldModel's line estimates, smoothed with last cycle's value (updateOurDefenseLine,
    # updateTheirDefenseLine = offsideLineX in PlayOn), and agent2d Strategy::get_normal_dash_power's
    # static recover mode: per agent process in HFO, so kept across trials (see engine/strategy.py)
    ("our_defense_line_x", "f8"), ("their_defense_line_x", "f8"), ("recover_mode", "b1"),
    # librcsc WorldModel::lastKickerSide (updateLastKicker, engine/intercept.py): the side (+1/-1, 0
    # neutral) the agent believes kicked last, and the ball state it saw last cycle (BallObject's state
    # record, with the believed velocity) and when; per agent process in HFO, so kept across trials
    ("last_kicker_side", "i1"), ("lk_time", "i4"),
    ("lk_ball_x", "f8"), ("lk_ball_y", "f8"), ("lk_ball_vx", "f8"), ("lk_ball_vy", "f8"),
    # agent2d's FieldAnalyzer::can_shoot_from keeps its angle threshold in a function-local static set by
    # the agent's first call (20 or 15 deg, see hfo_sim/engine/chain_action.py); 0 until then; trial
    # resets keep it (one agent process lives for the whole HFO run)
    ("csf_angle_thr", "f8"),
    # librcsc SelfObject::catchTime(): the cycle (game.time) the goalie's world model dates its
    # last catch to (the cycle after the catch command); CATCH_TIME_NEVER before any catch
    ("catch_time", "i4"),
    # --- vision (engine/vision.py; attackers only): per agent process and server player, kept across trials
    ("neck", "f8"),             # neck angle relative to the body (deg, -90..90), as the server committed it
    ("view_width", "i1"),       # view width (NARROW, NORMAL, WIDE)
    ("see_calls", "i1"),        # rcssserver VisualSenderPlayer's call counter
    ("see_till", "i2"),         # librcsc SeeState::cyclesTillNextSee
    ("see_timing", "i1"),       # librcsc SeeState::lastTiming (engine/vision.py SEE_*: NOSYNCH, 0_00, 50_0, 22_5)
    ("seen_now", "b1"),         # a see message arrived this cycle before the decision
    ("dir_count", "i1", (DIR_DIVS,)),   # librcsc WorldModel::dirCount: cycles since each direction was seen
    ("chain_ready", "b1"),      # agent2d ActionChainHolder::initialized(): the agent has run DRIBBLE
    ("view_act", "i1"), ("neck_act", "i1"), ("neck_thr", "i1"),   # this cycle's view / neck action
    ("neck_px", "f8"), ("neck_py", "f8"),                           # its point (NA_POINT)
], align=True)

BALL = np.dtype([
    ("x", "f8"), ("y", "f8"), ("vx", "f8"), ("vy", "f8"), ("ax", "f8"), ("ay", "f8"),
    ("collided", "b1"),
], align=True)

GAME = np.dtype([
    ("time", "i4"),             # server cycles since the trial began (the HFO log's duration)
    ("status", "i1"),           # hfo_sim Status
    ("n_off", "i1"), ("n_def", "i1"),
    ("frames_per_trial", "i4"), ("untouched_time", "i4"),
    ("offense_on_ball", "i1"),  # HFO's hfo_offense_on_ball: 0 off, k > 0 the k-th attacker, -1 a random one
    ("noise", "f8"),            # 1.0: the server's noise (ball_rand, player_rand, kick_rand); 0.0: none
    # HFORef's memory
    ("prev_bx", "f8"), ("prev_by", "f8"),
    ("untouched", "i4"), ("take_time", "i4"),
    ("holder_side", "i1"), ("holder_unum", "i1"),
    # the field's random stream
    ("rng", "u8", (4,)),
    # tallies of the trial
    ("kicks", "i4"),
    # server cycles since the field was made (not reset by trials): the phase of the see timing
    ("server_time", "i4"),
    # the intercept snapshot is trusted without comparing while set (intercept.freeze_tables), and
    # the frozen phase's number (the kickable answers of world.py cached in it)
    ("ic_frozen", "b1"), ("ic_phase", "i4"),
], align=True)

#: librcsc InterceptInfo (rcsc/player/intercept_table.h): one way for the agent to get the ball.
INFO_NORMAL = 0        # InterceptInfo::NORMAL: without exhausting stamina
INFO_EXHAUST = 100     # InterceptInfo::EXHAUST: recovery may be consumed
INTERCEPT_INFO = np.dtype([
    ("mode", "i1"),             # INFO_NORMAL or INFO_EXHAUST
    ("turn", "i4"),             # turn cycles
    ("dash", "i4"),             # dash cycles (reach cycle = turn + dash)
    ("power", "f8"),            # first dash power
    ("angle", "f8"),            # first dash direction relative to the body (deg)
    ("self_x", "f8"), ("self_y", "f8"),   # the agent's final position
    ("ball_dist", "f8"),        # final distance to the ball (m)
    ("stamina", "f8"),          # final stamina
], align=True)
#: capacity of one agent's InterceptInfo list (librcsc reserves (30 + 2) * 2; at most 16 are used)
INTERCEPT_INFO_MAX = 64

#: librcsc InterceptTable (rcsc/player/intercept_table.cpp) as the agent in one slot computes it.
INTERCEPT = np.dtype([
    ("valid", "b1"),            # computed for the field's current snapshot
    ("n_info", "i2"),           # entries of intercept_info[k] in use (InterceptTable::selfCache())
    ("self_reach", "i4"), ("self_exhaust_reach", "i4"),
    ("mate_reach", "i4"), ("second_mate_reach", "i4"), ("goalie_reach", "i4"),
    ("opp_reach", "i4"), ("second_opp_reach", "i4"),
    ("fastest_mate", "i2"), ("second_mate", "i2"),   # slots, -1 none
    ("fastest_opp", "i2"), ("second_opp", "i2"),
    ("ball_vx", "f8"), ("ball_vy", "f8"),   # the ball's velocity in the agent's world model
    ("last_kicker_side", "i1"),            # the agent's lastKickerSide the table was computed with
    # predictLongStep stopped after its first solution (intercept.complete_self_cache resumes it):
    ("long_pending", "b1"), ("long_save_recovery", "b1"),
    ("long_cycle", "i4"), ("long_max_loop", "i4"), ("long_max_cycle", "i4"),   # next cycle, loop end, max_cycle
    ("long_bx", "f8"), ("long_by", "f8"), ("long_bvx", "f8"), ("long_bvy", "f8"),   # the ball at long_cycle - 1
    # PlayerIntercept's scan of this slot's player, shared by the viewers that believe the same ball
    # (intercept._pi_predict): valid, the believed ball velocity and cache size it used, the first cycle (-1 none)
    ("pi_valid", "b1"), ("pi_bvx", "f8"), ("pi_bvy", "f8"), ("pi_nbc", "i4"), ("pi_cycle", "i4"),
    # existKickableTeammate / existKickableOpponent as this slot's agent sees them, kept for the frozen
    # phase numbered *_phase (world.exist_kickable_teammate, exist_kickable_opponent)
    ("kick_mate_phase", "i4"), ("kick_mate", "b1"), ("kick_opp_phase", "i4"), ("kick_opp", "b1"),
], align=True)
#: the intercept snapshot: time, ball (x, y, vx, vy), noise, then per slot
#: x, y, vx, vy, body, stamina, effort, recovery, capacity, enabled
INTERCEPT_SNAP_HEAD = 6
INTERCEPT_SNAP_SLOT = 11

#: the most player slots a field can have (HFO's 10 attackers and 11 defenders): the size of the
#: kernels' per-slot working arrays (hfo_sim.engine.jit.stack_array)
MAX_SLOTS = len(P.HFO_OFFENSE_ORDER) + len(P.HFO_DEFENSE_ORDER)

#: One field inside a kernel: ``pl`` the (n_slots,) player records, ``ball`` and ``game`` records;
#: ``ic`` (n_slots,) INTERCEPT records, ``ic_info`` (n_slots, INTERCEPT_INFO_MAX) INTERCEPT_INFO
#: records and ``ic_snap`` the float snapshot they were computed from.
Field = namedtuple("Field", ["pl", "ball", "game", "ic", "ic_info", "ic_snap"])


class Batch:
    """``B`` fields of ``n_off`` attackers and ``n_def`` defenders (the first defender is the goalie).

    Arrays: ``players`` (B, n_off + n_def) of :data:`PLAYER`, ``ball`` (B,) of
    :data:`BALL`, ``game`` (B,) of :data:`GAME`; the agents' intercept tables
    ``intercept`` (B, n) of :data:`INTERCEPT`, ``intercept_info`` (B, n,
    INTERCEPT_INFO_MAX) of :data:`INTERCEPT_INFO`, ``intercept_snap`` (B, 6 + 10 n).
    Construction only allocates and sets identities;
    :func:`hfo_sim.engine.trial.reset_field` starts a trial.
    """

    def __init__(self, n_fields: int, n_off: int, n_def: int, frames_per_trial: int = 200,
                 untouched_time: int = 100, noise: bool = True, offense_on_ball: int = 0):
        if not 0 <= n_off <= len(P.HFO_OFFENSE_ORDER) or not 0 <= n_def <= len(P.HFO_DEFENSE_ORDER):
            raise ValueError(f"a field holds 0 to {len(P.HFO_OFFENSE_ORDER)} attackers and 0 to "
                             f"{len(P.HFO_DEFENSE_ORDER)} defenders, got {n_off} and {n_def}")
        n = n_off + n_def
        self.n_fields = n_fields
        self.n_off = n_off
        self.n_def = n_def
        self.players = np.zeros((n_fields, n), dtype=PLAYER)
        self.ball = np.zeros(n_fields, dtype=BALL)
        self.game = np.zeros(n_fields, dtype=GAME)
        self.intercept = np.zeros((n_fields, n), dtype=INTERCEPT)
        self.intercept_info = np.zeros((n_fields, n, INTERCEPT_INFO_MAX), dtype=INTERCEPT_INFO)
        self.intercept_snap = np.zeros((n_fields, INTERCEPT_SNAP_HEAD + INTERCEPT_SNAP_SLOT * n))
        pl = self.players
        off = P.offense_unums(n_off)
        dfn = P.defense_unums(n_def)
        for k in range(n):
            if k < n_off:
                pl["side"][:, k] = SIDE_OFFENSE
                pl["unum"][:, k] = off[k]
            else:
                pl["side"][:, k] = SIDE_DEFENSE
                pl["unum"][:, k] = dfn[k - n_off]
                pl["goalie"][:, k] = dfn[k - n_off] == 1
        pl["enabled"] = True
        pl["action"] = -1
        pl["lk_time"] = -1
        pl["stamina"] = P.STAMINA_MAX
        pl["effort"] = P.EFFORT_MAX
        pl["recovery"] = 1.0
        pl["capacity"] = P.STAMINA_CAPACITY
        pl["catch_time"] = CATCH_TIME_NEVER
        # an HFO agent's see synchronisation in PlayOn (engine/vision.py), at a cycle of phase 0: narrow
        # view, the server's visual counter at 1, SeeState's timing at 22_5, one cycle to the next see
        pl["view_width"] = NARROW
        pl["see_calls"] = 1
        pl["see_timing"] = SEE_SYNCHED_START
        pl["see_till"] = 1
        pl["dir_count"] = 10         # WorldModel(): 1000, min(10, count + 1) at the first update
        g = self.game
        g["n_off"] = n_off
        g["n_def"] = n_def
        g["frames_per_trial"] = frames_per_trial
        g["untouched_time"] = untouched_time
        g["noise"] = 1.0 if noise else 0.0
        g["offense_on_ball"] = offense_on_ball
        #: the bytes of each field's player, ball and game records, (B, bytes) uint8 views of the
        #: arrays above: a field's records copied or put back in one memory copy each (numpy copies
        #: a structured record field by field, about ten times slower)
        self.record_bytes = tuple(a.view(np.uint8).reshape(n_fields, -1)
                                  for a in (self.players, self.ball, self.game))

    def field(self, b: int) -> Field:
        """The Python view of field b (records are views: writes go to the batch)."""
        return Field(self.players[b], self.ball[b], self.game[b],
                     self.intercept[b], self.intercept_info[b], self.intercept_snap[b])

    @property
    def arrays(self) -> tuple:
        """The batch's arrays in :data:`Field` order, for kernels that take a whole batch: inside one,
        ``Field(arrays[0][b], arrays[1][b], ...)`` is field b."""
        return (self.players, self.ball, self.game, self.intercept, self.intercept_info, self.intercept_snap)

