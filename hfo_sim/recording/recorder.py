"""The recorder's lifecycle: one ``.rrd`` file, episodes begun and ended around a core's play."""

from __future__ import annotations

import weakref
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from hfo_sim.constants import status_name

from .columns import _ColumnBuffer, _arrow, _close_stream
from .layout import APPLICATION_ID, EPISODE_CYCLE_TIMELINE, EPISODE_GAP, MODES, TEXT_LEVELS, TIMELINE, _rr
from .tracks import TRACKS, track_for, track_kind

__all__ = ["EpisodeRecorder", "FLUSH_CYCLES", "RESERVED_LABELS", "env_recorder"]

#: Recorded cycles batched before they are sent (and at close): rerun's cost per call (about
#: 0.3-0.5 ms) would otherwise dominate short episodes.
FLUSH_CYCLES = 2_000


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



class EpisodeRecorder:
    """Record episodes of an HFOGame or a grid core into one ``.rrd`` file.

    path: the file to write (parent folders are created). mode: ``"all"`` (every
    episode), ``"eval"`` (only episodes begun with ``phase="eval"``) or ``"goals"``
    (only episodes ending in the core's success: GOAL / CAPTURED / COVERED). track: the
    recording track (``"hfo"``, ``"grid"``; default: by the observer hook the core offers,
    :func:`hfo_sim.recording.tracks.track_kind`). labels: a mapping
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
                 select=None, track: str | None = None):
        if select is not None and not callable(select):
            raise TypeError(f"select must be a predicate on an episode's labels or None, got {type(select).__name__}")
        if mode not in MODES:
            raise ValueError(f"mode must be one of {', '.join(MODES)}, got {mode!r}")
        if not isinstance(path, (str, Path)):
            raise TypeError(f"path must be a str or Path, got {type(path).__name__}")
        if labels is not None and not isinstance(labels, Mapping):
            raise TypeError(f"labels must be a mapping of label names to values, got {type(labels).__name__}")
        if track is not None and track not in TRACKS:
            raise ValueError(f"track must be one of {', '.join(TRACKS)} or None, got {track!r}")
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
        self._track_name = track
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
            self._track = track_for(core, self._track_name)
            self._first_setup(core)
        elif self._kind != track_kind(core) or self._track_core_shape(core) != self._shape:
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
        if not self._selected(episode_labels):
            self._buffering = False
            return
        self._buffering = True
        self._core = core
        self._track.attach(core)

    def _selected(self, episode_labels: dict) -> bool:
        phase = episode_labels.get("phase", "")
        if self.mode == "eval" and phase != "eval":
            return False
        return self.select is None or bool(self.select({**self.labels, **episode_labels}))

    def selects(self, **labels) -> bool:
        """Whether an episode begun with ``labels`` would be recorded (in mode ``"goals"``: if it ends in success)."""
        return self._selected(_check_labels(labels))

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
        name = status_name(status)
        if not self._buffering:
            return False
        if core is not self._core:
            raise ValueError("end_episode() got a different core than begin_episode()")
        self._track.detach(core)
        self._core = None
        self._buffering = False
        if self.mode == "goals" and name != self._track.success:
            return False
        start = self._next_start
        last, extra = self._track.send(self._out, start, len(self.recorded))
        self._finish(name, start, start if last is None else start + last, core.episode_cycles, extra)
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
        """Static geometry, per-entity styles, the default blueprint and ``/meta``, once per file."""
        rr = _rr()
        rec = self._rec
        self._kind = self._track.kind
        self._shape = self._track_core_shape(core)
        self._track.setup(rec, core)
        rec.log("reward", rr.SeriesLines(names="reward"), static=True)
        meta = {"domain": self._track.domain, "n_agents": int(core.n_agents), "size": int(getattr(core, "size", 0)),
                "success": self._track.success}
        rec.log("meta", rr.AnyValues(**{k: _arrow([v]) for k, v in meta.items()}), static=True)

    # ------------------------------------------------------------------ sending
    def _episode_row(self, name: str, start: int, end: int, cycles: int) -> dict:
        row = {"index": len(self.recorded), **self.labels, **self._episode_labels,
               "outcome": name, "start": int(start), "end": int(end), "cycles": int(cycles)}
        return row

    def _finish(self, name: str, start: int, end: int, cycles: int, extra_events: list) -> None:
        """Queue the episode's /episodes row and its events; flush when enough cycles are pending."""
        rr = _rr()
        idx = len(self.recorded)
        row = self._episode_row(name, start, end, cycles)
        self._out.add_row(start, row)
        desc = ", ".join(f"{k} {v}" for k, v in row.items() if k not in ("index", "outcome", "start", "end", "cycles"))
        ev = [(0, "INFO", f"episode {idx} begins ({desc})")]
        ev += extra_events
        ev += self._events
        level = "INFO" if name == self._track.success else "WARN"
        ev.append((cycles, level, f"{name} after {cycles} cycles (episode {idx})"))
        ev.sort(key=lambda e: e[0])
        cyc = np.array([e[0] for e in ev], dtype=np.int64)
        self._out.add("events", rr.TextLog, start, cyc, idx,
                      {"text": [e[2] for e in ev], "level": [e[1] for e in ev]})
        self.recorded.append(row)
        self._next_start = end + EPISODE_GAP
        if self._out.cycles >= FLUSH_CYCLES:
            self._out.flush(self._rec)


def env_recorder(record, record_mode: str, labels: dict):
    """The recorder of an environment's ``record=``/``record_mode=`` arguments: None without ``record``,
    else an :class:`EpisodeRecorder` writing every episode (``"all"``) or only the successes (``"goals"``)."""
    if record_mode not in ("all", "goals"):
        raise ValueError(f"record_mode must be 'all' or 'goals', got {record_mode!r}")
    if record is None:
        return None
    return EpisodeRecorder(record, mode=record_mode, labels=labels)
