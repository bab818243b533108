"""Episodes logged to rerun (``.rrd`` files) for replay in the rerun viewer (rerun-sdk 0.41).

Units: metres and cycles for HFO (1 cycle = 100 ms, velocities in m/cycle), cells
and steps for the grid domains (a step is logged as one cycle).

One file holds one recording (one run of an experiment, or whatever an
:class:`EpisodeRecorder` is fed). Its layout:

Timelines
    ``cycle``: a global, file-wide sequence. A recorded episode occupies
    ``[start, start + episode_cycles]``; consecutive recorded episodes are separated
    by ``EPISODE_GAP`` empty cycles, so every episode has its own time range.
    ``episode_cycle``: the cycle within the episode (HFO: 1..N, the state after each
    simulated cycle; grids: 0..N, the start cell and the cell after every step).
    ``episode``: the index of the recorded episode in this file (0, 1, ...); the
    runner's own episode number is a label (evaluation episodes share one).

Entities (rerun's 2D views use image coordinates, y pointing down, and this is not
configurable (``re_view_spatial::image_view_coordinates``, rerun issue #1387), so every
y -- positions and vectors -- is logged negated: the field shows with +y up, x to the
right, the goal on the right; read-back values are (x, -y))
    ``/world/pitch/*`` (static): HFO half field, penalty area, goal area, penalty arc,
    centre circle, goal net and posts, drawn to scale as line strips; grids: the cell lines.
    ``/world/offense``, ``/world/keeper``: the players to scale (radius 0.3 m), labelled
    ``offense_<i> <ACTION>`` (the macro-action running in that cycle) and ``keeper``.
    ``/world/ball``: the ball (drawn with a fixed 4-point radius so it stays visible;
    its true radius is 0.085 m).
    ``/world/velocity``: one arrow per body, its velocity in m/cycle drawn as metres
    (the displacement of the next cycle).
    ``/world/holder``: the kickable area (1.085 m) of the ball holder, a translucent disc.
    ``/world/kicks``: each kick as an arrow from the ball (where it was when kicked) along
    the ball's velocity v in the kick's cycle, of length |v| / (1 - 0.94): where the ball
    rolls if nothing stops it (SPEC section 1: decay 0.94 per cycle); labelled with the
    action (SHOOT, PASS_NEAR, PASS_FAR, DRIBBLE; the keeper's kick ``CLEAR``); shown for
    ``KICK_SHOW_CYCLES`` cycles. The event log gives each kick's velocity change dv.
    ``/features/offense_<i>``: the six HFO features (SPEC section 3), six scalars per cycle
    in ``FEATURE_NAMES`` order, one named series each.
    ``/reward``: the shared reward of each cycle (non-zero only at the end).
    ``/events``: text log: episode start (its labels), decisions (DEBUG), events passed to
    :meth:`EpisodeRecorder.log_event` (e.g. a shared Q-value), the outcome.
    ``/episodes``: one row per recorded episode at its start cycle (``rr.AnyValues``):
    index, labels (run, episode, phase, method, ...), outcome, start, end, cycles.
    ``/meta`` (static): domain ("hfo", "predator-prey", "spread"), n_agents, size.
    Grids: ``/world/agents`` (labelled ``predator_<i> <Move>`` / ``agent_<i> <Move>``),
    ``/world/prey`` (Predator-Prey), ``/world/landmarks`` (Spread, static).

Cost: an episode that is not selected (mode ``eval`` in training, or any other known
in advance) installs nothing. In mode ``goals`` the outcome is unknown until the end,
so every episode is buffered: the HFO ``cycle_hook`` copies the game's state mirrors
into a preallocated flat Python list (about 0.8 µs per cycle, ``hook_us_per_cycle`` of
``hfo_sim.benchmarks.recording``, against about 50 µs for the cycle itself; storing the
same values element by element into a numpy array costs about three times as much), and only an
episode that ends in success is converted to numpy and queued; queued episodes are
sent with one ``send_columns`` per entity every ``FLUSH_CYCLES`` cycles and at ``close()``
(rerun's cost per call, about 0.3-0.5 ms, would otherwise dominate short episodes), so
the file is complete only after ``close()``.
Grid cores have no hook: while an episode is buffered the core's ``step`` is shadowed
by an instance attribute that calls it and copies the cells (removed at the episode end).

Success ("goals"): ``GOAL`` (HFO), ``CAPTURED`` (Predator-Prey), ``COVERED`` (Spread).
"""

from __future__ import annotations

import math
import weakref
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from hfo_sim.constants import (
    BALL_DECAY, GOAL_DEPTH, GOAL_HALF_WIDTH, KICKABLE_DISTANCE, MAX_R, PENALTY_AREA_HALF_WIDTH, PENALTY_AREA_X,
    PITCH_HALF_LENGTH, PITCH_HALF_WIDTH, PLAYER_RADIUS, POST_RADIUS, Action, Status,
)

__all__ = ["APPLICATION_ID", "EPISODE_GAP", "EpisodeRecorder", "MODES", "SUCCESS_STATUSES",
           "env_recorder", "every_nth_evaluation", "features_table", "recording_path", "sweep_recorder", "hfo_blueprint", "grid_blueprint"]

APPLICATION_ID = "hfo_sim"
MODES = ("goals", "eval", "all")
SUCCESS_STATUSES = frozenset({"GOAL", "CAPTURED", "COVERED"})
TIMELINE = "cycle"
EPISODE_TIMELINE = "episode"
EPISODE_CYCLE_TIMELINE = "episode_cycle"
EPISODE_GAP = 10                 # empty global cycles between two recorded episodes
KICK_SHOW_CYCLES = 5             # a kick arrow stays visible this many cycles
FLUSH_CYCLES = 2_000             # recorded cycles batched before they are sent (and at close)
SERIES_WINDOW = 200              # cycles of features / reward shown before the time cursor

# Field drawing details absent from constants.py: rcssserver's field geometry
# (goal area 5.5 m x 18.32 m, penalty spot 11 m, circle radius 9.15 m).
GOAL_AREA_LENGTH = 5.5
GOAL_AREA_HALF_WIDTH = 9.16
PENALTY_SPOT_DISTANCE = 11.0
CIRCLE_RADIUS = 9.15

OFFENSE_COLOUR = (255, 215, 0)   # HFO's offense (the left team) in yellow
KEEPER_COLOUR = (200, 40, 200)
BALL_COLOUR = (255, 255, 255)
LINE_COLOUR = (235, 235, 235)
POST_COLOUR = (255, 80, 80)
HOLDER_COLOUR = (0, 200, 255, 90)
KICK_COLOUR = (255, 140, 0)
GRASS = (30, 110, 45)
BALL_UI_RADIUS = -4.0            # negative radius: UI points

_ACTION_NAMES = tuple(a.name for a in Action)
TEXT_LEVELS = ("TRACE", "DEBUG", "INFO", "WARN", "ERROR", "CRITICAL")    # rerun's TextLog levels


def _status_name(status) -> str:
    if isinstance(status, Status):
        return status.name
    if isinstance(status, str) and status:
        return status
    raise TypeError(f"status must be a Status or a non-empty status string, got {status!r}")


def _flip(xy: np.ndarray) -> np.ndarray:
    """Field (x, y) to view coordinates (x, -y): rerun's 2D views point y down."""
    out = np.array(xy, dtype=np.float64)
    out[..., 1] *= -1.0
    return out


def _circle(cx: float, cy: float, r: float, a0: float = 0.0, a1: float = 2 * math.pi, n: int = 48):
    t = np.linspace(a0, a1, n)
    return np.stack([cx + r * np.cos(t), cy + r * np.sin(t)], axis=1)


def pitch_strips() -> dict[str, list[np.ndarray]]:
    """The HFO half field as polylines in field coordinates (m), by entity name."""
    L, W = PITCH_HALF_LENGTH, PITCH_HALF_WIDTH
    gw, gd = GOAL_HALF_WIDTH, GOAL_DEPTH
    px, pw = PENALTY_AREA_X, PENALTY_AREA_HALF_WIDTH
    spot = L - PENALTY_SPOT_DISTANCE
    # the penalty arc: the part of the 9.15 m circle round the spot outside the area
    half = math.acos((spot - px) / CIRCLE_RADIUS)
    return {
        "lines": [np.array([[0, -W], [L, -W], [L, W], [0, W], [0, -W]], float)],
        "penalty_area": [np.array([[L, -pw], [px, -pw], [px, pw], [L, pw]], float),
                         np.array([[L - GOAL_AREA_LENGTH, -GOAL_AREA_HALF_WIDTH],
                                   [L - GOAL_AREA_LENGTH, GOAL_AREA_HALF_WIDTH]], float),
                         np.array([[L, -GOAL_AREA_HALF_WIDTH], [L - GOAL_AREA_LENGTH, -GOAL_AREA_HALF_WIDTH]], float),
                         np.array([[L, GOAL_AREA_HALF_WIDTH], [L - GOAL_AREA_LENGTH, GOAL_AREA_HALF_WIDTH]], float),
                         _circle(spot, 0.0, CIRCLE_RADIUS, math.pi - half, math.pi + half, 24)],
        "centre_circle": [_circle(0.0, 0.0, CIRCLE_RADIUS, -math.pi / 2, math.pi / 2, 32)],
        "goal": [np.array([[L, -gw], [L + gd, -gw], [L + gd, gw], [L, gw]], float)],
        "posts": [_circle(L, -gw, POST_RADIUS, n=12), _circle(L, gw, POST_RADIUS, n=12)],
    }


def _rr():
    import rerun as rr

    return rr


def _time_panel(selection):
    import rerun.blueprint as rrb

    if selection is None:
        return rrb.TimePanel(timeline=TIMELINE)
    lo, hi = (int(v) for v in selection)
    return rrb.TimePanel(timeline=TIMELINE, time_selection=rrb.components.AbsoluteTimeRange(min=lo, max=hi),
                         loop_mode="selection", play_state="playing")


def _series_window():
    """Time series show the SERIES_WINDOW cycles before the cursor (about one episode), not the whole file."""
    import rerun.blueprint as rrb

    return rrb.VisibleTimeRange(TIMELINE, start=rrb.TimeRangeBoundary.cursor_relative(seq=-SERIES_WINDOW),
                                end=rrb.TimeRangeBoundary.cursor_relative(seq=0))


def hfo_blueprint(n_attackers: int = 3, selection: tuple[int, int] | None = None):
    """Default layout: the field on the left; features, reward and the event log on the right.

    selection: optional (first, last) cycle on the ``cycle`` timeline to select and loop over.
    """
    import rerun.blueprint as rrb

    field = rrb.Spatial2DView(origin="/world", name="field", background=GRASS,
                              visual_bounds=rrb.VisualBounds2D(x_range=[-3.0, 57.0], y_range=[-36.0, 36.0]))
    window = _series_window()
    feats = rrb.Tabs(*[rrb.TimeSeriesView(origin=f"/features/offense_{i}", name=f"offense_{i} features",
                                          time_ranges=window, axis_y=rrb.ScalarAxis(range=(-1.05, 1.05)))
                       for i in range(n_attackers)])
    right = rrb.Vertical(feats, rrb.TimeSeriesView(origin="/reward", name="reward", time_ranges=window,
                                                   axis_y=rrb.ScalarAxis(range=(-1.05, 1.05))),
                         rrb.TextLogView(origin="/events", name="events"), row_shares=[3, 1, 2])
    return rrb.Blueprint(rrb.Horizontal(field, right, column_shares=[3, 2]), _time_panel(selection))


def grid_blueprint(size: int, selection: tuple[int, int] | None = None):
    """Default layout of a grid recording: the grid, the reward and the event log (selection as above)."""
    import rerun.blueprint as rrb

    view = rrb.Spatial2DView(origin="/world", name="grid",
                             visual_bounds=rrb.VisualBounds2D(x_range=[-0.5, size + 0.5],
                                                              y_range=[-size - 0.5, 0.5]))
    right = rrb.Vertical(rrb.TimeSeriesView(origin="/reward", name="reward", time_ranges=_series_window(),
                                            axis_y=rrb.ScalarAxis(range=(-1.05, 1.05))),
                         rrb.TextLogView(origin="/events", name="events"), row_shares=[1, 2])
    return rrb.Blueprint(rrb.Horizontal(view, right, column_shares=[3, 2]), _time_panel(selection))


def _wrap(a: np.ndarray) -> np.ndarray:
    return np.remainder(a + math.pi, 2 * math.pi) - math.pi


def _opening_one(x: np.ndarray, y: np.ndarray, ox: np.ndarray, oy: np.ndarray) -> np.ndarray:
    """:func:`hfo_sim.features.goal_opening_angle` with exactly one opponent, element-wise (radians).

    The same steps as the scalar code: the post-to-post interval measured from the
    direction of the goal centre, the opponent's bearing +- atan2(0.5425, distance)
    cut out of it, the widest remaining gap, at most pi.
    """
    from hfo_sim.features import OPPONENT_BLOCK_HALF_WIDTH

    gx, gw = PITCH_HALF_LENGTH, GOAL_HALF_WIDTH
    x, y, ox, oy = np.broadcast_arrays(x, y, ox, oy)
    dx = gx - x
    on_mouth = (dx == 0.0) & (-gw < y) & (y < gw)
    ref = np.where(on_mouth, 0.0, np.arctan2(-y, dx))
    a = _wrap(np.arctan2(gw - y, dx) - ref)
    b = _wrap(np.arctan2(-gw - y, dx) - ref)
    lo = np.where(a < b, a, b)
    hi = np.where(a < b, b, a)
    mid = 0.5 * (lo + hi)
    ex = ox - x
    ey = oy - y
    h = np.arctan2(OPPONENT_BLOCK_HALF_WIDTH, np.hypot(ex, ey))
    rb = mid + _wrap(np.arctan2(ey, ex) - ref - mid)
    b_lo = rb - h
    b_hi = rb + h
    free = (b_hi <= lo) | (b_lo >= hi)
    left = np.where(b_lo > lo, b_lo - lo, 0.0)
    right = np.where(b_hi < hi, hi - b_hi, 0.0)
    best = np.where(free, hi - lo, np.maximum(left, right))
    return np.minimum(best, math.pi)


def features_table(att: np.ndarray, kickable: np.ndarray, opponents: np.ndarray) -> np.ndarray:
    """The six HFO features of every attacker in every buffered cycle, shape (T, n, 6).

    att: (T, n, 2) attacker positions (m); kickable: (T, n) bool; opponents: (T, k, 2).
    The same values as :func:`hfo_sim.features.hfo_features` row by row (the tests check
    it to 1e-12), but each attacker's goal opening angle is computed once per cycle and
    reused as a teammate feature of the others, and everything is vectorised over the
    cycles (with one opponent, HFO's keeper; more opponents use the scalar opening code).
    """
    from hfo_sim.features import goal_opening_angle

    T, n = att.shape[:2]
    x = att[..., 0]
    y = att[..., 1]
    if opponents.shape[1] == 1:              # HFO's one keeper: vectorised
        opening = _opening_one(x, y, opponents[:, :1, 0], opponents[:, :1, 1])
    else:
        opening = np.empty((T, n))
        for t in range(T):
            opp = opponents[t]
            for j in range(n):
                opening[t, j] = goal_opening_angle(x[t, j], y[t, j], opp)
    f = np.empty((T, n, 6))
    dx = PITCH_HALF_LENGTH - x
    f[..., 0] = np.where(kickable, 1.0, -1.0)
    f[..., 1] = np.minimum(np.hypot(dx, y) * (2.0 / MAX_R) - 1.0, 1.0)
    f[..., 2] = np.arctan2(-y, dx) * (1.0 / math.pi)
    norm = opening * (2.0 / math.pi) - 1.0
    f[..., 3] = norm
    if n == 1:
        f[..., 4] = -1.0
        f[..., 5] = -1.0
        return f
    ex = x[:, None, :] - x[:, :, None]          # [t, i, j] = x_j - x_i
    ey = y[:, None, :] - y[:, :, None]
    d = ex * ex + ey * ey
    eye = np.eye(n, dtype=bool)[None]
    near = np.where(eye, np.inf, d).argmin(axis=2)                    # first of the nearest
    far = n - 1 - np.where(eye, -1.0, d)[:, :, ::-1].argmax(axis=2)   # last of the farthest
    rows = np.arange(T)[:, None]
    f[..., 4] = norm[rows, near]
    f[..., 5] = norm[rows, far]
    return f


# ---------------------------------------------------------------------------------------------
class _HFOTrack:
    """Per-cycle buffer of an HFOGame episode (filled by its cycle_hook)."""

    kind = "hfo"

    def __init__(self, game):
        n = game.n_agents
        m = n + 1
        self.n = n
        self.m = m
        # row layout: cycle, bx, by, bvx, bvy, px[m], py[m], vx[m], vy[m], kick_ok[m], action[n], reward
        self.o_px = 5
        self.o_py = 5 + m
        self.o_vx = 5 + 2 * m
        self.o_vy = 5 + 3 * m
        self.o_ko = 5 + 4 * m
        self.o_act = 5 + 5 * m
        self.width = 5 + 5 * m + n + 1
        self.cap = (game.frames_per_trial + 2) * self.width
        self.buf = [0.0] * self.cap
        self.kicks: list = []       # flat: row, kicker, action, dvx, dvy per kick
        self.k = 0
        self.hook = self._make_hook()

    def clear(self) -> None:
        self.k = 0
        self.kicks.clear()

    def _grow(self) -> None:
        self.buf.extend([0.0] * self.cap)
        self.cap *= 2

    def _make_hook(self):
        track = self
        W = self.width
        m = self.m
        n = self.n
        o_px, o_py, o_vx, o_vy, o_ko, o_act = self.o_px, self.o_py, self.o_vx, self.o_vy, self.o_ko, self.o_act
        kl = self.kicks

        def hook(game) -> None:
            k = track.k
            if k + W > track.cap:
                track._grow()
            b = track.buf
            b[k] = game.episode_cycles
            b[k + 1] = game.bx
            b[k + 2] = game.by
            b[k + 3] = game.bvx
            b[k + 4] = game.bvy
            b[k + o_px:k + o_px + m] = game.px
            b[k + o_py:k + o_py + m] = game.py
            b[k + o_vx:k + o_vx + m] = game.vx
            b[k + o_vy:k + o_vy + m] = game.vy
            b[k + o_ko:k + o_ko + m] = game.kick_ok
            b[k + o_act:k + o_act + n] = game.current_action
            b[k + W - 1] = game.reward
            if game.kicks:
                row = k // W
                for kick in game.kicks:
                    kl.append(row)
                    kl.extend(kick)
            track.k = k + W

        return hook

    def attach(self, game) -> None:
        self.clear()
        prev = game.cycle_hook
        if prev is None:
            game.cycle_hook = self.hook
        else:
            mine = self.hook

            def chained(g):
                prev(g)
                mine(g)

            game.cycle_hook = chained
        self._prev_hook = prev

    def detach(self, game) -> None:
        game.cycle_hook = self._prev_hook

    @property
    def rows(self) -> int:
        return self.k // self.width

    def arrays(self) -> dict:
        W, m, n = self.width, self.m, self.n
        T = self.rows
        a = np.array(self.buf[:self.k], dtype=np.float64).reshape(T, W)
        pos = np.stack([a[:, self.o_px:self.o_px + m], a[:, self.o_py:self.o_py + m]], axis=2)
        vel = np.stack([a[:, self.o_vx:self.o_vx + m], a[:, self.o_vy:self.o_vy + m]], axis=2)
        kicks = np.array(self.kicks, dtype=object).reshape(-1, 5) if self.kicks else np.zeros((0, 5), object)
        return {
            "cycle": a[:, 0].astype(np.int64),
            "ball": a[:, 1:3].copy(), "ball_vel": a[:, 3:5].copy(),
            "pos": pos, "vel": vel,
            "kick_ok": a[:, self.o_ko:self.o_ko + m] > 0.5,
            "action": a[:, self.o_act:self.o_act + n].astype(np.int64),
            "reward": a[:, W - 1].copy(),
            "kicks": kicks,
        }


class _GridTrack:
    """Per-step buffer of a grid core episode (its ``step`` shadowed while attached).

    Rows go flat into one list: step, the cell index (``x + size * y``) of every agent
    (and the prey), the actions of the step that led there (-1 for the start), the reward.
    The cells are read from the cores' cell lists (``_pos`` / ``_p0, _p1``), which costs
    far less than building ``positions()`` tuples every step.
    """

    kind = "grid"

    def __init__(self, core):
        from hfo_sim.grid.predator_prey import PredatorPreyCore

        self.prey = isinstance(core, PredatorPreyCore)
        self.n = core.n_agents
        self.size = core.size
        self.prefix = "predator" if self.prey else "agent"
        self.landmarks = None if self.prey else tuple(core.landmarks)
        self.n_cells = self.n + (1 if self.prey else 0)
        self.width = 1 + self.n_cells + self.n + 1
        self.buf: list = []

    def attach(self, core) -> None:
        buf = self.buf = []
        orig = type(core).step
        start = [-1] * self.n
        if self.prey:
            pos = core._pos

            def step(actions, _core=core, _orig=orig, _pos=pos, _buf=buf):
                if not _buf:
                    _buf.append(_core.episode_cycles)
                    _buf.extend(_pos)
                    _buf.extend(start)
                    _buf.append(0.0)
                reward, done, cycles = _orig(_core, actions)
                _buf.append(_core.episode_cycles)
                _buf.extend(_pos)
                _buf.extend(actions)
                _buf.append(reward)
                return reward, done, cycles
        else:
            def step(actions, _core=core, _orig=orig, _buf=buf):
                if not _buf:
                    _buf.extend((_core.episode_cycles, _core._p0, _core._p1, -1, -1, 0.0))
                reward, done, cycles = _orig(_core, actions)
                _buf.extend((_core.episode_cycles, _core._p0, _core._p1))
                _buf.extend(actions)
                _buf.append(reward)
                return reward, done, cycles

        core.step = step

    def detach(self, core) -> None:
        if "step" in vars(core):
            del core.step

    def clear(self) -> None:
        self.buf = []

    def array(self) -> np.ndarray:
        """The buffered rows, float64 of shape (steps + 1, width)."""
        return np.array(self.buf, dtype=np.float64).reshape(-1, self.width)


def _track_for(core):
    from hfo_sim.game import HFOGame
    from hfo_sim.grid.predator_prey import PredatorPreyCore
    from hfo_sim.grid.spread import SpreadCore

    if isinstance(core, HFOGame):
        return _HFOTrack(core)
    if isinstance(core, (PredatorPreyCore, SpreadCore)):
        return _GridTrack(core)
    raise TypeError(f"can record an HFOGame, PredatorPreyCore or SpreadCore, got {type(core).__name__}")


RESERVED_LABELS = frozenset({"index", "outcome", "start", "end", "cycles", TIMELINE, EPISODE_CYCLE_TIMELINE})


def _check_labels(labels: Mapping) -> dict:
    out = {}
    for k, v in labels.items():
        if not isinstance(k, str) or not k.isidentifier():
            raise ValueError(f"label names must be identifiers, got {k!r}")
        if k in RESERVED_LABELS:
            raise ValueError(f"label {k!r} is reserved; reserved names: {', '.join(sorted(RESERVED_LABELS))}")
        out[k] = _label_value(v)
    return out


def _label_value(v):
    if isinstance(v, bool):
        return str(v)
    if isinstance(v, (int, np.integer)):
        return int(v)
    if isinstance(v, (float, np.floating)):
        return float(v)
    if isinstance(v, str):
        return v
    return str(v)


# ---------------------------------------------------------------------------------------------
class EpisodeRecorder:
    """Record episodes of an HFOGame or a grid core into one ``.rrd`` file.

    path: the file to write (parent folders are created). mode: ``"all"`` (every
    episode), ``"eval"`` (only episodes begun with ``phase="eval"``) or ``"goals"``
    (only episodes ending in success: GOAL / CAPTURED / COVERED). labels: a mapping
    of labels shared by every episode (e.g. run, method, budget, config_id).
    recording_id: the rerun recording id (default: a fresh UUID). select: an optional
    predicate on an episode's labels (the recorder's and the episode's, merged); an episode
    for which it is false installs nothing and is not recorded (e.g. every n-th evaluation).
    ``replaced`` tells whether the file existed before (it is overwritten).

    Per episode: ``begin_episode(core, **labels)`` *before* ``core.reset(...)``,
    ``end_episode(core, status)`` after the episode; ``log_event(text)`` in between
    attaches a text event to the current cycle of the episode. ``close()`` flushes the file
    (also done when the recorder is garbage-collected or at interpreter exit).
    """

    def __init__(self, path, mode: str = "all", labels: Mapping | None = None, recording_id: str | None = None,
                 select=None):
        if select is not None and not callable(select):
            raise TypeError(f"select must be a predicate on an episode's labels or None, got {type(select).__name__}")
        if mode not in MODES:
            raise ValueError(f"mode must be one of {', '.join(MODES)}, got {mode!r}")
        if not isinstance(path, (str, Path)):
            raise TypeError(f"path must be a str or Path, got {type(path).__name__}")
        if labels is not None and not isinstance(labels, Mapping):
            raise TypeError(f"labels must be a mapping of label names to values, got {type(labels).__name__}")
        rr = _rr()
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.replaced = self.path.exists()      # an existing file is overwritten: callers may say so
        self.mode = mode
        self.select = select
        self.labels = _check_labels(labels or {})
        self._rec = rr.RecordingStream(APPLICATION_ID, recording_id=recording_id)
        self._rec.save(str(self.path))
        name = " ".join(f"{k}={v}" for k, v in self.labels.items()) or self.path.stem
        self._rec.send_recording_name(name)
        self._track = None
        self._core = None
        self._kind = None
        self._buffering = False
        self._episode_labels: dict = {}
        self._events: list = []
        self._next_start = 0
        self._out = _ColumnBuffer()
        self._label_types: dict = {}
        self.recorded: list[dict] = []      # the /episodes rows of the recorded episodes (queued or sent)
        self.closed = False
        # queued episodes reach the file even if close() is forgotten (at garbage collection or exit)
        self._finalizer = weakref.finalize(self, _close_stream, self._rec, self._out)

    # ------------------------------------------------------------------ episodes
    def begin_episode(self, core, **labels) -> None:
        """Start an episode of ``core`` (call before ``core.reset``); ``labels`` e.g. episode=12, phase="train".

        An episode begun but never ended (it raised, or an environment was reset mid-episode)
        is dropped here. Label values are ints, floats or strs (others are stored as text)
        and keep their type from one episode to the next.
        """
        if self.closed:
            raise ValueError("begin_episode() on a closed EpisodeRecorder")
        if self._core is not None:          # an unfinished episode (e.g. it raised): drop it
            self._track.detach(self._core)
            self._core = None
        if self._track is None:
            self._track = _track_for(core)
            self._first_setup(core)
        elif self._kind != _track_for_kind(core) or self._track_core_shape(core) != self._shape:
            raise ValueError(f"this recorder records {self._kind} episodes with {self._shape}; "
                             f"got a {type(core).__name__} with {self._track_core_shape(core)}")
        episode_labels = _check_labels(labels)
        for k, v in {**self.labels, **episode_labels}.items():
            # a component keeps one type within a recording: so does a label
            kind = self._label_types.setdefault(k, type(v))
            if kind is not type(v):
                raise ValueError(f"label {k!r} must keep its type {kind.__name__} (as in earlier episodes), "
                                 f"got {type(v).__name__} {v!r}")
        self._episode_labels = episode_labels
        self._events = []
        phase = self._episode_labels.get("phase", "")
        if (self.mode == "eval" and phase != "eval") or \
                (self.select is not None and not self.select({**self.labels, **episode_labels})):
            self._buffering = False
            return
        self._buffering = True
        self._core = core
        self._track.attach(core)

    def log_event(self, text: str, level: str = "INFO") -> None:
        """A text event (e.g. a shared Q-value) at the current cycle of the episode being recorded.

        Kept with its episode: it is written only if the episode is. Outside a recorded
        episode it is dropped.
        """
        if not isinstance(text, str):
            raise TypeError(f"event text must be a str, got {type(text).__name__}")
        if level not in TEXT_LEVELS:
            raise ValueError(f"level must be one of {', '.join(TEXT_LEVELS)}, got {level!r}")
        if not self._buffering:
            return
        self._events.append((self._core.episode_cycles, level, text))

    def end_episode(self, core, status) -> bool:
        """Finish the episode; returns whether it was written to the file."""
        name = _status_name(status)
        if not self._buffering:
            return False
        if core is not self._core:
            raise ValueError("end_episode() got a different core than begin_episode()")
        self._track.detach(core)
        self._core = None
        self._buffering = False
        if self.mode == "goals" and name not in SUCCESS_STATUSES:
            return False
        if self._kind == "hfo":
            self._send_hfo(core, name)
        else:
            self._send_grid(core, name)
        return True

    def close(self) -> None:
        """Flush and close the file (idempotent)."""
        if self.closed:
            return
        if self._core is not None:
            self._track.detach(self._core)
            self._core = None
        self._finalizer()
        self.closed = True

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # ------------------------------------------------------------------ setup
    @staticmethod
    def _track_core_shape(core):
        return (core.n_agents, getattr(core, "size", None))

    def _first_setup(self, core) -> None:
        """Static geometry, per-entity styles and the default blueprint, once per file."""
        rr = _rr()
        rec = self._rec
        self._kind = self._track.kind
        self._shape = self._track_core_shape(core)
        if self._kind == "hfo":
            for name, strips in pitch_strips().items():
                colour = POST_COLOUR if name == "posts" else LINE_COLOUR
                radius = 0.03 if name == "posts" else 0.08
                rec.log(f"world/pitch/{name}", rr.LineStrips2D([_flip(s) for s in strips], colors=colour,
                                                                radii=radius), static=True)
            rec.send_blueprint(hfo_blueprint(core.n_agents))
            rec.log("world/offense", rr.Points2D.from_fields(radii=PLAYER_RADIUS, colors=OFFENSE_COLOUR,
                                                             show_labels=True), static=True)
            rec.log("world/keeper", rr.Points2D.from_fields(radii=PLAYER_RADIUS, colors=KEEPER_COLOUR,
                                                            labels="keeper", show_labels=True), static=True)
            rec.log("world/ball", rr.Points2D.from_fields(radii=BALL_UI_RADIUS, colors=BALL_COLOUR), static=True)
            rec.log("world/holder", rr.Points2D.from_fields(radii=KICKABLE_DISTANCE, colors=HOLDER_COLOUR,
                                                            draw_order=5.0), static=True)
            rec.log("world/kicks", rr.Arrows2D.from_fields(colors=KICK_COLOUR, show_labels=True, draw_order=20.0),
                    static=True)
            from hfo_sim.features import FEATURE_NAMES

            self._feature_names = FEATURE_NAMES
            for i in range(core.n_agents):
                rec.log(f"features/offense_{i}", rr.SeriesLines(names=list(FEATURE_NAMES)), static=True)
        else:
            n = core.size
            lines = [np.array([[x, 0.0], [x, n]]) for x in range(n + 1)]
            lines += [np.array([[0.0, y], [n, y]]) for y in range(n + 1)]
            rec.log("world/pitch/cells", rr.LineStrips2D([_flip(s) for s in lines], colors=LINE_COLOUR,
                                                         radii=-1.0), static=True)
            if self._track.landmarks is not None:
                lm = np.array(self._track.landmarks, float) + 0.5
                rec.log("world/landmarks", rr.Points2D(_flip(lm), radii=0.35, colors=(80, 160, 255),
                                                       labels=[f"landmark_{j}" for j in range(len(lm))]),
                        static=True)
            rec.send_blueprint(grid_blueprint(n))
            rec.log("world/agents", rr.Points2D.from_fields(radii=0.3, colors=OFFENSE_COLOUR, show_labels=True),
                    static=True)
            if self._track.prey:
                rec.log("world/prey", rr.Points2D.from_fields(radii=0.3, colors=KEEPER_COLOUR, labels="prey",
                                                              show_labels=True), static=True)
        rec.log("reward", rr.SeriesLines(names="reward"), static=True)
        meta = {"domain": self._kind if self._kind == "hfo" else
                ("predator-prey" if self._track.prey else "spread"),
                "n_agents": int(core.n_agents), "size": int(getattr(core, "size", 0))}
        rec.log("meta", rr.AnyValues(**{k: _arrow([v]) for k, v in meta.items()}), static=True)

    # ------------------------------------------------------------------ sending
    def _episode_row(self, name: str, start: int, end: int, cycles: int) -> dict:
        row = {"index": len(self.recorded), **self.labels, **self._episode_labels,
               "outcome": name, "start": int(start), "end": int(end), "cycles": int(cycles)}
        return row

    def _finish(self, name: str, start: int, end: int, cycles: int) -> None:
        """Queue the episode's /episodes row and its events; flush when enough cycles are pending."""
        rr = _rr()
        idx = len(self.recorded)
        row = self._episode_row(name, start, end, cycles)
        self._out.add_row(start, row)
        desc = ", ".join(f"{k} {v}" for k, v in row.items() if k not in ("index", "outcome", "start", "end", "cycles"))
        ev = [(0, "INFO", f"episode {idx} begins ({desc})")]
        ev += self._extra_events
        ev += self._events
        level = "INFO" if name in SUCCESS_STATUSES else "WARN"
        ev.append((cycles, level, f"{name} after {cycles} cycles (episode {idx})"))
        ev.sort(key=lambda e: e[0])
        cyc = np.array([e[0] for e in ev], dtype=np.int64)
        self._out.add("events", rr.TextLog, start, cyc, idx,
                      {"text": [e[2] for e in ev], "level": [e[1] for e in ev]})
        self.recorded.append(row)
        self._next_start = end + EPISODE_GAP
        if self._out.cycles >= FLUSH_CYCLES:
            self._out.flush(self._rec)

    def _send_hfo(self, game, name: str) -> None:
        rr = _rr()
        out = self._out
        tr = self._track
        d = tr.arrays()
        T = len(d["cycle"])
        n, m = tr.n, tr.m
        start = self._next_start
        cycles = d["cycle"]
        idx = len(self.recorded)
        self._extra_events = []
        if T == 0:
            self._finish(name, start, start, game.episode_cycles)
            return
        out.cycles += T

        def add(entity, arch, fields, lengths=None):
            out.add(entity, arch, start, cycles, idx, fields, lengths)

        pos = _flip(d["pos"])
        vel = _flip(d["vel"])
        ball = _flip(d["ball"])
        bvel = _flip(d["ball_vel"])
        act = d["action"]
        names = np.array(_ACTION_NAMES, dtype=object)[act]
        labels = (np.array([f"offense_{i} " for i in range(n)], dtype=object)[None, :] + names).ravel().tolist()
        add("world/offense", rr.Points2D, {"positions": pos[:, :n].reshape(-1, 2), "labels": labels}, np.full(T, n))
        add("world/keeper", rr.Points2D, {"positions": pos[:, n]})
        add("world/ball", rr.Points2D, {"positions": ball})
        origins = np.concatenate([pos, ball[:, None, :]], axis=1)
        vectors = np.concatenate([vel, bvel[:, None, :]], axis=1)
        colours = np.array([OFFENSE_COLOUR] * n + [KEEPER_COLOUR, BALL_COLOUR], dtype=np.uint8)
        add("world/velocity", rr.Arrows2D, {"origins": origins.reshape(-1, 2), "vectors": vectors.reshape(-1, 2),
                                            "colors": np.tile(colours, (T, 1))}, np.full(T, m + 1))
        # the ball holder: the first attacker that can kick, else the keeper if it can
        ko = d["kick_ok"]
        has = ko.any(axis=1)
        holder = np.where(ko[:, :n].any(axis=1), ko[:, :n].argmax(axis=1), n)
        add("world/holder", rr.Points2D, {"positions": pos[np.arange(T), holder][has]}, has.astype(np.int64))
        # decisions: a new macro-action starts
        move = int(Action.MOVE)
        prev = np.vstack([np.full((1, n), move), act[:-1]])
        for t, i in zip(*np.nonzero((act != prev) & (act != move))):
            self._extra_events.append((int(cycles[t]), "DEBUG", f"offense_{i} chooses {_ACTION_NAMES[act[t, i]]}"))
        # kicks: arrows from the ball (at the start of the kick's cycle), shown KICK_SHOW_CYCLES cycles
        kicks = d["kicks"]
        counts = np.zeros(T, dtype=np.int64)
        k_orig, k_vec, k_lab = [], [], []
        ball_before = np.vstack([ball[:1], ball[:-1]])
        carry = 1.0 / (1.0 - BALL_DECAY)
        shown = [[] for _ in range(T)]
        for row, kicker, action, dvx, dvy in kicks:
            row = int(row)
            kicker = int(kicker)
            lab = "CLEAR" if kicker < 0 else _ACTION_NAMES[int(action)]
            who = "keeper" if kicker < 0 else f"offense_{kicker}"
            self._extra_events.append((int(cycles[row]), "DEBUG", f"{who} kicks ({lab}), "
                                       f"dv = ({dvx:.2f}, {dvy:.2f}) m/cycle"))
            line = bvel[row] * (carry / BALL_DECAY)        # the ball's velocity in the kick's cycle
            for t in range(row, min(row + KICK_SHOW_CYCLES, T)):
                shown[t].append((ball_before[row], line, lab))
        for t in range(T):
            for o, v, lab in shown[t]:
                k_orig.append(o)
                k_vec.append(v)
                k_lab.append(lab)
            counts[t] = len(shown[t])
        add("world/kicks", rr.Arrows2D, {"origins": np.array(k_orig, float).reshape(-1, 2),
                                         "vectors": np.array(k_vec, float).reshape(-1, 2), "labels": k_lab}, counts)
        # features (computed from the buffered positions: zero cost while playing)
        feats = features_table(d["pos"][:, :n], ko[:, :n], d["pos"][:, n:n + 1])
        for i in range(n):
            add(f"features/offense_{i}", rr.Scalars, {"scalars": feats[:, i].reshape(-1)}, np.full(T, 6))
        add("reward", rr.Scalars, {"scalars": d["reward"]})
        self._finish(name, start, start + int(cycles[-1]), game.episode_cycles)

    def _send_grid(self, core, name: str) -> None:
        rr = _rr()
        out = self._out
        tr = self._track
        idx = len(self.recorded)
        start = self._next_start
        self._extra_events = []
        a = tr.array()
        if not len(a):
            self._finish(name, start, start, core.episode_cycles)
            return
        T = len(a)
        out.cycles += T
        n = tr.n
        cycles = a[:, 0].astype(np.int64)
        nc = tr.n_cells
        flat = a[:, 1:1 + nc].astype(np.int64)
        cells = np.stack([flat % tr.size, flat // tr.size], axis=2) + 0.5
        acts = a[:, 1 + nc:1 + nc + n].astype(np.int64)
        reward = a[:, -1]
        from hfo_sim.grid import ACTION_NAMES

        labels = [f"{tr.prefix}_{i}" + ("" if ac < 0 else f" {ACTION_NAMES[ac]}")
                  for row in acts for i, ac in enumerate(row)]
        out.add("world/agents", rr.Points2D, start, cycles, idx,
                {"positions": _flip(cells[:, :n]).reshape(-1, 2), "labels": labels}, np.full(T, n))
        if tr.prey:
            out.add("world/prey", rr.Points2D, start, cycles, idx, {"positions": _flip(cells[:, n])})
        out.add("reward", rr.Scalars, start, cycles, idx, {"scalars": reward})
        self._finish(name, start, start + int(cycles[-1]), core.episode_cycles)


def _close_stream(rec, out) -> None:
    out.flush(rec)
    rec.flush()
    rec.disconnect()


_ARROW_TYPES = {int: "int64", float: "float64", str: "string"}


def _arrow(values: list):
    """Label values (all of one type: int, float or str) as an explicitly typed pyarrow array.

    ``rr.AnyValues`` otherwise infers a component's type once per *process* (its type
    registry is global), so a label logged as an int by one recorder could not be a str
    in another file written later by the same process.
    """
    import pyarrow as pa

    return pa.array(values, type=getattr(pa, _ARROW_TYPES[type(values[0])])())


class _ColumnBuffer:
    """Columns of finished episodes waiting to be sent: one ``send_columns`` per entity per flush.

    rerun's per-call cost (about 0.3-0.5 ms) dominates for episodes of tens of cycles, so
    episodes are batched until ``FLUSH_CYCLES`` cycles are pending (and at ``close()``).
    """

    def __init__(self):
        self.entities: dict = {}
        self.rows: list = []
        self.cycles = 0

    def add(self, entity: str, archetype, start: int, cycles: np.ndarray, idx: int, fields: dict,
            lengths: np.ndarray | None = None) -> None:
        e = self.entities.get(entity)
        if e is None:
            e = self.entities[entity] = (archetype, [], [], {k: [] for k in fields}, [])
        e[1].append(start + cycles)
        e[2].append(np.full(len(cycles), idx, dtype=np.int64))
        e[4].append(cycles)
        for k, v in fields.items():
            e[3][k].append(v)
        if lengths is not None:
            e[3].setdefault("__lengths", []).append(lengths)

    def add_row(self, start: int, row: dict) -> None:
        self.rows.append((start, row))

    def flush(self, rec) -> None:
        rr = _rr()
        for entity, (arch, glob, idx, fields, ecyc) in self.entities.items():
            lengths = fields.pop("__lengths", None)
            cols = {}
            for k, parts in fields.items():
                if isinstance(parts[0], list):
                    cols[k] = [x for p in parts for x in p]
                else:
                    cols[k] = np.concatenate(parts)
            columns = arch.columns(**cols)
            if lengths is not None:
                columns = columns.partition(np.concatenate(lengths))
            rec.send_columns(entity, indexes=[rr.TimeColumn(TIMELINE, sequence=np.concatenate(glob)),
                                              rr.TimeColumn(EPISODE_CYCLE_TIMELINE, sequence=np.concatenate(ecyc)),
                                              rr.TimeColumn(EPISODE_TIMELINE, sequence=np.concatenate(idx))],
                             columns=columns)
        # /episodes: only the cycle timeline ('episode' is also a label: the runner's episode number);
        # rows with the same label names go in one call (a label's type never changes)
        groups: dict = {}
        for start, row in self.rows:
            groups.setdefault(tuple(row), []).append((start, row))
        for keys, items in groups.items():
            rec.send_columns("episodes", indexes=[rr.TimeColumn(TIMELINE, sequence=[s for s, _ in items])],
                             columns=rr.AnyValues.columns(**{k: _arrow([r[k] for _, r in items]) for k in keys}))
        self.entities = {}
        self.rows = []
        self.cycles = 0


def _track_for_kind(core) -> str:
    from hfo_sim.game import HFOGame

    return "hfo" if isinstance(core, HFOGame) else "grid"


# ---------------------------------------------------------------------------------------------
def env_recorder(record, record_mode: str, labels: dict):
    """The recorder of an environment's ``record=``/``record_mode=`` arguments: None without ``record``,
    else an :class:`EpisodeRecorder` writing every episode (``"all"``) or only the successes (``"goals"``)."""
    if record_mode not in ("all", "goals"):
        raise ValueError(f"record_mode must be 'all' or 'goals', got {record_mode!r}")
    if record is None:
        return None
    return EpisodeRecorder(record, mode=record_mode, labels=labels)


def recording_path(root, config_id: str, run: int) -> Path:
    """``<root>/recordings/<config_id>/run_<run:04d>.rrd``: inside the sweep's results folder ``root``,
    so recordings of different sweeps never share a path."""
    return Path(root) / "recordings" / str(config_id) / f"run_{int(run):04d}.rrd"


def every_nth_evaluation(eval_every: int, record_evals: int):
    """A ``select`` predicate for :class:`EpisodeRecorder`: training episodes, and the episodes of every
    ``record_evals``-th evaluation point (evaluation episodes are labelled with the training episodes
    done, a multiple of ``eval_every``); ``record_evals = 0`` selects no evaluation episode."""
    if isinstance(record_evals, bool) or not isinstance(record_evals, int) or record_evals < 0:
        raise ValueError(f"record_evals must be an int >= 0, got {record_evals!r}")

    def select(labels) -> bool:
        if labels.get("phase") != "eval":
            return True
        return record_evals > 0 and (int(labels["episode"]) // eval_every) % record_evals == 0
    return select


def sweep_recorder(root, task, mode: str, record_evals: int = 1) -> EpisodeRecorder:
    """The recorder of one run of a sweep: ``task`` has ``.config`` (a RunConfig), ``.run`` and ``.seed``.

    Writes :func:`recording_path` of the results folder ``root``; labels every episode with
    the run, seed, domain, method, budget and config_id; ``record_evals``: record only every
    n-th evaluation (0: none; see :func:`every_nth_evaluation`).
    """
    cfg = task.config
    root = Path(root).resolve()
    path = recording_path(root, cfg.config_id, task.run)
    # the seed as text: run seeds are 63-bit and AnyValues would store an int64 anyway
    labels = {"run": int(task.run), "seed": str(task.seed), "domain": cfg.domain, "method": cfg.method,
              "budget": "inf" if math.isinf(cfg.budget) else str(int(cfg.budget)), "config_id": cfg.config_id}
    rid = f"{root.name}/{cfg.config_id}/run_{int(task.run):04d}"
    select = None if record_evals == 1 else every_nth_evaluation(cfg.eval_every, record_evals)
    return EpisodeRecorder(path, mode=mode, labels=labels, recording_id=rid, select=select)
