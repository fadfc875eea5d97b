#!/usr/bin/env python3
"""Generate maps/wharf.geojson: floor 2 of "Wharf House", an L-shaped office
floor of a design / engineering firm, used as an unseen test floor for the
indoor navigation tool.

The floor
---------
The building is an L.  A long east-west bar (80 m x 18 m) forms the top of
the L; a 18 m x 40 m wing runs south from the east end of the bar.  Local
metres: x east, y north; the origin (0, 0), placed at lon 13.40 / lat 52.52,
is the point due south of the bar's west facade on the line of the wing's
south facade (bar: x 0-80, y 40-58; wing: x 62-80, y 0-40).

Bar, read from north to south:
  * north facade rooms (y 53-58): the fire stair ST1 at the far west end,
    then offices 201-204, meeting room Spree, a team room, offices, meeting
    room Havel, Project Room A and B, offices (214 is the large corner
    office) and meeting room Oder, office 216 on the east end;
  * North Corridor C1 (y 51-53), running the whole length, with emergency
    exits EX1 (west end) and EX3 (east end);
  * a row of inner rooms (y 47-51) between the two corridors: the West
    Entrance Hall LB2 with the side entrance E2 on the west facade, focus
    rooms, first-aid room, quiet room, print room with its stationery store,
    the coffee point (open to both corridors), stair ST2, the toilet block
    (women's, men's, accessible, shower, cleaner's cupboard), the Lift Lobby
    LB1 with lifts L1 and L2, post room, server room, stair ST3 at the
    junction with the wing, comms cupboard and a store, and two small
    meeting rooms (Mosel, Weser) on the east facade.  Three cross-passages
    X1, X2, X3 (plus the lift lobby and the coffee point) join the two
    corridors;
  * South Corridor C2 (y 45-47) with emergency exits EX2 (west) and EX4
    (east);
  * south facade rooms (y 40-45): a team room, offices, meeting room Neisse,
    the Library, an open-plan studio, Project Room C, offices.

Wing, read from north to south:
  * Wing Corridor C3 (x 62-65) leaves the South Corridor and runs south along
    the wing's glazed west facade; rooms are only on its east side (x 65-80):
    three offices at the junction (opening onto the South Corridor), the
    goods lift GL1, the Prototyping Lab (workshop) with its materials store,
    model-making room and 3D print room behind it, the canteen with its
    kitchen behind, and the two large meeting rooms Rhein and Elbe;
  * the corridor ends in the glazed Atrium (280, y 0-10) across the whole
    south end of the wing, holding the main entrance E1 on the south facade,
    the reception 281 and the cloakroom.

How numbers run
---------------
Floor 2, so rooms are 2xx, one range per zone, west to east in the bar and
north to south in the wing: 201-216 north facade, 221-229 inner row,
241-252 south facade, 261-270 wing, 280-281 atrium.  Circulation, cores and
small service rooms carry a code, not a number: C1-C3 corridors, X1-X3
cross-passages, LB1/LB2 lobbies, ST1-ST3 stairs, L1/L2 lifts, GL1 goods
lift, WC1-WC3 toilets, SH1 shower, CLN cleaner's cupboard, CC1 comms
cupboard, S1-S3 stores, CLK cloakroom, CP coffee point, E1/E2 entrances,
EX1-EX4 emergency exits.

What the script checks (before writing; any failure aborts loudly)
-----------------------------------------------------------------
  * ids unique and short, categories from the allowed list, 70-90 areas;
  * every ring closed, counter-clockwise, axis-aligned and rectilinear
    (edges alternate horizontal / vertical, no zero-length or collinear
    edges), not self-intersecting;
  * the areas tile the L-shaped footprint exactly: no overlaps, no gaps,
    nothing outside (checked on a grid of all breakpoints);
  * every door names an existing other area, is given only once, and joins
    two areas sharing at least 0.8 m of wall;
  * every area is reachable from the main entrance E1 through doors.

Usage: gen-wharf.py            write maps/wharf.geojson
       gen-wharf.py --check    exit 1 if the committed file differs
Python 3 standard library only; output is deterministic.
"""

import json
import math
import os
import sys
from collections import deque

LON0, LAT0 = 13.40, 52.52
M_PER_DEG_LAT = 111320.0
M_PER_DEG_LON = 111320.0 * math.cos(math.radians(LAT0))
MIN_DOOR_WALL = 0.8

CATEGORIES = {"room", "corridor", "stairs", "elevator", "exit", "restroom",
              "lobby", "open area"}

# The L-shaped footprint (metres, counter-clockwise).
FOOTPRINT = [(0, 40), (62, 40), (62, 0), (80, 0), (80, 58), (0, 58), (0, 40)]

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir,
                   "maps", "wharf.geojson")


def rect(x0, y0, x1, y1):
    return [(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0)]


AREAS = []  # (id, category, subcategory, name or None, ring)


def area(aid, cat, sub, ring, name=None):
    if isinstance(ring, tuple):
        ring = rect(*ring)
    AREAS.append((aid, cat, sub, name, ring))


# ---------------------------------------------------------------- bar, north
area("ST1", "stairs", "fire stair", (0, 53, 6, 58))
area("201", "room", "office", (6, 53, 9.5, 58))
area("202", "room", "office", (9.5, 53, 13, 58))
area("203", "room", "office", (13, 53, 16.5, 58))
area("204", "room", "office", (16.5, 53, 20, 58))
area("205", "room", "meeting room", (20, 53, 26, 58), "Spree")
area("206", "room", "team room", (26, 53, 34, 58))
area("207", "room", "office", (34, 53, 37.5, 58))
area("208", "room", "office", (37.5, 53, 41, 58))
area("209", "room", "meeting room", (41, 53, 49, 58), "Havel")
area("210", "room", "project room", (49, 53, 54, 58), "Project Room A")
area("211", "room", "project room", (54, 53, 59, 58), "Project Room B")
area("212", "room", "office", (59, 53, 62.5, 58))
area("213", "room", "office", (62.5, 53, 66, 58))
area("214", "room", "office", (66, 53, 71, 58))
area("215", "room", "meeting room", (71, 53, 76, 58), "Oder")
area("216", "room", "office", (76, 53, 80, 58))

# ---------------------------------------------------------- bar, corridors
area("EX1", "exit", "emergency exit", (0, 51, 1.5, 53))
area("C1", "corridor", "corridor", (1.5, 51, 78.5, 53), "North Corridor")
area("EX3", "exit", "emergency exit", (78.5, 51, 80, 53))
area("EX2", "exit", "emergency exit", (0, 45, 1.5, 47))
area("C2", "corridor", "corridor", (1.5, 45, 78.5, 47), "South Corridor")
area("EX4", "exit", "emergency exit", (78.5, 45, 80, 47))

# ---------------------------------------------------------- bar, inner row
area("E2", "exit", "side entrance", (0, 47, 1.5, 51), "West Entrance")
area("LB2", "lobby", "entrance hall", (1.5, 47, 6, 51), "West Entrance Hall")
area("221", "room", "focus room", (6, 47, 9, 51))
area("222", "room", "focus room", (9, 47, 12, 51))
area("223", "room", "first-aid room", (12, 47, 15, 51))
area("224", "room", "quiet room", (15, 47, 18, 51))
area("X1", "corridor", "cross passage", (18, 47, 20, 51))
area("225", "room", "print room", (20, 48.5, 24, 51))
area("S1", "room", "storage", (20, 47, 24, 48.5))
area("CP", "open area", "coffee point", (24, 47, 30, 51))
area("ST2", "stairs", "stair", (30, 47, 35, 51))
area("X2", "corridor", "cross passage", (35, 47, 37, 51))
area("WC1", "restroom", "women's toilet", (37, 47, 40, 51))
area("WC2", "restroom", "men's toilet", (40, 47, 43, 51))
area("WC3", "restroom", "accessible toilet", (43, 47, 45.5, 51))
area("SH1", "restroom", "shower room", (45.5, 49, 47.5, 51))
area("CLN", "room", "cleaner's cupboard", (45.5, 47, 47.5, 49))
area("L1", "elevator", "lift", (47.5, 49, 50, 51))
area("L2", "elevator", "lift", (47.5, 47, 50, 49))
area("LB1", "lobby", "lift lobby", (50, 47, 56, 51), "Lift Lobby")
area("226", "room", "post room", (56, 47, 59, 51))
area("227", "room", "server room", (59, 47, 62, 51))
area("ST3", "stairs", "stair", (62, 47, 67, 51))
area("CC1", "room", "comms cupboard", (67, 49, 69, 51))
area("S2", "room", "storage", (67, 47, 69, 49))
area("X3", "corridor", "cross passage", (69, 47, 71, 51))
area("228", "room", "meeting room", (71, 47, 75.5, 51), "Mosel")
area("229", "room", "meeting room", (75.5, 47, 80, 51), "Weser")

# ---------------------------------------------------------- bar, south
area("241", "room", "team room", (0, 40, 8, 45))
area("242", "room", "office", (8, 40, 11.5, 45))
area("243", "room", "office", (11.5, 40, 15, 45))
area("244", "room", "meeting room", (15, 40, 21, 45), "Neisse")
area("245", "room", "library", (21, 40, 29, 45), "Library")
area("246", "room", "office", (29, 40, 33, 45))
area("247", "room", "office", (33, 40, 37, 45))
area("248", "open area", "open-plan studio", (37, 40, 45, 45))
area("249", "room", "office", (45, 40, 49, 45))
area("250", "room", "office", (49, 40, 53, 45))
area("251", "room", "project room", (53, 40, 58, 45), "Project Room C")
area("252", "room", "office", (58, 40, 62, 45))

# ---------------------------------------------------------------- wing
area("C3", "corridor", "corridor", (62, 10, 65, 45), "Wing Corridor")
area("261", "room", "office", (65, 40, 70, 45))
area("262", "room", "office", (70, 40, 75, 45))
area("263", "room", "office", (75, 40, 80, 45))
area("GL1", "elevator", "goods lift", (65, 37, 68, 40))
area("S3", "room", "storage", (65, 34, 68, 37))
area("265", "room", "model-making room", (68, 34, 76, 40))
area("266", "room", "3d print room", (76, 34, 80, 40))
area("264", "room", "workshop", (65, 26, 80, 34), "Prototyping Lab")
area("267", "room", "canteen", (65, 16, 76, 26), "Canteen")
area("268", "room", "kitchen", (76, 16, 80, 26))
area("269", "room", "meeting room", (65, 10, 73, 16), "Rhein")
area("270", "room", "meeting room", (73, 10, 80, 16), "Elbe")

# -------------------------------------------------------------- atrium
area("280", "lobby", "atrium",
     [(62, 4), (65, 4), (65, 0), (69, 0), (69, 2.5), (73, 2.5), (73, 0),
      (80, 0), (80, 4), (75, 4), (75, 10), (62, 10), (62, 4)], "Atrium")
area("E1", "exit", "main entrance", (69, 0, 73, 2.5), "Main Entrance")
area("281", "room", "reception", (75, 4, 80, 10), "Reception")
area("CLK", "room", "cloakroom", (62, 0, 65, 4))

# Doors, each once; listed on the first area of the pair.
DOORS = [
    ("ST1", "C1"), ("EX1", "C1"), ("EX3", "C1"), ("EX2", "C2"), ("EX4", "C2"),
    ("E2", "LB2"), ("LB2", "C1"), ("LB2", "C2"),
] + [(str(n), "C1") for n in range(201, 217)] + [
    ("221", "C2"), ("222", "C1"), ("223", "C2"), ("224", "C1"),
    ("X1", "C1"), ("X1", "C2"), ("225", "C1"), ("S1", "C2"),
    ("CP", "C1"), ("CP", "C2"), ("ST2", "C1"), ("X2", "C1"), ("X2", "C2"),
    ("WC1", "C2"), ("WC2", "C2"), ("WC3", "C2"), ("SH1", "C1"),
    ("CLN", "C2"), ("L1", "LB1"), ("L2", "LB1"), ("LB1", "C1"),
    ("LB1", "C2"), ("226", "C1"), ("227", "C2"), ("ST3", "C2"),
    ("CC1", "C1"), ("S2", "C2"), ("X3", "C1"), ("X3", "C2"),
    ("228", "C1"), ("229", "C1"),
] + [(str(n), "C2") for n in range(241, 253)] + [
    ("C3", "C2"), ("261", "C2"), ("262", "C2"), ("263", "C2"),
    ("GL1", "C3"), ("264", "C3"), ("S3", "264"), ("265", "264"),
    ("266", "264"), ("267", "C3"), ("268", "267"), ("269", "C3"),
    ("270", "280"), ("C3", "280"), ("281", "280"), ("CLK", "280"),
    ("E1", "280"),
]

MAIN_ENTRANCE = "E1"


# ------------------------------------------------------------------ checks
class MapError(Exception):
    pass


def fail(msg):
    raise MapError(msg)


def signed_area(ring):
    return sum(ring[i][0] * ring[i + 1][1] - ring[i + 1][0] * ring[i][1]
               for i in range(len(ring) - 1)) / 2.0


def edges(ring):
    return [(ring[i], ring[i + 1]) for i in range(len(ring) - 1)]


def check_ring(aid, ring):
    if len(ring) < 5:
        fail("%s: ring has fewer than 4 corners" % aid)
    if ring[0] != ring[-1]:
        fail("%s: ring not closed" % aid)
    es = edges(ring)
    prev = None
    for (a, b) in es:
        if a == b:
            fail("%s: zero-length edge at %s" % (aid, a))
        if a[0] == b[0]:
            kind = "v"
        elif a[1] == b[1]:
            kind = "h"
        else:
            fail("%s: edge %s-%s not axis-aligned" % (aid, a, b))
        if kind == prev:
            fail("%s: collinear consecutive edges at %s" % (aid, a))
        prev = kind
    first = "v" if es[0][0][0] == es[0][1][0] else "h"
    if first == prev:
        fail("%s: collinear edges at ring start" % aid)
    if signed_area(ring) <= 0:
        fail("%s: outer ring is not counter-clockwise" % aid)
    n = len(es)
    for i in range(n):
        for j in range(i + 1, n):
            if j == i + 1 or (i == 0 and j == n - 1):
                continue
            if segments_touch(es[i], es[j]):
                fail("%s: ring self-intersects (edges %d and %d)" % (aid, i, j))


def segments_touch(s, t):
    (ax0, ay0), (ax1, ay1) = s
    (bx0, by0), (bx1, by1) = t
    return (max(min(ax0, ax1), min(bx0, bx1)) <= min(max(ax0, ax1), max(bx0, bx1))
            and max(min(ay0, ay1), min(by0, by1))
            <= min(max(ay0, ay1), max(by0, by1)))


def inside(pt, ring):
    x, y = pt
    c = False
    for (x0, y0), (x1, y1) in edges(ring):
        if (y0 > y) != (y1 > y):
            xi = x0 + (y - y0) * (x1 - x0) / (y1 - y0)
            if xi > x:
                c = not c
    return c


def bbox(ring):
    xs = [p[0] for p in ring]
    ys = [p[1] for p in ring]
    return min(xs), min(ys), max(xs), max(ys)


def check_tiling():
    xs = sorted({p[0] for _, _, _, _, r in AREAS for p in r}
                | {p[0] for p in FOOTPRINT})
    ys = sorted({p[1] for _, _, _, _, r in AREAS for p in r}
                | {p[1] for p in FOOTPRINT})
    boxes = [(a[0], a[4], bbox(a[4])) for a in AREAS]
    cell_area = {a[0]: 0.0 for a in AREAS}
    for i in range(len(xs) - 1):
        cx = (xs[i] + xs[i + 1]) / 2.0
        for j in range(len(ys) - 1):
            cy = (ys[j] + ys[j + 1]) / 2.0
            owners = [aid for aid, ring, (x0, y0, x1, y1) in boxes
                      if x0 < cx < x1 and y0 < cy < y1 and inside((cx, cy), ring)]
            in_fp = inside((cx, cy), FOOTPRINT)
            if len(owners) > 1:
                fail("areas overlap at (%.2f, %.2f): %s" % (cx, cy, owners))
            if in_fp and not owners:
                fail("gap in the floor at (%.2f, %.2f)" % (cx, cy))
            if owners and not in_fp:
                fail("%s lies outside the building at (%.2f, %.2f)"
                     % (owners[0], cx, cy))
            if owners:
                cell_area[owners[0]] += (xs[i + 1] - xs[i]) * (ys[j + 1] - ys[j])
    for aid, _, _, _, ring in AREAS:
        if abs(cell_area[aid] - signed_area(ring)) > 1e-6:
            fail("%s: ring area and covered area disagree" % aid)


def shared_wall(ra, rb):
    total = 0.0
    for (a0, a1) in edges(ra):
        for (b0, b1) in edges(rb):
            if a0[1] == a1[1] == b0[1] == b1[1]:
                lo = max(min(a0[0], a1[0]), min(b0[0], b1[0]))
                hi = min(max(a0[0], a1[0]), max(b0[0], b1[0]))
                total += max(0.0, hi - lo)
            elif a0[0] == a1[0] == b0[0] == b1[0]:
                lo = max(min(a0[1], a1[1]), min(b0[1], b1[1]))
                hi = min(max(a0[1], a1[1]), max(b0[1], b1[1]))
                total += max(0.0, hi - lo)
    return total


def check_all():
    ids = [a[0] for a in AREAS]
    if len(set(ids)) != len(ids):
        dup = sorted({i for i in ids if ids.count(i) > 1})
        fail("duplicate ids: %s" % dup)
    if not 70 <= len(AREAS) <= 90:
        fail("%d areas, expected 70-90" % len(AREAS))
    rings = {}
    for aid, cat, sub, name, ring in AREAS:
        if not aid or len(aid) > 4:
            fail("id %r is not short" % aid)
        if cat not in CATEGORIES:
            fail("%s: bad category %r" % (aid, cat))
        if not sub or sub != sub.lower():
            fail("%s: subcategory must be lower case" % aid)
        check_ring(aid, ring)
        rings[aid] = ring
    check_tiling()
    seen = set()
    adj = {aid: set() for aid in ids}
    for a, b in DOORS:
        for x in (a, b):
            if x not in rings:
                fail("door %s-%s names unknown area %s" % (a, b, x))
        if a == b:
            fail("door from %s to itself" % a)
        key = frozenset((a, b))
        if key in seen:
            fail("door %s-%s given twice" % (a, b))
        seen.add(key)
        wall = shared_wall(rings[a], rings[b])
        if wall < MIN_DOOR_WALL:
            fail("door %s-%s: only %.2f m of shared wall" % (a, b, wall))
        adj[a].add(b)
        adj[b].add(a)
    if MAIN_ENTRANCE not in rings:
        fail("no main entrance")
    reached = {MAIN_ENTRANCE}
    todo = deque([MAIN_ENTRANCE])
    while todo:
        for n in sorted(adj[todo.popleft()]):
            if n not in reached:
                reached.add(n)
                todo.append(n)
    lost = [i for i in ids if i not in reached]
    if lost:
        fail("not reachable from %s: %s" % (MAIN_ENTRANCE, lost))


# ------------------------------------------------------------------ output
def to_lonlat(p):
    return [round(LON0 + p[0] / M_PER_DEG_LON, 7),
            round(LAT0 + p[1] / M_PER_DEG_LAT, 7)]


def render():
    doors = {a[0]: [] for a in AREAS}
    for a, b in DOORS:
        doors[a].append(b)
    lines = []
    for aid, cat, sub, name, ring in AREAS:
        props = {"id": aid, "category": cat, "subcategory": sub}
        if name:
            props["name"] = name
        props["doors"] = doors[aid]
        coords = [to_lonlat(p) for p in ring]
        if len({tuple(c) for c in coords}) != len(ring) - 1:
            fail("%s: corners collapse after conversion to degrees" % aid)
        feat = {"type": "Feature", "properties": props,
                "geometry": {"type": "Polygon", "coordinates": [coords]}}
        lines.append(json.dumps(feat, ensure_ascii=False))
    return ('{"type": "FeatureCollection", "features": [\n'
            + ",\n".join(lines) + "\n]}\n")


def main(argv):
    check_mode = "--check" in argv[1:]
    unknown = [a for a in argv[1:] if a != "--check"]
    if unknown:
        sys.stderr.write("usage: gen-wharf.py [--check]\n")
        return 2
    try:
        check_all()
        text = render()
    except MapError as e:
        sys.stderr.write("gen-wharf: MAP CHECK FAILED: %s\n" % e)
        return 1
    path = os.path.normpath(OUT)
    if check_mode:
        try:
            with open(path, encoding="utf-8") as f:
                current = f.read()
        except OSError:
            current = None
        if current != text:
            sys.stderr.write("gen-wharf: %s is missing or out of date\n" % path)
            return 1
        print("gen-wharf: %s is up to date (%d areas)" % (path, len(AREAS)))
        return 0
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", encoding="utf-8", newline="\n") as f:
        f.write(text)
    print("gen-wharf: wrote %s (%d areas, %d doors)"
          % (path, len(AREAS), len(DOORS)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
