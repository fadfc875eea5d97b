#!/usr/bin/env python3
"""Point goals (issue 22): the target point of every command of bench/points.queries.jsonl, computed here
from the map's polygons, and how far `beliefnav eval`'s goal.point lands from it.

    python3 bench/points.py [--queries bench/points.queries.jsonl] [--bin target/release/beliefnav] [--show]
    python3 bench/points.py --targets      # print the computed targets only (no eval)
    python3 bench/points.py --self-test    # the geometry on made-up polygons; needs no binary and no map

The polygons come from the map as beliefnav loads it (`serve`'s /v1/map?frame=map, as bench/plan.py reads
them), in the metric map frame that goal.point is given in. Only the polygons are taken from beliefnav:
every target point is computed by the geometry below, never by asking the engine for it, so the score does
not inherit the engine's idea of a corner or an end.

What each kind of spec means (the rules the writer of the set had in mind, made exact):

- offset {landmark, dir, metres}: `metres` beyond the landmark's wall on side `dir` (cardinal, map frame,
  y north), on the landmark's interior point in the other axis; "2 m north of X" is 2 m past where a ray
  north from X's interior point leaves X (its northern extent for a room drawn square to the axes; short of
  it for one drawn askew).
- vague {landmark, dir}: a distance without a number ("a bit north of X", "slightly west of X"): as
  offset, 1 m beyond the wall (what a person standing there calls a bit).
- middle {area}: the area's interior point: its centroid if that lies inside, else the inside point
  farthest from the boundary.
- corner {area, corner}: the polygon's vertex farthest in that diagonal direction, moved 1 m in along both
  axes (1 m from each wall of a square corner; at most half the area's width or depth), snapped into the
  area if that leaves it.
- end {area, end}: on the area's long (principal) axis through its centroid, 1 m in from the end whose
  direction is nearest the named one; "far" is the end farther from the robot's start. In a corridor with
  arms (an H, an L, a corridor with a side branch: its area under half its long-axis box) a cardinal end is
  the arm that reaches farthest that way: the middle of the boundary within 1.5 m of the extent, 1 m back in.
- halfway {area}: the middle of the long axis (halfway between its two ends), on the axis.
- between {a, b}: the midpoint of the closest points of A and B; where the closest pairs form a band
  (walls facing each other across a corridor) the middle of that band.
- past {landmark, corridor, metres}: on the corridor's long axis, `metres` beyond the far edge of the
  landmark's projection onto it, far as seen from the robot's start (the line's "from" area, else the
  map's start) projected onto the same axis; clamped to the corridor's ends. In a corridor with arms (its
  area under half its long-axis box) the axis is the wall the landmark shares with the corridor (the
  corridor's boundary within 0.5 m of it), so "past X" runs along the arm X lines; the point is the middle
  of the corridor's cross-section there.

A line may also carry `"level"` (a map of several levels, e.g. `maps/tud-apb.osm` level `1`): it is passed
as `--level` both to the `serve` that gives the polygons and to every `eval`, so the ids are the ones that
level's load gives. Lines without it load the map as before.

`area`, `corridor`, `landmark`, `a` and `b` are an area id or a list of ids taken as one region (a corridor
drawn as several pieces of the same name). Every target is then made walkable: a point outside every area
moves to the nearest point inside one (the boundary counts as inside).

Scoring: a hit is goal.point within R of the target, R = 1.5 m (2 m for end, halfway and past). The script
prints hits per kind and overall, the status counts, and "ok but > R" (answered `ok` and wrong: confident
wrong); --show lists the misses with their distance.
"""

import argparse
import collections
import json
import math
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RADIUS = {"end": 2.0, "halfway": 2.0, "past": 2.0}
DEFAULT_RADIUS = 1.5
KINDS = ["offset", "middle", "corner", "end", "halfway", "between", "past", "vague"]
# "a bit north of X", "slightly west of X": what a person standing there calls a bit, about a metre
VAGUE_METRES = 1.0
DIRS = {
    "north": (0.0, 1.0), "south": (0.0, -1.0), "east": (1.0, 0.0), "west": (-1.0, 0.0),
    "north-east": (1.0, 1.0), "north-west": (-1.0, 1.0), "south-east": (1.0, -1.0), "south-west": (-1.0, -1.0),
}
INSET = 1.0  # metres in from a corner or an end
END_BAND = 1.5  # metres: how far short of a region's extent its end wall may reach (extreme_end)
STRAIGHT = 0.5  # area / long-axis box below which a corridor has arms (past_point takes the local axis)
EPS = 1e-6


class SpecError(Exception):
    pass


# ---- plane geometry on polygons given as lists of (x, y), open (first vertex not repeated)

def edges(poly):
    return zip(poly, poly[1:] + poly[:1])


def signed_area(poly):
    return 0.5 * sum(x0 * y1 - x1 * y0 for (x0, y0), (x1, y1) in edges(poly))


def moments(poly):
    """Area, first moments and second moments (about the origin) of one polygon, orientation-free."""
    a = sx = sy = sxx = syy = sxy = 0.0
    for (x0, y0), (x1, y1) in edges(poly):
        c = x0 * y1 - x1 * y0
        a += c / 2
        sx += (x0 + x1) * c / 6
        sy += (y0 + y1) * c / 6
        sxx += (x0 * x0 + x0 * x1 + x1 * x1) * c / 12
        syy += (y0 * y0 + y0 * y1 + y1 * y1) * c / 12
        sxy += (x0 * y1 + 2 * x0 * y0 + 2 * x1 * y1 + x1 * y0) * c / 24
    s = -1.0 if a < 0 else 1.0
    return tuple(s * v for v in (a, sx, sy, sxx, syy, sxy))


def region_moments(polys):
    """Moments of a region of non-overlapping polygons (they add)."""
    tot = [0.0] * 6
    for p in polys:
        for i, v in enumerate(moments(p)):
            tot[i] += v
    return tot


def centroid(polys):
    a, sx, sy, *_ = region_moments(polys)
    return (sx / a, sy / a)


def long_axis(polys):
    """Centroid, unit direction of the principal (long) axis, and the extent [tmin, tmax] of the
    region's vertices projected on it (t measured from the centroid)."""
    a, sx, sy, sxx, syy, sxy = region_moments(polys)
    cx, cy = sx / a, sy / a
    cxx, cyy, cxy = sxx / a - cx * cx, syy / a - cy * cy, sxy / a - cx * cy
    th = 0.5 * math.atan2(2 * cxy, cxx - cyy)
    u = (math.cos(th), math.sin(th))
    ts = [(x - cx) * u[0] + (y - cy) * u[1] for p in polys for x, y in p]
    return (cx, cy), u, min(ts), max(ts)


def closest_on_segment(p, a, b):
    ax, ay = a
    dx, dy = b[0] - ax, b[1] - ay
    ll = dx * dx + dy * dy
    t = 0.0 if ll == 0 else max(0.0, min(1.0, ((p[0] - ax) * dx + (p[1] - ay) * dy) / ll))
    return (ax + t * dx, ay + t * dy)


def dist(p, q):
    return math.hypot(p[0] - q[0], p[1] - q[1])


def closest_on_boundary(p, poly):
    best = None
    for a, b in edges(poly):
        q = closest_on_segment(p, a, b)
        d = dist(p, q)
        if best is None or d < best[0]:
            best = (d, q)
    return best


def inside(p, poly):
    """Point in polygon; the boundary counts as inside."""
    if closest_on_boundary(p, poly)[0] <= EPS:
        return True
    x, y = p
    c = False
    for (x0, y0), (x1, y1) in edges(poly):
        if (y0 > y) != (y1 > y) and x < x0 + (y - y0) * (x1 - x0) / (y1 - y0):
            c = not c
    return c


def in_region(p, polys):
    return any(inside(p, q) for q in polys)


def snap(p, polys):
    """p if it lies in the region, else the nearest point of the region (on its boundary)."""
    if in_region(p, polys):
        return p
    return min((closest_on_boundary(p, q) for q in polys), key=lambda dq: dq[0])[1]


def bbox(polys):
    xs = [x for p in polys for x, _ in p]
    ys = [y for p in polys for _, y in p]
    return min(xs), min(ys), max(xs), max(ys)


def interior_point(polys):
    """The centroid if it lies inside, else the inside point farthest from the boundary (a 0.1 m grid)."""
    c = centroid(polys)
    if in_region(c, polys):
        return c
    x0, y0, x1, y1 = bbox(polys)
    step = 0.1
    best = None
    ny, nx = int((y1 - y0) / step), int((x1 - x0) / step)
    for j in range(1, ny):
        for i in range(1, nx):
            p = (x0 + i * step, y0 + j * step)
            if in_region(p, polys):
                d = min(closest_on_boundary(p, q)[0] for q in polys)
                if best is None or d > best[0]:
                    best = (d, p)
    if best is None:
        raise SpecError("region has no interior")
    return best[1]


def offset_point(polys, direction, metres):
    if direction not in ("north", "south", "east", "west"):
        raise SpecError(f"offset direction must be cardinal, not {direction!r}")
    ix, iy = interior_point(polys)
    dx, dy = DIRS[direction]
    # Where a ray from the interior point leaves the landmark for the last time: its wall on that side at
    # that height, which in a building drawn askew lies short of the box around it.
    exits = []
    for (ax, ay), (bx, by) in (e for p in polys for e in edges(p)):
        ex, ey = bx - ax, by - ay
        den = dx * ey - dy * ex
        if abs(den) < EPS:
            continue
        t = ((ax - ix) * ey - (ay - iy) * ex) / den
        s = ((ax - ix) * dy - (ay - iy) * dx) / den
        if t >= 0 and -EPS <= s <= 1 + EPS:
            exits.append(t)
    t = max(exits, default=0.0) + metres
    return (ix + t * dx, iy + t * dy)


def corner_point(polys, corner):
    if corner not in DIRS or "-" not in corner:
        raise SpecError(f"corner must be diagonal (north-east, ...), not {corner!r}")
    dx, dy = DIRS[corner]
    vx, vy = max((v for p in polys for v in p), key=lambda v: v[0] * dx + v[1] * dy)
    # In a booth narrower than 2 m, 1 m in would cross the middle: go at most halfway in.
    x0, y0, x1, y1 = bbox(polys)
    ix, iy = min(INSET, (x1 - x0) / 2), min(INSET, (y1 - y0) / 2)
    return snap((vx - ix * dx, vy - iy * dy), polys)


def end_point(polys, end, start=None):
    (cx, cy), u, tmin, tmax = long_axis(polys)
    ends = {+1: (cx + (tmax - INSET) * u[0], cy + (tmax - INSET) * u[1]),
            -1: (cx + (tmin + INSET) * u[0], cy + (tmin + INSET) * u[1])}
    if end == "far":
        if start is None:
            raise SpecError("'far' end needs the robot's start (a 'from' area or the map's start)")
        side = max(ends, key=lambda s: dist(ends[s], start))
    elif end in DIRS:
        d = DIRS[end]
        side = 1 if u[0] * d[0] + u[1] * d[1] > 0 else -1
        if "-" not in end and straightness(polys) < STRAIGHT:
            # A region with arms (an H- or L-shaped corridor): its long axis is no one arm's, and an arm
            # reaching sideways drags the axis's end off the corridor's end; the end that way is the
            # arm that reaches farthest that way.
            return extreme_end(polys, d)
        if abs(u[0] * d[0] + u[1] * d[1]) < 0.5 * math.hypot(*d):
            raise SpecError(f"the long axis does not run {end!r}")
    else:
        raise SpecError(f"unknown end {end!r}")
    return snap(ends[side], polys)


def extreme_end(polys, d):
    """The end of a region farthest in cardinal direction d: across d, the middle of its boundary within
    END_BAND of its extent that way (the end wall, also when it is drawn a little slanted); along d, that
    wall where it crosses the middle, INSET back in."""
    n = math.hypot(*d)
    dx, dy = d[0] / n, d[1] / n
    along = lambda q: q[0] * dx + q[1] * dy
    across = lambda q: -q[0] * dy + q[1] * dx
    samples = [s for p in polys for s in boundary_samples(p)]
    top = max(along(q) for q in samples)
    wall = [q for q in samples if along(q) >= top - END_BAND]
    mid = sum(across(q) for q in wall) / len(wall)
    at = max(along(q) for q in wall if abs(across(q) - mid) <= 0.25) - INSET
    return snap((at * dx - mid * dy, at * dy + mid * dx), polys)


def straightness(polys):
    """Area over the area of the region's box along its long axis: near 1 for a straight corridor, small for
    one with arms (an H, an L)."""
    (cx, cy), u, tmin, tmax = long_axis(polys)
    ss = [-(x - cx) * u[1] + (y - cy) * u[0] for p in polys for x, y in p]
    box = (tmax - tmin) * (max(ss) - min(ss))
    return region_moments(polys)[0] / box if box > 0 else 1.0


def cross_section(base, u, polys, cap=30.0):
    """The middle of the region's cross-section through `base` (a point on or near one wall) square to u,
    at most `cap` wide, and its width (None where the region is not there)."""
    for sign in (1, -1):
        nx, ny = -u[1] * sign, u[0] * sign
        if in_region((base[0] + 0.3 * nx, base[1] + 0.3 * ny), polys):
            w = 0.3
            while w < cap and in_region((base[0] + (w + 0.1) * nx, base[1] + (w + 0.1) * ny), polys):
                w += 0.1
            return (base[0] + w / 2 * nx, base[1] + w / 2 * ny), w
    return snap(base, polys), None


def past_along_arm(landmark, corridor, metres, start):
    """"past X" in a corridor with arms: along the wall X shares with the corridor (the corridor's boundary
    within 0.5 m of X), on the middle of the corridor's cross-section there."""
    lm = [q for p in landmark for q in boundary_samples(p, 0.1)]
    wall = [q for p in corridor for q in boundary_samples(p, 0.1) if min(dist(q, r) for r in lm) <= 0.5]
    if len(wall) < 3:
        raise SpecError("the landmark does not line the corridor")
    n = len(wall)
    cx, cy = sum(x for x, _ in wall) / n, sum(y for _, y in wall) / n
    cxx = sum((x - cx) ** 2 for x, _ in wall) / n
    cyy = sum((y - cy) ** 2 for _, y in wall) / n
    cxy = sum((x - cx) * (y - cy) for x, y in wall) / n
    th = 0.5 * math.atan2(2 * cxy, cxx - cyy)
    u = (math.cos(th), math.sin(th))
    t, l0, l1 = far_side(landmark, start, (cx, cy), u, metres)
    # As wide as the arm is beside X: where the point falls in a crossing, keep to the arm's middle line.
    mid = (l0 + l1) / 2
    _, width = cross_section((cx + mid * u[0], cy + mid * u[1]), u, corridor)
    return cross_section((cx + t * u[0], cy + t * u[1]), u, corridor, width or 30.0)[0]


def halfway_point(polys):
    (cx, cy), u, tmin, tmax = long_axis(polys)
    t = (tmin + tmax) / 2
    return snap((cx + t * u[0], cy + t * u[1]), polys)


def boundary_samples(poly, step=0.05):
    for a, b in edges(poly):
        n = max(1, int(math.ceil(dist(a, b) / step)))
        for i in range(n):
            yield (a[0] + (b[0] - a[0]) * i / n, a[1] + (b[1] - a[1]) * i / n)


def between_point(pa, pb):
    """Middle of the closest pairs between regions A and B (sampled along both boundaries)."""
    pairs = []
    for src, dst in ((pa, pb), (pb, pa)):
        for poly in src:
            for s in boundary_samples(poly):
                d, q = min((closest_on_boundary(s, t) for t in dst), key=lambda dq: dq[0])
                pairs.append((d, s, q))
    dmin = min(d for d, _, _ in pairs)
    mids = [((s[0] + q[0]) / 2, (s[1] + q[1]) / 2) for d, s, q in pairs if d <= dmin + 1e-3]
    return (sum(m[0] for m in mids) / len(mids), sum(m[1] for m in mids) / len(mids))


def far_side(landmark, start, c, u, metres):
    """`metres` beyond the landmark's extent along `u` (through `c`), on its far side from `start`:
    the position on the axis, and the landmark's extent [l0, l1]."""
    cx, cy = c
    proj = [(x - cx) * u[0] + (y - cy) * u[1] for p in landmark for x, y in p]
    l0, l1 = min(proj), max(proj)
    ts = (start[0] - cx) * u[0] + (start[1] - cy) * u[1]
    if abs(ts - (l0 + l1) / 2) < EPS:
        raise SpecError("the start is level with the landmark: no far side")
    return (l1 + metres if ts < (l0 + l1) / 2 else l0 - metres), l0, l1


def past_point(landmark, corridor, metres, start):
    (cx, cy), u, tmin, tmax = long_axis(corridor)
    if straightness(corridor) < STRAIGHT:
        # A corridor with arms: "past X" runs along the arm X lines, not along the whole region's axis.
        return past_along_arm(landmark, corridor, metres, start)
    t, l0, l1 = far_side(landmark, start, (cx, cy), u, metres)
    t = max(tmin, min(tmax, t))
    return snap((cx + t * u[0], cy + t * u[1]), corridor)


# ---- the map and the specs

class Geometry:
    def __init__(self, fc):
        self.polys = {}
        for f in fc["features"]:
            g = f["geometry"]
            rings = [g["coordinates"][0]] if g["type"] == "Polygon" else [p[0] for p in g["coordinates"]]
            self.polys[f["properties"]["id"]] = [
                [tuple(v) for v in (r[:-1] if r[0] == r[-1] else r)] for r in rings]
        self.start = fc.get("start")
        self.everything = [p for ps in self.polys.values() for p in ps]

    def region(self, ids):
        ids = [ids] if isinstance(ids, str) else ids
        out = []
        for i in ids:
            if i not in self.polys:
                raise SpecError(f"no area {i!r} on the map")
            out += self.polys[i]
        return out

    def start_point(self, from_id):
        sid = from_id or self.start
        return None if sid is None else interior_point(self.region(sid))

    def containing(self, p):
        return [i for i, ps in self.polys.items() if in_region(p, ps)]

    def target(self, kind, spec, from_id=None):
        if kind == "offset":
            p = offset_point(self.region(spec["landmark"]), spec["dir"], float(spec["metres"]))
        elif kind == "vague":
            p = offset_point(self.region(spec["landmark"]), spec["dir"], VAGUE_METRES)
        elif kind == "middle":
            p = interior_point(self.region(spec["area"]))
        elif kind == "corner":
            p = corner_point(self.region(spec["area"]), spec["corner"])
        elif kind == "end":
            p = end_point(self.region(spec["area"]), spec["end"], self.start_point(from_id))
        elif kind == "halfway":
            p = halfway_point(self.region(spec["area"]))
        elif kind == "between":
            p = between_point(self.region(spec["a"]), self.region(spec["b"]))
        elif kind == "past":
            start = self.start_point(from_id)
            if start is None:
                raise SpecError("'past' needs the robot's start (a 'from' area or the map's start)")
            p = past_point(self.region(spec["landmark"]), self.region(spec["corridor"]),
                           float(spec["metres"]), start)
        else:
            raise SpecError(f"unknown kind {kind!r}")
        return snap(p, self.everything)


def load_geometry(binary, rules, map_path, level=None):
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    from plan import fetch_map  # the same /v1/map?frame=map read as the plan pictures

    return Geometry(fetch_map(binary, rules, map_path, level))


def eval_command(binary, rules, q):
    """The `beliefnav eval` call for one line: its map, its level if it names one, its start if it has one."""
    cmd = [binary, "eval", rules, q["text"], "--map", q["map"], "--format", "json"]
    if q.get("level") is not None:
        cmd += ["--level", q["level"]]
    if q.get("from"):
        cmd += ["--from", q["from"]]
    return cmd


def run_eval(binary, rules, q):
    cmd = eval_command(binary, rules, q)
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    try:
        return json.loads(r.stdout)
    except json.JSONDecodeError:
        return {"status": f"error(rc={r.returncode})", "stderr": r.stderr[-400:]}


# ---- self-test: the geometry on made-up polygons, with answers worked out by hand

def self_test():
    sq = lambda x0, y0, x1, y1: [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
    near = lambda p, q, tol=0.02: dist(p, q) <= tol
    fails = []

    def check(name, got, want, tol=0.02):
        if not near(got, want, tol):
            fails.append(f"{name}: got {got}, want {want}")

    room = [sq(0, 0, 10, 4)]
    check("centroid", centroid(room), (5, 2))
    c, u, tmin, tmax = long_axis(room)
    if not (abs(abs(u[0]) - 1) < 1e-9 and abs(tmin + 5) < 1e-9 and abs(tmax - 5) < 1e-9):
        fails.append(f"long axis of a 10x4 room: {u} {tmin} {tmax}")
    tall = [[(0, 0), (0, 10), (2, 10), (2, 0)]]  # clockwise on purpose
    _, u, _, _ = long_axis(tall)
    if abs(abs(u[1]) - 1) > 1e-9:
        fails.append(f"long axis of a clockwise 2x10 room: {u}")
    # A U: the centroid falls in the gap, so the interior point must move into an arm.
    u_shape = [[(0, 0), (6, 0), (6, 6), (4, 6), (4, 1), (2, 1), (2, 6), (0, 6)]]
    ip = interior_point(u_shape)
    if not in_region(ip, u_shape) or in_region(centroid(u_shape), u_shape):
        fails.append(f"interior point of a U: {ip}, centroid {centroid(u_shape)}")
    check("offset north", offset_point(room, "north", 2), (5, 6))
    check("offset west", offset_point(room, "west", 1.5), (-1.5, 2))
    # A room drawn askew (a diamond about (5, 5)): east of it is measured from its wall at the centre's
    # height (x = 10), not from its box.
    check("offset of a room drawn askew", offset_point([[(5, 0), (10, 5), (5, 10), (0, 5)]], "east", 2), (12, 5))
    tilted = [[(0, 0), (10, 2), (9, 7), (-1, 5)]]  # a 10 x 5 room turned by about 11 degrees
    ix, iy = interior_point(tilted)
    got = offset_point(tilted, "east", 2)
    if not (abs(got[1] - iy) < 1e-9 and got[0] < 10 + 2 - 0.1):
        fails.append(f"east of a tilted room measured from its box: {got}")
    check("corner sw", corner_point(room, "south-west"), (1, 1))
    check("corner ne", corner_point(room, "north-east"), (9, 3))
    check("corner of a 0.8 m booth", corner_point([sq(0, 0, 0.8, 0.8)], "north-west"), (0.4, 0.4))
    corridor = [sq(0, 0, 20, 2), sq(20, 0, 40, 2)]  # one corridor drawn as two pieces
    check("end west", end_point(corridor, "west"), (1, 1))
    check("end east", end_point(corridor, "east"), (39, 1))
    check("far end", end_point(corridor, "far", start=(3, 5)), (39, 1))
    check("halfway", halfway_point(corridor), (20, 1))
    try:
        end_point(corridor, "north")
        fails.append("north end of an east-west corridor accepted")
    except SpecError:
        pass
    # Rooms facing each other across a 2 m corridor, overlapping in x over [4, 6].
    check("between facing", between_point([sq(0, 2, 6, 6)], [sq(4, -4, 10, 0)]), (5, 1))
    check("between corners", between_point([sq(0, 0, 2, 2)], [sq(4, 4, 6, 6)]), (3, 3))
    check("between along", between_point([sq(0, 0, 1, 2)], [sq(39, 0, 40, 2)]), (20, 1))
    lm = [sq(10, 2, 14, 6)]  # a room on the corridor's north side
    check("past eastwards", past_point(lm, corridor, 3, start=(2, 1)), (17, 1))
    check("past westwards", past_point(lm, corridor, 3, start=(30, 1)), (7, 1))
    check("past clamps to the corridor", past_point(lm, corridor, 50, start=(2, 1)), (40, 1))
    check("snap", snap((5, 9), room), (5, 4))
    if not inside((10, 2), room[0]) or inside((10.1, 2), room[0]):
        fails.append("boundary and outside")
    # The end of an L-shaped region can leave it: it is snapped back in.
    ell = [[(0, 0), (30, 0), (30, 2), (2, 2), (2, 12), (0, 12)]]
    for e in ("west", "east"):
        p = end_point(ell, e)
        if not in_region(p, ell):
            fails.append(f"{e} end of an L outside it: {p}")
    g = Geometry({"start": "s", "features": [
        {"properties": {"id": "s"}, "geometry": {"type": "Polygon", "coordinates": [[*sq(0, 0, 4, 4), (0, 0)]]}},
        {"properties": {"id": "c"}, "geometry": {"type": "Polygon", "coordinates": [[*sq(4, 0, 30, 2), (4, 0)]]}},
        {"properties": {"id": "r"}, "geometry": {"type": "Polygon", "coordinates": [[*sq(10, 2, 14, 6)]]}},
    ]})
    check("offset outside every area is made walkable", g.target("offset", {"landmark": "r", "dir": "north",
                                                                           "metres": 2}), (12, 6))
    check("past from the map's start", g.target("past", {"landmark": "r", "corridor": "c", "metres": 2}), (16, 1))
    try:
        g.target("middle", {"area": "nope"})
        fails.append("unknown id accepted")
    except SpecError:
        pass
    # An H of corridors (two north-south arms, a crossbar): its long axis runs east-west, so its north end is
    # the top of the arm reaching farthest north, and "past" a room on an arm runs along that arm.
    h = [[(0, 0), (2, 0), (2, 9), (20, 9), (20, -6), (22, -6), (22, 14), (20, 14), (20, 11), (2, 11), (2, 20),
          (0, 20)]]
    if straightness(h) >= STRAIGHT:
        fails.append(f"an H counted straight: {straightness(h)}")
    if straightness(corridor) < STRAIGHT:
        fails.append(f"a straight corridor counted as having arms: {straightness(corridor)}")
    check("north end of an H", end_point(h, "north"), (1, 19), 0.1)
    check("south end of an H", end_point(h, "south"), (21, -5), 0.1)
    # A north-south corridor with a long branch east near its top: the north end is the corridor's top, not
    # where the long axis (pulled east by the branch) ends.
    branch = [[(0, 0), (2, 0), (2, 14), (12, 14), (12, 16), (2, 16), (2, 20), (0, 20)]]
    check("north end of a corridor with a branch", end_point(branch, "north"), (1, 19), 0.6)
    arm_room = [sq(-4, 12, 0, 15)]  # on the west arm, west of it
    check("past along an arm, southwards", past_point(arm_room, h, 2, start=(1, 19.5)), (1, 10), 0.3)
    check("past along an arm, northwards", past_point(arm_room, h, 2, start=(1, 0.5)), (1, 17), 0.3)
    # The eval call: a line's level and start reach the binary; a line without them adds neither flag.
    base = {"text": "t", "map": "m"}
    if eval_command("b", "r", base) != ["b", "eval", "r", "t", "--map", "m", "--format", "json"]:
        fails.append(f"eval of a plain line: {eval_command('b', 'r', base)}")
    full = eval_command("b", "r", {**base, "level": "Main:1", "from": "s"})
    if full[-4:] != ["--level", "Main:1", "--from", "s"]:
        fails.append(f"eval with level and start: {full}")
    for f in fails:
        print("FAIL", f, file=sys.stderr)
    print(f"points.py self-test: {'ok' if not fails else f'{len(fails)} failed'}")
    return 0 if not fails else 1


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--queries", default=os.path.join(ROOT, "bench/points.queries.jsonl"))
    ap.add_argument("--rules", default=os.path.join(ROOT, "rules/default.ron"))
    ap.add_argument("--bin", default=os.path.join(ROOT, "target/release/beliefnav"))
    ap.add_argument("--show", action="store_true", help="print every miss with its distance")
    ap.add_argument("--targets", action="store_true", help="print the computed targets and stop")
    ap.add_argument("--self-test", action="store_true", help="check the geometry on made-up polygons")
    ap.add_argument("--json", help="also write one line per command (target, point, distance) to this file")
    a = ap.parse_args()
    if a.self_test:
        return self_test()
    os.chdir(ROOT)  # the set's map paths are relative to the checkout
    queries = [json.loads(line) for line in open(a.queries, encoding="utf-8") if line.strip()]
    geo = {}
    rows = []
    for q in queries:
        key = (q["map"], q.get("level"))  # one load per map and level
        if key not in geo:
            geo[key] = load_geometry(a.bin, a.rules, q["map"], q.get("level"))
        g = geo[key]
        try:
            t = g.target(q["kind"], q["spec"], q.get("from"))
        except (SpecError, KeyError) as e:
            sys.exit(f"{q['qid']}: bad spec {q['spec']}: {e}")
        rows.append((q, t, g.containing(t)))
    if a.targets:
        for q, t, ids in rows:
            print(f"{q['qid']} {q['kind']:8} ({t[0]:7.2f}, {t[1]:7.2f}) in {','.join(ids):14} {q['text']}")
        return 0
    per = collections.defaultdict(lambda: [0, 0, 0])  # n, hits, ok but > R
    status = collections.Counter()
    per_status = collections.defaultdict(collections.Counter)
    misses = []
    out = open(a.json, "w", encoding="utf-8") if a.json else None
    for q, t, ids in rows:
        o = run_eval(a.bin, a.rules, q)
        st = o.get("status", "?")
        pt = (o.get("goal") or {}).get("point")
        d = dist(pt, t) if pt else None
        r = RADIUS.get(q["kind"], DEFAULT_RADIUS)
        hit = d is not None and d <= r
        k = per[q["kind"]]
        k[0] += 1
        k[1] += hit
        k[2] += st == "ok" and not hit
        status[st] += 1
        per_status[q["kind"]][st] += 1
        if not hit:
            misses.append((q, st, d, pt, t, (o.get("goal") or {}).get("id")))
        if out:
            out.write(json.dumps({"qid": q["qid"], "kind": q["kind"], "status": st, "target": t, "target_in": ids,
                                  "point": pt, "goal": (o.get("goal") or {}).get("id"), "distance": d,
                                  "hit": hit}) + "\n")
    if a.show:
        for q, st, d, pt, t, gid in misses:
            ds = "no point" if d is None else f"{d:6.2f} m"
            got = "" if pt is None else f" got ({pt[0]:.1f}, {pt[1]:.1f}) in {gid}"
            print(f"MISS {q['qid']} {q['kind']:8} [{st}] {ds}  {q['text']!r}: want ({t[0]:.1f}, {t[1]:.1f}){got}",
                  file=sys.stderr)
    print(f"| kind | n | R (m) | hits | ok but > R | statuses |")
    print(f"|---|---|---|---|---|---|")
    tot = [0, 0, 0]
    for kind in KINDS + sorted(set(per) - set(KINDS)):
        if kind not in per:
            continue
        n, h, cw = per[kind]
        tot = [tot[0] + n, tot[1] + h, tot[2] + cw]
        sts = ", ".join(f"{s} {c}" for s, c in sorted(per_status[kind].items()))
        print(f"| {kind} | {n} | {RADIUS.get(kind, DEFAULT_RADIUS)} | {h} ({100 * h / n:.0f} %) | {cw} | {sts} |")
    n, h, cw = tot
    sts = ", ".join(f"{s} {c}" for s, c in sorted(status.items()))
    print(f"| **all** | {n} | | {h} ({100 * h / n:.0f} %) | {cw} ({100 * cw / n:.0f} %) | {sts} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
