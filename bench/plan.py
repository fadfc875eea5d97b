#!/usr/bin/env python3
"""The plan for people (bench/volunteer-protocol step 1): a picture of one level of a map with every
area labelled by a short tag, its kind and name, north up, and a TSV table of the same areas (tag, id,
kind, name, centre in metres, x east, y north).

Volunteers who write and resolve dev-set commands see only these two files, never the code or the
rules. The areas come from the map as beliefnav loads it (`serve`'s `/v1/map`), so the ids, kinds and
names are the ones answers are scored against. Tags are short (`A1`, `A2`, ...) because IMDF ids are
UUIDs nobody copies by hand; the TSV maps each tag to its id.

    python3 bench/plan.py --map maps/tud-apb.osm --level 0 --out /tmp/plan/tud-apb-0
    # writes /tmp/plan/tud-apb-0.png and /tmp/plan/tud-apb-0.tsv

Needs matplotlib (`pip install matplotlib`) and a release build (`cargo build --release`).
"""

import argparse
import json
import os
import socket
import subprocess
import sys
import time
import urllib.request

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# Kind -> fill colour, by the word the kind contains; corridors light grey, as on the team's plans.
COLOURS = [
    ("corridor", "#eeeeee"), ("hall", "#eeeeee"), ("lobby", "#e4e4e4"), ("walkway", "#eeeeee"),
    ("stair", "#ffd27f"), ("elevator", "#ffd27f"), ("lift", "#ffd27f"), ("escalator", "#ffd27f"),
    ("restroom", "#f6c6c6"), ("toilet", "#f6c6c6"), ("kitchen", "#d8f5d0"), ("food", "#d8f5d0"),
    ("shop", "#d8f5d0"), ("cafe", "#d8f5d0"), ("exit", "#c9e7f5"), ("entrance", "#c9e7f5"),
    ("platform", "#e8e0f5"), ("track", "#e8e0f5"),
]


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def fetch_map(binary, rules, map_path, level):
    port = free_port()
    cmd = [binary, "serve", "--rules", rules, "--map", map_path, "--addr", f"127.0.0.1:{port}"]
    if level is not None:
        cmd += ["--level", level]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        for _ in range(300):
            try:
                with urllib.request.urlopen(f"http://127.0.0.1:{port}/v1/map?frame=map", timeout=2) as r:
                    return json.load(r)
            except OSError:
                if proc.poll() is not None:
                    sys.exit(f"serve stopped: {proc.stderr.read().decode()}")
                time.sleep(0.1)
        sys.exit("serve did not answer within 30 s")
    finally:
        proc.terminate()
        proc.wait()


def kind_of(props):
    sub = props.get("subcategory")
    cat = props.get("category") or ""
    return sub if sub and sub != cat else cat


def colour(kind):
    k = (kind or "").lower()
    for word, c in COLOURS:
        if word in k:
            return c
    return "#b8d0ff"


def rings(geometry):
    if geometry["type"] == "Polygon":
        return [geometry["coordinates"][0]]
    return [p[0] for p in geometry["coordinates"]]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--map", required=True)
    ap.add_argument("--level")
    ap.add_argument("--rules", default=os.path.join(ROOT, "rules/default.ron"))
    ap.add_argument("--bin", default=os.path.join(ROOT, "target/release/beliefnav"))
    ap.add_argument("--out", required=True, help="path without extension: writes OUT.png and OUT.tsv")
    ap.add_argument("--width", type=float, default=24.0, help="picture width in inches")
    args = ap.parse_args()

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Polygon

    fc = fetch_map(args.bin, args.rules, args.map, args.level)
    feats = fc["features"]
    # Tags in reading order (north to south, then west to east), so neighbours get near tags.
    feats.sort(key=lambda f: (-round(f["properties"]["centroid"][1] / 4), f["properties"]["centroid"][0]))
    xs = [p[0] for f in feats for r in rings(f["geometry"]) for p in r]
    ys = [p[1] for f in feats for r in rings(f["geometry"]) for p in r]
    w, h = max(xs) - min(xs), max(ys) - min(ys)
    fig, ax = plt.subplots(figsize=(args.width, max(4.0, args.width * h / max(w, 1e-6))))
    rows = []
    for n, f in enumerate(feats, 1):
        p = f["properties"]
        tag = f"A{n}"
        kind = kind_of(p)
        name = p.get("name") or ""
        for r in rings(f["geometry"]):
            ax.add_patch(Polygon(r, closed=True, facecolor=colour(kind), edgecolor="#333333", lw=0.6))
        gx, gy = p["goal"]
        label = "\n".join(x for x in (tag, p.get("label") or kind) if x)
        ax.text(gx, gy, label, ha="center", va="center", fontsize=5.5)
        rows.append((tag, p["id"], kind, name, p["centroid"][0], p["centroid"][1], p.get("level")))
    for d in fc.get("doors", []):
        ax.plot([d["point"][0]], [d["point"][1]], marker="s", ms=2, color="#aa5500")
    ax.set_xlim(min(xs) - 2, max(xs) + 2)
    ax.set_ylim(min(ys) - 2, max(ys) + 2)
    ax.set_aspect("equal")
    ax.annotate("N", xy=(0.02, 0.97), xytext=(0.02, 0.88), xycoords="axes fraction",
                arrowprops=dict(arrowstyle="->"), ha="center", fontsize=12)
    ax.set_xlabel("metres east")
    ax.set_ylabel("metres north")
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    fig.savefig(args.out + ".png", dpi=110, bbox_inches="tight")
    with open(args.out + ".tsv", "w") as out:
        out.write("tag\tid\tkind\tname\tx\ty\tlevel\n")
        for tag, id_, kind, name, x, y, level in rows:
            out.write(f"{tag}\t{id_}\t{kind}\t{name}\t{x:.1f}\t{y:.1f}\t{level if level is not None else ''}\n")
    print(f"{len(rows)} areas: {args.out}.png, {args.out}.tsv")


if __name__ == "__main__":
    main()
