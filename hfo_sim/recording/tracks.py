"""What a recording takes from a core, one track per kind of core, through the core's public observer hook.

:class:`HFOTrack` (an :class:`hfo_sim.game.HFOGame`: its ``cycle_hook`` and read-only mirrors) and
:class:`GridTrack` (a grid core: its ``step_hook`` and ``cells()``, :mod:`hfo_sim.grid.base`)
buffer an episode while it plays and turn it into columns when it is sent. No track reads a
core's private state or replaces its methods. :func:`track_for` picks the track by the hook the
core offers, or by name (``"hfo"``, ``"grid"``: a domain's registry entry names it).
"""

from __future__ import annotations

import numpy as np

from hfo_sim.constants import BALL_DECAY, KICKABLE_DISTANCE, PLAYER_RADIUS, Action, Status
from hfo_sim.features import FEATURE_NAMES, hfo_features_batch

from .layout import (BALL_COLOUR, BALL_UI_RADIUS, HOLDER_COLOUR, KEEPER_COLOUR, KICK_COLOUR, KICK_SHOW_CYCLES,
                     LINE_COLOUR, OFFENSE_COLOUR, POST_COLOUR, _flip, _rr, grid_blueprint, hfo_blueprint, pitch_strips)

__all__ = ["HFOTrack", "GridTrack", "TRACKS", "track_for", "track_kind"]

_ACTION_NAMES = tuple(a.name for a in Action)
#: Drawn radius of a grid body (cells are 1 x 1).
GRID_BODY_RADIUS = 0.3
LANDMARK_COLOUR = (80, 160, 255)


def _chained(previous, hook):
    """``hook`` called after ``previous`` (an observer installed before the recorder keeps working)."""
    if previous is None:
        return hook

    def chained(*args):
        previous(*args)
        hook(*args)

    return chained


class HFOTrack:
    """Per-cycle buffer of an HFOGame episode, filled by its public ``cycle_hook`` from its read-only
    mirrors (``bx, by, bvx, bvy, px, py, vx, vy, kick_ok, current_action, kicks, reward``)."""

    kind = "hfo"
    domain = "hfo"
    success = Status.GOAL.name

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
        self._prev_hook = game.cycle_hook
        game.cycle_hook = _chained(self._prev_hook, self.hook)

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

    def setup(self, rec, core) -> None:
        """Static geometry, per-entity styles and the default blueprint (once per file)."""
        rr = _rr()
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
        for i in range(core.n_agents):
            rec.log(f"features/offense_{i}", rr.SeriesLines(names=list(FEATURE_NAMES)), static=True)

    def send(self, out, start: int, idx: int) -> tuple[int | None, list]:
        """Queue the buffered episode as columns of ``out`` starting at global cycle ``start``;
        returns (its last episode cycle, None when nothing was buffered; its extra events)."""
        rr = _rr()
        d = self.arrays()
        T = len(d["cycle"])
        n, m = self.n, self.m
        cycles = d["cycle"]
        extra = []
        if T == 0:
            return None, extra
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
            extra.append((int(cycles[t]), "DEBUG", f"offense_{i} chooses {_ACTION_NAMES[act[t, i]]}"))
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
            extra.append((int(cycles[row]), "DEBUG", f"{who} kicks ({lab}), "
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
        feats = hfo_features_batch(d["pos"][:, :n], ko[:, :n], d["pos"][:, n:n + 1])
        for i in range(n):
            add(f"features/offense_{i}", rr.Scalars, {"scalars": feats[:, i].reshape(-1)}, np.full(T, 6))
        add("reward", rr.Scalars, {"scalars": d["reward"]})
        return int(cycles[-1]), extra


class GridTrack:
    """Per-step buffer of a grid core's episode, filled by its public ``step_hook`` (see
    :mod:`hfo_sim.grid.base`): the core's ``cells()`` after every step and at the start.

    Rows go flat into one list: step, the cell index (``x + size * y``) of every body (the agents,
    then the core's ``extra_bodies``), the actions of the step that led there (-1 for the start),
    the reward. The core describes itself: ``name``, ``agent_prefix``, ``extra_bodies``,
    ``success_status``, ``action_names``, and ``landmarks`` if it has fixed ones.
    """

    kind = "grid"

    def __init__(self, core):
        self.n = core.n_agents
        self.size = core.size
        self.domain = core.name
        self.success = core.success_status
        self.prefix = core.agent_prefix
        self.extras = tuple(core.extra_bodies)
        self.action_names = tuple(core.action_names)
        self.landmarks = getattr(core, "landmarks", None)
        self.n_cells = self.n + len(self.extras)
        self.width = 1 + self.n_cells + self.n + 1
        self.buf: list = []
        self._prev_hook = None
        track = self
        start = (-1,) * self.n

        def hook(core, actions, reward) -> None:
            buf = track.buf
            if actions is None:              # an episode (re)starts: its first row
                buf.clear()
                buf.append(core.episode_cycles)
                buf.extend(core.cells())
                buf.extend(start)
                buf.append(0.0)
                return
            buf.append(core.episode_cycles)
            buf.extend(core.cells())
            buf.extend(actions)
            buf.append(reward)

        self.hook = hook

    def attach(self, core) -> None:
        self.buf.clear()
        self._prev_hook = core.step_hook
        core.step_hook = _chained(self._prev_hook, self.hook)

    def detach(self, core) -> None:
        core.step_hook = self._prev_hook

    def clear(self) -> None:
        self.buf.clear()

    def array(self) -> np.ndarray:
        """The buffered rows, float64 of shape (steps + 1, width)."""
        return np.array(self.buf, dtype=np.float64).reshape(-1, self.width)

    def setup(self, rec, core) -> None:
        """The cell lines, the landmarks, per-entity styles and the default blueprint (once per file)."""
        rr = _rr()
        n = self.size
        lines = [np.array([[x, 0.0], [x, n]]) for x in range(n + 1)]
        lines += [np.array([[0.0, y], [n, y]]) for y in range(n + 1)]
        rec.log("world/pitch/cells", rr.LineStrips2D([_flip(s) for s in lines], colors=LINE_COLOUR,
                                                     radii=-1.0), static=True)
        if self.landmarks is not None:
            lm = np.array(self.landmarks, float) + 0.5
            rec.log("world/landmarks", rr.Points2D(_flip(lm), radii=0.35, colors=LANDMARK_COLOUR,
                                                   labels=[f"landmark_{j}" for j in range(len(lm))]),
                    static=True)
        rec.send_blueprint(grid_blueprint(n))
        rec.log("world/agents", rr.Points2D.from_fields(radii=GRID_BODY_RADIUS, colors=OFFENSE_COLOUR,
                                                        show_labels=True), static=True)
        for name in self.extras:
            rec.log(f"world/{name}", rr.Points2D.from_fields(radii=GRID_BODY_RADIUS, colors=KEEPER_COLOUR,
                                                             labels=name, show_labels=True), static=True)

    def send(self, out, start: int, idx: int) -> tuple[int | None, list]:
        """Queue the buffered episode as columns of ``out`` (see :meth:`HFOTrack.send`)."""
        rr = _rr()
        a = self.array()
        if not len(a):
            return None, []
        T = len(a)
        out.cycles += T
        n = self.n
        cycles = a[:, 0].astype(np.int64)
        nc = self.n_cells
        flat = a[:, 1:1 + nc].astype(np.int64)
        cells = np.stack([flat % self.size, flat // self.size], axis=2) + 0.5
        acts = a[:, 1 + nc:1 + nc + n].astype(np.int64)
        reward = a[:, -1]
        names = self.action_names
        labels = [f"{self.prefix}_{i}" + ("" if ac < 0 else f" {names[ac]}")
                  for row in acts for i, ac in enumerate(row)]
        out.add("world/agents", rr.Points2D, start, cycles, idx,
                {"positions": _flip(cells[:, :n]).reshape(-1, 2), "labels": labels}, np.full(T, n))
        for j, name in enumerate(self.extras):
            out.add(f"world/{name}", rr.Points2D, start, cycles, idx, {"positions": _flip(cells[:, n + j])})
        out.add("reward", rr.Scalars, start, cycles, idx, {"scalars": reward})
        return int(cycles[-1]), []


#: The tracks by kind.
TRACKS = {"hfo": HFOTrack, "grid": GridTrack}


def track_kind(core) -> str:
    """``"hfo"`` for a core with HFOGame's ``cycle_hook`` and mirrors, ``"grid"`` for one with a grid core's
    ``step_hook`` and ``cells()``; TypeError for anything else."""
    if hasattr(core, "cycle_hook") and hasattr(core, "kick_ok") and hasattr(core, "current_action"):
        return "hfo"
    if hasattr(core, "step_hook") and callable(getattr(core, "cells", None)):
        return "grid"
    raise TypeError(f"can record an HFOGame (cycle_hook) or a grid core (step_hook, cells()), "
                    f"got {type(core).__name__}")


def track_for(core, kind: str | None = None):
    """The track recording ``core``: of ``kind`` if given, else of the hook it offers (:func:`track_kind`)."""
    kind = track_kind(core) if kind is None else kind
    if kind not in TRACKS:
        raise ValueError(f"unknown recording track {kind!r}; allowed: {', '.join(TRACKS)}")
    return TRACKS[kind](core)
