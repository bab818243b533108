"""The recordings' layout: timelines, entity styles, the HFO pitch drawing and the viewer's blueprints."""

from __future__ import annotations

import math

import numpy as np

from hfo_sim.constants import (GOAL_AREA_HALF_WIDTH, GOAL_AREA_LENGTH, GOAL_DEPTH, GOAL_HALF_WIDTH, PENALTY_AREA_HALF_WIDTH,
                               PENALTY_AREA_X, PITCH_HALF_LENGTH, PITCH_HALF_WIDTH, POST_RADIUS)

APPLICATION_ID = "hfo_sim"
MODES = ("goals", "eval", "all")
TIMELINE = "cycle"
EPISODE_TIMELINE = "episode"
EPISODE_CYCLE_TIMELINE = "episode_cycle"
EPISODE_GAP = 10                 # empty global cycles between two recorded episodes
KICK_SHOW_CYCLES = 5             # a kick arrow stays visible this many cycles
SERIES_WINDOW = 200              # cycles of features / reward shown before the time cursor

# Field drawing details the simulator does not need: rcssserver's field lines (penalty spot 11 m,
# centre circle and penalty arc radius 9.15 m).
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

TEXT_LEVELS = ("TRACE", "DEBUG", "INFO", "WARN", "ERROR", "CRITICAL")    # rerun's TextLog levels


def _rr():
    """The rerun module (imported on first use: nothing loads rerun before a recording is made)."""
    import rerun

    return rerun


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
