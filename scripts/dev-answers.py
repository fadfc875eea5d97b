#!/usr/bin/env python3
"""Every dev-set query through `eval --format json` and `eval --format json --explain`, into one file.

Usage: python3 scripts/dev-answers.py BINARY OUT [--rules FILE] [extra eval flags, e.g. --embedder minilm]

Run it with the binary from before a refactor and after it, and `diff` the two files: a refactor that
changes no answer gives identical files (issue 24 was checked this way). Run from the repository root.
"""
import json
import os
import subprocess
import sys

# The dev sets, their maps and extra arguments: bench/devsets.json, shared by the scripts that
# run every dev set.
with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "../bench/devsets.json"), encoding="utf-8") as f:
    SETS = [(s["name"], s["map"], s["args"]) for s in json.load(f)]


def main() -> None:
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    binary, out_path, extra = sys.argv[1], sys.argv[2], sys.argv[3:]
    # `--rules FILE`: an older binary with the rule file of its commit (`git show REV:rules/default.ron`).
    rules = "rules/default.ron"
    if "--rules" in extra:
        i = extra.index("--rules")
        rules = extra[i + 1]
        extra = extra[:i] + extra[i + 2:]
    # Lexical unless told, whichever matcher the rule file's default (auto) would find.
    if "--embedder" not in extra:
        extra = [*extra, "--embedder", "lexical"]
    with open(out_path, "w", encoding="utf-8") as out:
        for name, map_path, level in SETS:
            with open(f"bench/{name}.queries.jsonl", encoding="utf-8") as queries:
                for line in queries:
                    if not line.strip():
                        continue
                    q = json.loads(line)
                    cmd = [binary, "eval", rules, q["text"], "--map", map_path,
                           *level, "--format", "json", *extra]
                    if q.get("from"):
                        cmd += ["--from", q["from"]]
                    for explain in ([], ["--explain"]):
                        r = subprocess.run(cmd + explain, capture_output=True, text=True)
                        out.write(f"### {name} {q['qid']} {' '.join(explain)} rc={r.returncode}\n")
                        out.write(f"{r.stdout}{r.stderr}\n")


if __name__ == "__main__":
    main()
