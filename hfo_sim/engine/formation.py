"""librcsc's Delaunay-triangulation formation (``FormationDT``): a team's home positions as a function of the ball.

agent2d places every player at a "home position" read from a formation: a table of
sample situations (a ball position -> the 11 players' positions) built with
fedit. ``FormationDT`` triangulates the samples' ball positions (Delaunay) and, for a
query ball point, interpolates the players' positions linearly inside the triangle
that contains it; outside the triangulation it answers the positions of the sample
whose ball is nearest.

Data. ``hfo_sim/engine/data/formations.npz`` holds, in this project's own format, the
samples of the formations of agent2d's base team that HFO plays (LARG/HFO
``bin/teams/base/config/formations-dt/``: HFO's ``Teams.Agent2d`` and
``Trainer.launch_agent`` start every agent2d player with ``--config_dir
<...>/config/formations-dt``): one entry per formation ``Strategy::read`` (HFO
``src/strategy.cpp``) loads, named after its file: the 8 ``DelaunayTriangulation`` ones
(kernel ids ``FORMATION_*`` below; role names, symmetry numbers, sample balls and the 11
players of each sample, as librcsc stores them after reading) and the 5 ``Static`` ones
(set plays only; not in the kernel tables). :func:`load_formations` reads entries;
:func:`parse_formation` reads a formation file in librcsc's text format (e.g. one of
your own, or what :func:`format_formation` writes).

The text reader follows librcsc (``Formation::read`` -> ``FormationDT::readV2`` ->
``SampleDataSet::read``: coordinates rounded to 0.01 by ``rint``). At import time this
module loads the shipped formations and rebuilds librcsc's own triangulation by
running a Python port of its incremental algorithm (``DelaunayTriangulation::compute``:
a super triangle, point insertion, edge flips; ``FormationDT::train``). The port
reproduces librcsc's triangles, their ids (which fix the search order) and each
triangle's vertex order (which fixes the interpolation's arithmetic), so the kernel
answers what librcsc answers, to the last bit on the checked points. (scipy's Qhull
triangulation is not used: it orders triangles and vertices differently and may split
co-circular sample quadruples the other way, which changes the interpolation.)

Run time: :func:`formation_position` (numba), ``FormationDT::getPosition``:
``DelaunayTriangulation::findTriangleContains`` then ``FormationDT::interpolate``.

Units: metres, in the team's own frame (its goal at x = -52.5); uniform numbers 1..11.

Ported (librcsc as HFO pins it, github.com/mhauskn/librcsc):
- rcsc/formation/formation.cpp: Formation::read, readHeader (parsing)
- rcsc/formation/formation_dt.cpp: FormationDT::readV2, readRolesV2, train, getPosition,
  interpolate
- rcsc/formation/formation_static.cpp: FormationStatic::readPlayers (parsing)
- rcsc/formation/sample_data.cpp: SampleDataSet::read, readV2, readSample, readConstraints
  (and round_coordinates)
- rcsc/geom/delaunay_triangulation.cpp/.h: DelaunayTriangulation::addVertex,
  createInitialTriangle, compute, updateContainedVertex, updateOnlineVertex, legalizeEdge,
  removeInitialVertices, findTriangleContains, findNearestVertex; Triangle, Edge
- rcsc/geom/triangle_2d.cpp: Triangle2D::circumcenter
- rcsc/geom/line_2d.cpp/.h, segment_2d.cpp/.h: Line2D (two points, perpendicular_bisector,
  intersection), Segment2D::intersection(Line2D), Segment2D::contains
"""

from __future__ import annotations

import math
import os
from collections import namedtuple

import numpy as np

from hfo_sim.engine.jit import kernel

DATA_FILE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data", "formations.npz")

# --------------------------------------------------------------------------- constants of the source

SAMPLE_PRECISION = 0.01        # SampleData::PRECISION: sample coordinates are rounded to it
DT_EPSILON = 1.0e-10           # DelaunayTriangulation::EPSILON (on-line / degenerate tests)
LINE_EPSILON = 1.0e-10         # Line2D::EPSILON (parallel lines)
SEGMENT_CALC_ERROR = 1.0e-9    # Segment2D::CALC_ERROR (Segment2D::contains)
CIRCUMCENTER_EPS = 1.0e-10     # Triangle2D::circumcenter: degenerate triangle threshold
SAME_VERTEX_DIST2 = 1.0e-6     # DelaunayTriangulation::addVertex: a vertex this close (squared) is refused
VERTEX_HIT_DIST2 = 1.0e-5      # FormationDT::interpolate: focus on vertex 0 when no intersection
NEAREST_INIT_DIST2 = 10000000.0  # DelaunayTriangulation::findNearestVertex: initial min distance^2
# FormationDT::train: the triangulation is initialised with the pitch rectangle (-60,-45) 120 x 90
TRAIN_REGION_CENTER = (0.0, 0.0)
TRAIN_REGION_SIZE = (120.0, 90.0)

# the DelaunayTriangulation formations Strategy::read loads (kernel ids)
FORMATION_NORMAL = 0
FORMATION_OFFENSE = 1
FORMATION_DEFENSE = 2
FORMATION_KICKIN_OUR = 3
FORMATION_SETPLAY_OPP = 4
FORMATION_SETPLAY_OUR = 5
FORMATION_INDIRECT_FREEKICK_OPP = 6
FORMATION_INDIRECT_FREEKICK_OUR = 7
DT_FILES = (
    "normal-formation.conf",                # Strategy::NORMAL_FORMATION_CONF
    "offense-formation.conf",               # OFFENSE_FORMATION_CONF
    "defense-formation.conf",               # DEFENSE_FORMATION_CONF
    "kickin-our-formation.conf",            # KICKIN_OUR_FORMATION_CONF
    "setplay-opp-formation.conf",           # SETPLAY_OPP_FORMATION_CONF
    "setplay-our-formation.conf",           # SETPLAY_OUR_FORMATION_CONF
    "indirect-freekick-opp-formation.conf",  # INDIRECT_FREEKICK_OPP_FORMATION_CONF
    "indirect-freekick-our-formation.conf",  # INDIRECT_FREEKICK_OUR_FORMATION_CONF
)
# the Static formations Strategy::read loads (set plays; not in the kernel tables)
STATIC_FILES = (
    "before-kick-off.conf",                 # BEFORE_KICK_OFF_CONF
    "goal-kick-opp.conf",                   # GOAL_KICK_OPP_FORMATION_CONF
    "goal-kick-our.conf",                   # GOAL_KICK_OUR_FORMATION_CONF
    "goalie-catch-opp.conf",                # GOALIE_CATCH_OPP_FORMATION_CONF
    "goalie-catch-our.conf",                # GOALIE_CATCH_OUR_FORMATION_CONF
)

# Formation side types (Formation::SideType from the symmetry number of a role line)
SIDE_CENTER = 0      # symmetry number 0
SIDE_SIDE = -1       # symmetry number < 0 (has a mirrored partner)
SIDE_SYMMETRY = 1    # symmetry number > 0 (mirrors that player)

#: A parsed formation file. DelaunayTriangulation: ``balls`` (n, 2), ``players`` (n, 11, 2)
#: (rounded as librcsc stores them), ``constraints`` (pairs of sample indices). Static:
#: ``balls`` None, ``players`` (11, 2).
FormationData = namedtuple("FormationData", ["method", "version", "role_names", "symmetry",
                                             "balls", "players", "constraints"])


# --------------------------------------------------------------------------- parsing

def _is_comment(line):
    """librcsc's skip test in its readers: empty, '#...' or '//...' lines."""
    return line == "" or line[0] == "#" or line.startswith("//")


def _round_coord(v):
    """sample_data.cpp round_coordinates: rint(v / PRECISION) * PRECISION."""
    return float(np.rint(v / SAMPLE_PRECISION) * SAMPLE_PRECISION)


class _Lines:
    """std::getline over a file's lines (no trailing newline), with librcsc's comment skipping."""

    def __init__(self, text):
        self.lines = text.split("\n")
        if self.lines and self.lines[-1] == "":
            self.lines.pop()
        self.i = 0

    def getline(self):
        if self.i >= len(self.lines):
            raise ValueError("unexpected end of file")
        line = self.lines[self.i]
        self.i += 1
        return line

    def next_content(self):
        while True:
            line = self.getline()
            if not _is_comment(line):
                return line


def _scan_floats(tokens, n):
    return [float(t) for t in tokens[:n]]


def parse_formation(path):
    """Read a formation file as librcsc's ``Formation::read`` does (DelaunayTriangulation v2 or Static).

    Raises ValueError where librcsc's reader fails (returns false). Only the formats of
    the files HFO ships are supported (DT version 2, Static).
    """
    with open(path) as fh:
        src = _Lines(fh.read())
    # Formation::readHeader
    head = src.next_content().split()
    if len(head) < 2 or head[0] != "Formation":
        raise ValueError(f"{path}: no Formation tag")
    method = head[1]
    version = int(head[2]) if len(head) > 2 else 0
    if method == "Static":
        return _read_static(src, path, version)
    if method != "DelaunayTriangulation":
        raise ValueError(f"{path}: unsupported formation type {method}")
    if version < 2:
        raise ValueError(f"{path}: FormationDT version {version} (readV1) is not supported")
    # FormationDT::readRolesV2
    if src.next_content() != "Begin Roles":
        raise ValueError(f"{path}: no 'Begin Roles'")
    role_names, symmetry = [], []
    for unum in range(1, 12):
        tok = src.next_content().split()
        if len(tok) < 3 or int(tok[0]) != unum:
            raise ValueError(f"{path}: bad role line for {unum}")
        role_names.append(tok[1][:127])
        symmetry.append(int(tok[2]))
    if src.next_content() != "End Roles":
        raise ValueError(f"{path}: no 'End Roles'")
    # SampleDataSet::read
    line = src.next_content()
    if not line.startswith("Begin Samples"):
        raise ValueError(f"{path}: no 'Begin Samples' (old sample format not supported)")
    tok = line.split()
    data_version, data_size = int(tok[2]), int(tok[3])
    if data_version < 2 or data_size < 0:
        raise ValueError(f"{path}: sample data version {data_version} size {data_size}")
    balls = np.zeros((data_size, 2))
    players = np.zeros((data_size, 11, 2))
    for i in range(data_size):   # SampleDataSet::readSample
        line = src.next_content()   # sscanf "----- %d -----" == 1 and the index is i
        tok = line[5:].split() if line.startswith("-----") else []
        try:
            index = int(tok[0])
        except (IndexError, ValueError):
            index = -1
        if index != i:
            raise ValueError(f"{path}: bad data segment {i}")
        tok = src.getline().split()
        if len(tok) < 3 or tok[0] != "Ball":
            raise ValueError(f"{path}: bad ball line in sample {i}")
        bx, by = _scan_floats(tok[1:], 2)
        balls[i] = _round_coord(bx), _round_coord(by)
        for unum in range(1, 12):
            tok = src.getline().split()
            if len(tok) < 3 or int(tok[0]) != unum:
                raise ValueError(f"{path}: bad player line {unum} in sample {i}")
            x, y = _scan_floats(tok[1:], 2)
            players[i, unum - 1] = _round_coord(x), _round_coord(y)
    if src.getline() != "End Samples":
        raise ValueError(f"{path}: no 'End Samples'")
    # SampleDataSet::readConstraints (optional block)
    constraints = []
    save = src.i
    line = src.getline() if src.i < len(src.lines) else ""
    if line.startswith("Begin Constraints"):
        n = int(line.split()[2])
        for _ in range(n):
            a, b = src.getline().split()[:2]
            constraints.append((int(a), int(b)))
        if src.getline() != "End Constraints":
            raise ValueError(f"{path}: no 'End Constraints'")
    else:
        src.i = save
    # FormationDT::readV2: the next content line must be "End" (reaching the end of the file is accepted)
    while src.i < len(src.lines):
        line = src.getline()
        if _is_comment(line):
            continue
        if line != "End":
            raise ValueError(f"{path}: no 'End' tag")
        break
    # Formation::read: a mirrored player must not mirror a mirrored player
    for i in range(11):
        ref = symmetry[i]
        if ref > 0 and symmetry[ref - 1] > 0:
            raise ValueError(f"{path}: bad symmetry of player {i + 1}")
    return FormationData(method, version, tuple(role_names), tuple(symmetry), balls, players,
                         tuple(constraints))


def format_formation(d):
    """The text of formation ``d`` (a :data:`FormationData`) in the format :func:`parse_formation` reads:
    librcsc's ``DelaunayTriangulation`` version 2 (roles, samples, constraints) or ``Static``."""
    num = lambda v: repr(float(v))    # noqa: E731  (shortest text that reads back to the same float)
    if d.method == "Static":
        lines = [f"Formation Static {d.version}" if d.version else "Formation Static"]
        lines += [f"{u + 1} {d.role_names[u]} {num(x)} {num(y)}" for u, (x, y) in enumerate(d.players)]
        return "\n".join(lines) + "\n"
    lines = [f"Formation {d.method} {d.version}", "Begin Roles"]
    lines += [f"{u + 1} {d.role_names[u]} {d.symmetry[u]}" for u in range(11)]
    lines += ["End Roles", f"Begin Samples 2 {len(d.balls)}"]
    for i, (bx, by) in enumerate(d.balls):
        lines += [f"----- {i} -----", f"Ball {num(bx)} {num(by)}"]
        lines += [f"{u + 1} {num(x)} {num(y)}" for u, (x, y) in enumerate(d.players[i])]
    lines.append("End Samples")
    if d.constraints:
        lines.append(f"Begin Constraints {len(d.constraints)}")
        lines += [f"{a} {b}" for a, b in d.constraints]
        lines.append("End Constraints")
    lines.append("End")
    return "\n".join(lines) + "\n"


def load_formations(names, path=DATA_FILE):
    """The shipped formations ``names`` (file names of :data:`DT_FILES` or :data:`STATIC_FILES`) as
    :data:`FormationData`, in that order, read from ``formations.npz`` (opened once)."""
    with np.load(path) as z:
        return [_formation_entry(z, name, path) for name in names]


def load_formation(name, path=DATA_FILE):
    """One shipped formation (see :func:`load_formations`)."""
    return load_formations([name], path)[0]


def _formation_entry(z, name, path):
    key = name[:-5] if name.endswith(".conf") else name
    if f"{key}.method" not in z.files:
        raise KeyError(f"no formation {name!r} in {path}")
    method, version = str(z[f"{key}.method"]), int(z[f"{key}.version"])
    roles = tuple(str(r) for r in z[f"{key}.roles"])
    players = np.array(z[f"{key}.players"], dtype=np.float64)
    if method == "Static":
        return FormationData(method, version, roles, None, None, players, ())
    return FormationData(method, version, roles, tuple(int(v) for v in z[f"{key}.symmetry"]),
                         np.array(z[f"{key}.balls"], dtype=np.float64), players,
                         tuple((int(a), int(b)) for a, b in z[f"{key}.constraints"]))


def _read_static(src, path, version):
    """FormationStatic::readPlayers: 11 lines 'unum role x y' (lines that do not scan are skipped)."""
    role_names, pos = [], np.zeros((11, 2))
    for i in range(11):
        while True:
            tok = src.next_content().split()
            try:
                unum, name, x, y = int(tok[0]), tok[1], float(tok[2]), float(tok[3])
            except (IndexError, ValueError):
                continue
            break
        if unum != i + 1:
            raise ValueError(f"{path}: bad player line {i + 1}")
        role_names.append(name)
        pos[i] = x, y
    return FormationData("Static", version, tuple(role_names), None, None, pos, ())


# --------------------------------------------------------------------------- librcsc geometry (Python, import time)

_INVALID = None   # Vector2D::INVALIDATED


def _line_from_points(p1x, p1y, p2x, p2y):
    """Line2D(p1, p2): a x + b y + c = 0."""
    a = -(p2y - p1y)
    b = p2x - p1x
    c = -a * p1x - b * p1y
    return a, b, c


def _perpendicular_bisector(p1x, p1y, p2x, p2y):
    """Line2D::perpendicular_bisector."""
    if abs(p2x - p1x) < LINE_EPSILON and abs(p2y - p1y) < LINE_EPSILON:
        return _line_from_points(p1x, p1y, p1x + 1.0, p1y)
    tmp = (p2x * p2x - p1x * p1x + p2y * p2y - p1y * p1y) * -0.5
    return p2x - p1x, p2y - p1y, tmp


def _line_intersection(l1, l2):
    """Line2D::intersection: None when (nearly) parallel."""
    a1, b1, c1 = l1
    a2, b2, c2 = l2
    tmp = a1 * b2 - b1 * a2
    if abs(tmp) < LINE_EPSILON:
        return _INVALID
    return (b1 * c2 - b2 * c1) / tmp, (a2 * c1 - a1 * c2) / tmp


def circumcenter(a, b, c):
    """Triangle2D::circumcenter(a, b, c), with the source's control flow.

    Quirk kept: the intersection of the perpendicular bisectors is only *returned* when
    the first pair (ab, bc) is parallel and another pair is not; otherwise (always, for
    a proper triangle) the closed formula below the comment block gives the result.
    None for a degenerate triangle.
    """
    l_ab = _perpendicular_bisector(a[0], a[1], b[0], b[1])
    l_bc = _perpendicular_bisector(b[0], b[1], c[0], c[1])
    sol = _line_intersection(l_ab, l_bc)
    if sol is _INVALID:
        l_ca = _perpendicular_bisector(c[0], c[1], a[0], a[1])
        sol = _line_intersection(l_ab, l_ca)
        if sol is not _INVALID:
            return sol
        sol = _line_intersection(l_bc, l_ca)
        if sol is not _INVALID:
            return sol
    abx, aby = b[0] - a[0], b[1] - a[1]
    cax, cay = c[0] - a[0], c[1] - a[1]
    tmp = abx * cay - aby * cax
    if abs(tmp) < CIRCUMCENTER_EPS:
        return _INVALID
    inv = 0.5 / tmp
    ab_len2 = abx * abx + aby * aby
    ca_len2 = cax * cax + cay * cay
    xcc = inv * (ab_len2 * cay - ca_len2 * aby)
    ycc = inv * (abx * ca_len2 - cax * ab_len2)
    return a[0] + xcc, a[1] + ycc


class _Vertex:
    __slots__ = ("id", "pos")

    def __init__(self, vid, x, y):
        self.id = vid
        self.pos = (x, y)


class _Edge:
    __slots__ = ("id", "v", "tri")

    def __init__(self, eid, v0, v1):
        self.id = eid
        self.v = (v0, v1)
        self.tri = [None, None]

    def remove_triangle(self, t):
        if self.tri[0] is t:
            self.tri[0] = None
        if self.tri[1] is t:
            self.tri[1] = None

    def set_triangle(self, t):
        if self.tri[0] is t or self.tri[1] is t:
            return
        if self.tri[0] is None:
            self.tri[0] = t
        elif self.tri[1] is None:
            self.tri[1] = t

    def has_vertex(self, v):
        return self.v[0] is v or self.v[1] is v


class _Triangle:
    __slots__ = ("id", "e", "v", "cc", "r")

    def __init__(self, tid, e0, e1, e2):
        self.id = tid
        self.e = (e0, e1, e2)
        for e in self.e:
            e.set_triangle(self)
        v0, v1 = e0.v
        v2 = e1.v[0] if (v0 is not e1.v[0] and v1 is not e1.v[0]) else e1.v[1]
        self.v = (v0, v1, v2)
        self.cc = circumcenter(v0.pos, v1.pos, v2.pos)
        if self.cc is _INVALID:
            self.r = 0.0
        else:
            dx, dy = self.cc[0] - v0.pos[0], self.cc[1] - v0.pos[1]
            self.r = math.sqrt(dx * dx + dy * dy)

    def detach(self):
        """~Triangle: remove this triangle from its edges."""
        for e in self.e:
            e.remove_triangle(self)

    def contains(self, p):
        """Triangle::contains: p strictly inside the circumcircle."""
        dx, dy = p[0] - self.cc[0], p[1] - self.cc[1]
        return dx * dx + dy * dy < self.r * self.r

    def vertex_exclude(self, v1, v2):
        for v in self.v:
            if v is not v1 and v is not v2:
                return v
        return None

    def edge_include(self, v1, v2):
        for e in self.e:
            if e.has_vertex(v1) and e.has_vertex(v2):
                return e
        return None


NOT_CONTAINED, CONTAINED, ONLINE = 0, 1, 2


def _find_triangle_contains(triangles, p):
    """DelaunayTriangulation::findTriangleContains(pos, &sol): first triangle (by id) containing p."""
    px, py = p
    for t in triangles.values():   # std::map<int, Triangle*>: ascending ids (dict insertion order)
        ccx, ccy = t.cc
        if abs(ccx - px) > t.r or abs(ccy - py) > t.r:
            continue
        r0x, r0y = t.v[0].pos[0] - px, t.v[0].pos[1] - py
        r1x, r1y = t.v[1].pos[0] - px, t.v[1].pos[1] - py
        r2x, r2y = t.v[2].pos[0] - px, t.v[2].pos[1] - py
        o0 = r0x * r1y - r0y * r1x
        o1 = r1x * r2y - r1y * r2x
        o2 = r2x * r0y - r2y * r0x
        if abs(o0) <= DT_EPSILON:
            if r0x * r1x > DT_EPSILON or r0y * r1y > DT_EPSILON:
                continue
            return ONLINE, t
        if abs(o1) <= DT_EPSILON:
            if r1x * r2x > DT_EPSILON or r1y * r2y > DT_EPSILON:
                continue
            return ONLINE, t
        if abs(o2) <= DT_EPSILON:
            if r2x * r0x > DT_EPSILON or r2y * r0y > DT_EPSILON:
                continue
            return ONLINE, t
        if (o0 >= 0.0 and o1 >= 0.0 and o2 >= 0.0) or (o0 <= 0.0 and o1 <= 0.0 and o2 <= 0.0):
            return CONTAINED, t
    return NOT_CONTAINED, None


class DelaunayTriangulation:
    """librcsc DelaunayTriangulation (rcsc/geom/delaunay_triangulation.cpp), ported for import-time use.

    ``vertices``: the accepted vertices in insertion order (ids 0..); ``triangles``: id ->
    triangle, in ascending id order; each triangle's ``v`` keeps librcsc's vertex order.
    """

    def __init__(self, center, size):
        # init(region): clear(); createInitialTriangle(region)
        self.vertices = []
        self.edges = {}
        self.triangles = {}
        self.edge_count = 0
        self.tri_count = 0
        max_size = max(size[0] + 1.0, size[1] + 1.0)
        big = max(1000.0 * max_size, 1000.0)
        self.initial = (_Vertex(-1, center[0] + big, center[1]),
                        _Vertex(-2, center[0], center[1] + big),
                        _Vertex(-3, center[0] - big, center[1] - big))
        e0 = self._create_edge(self.initial[0], self.initial[1])
        e1 = self._create_edge(self.initial[1], self.initial[2])
        e2 = self._create_edge(self.initial[2], self.initial[0])
        self._create_triangle(e0, e1, e2)

    # containers ------------------------------------------------------------------
    def _create_edge(self, v0, v1):
        e = _Edge(self.edge_count, v0, v1)
        self.edge_count += 1
        self.edges[e.id] = e
        return e

    def _create_triangle(self, e0, e1, e2):
        t = _Triangle(self.tri_count, e0, e1, e2)
        self.tri_count += 1
        self.triangles[t.id] = t
        return t

    def _remove_triangle(self, t):
        if t is not None and t.id in self.triangles:
            t.detach()
            del self.triangles[t.id]

    def _remove_edge(self, e):
        if e is not None:
            self.edges.pop(e.id, None)

    # public ------------------------------------------------------------------------
    def add_vertex(self, x, y):
        """addVertex: -1 (refused) when an existing vertex is within 1e-3 m."""
        for v in self.vertices:
            if (v.pos[0] - x) ** 2 + (v.pos[1] - y) ** 2 < SAME_VERTEX_DIST2:
                return -1
        vid = len(self.vertices)
        self.vertices.append(_Vertex(vid, x, y))
        return vid

    def compute(self):
        """compute(): insert every vertex in order, then drop the super triangle's vertices."""
        if len(self.vertices) < 3:
            self._remove_initial_vertices()
            return
        if len(self.triangles) == 0 or len(self.triangles) > 3:
            raise ValueError("createInitialTriangle() from the vertices is not ported (not used by FormationDT)")
        for v in self.vertices:
            kind, tri = _find_triangle_contains(self.triangles, v.pos)
            if tri is None or kind == NOT_CONTAINED:
                raise ValueError(f"compute(): could not place vertex {v.pos}")
            ok = (self._update_contained_vertex(v, tri) if kind == CONTAINED
                  else self._update_online_vertex(v, tri))
            if not ok:
                raise ValueError(f"compute(): illegal vertex {v.pos}")
        self._remove_initial_vertices()

    # algorithm ---------------------------------------------------------------------
    def _update_contained_vertex(self, nv, tri):
        new_edges = [self._create_edge(nv, tri.v[i]) for i in range(3)]
        old_edges, new_tri = [None] * 3, [None] * 3
        for i, (a, b) in enumerate(((0, 1), (1, 2), (2, 0))):   # edge_pairs
            old_edges[i] = tri.edge_include(new_edges[a].v[1], new_edges[b].v[1])
            old_edges[i].remove_triangle(tri)
            new_tri[i] = self._create_triangle(old_edges[i], new_edges[a], new_edges[b])
            if new_tri[i].cc is _INVALID:
                return False
        self._remove_triangle(tri)
        for i in range(3):
            if not self._legalize_edge(new_tri[i], nv, old_edges[i]):
                return False
        return True

    def _update_online_vertex(self, nv, tri):
        online_count, online_edge = 0, None
        for e in tri.e:
            r0x, r0y = e.v[0].pos[0] - nv.pos[0], e.v[0].pos[1] - nv.pos[1]
            r1x, r1y = e.v[1].pos[0] - nv.pos[0], e.v[1].pos[1] - nv.pos[1]
            if abs(r0x * r1y - r0y * r1x) <= DT_EPSILON:
                online_edge = e
                online_count += 1
        if online_count >= 2 or online_edge is None:
            return False
        new_edge = [self._create_edge(nv, online_edge.v[i]) for i in range(2)]
        tri_vertex = tri.vertex_exclude(*online_edge.v)
        if tri_vertex is None:
            return False
        new_edge_in_tri = self._create_edge(nv, tri_vertex)
        old_in_tri, new_in_tri = [None, None], [None, None]
        for i in range(2):
            old_in_tri[i] = tri.edge_include(new_edge[i].v[1], tri_vertex)
            old_in_tri[i].remove_triangle(tri)
            new_in_tri[i] = self._create_triangle(old_in_tri[i], new_edge[i], new_edge_in_tri)
            if new_in_tri[i].cc is _INVALID:
                return False
        adjacent = online_edge.tri[1] if online_edge.tri[0] is tri else online_edge.tri[0]
        old_in_adj, new_in_adj = [None, None], [None, None]
        if adjacent is not None:
            adj_vertex = adjacent.vertex_exclude(*online_edge.v)
            if adj_vertex is None:
                return False
            new_edge_in_adj = self._create_edge(nv, adj_vertex)
            for i in range(2):
                old_in_adj[i] = adjacent.edge_include(new_edge[i].v[1], adj_vertex)
                old_in_adj[i].remove_triangle(adjacent)
                new_in_adj[i] = self._create_triangle(old_in_adj[i], new_edge[i], new_edge_in_adj)
                if new_in_adj[i].cc is _INVALID:
                    return False
        self._remove_triangle(tri)
        if adjacent is not None:
            self._remove_triangle(adjacent)
        self._remove_edge(online_edge)
        for i in range(2):
            if not self._legalize_edge(new_in_tri[i], nv, old_in_tri[i]):
                return False
        if adjacent is not None:
            for i in range(2):
                if not self._legalize_edge(new_in_adj[i], nv, old_in_adj[i]):
                    return False
        return True

    def _legalize_edge(self, new_tri, nv, shared):
        if new_tri is None:
            return False
        adjacent = shared.tri[1] if shared.tri[0] is new_tri else shared.tri[0]
        if adjacent is None:
            return True
        if not adjacent.contains(nv.pos):
            return True
        adj_vertex = adjacent.vertex_exclude(*shared.v)
        in_new = []
        for e in new_tri.e:
            if e is not shared:
                in_new.append(e)
                e.remove_triangle(new_tri)
        in_adj = []
        for e in adjacent.e:
            if e is not shared:
                in_adj.append(e)
                e.remove_triangle(adjacent)
        if in_adj[1].has_vertex(in_new[0].v[0]) or in_adj[1].has_vertex(in_new[0].v[1]):
            in_adj[0], in_adj[1] = in_adj[1], in_adj[0]
        new_edge = self._create_edge(nv, adj_vertex)
        flipped = [None, None]
        for i in range(2):
            flipped[i] = self._create_triangle(new_edge, in_new[i], in_adj[i])
            if flipped[i].cc is _INVALID:
                return False
        self._remove_triangle(new_tri)
        self._remove_triangle(adjacent)
        self._remove_edge(shared)
        for i in range(2):
            if not self._legalize_edge(flipped[i], nv, in_adj[i]):
                return False
        return True

    def _remove_initial_vertices(self):
        removed = []
        for e in self.edges.values():   # std::map<int, Edge*>: ascending ids
            for iv in self.initial:
                if e.v[0] is iv or e.v[1] is iv:
                    removed.append(e)
                    break
        for e in removed:
            self._remove_triangle(e.tri[0])
            self._remove_triangle(e.tri[1])
            self._remove_edge(e)


def build_triangulation(balls):
    """FormationDT::train: the pitch-region triangulation of the samples' ball points.

    The positions of a vertex are read from ``M_sample_vector.at(vertex id)``: the sample
    with the vertex's index, even if ``addVertex`` refused an earlier duplicate ball point
    (a librcsc quirk the kernel tables keep; no file HFO uses has a duplicate).
    """
    dt = DelaunayTriangulation(TRAIN_REGION_CENTER, TRAIN_REGION_SIZE)
    for bx, by in balls:
        dt.add_vertex(float(bx), float(by))
    dt.compute()
    return dt


# --------------------------------------------------------------------------- tables for the kernel

def _load_all():
    loaded = load_formations(DT_FILES + STATIC_FILES)
    data = loaded[:len(DT_FILES)]
    static = dict(zip(STATIC_FILES, loaded[len(DT_FILES):]))
    tris = [build_triangulation(d.balls) for d in data]
    nf = len(data)
    vmax = max(len(t.vertices) for t in tris)
    smax = max(d.balls.shape[0] for d in data)
    tmax = max(len(t.triangles) for t in tris)
    vert = np.zeros((nf, vmax, 2))
    n_vert = np.zeros(nf, dtype=np.int64)
    pos = np.zeros((nf, smax, 11, 2))
    tri_v = np.zeros((nf, tmax, 3), dtype=np.int64)
    tri_cc = np.zeros((nf, tmax, 2))
    tri_r = np.zeros((nf, tmax))
    n_tri = np.zeros(nf, dtype=np.int64)
    for f, (d, t) in enumerate(zip(data, tris)):
        n_vert[f] = len(t.vertices)
        for v in t.vertices:
            vert[f, v.id] = v.pos
        pos[f, :d.players.shape[0]] = d.players
        n_tri[f] = len(t.triangles)
        for i, tr in enumerate(t.triangles.values()):
            tri_v[f, i] = [v.id for v in tr.v]
            tri_cc[f, i] = tr.cc
            tri_r[f, i] = tr.r
    return data, static, tris, vert, n_vert, pos, tri_v, tri_cc, tri_r, n_tri


(DT_FORMATIONS, STATIC_FORMATIONS, TRIANGULATIONS,
 VERTEX_POS, N_VERTEX, SAMPLE_POS, TRI_VERTEX, TRI_CENTER, TRI_RADIUS, N_TRI) = _load_all()
N_FORMATIONS = len(DT_FILES)

#: Formation::SideType of each (formation, unum - 1): SIDE_CENTER / SIDE_SIDE / SIDE_SYMMETRY
SIDE_TYPE = np.array([[SIDE_CENTER if s == 0 else (SIDE_SIDE if s < 0 else SIDE_SYMMETRY)
                       for s in d.symmetry] for d in DT_FORMATIONS], dtype=np.int64)


# --------------------------------------------------------------------------- kernels

@kernel
def find_triangle_contains(fid, px, py):
    """DelaunayTriangulation::findTriangleContains: row of the first triangle (ascending id) holding (px, py), -1 if none.

    A point on an edge (|cross product| <= 1e-10 and between the ends) counts as
    contained; the circumcircle's bounding box is a pre-filter, as in the source.
    """
    for t in range(N_TRI[fid]):
        r = TRI_RADIUS[fid, t]
        if abs(TRI_CENTER[fid, t, 0] - px) > r or abs(TRI_CENTER[fid, t, 1] - py) > r:
            continue
        i0 = TRI_VERTEX[fid, t, 0]
        i1 = TRI_VERTEX[fid, t, 1]
        i2 = TRI_VERTEX[fid, t, 2]
        r0x = VERTEX_POS[fid, i0, 0] - px
        r0y = VERTEX_POS[fid, i0, 1] - py
        r1x = VERTEX_POS[fid, i1, 0] - px
        r1y = VERTEX_POS[fid, i1, 1] - py
        r2x = VERTEX_POS[fid, i2, 0] - px
        r2y = VERTEX_POS[fid, i2, 1] - py
        o0 = r0x * r1y - r0y * r1x
        o1 = r1x * r2y - r1y * r2x
        o2 = r2x * r0y - r2y * r0x
        if abs(o0) <= DT_EPSILON:
            if r0x * r1x > DT_EPSILON or r0y * r1y > DT_EPSILON:
                continue
            return t
        if abs(o1) <= DT_EPSILON:
            if r1x * r2x > DT_EPSILON or r1y * r2y > DT_EPSILON:
                continue
            return t
        if abs(o2) <= DT_EPSILON:
            if r2x * r0x > DT_EPSILON or r2y * r0y > DT_EPSILON:
                continue
            return t
        if (o0 >= 0.0 and o1 >= 0.0 and o2 >= 0.0) or (o0 <= 0.0 and o1 <= 0.0 and o2 <= 0.0):
            return t
    return -1


@kernel
def find_nearest_vertex(fid, px, py):
    """DelaunayTriangulation::findNearestVertex: id of the vertex nearest (px, py) (first of equals), -1 if none."""
    best = -1
    min_d2 = NEAREST_INIT_DIST2
    for v in range(N_VERTEX[fid]):
        d2 = (VERTEX_POS[fid, v, 0] - px) ** 2 + (VERTEX_POS[fid, v, 1] - py) ** 2
        if d2 < min_d2:
            best = v
            min_d2 = d2
    return best


@kernel
def _dist(ax, ay, bx, by):
    """Vector2D::dist (sqrt of pow(dx, 2) + pow(dy, 2))."""
    return math.sqrt((ax - bx) * (ax - bx) + (ay - by) * (ay - by))


@kernel
def formation_interpolate(fid, unum, px, py, t):
    """FormationDT::interpolate: the position of ``unum`` for focus (px, py) in triangle row t (-1: none).

    Outside every triangle: the sample of the nearest vertex. Inside: the line from
    vertex 0 through the focus meets edge 1-2 at I; the result is linear along 1-2 at I,
    then linear from vertex 0 to I at the focus (the barycentric interpolation, with the
    source's arithmetic). No intersection (focus on vertex 0 within 1e-5 m^2): vertex 0's
    sample; otherwise the mean of the three (the source's fallback).
    """
    u = unum - 1
    if t < 0:
        v = find_nearest_vertex(fid, px, py)
        if v < 0:
            return np.nan, np.nan
        return SAMPLE_POS[fid, v, u, 0], SAMPLE_POS[fid, v, u, 1]
    i0 = TRI_VERTEX[fid, t, 0]
    i1 = TRI_VERTEX[fid, t, 1]
    i2 = TRI_VERTEX[fid, t, 2]
    r0x, r0y = SAMPLE_POS[fid, i0, u, 0], SAMPLE_POS[fid, i0, u, 1]
    r1x, r1y = SAMPLE_POS[fid, i1, u, 0], SAMPLE_POS[fid, i1, u, 1]
    r2x, r2y = SAMPLE_POS[fid, i2, u, 0], SAMPLE_POS[fid, i2, u, 1]
    v0x, v0y = VERTEX_POS[fid, i0, 0], VERTEX_POS[fid, i0, 1]
    v1x, v1y = VERTEX_POS[fid, i1, 0], VERTEX_POS[fid, i1, 1]
    v2x, v2y = VERTEX_POS[fid, i2, 0], VERTEX_POS[fid, i2, 1]
    # line_0 = Line2D(v0, focus); segment_12.intersection(line_0): Line2D(v1, v2) x line_0
    a0 = -(py - v0y)
    b0 = px - v0x
    c0 = -a0 * v0x - b0 * v0y
    a1 = -(v2y - v1y)
    b1 = v2x - v1x
    c1 = -a1 * v1x - b1 * v1y
    tmp = a1 * b0 - b1 * a0
    valid = abs(tmp) >= LINE_EPSILON
    ix = 0.0
    iy = 0.0
    if valid:
        ix = (b1 * c0 - b0 * c1) / tmp
        iy = (a0 * c1 - a1 * c0) / tmp
        # Segment2D::contains
        valid = ((ix - v1x) * (ix - v2x) <= SEGMENT_CALC_ERROR
                 and (iy - v1y) * (iy - v2y) <= SEGMENT_CALC_ERROR)
    if not valid:
        if (px - v0x) * (px - v0x) + (py - v0y) * (py - v0y) < VERTEX_HIT_DIST2:
            return r0x, r0y
        return (r0x + r1x + r2x) / 3.0, (r0y + r1y + r2y) / 3.0
    d1i = _dist(v1x, v1y, ix, iy)
    d2i = _dist(v2x, v2y, ix, iy)
    s = d1i / (d1i + d2i)
    r12x = r1x + (r2x - r1x) * s
    r12y = r1y + (r2y - r1y) * s
    d0b = _dist(v0x, v0y, px, py)
    dib = _dist(ix, iy, px, py)
    w = d0b / (d0b + dib)
    return r0x + (r12x - r0x) * w, r0y + (r12y - r0y) * w


@kernel
def formation_position(fid, unum, bx, by):
    """FormationDT::getPosition(unum, focus_point): home position (x, y) of ``unum`` (1..11) for the ball at (bx, by).

    ``fid`` is a FORMATION_* id. An invalid unum gives (nan, nan) (the source's
    Vector2D::INVALIDATED).
    """
    if unum < 1 or unum > 11:
        return np.nan, np.nan
    t = find_triangle_contains(fid, bx, by)
    return formation_interpolate(fid, unum, bx, by, t)


@kernel
def formation_is_side_type(fid, unum):
    """Formation::isSideType(unum): the player has a mirrored partner (symmetry number < 0)."""
    return SIDE_TYPE[fid, unum - 1] == SIDE_SIDE


@kernel
def formation_is_symmetry_type(fid, unum):
    """Formation::isSymmetryType(unum): the player mirrors another one (symmetry number > 0)."""
    return SIDE_TYPE[fid, unum - 1] == SIDE_SYMMETRY
