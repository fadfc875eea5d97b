#!/usr/bin/env python3
"""Whole-process timing of beliefnav commands: median and spread of N runs each.

    python3 bench/startup.py [--bin target/release/beliefnav] [--runs 15]

Each case is one process start to exit (rules loaded, map loaded, one phrase grounded, output
written), as a CLI user or a script pays it. BENCHMARKS.md has the figures.
"""
import argparse
import statistics
import subprocess
import sys
import time

CASES = [
    ("parse", ["parse", "rules/default.ron", "the meeting room near the north exit"]),
    ("eval office (lexical)", ["eval", "rules/default.ron", "the meeting room near the north exit",
                               "--map", "maps/office.ron"]),
    ("eval office (minilm)", ["eval", "rules/default.ron", "the room where people heat up their lunch",
                              "--map", "maps/office.ron", "--embedder", "minilm"]),
    ("check --rules", ["check", "--map", "maps/office.ron", "--rules", "rules/default.ron"]),
]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", default="target/release/beliefnav")
    ap.add_argument("--runs", type=int, default=15)
    ap.add_argument("--only", help="run only the cases whose name contains this")
    args = ap.parse_args()
    print(f"| command | median | min | max | runs |\n|---|---|---|---|---|")
    for name, argv in CASES:
        if args.only and args.only not in name:
            continue
        times = []
        for _ in range(args.runs):
            t = time.perf_counter()
            r = subprocess.run([args.bin] + argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
            times.append(time.perf_counter() - t)
            # 3, 4 and 5 are answers too (no_match, ambiguous, partial: README's exit codes),
            # timed like an `ok`; anything else is a failure to report.
            if r.returncode not in (0, 1, 3, 4, 5):
                sys.exit(f"{name}: exit {r.returncode}: {r.stderr.decode()[-400:]}")
        ms = [1000 * x for x in times]
        print(f"| {name} | {statistics.median(ms):.1f} ms | {min(ms):.1f} ms | {max(ms):.1f} ms | {len(ms)} |")


if __name__ == "__main__":
    main()
