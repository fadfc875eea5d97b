#!/usr/bin/env python3
"""Collects the inputs of the grammar's differential test (grammar/tests/it/differential.rs).

Every string literal of the test sources (grammar, engine and CLI tests), every dev-set query
(bench/*.jsonl), the fuzz corpora, and phrases spliced from those (a prefix of one, the suffix of
another, a word dropped or doubled) with a fixed seed, so that the set is the same on every run.
Writes grammar/tests/fixtures/phrases.jsonl, one JSON string per line.

    python3 scripts/differential-phrases.py
"""
import glob
import json
import os
import random
import re

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
phrases = set()
literal = re.compile(r'"((?:[^"\\\n]|\\.)*)"')
# The test files of each crate's test binary (tests/it/), not its shared helpers.
tests = glob.glob(f"{root}/grammar/tests/it/*.rs") + glob.glob(f"{root}/engine/tests/it/*.rs") \
    + glob.glob(f"{root}/tests/it/*.rs")
helpers = ("main.rs", "common.rs", "server.rs")
for path in sorted(t for t in tests if os.path.basename(t) not in helpers):
    for m in literal.finditer(open(path, encoding="utf-8").read()):
        try:
            s = json.loads('"' + m.group(1) + '"')
        except json.JSONDecodeError:
            continue
        # Phrases have a space; paths, ids and JSON keys are left out.
        if " " in s and len(s) <= 400 and not s.startswith(("{", "[")) and "/" not in s:
            phrases.add(s)
for path in sorted(glob.glob(f"{root}/bench/*.jsonl")):
    for line in open(path, encoding="utf-8"):
        line = line.strip()
        if line:
            phrases.add(json.loads(line)["text"])
for path in sorted(glob.glob(f"{root}/fuzz/corpus/grammar/*")):
    try:
        phrases.add(open(path, encoding="utf-8").read())
    except UnicodeDecodeError:
        pass
base = sorted(phrases)
rng = random.Random(20)
spliced = set()
while len(spliced) < 3000:
    a, b = rng.choice(base).split(), rng.choice(base).split()
    if not a or not b:
        continue
    words = a[: rng.randint(0, len(a))] + b[rng.randint(0, len(b) - 1):]
    if words and rng.random() < 0.3:
        del words[rng.randrange(len(words))]
    if words and rng.random() < 0.2:
        i = rng.randrange(len(words))
        words.insert(i, words[i])
    s = " ".join(words)
    if s and s not in phrases:
        spliced.add(s)
out = base + sorted(spliced)
with open(f"{root}/grammar/tests/fixtures/phrases.jsonl", "w", encoding="utf-8") as f:
    for s in out:
        f.write(json.dumps(s, ensure_ascii=False) + "\n")
print(f"{len(base)} phrases from tests, dev sets and corpora; {len(spliced)} spliced")
