#!/usr/bin/env python3
"""Generate maps/hq.geojson: the ground floor of a company headquarters.

The floor
---------
A U-shaped building of 60 x 45 m (x east, y north, metres; origin at the
south-west corner).  A south block 60 x 14 m runs along the street; two wings
run north from it, the west wing 16 m wide and the east wing 18 m wide, around
an open landscaped courtyard of 26 x 31 m (the courtyard is not an area).
In the file the south-west corner is at lon 13.40, lat 52.52 (WGS84), north
up; 1 m = 1/111320 deg of latitude and 1/(111320 cos 52.52) deg of longitude.
Schematic, not to scale:

          x=0      7  9      16                          42       51  53     60
    y=45    +-------+X1+-------+                          +--------+X2+------+
            | 131-  |  | 132-  |                          | 162    |  | 161- |
            | 151   |C1| 144   |        courtyard         | open   |C3| 173  |
            | odd   |  | even  |      (not an area)       | plan,  |  | odd  |
            |       |  |       |                          | 164-168|  |      |
    y=14    |       |  +-------+--------------------------+--------+  |      |
            |       |  ST1 WC1-3 JC PR1 ELB/EL1-2 CL1 FA1 110 112 ST2 |      |
    y=9     |       +---------------- C2 south corridor ---------------+      |
    y=7     | 101 | 103 105 | 107 Boardroom | L1 lobby | 109 | 111 |X3| 161  |
    y=0     +-----+---------+---------------+--[E1]----+-----+-----+--+------+

South block: the main entrance E1 sits in the middle of the south facade and
opens into the main lobby L1, which has the reception desk RC against its
east wall.  The lobby is flanked by the boardroom 107 (with a pantry PT1) to
the west and the training room 109 (with its storage S5) to the east.  North
of the lobby the 2 m south corridor C2 runs the full width between the two
wings.  Across the corridor from the lobby is a small elevator lobby ELB with
the passenger elevator pair EL1/EL2 (glazed towards the courtyard); along the
north side of C2 follow, west to east: stairwell ST1, women's, men's and
accessible restrooms, janitor's closet, print room, elevator lobby,
cloakroom, first aid room, kitchen 110 and the break area 112, stairwell ST2.
The south-west corner is the large meeting room Havel; at the south-east
corner a service entrance X3 leads into the mail room 161 (with parcel
storage S3) and to the foot of the east corridor.

West wing (private offices): the west corridor C1 runs north from the south
corridor to the emergency exit X1 at the north facade.  The west side holds
offices and the meeting rooms Spree and Elbe; the courtyard side an electrical
room, offices, a breakout area open to the corridor, the mother's room with
the wellness room wrapped around it, and the meeting room Oder.

East wing (team space): the east corridor C3 runs from the service entrance
north to the emergency exit X2.  The courtyard side is the open-plan work
area 162, which opens south onto the break area; three phone booths, the
small meeting room Panke, a supply storage room and a locker area are set into
its corridor side; north of it are the meeting room Wuhle and a project room.
The east (street) side holds the freight elevator EL3, the server room 163,
the IT help desk 165 and its storage, offices, a second pair of restrooms, a
shower room, the fire stair ST3 and a corner office.

How numbers run
---------------
Ground floor, so rooms are numbered 1xx.  Odd numbers are on the outer
(street) side of a corridor, even numbers on the inner (courtyard) side, and
numbers rise along the corridor: south block 101-112 from west to east, west
wing 131-151 from south to north, east wing 161-173 from south to north.
Gaps in the sequence are normal.  Small support rooms carry no number but a
code: C corridor, ST stairs, EL elevator, ELB elevator lobby, E/X exits, WC
restroom, SH shower, PB phone booth, S storage, PR print, JC janitor, CL
cloakroom, FA first aid, ER electrical, MR mother's room, PT pantry, RC
reception, BO breakout, LK lockers, L lobby.

What the script checks (before writing; it stops with exit 2 on any failure)
---------------------------------------------------------------------------
* properties: ids unique and short, categories from the allowed list,
  subcategories lower case, every door names an existing other area, and no
  door is listed on both sides;
* geometry: every polygon is a closed, counter-clockwise, simple, rectilinear
  ring on a 0.5 m grid with no collinear or repeated vertices;
* tiling: rasterised on 0.5 m cells, no two areas overlap and together they
  cover exactly the U-shaped footprint (so walls are shared exactly and there
  are no slivers or gaps), and each polygon's area matches its cells;
* doors: the two areas of every door share at least 0.8 m of wall;
* reachability: every area can be reached from the main entrance E1;
* exits: every exit area has at least 0.8 m of outside wall, E1 sits in the
  middle of the south facade, X1/X2 at the north ends of the wing corridors;
* programme: 70-90 areas and the required kinds of room are all present;
* numbering: every numbered room belongs to exactly one corridor run, has a
  door to that run's corridor, lies on the side its parity says, and the
  numbers rise in the run's direction.

Usage: python3 bench/gen-hq.py            write maps/hq.geojson
       python3 bench/gen-hq.py --check    exit 1 if the file differs
Standard library only; output is deterministic.
"""

import json
import math
import os
import re
import sys
from collections import deque

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "maps", "hq.geojson")

LON0, LAT0 = 13.40, 52.52          # south-west corner of the building
M_PER_DEG_LAT = 111320.0
M_PER_DEG_LON = 111320.0 * math.cos(math.radians(LAT0))
GRID = 0.5                          # every coordinate is a multiple of this
MIN_DOOR = 0.8                      # metres of shared wall a door needs

CATEGORIES = {"room", "corridor", "stairs", "elevator", "exit", "restroom",
              "lobby", "open area"}

# The building outline (the courtyard x 16..42, y 14..45 is left out).
FOOTPRINT = [(0, 60, 0, 14), (0, 16, 14, 45), (42, 60, 14, 45)]


def R(x0, x1, y0, y1):
    return (x0, x1, y0, y1)


# ---------------------------------------------------------------------------
# The areas.  shape: list of rectangles (x0, x1, y0, y1) whose union is the
# area, optionally minus other rectangles (notches for areas set into it).
# doors: each door is given once, on one side only.
# ---------------------------------------------------------------------------
AREAS = []


def area(id, category, subcategory, shape, doors=(), name=None, minus=()):
    AREAS.append({"id": id, "category": category, "subcategory": subcategory,
                  "name": name, "shape": list(shape), "minus": list(minus),
                  "doors": list(doors)})


# Notches that are areas of their own (used twice: as area and as hole).
E1_R = R(28, 32, 0, 2.5)
RC_R = R(34, 37, 3, 6)
PT1_R = R(14, 16, 4, 7)
S5_R = R(46, 48, 4.5, 7)
S3_R = R(56, 60, 0, 3.5)
MR1_R = R(9, 11.5, 32.5, 35)
PB1_R = R(49, 51, 18, 20)
PB2_R = R(49, 51, 20, 22)
R164 = R(48, 51, 25, 29)
PB3_R = R(49, 51, 29, 31)
S2_R = R(49, 51, 31, 33)
LK1_R = R(49, 51, 33, 36)

# --- south block, facade side (y 0..7) -------------------------------------
area("E1", "exit", "main entrance", [E1_R], ["L1"], name="Main entrance")
area("L1", "lobby", "main lobby", [R(23, 37, 0, 7)], ["C2", "RC"],
     minus=[E1_R, RC_R])
area("RC", "open area", "reception", [RC_R], name="Reception")
area("101", "room", "meeting room", [R(0, 9, 0, 7)], ["C1"], name="Havel")
area("103", "room", "office", [R(9, 11.5, 0, 7)], ["C2"])
area("105", "room", "office", [R(11.5, 14, 0, 7)], ["C2"])
area("107", "room", "boardroom", [R(14, 23, 0, 7)], ["C2", "L1", "PT1"],
     name="Boardroom", minus=[PT1_R])
area("PT1", "room", "pantry", [PT1_R], ["C2"])
area("109", "room", "training room", [R(37, 48, 0, 7)], ["C2", "L1"],
     minus=[S5_R])
area("S5", "room", "storage", [S5_R], ["C2"])
area("111", "room", "office", [R(48, 51, 0, 7)], ["C2"])
area("X3", "exit", "service entrance", [R(51, 53, 0, 7)], ["C3", "161"])
area("161", "room", "mail room", [R(53, 60, 0, 9)], ["C3", "S3"], minus=[S3_R])
area("S3", "room", "storage", [S3_R])

# --- corridors -------------------------------------------------------------
area("C2", "corridor", "corridor", [R(9, 51, 7, 9)], ["C1", "C3"],
     name="south corridor")
area("C1", "corridor", "corridor", [R(7, 9, 7, 43)], ["X1"], name="west corridor")
area("C3", "corridor", "corridor", [R(51, 53, 7, 43)], ["X2"], name="east corridor")
area("X1", "exit", "emergency exit", [R(7, 9, 43, 45)])
area("X2", "exit", "emergency exit", [R(51, 53, 43, 45)])

# --- south block, courtyard side of the south corridor (y 9..14) -----------
area("ST1", "stairs", "stairwell", [R(9, 12, 9, 14)], ["C2"])
area("WC1", "restroom", "women's restroom", [R(12, 15.5, 9, 14)], ["C2"])
area("WC2", "restroom", "men's restroom", [R(15.5, 19, 9, 14)], ["C2"])
area("WC3", "restroom", "accessible restroom", [R(19, 21.5, 9, 14)], ["C2"])
area("JC", "room", "janitor's closet", [R(21.5, 24, 9, 14)], ["C2"])
area("PR1", "room", "print room", [R(24, 27.5, 9, 14)], ["C2"])
area("ELB", "lobby", "elevator lobby", [R(27.5, 32.5, 9, 11.5)],
     ["C2", "EL1", "EL2"])
area("EL1", "elevator", "passenger elevator", [R(27.5, 30, 11.5, 14)])
area("EL2", "elevator", "passenger elevator", [R(30, 32.5, 11.5, 14)])
area("CL1", "room", "cloakroom", [R(32.5, 36, 9, 14)], ["C2"])
area("FA1", "room", "first aid room", [R(36, 38, 9, 14)], ["C2"])
area("110", "room", "kitchen", [R(38, 41, 9, 14)], ["C2", "112"])
area("112", "open area", "break area", [R(41, 48, 9, 14)], ["C2", "162"])
area("ST2", "stairs", "stairwell", [R(48, 51, 9, 14)], ["C2"])

# --- west wing, west (street) side of C1: odd, rising north ----------------
area("131", "room", "office", [R(0, 7, 7, 10.5)], ["C1"])
area("133", "room", "office", [R(0, 7, 10.5, 13.5)], ["C1"])
area("135", "room", "office", [R(0, 7, 13.5, 16.5)], ["C1"])
area("137", "room", "office", [R(0, 7, 16.5, 19.5)], ["C1"])
area("139", "room", "office", [R(0, 7, 19.5, 22.5)], ["C1"])
area("141", "room", "meeting room", [R(0, 7, 22.5, 28)], ["C1"], name="Spree")
area("143", "room", "office", [R(0, 7, 28, 31)], ["C1"])
area("145", "room", "office", [R(0, 7, 31, 34)], ["C1"])
area("147", "room", "office", [R(0, 7, 34, 37)], ["C1"])
area("149", "room", "office", [R(0, 7, 37, 40)], ["C1"])
area("151", "room", "meeting room", [R(0, 7, 40, 45)], ["C1"], name="Elbe")

# --- west wing, courtyard side of C1: even, rising north -------------------
area("ER1", "room", "electrical room", [R(9, 16, 14, 16)], ["C1"])
area("132", "room", "office", [R(9, 16, 16, 19.5)], ["C1"])
area("134", "room", "office", [R(9, 16, 19.5, 22.5)], ["C1"])
area("136", "room", "office", [R(9, 16, 22.5, 25.5)], ["C1"])
area("BO1", "open area", "breakout area", [R(9, 16, 25.5, 29.5)], ["C1"])
area("138", "room", "office", [R(9, 16, 29.5, 32.5)], ["C1"])
area("MR1", "room", "mother's room", [MR1_R], ["C1"])
area("140", "room", "wellness room", [R(11.5, 16, 32.5, 35), R(9, 16, 35, 37)],
     ["C1"])
area("142", "room", "office", [R(9, 16, 37, 40)], ["C1"])
area("144", "room", "meeting room", [R(9, 16, 40, 45)], ["C1"], name="Oder")

# --- east wing, courtyard side of C3: even, rising north -------------------
area("162", "open area", "open-plan office", [R(42, 51, 14, 36)],
     ["C3", "PB1", "PB2", "PB3", "S2", "LK1"],
     minus=[PB1_R, PB2_R, R164, PB3_R, S2_R, LK1_R])
area("PB1", "room", "phone booth", [PB1_R])
area("PB2", "room", "phone booth", [PB2_R])
area("164", "room", "meeting room", [R164], ["C3"], name="Panke")
area("PB3", "room", "phone booth", [PB3_R])
area("S2", "room", "storage", [S2_R])
area("LK1", "open area", "locker area", [LK1_R])
area("166", "room", "meeting room", [R(42, 51, 36, 40)], ["C3"], name="Wuhle")
area("168", "room", "project room", [R(42, 51, 40, 45)], ["C3"])

# --- east wing, east (street) side of C3: odd, rising north ----------------
area("EL3", "elevator", "freight elevator", [R(53, 56, 9, 12)], ["C3"])
area("163", "room", "server room", [R(56, 60, 9, 12), R(53, 60, 12, 16)], ["C3"])
area("165", "room", "it help desk", [R(53, 60, 16, 19.5)], ["C3"],
     name="IT Help Desk")
area("S1", "room", "storage", [R(53, 60, 19.5, 22)], ["C3"])
area("167", "room", "office", [R(53, 60, 22, 25)], ["C3"])
area("169", "room", "office", [R(53, 60, 25, 28)], ["C3"])
area("171", "room", "office", [R(53, 60, 28, 31)], ["C3"])
area("WC4", "restroom", "men's restroom", [R(53, 60, 31, 33.5)], ["C3"])
area("WC5", "restroom", "women's restroom", [R(53, 60, 33.5, 36)], ["C3"])
area("SH1", "restroom", "shower room", [R(53, 60, 36, 38)], ["C3"])
area("ST3", "stairs", "fire stair", [R(53, 60, 38, 41)], ["C3"])
area("173", "room", "office", [R(53, 60, 41, 45)], ["C3"])

# Numbering runs: (name, corridors, axis along the corridor, the line that
# separates outer (odd) from inner (even) side, which side of it is outer).
RUNS = [
    ("south block", {"C1", "C2", "C3"}, 0, (7, 9), "low"),    # outer = south
    ("west wing", {"C1"}, 1, (7, 9), "low"),                  # outer = west
    ("east wing", {"C3"}, 1, (51, 53), "high"),               # outer = east
]
RUN_OF = {}  # id -> run name (by number range)
for n in range(101, 131):
    RUN_OF[str(n)] = "south block"
for n in range(131, 161):
    RUN_OF[str(n)] = "west wing"
for n in range(161, 200):
    RUN_OF[str(n)] = "east wing"

REQUIRED = {  # subcategory: (min, max)
    "office": (15, 40), "meeting room": (4, 10), "boardroom": (1, 1),
    "training room": (1, 1), "phone booth": (2, 3), "open-plan office": (1, 2),
    "kitchen": (1, 2), "break area": (1, 2), "wellness room": (1, 1),
    "mother's room": (1, 1), "women's restroom": (1, 3),
    "men's restroom": (1, 3), "accessible restroom": (1, 1),
    "stairwell": (2, 2), "fire stair": (1, 1), "passenger elevator": (2, 2),
    "freight elevator": (1, 1), "print room": (1, 1), "mail room": (1, 1),
    "server room": (1, 1), "storage": (2, 6), "janitor's closet": (1, 1),
    "it help desk": (1, 1), "reception": (1, 1), "main lobby": (1, 1),
    "main entrance": (1, 1), "emergency exit": (2, 2),
}


# ---------------------------------------------------------------------------
# geometry helpers
# ---------------------------------------------------------------------------
def g(v):
    """metres -> grid units (int); fails on off-grid values."""
    q = v / GRID
    if abs(q - round(q)) > 1e-9:
        raise ValueError("coordinate %r is not on the %.1f m grid" % (v, GRID))
    return int(round(q))


def rect_cells(rects):
    cells = set()
    for x0, x1, y0, y1 in rects:
        for i in range(g(x0), g(x1)):
            for j in range(g(y0), g(y1)):
                cells.add((i, j))
    return cells


def trace(cells, what):
    """Outline of a set of grid cells as one CCW ring (metres), or fail."""
    edges = {}
    for (i, j) in cells:
        for inside, a, b in (((i, j - 1), (i, j), (i + 1, j)),
                             ((i + 1, j), (i + 1, j), (i + 1, j + 1)),
                             ((i, j + 1), (i + 1, j + 1), (i, j + 1)),
                             ((i - 1, j), (i, j + 1), (i, j))):
            if inside not in cells:
                if a in edges:
                    raise ValueError("%s: outline touches itself at %s" % (what, a))
                edges[a] = b
    start = min(edges, key=lambda p: (p[1], p[0]))
    ring, p = [start], edges[start]
    while p != start:
        ring.append(p)
        p = edges[p]
    if len(ring) != len(edges):
        raise ValueError("%s: not a single ring (hole or detached part)" % what)
    # drop collinear points
    out = []
    n = len(ring)
    for k in range(n):
        a, b, c = ring[k - 1], ring[k], ring[(k + 1) % n]
        if (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0]) != 0:
            out.append(b)
    k0 = out.index(min(out, key=lambda p: (p[1], p[0])))
    out = out[k0:] + out[:k0]
    return [(i * GRID, j * GRID) for i, j in out]


def build_polygons():
    polys = {}
    for a in AREAS:
        cells = rect_cells(a["shape"])
        holes = rect_cells(a["minus"])
        if not holes <= cells:
            raise ValueError("%s: notch outside the area" % a["id"])
        polys[a["id"]] = trace(cells - holes, a["id"])
    return polys


def edges_of(ring):
    return [(ring[k], ring[(k + 1) % len(ring)]) for k in range(len(ring))]


def signed_area(ring):
    return sum(a[0] * b[1] - b[0] * a[1] for a, b in edges_of(ring)) / 2.0


def point_in(ring, x, y):
    inside = False
    for (x0, y0), (x1, y1) in edges_of(ring):
        if (y0 > y) != (y1 > y):
            if x < x0 + (y - y0) * (x1 - x0) / (y1 - y0):
                inside = not inside
    return inside


def poly_cells(ring):
    xs = [p[0] for p in ring]
    ys = [p[1] for p in ring]
    cells = set()
    for i in range(g(min(xs)), g(max(xs))):
        for j in range(g(min(ys)), g(max(ys))):
            if point_in(ring, (i + 0.5) * GRID, (j + 0.5) * GRID):
                cells.add((i, j))
    return cells


def shared_wall(ra, rb):
    total = 0.0
    for (a0, a1) in edges_of(ra):
        for (b0, b1) in edges_of(rb):
            if a0[1] == a1[1] == b0[1] == b1[1]:          # horizontal, same y
                lo = max(min(a0[0], a1[0]), min(b0[0], b1[0]))
                hi = min(max(a0[0], a1[0]), max(b0[0], b1[0]))
            elif a0[0] == a1[0] == b0[0] == b1[0]:        # vertical, same x
                lo = max(min(a0[1], a1[1]), min(b0[1], b1[1]))
                hi = min(max(a0[1], a1[1]), max(b0[1], b1[1]))
            else:
                continue
            if hi > lo:
                total += hi - lo
    return total


def perimeter(ring):
    return sum(abs(b[0] - a[0]) + abs(b[1] - a[1]) for a, b in edges_of(ring))


# ---------------------------------------------------------------------------
# checks
# ---------------------------------------------------------------------------
def check(polys):
    err = []
    ids = [a["id"] for a in AREAS]
    by_id = {a["id"]: a for a in AREAS}

    # --- properties
    if len(set(ids)) != len(ids):
        err.append("duplicate ids")
    for a in AREAS:
        if not re.fullmatch(r"[A-Z0-9]{2,4}", a["id"]):
            err.append("%s: id not short" % a["id"])
        if a["category"] not in CATEGORIES:
            err.append("%s: bad category %r" % (a["id"], a["category"]))
        if not a["subcategory"] or a["subcategory"] != a["subcategory"].lower():
            err.append("%s: subcategory must be lower case" % a["id"])
        if a["name"] is not None and not a["name"].strip():
            err.append("%s: empty name" % a["id"])
        for d in a["doors"]:
            if d not in by_id:
                err.append("%s: door to unknown %s" % (a["id"], d))
            elif d == a["id"]:
                err.append("%s: door to itself" % a["id"])
        if len(set(a["doors"])) != len(a["doors"]):
            err.append("%s: door listed twice" % a["id"])
    pairs = set()
    for a in AREAS:
        for d in a["doors"]:
            p = frozenset((a["id"], d))
            if p in pairs:
                err.append("door %s-%s given on both sides" % (a["id"], d))
            pairs.add(p)
    if err:
        return err

    # --- polygons
    for i, ring in polys.items():
        n = len(ring)
        if n < 4 or n % 2:
            err.append("%s: ring has %d vertices" % (i, n))
            continue
        if len(set(ring)) != n:
            err.append("%s: repeated vertex" % i)
        es = edges_of(ring)
        for k, (a, b) in enumerate(es):
            horiz = a[1] == b[1]
            vert = a[0] == b[0]
            if horiz == vert:
                err.append("%s: edge %s-%s not axis-aligned or zero" % (i, a, b))
            c, d = es[(k + 1) % n]
            if (c[1] == d[1]) == horiz:
                err.append("%s: collinear edges at %s" % (i, b))
            for v in a:
                try:
                    g(v)
                except ValueError as e:
                    err.append("%s: %s" % (i, e))
        for k in range(n):
            for m in range(k + 2, n):
                if k == 0 and m == n - 1:
                    continue
                (a, b), (c, d) = es[k], es[m]
                if (min(a[0], b[0]) <= max(c[0], d[0]) and min(c[0], d[0]) <= max(a[0], b[0])
                        and min(a[1], b[1]) <= max(c[1], d[1])
                        and min(c[1], d[1]) <= max(a[1], b[1])):
                    err.append("%s: ring not simple (edges %d, %d)" % (i, k, m))
        if signed_area(ring) <= 0:
            err.append("%s: ring not counter-clockwise" % i)
    if err:
        return err

    # --- tiling
    owner = {}
    for i, ring in polys.items():
        cells = poly_cells(ring)
        if abs(len(cells) * GRID * GRID - signed_area(ring)) > 1e-9:
            err.append("%s: polygon area does not match its cells" % i)
        for c in cells:
            if c in owner:
                err.append("%s overlaps %s at %s" % (i, owner[c], c))
                break
            owner[c] = i
    foot = rect_cells(FOOTPRINT)
    if set(owner) - foot:
        err.append("areas stick out of the footprint")
    if foot - set(owner):
        gap = min(foot - set(owner))
        err.append("footprint not fully covered, e.g. at %s m" %
                   ((gap[0] * GRID, gap[1] * GRID),))
    if err:
        return err

    # --- shared walls and doors
    wall = {}
    for x in range(len(ids)):
        for y in range(x + 1, len(ids)):
            w = shared_wall(polys[ids[x]], polys[ids[y]])
            if w > 0:
                wall[frozenset((ids[x], ids[y]))] = w
    for p in pairs:
        if wall.get(p, 0.0) < MIN_DOOR:
            a, b = sorted(p)
            err.append("door %s-%s: only %.2f m of shared wall" % (a, b, wall.get(p, 0.0)))

    # --- reachability from the main entrance
    adj = {i: set() for i in ids}
    for p in pairs:
        a, b = tuple(p)
        adj[a].add(b)
        adj[b].add(a)
    seen, todo = {"E1"}, deque(["E1"])
    while todo:
        for nb in adj[todo.popleft()]:
            if nb not in seen:
                seen.add(nb)
                todo.append(nb)
    for i in ids:
        if i not in seen:
            err.append("%s not reachable from the main entrance" % i)

    # --- exits have outside walls; the right exits are in the right places
    outside = {}
    for i in ids:
        inner = sum(w for p, w in wall.items() if i in p)
        outside[i] = perimeter(polys[i]) - inner
    for a in AREAS:
        if a["category"] == "exit" and outside[a["id"]] < MIN_DOOR:
            err.append("%s: exit without outside wall" % a["id"])
    e1 = polys["E1"]
    if not (min(p[1] for p in e1) == 0 and min(p[0] for p in e1) < 30 < max(p[0] for p in e1)):
        err.append("E1 is not in the middle of the south facade")
    for x, c in (("X1", "C1"), ("X2", "C3")):
        if max(p[1] for p in polys[x]) != 45 or wall.get(frozenset((x, c)), 0) < MIN_DOOR:
            err.append("%s is not at the north end of %s" % (x, c))

    # --- programme
    if not 70 <= len(AREAS) <= 90:
        err.append("%d areas, want 70-90" % len(AREAS))
    count = {}
    for a in AREAS:
        count[a["subcategory"]] = count.get(a["subcategory"], 0) + 1
    for sub, (lo, hi) in REQUIRED.items():
        if not lo <= count.get(sub, 0) <= hi:
            err.append("%d x %r, want %d-%d" % (count.get(sub, 0), sub, lo, hi))
    names = [a["name"] for a in AREAS if a["subcategory"] == "meeting room"]
    if None in names or len(set(names)) != len(names):
        err.append("meeting rooms must have distinct names")

    # --- numbering
    runs = {r[0]: r for r in RUNS}
    members = {r[0]: [] for r in RUNS}
    for a in AREAS:
        i = a["id"]
        if not i.isdigit():
            continue
        if i not in RUN_OF:
            err.append("%s: number outside every run" % i)
            continue
        name, corridors, axis, (lo, hi), outer = runs[RUN_OF[i]]
        members[name].append(i)
        if not any(frozenset((i, c)) in pairs for c in corridors):
            err.append("%s: no door to the %s corridors" % (i, name))
        ring = polys[i]
        across = [p[1 - axis] for p in ring]
        if max(across) <= lo:
            side = "low"
        elif min(across) >= hi:
            side = "high"
        else:
            err.append("%s: not clearly on one side of its corridor" % i)
            continue
        want_odd = side == outer
        if (int(i) % 2 == 1) != want_odd:
            err.append("%s: %s number on the %s side" %
                       (i, "odd" if int(i) % 2 else "even",
                        "outer" if want_odd else "inner"))
    for name, ms in members.items():
        axis = runs[name][2]
        for parity in (0, 1):
            seq = [m for m in ms if int(m) % 2 == parity]
            seq.sort(key=lambda m: min(p[axis] for p in polys[m]))
            nums = [int(m) for m in seq]
            if nums != sorted(nums) or len(set(nums)) != len(nums):
                err.append("%s: numbers do not rise along the corridor: %s" % (name, nums))
    return err


# ---------------------------------------------------------------------------
# output
# ---------------------------------------------------------------------------
def lonlat(p):
    return [round(LON0 + p[0] / M_PER_DEG_LON, 8), round(LAT0 + p[1] / M_PER_DEG_LAT, 8)]


def render(polys):
    lines = []
    for a in AREAS:
        ring = [lonlat(p) for p in polys[a["id"]]]
        ring.append(ring[0])
        props = {"id": a["id"], "category": a["category"], "subcategory": a["subcategory"]}
        if a["name"] is not None:
            props["name"] = a["name"]
        props["doors"] = a["doors"]
        feat = {"type": "Feature", "properties": props,
                "geometry": {"type": "Polygon", "coordinates": [ring]}}
        lines.append(json.dumps(feat, ensure_ascii=False))
    return ('{"type": "FeatureCollection", "features": [\n'
            + ",\n".join(lines) + "\n]}\n")


def main(argv):
    if argv not in ([], ["--check"]):
        sys.stderr.write("usage: gen-hq.py [--check]\n")
        return 2
    try:
        polys = build_polygons()
    except ValueError as e:
        sys.stderr.write("gen-hq: FAILED: %s\n" % e)
        return 2
    err = check(polys)
    if err:
        sys.stderr.write("gen-hq: FAILED, %d problem(s):\n" % len(err))
        for e in err:
            sys.stderr.write("  - %s\n" % e)
        return 2
    text = render(polys)
    # The written file must parse back to closed CCW rings.
    for f in json.loads(text)["features"]:
        ring = f["geometry"]["coordinates"][0]
        assert ring[0] == ring[-1] and signed_area([tuple(p) for p in ring[:-1]]) > 0
    path = os.path.normpath(OUT)
    if argv == ["--check"]:
        try:
            with open(path, encoding="utf-8") as fh:
                old = fh.read()
        except OSError:
            old = None
        if old != text:
            sys.stderr.write("gen-hq: %s is missing or out of date\n" % path)
            return 1
        print("gen-hq: %s is up to date (%d areas)" % (path, len(AREAS)))
        return 0
    with open(path, "w", encoding="utf-8", newline="\n") as fh:
        fh.write(text)
    print("gen-hq: wrote %s (%d areas)" % (path, len(AREAS)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
