#!/usr/bin/env python3
"""Fits the calibration of phrase-level kind matching for one sentence model on the dev sets.

    python3 bench/calibrate.py [--bin target/release/beliefnav] [--rules rules/default.ron]
                               [--model-dir DIR] [--precision 0.9] [--write]

Run from the checkout, with the model installed (scripts/fetch-model.sh [--model NAME DIR]). The
numbers it fits are those of `kinds.models["NAME"]` in the rule file (NAME: the model's name in its
beliefnav-model.json without a parenthesised note, "all-MiniLM-L6-v2" for the default folder):

1. Readings. Every dev set (bench/devsets.json) through `bench --format json --phrase-readings`:
   each phrase-level kind match with the cosine of every kind it was ranked among, and the kind of
   the query's target. An event is a reading of the destination's own head whose candidates hold
   the target's kind; it is right when its first kind is the target's. Each distinct (set, phrase)
   counts once, so a phrase that many queries repeat ("teaching space") does not weigh more.
2. Temperature. T minimises the mean negative log-likelihood of the target's kind under
   softmax(cosine / T) over the events (temperature scaling): p then says how often such a
   reading is right.
3. Decision gates (min_probability, min_margin, min_similarity: when a kind stands for the words
   at all, as a best guess). With T fixed, each grid point re-runs the dev sets and counts its
   Top-1 hits over all sets; the point whose hits, averaged with those of its grid neighbours, are
   highest wins (one or two queries at a plateau's edge do not decide), ties going to the stricter
   gates.
4. `ok` gates (ok_similarity, ok_probability: when an answer resting on the reading may be `ok`).
   Among the events the fitted gates decide (and that are not generic, see `kinds.rs`), the pair
   with the most right readings kept sure whose share of right readings is at least --precision
   (0.9), each threshold halfway between two observed values; ties go to the higher cosine floor,
   then to the lower probability (the probability gate only where the data needs one).
5. The answer-level effect of the `ok` gates, per set (exact: the gates change no belief, only
   `ok` into `partial`), then the RON entry to paste (or, with --write, written into --rules).
Prints each stage's table; the final check is `python3 bench/score.py` on each set.
"""
import argparse
import itertools
import json
import math
import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
with open(os.path.join(HERE, "devsets.json"), encoding="utf-8") as f:
    SETS = [(s["name"], s["map"], s["args"]) for s in json.load(f)]
def num(x):
    """A RON float: always with a decimal point."""
    t = f"{x:.4f}".rstrip("0")
    return t + "0" if t.endswith(".") else t


FIELDS = ["temperature", "min_probability", "min_margin", "min_similarity", "ok_probability", "ok_similarity"]
GRID = {"min_probability": [0.2, 0.3, 0.4, 0.5], "min_margin": [0.1, 0.2, 0.3],
        "min_similarity": [0.25, 0.3, 0.35, 0.4, 0.45]}


def model_name(model_dir):
    """The key of the model's entry: its name without a parenthesised note."""
    name = "all-MiniLM-L6-v2"
    if model_dir:
        spec = os.path.join(model_dir, "beliefnav-model.json")
        if os.path.exists(spec):
            name = json.load(open(spec, encoding="utf-8")).get("name", name)
    else:
        spec = os.path.expanduser("~/.cache/beliefnav/minilm/beliefnav-model.json")
        if os.path.exists(spec):
            name = json.load(open(spec, encoding="utf-8")).get("name", name)
    return name.split(" (")[0].strip()


def with_entry(text, name, values):
    """The rule text with `kinds.models[name]` set to `values` (other models' entries kept)."""
    m = re.search(r"\n([ \t]*)models: \{([^{}]*)\},", text)
    if not m:
        sys.exit("calibrate.py: the rule file has no `models: { ... },` block in its kinds section")
    indent = m.group(1)
    kept = [l for l in m.group(2).splitlines() if l.strip() and not l.strip().startswith(f'"{name}"')]
    entry = f'{indent}    "{name}": (' + ", ".join(f"{k}: {num(values[k])}" for k in FIELDS) + "),"
    body = "\n".join(kept + [entry])
    return text[: m.start()] + f"\n{indent}models: {{\n{body}\n{indent}}}," + text[m.end():]


def run_sets(binary, rules_text, env):
    """Every dev set with the rules `rules_text`: one dict per query (its bench line, the set,
    whether Top-1 is right, its target's kind and readings)."""
    with tempfile.NamedTemporaryFile("w", suffix=".ron", delete=False, encoding="utf-8") as f:
        f.write(rules_text)
        path = f.name
    rows = []
    try:
        for name, map_path, args in SETS:
            queries = f"bench/{name}.queries.jsonl"
            gold = {q["qid"]: q for q in map(json.loads, filter(str.strip, open(queries, encoding="utf-8")))}
            cmd = [binary, "bench", "--rules", path, "--map", map_path, queries, "--format", "json",
                   "--embedder", "minilm", "--phrase-readings", *args]
            r = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=1800)
            if r.returncode != 0:
                sys.exit(f"calibrate.py: {' '.join(cmd)} failed:\n{r.stderr[-2000:]}")
            for line in r.stdout.splitlines():
                if not line.startswith('{"qid"'):
                    continue
                o = json.loads(line)
                q = gold[o["qid"]]
                want = {q["target"], *q.get("alts", [])}
                ids = [t["id"] for t in o["top"]]
                o.update(set=name, hit1=bool(ids) and ids[0] in want, hit5=bool(want & set(ids[:5])))
                rows.append(o)
    finally:
        os.unlink(path)
    return rows


def softmax(cosines, t):
    top = max(cosines)
    e = [math.exp((c - top) / t) for c in cosines]
    z = sum(e)
    return [x / z for x in e]


def events(rows):
    """Distinct destination readings whose candidates hold the target's kind."""
    seen = {}
    for o in rows:
        for rd in o.get("readings", []):
            kinds = [k for k, _ in rd["ranked"]]
            if rd["destination"] and o.get("target_kind") in kinds:
                seen.setdefault((o["set"], rd["text"]), dict(rd, target=kinds.index(o["target_kind"]), set=o["set"]))
    return list(seen.values())


def fit_temperature(evs):
    def nll(t):
        return -sum(math.log(max(softmax([c for _, c in e["ranked"]], t)[e["target"]], 1e-300)) for e in evs) / len(evs)
    grid = [round(0.01 * 1.1 ** i, 4) for i in range(45)]  # 0.01 .. 0.7
    best = min(grid, key=nll)
    lo, hi = best / 1.1, best * 1.1
    for _ in range(40):  # golden-section refinement
        a, b = lo + (hi - lo) * 0.382, lo + (hi - lo) * 0.618
        lo, hi = (lo, b) if nll(a) < nll(b) else (a, hi)
    t = round((lo + hi) / 2, 3)
    return t, nll, grid


def reliability(evs, t):
    print("\n| p of the first kind | readings | mean p | right |\n| --- | --- | --- | --- |")
    bins = [(0, 0.3), (0.3, 0.5), (0.5, 0.7), (0.7, 0.9), (0.9, 1.01)]
    for lo, hi in bins:
        sel = []
        for e in evs:
            p = softmax([c for _, c in e["ranked"]], t)
            if lo <= max(p) < hi:
                sel.append((max(p), e["target"] == 0))
        if sel:
            print(f"| {lo:.1f}-{min(hi, 1):.1f} | {len(sel)} | {sum(s[0] for s in sel) / len(sel):.2f} | "
                  f"{sum(s[1] for s in sel) / len(sel):.2f} |")


def midpoints(values):
    v = sorted(set(round(x, 4) for x in values))
    return [round((a + b) / 2, 3) for a, b in zip(v, v[1:])]


def fit_ok_gates(evs, t, precision):
    """(ok_similarity, ok_probability) keeping the most right readings sure at >= precision."""
    pts = [(max(e["c"]), max(e["p"]), e["target"] == 0) for e in evs]
    sims = [-1.0] + midpoints([p[0] for p in pts])
    probs = [0.0] + midpoints([p[1] for p in pts])
    best = None
    for s, q in itertools.product(sims, probs):
        kept = [p for p in pts if p[0] >= s and p[1] >= q]
        right = sum(p[2] for p in kept)
        if not kept or right / len(kept) < precision:
            continue
        key = (right, s, -q)
        if best is None or key > best:
            best = key
    if best is None:
        return 1.0, 1.0, 0, 0
    right, s, q = best[0], best[1], -best[2]
    kept = [p for p in pts if p[0] >= s and p[1] >= q]
    return s, q, right, len(kept)


def table(rows, title):
    print(f"\n{title}\n\n| set | n | Top-1 % | Top-5 % | coverage % | confident-wrong % |\n| --- | --- | --- | --- | --- | --- |")
    for name, _, _ in SETS:
        r = [o for o in rows if o["set"] == name]
        n = len(r)
        ok = [o for o in r if o["status"] == "ok"]
        print(f"| {name} | {n} | {100 * sum(o['hit1'] for o in r) / n:.1f} | {100 * sum(o['hit5'] for o in r) / n:.1f} | "
              f"{100 * len(ok) / n:.1f} | {100 * sum(not o['hit1'] for o in ok) / n:.1f} |")


def gated(rows, t, s, q):
    """The answers as the `ok` gates (s, q) leave them: an `ok` resting on a decided reading
    that is not sure becomes `partial`."""
    out = []
    for o in rows:
        o = dict(o)
        for rd in o.get("readings", []):
            if o["status"] != "ok" or not rd["decided"]:
                continue
            cos = [c for _, c in rd["ranked"]]
            if not rd["sure"] or max(cos) < s or max(softmax(cos, t)) < q:
                o["status"] = "partial"
        out.append(o)
    return out


def sensitivity(rows, t, q, fitted):
    """Coverage / confident-wrong per set for cosine floors around the fitted one."""
    floors = sorted({-1.0, 0.4, 0.5, 0.55, fitted, round(fitted + 0.02, 3)})
    print("\nCoverage / confident-wrong (%) by `ok_similarity`:\n")
    print("| ok_similarity | " + " | ".join(n for n, _, _ in SETS) + " |")
    print("| --- " * (len(SETS) + 1) + "|")
    for s in floors:
        g = gated(rows, t, s, q)
        cells = []
        for name, _, _ in SETS:
            r = [o for o in g if o["set"] == name]
            ok = [o for o in r if o["status"] == "ok"]
            cells.append(f"{100 * len(ok) / len(r):.0f} / {100 * sum(not o['hit1'] for o in ok) / len(r):.1f}")
        print(f"| {s:g} | " + " | ".join(cells) + " |")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", default="target/release/beliefnav")
    ap.add_argument("--rules", default="rules/default.ron")
    ap.add_argument("--model-dir")
    ap.add_argument("--precision", type=float, default=0.9)
    ap.add_argument("--write", action="store_true", help="write the fitted entry into --rules")
    a = ap.parse_args()
    env = dict(os.environ)
    if a.model_dir:
        env["BELIEFNAV_MODEL_DIR"] = os.path.abspath(a.model_dir)
    name = model_name(a.model_dir)
    text = open(a.rules, encoding="utf-8").read()
    print(f"model: {name}")

    # 1-2: readings with the gates open, then the temperature.
    open_gates = dict(temperature=0.05, min_probability=0.0, min_margin=0.0, min_similarity=-1.0,
                      ok_probability=0.0, ok_similarity=-1.0)
    evs = events(run_sets(a.bin, with_entry(text, name, open_gates), env))
    right = sum(e["target"] == 0 for e in evs)
    print(f"events: {len(evs)} distinct destination readings, first kind right in {right}")
    t, nll, grid = fit_temperature(evs)
    print("\n| T | mean NLL |\n| --- | --- |")
    for g in [x for x in grid if 0.02 <= x <= 0.3][::3] + [t]:
        print(f"| {g:.3f} | {nll(g):.3f} |")
    print(f"temperature: {t}")
    reliability(evs, t)

    # 3: decision gates by Top-1 over every set.
    results = []
    for mp, mm, ms in itertools.product(GRID["min_probability"], GRID["min_margin"], GRID["min_similarity"]):
        v = dict(open_gates, temperature=t, min_probability=mp, min_margin=mm, min_similarity=ms)
        rows = run_sets(a.bin, with_entry(text, name, v), env)
        hits = sum(o["hit1"] for o in rows)
        results.append((hits, mp, mm, ms, rows))
        print(f"  min_probability {mp} min_margin {mm} min_similarity {ms}: Top-1 hits {hits}", flush=True)
    # A point's score is the mean of its own hits and its grid neighbours' (one step along each
    # gate), so that one or two queries at the edge of a plateau do not pick the gates.
    index = {k: {v: i for i, v in enumerate(GRID[k])} for k in GRID}
    by_point = {(r[1], r[2], r[3]): r for r in results}

    def smoothed(r):
        _, mp, mm, ms, _ = r
        near = []
        for point in by_point:
            steps = [abs(index[k][a] - index[k][b]) for k, a, b in zip(("min_probability", "min_margin", "min_similarity"), point, (mp, mm, ms))]
            if max(steps) <= 1:
                near.append(by_point[point][0])
        return sum(near) / len(near)

    best = max(results, key=lambda r: (smoothed(r), r[0], r[1], r[2], r[3]))
    hits, mp, mm, ms, rows = best
    print(f"decision gates: min_probability {mp}, min_margin {mm}, min_similarity {ms} ({hits} Top-1 hits, "
          f"{smoothed(best):.1f} on average with its neighbours; the best point has {max(r[0] for r in results)})")

    # 4: ok gates on the readings these gates decide.
    decided = []
    for e in events(rows):
        if e["decided"] and e["sure"]:
            cos = [c for _, c in e["ranked"]]
            decided.append(dict(e, c=cos, p=softmax(cos, t)))
    s, q, kept_right, kept = fit_ok_gates(decided, t, a.precision)
    print(f"ok gates: ok_similarity {s}, ok_probability {q}: {kept} of {len(decided)} decided readings sure, "
          f"{kept_right} of them right (precision target {a.precision})")

    # 5: what they do to the answers, and the entry.
    table(rows, "Answers with the decision gates, no `ok` gate:")
    table(gated(rows, t, s, q), "Answers with the `ok` gates as well:")
    sensitivity(rows, t, q, s)
    values = dict(temperature=t, min_probability=mp, min_margin=mm, min_similarity=ms, ok_probability=q, ok_similarity=s)
    entry = f'"{name}": (' + ", ".join(f"{k}: {num(values[k])}" for k in FIELDS) + "),"
    print(f"\nkinds.models entry:\n    {entry}")
    if a.write:
        open(a.rules, "w", encoding="utf-8").write(with_entry(text, name, values))
        print(f"written into {a.rules}")


if __name__ == "__main__":
    main()
