#!/usr/bin/env python3
"""Generate maps/annex.geojson: a second office floor, unlike maps/spine.geojson, for a dev set that
measures how the mechanisms transfer to an office nobody tuned on.

    python3 bench/gen-annex.py            # writes maps/annex.geojson (deterministic, standard library only)
    python3 bench/gen-annex.py --check    # checks the committed file is what this script writes

The floor (metres, x east, y north, origin at the south-west corner of the main block; north up):

- a main block of 42 m x 40 m: a ring corridor (south, west, north and east corridor; 2 m wide) around a
  central core, rooms 5 m deep along the facades, and a cross corridor through the core from the west
  corridor to the east corridor; a short passage continues it west to the west exit;
- the core: to the south the service core (two stairs, two elevators facing the lobby, restrooms, a
  cleaning closet, a riser shaft behind the elevators, the copy room, a store) and rooms off the cross
  corridor; to the north the staff kitchen, phone booths, meeting rooms and interior offices;
- an east wing, 14 m wide and 19 m out from the east facade, with its own corridor on the cross
  corridor's line to a dead end at the wing's east facade; the pantry, offices, a print station and the
  large conference room;
- lobby with a reception desk set into it by the main entrance (south facade), a west exit and a north
  emergency exit; an L-shaped open-plan area in the north-west corner with two phone booths set into it.

Room numbers run like a real floor: outer rooms on the ring odd (301 ... 365, clockwise from the lobby,
a number dropped where two offices were merged), core rooms even (302 ... 342), wing rooms odd on the
north side and even on the south side, rising eastwards. Meeting rooms are named after lakes. Stairs,
elevators, corridors, exits, the lobby and a few small rooms carry no number.

Every polygon is an axis-aligned rectilinear ring, counter-clockwise (RFC 7946), closed; areas share walls
exactly and never overlap; every door joins two areas that share at least 0.8 m of wall; every area is
reachable from the main entrance; together they fill the building's outline without gaps. The
script checks all of this before it writes.
"""

import argparse
import json
import math
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.join(ROOT, "maps", "annex.geojson")

# South-west corner of the main block: an invented site in Zurich-Oerlikon (WGS84).
LON0, LAT0 = 8.54420, 47.41180
PHI = math.radians(LAT0)
M_PER_DEG_LAT = 111132.92 - 559.82 * math.cos(2 * PHI) + 1.175 * math.cos(4 * PHI)
M_PER_DEG_LON = 111412.84 * math.cos(PHI) - 93.5 * math.cos(3 * PHI)


def rect(x0, y0, x1, y1):
    return [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]


AREAS = []  # (id, category, subcategory, name, polygon in metres, doors)


def add(id_, category, subcategory, name, poly, doors=()):
    AREAS.append((id_, category, subcategory, name, poly, list(doors)))


def office(id_, poly, doors):
    add(id_, "room", "office", None, poly, doors)


def meeting(id_, name, poly, doors):
    add(id_, "room", "conference room", name, poly, doors)


# ---- corridors (cut where they meet, as a plan cuts them)
add("C1", "corridor", "hallway", "south corridor", rect(5, 5, 37, 7))
add("C2", "corridor", "hallway", "west corridor", rect(5, 7, 7, 33), ["C1", "C3"])
add("C3", "corridor", "hallway", "north corridor", rect(5, 33, 37, 35))
add("C4", "corridor", "hallway", "east corridor", rect(35, 7, 37, 33), ["C1", "C3"])
add("C5", "corridor", "hallway", None, rect(7, 19, 35, 21), ["C2", "C4"])          # cross corridor
add("C6", "corridor", "hallway", None, rect(0, 19, 5, 21), ["C2"])                 # passage to the west exit
add("C7", "corridor", "hallway", "wing corridor", rect(37, 19, 61, 21), ["C4"])    # dead end at x 61
add("C8", "corridor", "hallway", None, rect(29, 35, 31, 40), ["C3"])               # passage to the north exit

# ---- exits (small areas outside the facade, as in spine.geojson)
add("X1", "exit", "exit", "main entrance", rect(19.5, -1.5, 23.5, 0), ["LB"])
add("X2", "exit", "exit", "west exit", rect(-1.5, 19, 0, 21), ["C6"])
add("X3", "exit", "exit", "north emergency exit", rect(29, 40, 31, 41.5), ["C8"])

# ---- lobby with the reception desk set into its east side
add("LB", "area", "lobby", "lobby",
    [(17, 0), (26, 0), (26, 1), (23, 1), (23, 4), (26, 4), (26, 5), (17, 5)], ["C1"])
add("RC", "area", "reception", "reception", rect(23, 1, 26, 4), ["LB"])

# ---- outer rooms, odd, clockwise from the lobby
# south facade, west of the lobby
office("301", rect(14, 0, 17, 5), ["C1"])
office("303", rect(11, 0, 14, 5), ["C1"])
office("305", rect(5, 0, 11, 5), ["C1"])            # two offices merged: no 307
office("309", rect(0, 0, 5, 7), ["C1"])             # south-west corner, door at the corridor's end
# west facade
office("311", rect(0, 7, 5, 10), ["C2"])
office("313", rect(0, 10, 5, 13), ["C2"])
office("315", rect(0, 13, 5, 16), ["C2"])
office("317", rect(0, 16, 5, 19), ["C2"])
meeting("319", "bled", rect(0, 21, 5, 26), ["C2"])
# open-plan area, L-shaped round the north-west corner, phone booths set into it
add("321", "area", "open workspace", "open-plan area",
    [(0, 26), (5, 26), (5, 29), (3, 29), (3, 31), (5, 31), (5, 35), (9, 35), (9, 37.5), (11, 37.5),
     (11, 35), (14, 35), (14, 40), (0, 40)], ["C2", "C3"])
add("PB1", "room", "phone booth", None, rect(3, 29, 5, 31), ["321"])
add("PB2", "room", "phone booth", None, rect(9, 35, 11, 37.5), ["321"])
# north facade
office("323", rect(14, 35, 17, 40), ["C3"])
meeting("325", "garda", rect(17, 35, 23, 40), ["C3"])  # double room: no 327
office("329", rect(23, 35, 26, 40), ["C3"])
office("331", rect(26, 35, 29, 40), ["C3"])
office("333", rect(31, 35, 34, 40), ["C3"])
office("335", rect(34, 35, 37, 40), ["C3"])
office("337", rect(37, 33, 42, 40), ["C3"])         # north-east corner
# east facade, north of the wing
office("339", rect(37, 30, 42, 33), ["C4"])
office("341", rect(37, 27, 42, 30), ["C4"])

# ---- east wing: odd on the north side, even on the south side, rising eastwards
office("343", rect(37, 21, 40, 27), ["C7"])
office("345", rect(40, 21, 43, 27), ["C7"])
office("347", rect(43, 21, 46, 27), ["C7"])
office("349", rect(46, 21, 51, 27), ["C7"])         # double room: no 351
meeting("353", "constance", rect(51, 21, 61, 27), ["C7"])  # the large conference room, at the dead end
add("344", "room", "kitchen", "pantry", rect(37, 13, 42, 19), ["C7"])
office("346", rect(42, 13, 45, 19), ["C7"])
office("348", rect(45, 13, 48, 19), ["C7"])
office("350", rect(48, 13, 51, 19), ["C7"])
add("P1", "area", "print station", None, rect(51, 13, 53, 19), ["C7"])
office("352", rect(53, 13, 56, 19), ["C7"])
office("354", rect(56, 13, 61, 19), ["C7"])         # south-east corner of the wing

# east facade, south of the wing; south facade, east of the lobby
office("355", rect(37, 10, 42, 13), ["C4"])
office("357", rect(37, 7, 42, 10), ["C4"])
office("359", rect(37, 0, 42, 7), ["C1"])           # south-east corner, door at the corridor's end
office("361", rect(32, 0, 37, 5), ["C1"])
office("363", rect(29, 0, 32, 5), ["C1"])
office("365", rect(26, 0, 29, 5), ["C1"])

# ---- core, south part: the service core facing the south corridor
add("ST1", "room", "stairs", None, rect(7, 7, 11, 13), ["C1"])
add("304", "room", "restroom", "men's room", rect(11, 7, 14, 13), ["C1"])
add("302", "room", "restroom", "women's room", rect(14, 7, 17, 13), ["C1"])
add("JC", "room", "storage", None, rect(17, 7, 19, 13), ["C1"])            # cleaning closet
add("SH", "room", "shaft", None, rect(19, 10, 24, 13), ["JC"])             # riser behind the elevators,
                                                                           # opened from the closet
add("EL1", "room", "elevator", None, rect(19, 7, 21.5, 10), ["C1"])
add("EL2", "room", "elevator", None, rect(21.5, 7, 24, 10), ["C1"])
add("320", "room", "copy room", None, rect(24, 7, 27, 13), ["C1"])
add("318", "room", "storage", None, rect(27, 7, 31, 13), ["C1"])
add("ST2", "room", "stairs", None, rect(31, 7, 35, 13), ["C1"])
# core, south part, facing the cross corridor
add("322", "room", "server room", None, rect(7, 13, 11, 19), ["C5"])
meeting("324", "como", rect(11, 13, 17, 19), ["C5"])
meeting("326", "geneva", rect(17, 13, 24, 19), ["C5"])
add("328", "room", "lab", "hardware lab", rect(24, 13, 30, 19), ["C5"])
meeting("330", "ohrid", rect(30, 13, 35, 19), ["C5"])
# core, north part, facing the cross corridor (numbered on from the east)
office("332", rect(31, 21, 35, 27), ["C5"])
meeting("334", "lucerne", rect(25, 21, 31, 27), ["C5"])
add("336", "room", "kitchen", "staff kitchen", rect(17, 21, 25, 27), ["C5"])
add("338", "room", "phone booth", None, rect(15, 21, 17, 23.5), ["C5"])
add("340", "room", "phone booth", None, rect(13, 21, 15, 23.5), ["C5"])
meeting("342", "annecy", rect(7, 21, 13, 27), ["C5"])
# core, north part, facing the north corridor
add("306", "room", "restroom", "accessible restroom", rect(7, 27, 10, 33), ["C3"])
office("308", rect(10, 27, 13, 33), ["C3"])
add("310", "room", "storage", None, [(13, 23.5), (17, 23.5), (17, 33), (13, 33)], ["C3"])
office("312", rect(17, 27, 25, 33), ["C3"])         # team room, more than twice a standard office
office("314", rect(25, 27, 31, 33), ["C3"])
office("316", rect(31, 27, 35, 33), ["C3"])


# The building's outline: the main block and the east wing. Every indoor area lies in it and fills it.
FOOTPRINT = [rect(0, 0, 42, 40), rect(42, 13, 61, 27)]


# ---- checks
def ccw(poly):
    return sum(x0 * y1 - x1 * y0 for (x0, y0), (x1, y1) in zip(poly, poly[1:] + poly[:1])) > 0


def edges(poly):
    return list(zip(poly, poly[1:] + poly[:1]))


def simple_rectilinear(poly):
    es = edges(poly)
    for (a, b) in es:
        if a[0] != b[0] and a[1] != b[1]:
            return False
    n = len(es)
    for i in range(n):
        for j in range(i + 1, n):
            if j == i + 1 or (i == 0 and j == n - 1):
                continue
            if segments_meet(es[i], es[j]):
                return False
    return True


def segments_meet(s, t):
    (ax, ay), (bx, by) = s
    (cx, cy), (dx, dy) = t
    return (max(min(ax, bx), min(cx, dx)) <= min(max(ax, bx), max(cx, dx))
            and max(min(ay, by), min(cy, dy)) <= min(max(ay, by), max(cy, dy)))


def cells(poly, step=0.5):
    """Centres of the step x step cells inside a rectilinear polygon (coordinates are multiples of 0.5)."""
    xs = [p[0] for p in poly]
    ys = [p[1] for p in poly]
    out = set()
    y = min(ys) + step / 2
    while y < max(ys):
        x = min(xs) + step / 2
        while x < max(xs):
            inside = False
            for (x0, y0), (x1, y1) in edges(poly):
                if (y0 > y) != (y1 > y) and x < x0 + (y - y0) * (x1 - x0) / (y1 - y0):
                    inside = not inside
            if inside:
                out.add((round(x * 4), round(y * 4)))
            x += step
        y += step
    return out


def shared_wall(p, q):
    total = 0.0
    for (a, b) in edges(p):
        for (c, d) in edges(q):
            if a[0] == b[0] == c[0] == d[0]:
                lo, hi = max(min(a[1], b[1]), min(c[1], d[1])), min(max(a[1], b[1]), max(c[1], d[1]))
            elif a[1] == b[1] == c[1] == d[1]:
                lo, hi = max(min(a[0], b[0]), min(c[0], d[0])), min(max(a[0], b[0]), max(c[0], d[0]))
            else:
                continue
            total += max(0.0, hi - lo)
    return total


def check():
    problems = []
    ids = [a[0] for a in AREAS]
    if len(set(ids)) != len(ids):
        problems.append("duplicate ids")
    by_id = {a[0]: a for a in AREAS}
    occupied = {}
    for id_, _, _, _, poly, doors in AREAS:
        if not ccw(poly):
            problems.append(f"{id_}: ring not counter-clockwise")
        if not simple_rectilinear(poly):
            problems.append(f"{id_}: ring not simple and rectilinear")
        if any(2 * v != round(2 * v) for p in poly for v in p):
            problems.append(f"{id_}: a coordinate off the 0.5 m grid")
        for c in cells(poly):
            if c in occupied:
                problems.append(f"{id_} overlaps {occupied[c]}")
                break
            occupied[c] = id_
        for d in doors:
            if d not in by_id:
                problems.append(f"{id_}: door onto unknown {d}")
            elif shared_wall(poly, by_id[d][4]) < 0.8:
                problems.append(f"{id_}: door onto {d} without 0.8 m of shared wall")
    building = set()
    for poly in FOOTPRINT:
        building |= cells(poly)
    indoors = set(c for c, i in occupied.items() if by_id[i][1] != "exit")
    if indoors != building:
        problems.append(f"{len(building - indoors)} cells of the building in no area, "
                        f"{len(indoors - building)} indoor cells outside it")
    graph = {i: set() for i in ids}
    for id_, *_, doors in AREAS:
        for d in doors:
            if d in graph:
                graph[id_].add(d)
                graph[d].add(id_)
    seen, todo = {"X1"}, ["X1"]
    while todo:
        for n in graph[todo.pop()]:
            if n not in seen:
                seen.add(n)
                todo.append(n)
    for i in ids:
        if i not in seen:
            problems.append(f"{i}: not reachable from the main entrance")
    return problems


def lonlat(p):
    x, y = p
    return [round(LON0 + x / M_PER_DEG_LON, 8), round(LAT0 + y / M_PER_DEG_LAT, 8)]


def feature_collection():
    feats = []
    for id_, category, subcategory, name, poly, doors in AREAS:
        ring = [lonlat(p) for p in poly]
        ring.append(ring[0])
        feats.append({
            "type": "Feature",
            "properties": {"id": id_, "category": category, "subcategory": subcategory, "name": name,
                           "doors": doors},
            "geometry": {"type": "Polygon", "coordinates": [ring]},
        })
    return {"type": "FeatureCollection", "features": feats}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=OUT)
    ap.add_argument("--check", action="store_true", help="compare with the file instead of writing it")
    args = ap.parse_args()
    problems = check()
    if problems:
        sys.exit("\n".join(problems))
    text = json.dumps(feature_collection(), indent=1) + "\n"
    if args.check:
        with open(args.out) as f:
            same = f.read() == text
        print(f"{args.out}: {'up to date' if same else 'differs from what bench/gen-annex.py writes'}")
        sys.exit(0 if same else 1)
    with open(args.out, "w") as f:
        f.write(text)
    print(f"{len(AREAS)} areas: {args.out}")


if __name__ == "__main__":
    main()
