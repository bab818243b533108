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
    rolls if nothing stops it (docs/hfo.md: decay 0.94 per cycle); labelled with the
    action (SHOOT, PASS_NEAR, PASS_FAR, DRIBBLE; the keeper's kick ``CLEAR``); shown for
    ``KICK_SHOW_CYCLES`` cycles. The event log gives each kick's velocity change dv.
    ``/features/offense_<i>``: the six HFO features (docs/hfo.md), six scalars per cycle
    in ``FEATURE_NAMES`` order, one named series each, computed at the episode's end from the
    buffered positions by :func:`hfo_sim.features.hfo_features_batch`.
    ``/reward``: the shared reward of each cycle (non-zero only at the end).
    ``/events``: text log: episode start (its labels), decisions (DEBUG), events passed to
    :meth:`EpisodeRecorder.log_event` (e.g. a shared Q-value), the outcome.
    ``/episodes``: one row per recorded episode at its start cycle (``rr.AnyValues``):
    index, labels (run, episode, phase, method, ...), outcome, start, end, cycles.
    ``/meta`` (static): domain ("hfo", "predator-prey", "spread"), n_agents, size, success
    (the status of a successful episode).
    Grids: ``/world/agents`` (labelled ``predator_<i> <Move>`` / ``agent_<i> <Move>``),
    ``/world/<body>`` for the core's other bodies (Predator-Prey's ``prey``), ``/world/landmarks``
    (Spread, static).

Cost: an episode that is not selected (mode ``eval`` in training, or any other known
in advance) installs nothing. In mode ``goals`` the outcome is unknown until the end,
so every episode is buffered: the HFO ``cycle_hook`` copies the game's read-only state
mirrors into a preallocated flat Python list (about 0.8 µs per cycle, ``hook_us_per_cycle`` of
``hfo_sim.benchmarks.recording``, against about 50 µs for the cycle itself; storing the
same values element by element into a numpy array costs about three times as much), and only an
episode that ends in success is converted to numpy and queued; queued episodes are
sent with one ``send_columns`` per entity every ``FLUSH_CYCLES`` cycles and at ``close()``
(rerun's cost per call, about 0.3-0.5 ms, would otherwise dominate short episodes), so
the file is complete only after ``close()``.
A grid core's ``step_hook`` copies its ``cells()`` the same way. Both hooks are the cores'
public observer interface (:mod:`hfo_sim.recording.tracks`); the recorder installs one only
while an episode is buffered and restores the previous one after.

Success ("goals"): the core's own success status, ``GOAL`` (HFO), ``CAPTURED``
(Predator-Prey), ``COVERED`` (Spread).

Modules: :mod:`~hfo_sim.recording.recorder` (the lifecycle: :class:`EpisodeRecorder`),
:mod:`~hfo_sim.recording.tracks` (what is taken from each kind of core and how it is drawn),
:mod:`~hfo_sim.recording.columns` (the column buffer), :mod:`~hfo_sim.recording.layout`
(timelines, styles, the pitch and the blueprints). Recordings of a sweep's runs are named and
labelled by :mod:`hfo_sim.experiment.recordings`.
"""

from __future__ import annotations

from .layout import APPLICATION_ID, EPISODE_CYCLE_TIMELINE, EPISODE_GAP, EPISODE_TIMELINE, MODES, TIMELINE, \
    grid_blueprint, hfo_blueprint, pitch_strips
from .recorder import FLUSH_CYCLES, EpisodeRecorder, env_recorder
from .tracks import GridTrack, HFOTrack, track_for

#: The success statuses of the shipped domains: what a file written before ``/meta`` held its
#: ``success`` counts as a goal (the replay's fallback).
SUCCESS_STATUSES = frozenset({"GOAL", "CAPTURED", "COVERED"})

__all__ = ["APPLICATION_ID", "EPISODE_CYCLE_TIMELINE", "EPISODE_GAP", "EPISODE_TIMELINE", "FLUSH_CYCLES",
           "EpisodeRecorder", "GridTrack", "HFOTrack", "MODES", "SUCCESS_STATUSES", "TIMELINE", "env_recorder",
           "grid_blueprint", "hfo_blueprint", "pitch_strips", "track_for"]
